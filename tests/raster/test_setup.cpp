// Unit tests of setup and the block rasterizer against the reference coverage definition.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "shaders.h"
#include "tessera/raster/setup.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// Renders one triangle given in window coordinates and returns the covered pixel set.
std::set<std::pair<int, int>> rendered(const WindowVertex v[3], int w, int h, Convention conv) {
  ColorTarget target(w, h, Format::rgba32Float);
  target.clear(glm::vec4(0.0f));
  std::vector<TestVertex> verts;
  for (int k = 0; k < 3; ++k) {
    // With w = 1 and a full-target viewport, clip = (window / size) * 2 - 1 reproduces the window
    // coordinate exactly for power-of-two sizes.
    verts.push_back({windowToClip(v[k].x, v[k].y, w, h), glm::vec4(1.0f)});
  }
  PipelineState st;
  st.convention = conv;
  st.blend = additive();
  drawList(verts, st, Framebuffer{&target, nullptr}, ConstFS{});
  std::set<std::pair<int, int>> px;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float c = target.read(x, y).x;
      EXPECT_TRUE(c == 0.0f || c == 1.0f) << "pixel shaded " << c << " times";
      // Convert picture rows back to window rows.
      int wy = conv == Convention::gl ? h - 1 - y : y;
      if (c != 0.0f) px.insert({x, wy});
    }
  return px;
}

}  // namespace

TEST(Setup, BlockRasterizerMatchesEdgeFunctions) {
  // Random triangles of all sizes, including ones spanning many 8x8 blocks and tiles: the pixels
  // the tile stage shades must be exactly those the reference coverage test accepts.
  std::mt19937 rng(7);
  const int w = 256, h = 256;
  std::uniform_real_distribution<float> pos(-40.0f, 296.0f);
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    for (int iter = 0; iter < 60; ++iter) {
      WindowVertex v[3];
      for (auto& p : v) {
        // Snap to 1/256 so the window coordinate survives the clip-space round trip exactly.
        p = {std::round(pos(rng) * 256.0f) / 256.0f, std::round(pos(rng) * 256.0f) / 256.0f, 0.5f,
             1.0f};
      }
      if (iter % 3 == 0) {  // small triangles
        v[1].x = v[0].x + float(int(rng() % 2000)) / 256.0f;
        v[1].y = v[0].y + float(int(rng() % 2000)) / 256.0f - 4.0f;
        v[2].x = v[0].x - float(int(rng() % 2000)) / 256.0f + 4.0f;
        v[2].y = v[0].y + float(int(rng() % 2000)) / 256.0f;
      }
      SetupParams p;
      p.convention = conv;
      p.bounds = {0, 0, w - 1, h - 1};
      TriangleSetup t;
      std::set<std::pair<int, int>> expected;
      if (setupTriangle(p, v, t)) {
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x)
            if (covers(t, x, y)) expected.insert({x, y});
      }
      auto got = rendered(v, w, h, conv);
      ASSERT_EQ(got, expected) << "triangle " << iter;
    }
  }
}

TEST(Setup, TopLeftRuleOnPixelCentres) {
  // A right triangle whose legs run exactly through pixel centres: x = 2.5 (vertical) and
  // y = 2.5 (horizontal), hypotenuse far from any centre.
  //   Vulkan (y down): the vertical leg is a left edge, the horizontal leg at the triangle's top
  //   is a top edge: both own their centres.
  SetupParams p;
  p.bounds = {0, 0, 15, 15};
  WindowVertex v[3] = {{2.5f, 2.5f, 0, 1}, {10.5f, 2.5f, 0, 1}, {2.5f, 10.5f, 0, 1}};
  TriangleSetup t;
  ASSERT_TRUE(setupTriangle(p, v, t));
  EXPECT_TRUE(covers(t, 2, 2));  // the corner: on both owned edges
  EXPECT_TRUE(covers(t, 2, 5));  // on the left edge
  EXPECT_TRUE(covers(t, 5, 2));  // on the top edge
  EXPECT_FALSE(covers(t, 1, 5));
  EXPECT_FALSE(covers(t, 5, 1));
  // Mirror it so the legs become right and bottom edges: they own nothing.
  WindowVertex m[3] = {{10.5f, 10.5f, 0, 1}, {2.5f, 10.5f, 0, 1}, {10.5f, 2.5f, 0, 1}};
  ASSERT_TRUE(setupTriangle(p, m, t));
  EXPECT_FALSE(covers(t, 10, 5));  // on the right edge
  EXPECT_FALSE(covers(t, 5, 10));  // on the bottom edge
  EXPECT_TRUE(covers(t, 9, 9));
  EXPECT_TRUE(covers(t, 9, 5));
}

TEST(Setup, SharedEdgeThroughCentresBelongsToExactlyOneTriangle) {
  // Two triangles sharing a diagonal that passes exactly through pixel centres (slope 1).
  SetupParams p;
  p.bounds = {0, 0, 31, 31};
  WindowVertex a[3] = {{0.5f, 0.5f, 0, 1}, {20.5f, 0.5f, 0, 1}, {20.5f, 20.5f, 0, 1}};
  WindowVertex b[3] = {{0.5f, 0.5f, 0, 1}, {20.5f, 20.5f, 0, 1}, {0.5f, 20.5f, 0, 1}};
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    p.convention = conv;
    TriangleSetup ta, tb;
    ASSERT_TRUE(setupTriangle(p, a, ta));
    ASSERT_TRUE(setupTriangle(p, b, tb));
    for (int i = 1; i < 20; ++i) {
      EXPECT_NE(covers(ta, i, i), covers(tb, i, i)) << "diagonal pixel " << i;
    }
  }
}

TEST(Setup, ZeroAreaAndCulling) {
  SetupParams p;
  p.bounds = {0, 0, 15, 15};
  TriangleSetup t;
  WindowVertex line[3] = {{1, 1, 0, 1}, {5, 5, 0, 1}, {9, 9, 0, 1}};
  EXPECT_FALSE(setupTriangle(p, line, t));
  // Counter-clockwise in the picture (Vulkan, y down): (1,1) -> (1,9) -> (9,1) turns left on
  // screen.
  WindowVertex ccw[3] = {{1, 1, 0, 1}, {1, 9, 0, 1}, {9, 1, 0, 1}};
  ASSERT_TRUE(setupTriangle(p, ccw, t));
  EXPECT_TRUE(t.frontFacing);
  p.cullMode = CullMode::front;
  EXPECT_FALSE(setupTriangle(p, ccw, t));
  p.cullMode = CullMode::back;
  EXPECT_TRUE(setupTriangle(p, ccw, t));
  // The same window coordinates in GL (y up) are clockwise in the picture.
  p.convention = Convention::gl;
  EXPECT_FALSE(setupTriangle(p, ccw, t));
}

// Input assembly in parallel blocks (large draws) against its in-order twin: the same triangle
// list for every topology, provoking vertex and index type, and the same error naming the same
// first bad index.
TEST(InputAssembly, ParallelBlocksMatchTheInOrderTwin) {
  std::mt19937 rng(3);
  const uint32_t count = 100003;  // several blocks, and a list's count not a multiple of 3
  for (IndexType type : {IndexType::none, IndexType::u8, IndexType::u16, IndexType::u32}) {
    const uint32_t vertices = type == IndexType::u8 ? 256 : type == IndexType::none ? count : 60000;
    std::vector<uint8_t> i8(count);
    std::vector<uint16_t> i16(count);
    std::vector<uint32_t> i32(count);
    for (uint32_t i = 0; i < count; ++i) {
      const uint32_t v = rng() % vertices;
      i8[i] = uint8_t(v), i16[i] = uint16_t(v), i32[i] = v;
    }
    const void* data = type == IndexType::u8    ? static_cast<const void*>(i8.data())
                       : type == IndexType::u16 ? static_cast<const void*>(i16.data())
                       : type == IndexType::u32 ? static_cast<const void*>(i32.data())
                                                : nullptr;
    for (Topology topo : {Topology::triangleList, Topology::triangleStrip, Topology::triangleFan}) {
      for (ProvokingVertex pv : {ProvokingVertex::first, ProvokingVertex::last}) {
        SCOPED_TRACE(testing::Message() << "type " << int(type) << " topology " << int(topo)
                                        << " provoking " << int(pv));
        std::vector<uint32_t> a, b;
        assembleTriangles(topo, pv, type, data, count, vertices, a);
        assembleTrianglesInOrder(topo, pv, type, data, count, vertices, b);
        EXPECT_EQ(a.size(),
                  topo == Topology::triangleList ? size_t(count / 3 * 3) : size_t(count - 2) * 3);
        EXPECT_TRUE(a == b);
      }
    }
  }
  // The first bad index is named, wherever the blocks found one.
  auto expectError = [&](Topology topology, ProvokingVertex pv, const std::vector<uint32_t>& idx,
                         const char* message) {
    std::vector<uint32_t> out;
    try {
      assembleTriangles(topology, pv, IndexType::u32, idx.data(), count, 60000, out);
      FAIL() << "no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_STREQ(e.what(), message);
    }
  };
  // A bad index only in a later block: the parallel pass sees it, and the in-order one names it.
  std::vector<uint32_t> late(count, 5);
  late[70001] = 60000;
  expectError(Topology::triangleStrip, ProvokingVertex::last, late,
              "index 70001 is 60000, not below the vertex count 60000");
  // A bad index in the last block and another in the first: both name the first.
  std::vector<uint32_t> both(count, 5);
  both[99000] = 70000;
  both[17] = 60001;
  expectError(Topology::triangleList, ProvokingVertex::first, both,
              "index 17 is 60001, not below the vertex count 60000");
}
