// The render pass (render_pass.h): a frame recorded into one pass and done tile by tile in the
// tiles' own buffers gives exactly the bytes of the same draws done one after another straight
// into the attachments (the independent path here), for every convention, format, thread count
// and lane type, starting from clear values or from what the attachments held.
#include <gtest/gtest.h>

#include <random>

#include "shaders.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// Discards the lanes whose red exceeds 0.7 (late depth).
struct DiscardFS {
  static constexpr bool discards = true;
  template <class T>
  void operator()(const ColorVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = in.color;
    frag.discard(in.color.x > T(0.7f));
  }
};

struct ThrowFS {
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>&) const {
    throw std::runtime_error("from the functor");
  }
};

struct Draw {
  std::vector<TestVertex> vertices;
  PipelineState state;
  int functor = 0;  // 0 ColorFS, 1 ConstFS, 2 DiscardFS
};

// Thirty draws of 150 overlapping perspective triangles each, some crossing the near plane, with
// the states that take different paths through a tile: opaque (hidden-surface removal), blended,
// scissored, discarding, colour writes masked (depth only), no depth test, other compare ops.
std::vector<Draw> frame(Convention convention) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), wv(0.3f, 4.0f), c(0.0f, 1.0f);
  std::vector<Draw> draws;
  for (int d = 0; d < 30; ++d) {
    Draw dr;
    for (int i = 0; i < 150; ++i) {
      glm::vec2 centre(u(rng), u(rng));
      float size = (i % 40 == 0) ? 2.0f : 0.1f;
      for (int k = 0; k < 3; ++k) {
        float w = wv(rng);
        glm::vec2 p = centre + size * glm::vec2(u(rng), u(rng));
        float z = (i % 61 == 0 && k == 0) ? -0.5f * w : c(rng) * w;
        dr.vertices.push_back({glm::vec4(p * w, z, w), glm::vec4(c(rng), c(rng), c(rng), 0.6f)});
      }
    }
    PipelineState& st = dr.state;
    st.convention = convention;
    st.depth = {true, true, CompareOp::lessOrEqual};
    switch (d % 6) {
      case 0:  // opaque: hidden-surface removal
        break;
      case 1:
        st.blend.enable = true;
        st.blend.srcColorFactor = BlendFactor::srcAlpha;
        st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
        st.depth.writeEnable = false;
        break;
      case 2:
        st.scissor = Rect{37, 21, 150, 111};
        dr.functor = 1;
        break;
      case 3:
        dr.functor = 2;
        break;
      case 4:
        st.blend.writeMask = 0;  // depth only
        st.depth.compareOp = CompareOp::less;
        break;
      case 5:
        st.depth = {false, false, CompareOp::always};
        st.blend.writeMask = R | B | A;
        break;
    }
    draws.push_back(std::move(dr));
  }
  return draws;
}

DrawStats drawOne(const Draw& d, const Framebuffer& fb) {
  switch (d.functor) {
    case 1:
      return drawList(d.vertices, d.state, fb, ConstFS{glm::vec4(0.9f, 0.4f, 0.1f, 1.0f)});
    case 2:
      return drawList(d.vertices, d.state, fb, DiscardFS{});
    default:
      return drawList(d.vertices, d.state, fb);
  }
}

struct Result {
  std::vector<uint8_t> color;
  std::vector<float> depth;
  DrawStats stats;
};

// A pattern that is not a clear value: what "keep the contents" must start from.
void fillPattern(ColorTarget& color, DepthTarget& depth) {
  for (int32_t y = 0; y < color.height(); ++y) {
    for (int32_t x = 0; x < color.width(); ++x) {
      uint8_t* p = color.row(y) + size_t(x) * bytesPerPixel(color.format());
      for (size_t b = 0; b < bytesPerPixel(color.format()); ++b)
        p[b] = uint8_t((x * 7 + y * 13 + int(b) * 29) & 0x3f);  // small halves and floats too
      depth.row(y)[x] = 0.25f + 0.5f * float((x + y) % 17) / 17.0f;
    }
  }
}

Result render(Convention convention, Format format, bool usePass, bool clear, int threads,
              bool simd, int32_t w = 333, int32_t h = 257) {
  setThreadCount(threads);
  setSimdEnabled(simd);
  ColorTarget color(w, h, format);
  DepthTarget depth(w, h);
  fillPattern(color, depth);
  const glm::vec4 clearColor(0.1f, 0.2f, 0.3f, 1.0f);
  Result r;
  const std::vector<Draw> draws = frame(convention);
  if (usePass) {
    RenderPass pass(Framebuffer{&color, &depth}, clear ? std::optional(clearColor) : std::nullopt,
                    clear ? std::optional(1.0f) : std::nullopt);
    for (const Draw& d : draws) r.stats += drawOne(d, pass.framebuffer());
    EXPECT_EQ(pass.recordedDraws(), draws.size());
    r.stats += pass.end();
    EXPECT_EQ(pass.recordedDraws(), 0u);
  } else {
    if (clear) {
      color.clear(clearColor);
      depth.clear(1.0f);
    }
    for (const Draw& d : draws) r.stats += drawOne(d, Framebuffer{&color, &depth});
  }
  r.color.assign(color.data(), color.data() + size_t(h) * color.rowPitch());
  r.depth.assign(depth.data(), depth.data() + size_t(w) * size_t(h));
  setThreadCount(0);
  setSimdEnabled(true);
  return r;
}

void expectSame(const Result& a, const Result& b, const char* what) {
  EXPECT_TRUE(a.color == b.color) << what << ": colour bytes differ";
  EXPECT_TRUE(std::memcmp(a.depth.data(), b.depth.data(), a.depth.size() * 4) == 0 &&
              a.depth.size() == b.depth.size())
      << what << ": depth differs";
  EXPECT_EQ(a.stats.setupTriangles, b.stats.setupTriangles) << what;
  EXPECT_EQ(a.stats.quads, b.stats.quads) << what;
  EXPECT_EQ(a.stats.fragments, b.stats.fragments) << what;
  EXPECT_EQ(a.stats.helperLanes, b.stats.helperLanes) << what;
  EXPECT_EQ(a.stats.earlyRejected, b.stats.earlyRejected) << what;
  EXPECT_EQ(a.stats.written, b.stats.written) << what;
}

}  // namespace

TEST(RenderPass, SameBytesAsDrawingEachDrawInTurn) {
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    for (Format f :
         {Format::rgba8Unorm, Format::rgba8Srgb, Format::rgba16Float, Format::rgba32Float}) {
      for (bool clear : {true, false}) {
        SCOPED_TRACE(testing::Message() << (conv == Convention::gl ? "gl" : "vulkan") << " format "
                                        << int(f) << (clear ? " clear" : " load"));
        const Result direct = render(conv, f, false, clear, 2, true);
        const Result pass = render(conv, f, true, clear, 2, true);
        expectSame(direct, pass, "pass vs draws in turn");
        // Something was drawn, and the pass did not just keep the pattern or the clear.
        EXPECT_GT(direct.stats.written, 100000u);
      }
    }
  }
}

TEST(RenderPass, SameBytesForEveryThreadCountAndLaneType) {
  const Result ref = render(Convention::vulkan, Format::rgba8Unorm, false, true, 1, false);
  for (int threads : {1, 2, 7}) {
    for (bool simd : {true, false}) {
      SCOPED_TRACE(testing::Message() << threads << " threads, simd " << simd);
      expectSame(ref, render(Convention::vulkan, Format::rgba8Unorm, true, true, threads, simd),
                 "pass");
    }
  }
}

TEST(RenderPass, SmallAndLargeTargets) {
  // One tile smaller than a tile; and a target large enough to be written back with
  // non-temporal stores (over 4 MiB), with odd sizes.
  for (auto [w, h] : {std::pair{5, 3}, std::pair{63, 65}, std::pair{1499, 1001}}) {
    SCOPED_TRACE(testing::Message() << w << "x" << h);
    for (Convention conv : {Convention::vulkan, Convention::gl})
      expectSame(render(conv, Format::rgba8Unorm, false, true, 2, true, w, h),
                 render(conv, Format::rgba8Unorm, true, true, 2, true, w, h), "pass");
  }
}

TEST(RenderPass, AnEmptyPassOnlyClears) {
  ColorTarget color(130, 70, Format::rgba8Unorm), expected(130, 70, Format::rgba8Unorm);
  DepthTarget depth(130, 70);
  fillPattern(color, depth);
  {
    RenderPass pass(Framebuffer{&color, &depth}, glm::vec4(0.5f, 0.25f, 1.0f, 1.0f), 0.75f);
    EXPECT_EQ(pass.end().quads, 0u);
  }
  expected.clear(glm::vec4(0.5f, 0.25f, 1.0f, 1.0f));
  EXPECT_EQ(0, std::memcmp(color.data(), expected.data(), 70 * color.rowPitch()));
  for (int32_t y = 0; y < 70; ++y)
    for (int32_t x = 0; x < 130; ++x) ASSERT_EQ(depth.read(x, y), 0.75f);
  // Without clear values the attachments keep what they hold.
  ColorTarget kept = color;
  {
    RenderPass pass(Framebuffer{&color, &depth});
    pass.end();
  }
  EXPECT_EQ(0, std::memcmp(color.data(), kept.data(), 70 * color.rowPitch()));
}

TEST(RenderPass, NotEndedLeavesTheAttachmentsAlone) {
  ColorTarget color(100, 100, Format::rgba8Unorm);
  DepthTarget depth(100, 100);
  fillPattern(color, depth);
  const ColorTarget before = color;
  {
    RenderPass pass(Framebuffer{&color, &depth}, glm::vec4(1.0f), 1.0f);
    for (const Draw& d : frame(Convention::vulkan)) drawOne(d, pass.framebuffer());
    EXPECT_EQ(pass.recordedDraws(), 30u);
  }
  EXPECT_EQ(0, std::memcmp(color.data(), before.data(), 100 * color.rowPitch()));
}

TEST(RenderPass, RefusesWhatItCannotRecord) {
  ColorTarget color(64, 64, Format::rgba8Unorm), other(64, 64, Format::rgba8Unorm);
  DepthTarget depth(64, 64);
  RenderPass pass(Framebuffer{&color, &depth});
  const std::vector<Draw> vk = frame(Convention::vulkan), gl = frame(Convention::gl);
  drawOne(vk[0], pass.framebuffer());
  // The other convention: its tiles would be other pixels.
  EXPECT_THROW(drawOne(gl[0], pass.framebuffer()), std::invalid_argument);
  // Other attachments named with this pass.
  EXPECT_THROW(drawOne(vk[1], Framebuffer{&other, &depth, &pass}), std::invalid_argument);
  EXPECT_THROW(drawOne(vk[1], Framebuffer{&color, nullptr, &pass}), std::invalid_argument);
  // A traced draw.
  PixelTrace trace;
  trace.x = trace.y = 10;
  DrawCall call;
  call.state = vk[0].state;
  call.vertexCount = uint32_t(vk[0].vertices.size());
  EXPECT_THROW(
      drawTraced(call, pass.framebuffer(), PassVS{vk[0].vertices.data()}, ColorFS{}, trace),
      std::invalid_argument);
  EXPECT_EQ(pass.recordedDraws(), 1u);  // only the first was taken
  EXPECT_THROW(RenderPass(Framebuffer{}), std::invalid_argument);
  DepthTarget small(32, 32);
  EXPECT_THROW(RenderPass(Framebuffer{&color, &small}), std::invalid_argument);
}

TEST(RenderPass, AFunctorsExceptionEndsThePass) {
  ColorTarget color(200, 200, Format::rgba8Unorm);
  DepthTarget depth(200, 200);
  RenderPass pass(Framebuffer{&color, &depth}, glm::vec4(0.0f), 1.0f);
  const std::vector<Draw> draws = frame(Convention::vulkan);
  drawList(draws[0].vertices, draws[0].state, pass.framebuffer(), ThrowFS{});
  EXPECT_THROW(pass.end(), std::runtime_error);
  EXPECT_EQ(pass.recordedDraws(), 0u);
  // The pass records again afterwards.
  drawOne(draws[0], pass.framebuffer());
  EXPECT_GT(pass.end().quads, 0u);
}

namespace {

// The frame's draws with a viewport offset into the target and one scissored off it, drawn into
// `fb` (a pass's framebuffer or the attachments themselves) in two halves; a pass ends after
// each half, so the second starts from what the first wrote back.
void twoHalves(const Framebuffer& fb, RenderPass* pass) {
  std::vector<Draw> draws = frame(Convention::vulkan);
  for (size_t i = 0; i < draws.size(); ++i) {
    if (i % 5 == 1) draws[i].state.viewport = Viewport{40.5f, -13.0f, 200.0f, 150.0f, 0.0f, 1.0f};
    if (i == 7) draws[i].state.scissor = Rect{5000, 5000, 10, 10};  // nothing to draw
  }
  for (size_t i = 0; i < draws.size(); ++i) {
    drawOne(draws[i], fb);
    if (pass && i == draws.size() / 2) pass->end();
  }
  if (pass) pass->end();
}

}  // namespace

TEST(RenderPass, ColourOnlyDepthOnlyViewportsAndASecondEnd) {
  for (int attachments : {1, 2, 3}) {  // colour, depth, both
    SCOPED_TRACE(attachments);
    ColorTarget c1(301, 203, Format::rgba16Float), c2 = c1;
    DepthTarget d1(301, 203), d2 = d1;
    fillPattern(c1, d1);
    fillPattern(c2, d2);
    Framebuffer direct{attachments & 1 ? &c1 : nullptr, attachments & 2 ? &d1 : nullptr};
    Framebuffer attached{attachments & 1 ? &c2 : nullptr, attachments & 2 ? &d2 : nullptr};
    twoHalves(direct, nullptr);
    RenderPass pass(attached);
    twoHalves(pass.framebuffer(), &pass);
    EXPECT_EQ(0, std::memcmp(c1.data(), c2.data(), 203 * c1.rowPitch()));
    EXPECT_EQ(0, std::memcmp(d1.data(), d2.data(), 301 * 203 * sizeof(float)));
  }
}

TEST(RenderPass, LargeFloatTargetsWrittenBackWithStreamingStores) {
  // 1499 x 1001 rgba32Float is 24 MB: written back with non-temporal stores (rows 16-byte
  // aligned or not, as the odd width makes them).
  for (Format f : {Format::rgba32Float, Format::rgba16Float}) {
    SCOPED_TRACE(int(f));
    expectSame(render(Convention::gl, f, false, true, 2, true, 1499, 1001),
               render(Convention::gl, f, true, true, 2, true, 1499, 1001), "pass");
  }
}
