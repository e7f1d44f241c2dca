// Texture lookups per second on quads, single-threaded (Google Benchmark; never a pass/fail test).
//   build/tests/bench/bench_sampler
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "tessera/shading/sampler.h"
#include "tessera/shading/texture_cube.h"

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
    q.push_back({T(x, x + dx, x + dy * 0.2f, x + dx + dy * 0.2f),
                 T(y, y + dx * 0.1f, y + dy, y + dy + dx * 0.1f)});
  }
  return q;
}

// texture() on the quads `q` (4096 of them), counting four lookups per quad.
template <class T>
void run(benchmark::State& state, const Sampler& s, const std::vector<glm::vec<2, T>>& q) {
  Texture2D tex = checker();
  size_t i = 0;
  for (auto _ : state) {
    auto c = texture(tex, s, q[i++ & 4095]);
    benchmark::DoNotOptimize(c);
  }
  state.counters["lookups/s"] =
      benchmark::Counter(double(state.iterations()) * 4, benchmark::Counter::kIsRate);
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
  run(st, s, quads<simd::qfloat>(4096));
}
void BM_Trilinear(benchmark::State& st) { run(st, Sampler{}, quads<simd::qfloat>(4096)); }
void BM_TrilinearScalarLanes(benchmark::State& st) {
  run(st, Sampler{}, quads<scalar::qfloat>(4096));
}
void BM_TrilinearPerPixelLod(benchmark::State& st) {
  Sampler s;
  s.lodDerivatives = LodDerivatives::perPixel;
  run(st, s, quads<simd::qfloat>(4096));
}

// Quads on a grazing plane: about 1 texel per pixel across (x) and 8 to 12 along (y), so an
// 8x anisotropic lookup takes N = 8 samples (eta clamped to 8).
template <class T>
std::vector<glm::vec<2, T>> grazingQuads(size_t n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 2.0f), step(0.7f / 256.0f, 1.4f / 256.0f),
      ratio(8.0f, 12.0f);
  std::vector<glm::vec<2, T>> q;
  for (size_t i = 0; i < n; ++i) {
    const float x = u(rng), y = u(rng), dx = step(rng), dy = dx * ratio(rng);
    q.push_back({T(x, x + dx, x + dx * 0.05f, x + dx * 1.05f), T(y, y, y + dy, y + dy)});
  }
  return q;
}

void BM_Anisotropic8x(benchmark::State& state) {
  Sampler s;
  s.maxAnisotropy = 8.0f;
  run(state, s, grazingQuads<simd::qfloat>(4096));
}
// The same quads without anisotropy (trilinear, the LOD of the long axis), for comparison.
void BM_TrilinearGrazing(benchmark::State& state) {
  run(state, Sampler{}, grazingQuads<simd::qfloat>(4096));
}

// A 128^2 RGBA8 cube map with its mip chain; quads of directions stepping 0.5 to 3 texels per
// pixel, trilinear, seamless, per-pixel LOD (CubeSampler's default).
void BM_CubeTrilinear(benchmark::State& state) {
  const int n = 128;
  std::vector<std::vector<uint8_t>> faces(6, std::vector<uint8_t>(size_t(n) * n * 4));
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        uint8_t* p = &faces[size_t(f)][size_t(y * n + x) * 4];
        const bool on = ((x / 16) + (y / 16)) & 1;
        p[0] = uint8_t(on ? 224 : 32), p[1] = uint8_t(40 * f), p[2] = uint8_t(on ? 64 : 200);
        p[3] = 255;
      }
  TextureCube cube = TextureCube::fromPixels(n, 4, 1,
                                             {faces[0].data(), faces[1].data(), faces[2].data(),
                                              faces[3].data(), faces[4].data(), faces[5].data()},
                                             false);
  std::mt19937 rng(3);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<float> step(0.5f / 64.0f, 3.0f / 64.0f);
  using Q = simd::qfloat;
  std::vector<glm::vec<3, Q>> q;
  for (int i = 0; i < 4096; ++i) {
    glm::vec3 d(g(rng), g(rng), g(rng));
    d = glm::normalize(d);
    // Two directions perpendicular to d: one screen pixel along each.
    const glm::vec3 a = glm::normalize(
        glm::cross(d, std::abs(d.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0)));
    const glm::vec3 b = glm::cross(d, a);
    const float sx = step(rng), sy = step(rng);
    glm::vec3 l[4];
    for (int k = 0; k < 4; ++k) l[k] = d + a * (sx * float(k & 1)) + b * (sy * float(k >> 1));
    q.push_back({Q(l[0].x, l[1].x, l[2].x, l[3].x), Q(l[0].y, l[1].y, l[2].y, l[3].y),
                 Q(l[0].z, l[1].z, l[2].z, l[3].z)});
  }
  CubeSampler s;
  size_t i = 0;
  for (auto _ : state) {
    auto c = texture(cube, s, q[i++ & 4095]);
    benchmark::DoNotOptimize(c);
  }
  state.counters["lookups/s"] =
      benchmark::Counter(double(state.iterations()) * 4, benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_LodOnly);
BENCHMARK(BM_TrilinearExplicitLod);
BENCHMARK(BM_Bilinear);
BENCHMARK(BM_Trilinear);
BENCHMARK(BM_TrilinearScalarLanes);
BENCHMARK(BM_TrilinearPerPixelLod);
BENCHMARK(BM_Anisotropic8x);
BENCHMARK(BM_TrilinearGrazing);
BENCHMARK(BM_CubeTrilinear);
BENCHMARK_MAIN();
