// 3D textures against hand-computed addresses and weights: the mip chain sizes, wrap modes on
// all three axes, the eight linear weights, mipmapping, the 3D LOD, texelFetch, and SIMD against
// scalar lanes.
#include <gtest/gtest.h>

#include <bit>
#include <random>

#include "tessera/shading/color.h"
#include "tessera/shading/texture3d.h"

using namespace tessera;

namespace {

using Q = simd::qfloat;
using V3 = glm::vec<3, Q>;

// Texel (x, y, z) of level l holds (x, y, z, l) in a float texture.
Texture3D indexVolume(int w, int h, int d) {
  std::vector<std::vector<glm::vec4>> levels;
  int lw = w, lh = h, ld = d;
  for (int l = 0; l < fullMipCount3D(w, h, d); ++l) {
    std::vector<glm::vec4> px;
    for (int z = 0; z < ld; ++z)
      for (int y = 0; y < lh; ++y)
        for (int x = 0; x < lw; ++x)
          px.push_back(glm::vec4(float(x), float(y), float(z), float(l)));
    levels.push_back(px);
    lw = std::max(1, lw / 2), lh = std::max(1, lh / 2), ld = std::max(1, ld / 2);
  }
  return Texture3D::fromLevels(Format::rgba32Float, levels, w, h, d);
}

glm::vec4 lane0(const glm::vec<4, Q>& v) { return glm::vec4(v.x[0], v.y[0], v.z[0], v.w[0]); }
glm::vec4 at(const Texture3D& t, const Sampler3D& s, glm::vec3 p, float lod = 0.0f) {
  return lane0(textureLod(t, s, V3(Q(p.x), Q(p.y), Q(p.z)), Q(lod)));
}
Sampler3D nearest() {
  Sampler3D s;
  s.sampler.magFilter = s.sampler.minFilter = Filter::nearest;
  s.sampler.mipmapMode = MipmapMode::nearest;
  return s;
}

}  // namespace

TEST(texture3d, MipChainSizes) {
  EXPECT_EQ(fullMipCount3D(1, 1, 1), 1);
  EXPECT_EQ(fullMipCount3D(8, 4, 2), 4);  // 8x4x2, 4x2x1, 2x1x1, 1x1x1
  EXPECT_EQ(fullMipCount3D(5, 3, 9), 4);  // 5x3x9, 2x1x4, 1x1x2, 1x1x1
  const Texture3D t = indexVolume(5, 3, 9);
  ASSERT_EQ(t.levels(), 4);
  EXPECT_EQ(textureSize(t, 1), glm::ivec3(2, 1, 4));
  EXPECT_EQ(textureSize(t, 2), glm::ivec3(1, 1, 2));
  EXPECT_EQ(textureSize(t, 3), glm::ivec3(1, 1, 1));
  EXPECT_EQ(textureQueryLevels(t), 4);
  EXPECT_THROW(Texture3D::fromLevels(Format::rgba32Float, {{glm::vec4(0)}}, 2, 1, 1),
               std::invalid_argument);
}

// Generated levels are 2x2x2 box averages; odd axes drop their last slice, as the 2D pyramid does.
TEST(texture3d, GeneratedMipsAreBoxAverages) {
  std::vector<float> v;
  for (int i = 0; i < 3 * 2 * 2; ++i) v.push_back(float(i * i));  // 3x2x2, one channel
  const Texture3D t = Texture3D::fromPixels(3, 2, 2, 1, 4, v.data());
  EXPECT_EQ(t.format(), Format::r32Float);
  ASSERT_EQ(t.levels(), 2);
  auto idx = [](int x, int y, int z) { return (z * 2 + y) * 3 + x; };
  float sum = 0;
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) sum += v[size_t(idx(x, y, z))];
  EXPECT_FLOAT_EQ(t.texel(1, 0, 0, 0).x, sum / 8.0f);
  EXPECT_EQ(t.texel(1, 0, 0, 0).y, 0.0f);  // component substitution: G = B = 0, A = 1
  EXPECT_EQ(t.texel(1, 0, 0, 0).w, 1.0f);
  // 8-bit: quantized per level with round-to-nearest.
  const uint8_t b[8] = {0, 1, 2, 3, 4, 5, 6, 10};
  const Texture3D t8 = Texture3D::fromPixels(2, 2, 2, 1, 1, b);
  EXPECT_EQ(t8.texel(1, 0, 0, 0).x, unorm8ToFloat(4));  // 31 / 8 = 3.875 -> 4
}

TEST(texture3d, NearestAddressingAndWrapModes) {
  const Texture3D t = indexVolume(4, 3, 5);
  Sampler3D s = nearest();
  EXPECT_EQ(at(t, s, {0.1f, 0.5f, 0.5f}), glm::vec4(0, 1, 2, 0));
  EXPECT_EQ(at(t, s, {0.99f, 0.99f, 0.99f}), glm::vec4(3, 2, 4, 0));
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 0.2f}), glm::vec4(2, 1, 1, 0));  // w = 1.0: floor -> slice 1
  // W: repeat (default): r = -0.1 is slice -1 -> 4; r = 1.1 is slice 5 -> 0.
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, -0.1f}).z, 4.0f);
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 1.1f}).z, 0.0f);
  s.addressModeW = AddressMode::mirroredRepeat;  // -1 -> 0, 5 -> 4, 6 -> 3
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, -0.1f}).z, 0.0f);
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 1.3f}).z, 3.0f);
  s.addressModeW = AddressMode::clampToEdge;
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 7.0f}).z, 4.0f);
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, -3.0f}).z, 0.0f);
  s.addressModeW = AddressMode::mirrorClampToEdge;  // -3 -> 2
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, -0.5f}).z, 2.0f);
  s.addressModeW = AddressMode::clampToBorder;
  s.sampler.borderColor = glm::vec4(0.25f, 0.5f, 0.75f, 1.0f);
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, -0.1f}), s.sampler.borderColor);
  s.addressModeW = AddressMode::repeat;
  s.sampler.addressModeU = AddressMode::clampToEdge;  // U and V use the sampler's modes
  s.sampler.addressModeV = AddressMode::mirroredRepeat;
  EXPECT_EQ(at(t, s, {-2.0f, -0.1f, 0.5f}), glm::vec4(0, 0, 2, 0));
}

// The eight weights of a linear lookup, by hand: u = 0.4 * 4 - 0.5 = 1.1 (i0 = 1, alpha = 0.1),
// v = 0.75 * 2 - 0.5 = 1.0 (j0 = 1, beta = 0), w = 0.45 * 4 - 0.5 = 1.3 (k0 = 1, gamma = 0.3),
// checked on a texture of unrelated random values so no weight can hide.
TEST(texture3d, LinearWeightsByHand) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> val(0.0f, 100.0f);
  std::vector<glm::vec4> px(4 * 2 * 4);
  for (glm::vec4& p : px) p = glm::vec4(val(rng), val(rng), val(rng), val(rng));
  const Texture3D t = Texture3D::fromLevels(Format::rgba32Float, {px}, 4, 2, 4);
  auto texel = [&](int x, int y, int z) { return px[size_t((z * 2 + y) * 4 + x)]; };
  Sampler3D s;
  s.sampler.mipmapMode = MipmapMode::none;
  // v = 0.75: j0 = 1, j1 = 2 -> wraps (repeat) to 0, beta = 0.
  const float a = 0.1f, g = 0.3f;
  glm::dvec4 want(0.0);
  for (int dk = 0; dk < 2; ++dk)
    for (int di = 0; di < 2; ++di) {
      const double w = (di ? a : 1 - a) * (dk ? g : 1 - g);
      want += w * glm::dvec4(texel(1 + di, 1, 1 + dk));
    }
  const glm::vec4 got = at(t, s, {0.4f, 0.75f, 0.45f});
  for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(got[ch], want[ch], 2e-4) << ch;
  // With beta != 0: v = 0.5 * 2 - 0.5 = 0.5 (rows 0 and 1, half each); w = 0.125 * 4 - 0.5 = 0
  // (slice 0, slice 1 with weight 0); u = 0 * 4 - 0.5 = -0.5 (texels -1 -> 3 and 0, half each).
  want = glm::dvec4(0.0);
  for (int dj = 0; dj < 2; ++dj)
    for (int x : {3, 0}) want += 0.25 * glm::dvec4(texel(x, dj, 0));
  const glm::vec4 got2 = at(t, s, {0.0f, 0.5f, 0.125f});
  for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(got2[ch], want[ch], 2e-4) << ch;
}

// Mipmapping: textureLod between two levels mixes them (A holds the level), and the implicit LOD
// of a known footprint: a step of 1/16 in r on a depth of 64 is 4 texels, so lambda = 2 even with
// s and t constant (the third coordinate counts).
TEST(texture3d, MipmappingAndLod) {
  const Texture3D t = indexVolume(16, 16, 64);
  Sampler3D s;
  s.sampler.mipmapMode = MipmapMode::linear;
  EXPECT_FLOAT_EQ(at(t, s, {0.5f, 0.5f, 0.5f}, 1.25f).w, 1.25f);
  s.sampler.mipmapMode = MipmapMode::nearest;
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 0.5f}, 1.6f).w, 2.0f);
  EXPECT_EQ(at(t, s, {0.5f, 0.5f, 0.5f}, 99.0f).w, 6.0f);  // clamped to the last level
  const V3 p(Q(0.5f), Q(0.5f), Q(0.5f, 0.5f, 0.5625f, 0.5625f));
  EXPECT_EQ(textureQueryLod(t, s, p).y[0], 2.0f);
  EXPECT_EQ(textureQueryLod(t, s, p).x[0], 2.0f);
  EXPECT_EQ(lane0(texture(t, s, p)).w, 2.0f);
  EXPECT_EQ(lane0(texture(t, s, p, 1.0f)).w, 3.0f);
  // sqrt of the sum of squares over the three axes: steps (1/16, 0, 1/64) per x on 16 x 16 x 64
  // are (1, 0, 1) texels: rho = sqrt(2), lambda = 0.5.
  const V3 q(Q(0.5f, 0.5625f, 0.5f, 0.5625f), Q(0.5f), Q(0.5f, 0.515625f, 0.5f, 0.515625f));
  EXPECT_NEAR(textureQueryLod(t, s, q).y[0], 0.5f, 1e-6f);
  const V3 dx(Q(0.0625f), Q(0.0f), Q(0.015625f)), dy(Q(0.0f), Q(0.0f), Q(0.0f));
  EXPECT_EQ(lane0(textureGrad(t, s, q, dx * 6.0f, dy)).w, 3.0f);  // rho = 6 sqrt(2): 3.08 -> 3
}

TEST(texture3d, TexelFetch) {
  const Texture3D t = indexVolume(4, 4, 4);
  using I = simd::qint;
  // Level 1 is 2x2x2: lanes 1 (x = 3) and 3 (x = 4) are outside and give 0.
  const glm::vec<4, Q> r = texelFetch<Q>(t, I(0, 3, 1, 4), I(1, 0, 1, 0), I(1, 1, 0, 0), 1);
  EXPECT_EQ(glm::vec4(r.x[0], r.y[0], r.z[0], r.w[0]), glm::vec4(0, 1, 1, 1));
  EXPECT_EQ(glm::vec4(r.x[1], r.y[1], r.z[1], r.w[1]), glm::vec4(0.0f));
  EXPECT_EQ(glm::vec4(r.x[2], r.y[2], r.z[2], r.w[2]), glm::vec4(1, 1, 0, 1));
  EXPECT_EQ(glm::vec4(r.x[3], r.y[3], r.z[3], r.w[3]), glm::vec4(0.0f));
  const glm::vec<4, Q> none = texelFetch<Q>(t, I(0), I(0), I(0), 3);  // no level 3
  EXPECT_EQ(none.w[0], 0.0f);
}

TEST(texture3d, SimdAndScalarLanesAgreeBitForBit) {
  std::mt19937 rng(9);
  std::vector<uint8_t> bytes(8 * 6 * 5 * 4);
  for (uint8_t& b : bytes) b = uint8_t(rng());
  const Texture3D vols[3] = {Texture3D::fromPixels(8, 6, 5, 4, 1, bytes.data(), false),
                             Texture3D::fromPixels(8, 6, 5, 4, 1, bytes.data(), true),
                             indexVolume(8, 6, 5)};
  std::uniform_real_distribution<float> u(-1.5f, 1.5f), du(-0.3f, 0.3f);
  using S = scalar::qfloat;
  auto bits = [](float f) { return std::bit_cast<uint32_t>(f); };
  for (int iter = 0; iter < 3000; ++iter) {
    const Texture3D& t = vols[iter % 3];
    Sampler3D s;
    s.sampler.magFilter = iter % 5 == 0 ? Filter::nearest : Filter::linear;
    s.sampler.minFilter = iter % 7 == 0 ? Filter::nearest : Filter::linear;
    s.sampler.mipmapMode = MipmapMode(iter % 3);
    s.sampler.lodDerivatives = iter % 2 ? LodDerivatives::perPixel : LodDerivatives::perQuad;
    s.sampler.addressModeU = AddressMode(iter % 5);
    s.sampler.addressModeV = AddressMode((iter / 5) % 5);
    s.addressModeW = AddressMode((iter / 25) % 5);
    s.sampler.borderColor = glm::vec4(0.1f, 0.2f, 0.3f, 0.4f);
    float p[3][4], dx[3][4], lod[4];
    for (int c = 0; c < 3; ++c) {
      const float base = u(rng), ddx = du(rng), ddy = du(rng);
      for (int l = 0; l < 4; ++l) {
        p[c][l] = base + ((l & 1) ? ddx : 0.0f) + ((l & 2) ? ddy : 0.0f);
        dx[c][l] = du(rng);
      }
    }
    for (float& l : lod) l = u(rng) * 3.0f;
    const V3 pq(Q::load(p[0]), Q::load(p[1]), Q::load(p[2]));
    const glm::vec<3, S> ps(S::load(p[0]), S::load(p[1]), S::load(p[2]));
    const V3 dq(Q::load(dx[0]), Q::load(dx[1]), Q::load(dx[2]));
    const glm::vec<3, S> ds(S::load(dx[0]), S::load(dx[1]), S::load(dx[2]));
    const glm::vec<4, Q> r[4] = {texture(t, s, pq), textureLod(t, s, pq, Q::load(lod)),
                                 textureGrad(t, s, pq, dq, dq * 0.5f),
                                 glm::vec<4, Q>(textureQueryLod(t, s, pq), Q(0.0f), Q(0.0f))};
    const glm::vec<4, S> q[4] = {texture(t, s, ps), textureLod(t, s, ps, S::load(lod)),
                                 textureGrad(t, s, ps, ds, ds * 0.5f),
                                 glm::vec<4, S>(textureQueryLod(t, s, ps), S(0.0f), S(0.0f))};
    for (int k = 0; k < 4; ++k)
      for (int ch = 0; ch < 4; ++ch)
        for (int l = 0; l < 4; ++l)
          ASSERT_EQ(bits(r[k][ch][l]), bits(q[k][ch][l])) << "iter " << iter << " kind " << k;
  }
}
