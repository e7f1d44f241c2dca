// Output merger: depth compare ops, blend equations, formats and sRGB, against hand-computed
// values.
#include <gtest/gtest.h>

#include "shaders.h"
#include "tessera/raster/output_merger.h"
#include "tessera/shading/color.h"

using namespace tessera;
using namespace tessera::test;

TEST(DepthTest, EveryCompareOp) {
  using T = simd::qfloat;
  T frag(0.25f, 0.5f, 0.75f, 0.5f), stored(0.5f, 0.5f, 0.5f, 0.25f);
  // Lane results of fragment OP stored, as bit masks (lane i = bit i).
  EXPECT_EQ(depthCompare(CompareOp::never, frag, stored).bits(), 0b0000u);
  EXPECT_EQ(depthCompare(CompareOp::less, frag, stored).bits(), 0b0001u);
  EXPECT_EQ(depthCompare(CompareOp::equal, frag, stored).bits(), 0b0010u);
  EXPECT_EQ(depthCompare(CompareOp::lessOrEqual, frag, stored).bits(), 0b0011u);
  EXPECT_EQ(depthCompare(CompareOp::greater, frag, stored).bits(), 0b1100u);
  EXPECT_EQ(depthCompare(CompareOp::notEqual, frag, stored).bits(), 0b1101u);
  EXPECT_EQ(depthCompare(CompareOp::greaterOrEqual, frag, stored).bits(), 0b1110u);
  EXPECT_EQ(depthCompare(CompareOp::always, frag, stored).bits(), 0b1111u);
}

TEST(DepthTest, DrawsResolveOverlapsByDepthAndWriteMask) {
  // Two overlapping full-screen triangles pairs at depths 0.6 (red, first) and 0.3 (green).
  const int w = 16, h = 16;
  auto quad = [&](float z, glm::vec4 c) {
    std::vector<TestVertex> v;
    for (glm::vec2 p : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(-1, 1), glm::vec2(1, -1),
                        glm::vec2(1, 1), glm::vec2(-1, 1)})
      v.push_back({glm::vec4(p, z, 1.0f), c});
    return v;
  };
  struct Case {
    CompareOp op;
    bool write;
    glm::vec4 expected;
  };
  const glm::vec4 red(1, 0, 0, 1), green(0, 1, 0, 1), black(0, 0, 0, 1);
  for (Case c : {Case{CompareOp::less, true, green}, Case{CompareOp::greater, true, red},
                 Case{CompareOp::always, true, green}, Case{CompareOp::never, true, black},
                 Case{CompareOp::greater, false, green}}) {
    ColorTarget color(w, h, Format::rgba8Unorm);
    DepthTarget depth(w, h);
    color.clear(black);
    depth.clear(c.op == CompareOp::greater ? 0.0f : 1.0f);
    PipelineState st;
    st.depth = {true, c.write, c.op};
    drawList(quad(0.6f, red), st, Framebuffer{&color, &depth});
    drawList(quad(0.3f, green), st, Framebuffer{&color, &depth});
    EXPECT_EQ(color.read(5, 5), c.expected) << int(c.op) << " write " << c.write;
  }
}

TEST(Blend, EquationsAndFactors) {
  using T = scalar::qfloat;
  using V = glm::vec<4, T>;
  auto lane0 = [](const V& v) { return glm::vec4(v.x[0], v.y[0], v.z[0], v.w[0]); };
  V s(T(0.8f), T(0.4f), T(0.2f), T(0.25f)), d(T(0.2f), T(0.6f), T(1.0f), T(0.5f));
  BlendState b;
  b.enable = true;
  b.srcColorFactor = BlendFactor::srcAlpha;
  b.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  b.srcAlphaFactor = BlendFactor::one;
  b.dstAlphaFactor = BlendFactor::oneMinusSrcAlpha;
  glm::vec4 r = lane0(blend(b, s, d, true));
  EXPECT_FLOAT_EQ(r.x, 0.8f * 0.25f + 0.2f * 0.75f);
  EXPECT_FLOAT_EQ(r.y, 0.4f * 0.25f + 0.6f * 0.75f);
  EXPECT_FLOAT_EQ(r.w, 0.25f + 0.5f * 0.75f);
  b.colorOp = BlendOp::reverseSubtract;
  r = lane0(blend(b, s, d, true));
  EXPECT_FLOAT_EQ(r.x, 0.2f * 0.75f - 0.8f * 0.25f);
  b.colorOp = BlendOp::subtract;
  b.srcColorFactor = BlendFactor::dstColor;
  b.dstColorFactor = BlendFactor::constantAlpha;
  b.constant = glm::vec4(0, 0, 0, 0.5f);
  r = lane0(blend(b, s, d, true));
  EXPECT_FLOAT_EQ(r.z, 0.2f * 1.0f - 1.0f * 0.5f);
  b.colorOp = BlendOp::min;
  b.alphaOp = BlendOp::max;
  r = lane0(blend(b, s, d, true));
  EXPECT_EQ(r, glm::vec4(0.2f, 0.4f, 0.2f, 0.5f));  // factors do not apply to min/max
  // srcAlphaSaturate: f = min(As, 1 - Ad) for RGB, 1 for alpha.
  b.colorOp = b.alphaOp = BlendOp::add;
  b.srcColorFactor = b.srcAlphaFactor = BlendFactor::srcAlphaSaturate;
  b.dstColorFactor = b.dstAlphaFactor = BlendFactor::zero;
  r = lane0(blend(b, s, d, true));
  EXPECT_FLOAT_EQ(r.x, 0.8f * 0.25f);
  EXPECT_FLOAT_EQ(r.w, 0.25f);
  // UNORM targets clamp the source first; float targets do not.
  V big(T(2.0f), T(-1.0f), T(0.5f), T(1.0f));
  b.srcColorFactor = b.srcAlphaFactor = BlendFactor::one;
  EXPECT_EQ(lane0(blend(b, big, d, true)), glm::vec4(1.0f, 0.0f, 0.5f, 1.0f));
  EXPECT_EQ(lane0(blend(b, big, d, false)), glm::vec4(2.0f, -1.0f, 0.5f, 1.0f));
}

TEST(Formats, SrgbRoundTripAndEncoding) {
  // Every 8-bit code decodes and re-encodes to itself.
  for (int c = 0; c < 256; ++c) EXPECT_EQ(linearToSrgb8(srgb8ToLinear(uint8_t(c))), c);
  // Hand-checked points of the IEC 61966-2-1 curve.
  EXPECT_NEAR(srgbToLinear(0.5f), 0.21404114f, 1e-6f);
  EXPECT_NEAR(linearToSrgb(0.18f), 0.46135613f, 1e-6f);
  EXPECT_NEAR(srgbToLinear(0.04045f), 0.04045f / 12.92f, 1e-7f);
  EXPECT_EQ(linearToSrgb8(0.5f), 188);  // 0.7353 * 255 = 187.5..188.0
  EXPECT_EQ(linearToSrgb8(-1.0f), 0);
  EXPECT_EQ(linearToSrgb8(2.0f), 255);
  EXPECT_EQ(linearToSrgb8(std::nanf("")), 0);
  EXPECT_EQ(floatToUnorm8(0.5f), 128);
  EXPECT_EQ(floatToUnorm8(127.4f / 255.0f), 127);
  EXPECT_EQ(floatToUnorm8(std::nanf("")), 0);
}

TEST(Formats, HalfFloatConversion) {
  EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
  EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
  EXPECT_EQ(floatToHalf(65520.0f), 0x7c00);               // rounds to infinity
  EXPECT_EQ(floatToHalf(5.9604645e-8f), 0x0001);          // smallest subnormal
  EXPECT_EQ(floatToHalf(2.9802322e-8f), 0x0000);          // half of it: ties to even
  EXPECT_EQ(floatToHalf(1.0f + 1.0f / 2048.0f), 0x3c00);  // tie -> even
  EXPECT_EQ(floatToHalf(1.0f + 3.0f / 2048.0f), 0x3c02);  // tie -> even (up)
  EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(std::nanf("")))));
  for (uint32_t h = 0; h < 0x7c00; ++h) EXPECT_EQ(floatToHalf(halfToFloat(uint16_t(h))), h);
}

TEST(Formats, SrgbTargetBlendsInLinearSpace) {
  // 50% black over white on an sRGB target: linear 0.5 -> code 188, not 128 (which blending the
  // encoded values would give).
  const int w = 8, h = 8;
  ColorTarget color(w, h, Format::rgba8Srgb);
  color.clear(glm::vec4(1.0f));
  std::vector<TestVertex> v = {{{-1, -1, 0, 1}, {0, 0, 0, 0.5f}},
                               {{3, -1, 0, 1}, {0, 0, 0, 0.5f}},
                               {{-1, 3, 0, 1}, {0, 0, 0, 0.5f}}};
  PipelineState st;
  st.blend.enable = true;
  st.blend.srcColorFactor = BlendFactor::srcAlpha;
  st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  drawList(v, st, Framebuffer{&color, nullptr});
  EXPECT_EQ(color.read8(3, 3).x, 188);
}
