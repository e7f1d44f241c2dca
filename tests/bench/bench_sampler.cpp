// Texture lookups per second on quads, single-threaded (Google Benchmark; never a pass/fail test).
//   build/tests/bench/bench_sampler
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tessera/shading/sampler.h"

using namespace tessera;

namespace {

Texture2D checker() {
  std::vector<uint8_t> px(256 * 256 * 4);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      bool on = ((x / 32) + (y / 32)) & 1;
      uint8_t* p = &px[size_t(y * 256 + x) * 4];
      p[0] = on ? 224 : 32;
      p[1] = on ? 224 : 64;
      p[2] = on ? 224 : 160;
      p[3] = 255;
    }
  return Texture2D::fromPixels(256, 256, 4, 1, px.data(), false);
}

// Quads along a perspective-ish walk: uv steps of about 0.7 to 2.8 texels per pixel.
template <class T>
std::vector<glm::vec<2, T>> quads(size_t n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 2.0f), step(0.7f / 256.0f, 2.8f / 256.0f);
  std::vector<glm::vec<2, T>> q;
  for (size_t i = 0; i < n; ++i) {
    float x = u(rng), y = u(rng), dx = step(rng), dy = step(rng) * 0.6f;
    q.push_back({T(x, x + dx, x + dy * 0.2f, x + dx + dy * 0.2f), T(y, y + dx * 0.1f, y + dy, y + dy + dx * 0.1f)});
  }
  return q;
}

template <class T>
void run(benchmark::State& state, const Sampler& s) {
  Texture2D tex = checker();
  auto q = quads<T>(4096);
  size_t i = 0;
  for (auto _ : state) {
    auto c = texture(tex, s, q[i++ & 4095]);
    benchmark::DoNotOptimize(c);
  }
  state.counters["lookups/s"] = benchmark::Counter(double(state.iterations()) * 4, benchmark::Counter::kIsRate);
}

void BM_LodOnly(benchmark::State& state) {
  Texture2D tex = checker();
  auto q = quads<simd::qfloat>(4096);
  Sampler s;
  size_t i = 0;
  for (auto _ : state) {
    auto c = textureQueryLod(tex, s, q[i++ & 4095]);
    benchmark::DoNotOptimize(c);
  }
}
void BM_TrilinearExplicitLod(benchmark::State& state) {
  Texture2D tex = checker();
  auto q = quads<simd::qfloat>(4096);
  Sampler s;
  size_t i = 0;
  for (auto _ : state) {
    auto c = textureLod(tex, s, q[i & 4095], simd::qfloat(float(i & 7) * 0.37f));
    ++i;
    benchmark::DoNotOptimize(c);
  }
}
void BM_Bilinear(benchmark::State& st) {
  Sampler s;
  s.mipmapMode = MipmapMode::none;
  run<simd::qfloat>(st, s);
}
void BM_Trilinear(benchmark::State& st) { run<simd::qfloat>(st, Sampler{}); }
void BM_TrilinearScalarLanes(benchmark::State& st) { run<scalar::qfloat>(st, Sampler{}); }
void BM_TrilinearPerPixelLod(benchmark::State& st) {
  Sampler s;
  s.lodDerivatives = LodDerivatives::perPixel;
  run<simd::qfloat>(st, s);
}

}  // namespace

BENCHMARK(BM_LodOnly);
BENCHMARK(BM_TrilinearExplicitLod);
BENCHMARK(BM_Bilinear);
BENCHMARK(BM_Trilinear);
BENCHMARK(BM_TrilinearScalarLanes);
BENCHMARK(BM_TrilinearPerPixelLod);
BENCHMARK_MAIN();
