// tessera against Mesa llvmpipe on the same scenes, size and thread count, in one run.
//
//   build/tests/bench/bench_scenes [--threads N] [--frames N] [--size WxH] [--material-cull] [scene
//   ...]
//
// Default scenes: ../shared/bench/grid32, grid512 and the DamagedHelmet and FlightHelmet models.
// Both renderers draw the `basecolor` view with no sRGB (`--linear`): trilinear-textured, depth
// tested, RGBA8 UNORM, the same mip chains. A frame is clear + all draws to a finished image in
// memory (tessera: SceneRenderer::render, as `tessera render --repeat`; GL: draws + glFinish,
// read-back excluded); one untimed warm-up frame each, then the median of N frames. Prints the
// ratio of medians tessera / llvmpipe, and how many pixels of the two images agree within 2/255.
// No face culling, as ../shared/bench/README.md times the reference (`--material-cull`: each
// material's doubleSided decides, as `tessera render` does by default).
//
// glibc's heap trimming is switched off for the whole process (mallopt below). llvmpipe frees and
// reallocates tens of MiB per frame (vertex and bin storage); with the default thresholds glibc
// hands that memory back to the kernel after every frame and the next frame page-faults it in
// again. That made grid512 run at ~190 ms on llvmpipe instead of the ~115 ms it takes once glibc
// has raised its thresholds by itself (which it does after the first large free: a second GL scene
// in the same process ran fast). Fixed thresholds give llvmpipe its steady state from the first
// frame; tessera keeps its per-thread scratch memory between frames and is unaffected (measured:
// within 2%).
#include <malloc.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "tessera/glref/scene_gl.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/render.h"

using namespace tessera;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, frames = 10, w = 1920, h = 1080;
  bool materialCull = false;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--material-cull") {
      materialCull = true;
    } else if (a == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &w, &h);
    } else {
      scenes.push_back(a);
    }
  }
  if (scenes.empty()) {
    std::string shared = TESSERA_SHARED_DIR;
    scenes = {shared + "/bench/grid32/grid32.gltf", shared + "/bench/grid512/grid512.glb",
              shared + "/assets/models/DamagedHelmet/DamagedHelmet.glb",
              shared + "/assets/models/FlightHelmet/FlightHelmet.gltf"};
    if (!std::filesystem::exists(scenes[0])) {
      std::printf("bench_scenes: %s is missing (no ../shared): nothing to measure\n",
                  scenes[0].c_str());
      return 0;
    }
  }
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // see the top of this file
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // llvmpipe reads its thread count when the display is created.
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  std::string why;
  auto gl = glref::Context::create(&why);
  if (!gl) {
    std::printf("bench_scenes: no OpenGL reference (%s)\n", why.c_str());
    return 0;
  }
  setThreadCount(threads);
  std::printf("tessera vs %s, %dx%d, %d threads, median of %d frames (tessera %s lanes)\n",
              gl->renderer().c_str(), w, h, threads, frames, simdEnabled() ? "SIMD" : "scalar");
  std::printf("%-22s %10s %12s %12s %8s %10s\n", "scene", "triangles", "tessera ms", "llvmpipe ms",
              "ratio", "agree");
  for (const std::string& path : scenes) {
    scene::Scene sc = scene::loadGltf(path);
    scene::RenderSettings s;
    s.width = w;
    s.height = h;
    s.view = scene::View::basecolor;
    s.linear = true;
    if (!materialCull) s.cull = CullMode::none;
    scene::SceneRenderer r(sc, s);
    ColorTarget color(w, h, r.targetFormat());
    DepthTarget depth(w, h);
    std::vector<double> t;
    for (int f = 0; f <= frames; ++f) {
      auto a = std::chrono::steady_clock::now();
      r.render(color, depth);
      auto b = std::chrono::steady_clock::now();
      if (f > 0) t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
    }
    glref::SceneGL g(*gl, sc, s);
    std::vector<double> tg = gl->timeFrames(frames, [&] { g.render(); });
    std::vector<uint8_t> ref = g.read();
    size_t agree = 0, n = size_t(w) * size_t(h);
    for (size_t i = 0; i < n; ++i) {
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok = ok && std::abs(int(color.data()[i * 4 + c]) - int(ref[i * 4 + c])) <= 2;
      agree += ok;
    }
    double mt = median(t), mg = median(tg);
    std::printf("%-22s %10llu %12.2f %12.2f %8.2f %9.2f%%\n",
                std::filesystem::path(path).filename().string().c_str(),
                (unsigned long long)r.triangleCount(), mt, mg, mt / mg,
                100.0 * double(agree) / double(n));
    std::fflush(stdout);
  }
  return 0;
}
