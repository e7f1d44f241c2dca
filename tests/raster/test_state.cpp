// Pipeline state against hand-computed expectations: interpolation qualifiers and the provoking
// vertex, discard and depth output, scissor, colour write mask, viewport depth range, index types.
#include <gtest/gtest.h>

#include <limits>

#include "shaders.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// A right triangle covering the lower-left half of a 64x64 target, with per-vertex colours and
// w = 1, 2, 4 (so perspective and screen-linear interpolation differ).
std::vector<TestVertex> perspectiveTriangle() {
  const float w[3] = {1.0f, 2.0f, 4.0f};
  const glm::vec2 ndc[3] = {{-1.0f, -1.0f}, {1.0f, -1.0f}, {-1.0f, 1.0f}};
  std::vector<TestVertex> v;
  for (int k = 0; k < 3; ++k) {
    glm::vec4 c(k == 0 ? 1.0f : 0.0f, k == 1 ? 1.0f : 0.0f, k == 2 ? 1.0f : 0.0f, 1.0f);
    v.push_back({glm::vec4(ndc[k] * w[k], 0.5f * w[k], w[k]), c});
  }
  return v;
}

glm::vec4 renderAt(const std::vector<TestVertex>& v, PipelineState st, int x, int y) {
  ColorTarget t(64, 64, Format::rgba32Float);
  t.clear(glm::vec4(-1.0f));
  drawList(v, st, Framebuffer{&t, nullptr});
  return t.read(x, y);
}

}  // namespace

TEST(Interpolation, SmoothNoperspectiveAndFlat) {
  std::vector<TestVertex> v = perspectiveTriangle();
  // Pixel (10, 20) in the Vulkan convention: window centre (10.5, 20.5) of a 64x64 target.
  const double px = 10.5, py = 20.5;
  // Screen-space barycentrics of the window triangle (0,0), (64,0), (0,64).
  const double l1 = px / 64.0, l2 = py / 64.0, l0 = 1.0 - l1 - l2;
  const double q[3] = {1.0, 0.5, 0.25};
  const double den = l0 * q[0] + l1 * q[1] + l2 * q[2];
  PipelineState st;
  glm::vec4 smooth = renderAt(v, st, 10, 20);
  EXPECT_NEAR(smooth.x, l0 * q[0] / den, 1e-6);
  EXPECT_NEAR(smooth.y, l1 * q[1] / den, 1e-6);
  EXPECT_NEAR(smooth.z, l2 * q[2] / den, 1e-6);
  st.defaultInterpolation = Interpolation::noperspective;
  glm::vec4 linear = renderAt(v, st, 10, 20);
  EXPECT_NEAR(linear.x, l0, 1e-6);
  EXPECT_NEAR(linear.y, l1, 1e-6);
  EXPECT_NEAR(linear.z, l2, 1e-6);
  // Per-component qualifiers: flat red, noperspective green, smooth blue.
  st.interpolation = {Interpolation::flat, Interpolation::noperspective, Interpolation::smooth};
  st.raster.provokingVertex = ProvokingVertex::first;
  glm::vec4 mixed = renderAt(v, st, 10, 20);
  EXPECT_EQ(mixed.x, 1.0f);  // vertex 0's red
  EXPECT_NEAR(mixed.y, l1, 1e-6);
  EXPECT_NEAR(mixed.z, l2 * q[2] / den, 1e-6);
  // Flat from the last vertex: vertex 2's red is 0.
  st.raster.provokingVertex = ProvokingVertex::last;
  EXPECT_EQ(renderAt(v, st, 10, 20).x, 0.0f);
}

TEST(Interpolation, ProvokingVertexOfStripsAndFans) {
  // Four vertices with red = index / 4; flat red shows which vertex provoked each triangle.
  std::vector<TestVertex> v;
  const glm::vec2 p[4] = {{-1, -1}, {-1, 1}, {1, -1}, {1, 1}};
  for (int i = 0; i < 4; ++i)
    v.push_back({glm::vec4(p[i], 0.5f, 1), glm::vec4(float(i) / 4.0f, 0, 0, 1)});
  PipelineState st;
  st.topology = Topology::triangleStrip;
  st.defaultInterpolation = Interpolation::flat;
  // Triangle 0 = (0, 1, 2) covers pixel (5, 30) (left), triangle 1 = (1, 2, 3) covers (58, 30).
  st.raster.provokingVertex = ProvokingVertex::first;  // Vulkan: vertex i
  EXPECT_EQ(renderAt(v, st, 5, 30).x, 0.0f);
  EXPECT_EQ(renderAt(v, st, 58, 30).x, 0.25f);
  st.raster.provokingVertex = ProvokingVertex::last;  // GL: vertex i + 2
  EXPECT_EQ(renderAt(v, st, 5, 30).x, 0.5f);
  EXPECT_EQ(renderAt(v, st, 58, 30).x, 0.75f);
  // Fan (0, 1, 3), (0, 3, 2): first -> i + 1 (Vulkan), last -> i + 2.
  std::vector<TestVertex> f = {v[0], v[1], v[3], v[2]};
  st.topology = Topology::triangleFan;
  st.raster.provokingVertex = ProvokingVertex::first;
  EXPECT_EQ(renderAt(f, st, 5, 30).x, 0.25f);   // triangle 0: vertex 1 of the fan = v[1]
  EXPECT_EQ(renderAt(f, st, 58, 30).x, 0.75f);  // triangle 1: vertex 2 of the fan = v[3]
  st.raster.provokingVertex = ProvokingVertex::last;
  EXPECT_EQ(renderAt(f, st, 5, 30).x, 0.75f);  // vertex 2 of the fan = v[3]
  EXPECT_EQ(renderAt(f, st, 58, 30).x, 0.5f);  // vertex 3 of the fan = v[2]
}

namespace {
// Discards the lanes whose red is below one half; optionally writes depth = 1 - red.
template <bool kWriteDepth>
struct DiscardFS {
  static constexpr bool discards = true;
  static constexpr bool writesDepth = kWriteDepth;
  template <class T>
  void operator()(const ColorVaryings<T>& in, Fragment<T>& frag) const {
    frag.discard(in.color.x < T(0.5f));
    if constexpr (kWriteDepth) frag.gl_FragDepth = T(1.0f) - in.color.x;
    frag.color = in.color;
  }
};
}  // namespace

TEST(FragmentStage, DiscardKeepsColourAndDepthUntouched) {
  // Red runs from 0 at x = 0 to 1 at x = 64 (noperspective, w = 1): left half discarded.
  std::vector<TestVertex> v = {{{-1, -1, 0.25f, 1}, {0, 0, 0, 1}},
                               {{3, -1, 0.25f, 1}, {2, 0, 0, 1}},
                               {{-1, 3, 0.25f, 1}, {0, 0, 0, 1}}};
  ColorTarget c(64, 64, Format::rgba32Float);
  DepthTarget d(64, 64);
  c.clear(glm::vec4(-1.0f));
  d.clear(1.0f);
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  DrawStats s = drawList(v, st, Framebuffer{&c, &d}, DiscardFS<false>{});
  EXPECT_EQ(c.read(10, 10).x, -1.0f);  // discarded: untouched
  EXPECT_EQ(d.read(10, 10), 1.0f);
  EXPECT_GT(c.read(50, 10).x, 0.5f);
  EXPECT_EQ(d.read(50, 10), 0.25f);
  EXPECT_EQ(s.earlyRejected, 0u);  // a discarding functor gets the late depth test
}

TEST(FragmentStage, DepthOutputReplacesInterpolatedDepth) {
  std::vector<TestVertex> v = {{{-1, -1, 0.25f, 1}, {0, 0, 0, 1}},
                               {{3, -1, 0.25f, 1}, {2, 0, 0, 1}},
                               {{-1, 3, 0.25f, 1}, {0, 0, 0, 1}}};
  ColorTarget c(64, 64, Format::rgba32Float);
  DepthTarget d(64, 64);
  d.clear(1.0f);
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  drawList(v, st, Framebuffer{&c, &d}, DiscardFS<true>{});
  // At x = 50.5 red = 50.5 / 64; depth = 1 - red.
  EXPECT_NEAR(d.read(50, 10), 1.0f - 50.5f / 64.0f, 1e-6f);
}

TEST(OutputMerger, ScissorWriteMaskAndViewportDepthRange) {
  std::vector<TestVertex> v = {{{-1, -1, 0.5f, 1}, {0.25f, 0.5f, 0.75f, 1}},
                               {{3, -1, 0.5f, 1}, {0.25f, 0.5f, 0.75f, 1}},
                               {{-1, 3, 0.5f, 1}, {0.25f, 0.5f, 0.75f, 1}}};
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    ColorTarget c(64, 48, Format::rgba32Float);
    DepthTarget d(64, 48);
    c.clear(glm::vec4(0.0f));
    d.clear(1.0f);
    PipelineState st;
    st.convention = conv;
    st.scissor = Rect{8, 4, 16, 10};  // window coordinates of the convention
    st.blend.writeMask = R | B;
    st.depth = {true, true, CompareOp::always};
    st.viewport = Viewport{0, 0, 64, 48, 0.2f, 0.6f};
    drawList(v, st, Framebuffer{&c, &d});
    auto windowRow = [&](int y) { return conv == Convention::gl ? 47 - y : y; };
    int inside = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) {
        int wy = windowRow(y);
        bool in = x >= 8 && x < 24 && wy >= 4 && wy < 14;
        glm::vec4 p = c.read(x, y);
        if (in) {
          ++inside;
          EXPECT_EQ(p, glm::vec4(0.25f, 0.0f, 0.75f, 0.0f));  // G and A masked off
          // z_ndc = 0.5 maps to 0.2 + 0.5 * 0.4 (Vulkan) or 0.2 + 0.75 * 0.4 (GL's -1..1).
          float expected = conv == Convention::vulkan ? 0.4f : 0.5f;
          EXPECT_NEAR(d.read(x, y), expected, 1e-6f);
        } else {
          EXPECT_EQ(p, glm::vec4(0.0f));
          EXPECT_EQ(d.read(x, y), 1.0f);
        }
      }
    EXPECT_EQ(inside, 16 * 10);
  }
}

TEST(OutputMerger, ScissorsAtTheEdgesOfInt32) {
  // Found by fuzz_raster: the scissor's far edge x + width - 1 overflowed int32. It is computed in
  // 64 bits (any offset, as GL allows); a negative extent is refused, as GL and Vulkan do.
  std::vector<TestVertex> v = {{{-1, -1, 0.5f, 1}, glm::vec4(1)},
                               {{3, -1, 0.5f, 1}, glm::vec4(1)},
                               {{-1, 3, 0.5f, 1}, glm::vec4(1)}};
  const int32_t lo = std::numeric_limits<int32_t>::min(), hi = std::numeric_limits<int32_t>::max();
  struct Case {
    Rect r;
    int x0, y0, x1, y1;  // the pixels expected inside (inclusive), or x0 > x1 for none
  };
  const Case cases[] = {{{lo, lo, hi, hi}, 1, 0, 0, 11},  // far edge lo + hi - 1 = -2: empty
                        {{lo + 5, 3, hi, 4}, 0, 3, 3, 6}, {{-5, 2, hi, 3}, 0, 2, 15, 4},
                        {{hi, 0, hi, 100}, 1, 0, 0, 11},  {{5, hi - 1, hi, hi}, 1, 0, 0, 11},
                        {{-40, -40, 45, 48}, 0, 0, 4, 7}, {{lo, 0, 0, 12}, 1, 0, 0, 11}};
  for (const Case& k : cases) {
    ColorTarget c(16, 12, Format::rgba8Unorm);
    c.clear(glm::vec4(0.0f));
    PipelineState st;
    st.scissor = k.r;
    drawList(v, st, Framebuffer{&c, nullptr}, ConstFS{});
    for (int y = 0; y < 12; ++y)
      for (int x = 0; x < 16; ++x) {
        const bool in = x >= k.x0 && x <= k.x1 && y >= k.y0 && y <= k.y1;
        ASSERT_EQ(c.read8(x, y).r, in ? 255 : 0) << k.r.x << " " << k.r.y << " " << x << "," << y;
      }
  }
  ColorTarget c(16, 12, Format::rgba8Unorm);
  PipelineState st;
  st.scissor = Rect{0, 0, -1, 5};
  EXPECT_THROW(drawList(v, st, Framebuffer{&c, nullptr}, ConstFS{}), std::invalid_argument);
  st.scissor = Rect{0, 0, 5, lo};
  EXPECT_THROW(drawList(v, st, Framebuffer{&c, nullptr}, ConstFS{}), std::invalid_argument);
}

TEST(InputAssembly, IndexTypesAndOutOfRangeIndices) {
  std::vector<TestVertex> v = {{{-1, -1, 0.5f, 1}, glm::vec4(1)},
                               {{3, -1, 0.5f, 1}, glm::vec4(1)},
                               {{-1, 3, 0.5f, 1}, glm::vec4(1)}};
  ColorTarget c(8, 8, Format::rgba8Unorm);
  const uint8_t i8[3] = {0, 1, 2};
  const uint16_t i16[3] = {0, 1, 2};
  for (IndexType type : {IndexType::u8, IndexType::u16}) {
    c.clear(glm::vec4(0.0f));
    DrawCall call;
    call.vertexCount = 3;
    call.indexType = type;
    call.indices =
        type == IndexType::u8 ? static_cast<const void*>(i8) : static_cast<const void*>(i16);
    call.indexCount = 3;
    draw(call, Framebuffer{&c, nullptr}, PassVS{v.data()}, ColorFS{});
    EXPECT_EQ(c.read8(4, 4).x, 255);
  }
  const uint32_t bad[3] = {0, 1, 7};
  DrawCall call;
  call.vertexCount = 3;
  call.indexType = IndexType::u32;
  call.indices = bad;
  call.indexCount = 3;
  c.clear(glm::vec4(0.0f));
  EXPECT_THROW(draw(call, Framebuffer{&c, nullptr}, PassVS{v.data()}, ColorFS{}),
               std::invalid_argument);
  EXPECT_EQ(c.read8(4, 4).x, 0);  // nothing drawn
}

TEST(Targets, AbsurdSizesAreRefusedClearly) {
  EXPECT_THROW(ColorTarget(0, 10, Format::rgba8Unorm), std::invalid_argument);
  EXPECT_THROW(ColorTarget(16385, 10, Format::rgba8Unorm), std::invalid_argument);
  EXPECT_THROW(DepthTarget(10, -3), std::invalid_argument);
  try {
    ColorTarget t(100000, 100000, Format::rgba32Float);
    FAIL() << "accepted 100000x100000";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100000x100000"), std::string::npos) << e.what();
  }
}

namespace {
// Throws when it shades triangle `throwOn`: the draw stops in the middle of pass 2 of
// hidden-surface removal, after pass 1 has recorded that triangle as the owner of its pixels.
// (One type for the failing and the following draw: the winner buffer is per functor type.)
struct ThrowingFS {
  int throwOn = -1;
  template <class T>
  void operator()(const ColorVaryings<T>& in, Fragment<T>& frag) const {
    if (frag.gl_PrimitiveID == throwOn) throw std::runtime_error("functor failed");
    frag.color = in.color;
  }
};
}  // namespace

TEST(FragmentStage, AnExceptionFromAFunctorLeavesTheNextDrawIntact) {
  // The exception reaches the caller, and the per-thread winner buffer of hidden-surface removal
  // is left clean. The next draw's triangle covers only half of its bounding box: a stale owner
  // left in the other half would be shaded there as if the new triangle covered it.
  setThreadCount(1);  // one thread: the next draw reuses the same per-thread buffer
  std::vector<TestVertex> full = {{{-1, -1, 0.5f, 1}, {1, 0, 0, 1}},
                                  {{3, -1, 0.5f, 1}, {1, 0, 0, 1}},
                                  {{-1, 3, 0.5f, 1}, {1, 0, 0, 1}}};
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  ColorTarget a(64, 64, Format::rgba8Unorm);
  DepthTarget da(64, 64);
  a.clear(glm::vec4(0.0f));
  da.clear(1.0f);
  EXPECT_THROW(drawList(full, st, Framebuffer{&a, &da}, ThrowingFS{0}), std::runtime_error);
  // A right triangle with its corner at pixel (2, 2) and legs 28 pixels long.
  std::vector<TestVertex> half = {{windowToClip(2, 2, 64, 64, 0.4f), {0, 1, 0, 1}},
                                  {windowToClip(30, 2, 64, 64, 0.4f), {0, 1, 0, 1}},
                                  {windowToClip(2, 30, 64, 64, 0.4f), {0, 1, 0, 1}}};
  a.clear(glm::vec4(0.0f));
  da.clear(1.0f);
  DrawStats s = drawList(half, st, Framebuffer{&a, &da}, ThrowingFS{-1});
  int inside = 0;
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      // Centres clear of the diagonal x + y = 32 (whose centres the fill rule decides).
      const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
      const bool in = cx > 2 && cy > 2 && cx + cy < 32 - 0.01f;
      const bool out = cx < 2 || cy < 2 || cx + cy > 32 + 0.01f;
      if (in) {
        ++inside;
        EXPECT_EQ(a.read8(x, y), glm::u8vec4(0, 255, 0, 255)) << x << "," << y;
      } else if (out) {
        EXPECT_EQ(a.read8(x, y), glm::u8vec4(0, 0, 0, 0)) << x << "," << y;
      }
    }
  }
  EXPECT_GT(inside, 300);
  // The 28 centres on the diagonal go to one side or the other by the fill rule; nothing else.
  EXPECT_TRUE(s.fragments == uint64_t(inside) || s.fragments == uint64_t(inside + 28))
      << s.fragments << " fragments, " << inside << " inside";
  setThreadCount(0);
}

namespace {
// Colour = the share of its quad's lanes that are not helpers: an output that depends on
// gl_HelperInvocation, as a loop that runs until the quad's real lanes are done does.
template <bool kDeclared>
struct LiveLanesFS {
  static constexpr bool readsHelperInvocation = kDeclared;
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>& frag) const {
    const unsigned helpers = frag.gl_HelperInvocation.bits();
    const int live = 4 - __builtin_popcount(helpers);
    frag.color = glm::vec<4, T>(T(float(live) / 4.0f), T(0.0f), T(0.0f), T(1.0f));
  }
};
}  // namespace

TEST(FragmentStage, HiddenSurfaceRemovalDoesNotChangeWhatAFunctorObserves) {
  // Hand-checked case: a screen-filling triangle A (z 0.5), then a nearer rectangle B (z 0.3)
  // whose right edge x = 31 splits the quads of columns 30 and 31. In submission order A is
  // shaded on whole quads (four live lanes), so every pixel of A left visible is 1.0 (255). With
  // hidden surfaces removed first, A would be shaded in column 31 with only its two visible lanes
  // live and read 0.5 (128) there.
  std::vector<TestVertex> v = {{{-1, -1, 0.5f, 1}, glm::vec4(1)},
                               {{3, -1, 0.5f, 1}, glm::vec4(1)},
                               {{-1, 3, 0.5f, 1}, glm::vec4(1)}};
  const glm::vec4 b00 = windowToClip(0, 0, 64, 64, 0.3f), b10 = windowToClip(31, 0, 64, 64, 0.3f),
                  b01 = windowToClip(0, 64, 64, 64, 0.3f), b11 = windowToClip(31, 64, 64, 64, 0.3f);
  for (glm::vec4 p : {b00, b10, b11, b00, b11, b01}) v.push_back({p, glm::vec4(1)});
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  for (bool simd : {true, false}) {
    setSimdEnabled(simd);
    ColorTarget c(64, 64, Format::rgba8Unorm);
    DepthTarget d(64, 64);
    c.clear(glm::vec4(0.0f));
    d.clear(1.0f);
    ASSERT_NO_THROW(drawList(v, st, Framebuffer{&c, &d}, LiveLanesFS<true>{}));
    for (int y = 0; y < 64; ++y) {
      for (int x = 31; x < 64; ++x) ASSERT_EQ(c.read8(x, y).x, 255) << x << "," << y;
      EXPECT_GT(c.read8(0, y).x, 0) << y;  // B was drawn
    }
    // Undeclared, the read is refused while hidden surfaces are removed, never a silently
    // different image; in submission order (blending on, say) it is allowed.
    c.clear(glm::vec4(0.0f));
    d.clear(1.0f);
    EXPECT_THROW(drawList(v, st, Framebuffer{&c, &d}, LiveLanesFS<false>{}), std::logic_error);
    PipelineState blended = st;
    blended.blend.enable = true;  // ONE, ZERO: the same colours, drawn in submission order
    c.clear(glm::vec4(0.0f));
    d.clear(1.0f);
    EXPECT_NO_THROW(drawList(v, blended, Framebuffer{&c, &d}, LiveLanesFS<false>{}));
    EXPECT_EQ(c.read8(31, 5).x, 255);
  }
  setSimdEnabled(true);
}
