// Texture sampling against hand-computed texel addresses and weights, and SIMD against scalar.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "tessera/shading/color.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture3d.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;

namespace {

// A w x h RGBA8 texture whose texel (x, y) holds (x * 16, y * 16, level * 60, 255): every texel
// and every level distinct.
Texture2D indexTexture(int w, int h, bool mips) {
  std::vector<std::vector<glm::vec4>> levels;
  int lw = w, lh = h;
  for (int l = 0; l < (mips ? fullMipCount(w, h) : 1); ++l) {
    std::vector<glm::vec4> px;
    for (int y = 0; y < lh; ++y)
      for (int x = 0; x < lw; ++x)
        px.push_back(glm::vec4(float(x * 16) / 255.0f, float(y * 16) / 255.0f,
                               float(l * 60) / 255.0f, 1.0f));
    levels.push_back(px);
    lw = std::max(1, lw / 2);
    lh = std::max(1, lh / 2);
  }
  return Texture2D::fromLevels(Format::rgba8Unorm, levels, w, h);
}

glm::vec4 lane0(const glm::vec<4, simd::qfloat>& v) {
  return glm::vec4(v.x[0], v.y[0], v.z[0], v.w[0]);
}
glm::vec4 sampleAt(const Texture2D& t, const Sampler& s, float u, float v, float lod = 0.0f) {
  return lane0(textureLod(t, s, glm::vec<2, simd::qfloat>(simd::qfloat(u), simd::qfloat(v)),
                          simd::qfloat(lod)));
}
float code(float c) { return c * 255.0f / 16.0f; }  // texel index stored in a channel

}  // namespace

TEST(Sampler, NearestAddressingAndWrapModes) {
  Texture2D t = indexTexture(5, 3, false);  // NPOT
  Sampler s;
  s.magFilter = s.minFilter = Filter::nearest;
  s.mipmapMode = MipmapMode::none;
  // u = 0.5 / 5 is texel 0's centre; u = 0.2 is exactly the edge between texels 0 and 1: floor
  // gives texel 1.
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 0.1f, 0.5f).x), 0);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 0.2f, 0.5f).x), 1);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 0.999f, 0.5f).x), 4);
  // Repeat: u = -0.1 is texel -1 -> 4. Mirrored repeat: -1 -> 0, 5 -> 4, 6 -> 3.
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -0.1f, 0.5f).x), 4);
  s.addressModeU = AddressMode::mirroredRepeat;
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -0.1f, 0.5f).x), 0);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 1.1f, 0.5f).x), 4);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 1.3f, 0.5f).x), 3);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 2.1f, 0.5f).x), 0);  // texel 10 -> 0 (period 10)
  s.addressModeU = AddressMode::clampToEdge;
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -3.0f, 0.5f).x), 0);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 7.0f, 0.5f).x), 4);
  s.addressModeU = AddressMode::mirrorClampToEdge;
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -0.1f, 0.5f).x), 0);  // -1 -> 0
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -0.5f, 0.5f).x), 2);  // -3 -> 2
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, -3.0f, 0.5f).x), 4);  // far: clamps to the edge
  s.addressModeU = AddressMode::clampToBorder;
  s.borderColor = glm::vec4(0.25f, 0.5f, 0.75f, 1.0f);
  EXPECT_EQ(sampleAt(t, s, -0.1f, 0.5f), s.borderColor);
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 0.9f, 0.5f).x), 4);
}

TEST(Sampler, LinearWeights) {
  Texture2D t = indexTexture(4, 4, false);
  Sampler s;
  s.mipmapMode = MipmapMode::none;
  // u = 0.375 -> u * 4 - 0.5 = 1.0: exactly texel 1's centre, weight 0 for texel 2.
  EXPECT_FLOAT_EQ(code(sampleAt(t, s, 0.375f, 0.375f).x), 1.0f);
  // u = 0.4375 -> 1.25: 0.75 * texel 1 + 0.25 * texel 2; v likewise 1.25 along y.
  glm::vec4 c = sampleAt(t, s, 0.4375f, 0.4375f);
  EXPECT_NEAR(code(c.x), 1.25f, 1e-5f);
  EXPECT_NEAR(code(c.y), 1.25f, 1e-5f);
  // At u = 0 with repeat, half of texel 3 and half of texel 0 (the wrapped neighbour).
  EXPECT_NEAR(code(sampleAt(t, s, 0.0f, 0.375f).x), 1.5f, 1e-5f);
  s.addressModeU = AddressMode::clampToEdge;
  EXPECT_NEAR(code(sampleAt(t, s, 0.0f, 0.375f).x), 0.0f, 1e-6f);
  // Negative coordinates: u = -0.0625 -> -0.75: texel -1 (= 3 with repeat) weight 0.75, texel 0
  // weight 0.25.
  s.addressModeU = AddressMode::repeat;
  EXPECT_NEAR(code(sampleAt(t, s, -0.0625f, 0.375f).x), 0.75f * 3.0f, 1e-5f);
}

TEST(Sampler, SrgbIsDecodedBeforeFiltering) {
  // Black and white texels: halfway between them, filtering decoded values gives linear 0.5
  // (as the spec requires); filtering the codes would give code 127.5 -> linear 0.212.
  const uint8_t px[8] = {0, 0, 0, 255, 255, 255, 255, 255};
  Texture2D t = Texture2D::fromPixels(2, 1, 4, 1, px, true, false);
  Sampler s;
  s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
  s.mipmapMode = MipmapMode::none;
  glm::vec4 c = sampleAt(t, s, 0.5f, 0.5f);
  EXPECT_NEAR(c.x, 0.5f, 1e-6f);
  EXPECT_NEAR(c.w, 1.0f, 1e-6f);
}

TEST(Sampler, NearestLevelRuleAtExactHalfLevels) {
  // ceil(d + 0.5) - 1: d = 0.5 -> level 0, 1.5 -> level 1, 1.50001 -> level 2.
  Texture2D t = indexTexture(16, 16, true);
  Sampler s;
  s.mipmapMode = MipmapMode::nearest;
  auto level = [&](float lod) { return sampleAt(t, s, 0.3f, 0.3f, lod).z * 255.0f / 60.0f; };
  EXPECT_FLOAT_EQ(level(0.5f), 0.0f);
  EXPECT_FLOAT_EQ(level(0.50001f), 1.0f);
  EXPECT_FLOAT_EQ(level(1.5f), 1.0f);
  EXPECT_FLOAT_EQ(level(1.50001f), 2.0f);
  EXPECT_FLOAT_EQ(level(99.0f), 4.0f);  // clamped to the last level
  s.mipmapMode = MipmapMode::linear;
  EXPECT_NEAR(level(1.25f), 1.25f, 1e-5f);  // 0.75 of level 1 + 0.25 of level 2
}

TEST(Sampler, LodHalfLog2AgainstDoublePrecision) {
  // lambda_base = log2(rho^2) / 2 through the table-based lodHalfLog2, against exact::log2 in
  // double: absolute error below 2^-23 where |lambda| < 1, below one float ulp of lambda beyond;
  // exact on powers of two; the special values as log2 defines them.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> mant(1.0f, 2.0f);
  std::uniform_int_distribution<int> ex(-149, 127);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const float x = std::ldexp(mant(rng), ex(rng));
    if (!(x > 0.0f) || std::isinf(x)) continue;
    const double want = 0.5 * exact::log2(double(x));
    const float got = detail::lodHalfLog2(x);
    const double bound =
        std::abs(want) < 1.0
            ? std::ldexp(1.0, -23)
            : double(std::nextafter(float(std::abs(want)), INFINITY) - float(std::abs(want)));
    ASSERT_LE(std::abs(double(got) - want), bound) << "x = " << x;
    worst = std::max(worst, std::abs(double(got) - want));
  }
  for (int k = -149; k <= 127; ++k) {
    ASSERT_EQ(detail::lodHalfLog2(std::ldexp(1.0f, k)), 0.5f * float(k)) << "2^" << k;
  }
  // Just below and above 1, where log2 crosses 0 (magnification against minification).
  EXPECT_LT(detail::lodHalfLog2(std::nextafter(1.0f, 0.0f)), 0.0f);
  EXPECT_GT(detail::lodHalfLog2(std::nextafter(1.0f, 2.0f)), 0.0f);
  EXPECT_EQ(detail::lodHalfLog2(0.0f), -INFINITY);
  EXPECT_EQ(detail::lodHalfLog2(INFINITY), INFINITY);
  EXPECT_TRUE(std::isnan(detail::lodHalfLog2(-1.0f)));
  EXPECT_TRUE(std::isnan(detail::lodHalfLog2(std::numeric_limits<float>::quiet_NaN())));
  RecordProperty("worst_abs_error", std::to_string(worst));
}

TEST(Sampler, ImplicitLodFromQuadDerivatives) {
  // A quad whose uv advances by 2^k texels per pixel in x (and 0 in y) has lambda = k exactly.
  Texture2D t = indexTexture(64, 64, true);
  Sampler s;
  for (int k = 0; k <= 4; ++k) {
    float du = float(1 << k) / 64.0f;
    glm::vec<2, simd::qfloat> uv(simd::qfloat(0.25f, 0.25f + du, 0.25f, 0.25f + du),
                                 simd::qfloat(0.2f));
    glm::vec<2, simd::qfloat> q = textureQueryLod(t, s, uv);
    EXPECT_EQ(q.y[0], float(k));
    EXPECT_EQ(q.x[3], float(k));
  }
  // The max-abs approximation differs from the exact rule on a diagonal footprint:
  // (1, 1) texels per pixel gives log2(sqrt 2) = 0.5 exactly, max-abs gives 0.
  glm::vec<2, simd::qfloat> uv(simd::qfloat(0.1f, 0.1f + 1.0f / 64, 0.1f, 0.1f + 1.0f / 64),
                               simd::qfloat(0.2f, 0.2f + 1.0f / 64, 0.2f, 0.2f + 1.0f / 64));
  EXPECT_NEAR(textureQueryLod(t, s, uv).y[0], 0.5f, 1e-6f);
  s.lodApproximation = LodApproximation::maxAbs;
  EXPECT_NEAR(textureQueryLod(t, s, uv).y[0], 0.0f, 1e-6f);
}

TEST(Sampler, SimdAndScalarPathsAgreeToTheBit) {
  // Run twice: with the AVX2 kernels (where the CPU has them) and with SSE2 only.
  const bool avx2 = detail::avx2Enabled();
  for (bool useAvx2 : {true, false}) {
    detail::setAvx2Enabled(useAvx2 && avx2);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> c(-2.0f, 3.0f), l(-2.0f, 9.0f);
    std::vector<uint8_t> px(37 * 23 * 4);
    for (auto& b : px) b = uint8_t(rng());
    for (bool srgb : {false, true}) {
      Texture2D npot = Texture2D::fromPixels(37, 23, 4, 1, px.data(), srgb);
      Texture2D pot = Texture2D::fromPixels(16, 32, 4, 1, px.data(), srgb);
      for (const Texture2D* t : {&npot, &pot}) {
        for (int mode = 0; mode < 5; ++mode) {
          for (MipmapMode mm : {MipmapMode::none, MipmapMode::nearest, MipmapMode::linear}) {
            Sampler s;
            s.addressModeU = AddressMode(mode);
            s.addressModeV = AddressMode((mode + 2) % 5);
            s.mipmapMode = mm;
            s.borderColor = glm::vec4(0.1f, 0.2f, 0.3f, 0.4f);
            for (int i = 0; i < 300; ++i) {
              float u[4], v[4];
              for (int k = 0; k < 4; ++k) {
                u[k] = c(rng);
                v[k] = c(rng);
              }
              float lod = l(rng);
              auto a = textureLod(
                  t[0], s, glm::vec<2, simd::qfloat>(simd::qfloat::load(u), simd::qfloat::load(v)),
                  simd::qfloat(lod));
              auto b = textureLod(
                  t[0], s,
                  glm::vec<2, scalar::qfloat>(scalar::qfloat::load(u), scalar::qfloat::load(v)),
                  scalar::qfloat(lod));
              for (int ch = 0; ch < 4; ++ch)
                for (int k = 0; k < 4; ++k)
                  ASSERT_EQ(std::bit_cast<uint32_t>(a[ch][k]), std::bit_cast<uint32_t>(b[ch][k]))
                      << "avx2 " << useAvx2;
            }
          }
        }
      }
    }
  }
  detail::setAvx2Enabled(avx2);
}

namespace {

using Q = simd::qfloat;
using S = scalar::qfloat;
using V2Q = glm::vec<2, Q>;
using V2S = glm::vec<2, S>;

template <class A, class B>
::testing::AssertionResult sameBits(const glm::vec<4, A>& a, const glm::vec<4, B>& b) {
  for (int ch = 0; ch < 4; ++ch)
    for (int k = 0; k < 4; ++k)
      if (std::bit_cast<uint32_t>(a[ch][k]) != std::bit_cast<uint32_t>(b[ch][k]))
        return ::testing::AssertionFailure()
               << "channel " << ch << " lane " << k << ": " << a[ch][k] << " vs " << b[ch][k];
  return ::testing::AssertionSuccess();
}

// A quad of (s, t) around (s0, t0) with per-pixel steps (dx, dy) plus a small per-lane jitter, so
// that per-pixel derivatives differ between lanes.
struct QuadUV {
  float u[4], v[4];
};
QuadUV randomQuad(std::mt19937& rng) {
  std::uniform_real_distribution<float> pos(-1.5f, 2.5f), sgn(-1.0f, 1.0f), lg(-9.0f, -1.0f);
  QuadUV q;
  const float s0 = pos(rng), t0 = pos(rng);
  const float ax = std::exp2(lg(rng)) * sgn(rng), bx = std::exp2(lg(rng)) * sgn(rng);
  const float ay = std::exp2(lg(rng)) * sgn(rng), by = std::exp2(lg(rng)) * sgn(rng);
  for (int k = 0; k < 4; ++k) {
    const float fx = float(k & 1), fy = float(k >> 1), j = 1.0f + 0.05f * sgn(rng);
    q.u[k] = s0 + (fx * ax + fy * ay) * j;
    q.v[k] = t0 + (fx * bx + fy * by) * j;
  }
  return q;
}

// A float texture whose every texel of level l is (l, l, l, 1).
Texture2D levelValueTexture(int w, int h) {
  std::vector<std::vector<glm::vec4>> levels;
  for (int l = 0; l < fullMipCount(w, h); ++l) {
    const int lw = std::max(1, w >> l), lh = std::max(1, h >> l);
    levels.emplace_back(size_t(lw) * size_t(lh), glm::vec4(float(l), float(l), float(l), 1.0f));
  }
  return Texture2D::fromLevels(Format::rgba32Float, levels, w, h);
}

// A w x h float texture with texel (x, y) = (x, y, 0, 1), one level.
Texture2D coordTexture(int w, int h) {
  std::vector<glm::vec4> px;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px.push_back(glm::vec4(float(x), float(y), 0.0f, 1.0f));
  return Texture2D::fromLevels(Format::rgba32Float, {px}, w, h);
}

}  // namespace

TEST(Sampler, LevelHintNeverChangesTheResult) {
  // sample2DHinted starts filtering on a guessed level before lambda is known and keeps the
  // result only when it is sample2D's own computation. Any guess, right or wrong, must give
  // sample2D's bits: lambdas on integers, between levels, beyond the last level, below 0, NaN;
  // with and without mip fraction snapping; on a power-of-two repeat texture (the fast path) and on
  // textures it must decline (NPOT, clamp).
  const bool avx2 = detail::avx2Enabled();
  std::mt19937 rng(23);
  std::vector<uint8_t> px(64 * 64 * 4);
  for (auto& b : px) b = uint8_t(rng());
  Texture2D pot = Texture2D::fromPixels(64, 32, 4, 1, px.data(), false);
  Texture2D npot = Texture2D::fromPixels(37, 23, 4, 1, px.data(), false);
  std::uniform_real_distribution<float> c(-2.0f, 3.0f), frac(0.0f, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  int fastKept = 0;
  for (bool useAvx2 : {true, false}) {
    detail::setAvx2Enabled(useAvx2 && avx2);
    for (const Texture2D* t : {&pot, &npot}) {
      for (int bits : {0, 4}) {
        for (AddressMode wrap : {AddressMode::repeat, AddressMode::clampToEdge}) {
          Sampler s;
          s.addressModeU = s.addressModeV = wrap;
          s.mipmapPrecisionBits = bits;
          const int q = t->levels() - 1;
          std::vector<float> lambdas = {
              -3.0f, 0.0f, 0.5f, 1.0f, float(q) - 1.0f, float(q), float(q) + 2.0f, nan};
          for (int i = 0; i < 20; ++i) lambdas.push_back(float(q + 1) * frac(rng) - 0.5f);
          for (float lambda : lambdas) {
            for (int hint = -2; hint <= q + 2; ++hint) {
              float u[4], v[4];
              for (int k = 0; k < 4; ++k) u[k] = c(rng), v[k] = c(rng);
              const Q lq(lambda);
              auto a =
                  detail::sample2DHinted(*t, s, Q::load(u), Q::load(v), lq, glm::ivec2(0), hint);
              auto b = detail::sample2D(*t, s, Q::load(u), Q::load(v), lq);
              auto r = detail::sample2D(*t, s, S::load(u), S::load(v), S(lambda));
              ASSERT_TRUE(sameBits(a, b)) << "lambda " << lambda << " hint " << hint;
              ASSERT_TRUE(sameBits(a, r)) << "lambda " << lambda << " hint " << hint;
              const float d = std::isnan(lambda) ? 0.0f : std::clamp(lambda, 0.0f, float(q));
              fastKept += useAvx2 && avx2 && t == &pot && wrap == AddressMode::repeat &&
                          bits == 0 && int(d) == hint && d < float(q);
            }
          }
        }
      }
    }
  }
  detail::setAvx2Enabled(avx2);
  // Lambdas of the same quad in different lanes take sample2D as well.
  Sampler s;
  float u[4] = {0.1f, 0.2f, 0.3f, 0.4f}, v[4] = {0.5f, 0.6f, 0.7f, 0.8f},
        l[4] = {1.2f, 1.2f, 1.2f, 2.7f};
  EXPECT_TRUE(
      sameBits(detail::sample2DHinted(pot, s, Q::load(u), Q::load(v), Q::load(l), glm::ivec2(0), 1),
               detail::sample2D(pot, s, S::load(u), S::load(v), S::load(l))));
  if (avx2) {
    EXPECT_GT(fastKept, 15);  // right guesses (the kept fast path) were among them
  }
}

TEST(Sampler, NewFeaturesSimdAndScalarAgreeToTheBit) {
  // Anisotropic filtering (implicit per-quad and per-pixel LOD, textureGrad), offsets, sub-texel
  // and mip-fraction quantization, gather: SIMD lanes (with and without AVX2) against the
  // scalar reference lanes.
  const bool avx2 = detail::avx2Enabled();
  std::mt19937 rng(23);
  std::vector<uint8_t> px(64 * 64 * 4);
  for (auto& b : px) b = uint8_t(rng());
  const Texture2D pot = Texture2D::fromPixels(64, 32, 4, 1, px.data(), false);
  const Texture2D npot = Texture2D::fromPixels(37, 23, 4, 1, px.data(), false);
  const Texture2D srgb = Texture2D::fromPixels(32, 32, 4, 1, px.data(), true);
  std::uniform_int_distribution<int> offs(-8, 7), comp(0, 3), bitsPick(0, 2);
  std::uniform_real_distribution<float> lodD(-1.0f, 7.0f);
  int lookups = 0;
  for (bool useAvx2 : {true, false}) {
    detail::setAvx2Enabled(useAvx2 && avx2);
    for (const Texture2D* t : {&pot, &npot, &srgb}) {
      for (int config = 0; config < 24; ++config) {
        Sampler s;
        s.mipmapMode = MipmapMode(config % 3);
        s.addressModeU = AddressMode((config / 3) % 5);
        s.addressModeV = AddressMode((config / 3 + config / 12) % 5);  // configs 0..2: repeat
        s.lodDerivatives = config & 1 ? LodDerivatives::perPixel : LodDerivatives::perQuad;
        s.maxAnisotropy = (config / 2) % 3 == 0 ? 1.0f : ((config / 2) % 3 == 1 ? 8.0f : 16.0f);
        s.anisotropyLod = config % 5 == 0 ? AnisotropyLod::sampleCount : AnisotropyLod::ratio;
        if (config % 7 == 3) s.lodApproximation = LodApproximation::maxAbs;
        s.borderColor = glm::vec4(0.1f, 0.2f, 0.3f, 0.4f);
        const int bitsChoice[3] = {0, 8, 4};
        for (int i = 0; i < 120; ++i) {
          s.subTexelPrecisionBits = bitsChoice[bitsPick(rng)];
          s.mipmapPrecisionBits = bitsChoice[bitsPick(rng)];
          const QuadUV q = randomQuad(rng);
          const V2Q uq{Q::load(q.u), Q::load(q.v)};
          const V2S us{S::load(q.u), S::load(q.v)};
          const glm::ivec2 off(offs(rng), offs(rng));
          ASSERT_TRUE(sameBits(texture(*t, s, uq), texture(*t, s, us))) << config << " " << i;
          ASSERT_TRUE(
              sameBits(textureOffset(*t, s, uq, off, 0.5f), textureOffset(*t, s, us, off, 0.5f)));
          const QuadUV d1 = randomQuad(rng), d2 = randomQuad(rng);
          const V2Q gxq{Q::load(d1.u) - Q(d1.u[0]), Q::load(d1.v) - Q(d1.v[0])};
          const V2Q gyq{Q::load(d2.u) - Q(d2.u[0]), Q::load(d2.v) - Q(d2.v[0])};
          const V2S gxs{S::load(d1.u) - S(d1.u[0]), S::load(d1.v) - S(d1.v[0])};
          const V2S gys{S::load(d2.u) - S(d2.u[0]), S::load(d2.v) - S(d2.v[0])};
          ASSERT_TRUE(sameBits(textureGrad(*t, s, uq, gxq, gyq), textureGrad(*t, s, us, gxs, gys)));
          ASSERT_TRUE(sameBits(textureGradOffset(*t, s, uq, gxq, gyq, off),
                               textureGradOffset(*t, s, us, gxs, gys, off)));
          const float lod = lodD(rng);
          ASSERT_TRUE(sameBits(textureLodOffset(*t, s, uq, Q(lod), off),
                               textureLodOffset(*t, s, us, S(lod), off)));
          ASSERT_TRUE(sameBits(textureLod(*t, s, uq, Q(lod)), textureLod(*t, s, us, S(lod))));
          const int c = comp(rng);
          ASSERT_TRUE(sameBits(textureGatherOffset(*t, s, uq, off, c),
                               textureGatherOffset(*t, s, us, off, c)));
          const auto qq = textureQueryLod(*t, s, uq);
          const auto qs = textureQueryLod(*t, s, us);
          for (int k = 0; k < 4; ++k) {
            ASSERT_EQ(std::bit_cast<uint32_t>(qq.x[k]), std::bit_cast<uint32_t>(qs.x[k]));
            ASSERT_EQ(std::bit_cast<uint32_t>(qq.y[k]), std::bit_cast<uint32_t>(qs.y[k]));
          }
          lookups += 7;
        }
      }
    }
  }
  detail::setAvx2Enabled(avx2);
  EXPECT_GT(lookups, 100000);
}

TEST(Sampler, GatherOrderAndOffsets) {
  // 4x4 index texture: texel (x, y) = (16 x, 16 y, 60 l, 255) / 255. (s, t) = (0.4375, 0.8125):
  // u - 0.5 = 1.25, v - 0.5 = 2.75, so i0 = 1, i1 = 2, j0 = 2, j1 = 3.
  Texture2D t = indexTexture(4, 4, true);
  Sampler s;
  const V2Q uv{Q(0.4375f), Q(0.8125f)};
  auto codes = [](const glm::vec<4, Q>& g) {
    return glm::vec4(code(g.x[0]), code(g.y[0]), code(g.z[0]), code(g.w[0]));
  };
  // The spec's order: (i0, j1), (i1, j1), (i1, j0), (i0, j0).
  EXPECT_EQ(codes(textureGather(t, s, uv, 0)), glm::vec4(1, 2, 2, 1));
  EXPECT_EQ(codes(textureGather(t, s, uv, 1)), glm::vec4(3, 3, 2, 2));
  // Level 0 whatever the sampler says about LOD; alpha is 1.
  s.minLod = 2.0f;
  EXPECT_EQ(textureGather(t, s, uv, 2).x[0], 0.0f);
  EXPECT_EQ(textureGather(t, s, uv, 3).w[0], 1.0f);
  s.minLod = 0.0f;
  // An offset moves the footprint: (-1, 1) gives i = 0, 1 and j = 3, 4 (4 wraps to 0 with repeat,
  // clamps to 3 with clampToEdge, is the border outside).
  EXPECT_EQ(codes(textureGatherOffset(t, s, uv, glm::ivec2(-1, 1), 0)), glm::vec4(0, 1, 1, 0));
  EXPECT_EQ(codes(textureGatherOffset(t, s, uv, glm::ivec2(-1, 1), 1)), glm::vec4(0, 0, 3, 3));
  s.addressModeV = AddressMode::clampToEdge;
  EXPECT_EQ(codes(textureGatherOffset(t, s, uv, glm::ivec2(-1, 1), 1)), glm::vec4(3, 3, 3, 3));
  s.addressModeV = AddressMode::clampToBorder;
  s.borderColor = glm::vec4(0.5f, 0.25f, 0.0f, 1.0f);
  const auto b = textureGatherOffset(t, s, uv, glm::ivec2(-1, 1), 1);
  EXPECT_EQ(b.x[0], 0.25f);
  EXPECT_EQ(b.y[0], 0.25f);
  EXPECT_EQ(code(b.z[0]), 3.0f);
  EXPECT_EQ(code(b.w[0]), 3.0f);
  // ConstOffsets: texel k at (i0, j0) + offsets[k] = (1, 2) + offsets[k].
  s.addressModeV = AddressMode::repeat;
  const std::array<glm::ivec2, 4> four = {glm::ivec2(0, 0), glm::ivec2(2, 0), glm::ivec2(-1, -2),
                                          glm::ivec2(1, 1)};
  EXPECT_EQ(codes(textureGatherOffsets(t, s, uv, four, 0)), glm::vec4(1, 3, 0, 2));
  EXPECT_EQ(codes(textureGatherOffsets(t, s, uv, four, 1)), glm::vec4(2, 2, 0, 3));
  // Negative coordinates: s = -0.0625 -> u - 0.5 = -0.75: i0 = -1 (texel 3), i1 = 0.
  const V2Q neg{Q(-0.0625f), Q(0.375f)};
  EXPECT_EQ(codes(textureGather(t, s, neg, 0)), glm::vec4(3, 0, 0, 3));
  // sRGB texels are decoded: gather returns the linear values filtering would use.
  const uint8_t px[16] = {0, 0, 0, 255, 128, 128, 128, 255, 255, 255, 255, 128, 64, 64, 64, 0};
  Texture2D st = Texture2D::fromPixels(2, 2, 4, 1, px, true, false);
  Sampler cs;
  cs.addressModeU = cs.addressModeV = AddressMode::clampToEdge;
  // Texels: (0, 0) = 0, (1, 0) = 128, (0, 1) = 255 (alpha 128), (1, 1) = 64 (alpha 0).
  const auto g = textureGather(st, cs, V2Q{Q(0.5f), Q(0.5f)}, 0);
  EXPECT_EQ(g.x[0], srgb8ToLinear(255));                           // (i0, j1) = (0, 1)
  EXPECT_EQ(g.y[0], srgb8ToLinear(64));                            // (1, 1)
  EXPECT_EQ(g.z[0], srgb8ToLinear(128));                           // (1, 0)
  EXPECT_EQ(g.w[0], srgb8ToLinear(0));                             // (0, 0)
  const auto a = textureGather(st, cs, V2Q{Q(0.5f), Q(0.5f)}, 3);  // alpha stays linear
  EXPECT_EQ(glm::vec4(a.x[0], a.y[0], a.z[0], a.w[0]),
            glm::vec4(128.0f / 255.0f, 0.0f, 1.0f, 1.0f));
}

TEST(Sampler, TexelOffsets) {
  Texture2D t = indexTexture(5, 3, false);  // NPOT
  Sampler s;
  s.magFilter = s.minFilter = Filter::nearest;
  s.mipmapMode = MipmapMode::none;
  auto at = [&](float u, glm::ivec2 off) {
    return code(textureLodOffset(t, s, V2Q{Q(u), Q(0.5f)}, Q(0.0f), off).x[0]);
  };
  EXPECT_EQ(at(0.1f, {0, 0}), 0.0f);
  EXPECT_EQ(at(0.1f, {2, 0}), 2.0f);
  EXPECT_EQ(at(0.1f, {-1, 0}), 4.0f);  // repeat: texel -1 is 4
  s.addressModeU = AddressMode::clampToEdge;
  EXPECT_EQ(at(0.1f, {-1, 0}), 0.0f);
  EXPECT_EQ(at(0.9f, {7, 0}), 4.0f);
  // Linear: u - 0.5 = 1.25 on a 4-wide texture, plus 1 texel: 0.75 * texel 2 + 0.25 * texel 3.
  Texture2D l = indexTexture(4, 4, true);
  Sampler ls;
  ls.mipmapMode = MipmapMode::nearest;
  const V2Q uv{Q(0.4375f), Q(0.4375f)};
  const auto c = textureLodOffset(l, ls, uv, Q(0.0f), glm::ivec2(1, -1));
  EXPECT_NEAR(code(c.x[0]), 2.25f, 1e-5f);
  EXPECT_NEAR(code(c.y[0]), 0.25f, 1e-5f);
  // The same as moving the coordinate by offset / size (exact here).
  const auto moved = textureLod(l, ls, V2Q{Q(0.4375f + 0.25f), Q(0.4375f - 0.25f)}, Q(0.0f));
  EXPECT_TRUE(sameBits(c, moved));
  // The offset is in texels of the level read: at level 1 (2x2), s = 0.25 is texel 0's centre,
  // and offset 1 reads texel 1 of that level.
  const auto l1 = textureLodOffset(l, ls, V2Q{Q(0.25f), Q(0.25f)}, Q(1.0f), glm::ivec2(1, 0));
  EXPECT_NEAR(code(l1.x[0]), 1.0f, 1e-5f);
  EXPECT_NEAR(l1.z[0] * 255.0f / 60.0f, 1.0f, 1e-5f);
  // texelFetchOffset: P + offset, outside the level gives 0.
  using I = simd::qint;
  const auto f = texelFetchOffset<Q>(l, I(1), I(1), 0, glm::ivec2(2, 1));
  EXPECT_EQ(code(f.x[0]), 3.0f);
  EXPECT_EQ(code(f.y[0]), 2.0f);
  EXPECT_EQ(texelFetchOffset<Q>(l, I(1), I(1), 0, glm::ivec2(3, 0)).w[0], 0.0f);
  // textureOffset (implicit LOD) equals textureGradOffset with the quad's derivatives.
  const float du = 1.0f / 4.0f;
  const V2Q quad{Q(0.3f, 0.3f + du, 0.3f, 0.3f + du), Q(0.6f, 0.6f, 0.6f + du, 0.6f + du)};
  const V2Q gx{Q(du), Q(0.0f)}, gy{Q(0.0f), Q(du)};
  EXPECT_TRUE(sameBits(textureOffset(l, ls, quad, glm::ivec2(-2, 3)),
                       textureGradOffset(l, ls, quad, gx, gy, glm::ivec2(-2, 3))));
}

TEST(Sampler, TexelOffsets3D) {
  // 4x4x4 float volume, texel (x, y, z) = (x, y, z, 1).
  std::vector<glm::vec4> px;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) px.push_back(glm::vec4(float(x), float(y), float(z), 1.0f));
  const Texture3D vol = Texture3D::fromLevels(Format::rgba32Float, {px}, 4, 4, 4);
  Sampler3D s;
  s.sampler.magFilter = s.sampler.minFilter = Filter::nearest;
  s.sampler.mipmapMode = MipmapMode::none;
  using V3 = glm::vec<3, Q>;
  const V3 p{Q(0.375f), Q(0.375f), Q(0.375f)};  // texel (1, 1, 1)'s centre
  auto n = textureLodOffset(vol, s, p, Q(0.0f), glm::ivec3(1, -1, 2));
  EXPECT_EQ(glm::vec3(n.x[0], n.y[0], n.z[0]), glm::vec3(2, 0, 3));
  n = textureLodOffset(vol, s, p, Q(0.0f), glm::ivec3(-2, 0, 0));  // repeat: -1 -> 3
  EXPECT_EQ(n.x[0], 3.0f);
  // Linear: the same as moving P by offset / size (exact here); implicit LOD and explicit
  // derivatives take the offset too.
  s.sampler.magFilter = s.sampler.minFilter = Filter::linear;
  const V3 q{Q(0.4f), Q(0.45f), Q(0.3f)};
  const auto a = textureLodOffset(vol, s, q, Q(0.0f), glm::ivec3(1, 0, -1));
  const auto b = textureLod(vol, s, V3{Q(0.4f + 0.25f), Q(0.45f), Q(0.3f - 0.25f)}, Q(0.0f));
  EXPECT_NEAR(a.x[0], b.x[0], 1e-6f);
  EXPECT_NEAR(a.z[0], b.z[0], 1e-6f);
  EXPECT_NEAR(a.x[0], 0.4f * 4.0f - 0.5f + 1.0f, 1e-5f);
  const V3 zero{Q(0.0f), Q(0.0f), Q(0.0f)};
  EXPECT_TRUE(sameBits(textureOffset(vol, s, q, glm::ivec3(1, 0, -1)),
                       textureGradOffset(vol, s, q, zero, zero, glm::ivec3(1, 0, -1))));
  using I = simd::qint;
  const auto f = texelFetchOffset<Q>(vol, I(1), I(2), I(0), 0, glm::ivec3(1, 1, 3));
  EXPECT_EQ(glm::vec3(f.x[0], f.y[0], f.z[0]), glm::vec3(2, 3, 3));
  EXPECT_EQ(texelFetchOffset<Q>(vol, I(1), I(2), I(0), 0, glm::ivec3(0, 0, 4)).w[0], 0.0f);
}

TEST(Sampler, SubTexelAndMipPrecisionBits) {
  // A 2x1 float texture (0 and 1), clamp to edge: linear filtering returns the weight alpha of
  // texel 1 itself, u - 0.5 = 2 s - 0.5.
  const std::vector<glm::vec4> px = {glm::vec4(0.0f), glm::vec4(1.0f)};
  const Texture2D t = Texture2D::fromLevels(Format::rgba32Float, {px}, 2, 1);
  Sampler s;
  s.mipmapMode = MipmapMode::none;
  s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
  auto alpha = [&](float sc) { return textureLod(t, s, V2Q{Q(sc), Q(0.5f)}, Q(0.0f)).x[0]; };
  // Full float by default: alpha = 0.1 (s = 0.3: 0.6 - 0.5, rounded as float computes it).
  EXPECT_EQ(alpha(0.3f), 0.3f * 2.0f - 0.5f);
  // 8 bits: u - 0.5 = 0.1 snaps to 26 / 256 (25.6 rounds up), so alpha = 0.1015625.
  s.subTexelPrecisionBits = 8;
  EXPECT_EQ(alpha(0.3f), 26.0f / 256.0f);
  // Every weight is a multiple of 1/256, within half a step of the float one, on both lane types.
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(0.25f, 0.75f);
  for (int i = 0; i < 1000; ++i) {
    const float sc = d(rng);
    const float a = alpha(sc);
    EXPECT_EQ(a * 256.0f, std::floor(a * 256.0f)) << sc;
    EXPECT_EQ(a, textureLod(t, s, V2S{S(sc), S(0.5f)}, S(0.0f)).x[0]);
    EXPECT_NEAR(a, 2.0f * sc - 0.5f, 0.5f / 256.0f + 1e-7f);
  }
  // 4 bits: 0.1 * 16 = 1.6 -> 2 / 16.
  s.subTexelPrecisionBits = 4;
  EXPECT_EQ(alpha(0.3f), 2.0f / 16.0f);
  // Nearest filtering is not affected: s = 0.4999 (u = 0.9998) stays in texel 0.
  s.magFilter = Filter::nearest;
  EXPECT_EQ(alpha(0.4999f), 0.0f);
  // In 2D the weights of both axes are products of multiples of 1/256: an 8-bit RGBA texture
  // (codes 0 and 255) gives results whose code is a multiple of 255 / 65536.
  const Texture2D r = levelValueTexture(16, 16);
  Sampler m;
  m.mipmapPrecisionBits = 8;
  // d = 1.3 -> 332.8 / 256 -> 333 / 256: level 1 with weight 1 - 77/256, level 2 with 77/256.
  EXPECT_EQ(textureLod(r, m, V2Q{Q(0.3f), Q(0.7f)}, Q(1.3f)).x[0], 333.0f / 256.0f);
  EXPECT_EQ(textureLod(r, m, V2S{S(0.3f), S(0.7f)}, S(1.3f)).x[0], 333.0f / 256.0f);
  // textureQueryLod's x reports the snapped d, y the unsnapped lambda'.
  const auto q = detail::queryLod(m, Q(1.3f), r.levels());
  EXPECT_EQ(q.x[0], 333.0f / 256.0f);
  EXPECT_EQ(q.y[0], 1.3f);
  m.mipmapPrecisionBits = 0;
  EXPECT_NEAR(textureLod(r, m, V2Q{Q(0.3f), Q(0.7f)}, Q(1.3f)).x[0], 1.3f, 1e-6f);
  // Nearest mipmapping is not snapped: d = 0.5 + 1/1024 still selects level 1.
  m.mipmapPrecisionBits = 8;
  m.mipmapMode = MipmapMode::nearest;
  EXPECT_EQ(textureLod(r, m, V2Q{Q(0.3f), Q(0.7f)}, Q(0.5f + 1.0f / 1024.0f)).x[0], 1.0f);
}

TEST(Sampler, PrecisionBitsApplyToCubeAnd3D) {
  // The same snap in the cube and 3D kernels (one face / one slice with texel values x = 0, 1).
  Sampler s;
  s.mipmapMode = MipmapMode::none;
  s.subTexelPrecisionBits = 8;
  std::array<std::vector<std::vector<glm::vec4>>, 6> faces;
  for (auto& f : faces) f = {{glm::vec4(0.0f), glm::vec4(1.0f), glm::vec4(0.0f), glm::vec4(1.0f)}};
  const TextureCube cube = TextureCube::fromLevels(Format::rgba32Float, faces, 2);
  // +Z face, s_face = 0.5 * 0.1 + 0.5 = 0.55: u - 0.5 = 0.6 -> 153.6 / 256 -> 154 / 256.
  const glm::vec<3, Q> dir{Q(0.1f), Q(0.0f), Q(1.0f)};
  EXPECT_EQ(textureLod(cube, s, dir, Q(0.0f)).x[0], 154.0f / 256.0f);
  const Texture3D vol =
      Texture3D::fromLevels(Format::rgba32Float, {{glm::vec4(0.0f), glm::vec4(1.0f)}}, 2, 1, 1);
  Sampler3D s3;
  s3.sampler = s;
  s3.addressModeW = AddressMode::clampToEdge;
  s3.sampler.addressModeU = s3.sampler.addressModeV = AddressMode::clampToEdge;
  EXPECT_EQ(textureLod(vol, s3, glm::vec<3, Q>{Q(0.3f), Q(0.5f), Q(0.5f)}, Q(0.0f)).x[0],
            26.0f / 256.0f);
}

TEST(Sampler, AnisotropicSamplePattern) {
  // A 64x4 float texture with texel (x, y) = (x, y): nearest filtering reads back where each of
  // the N samples landed. Derivatives of 8 texels per pixel in x and 1 in y give eta = 8, N = 8
  // samples along x at u + (i / 9 - 1/2) * 8 texels, lambda = log2(8 / 8) = 0 (magnified).
  const Texture2D t = coordTexture(64, 4);
  Sampler s;
  s.magFilter = s.minFilter = Filter::nearest;
  s.mipmapMode = MipmapMode::none;
  s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
  s.maxAnisotropy = 16.0f;
  auto meanOfSamples = [](double u0, double step, int n) {
    double sum = 0.0;
    for (int i = 1; i <= n; ++i) {
      const double u = u0 + (double(i) / double(n + 1) - 0.5) * step;
      EXPECT_GT(std::abs(u - std::round(u)), 1e-3);  // no sample near a texel edge
      sum += std::floor(u);
    }
    return sum / n;
  };
  const float s0 = 32.3f / 64.0f, t0 = 2.3f / 4.0f;
  const V2Q uv{Q(s0), Q(t0)};
  auto grad = [&](float dudx, float dvdy) {
    return textureGrad(t, s, uv, V2Q{Q(dudx / 64.0f), Q(0.0f)}, V2Q{Q(0.0f), Q(dvdy / 4.0f)});
  };
  auto r = grad(8.0f, 1.0f);
  EXPECT_NEAR(r.x[0], meanOfSamples(32.3, 8.0, 8), 1e-6);  // 31.75
  EXPECT_NEAR(r.x[0], 31.75f, 1e-6f);
  EXPECT_EQ(r.y[0], 2.0f);  // every sample in row 2
  // 3 texels: N = 3 at -0.75, 0, +0.75 texels: 31.55, 32.3, 33.05.
  r = grad(3.0f, 1.0f);
  EXPECT_NEAR(r.x[0], meanOfSamples(32.3, 3.0, 3), 1e-6);
  EXPECT_NEAR(r.x[0], (31.0f + 32.0f + 33.0f) / 3.0f, 1e-6f);
  // maxAnisotropy 4 clamps eta to 4: N = 4 samples over the 8-texel footprint.
  s.maxAnisotropy = 4.0f;
  r = grad(8.0f, 1.0f);
  EXPECT_NEAR(r.x[0], meanOfSamples(32.3, 8.0, 4), 1e-6);
  // Off (1): one sample at u.
  s.maxAnisotropy = 1.0f;
  EXPECT_EQ(grad(8.0f, 1.0f).x[0], 32.0f);
  // Along y: a tall texture, footprint 6.5 texels in y (N = 7), 1 in x.
  const Texture2D tall = coordTexture(4, 64);
  s.maxAnisotropy = 16.0f;
  const auto ry = textureGrad(tall, s, V2Q{Q(2.3f / 4.0f), Q(20.6f / 64.0f)},
                              V2Q{Q(1.0f / 4.0f), Q(0.0f)}, V2Q{Q(0.0f), Q(6.5f / 64.0f)});
  EXPECT_NEAR(ry.y[0], meanOfSamples(20.6, 6.5, 7), 1e-5);
  EXPECT_EQ(ry.x[0], 2.0f);
  // Anisotropic filtering averages the N isotropic lookups: with linear filtering of a linear
  // ramp (texel centres x + 0.5 hold x), the mean of symmetric samples is the centre value.
  Sampler lin;
  lin.mipmapMode = MipmapMode::none;
  lin.addressModeU = lin.addressModeV = AddressMode::clampToEdge;
  lin.maxAnisotropy = 16.0f;
  const auto rl = textureGrad(t, lin, uv, V2Q{Q(8.0f / 64.0f), Q(0.0f)}, V2Q{Q(0.0f), Q(0.25f)});
  EXPECT_NEAR(rl.x[0], 32.3f - 0.5f, 1e-5f);
}

TEST(Sampler, QueryLodYIsLambdaPrimeBeforeTheClamp) {
  // GLSL: y is lambda' after the sampler's bias, before clamping to [minLod, maxLod]; x is the
  // clamped level that would be accessed.
  Texture2D t = indexTexture(64, 64, true);
  Sampler s;
  const float du = 8.0f / 64.0f;  // 8 texels per pixel: lambda_base = 3
  const V2Q uv{Q(0.25f, 0.25f + du, 0.25f, 0.25f + du), Q(0.2f)};
  s.maxLod = 1.0f;
  auto q = textureQueryLod(t, s, uv);
  EXPECT_EQ(q.y[0], 3.0f);
  EXPECT_EQ(q.x[0], 1.0f);
  s.maxLod = 1000.0f;
  s.minLod = 4.5f;
  q = textureQueryLod(t, s, uv);
  EXPECT_EQ(q.y[0], 3.0f);
  EXPECT_EQ(q.x[0], 4.5f);
  s.minLod = 0.0f;
  s.mipLodBias = 1.25f;
  q = textureQueryLod(t, s, uv);
  EXPECT_EQ(q.y[0], 4.25f);
  EXPECT_EQ(q.x[0], 4.25f);
  s.mipmapMode = MipmapMode::nearest;
  EXPECT_EQ(textureQueryLod(t, s, uv).x[0], 4.0f);
  s.mipLodBias = 30.0f;  // the bias clamps to 16 (maxSamplerLodBias), lambda' = 19, x = level 6
  q = textureQueryLod(t, s, uv);
  EXPECT_EQ(q.y[0], 19.0f);
  EXPECT_EQ(q.x[0], 6.0f);
  // Anisotropic: lambda_base = log2(rho_max / eta). A line (dv/dy = 0) takes eta = 16:
  // log2(8 / 16) = -1; 8 x 1 texels gives eta = 8 and log2(8 / 8) = 0.
  s = Sampler{};
  s.maxAnisotropy = 16.0f;
  q = textureQueryLod(t, s, uv);
  EXPECT_EQ(q.y[0], -1.0f);
  const V2Q uv2{Q(0.25f, 0.25f + du, 0.25f, 0.25f + du),
                Q(0.2f, 0.2f, 0.2f + 1.0f / 64.0f, 0.2f + 1.0f / 64.0f)};
  q = textureQueryLod(t, s, uv2);
  EXPECT_EQ(q.y[0], 0.0f);
  EXPECT_EQ(q.x[0], 0.0f);
}

TEST(SamplerMipFilter, AreaAveragesOddSizesExactly) {
  // 5x2 float texture, rows identical, values 0 1 2 3 4: level 1 is 2x1. Area averaging: texel 0
  // covers [0, 2.5): (0 + 1 + 0.5 * 2) / 2.5 = 0.8; texel 1 covers [2.5, 5): (0.5 * 2 + 3 + 4) /
  // 2.5 = 3.2. Level 2 (1x1) = (0.8 + 3.2) / 2 = 2. The box filter drops column 4: 0.5, 2.5.
  std::vector<float> px;
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 5; ++x) px.push_back(float(x));
  Texture2D box = Texture2D::fromPixels(5, 2, 1, 4, px.data(), false);
  Texture2D area = Texture2D::fromPixels(5, 2, 1, 4, px.data(), false, true, MipFilter::area);
  ASSERT_EQ(area.levels(), 3);
  EXPECT_EQ(area.width(1), 2);
  EXPECT_EQ(area.height(1), 1);
  EXPECT_FLOAT_EQ(area.texel(1, 0, 0).x, 0.8f);
  EXPECT_FLOAT_EQ(area.texel(1, 1, 0).x, 3.2f);
  EXPECT_FLOAT_EQ(area.texel(2, 0, 0).x, 2.0f);
  EXPECT_FLOAT_EQ(box.texel(1, 0, 0).x, 0.5f);
  EXPECT_FLOAT_EQ(box.texel(1, 1, 0).x, 2.5f);
  // 3 -> 1: the mean of all three (box: the first two).
  const float three[3] = {0.0f, 0.3f, 0.9f};
  EXPECT_FLOAT_EQ(
      Texture2D::fromPixels(3, 1, 1, 4, three, false, true, MipFilter::area).texel(1, 0, 0).x,
      0.4f);
  // Even sizes: the same weights as the box filter.
  std::mt19937 rng(9);
  std::vector<uint8_t> img(16 * 8 * 4);
  for (auto& b : img) b = uint8_t(rng());
  Texture2D b8 = Texture2D::fromPixels(16, 8, 4, 1, img.data(), true);
  Texture2D a8 = Texture2D::fromPixels(16, 8, 4, 1, img.data(), true, true, MipFilter::area);
  for (int l = 1; l < b8.levels(); ++l)
    for (int y = 0; y < b8.height(l); ++y)
      for (int x = 0; x < b8.width(l); ++x)
        for (int c = 0; c < 4; ++c)
          EXPECT_NEAR(a8.texel(l, x, y)[c], b8.texel(l, x, y)[c], 1e-6f)
              << l << " " << x << " " << y;
}

TEST(SamplerMipFilter, Lanczos3Weights) {
  // A 32x1 impulse at texel 16: level 1 texel 8 (centre 17 in level-0 texels) weighs texel 16 at
  // t = (16.5 - 17) / 2 = -0.25 new texels, normalized by the sum over t = +-0.25, ..., +-2.75.
  auto L = [](double t) {
    if (t == 0.0) return 1.0;
    const double x = 3.14159265358979323846 * t;
    return 3.0 * std::sin(x) * std::sin(x / 3.0) / (x * x);
  };
  double sum = 0.0;
  for (int k = 0; k < 6; ++k) sum += 2.0 * L(0.25 + 0.5 * k);
  std::vector<float> px(32, 0.0f);
  px[16] = 1.0f;
  Texture2D t = Texture2D::fromPixels(32, 1, 1, 4, px.data(), false, true, MipFilter::lanczos3);
  EXPECT_NEAR(t.texel(1, 8, 0).x, L(-0.25) / sum, 1e-7);
  EXPECT_NEAR(t.texel(1, 7, 0).x, L(0.75) / sum, 1e-7);   // texel 16 seen from centre 15
  EXPECT_NEAR(t.texel(1, 9, 0).x, L(-1.25) / sum, 1e-7);  // a negative lobe
  EXPECT_LT(t.texel(1, 9, 0).x, 0.0f);
  // Weights sum to 1 (a constant stays constant, edges included) and a linear ramp stays linear
  // away from the clamped edges (a symmetric kernel).
  std::vector<float> ramp(64), flat(64, 0.375f);
  for (int x = 0; x < 64; ++x) ramp[size_t(x)] = float(x);
  Texture2D r = Texture2D::fromPixels(64, 1, 1, 4, ramp.data(), false, true, MipFilter::lanczos3);
  Texture2D f = Texture2D::fromPixels(64, 1, 1, 4, flat.data(), false, true, MipFilter::lanczos3);
  for (int x = 0; x < 32; ++x) EXPECT_NEAR(f.texel(1, x, 0).x, 0.375f, 1e-6f);
  for (int x = 3; x < 29; ++x) EXPECT_NEAR(r.texel(1, x, 0).x, 2.0f * x + 0.5f, 1e-4f) << x;
  // Byte formats clamp the ringing to 0..1.
  std::vector<uint8_t> edge(16 * 4, 0);
  for (int x = 8; x < 16; ++x) edge[size_t(x) * 4] = 255;
  Texture2D e = Texture2D::fromPixels(16, 1, 4, 1, edge.data(), false, true, MipFilter::lanczos3);
  EXPECT_EQ(e.texel(1, 0, 0).x, 0.0f);
  EXPECT_EQ(e.texel(1, 7, 0).x, 1.0f);
  EXPECT_GT(e.texel(1, 4, 0).x, 0.5f);
}

TEST(Texture, BoxMipmapsAverageInLinearSpace) {
  // A 2x2 sRGB texture of black and white texels: the 1x1 level is linear 0.5 -> code 188.
  const uint8_t px[16] = {0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255};
  Texture2D t = Texture2D::fromPixels(2, 2, 4, 1, px, true);
  ASSERT_EQ(t.levels(), 2);
  EXPECT_EQ(linearToSrgb8(t.texel(1, 0, 0).x), 188);
  // GL's pyramid for odd sizes: 5x3 -> 2x1 -> 1x1.
  Texture2D o = indexTexture(5, 3, true);
  ASSERT_EQ(o.levels(), 3);
  EXPECT_EQ(o.width(1), 2);
  EXPECT_EQ(o.height(1), 1);
}
