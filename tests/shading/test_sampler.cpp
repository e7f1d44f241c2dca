// Texture sampling against hand-computed texel addresses and weights, and SIMD against scalar.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "tessera/shading/color.h"
#include "tessera/shading/sampler.h"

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
  return Texture2D::fromLevels(TexelFormat::rgba8, levels, w, h);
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
            auto a = textureLod(t[0], s, glm::vec<2, simd::qfloat>(simd::qfloat::load(u), simd::qfloat::load(v)),
                                simd::qfloat(lod));
            auto b = textureLod(t[0], s, glm::vec<2, scalar::qfloat>(scalar::qfloat::load(u), scalar::qfloat::load(v)),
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
