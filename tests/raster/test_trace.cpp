// The pixel history (trace.h): each category of what can happen to a fragment or a primitive at a
// pixel, on hand-built draws whose outcome is known from the setup alone; texture lookups with
// texels and weights computed by hand; and traced draws writing the same bytes as untraced ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <vector>

#include "shaders.h"
#include "tessera/raster/pipeline.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;
using namespace tessera::test;

namespace {

constexpr int kW = 64, kH = 64;

// A triangle covering the whole 64x64 target (Vulkan: y down), at depth z, colour c.
std::vector<TestVertex> screenTriangle(float z, glm::vec4 c, bool clockwise = true) {
  std::vector<TestVertex> v = {
      {glm::vec4(-1, -1, z, 1), c}, {glm::vec4(3, -1, z, 1), c}, {glm::vec4(-1, 3, z, 1), c}};
  if (!clockwise) std::swap(v[1], v[2]);
  return v;
}

PixelTrace traceAt(int x, int y) {
  PixelTrace t;
  t.x = x;
  t.y = y;
  return t;
}

DrawCall callFor(const std::vector<TestVertex>& v, const PipelineState& st) {
  DrawCall call;
  call.state = st;
  call.vertexCount = uint32_t(v.size());
  return call;
}

struct DiscardFS {
  static constexpr bool discards = true;
  template <class T>
  void operator()(const ColorVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = in.color;
    frag.discard();
  }
};

}  // namespace

TEST(PixelHistory, BlendingRecordsTheColourBeforeAndAfter) {
  // Two full-screen triangles into a float target; the second blends with alpha 0.25 over the
  // first. Hand-computed: after = 0.25 * src + 0.75 * dst.
  ColorTarget color(kW, kH, Format::rgba32Float);
  color.clear(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  PipelineState opaque;
  PipelineState blended;
  blended.blend.enable = true;
  blended.blend.srcColorFactor = BlendFactor::srcAlpha;
  blended.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  blended.blend.srcAlphaFactor = BlendFactor::one;
  blended.blend.dstAlphaFactor = BlendFactor::zero;
  const auto a = screenTriangle(0.5f, glm::vec4(0.5f, 1.0f, 0.0f, 1.0f));
  const auto b = screenTriangle(0.5f, glm::vec4(1.0f, 0.0f, 0.5f, 0.25f));
  PixelTrace trace = traceAt(10, 20);
  trace.drawIndex = 0;
  drawTraced(callFor(a, opaque), Framebuffer{&color, nullptr}, PassVS{a.data()}, ColorFS{}, trace);
  trace.drawIndex = 1;
  drawTraced(callFor(b, blended), Framebuffer{&color, nullptr}, PassVS{b.data()}, ColorFS{}, trace);
  ASSERT_EQ(trace.fragments.size(), 2u);
  const FragmentRecord& first = trace.fragments[0];
  const FragmentRecord& second = trace.fragments[1];
  EXPECT_EQ(first.outcome(), FragmentRecord::Outcome::written);
  EXPECT_EQ(first.colorBefore, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  EXPECT_EQ(first.colorAfter, glm::vec4(0.5f, 1.0f, 0.0f, 1.0f));
  EXPECT_EQ(second.outcome(), FragmentRecord::Outcome::blended);
  EXPECT_EQ(second.drawIndex, 1u);
  EXPECT_EQ(second.colorBefore, first.colorAfter);
  EXPECT_EQ(second.colorAfter, glm::vec4(0.625f, 0.75f, 0.125f, 0.25f));
  EXPECT_EQ(second.colorAfter, color.read(10, 20));
  EXPECT_LT(first.sequence, second.sequence);
}

TEST(PixelHistory, DepthFailureAndDiscardAreTheirOwnCategories) {
  ColorTarget color(kW, kH, Format::rgba8Unorm);
  DepthTarget depth(kW, kH);
  color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  const auto nearT = screenTriangle(0.25f, glm::vec4(1.0f));
  const auto farT = screenTriangle(0.75f, glm::vec4(0.5f));
  PixelTrace trace = traceAt(30, 31);
  drawTraced(callFor(nearT, st), Framebuffer{&color, &depth}, PassVS{nearT.data()}, ColorFS{},
             trace);
  drawTraced(callFor(farT, st), Framebuffer{&color, &depth}, PassVS{farT.data()}, ColorFS{}, trace);
  drawTraced(callFor(nearT, st), Framebuffer{&color, &depth}, PassVS{nearT.data()}, DiscardFS{},
             trace);
  ASSERT_EQ(trace.fragments.size(), 3u);
  EXPECT_EQ(trace.fragments[0].outcome(), FragmentRecord::Outcome::written);
  EXPECT_EQ(trace.fragments[1].outcome(), FragmentRecord::Outcome::depthFailed);
  EXPECT_EQ(trace.fragments[1].depth, 0.75f);
  EXPECT_EQ(trace.fragments[1].storedDepth, 0.25f);
  EXPECT_EQ(trace.fragments[2].outcome(), FragmentRecord::Outcome::discarded);
  EXPECT_TRUE(trace.fragments[2].shaded);
}

TEST(PixelHistory, OccludedFragmentsAreListedUnshaded) {
  // One draw, two triangles: the far one first. Hidden-surface removal shades only the near one;
  // the far one's fragment is still in the history, as occluded.
  ColorTarget color(kW, kH, Format::rgba8Unorm);
  DepthTarget depth(kW, kH);
  depth.clear(1.0f);
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  std::vector<TestVertex> v = screenTriangle(0.75f, glm::vec4(0.5f));
  const auto nearT = screenTriangle(0.25f, glm::vec4(1.0f));
  v.insert(v.end(), nearT.begin(), nearT.end());
  PixelTrace trace = traceAt(5, 6);
  drawTraced(callFor(v, st), Framebuffer{&color, &depth}, PassVS{v.data()}, ColorFS{}, trace);
  ASSERT_EQ(trace.fragments.size(), 2u);
  EXPECT_EQ(trace.fragments[0].outcome(), FragmentRecord::Outcome::occluded);
  EXPECT_EQ(trace.fragments[0].primitiveId, 0u);
  EXPECT_EQ(trace.fragments[1].outcome(), FragmentRecord::Outcome::written);
  EXPECT_EQ(trace.fragments[1].primitiveId, 1u);
}

TEST(PixelHistory, CulledClippedAndScissoredPrimitivesAreNamed) {
  ColorTarget color(kW, kH, Format::rgba8Unorm);
  DepthTarget depth(kW, kH);
  depth.clear(1.0f);
  // 0: back-facing (counter-clockwise on the y-down screen is front by default; clockwise here
  // is back), 1: behind the far plane (z > w), 2: in front of the near plane (z < 0), 3: drawn.
  std::vector<TestVertex> v;
  for (auto t :
       {screenTriangle(0.5f, glm::vec4(1.0f), false), screenTriangle(1.5f, glm::vec4(1.0f), true),
        screenTriangle(-0.5f, glm::vec4(1.0f), true), screenTriangle(0.5f, glm::vec4(1.0f), true)})
    v.insert(v.end(), t.begin(), t.end());
  PipelineState st;
  st.raster.cullMode = CullMode::back;
  st.raster.frontFace = FrontFace::clockwise;
  PixelTrace trace = traceAt(40, 12);
  drawTraced(callFor(v, st), Framebuffer{&color, &depth}, PassVS{v.data()}, ColorFS{}, trace);
  ASSERT_EQ(trace.missed.size(), 3u);
  EXPECT_EQ(trace.missed[0].primitiveId, 0u);
  EXPECT_EQ(trace.missed[0].reason, PrimitiveRecord::Reason::culledBackFacing);
  EXPECT_FALSE(trace.missed[0].frontFacing);
  EXPECT_EQ(trace.missed[1].primitiveId, 1u);
  EXPECT_EQ(trace.missed[1].reason, PrimitiveRecord::Reason::clipped);
  EXPECT_EQ(trace.missed[2].primitiveId, 2u);
  EXPECT_EQ(trace.missed[2].reason, PrimitiveRecord::Reason::clipped);
  ASSERT_EQ(trace.fragments.size(), 1u);
  EXPECT_EQ(trace.fragments[0].primitiveId, 3u);

  // Front-face culling names the other facing.
  st.raster.cullMode = CullMode::front;
  PixelTrace front = traceAt(40, 12);
  drawTraced(callFor(v, st), Framebuffer{&color, &depth}, PassVS{v.data()}, ColorFS{}, front);
  ASSERT_EQ(front.missed.size(), 3u);
  EXPECT_EQ(front.missed[2].primitiveId, 3u);
  EXPECT_EQ(front.missed[2].reason, PrimitiveRecord::Reason::culledFrontFacing);

  // The scissor and the viewport.
  PipelineState sc;
  sc.scissor = Rect{0, 0, 32, 64};
  const auto one = screenTriangle(0.5f, glm::vec4(1.0f));
  PixelTrace s = traceAt(40, 12);
  drawTraced(callFor(one, sc), Framebuffer{&color, &depth}, PassVS{one.data()}, ColorFS{}, s);
  ASSERT_EQ(s.missed.size(), 1u);
  EXPECT_EQ(s.missed[0].reason, PrimitiveRecord::Reason::scissored);
  EXPECT_TRUE(s.fragments.empty());
  PixelTrace inside = traceAt(20, 12);
  drawTraced(callFor(one, sc), Framebuffer{&color, &depth}, PassVS{one.data()}, ColorFS{}, inside);
  EXPECT_TRUE(inside.missed.empty());
  EXPECT_EQ(inside.fragments.size(), 1u);
  PipelineState vp;
  vp.viewport = Viewport{0, 0, 32, 32, 0.0f, 1.0f};
  PixelTrace outside = traceAt(40, 12);
  drawTraced(callFor(one, vp), Framebuffer{&color, &depth}, PassVS{one.data()}, ColorFS{}, outside);
  ASSERT_EQ(outside.missed.size(), 1u);
  EXPECT_EQ(outside.missed[0].reason, PrimitiveRecord::Reason::outsideViewport);
}

namespace {

template <class T>
struct UvVaryings {
  glm::vec<2, T> uv;
};
struct UvVS {
  const glm::vec4* positions;
  const glm::vec2* uvs;
  UvVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = positions[i];
    return {uvs[i]};
  }
};
struct TextureFS {
  const Texture2D* tex;
  Sampler sampler;
  template <class T>
  void operator()(const UvVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = texture(*tex, sampler, in.uv);
  }
};

// A 16x16 UNORM8 texture with distinct texels, (i * 16, j * 16, i + j, 255).
Texture2D distinctTexture() {
  std::vector<uint8_t> px;
  for (int j = 0; j < 16; ++j)
    for (int i = 0; i < 16; ++i) {
      px.push_back(uint8_t(i * 16));
      px.push_back(uint8_t(j * 16));
      px.push_back(uint8_t(i + j));
      px.push_back(255);
    }
  return Texture2D::fromPixels(16, 16, 4, 1, px.data(), false);
}

}  // namespace

TEST(PixelHistory, TextureLookupsListTexelsAndWeights) {
  // uv = pixel centre / 64 over a 64x64 target: the 16x16 texture is magnified 4x (lambda' =
  // log2(16 / 64) = -2, clamped to minLod = 0: magnification; linear mipmapping still reads
  // levels 0 and 1, level 1 with weight 0). At pixel (5, 9): u = 5.5 / 64 * 16 = 1.375, so u - 0.5
  // = 0.875: texels i = 0 and 1 with weights 0.125 and 0.875; v = 9.5 / 4 = 2.375, v - 0.5 = 1.875:
  // j = 1 and 2 with weights 0.125 and 0.875.
  const Texture2D tex = distinctTexture();
  const glm::vec4 pos[3] = {glm::vec4(-1, -1, 0.5f, 1), glm::vec4(3, -1, 0.5f, 1),
                            glm::vec4(-1, 3, 0.5f, 1)};
  const glm::vec2 uvs[3] = {glm::vec2(0, 0), glm::vec2(2, 0), glm::vec2(0, 2)};
  DrawCall call;
  call.vertexCount = 3;
  ColorTarget a(kW, kH, Format::rgba8Unorm), b(kW, kH, Format::rgba8Unorm);
  const TextureFS fs{&tex, Sampler{}};
  draw(call, Framebuffer{&a, nullptr}, UvVS{pos, uvs}, fs);
  PixelTrace trace = traceAt(5, 9);
  drawTraced(call, Framebuffer{&b, nullptr}, UvVS{pos, uvs}, fs, trace);
  // The untraced draw took the SIMD kernel, the traced lane the reference: the same bytes.
  EXPECT_TRUE(std::equal(a.data(), a.data() + a.sizeBytes(), b.data()));
  ASSERT_EQ(trace.fragments.size(), 1u);
  const FragmentRecord& f = trace.fragments[0];
  ASSERT_EQ(f.lookups.size(), 1u);
  const TextureLookup& l = f.lookups[0];
  EXPECT_EQ(l.kind, TextureLookup::Kind::texture2D);
  EXPECT_FLOAT_EQ(l.coord.x, 5.5f / 64.0f);
  EXPECT_FLOAT_EQ(l.coord.y, 9.5f / 64.0f);
  EXPECT_EQ(l.lambda, 0.0f);
  EXPECT_TRUE(l.magnified);
  EXPECT_TRUE(l.linear);
  EXPECT_EQ(l.levelHi, 0);
  EXPECT_EQ(l.levelLo, 1);
  EXPECT_EQ(l.levelDelta, 0.0f);
  ASSERT_EQ(l.texels.size(), 8u);
  for (size_t k = 4; k < 8; ++k) {
    EXPECT_EQ(l.texels[k].level, 1);
    EXPECT_EQ(l.texels[k].weight, 0.0f);
  }
  const int xs[4] = {0, 1, 0, 1}, ys[4] = {1, 1, 2, 2};
  const float ws[4] = {0.125f * 0.125f, 0.875f * 0.125f, 0.125f * 0.875f, 0.875f * 0.875f};
  glm::vec4 sum(0.0f);
  for (int k = 0; k < 4; ++k) {
    const TexelRead& r = l.texels[size_t(k)];
    EXPECT_EQ(r.x, xs[k]) << k;
    EXPECT_EQ(r.y, ys[k]) << k;
    EXPECT_FLOAT_EQ(r.weight, ws[k]) << k;
    EXPECT_EQ(r.value, tex.texel(0, xs[k], ys[k])) << k;
    sum += r.weight * r.value;
  }
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(sum[c], l.result[c], 1e-6f) << c;
  EXPECT_EQ(l.result, f.color);
  // The inputs and their derivatives: uv steps by 1/64 per pixel.
  ASSERT_EQ(f.varyings.size(), 2u);
  EXPECT_FLOAT_EQ(f.ddx[0], 1.0f / 64.0f);
  EXPECT_FLOAT_EQ(f.ddy[1], 1.0f / 64.0f);
  EXPECT_FLOAT_EQ(f.ddx[1], 0.0f);
}

TEST(PixelHistory, HelperLanesAreMarked) {
  // A small triangle covering pixel centre (8.5, 8.5) only: its quad is (8, 8)..(9, 9), so pixel
  // (9, 8) runs as a helper lane; it is in `helpers`, not in `fragments`, and made its own lookup.
  const Texture2D tex = distinctTexture();
  const glm::vec4 pos[3] = {windowToClip(8.1f, 8.1f, kW, kH), windowToClip(9.2f, 8.1f, kW, kH),
                            windowToClip(8.1f, 9.2f, kW, kH)};
  const glm::vec2 uvs[3] = {glm::vec2(0.1f), glm::vec2(0.2f, 0.1f), glm::vec2(0.1f, 0.2f)};
  DrawCall call;
  call.vertexCount = 3;
  ColorTarget color(kW, kH, Format::rgba8Unorm);
  PixelTrace trace = traceAt(9, 8);
  drawTraced(call, Framebuffer{&color, nullptr}, UvVS{pos, uvs}, TextureFS{&tex, Sampler{}}, trace);
  EXPECT_TRUE(trace.fragments.empty());
  ASSERT_EQ(trace.helpers.size(), 1u);
  const FragmentRecord& h = trace.helpers[0];
  EXPECT_TRUE(h.helper);
  EXPECT_EQ(h.outcome(), FragmentRecord::Outcome::helper);
  EXPECT_EQ(h.lane, 1);
  EXPECT_EQ(h.coverageMask, 1u);
  EXPECT_FALSE(h.written);
  EXPECT_EQ(h.lookups.size(), 1u);
}

namespace {
template <class T>
struct DirVaryings {
  glm::vec<3, T> dir;
};
struct DirVS {
  const glm::vec4* positions;
  const glm::vec3* dirs;
  DirVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = positions[i];
    return {dirs[i]};
  }
};
struct CubeFS {
  const TextureCube* cube;
  template <class T>
  void operator()(const DirVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = texture(*cube, CubeSampler{}, in.dir);
  }
};
}  // namespace

TEST(PixelHistory, CubeLookupsNameTheFace) {
  // Directions around +Z with x in [-0.5, 0.5): the lookup is on face +Z (index 4) at
  // s_face = 0.5 * x / z + 0.5 (the spec's table: sc = +rx for +Z).
  std::vector<uint8_t> px(size_t(8 * 8 * 4 * 6));
  for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t(i * 7);
  std::array<const void*, 6> faces;
  for (size_t f = 0; f < 6; ++f) faces[f] = px.data() + f * 8 * 8 * 4;
  const TextureCube cube = TextureCube::fromPixels(8, 4, 1, faces, false);
  const glm::vec4 pos[3] = {glm::vec4(-1, -1, 0.5f, 1), glm::vec4(3, -1, 0.5f, 1),
                            glm::vec4(-1, 3, 0.5f, 1)};
  const glm::vec3 dirs[3] = {glm::vec3(-0.5f, -0.5f, 1.0f), glm::vec3(1.5f, -0.5f, 1.0f),
                             glm::vec3(-0.5f, 1.5f, 1.0f)};
  DrawCall call;
  call.vertexCount = 3;
  ColorTarget a(kW, kH, Format::rgba32Float), b(kW, kH, Format::rgba32Float);
  draw(call, Framebuffer{&a, nullptr}, DirVS{pos, dirs}, CubeFS{&cube});
  PixelTrace trace = traceAt(12, 20);
  drawTraced(call, Framebuffer{&b, nullptr}, DirVS{pos, dirs}, CubeFS{&cube}, trace);
  EXPECT_TRUE(std::equal(a.data(), a.data() + a.sizeBytes(), b.data()));
  ASSERT_EQ(trace.fragments.size(), 1u);
  ASSERT_EQ(trace.fragments[0].lookups.size(), 1u);
  const TextureLookup& l = trace.fragments[0].lookups[0];
  EXPECT_EQ(l.kind, TextureLookup::Kind::cube);
  EXPECT_EQ(l.face, 4);
  EXPECT_FLOAT_EQ(l.faceCoord.x, 0.5f * l.coord.x / l.coord.z + 0.5f);
  float total = 0.0f;
  glm::vec4 sum(0.0f);
  for (const TexelRead& r : l.texels) {
    total += r.weight;
    sum += r.weight * r.value;
    EXPECT_GE(r.face, 0);
  }
  EXPECT_NEAR(total, 1.0f, 1e-6f);
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(sum[c], l.result[c], 1e-5f) << c;
  EXPECT_EQ(l.result, trace.fragments[0].color);
}

TEST(PixelHistory, BarycentricsAreThePixelCentresInTheTriangle) {
  // A triangle with w = 1 everywhere: the perspective and screen barycentrics agree and are the
  // pixel centre's (hand-computed). Vertices at window (0, 0), (64, 0), (0, 64), so at pixel
  // (10, 20) the centre (10.5, 20.5) has b1 = 10.5 / 64, b2 = 20.5 / 64. With w doubled at
  // vertex 1 the perspective-correct ones move: b_k is proportional to l_k / w_k.
  ColorTarget color(kW, kH, Format::rgba8Unorm);
  std::vector<TestVertex> v = {{windowToClip(0, 0, kW, kH), glm::vec4(1.0f)},
                               {windowToClip(64, 0, kW, kH), glm::vec4(1.0f)},
                               {windowToClip(0, 64, kW, kH), glm::vec4(1.0f)}};
  PixelTrace trace = traceAt(10, 20);
  drawTraced(callFor(v, PipelineState{}), Framebuffer{&color, nullptr}, PassVS{v.data()}, ColorFS{},
             trace);
  ASSERT_EQ(trace.fragments.size(), 1u);
  const FragmentRecord& f = trace.fragments[0];
  EXPECT_NEAR(f.barycentric.y, 10.5f / 64.0f, 1e-6f);
  EXPECT_NEAR(f.barycentric.z, 20.5f / 64.0f, 1e-6f);
  EXPECT_NEAR(f.barycentric.x, 1.0f - 31.0f / 64.0f, 1e-6f);
  EXPECT_NEAR(f.screenBarycentric.y, 10.5f / 64.0f, 1e-6f);

  v[1].position = windowToClip(64, 0, kW, kH, 0.5f, 2.0f);  // the same window point, w = 2
  PixelTrace persp = traceAt(10, 20);
  drawTraced(callFor(v, PipelineState{}), Framebuffer{&color, nullptr}, PassVS{v.data()}, ColorFS{},
             persp);
  ASSERT_EQ(persp.fragments.size(), 1u);
  const glm::vec3 s = persp.fragments[0].screenBarycentric;
  const float d = s.x + s.y / 2.0f + s.z;
  EXPECT_NEAR(persp.fragments[0].barycentric.y, s.y / 2.0f / d, 1e-6f);
  EXPECT_NEAR(persp.fragments[0].barycentric.z, s.z / d, 1e-6f);
}

namespace {
// ColorFS declared impure: no hidden-surface removal, every fragment shaded in order.
struct ImpureColorFS : ColorFS {
  static constexpr bool sideEffects = true;
};
}  // namespace

TEST(PixelHistory, DepthOnlyDrawsTellTheSameHistoryWithAndWithoutHiddenSurfaceRemoval) {
  // No colour target: hidden-surface removal writes depth without running the functor at all;
  // an impure functor is run for each fragment. The history must be the same either way.
  DepthTarget depth(kW, kH);
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  std::vector<TestVertex> v = screenTriangle(0.75f, glm::vec4(0.5f));
  for (const auto& t : {screenTriangle(0.25f, glm::vec4(1.0f)), screenTriangle(0.5f, glm::vec4(1.0f))})
    v.insert(v.end(), t.begin(), t.end());
  std::vector<FragmentRecord::Outcome> outcomes[2];
  for (int impure = 0; impure < 2; ++impure) {
    depth.clear(1.0f);
    PixelTrace trace = traceAt(7, 7);
    if (impure)
      drawTraced(callFor(v, st), Framebuffer{nullptr, &depth}, PassVS{v.data()}, ImpureColorFS{},
                 trace);
    else
      drawTraced(callFor(v, st), Framebuffer{nullptr, &depth}, PassVS{v.data()}, ColorFS{}, trace);
    for (const FragmentRecord& f : trace.fragments) outcomes[impure].push_back(f.outcome());
  }
  using O = FragmentRecord::Outcome;
  const std::vector<O> expected = {O::depthOnly, O::depthOnly, O::depthFailed};
  EXPECT_EQ(outcomes[0], expected);
  EXPECT_EQ(outcomes[1], expected);
}
