// Peak memory of large draws:
//   build/tests/bench/bench_memory million   # 1M triangles at 1920x1080 (RGBA8 + D32F)
//   build/tests/bench/bench_memory huge      # a 16384 x 16384 RGBA8 + D32F target
// Prints the frame time and the process's peak resident set size (getrusage).
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <vector>

#include "tessera/raster/pipeline.h"

using namespace tessera;

namespace {

template <class T>
struct Varyings {
  glm::vec<2, T> uv;
};
struct GridVS {
  const glm::vec4* pos;
  Varyings<float> operator()(uint32_t i, glm::vec4& p) const {
    p = pos[i];
    return {glm::vec2(pos[i].x, pos[i].y)};
  }
};
struct UvFS {
  template <class T>
  void operator()(const Varyings<T>& in, Fragment<T>& f) const {
    f.color = glm::vec<4, T>(fract(in.uv.x), fract(in.uv.y), T(0.5f), T(1.0f));
  }
};

double peakMiB() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// An n x n grid of quads (2 n^2 triangles) over the viewport, as an indexed list.
void grid(int n, std::vector<glm::vec4>& pos, std::vector<uint32_t>& idx) {
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x)
      pos.push_back(
          {float(x) / float(n) * 2.0f - 1.0f, float(y) / float(n) * 2.0f - 1.0f, 0.5f, 1.0f});
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      idx.insert(idx.end(), {a, b, d, a, d, c});
    }
}

int run(int w, int h, int n) {
  std::vector<glm::vec4> pos;
  std::vector<uint32_t> idx;
  grid(n, pos, idx);
  ColorTarget color(w, h, Format::rgba8Unorm);
  DepthTarget depth(w, h);
  DrawCall call;
  call.vertexCount = uint32_t(pos.size());
  call.indexType = IndexType::u32;
  call.indices = idx.data();
  call.indexCount = uint32_t(idx.size());
  call.state.depth = {true, true, CompareOp::less};
  auto t0 = std::chrono::steady_clock::now();
  color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  DrawStats s = draw(call, Framebuffer{&color, &depth}, GridVS{pos.data()}, UvFS{});
  double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%dx%d, %zu triangles (%llu set up): %.1f ms, %d threads, peak RSS %.0f MiB\n", w, h,
              idx.size() / 3, (unsigned long long)s.setupTriangles, ms, threadCount(), peakMiB());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const char* mode = argc > 1 ? argv[1] : "million";
  if (std::strcmp(mode, "million") == 0) return run(1920, 1080, 708);  // 1,002,528 triangles
  if (std::strcmp(mode, "huge") == 0) return run(16384, 16384, 64);
  std::fprintf(stderr, "usage: bench_memory million|huge\n");
  return 2;
}
