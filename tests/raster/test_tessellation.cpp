// The tessellation stage in the pipeline (tessellation.h): the three tessellators through draw(),
// the crack-free rule on welded seams, the cap, validation and determinism. The references are
// hand-checked cases: exact (dyadic) geometry whose coverage cannot change under subdivision,
// the standalone tessellators' own output, and edge lengths measured independently.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>
#include <tuple>
#include <vector>

#include "shaders.h"
#include "tessera/raster/pipeline.h"
#include "tessera/raster/tessellation.h"

namespace tessera {
namespace {

using test::ColorVaryings;
using test::PassVS;
using test::TestVertex;

constexpr int kW = 64, kH = 64;

// Counts covering fragments per pixel into R (additive, no depth test).
struct CountFS {
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(1.0f), T(0.0f), T(0.0f), T(1.0f));
  }
};

DrawCall countCall(uint32_t vertexCount, const std::vector<uint32_t>& indices) {
  DrawCall call;
  call.state.blend = test::additive();
  call.vertexCount = vertexCount;
  call.indexType = IndexType::u32;
  call.indices = indices.data();
  call.indexCount = uint32_t(indices.size());
  return call;
}

std::vector<float> coverageCounts(const DrawCall& call, const TestVertex* v,
                                  const Tessellation<ConstantEdgeFactor>* tess) {
  ColorTarget color(kW, kH, Format::rgba32Float);
  color.clear(glm::vec4(0.0f));
  Framebuffer fb{&color, nullptr};
  if (tess)
    draw(call, fb, PassVS{v}, CountFS{}, *tess);
  else
    draw(call, fb, PassVS{v}, CountFS{});
  std::vector<float> r(size_t(kW) * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      float px[4];
      std::memcpy(px, color.data() + size_t(y) * color.rowPitch() + size_t(x) * 16, 16);
      r[size_t(y) * kW + size_t(x)] = px[0];
    }
  return r;
}

// Corners at clip coordinates k / 16 (w = 1): every midpoint down to depth 3 is exact, so the
// sub-edges lie exactly on the patch's edges and the coverage of the union must be the patch's,
// each pixel covered once (the top-left rule on shared edges).
TEST(TessellationStage, UniformSubdivisionCoversThePatchExactlyOnce) {
  const TestVertex v[4] = {
      {{-0.875f, -0.75f, 0.5f, 1.0f}, {}},
      {{0.8125f, -0.625f, 0.5f, 1.0f}, {}},
      {{0.6875f, 0.875f, 0.5f, 1.0f}, {}},
      {{-0.5f, 0.5625f, 0.5f, 1.0f}, {}},
  };
  const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
  const DrawCall call = countCall(4, indices);
  const std::vector<float> plain = coverageCounts(call, v, nullptr);
  for (int depth = 1; depth <= 3; ++depth) {
    Tessellation<ConstantEdgeFactor> tess;
    tess.state.tessellator = Tessellator::uniform;
    tess.state.uniformDepth = depth;
    TessellationStats stats;
    tess.stats = &stats;
    const std::vector<float> sub = coverageCounts(call, v, &tess);
    EXPECT_EQ(stats.triangles, 2u << (2 * depth));
    EXPECT_EQ(stats.inputTriangles, 2u);
    EXPECT_EQ(stats.depth, depth);
    size_t covered = 0;
    for (size_t i = 0; i < sub.size(); ++i) {
      ASSERT_EQ(sub[i], plain[i]) << "pixel " << i % kW << "," << i / kW << " depth " << depth;
      ASSERT_LE(sub[i], 1.0f);
      covered += sub[i] == 1.0f;
    }
    EXPECT_GT(covered, size_t(kW * kH / 3));
  }
}

// A perspective strip: the adaptive tessellator splits until every final edge is at most the
// target on screen (measured here independently of the stage), and splits the near end more.
TEST(TessellationStage, AdaptiveEdgesEndWithinTheTarget) {
  VertexStageOutput v;
  v.stride = 4;
  // A floor from near (w = 1) to far (w = 8), clip coordinates.
  const glm::vec4 p[4] = {{-1, -1, 0.1f, 1}, {1, -1, 0.1f, 1}, {8, 7, 7.9f, 8}, {-8, 7, 7.9f, 8}};
  for (const glm::vec4& q : p) {
    v.position.push_back(q);
    for (int k = 0; k < 4; ++k) v.varyings.push_back(0.0f);
  }
  v.triangles = {0, 1, 2, 0, 2, 3};
  const Viewport vp{0, 0, 256, 256, 0, 1};
  Tessellation<ScreenSpaceEdgeFactor> tess;
  tess.edgeFactor.targetPixels = 6.0f;
  tess.state.maxDepth = 12;
  TessellationStats stats;
  tess.stats = &stats;
  runTessellationStage<ColorVaryings<float>>(tess, Convention::vulkan, vp, v);
  ASSERT_FALSE(stats.capped);
  ASSERT_LT(stats.depth, 12);
  ASSERT_EQ(v.triangles.size(), stats.triangles * 3);
  auto window = [&](uint32_t i) {
    const glm::vec4 c = v.position[i];
    return glm::vec2(c.x / c.w * 128.0f, c.y / c.w * 128.0f);
  };
  size_t nearTriangles = 0, farTriangles = 0;
  for (size_t t = 0; t < v.triangles.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const glm::vec2 a = window(v.triangles[t + size_t(e)]);
      const glm::vec2 b = window(v.triangles[t + size_t(e + 1) % 3]);
      ASSERT_LE(glm::length(b - a), 6.0f * 1.0001f);
    }
    (v.position[v.triangles[t]].w < 2.0f ? nearTriangles : farTriangles)++;
  }
  // The near eighth of the floor covers most of the screen, so it gets most of the triangles.
  EXPECT_GT(nearTriangles, farTriangles);
  EXPECT_GT(stats.triangles, 200u);
}

// A domain that moves each point by a function of its (per-side) varyings: without the weld the
// two sides of a seam put the shared edge's points in different places; with it, every point of
// the seam has one position, bit for bit, while the varyings stay the side's own.
struct SeamDomain {
  ColorVaryings<float> operator()(const TessPatch<ColorVaryings<float>>& p,
                                  glm::vec4& gl_Position) const {
    const ColorVaryings<float> r = InterpolateDomain{}(p, gl_Position);
    gl_Position.z += 0.25f * r.color.x;  // the "height" is the side's own uv
    return r;
  }
};

TEST(TessellationStage, WeldedSeamsShareEveryPosition) {
  // A square of two triangles whose diagonal is a seam: vertices 0, 2 and 3, 4 at the same
  // positions, with different colours (standing in for TEXCOORD_0).
  const glm::vec4 corner[4] = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}};
  auto build = [&](VertexStageOutput& v) {
    v = VertexStageOutput{};
    v.stride = 4;
    const int at[5] = {0, 1, 2, 0, 2};
    const float c[5] = {0.0f, 0.5f, 1.0f, 0.25f, 0.75f};
    for (int i = 0; i < 5; ++i) {
      v.position.push_back(corner[at[i]]);
      for (float x : {c[i], 0.0f, 0.0f, 1.0f}) v.varyings.push_back(x);
    }
    v.position.push_back(corner[3]);
    for (float x : {0.3f, 0.0f, 0.0f, 1.0f}) v.varyings.push_back(x);
    v.triangles = {0, 1, 2, 3, 4, 5};
  };
  const std::vector<glm::vec3> positions = {glm::vec3(corner[0]), glm::vec3(corner[1]),
                                            glm::vec3(corner[2]), glm::vec3(corner[0]),
                                            glm::vec3(corner[2]), glm::vec3(corner[3])};
  const std::vector<uint32_t> weld = weldPositions(positions);
  ASSERT_EQ(weld, (std::vector<uint32_t>{0, 1, 2, 0, 2, 5}));
  // The positions on the diagonal (x == y in clip space) of each patch's triangles.
  auto seamPoints = [](const VertexStageOutput& v, uint32_t patch) {
    std::set<std::tuple<float, float, float>> s;
    for (size_t t = 0; t < v.primitiveId.size(); ++t)
      if (v.primitiveId[t] == patch)
        for (int c = 0; c < 3; ++c) {
          const glm::vec4 q = v.position[v.triangles[3 * t + size_t(c)]];
          if (q.x == q.y) s.insert({q.x, q.y, q.z});
        }
    return s;
  };
  for (bool welded : {false, true}) {
    VertexStageOutput v;
    build(v);
    Tessellation<ConstantEdgeFactor, SeamDomain> tess;
    tess.state.tessellator = Tessellator::uniform;
    tess.state.uniformDepth = 3;
    if (welded) tess.state.weld = weld;
    runTessellationStage<ColorVaryings<float>>(tess, Convention::vulkan, Viewport{0, 0, 64, 64}, v);
    const auto a = seamPoints(v, 0), b = seamPoints(v, 1);
    if (welded) {
      EXPECT_EQ(a, b);
      EXPECT_EQ(a.size(), 9u);  // 2^3 segments: 9 points
      // The varyings stay per side: the seam's two sides read different colours.
      std::set<float> colors;
      for (size_t i = 0; i < v.position.size(); ++i)
        if (v.position[i].x == v.position[i].y) colors.insert(v.varyings[4 * i]);
      EXPECT_GT(colors.size(), 9u);
    } else {
      EXPECT_NE(a, b);  // the test can fail: without the weld the seam cracks
    }
  }
}

// The gpu tessellator through the stage: per patch exactly tessellateTriangle's points and
// triangles (levels from the edge factor), the patch's id on each, positions interpolated.
TEST(TessellationStage, GpuTessellatorMatchesTheStandaloneOne) {
  VertexStageOutput v;
  v.stride = 4;
  const glm::vec4 p[4] = {{-1, -1, 0, 1}, {1, -1, 0, 1}, {1, 1, 0, 1}, {-1, 1, 0, 1}};
  for (const glm::vec4& q : p) {
    v.position.push_back(q);
    for (int k = 0; k < 4; ++k) v.varyings.push_back(q.x);
  }
  v.triangles = {0, 1, 2, 0, 2, 3};
  v.primitiveId = {7, 9};
  const VertexStageOutput input = v;
  Tessellation<ConstantEdgeFactor> tess;
  tess.state.tessellator = Tessellator::gpu;
  tess.state.spacing = TessSpacing::fractionalOdd;
  tess.state.innerLevel = 3.5f;
  tess.edgeFactor.level = 5.25f;
  TessellationStats stats;
  tess.stats = &stats;
  runTessellationStage<ColorVaryings<float>>(tess, Convention::vulkan, Viewport{0, 0, 64, 64}, v);
  const TessTriangles one = tessellateTriangle({5.25f, 5.25f, 5.25f}, 3.5f,
                                               TessSpacing::fractionalOdd, TessVertexOrder::ccw);
  ASSERT_EQ(stats.triangles, 2 * one.triangleCount());
  ASSERT_EQ(v.position.size(), 2 * one.coords.size());
  for (size_t patch = 0; patch < 2; ++patch) {
    const size_t base = patch * one.coords.size();
    for (size_t i = 0; i < one.coords.size(); ++i) {
      const glm::vec3 c = one.coords[i];
      const uint32_t* k = &input.triangles[3 * patch];
      const glm::vec4 want =
          c.x * input.position[k[0]] + c.y * input.position[k[1]] + c.z * input.position[k[2]];
      ASSERT_EQ(v.position[base + i], want);
    }
    for (size_t t = 0; t < one.triangleCount(); ++t) {
      const size_t n = patch * one.triangleCount() + t;
      EXPECT_EQ(v.primitiveId[n], patch == 0 ? 7u : 9u);
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(v.triangles[3 * n + size_t(c)], base + one.indices[3 * t + size_t(c)]);
    }
  }
}

TEST(TessellationStage, TheCapGivesADefinedResult) {
  VertexStageOutput base;
  base.stride = 4;
  for (int i = 0; i < 12; ++i) {
    const float x = float(i % 2), y = float(i / 2 % 2), o = float(i / 4);
    base.position.push_back({x + o, y, 0.5f, 1.0f});
    for (int k = 0; k < 4; ++k) base.varyings.push_back(0.0f);
  }
  base.triangles = {0, 1, 2, 4, 5, 6, 8, 9, 10};
  {
    VertexStageOutput v = base;
    Tessellation<ConstantEdgeFactor> tess;
    tess.state.tessellator = Tessellator::uniform;
    tess.state.uniformDepth = 6;
    tess.state.maxTriangles = 1000;
    TessellationStats stats;
    tess.stats = &stats;
    runTessellationStage<ColorVaryings<float>>(tess, Convention::vulkan, Viewport{0, 0, 8, 8}, v);
    EXPECT_TRUE(stats.capped);
    EXPECT_EQ(stats.depth, 4);  // 3 * 4^4 = 768 fits, 3 * 4^5 does not
    EXPECT_EQ(stats.triangles, 768u);
  }
  {
    VertexStageOutput v = base;
    Tessellation<ConstantEdgeFactor> tess;
    tess.state.tessellator = Tessellator::gpu;
    tess.edgeFactor.level = 8.0f;
    tess.state.maxTriangles = 140;
    const size_t n = tessellateTriangle({8, 8, 8}, 8, TessSpacing::equal).triangleCount();
    ASSERT_GT(n + n + 1, 140u);  // so the second patch does not fit beside the first
    ASSERT_LE(n + 2, 140u);
    TessellationStats stats;
    tess.stats = &stats;
    runTessellationStage<ColorVaryings<float>>(tess, Convention::vulkan, Viewport{0, 0, 8, 8}, v);
    EXPECT_TRUE(stats.capped);
    EXPECT_EQ(stats.triangles, n + 1 + 1);  // the second and third patches untessellated
    EXPECT_LE(stats.triangles, 140u);
  }
}

TEST(TessellationStage, ABadWeldIsAClearErrorBeforeAnythingIsWritten) {
  const TestVertex v[3] = {{{-1, -1, 0, 1}, {}}, {{1, -1, 0, 1}, {}}, {{0, 1, 0, 1}, {}}};
  const std::vector<uint32_t> indices = {0, 1, 2};
  DrawCall call = countCall(3, indices);
  ColorTarget color(8, 8, Format::rgba32Float);
  color.clear(glm::vec4(0.0f));
  Framebuffer fb{&color, nullptr};
  const std::vector<uint32_t> shortWeld = {0, 1};
  const std::vector<uint32_t> farWeld = {0, 1, 3};
  for (const std::vector<uint32_t>* w : {&shortWeld, &farWeld}) {
    Tessellation<ConstantEdgeFactor> tess;
    tess.state.tessellator = Tessellator::uniform;
    tess.state.weld = *w;
    EXPECT_THROW(draw(call, fb, PassVS{v}, CountFS{}, tess), std::invalid_argument);
  }
  for (int i = 0; i < 8 * 8 * 4; ++i) ASSERT_EQ(reinterpret_cast<const float*>(color.data())[i], 0);
}

TEST(TessellationStage, WindowLengthIsSymmetricAndClipsAtTheNearPlane) {
  TessEdge e{{glm::vec4(0.1f, 0.2f, 0.3f, 1.0f), glm::vec4(0.7f, -0.4f, 0.9f, 3.0f)},
             Convention::vulkan,
             Viewport{0, 0, 200, 100}};
  TessEdge r = e;
  std::swap(r.clip[0], r.clip[1]);
  EXPECT_EQ(windowLength(e), windowLength(r));
  // Pixels: (0.1 * 100, 0.2 * 50) to (0.7 / 3 * 100, -0.4 / 3 * 50).
  EXPECT_NEAR(windowLength(e), std::hypot(70.0f / 3.0f - 10.0f, -20.0f / 3.0f - 10.0f), 1e-4);
  // Wholly behind the near plane (Vulkan z < 0): nothing to measure.
  TessEdge behind{{glm::vec4(0, 0, -0.5f, 1), glm::vec4(1, 0, -0.1f, 1)},
                  Convention::vulkan,
                  Viewport{0, 0, 100, 100}};
  EXPECT_EQ(windowLength(behind), 0.0f);
  // GL's near plane is z = -w: the same edge is in front of it.
  behind.convention = Convention::gl;
  EXPECT_NEAR(windowLength(behind), 50.0f, 1e-4);
  // Crossing: only the front part counts.
  TessEdge crossing{{glm::vec4(0, 0, 0.5f, 1), glm::vec4(1, 0, -0.5f, 1)},
                    Convention::vulkan,
                    Viewport{0, 0, 100, 100}};
  EXPECT_NEAR(windowLength(crossing), 25.0f, 1e-4);
  TessEdge nan{{glm::vec4(NAN, 0, 0, 1), glm::vec4(1, 0, 0, 1)},
               Convention::vulkan,
               Viewport{0, 0, 100, 100}};
  EXPECT_EQ(windowLength(nan), 0.0f);
}

// Same bytes on 1 and 3 threads (the stage's parallel domain evaluation and its serial topology).
TEST(TessellationStage, AdaptiveDrawIsIdenticalAcrossThreadCounts) {
  std::vector<TestVertex> v;
  std::vector<uint32_t> indices;
  for (int i = 0; i < 40; ++i) {
    const float a = float(i) * 0.37f, r = 0.2f + 0.02f * float(i);
    v.push_back({{std::cos(a) * r, std::sin(a) * r, 0.2f + 0.01f * float(i), 1.0f},
                 {float(i % 3) * 0.5f, float(i % 5) * 0.25f, 1.0f, 1.0f}});
  }
  for (uint32_t i = 0; i + 2 < 40; ++i) indices.insert(indices.end(), {0, i + 1, i + 2});
  DrawCall call;
  call.vertexCount = uint32_t(v.size());
  call.indexType = IndexType::u32;
  call.indices = indices.data();
  call.indexCount = uint32_t(indices.size());
  call.state.depth = {true, true, CompareOp::less};
  auto render = [&](int threads) {
    setThreadCount(threads);
    ColorTarget color(96, 96, Format::rgba8Unorm);
    DepthTarget depth(96, 96);
    color.clear(glm::vec4(0));
    depth.clear(1.0f);
    Framebuffer fb{&color, &depth};
    Tessellation<ScreenSpaceEdgeFactor> tess;
    tess.edgeFactor.targetPixels = 2.0f;
    TessellationStats stats;
    tess.stats = &stats;
    draw(call, fb, PassVS{v.data()}, test::ColorFS{}, tess);
    EXPECT_GT(stats.triangles, 1000u);
    return std::vector<uint8_t>(color.data(), color.data() + color.rowPitch() * 96);
  };
  const auto one = render(1), three = render(3);
  setThreadCount(0);
  EXPECT_EQ(one, three);
}

}  // namespace
}  // namespace tessera
