// Determinism: identical bytes for every thread count, for the SIMD and scalar lanes, from run to
// run, and with a pixel trace attached.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "shaders.h"
#include "tessera/shading/color.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// A scene that exercises everything order-sensitive: 4000 overlapping, alpha-blended,
// perspective triangles over many tiles, some crossing the near plane, some far outside.
std::vector<TestVertex> busyScene() {
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), wv(0.3f, 4.0f), c(0.0f, 1.0f);
  std::vector<TestVertex> v;
  for (int i = 0; i < 4000; ++i) {
    glm::vec2 centre(u(rng), u(rng));
    float size = (i % 50 == 0) ? 3.0f : 0.08f;
    for (int k = 0; k < 3; ++k) {
      float w = wv(rng);
      glm::vec2 p = centre + size * glm::vec2(u(rng), u(rng));
      float z = (i % 97 == 0 && k == 0) ? -0.5f * w : c(rng) * w;  // some cross the near plane
      v.push_back(
          {glm::vec4(p * w, z, w), glm::vec4(c(rng), c(rng), c(rng), 0.3f + 0.5f * c(rng))});
    }
  }
  return v;
}

// Blended: every fragment shaded in submission order. Opaque (alpha 1, no blending, as every
// glTF scene's default path): hidden surfaces are removed before shading.
std::vector<uint8_t> render(Format f, bool depthTest, int threads, bool simd, bool opaque = false) {
  setThreadCount(threads);
  setSimdEnabled(simd);
  ColorTarget color(333, 257, f);  // odd sizes: partial quads and tiles at the edges
  DepthTarget depth(333, 257);
  color.clear(glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  depth.clear(1.0f);
  PipelineState st;
  st.blend.enable = !opaque;
  st.blend.srcColorFactor = BlendFactor::srcAlpha;
  st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  st.depth = {depthTest, depthTest, CompareOp::lessOrEqual};
  std::vector<TestVertex> v = busyScene();
  if (opaque)
    for (auto& tv : v) tv.color.w = 1.0f;
  drawList(v, st, Framebuffer{&color, &depth});
  std::vector<uint8_t> bytes(color.data(), color.data() + color.sizeBytes());
  const uint8_t* d = reinterpret_cast<const uint8_t*>(depth.data());
  bytes.insert(bytes.end(), d, d + size_t(333) * 257 * 4);
  setThreadCount(0);
  setSimdEnabled(true);
  return bytes;
}

}  // namespace

TEST(Determinism, SameBytesForEveryThreadCountAndLaneType) {
  for (Format f : {Format::rgba8Srgb, Format::rgba16Float, Format::rgba32Float}) {
    for (bool depthTest : {false, true}) {
      for (bool opaque : {false, true}) {
        std::vector<uint8_t> ref = render(f, depthTest, 1, false, opaque);
        for (int threads : {1, 2, 8}) {
          for (bool simd : {true, false}) {
            if (threads == 1 && !simd) continue;
            EXPECT_TRUE(render(f, depthTest, threads, simd, opaque) == ref)
                << formatName(f) << " depth " << depthTest << " opaque " << opaque << " threads "
                << threads << " simd " << simd;
          }
        }
        EXPECT_TRUE(render(f, depthTest, 2, true, opaque) == ref) << "repeat run";
      }
    }
  }
}

TEST(Determinism, SceneIsNotTrivial) {
  // Guard against a determinism test that passes because nothing was drawn.
  std::vector<uint8_t> a = render(Format::rgba8Unorm, false, 2, true);
  std::set<uint32_t> colours;
  for (size_t i = 0; i + 3 < size_t(333) * 257 * 4; i += 4)
    colours.insert(uint32_t(a[i]) | uint32_t(a[i + 1]) << 8 | uint32_t(a[i + 2]) << 16);
  EXPECT_GT(colours.size(), 10000u);
}

TEST(Trace, TracedRenderWritesTheSameBytesAndRecordsEveryFragment) {
  std::vector<TestVertex> v = busyScene();
  const int w = 333, h = 257;
  PipelineState st;
  st.blend.enable = true;
  st.blend.srcColorFactor = BlendFactor::srcAlpha;
  st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  st.depth = {true, true, CompareOp::less};
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    st.convention = conv;
    DrawCall call;
    call.state = st;
    call.vertexCount = uint32_t(v.size());
    ColorTarget a(w, h, Format::rgba8Unorm), b(w, h, Format::rgba8Unorm);
    DepthTarget da(w, h), db(w, h);
    draw(call, Framebuffer{&a, &da}, PassVS{v.data()}, ColorFS{});
    PixelTrace trace;
    trace.x = 170;
    trace.y = 101;
    drawTraced(call, Framebuffer{&b, &db}, PassVS{v.data()}, ColorFS{}, trace);
    ASSERT_EQ(std::vector<uint8_t>(a.data(), a.data() + a.sizeBytes()),
              std::vector<uint8_t>(b.data(), b.data() + b.sizeBytes()));

    // The trace lists exactly the triangles that cover the pixel, in submission order: count
    // them independently with additive blending of one triangle at a time.
    std::vector<uint32_t> expected;
    for (uint32_t tri = 0; tri < v.size() / 3; ++tri) {
      ColorTarget one(w, h, Format::rgba32Float);
      one.clear(glm::vec4(0.0f));
      PipelineState s1;
      s1.convention = conv;
      s1.blend = additive();
      std::vector<TestVertex> t(v.begin() + tri * 3, v.begin() + tri * 3 + 3);
      drawList(t, s1, Framebuffer{&one, nullptr}, ConstFS{});
      if (one.read(170, 101).x != 0.0f) expected.push_back(tri);
    }
    std::vector<uint32_t> got;
    for (const FragmentRecord& r : trace.fragments) got.push_back(r.primitiveId);
    EXPECT_EQ(got, expected);
    ASSERT_GE(expected.size(), 3u) << "pick a busier pixel";
    // The last fragment that passed the depth test wrote the pixel's final colour.
    const FragmentRecord* last = nullptr;
    for (const FragmentRecord& r : trace.fragments)
      if (r.written) last = &r;
    ASSERT_NE(last, nullptr);
    EXPECT_EQ(last->varyings.size(), 4u);
    EXPECT_EQ(last->color, glm::vec4(last->varyings[0], last->varyings[1], last->varyings[2],
                                     last->varyings[3]));
    // Every record's lane lies in its quad and matches the pixel.
    for (const FragmentRecord& r : trace.fragments) {
      int wx = r.quadX + (r.lane & 1), wy = r.quadY + (r.lane >> 1);
      EXPECT_EQ(wx, 170);
      EXPECT_EQ(conv == Convention::gl ? h - 1 - wy : wy, 101);
      EXPECT_TRUE((r.coverageMask >> r.lane) & 1u);
      if (!r.depthPassed) {
        EXPECT_FALSE(r.written);
        EXPECT_FALSE(r.depth < r.storedDepth);
      }
    }
  }
}

namespace {
// The same shading, declared impure: the pipeline then shades every fragment that passes the
// depth test in submission order, without removing hidden surfaces first.
struct ImmediateColorFS : ColorFS {
  static constexpr bool sideEffects = true;
};
}  // namespace

TEST(HiddenSurfaceRemoval, SameBytesAsShadingEveryFragmentInOrder) {
  std::vector<TestVertex> v = busyScene();
  for (auto& tv : v) tv.color.w = 1.0f;
  for (CompareOp op :
       {CompareOp::less, CompareOp::lessOrEqual, CompareOp::greater, CompareOp::always}) {
    for (bool depthTest : {true, false}) {
      for (bool simd : {true, false}) {
        setSimdEnabled(simd);
        PipelineState st;
        st.depth = {depthTest, true, op};
        ColorTarget a(333, 257, Format::rgba8Unorm), b(333, 257, Format::rgba8Unorm);
        DepthTarget da(333, 257), db(333, 257);
        da.clear(op == CompareOp::greater ? 0.0f : 1.0f);
        db.clear(op == CompareOp::greater ? 0.0f : 1.0f);
        DrawStats hsr = drawList(v, st, Framebuffer{&a, &da}, ColorFS{});
        DrawStats imm = drawList(v, st, Framebuffer{&b, &db}, ImmediateColorFS{});
        EXPECT_TRUE(std::equal(a.data(), a.data() + a.sizeBytes(), b.data())) << int(op);
        EXPECT_TRUE(std::equal(da.data(), da.data() + 333 * 257, db.data())) << int(op);
        // The point of it: fewer invocations for the same picture.
        EXPECT_LT(hsr.fragments, imm.fragments) << int(op) << " depth " << depthTest;
      }
    }
  }
  setSimdEnabled(true);
}

TEST(HiddenSurfaceRemoval, Avx2PassOneMatchesTheQuadPath) {
  // Pass 1 runs on rows of eight pixels in AVX2 where the CPU has it (resolve_avx2.h), and on
  // quads otherwise. Both must leave the same colour, depth and statistics: every compare op,
  // both conventions (GL flips rows), a scissor with odd edges, a depth range that clamps, and a
  // depth buffer holding NaN in places (the ordered and unordered compares differ there).
  std::vector<TestVertex> v = busyScene();
  for (auto& tv : v) tv.color.w = 1.0f;
  const bool avx2 = detail::avx2Enabled();
  if (!avx2) GTEST_SKIP() << "this CPU has no AVX2: only the quad path exists here";
  int compared = 0;
  for (int op = 0; op < 8; ++op) {
    for (Convention conv : {Convention::vulkan, Convention::gl}) {
      for (bool write : {true, false}) {
        PipelineState st;
        st.convention = conv;
        st.depth = {true, write, CompareOp(op)};
        st.scissor = Rect{13, 7, 301, 239};
        st.viewport = Viewport{0, 0, 333, 257, 0.2f, 0.9f};
        std::vector<uint8_t> result[2];
        DrawStats stats[2];
        for (int pass = 0; pass < 2; ++pass) {
          detail::setAvx2Enabled(pass == 0);
          ColorTarget c(333, 257, Format::rgba8Unorm);
          DepthTarget d(333, 257);
          d.clear(0.5f);
          for (int y = 0; y < 257; y += 3) d.data()[size_t(y) * 333 + size_t(y % 333)] = NAN;
          stats[pass] = drawList(v, st, Framebuffer{&c, &d}, ColorFS{});
          result[pass].assign(c.data(), c.data() + c.sizeBytes());
          const uint8_t* db = reinterpret_cast<const uint8_t*>(d.data());
          result[pass].insert(result[pass].end(), db, db + size_t(333) * 257 * 4);
        }
        EXPECT_TRUE(result[0] == result[1]) << "op " << op << " gl " << (conv == Convention::gl);
        EXPECT_EQ(stats[0].earlyRejected, stats[1].earlyRejected) << "op " << op;
        EXPECT_EQ(stats[0].fragments, stats[1].fragments) << "op " << op;
        ++compared;
      }
    }
  }
  detail::setAvx2Enabled(avx2);
  EXPECT_EQ(compared, 32);
}

TEST(Trace, TracedOpaqueDrawWritesTheSameBytesAsTheUntracedOne) {
  // Opaque pure shading takes hidden-surface removal; untraced, its pass 1 may run in AVX2 while a
  // traced draw records it quad by quad. The bytes must not differ, and the trace must tell the
  // pixel's history as submission order and the depth test decide it.
  std::vector<TestVertex> v = busyScene();
  for (auto& tv : v) tv.color.w = 1.0f;
  const int w = 333, h = 257, px = 170, py = 101;
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    DrawCall call;
    call.state.convention = conv;
    call.state.depth = {true, true, CompareOp::less};
    call.vertexCount = uint32_t(v.size());
    ColorTarget a(w, h, Format::rgba8Unorm), b(w, h, Format::rgba8Unorm);
    DepthTarget da(w, h), db(w, h);
    DrawStats sa = draw(call, Framebuffer{&a, &da}, PassVS{v.data()}, ColorFS{});
    PixelTrace trace;
    trace.x = px;
    trace.y = py;
    DrawStats sb = drawTraced(call, Framebuffer{&b, &db}, PassVS{v.data()}, ColorFS{}, trace);
    EXPECT_TRUE(std::equal(a.data(), a.data() + a.sizeBytes(), b.data()));
    EXPECT_TRUE(std::equal(da.data(), da.data() + w * h, db.data()));
    EXPECT_EQ(sa.earlyRejected, sb.earlyRejected);
    EXPECT_EQ(sa.quads, sb.quads);

    // Independently: the triangles covering the pixel, in submission order (additive blending of
    // one triangle at a time), and the depth each has there (a depth-only draw of each).
    std::vector<uint32_t> expected;
    std::vector<float> expectedDepth;
    for (uint32_t tri = 0; tri < v.size() / 3; ++tri) {
      ColorTarget one(w, h, Format::rgba32Float);
      DepthTarget oneDepth(w, h);
      one.clear(glm::vec4(0.0f));
      oneDepth.clear(1.0f);
      PipelineState s1;
      s1.convention = conv;
      s1.blend = additive();
      s1.depth = {true, true, CompareOp::always};
      std::vector<TestVertex> t(v.begin() + tri * 3, v.begin() + tri * 3 + 3);
      drawList(t, s1, Framebuffer{&one, &oneDepth}, ConstFS{});
      if (one.read(px, py).x != 0.0f) {
        expected.push_back(tri);
        expectedDepth.push_back(oneDepth.data()[size_t(py) * size_t(w) + size_t(px)]);
      }
    }
    ASSERT_GE(expected.size(), 3u) << "pick a busier pixel";
    ASSERT_EQ(trace.fragments.size(), expected.size());
    float best = 1.0f;  // the cleared depth
    size_t winner = expected.size();
    for (size_t i = 0; i < expected.size(); ++i) {
      const FragmentRecord& r = trace.fragments[i];
      EXPECT_EQ(r.primitiveId, expected[i]) << i;
      EXPECT_EQ(r.depth, expectedDepth[i]) << i;
      EXPECT_TRUE(r.depthTested && r.earlyDepth) << i;
      EXPECT_EQ(r.storedDepth, best) << i;
      EXPECT_EQ(r.depthPassed, expectedDepth[i] < best) << i;
      if (r.depthPassed) {
        best = expectedDepth[i];
        winner = i;
      }
    }
    ASSERT_LT(winner, expected.size());
    // Only the last fragment to pass was shaded and written; its colour is in the image.
    for (size_t i = 0; i < expected.size(); ++i) {
      const FragmentRecord& r = trace.fragments[i];
      EXPECT_EQ(r.shaded, i == winner) << i;
      EXPECT_EQ(r.written, i == winner) << i;
    }
    const FragmentRecord& won = trace.fragments[winner];
    ASSERT_EQ(won.varyings.size(), 4u);
    EXPECT_EQ(won.color,
              glm::vec4(won.varyings[0], won.varyings[1], won.varyings[2], won.varyings[3]));
    const glm::u8vec4 pixel = b.read8(px, py);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(pixel[k], floatToUnorm8(won.color[k])) << k;
    EXPECT_EQ(db.data()[size_t(py) * size_t(w) + size_t(px)], best);
  }
}
