// The GPU tessellator's invariants, without a GL reference (tests/glref_compare has the
// comparison with llvmpipe):
//   - the discard rule (an outer level <= 0 or NaN) and the spec's clamping and rounding of every
//     level, per spacing, recomputed here from the GL 4.6 text;
//   - the outer ring's points come first, each edge with exactly its level's number of segments;
//   - every coordinate lies in [0, 1] and u + v + w = 1 within float rounding;
//   - no index out of range, no triangle with a repeated index, no triangle clockwise (ccw), zero
//     areas only for fractional_odd's inner level 1 + 2^-16 (counted), the areas adding up to the
//     domain's, and every interior edge shared by exactly two triangles in opposite directions (a
//     watertight, non-overlapping cover);
//   - cw is ccw with each triangle's last two vertices swapped.
#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "tessera/raster/tessellator_gpu.h"

using namespace tessera;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();
const std::vector<float> kLevels = {1,    1.5f, 2,  2.3f,  3,     4.7f, 5,
                                    7.9f, 8,    13, 31.5f, 63.5f, 64,   100};
const TessSpacing kSpacings[3] = {TessSpacing::equal, TessSpacing::fractionalOdd,
                                  TessSpacing::fractionalEven};

// The spec's rounding of one level: clamp, then the next integer, odd or even integer.
int specSegments(float level, TessSpacing s) {
  const float lo = s == TessSpacing::fractionalEven ? 2.0f : 1.0f;
  const float hi = s == TessSpacing::fractionalOdd ? 63.0f : 64.0f;
  const float x = std::isnan(level) ? lo : std::min(hi, std::max(lo, level));
  int n = int(std::ceil(x));
  if (s == TessSpacing::fractionalOdd && n % 2 == 0) ++n;
  if (s == TessSpacing::fractionalEven && n % 2 == 1) ++n;
  return n;
}

std::string describe(const std::array<float, 3>& o, float i, TessSpacing s) {
  std::ostringstream m;
  m << "outer (" << o[0] << ", " << o[1] << ", " << o[2] << ") inner " << i << " spacing "
    << int(s);
  return m.str();
}

// Triangles of zero area seen (allowed: see the header; counted and printed).
size_t gZeroArea = 0;
std::vector<std::string> gZeroAreaCases;

// Checks everything but the counts.
void checkMesh(const TessTriangles& t, const std::string& what) {
  ASSERT_EQ(t.indices.size() % 3, 0u) << what;
  for (const glm::vec3& c : t.coords) {
    ASSERT_TRUE(c.x >= 0 && c.x <= 1 && c.y >= 0 && c.y <= 1 && c.z >= 0 && c.z <= 1) << what;
    ASSERT_LE(std::abs(double(c.x) + double(c.y) + double(c.z) - 1.0), 0x1p-23) << what;
  }
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  double area = 0;
  std::vector<bool> used(t.coords.size(), false);
  for (size_t k = 0; k < t.indices.size(); k += 3) {
    const uint32_t a = t.indices[k], b = t.indices[k + 1], c = t.indices[k + 2];
    ASSERT_TRUE(a < t.coords.size() && b < t.coords.size() && c < t.coords.size()) << what;
    ASSERT_TRUE(a != b && b != c && a != c) << what << ": triangle " << k / 3;
    used[a] = used[b] = used[c] = true;
    const glm::dvec3 pa(t.coords[a]), pb(t.coords[b]), pc(t.coords[c]);
    const double twice = (pb.x - pa.x) * (pc.y - pa.y) - (pb.y - pa.y) * (pc.x - pa.x);
    ASSERT_GE(twice, 0.0) << what << ": triangle " << k / 3 << " is clockwise";
    if (twice == 0) ++gZeroArea;
    area += twice / 2;
    edges.push_back({a, b});
    edges.push_back({b, c});
    edges.push_back({c, a});
  }
  EXPECT_NEAR(area, 0.5, 1e-9) << what << ": the triangles do not cover the domain once";
  EXPECT_TRUE(std::all_of(used.begin(), used.end(), [](bool u) { return u; }))
      << what << ": a point no triangle uses";
  // Watertight: a directed edge appears once; an interior edge appears in both directions, a
  // boundary edge (on u, v or w = 0) in one only.
  std::sort(edges.begin(), edges.end());
  ASSERT_TRUE(std::adjacent_find(edges.begin(), edges.end()) == edges.end())
      << what << ": a directed edge used twice (overlap)";
  for (const auto& [a, b] : edges) {
    if (std::binary_search(edges.begin(), edges.end(), std::make_pair(b, a))) continue;
    const glm::vec3 &pa = t.coords[a], &pb = t.coords[b];
    const bool boundary =
        (pa.x == 0 && pb.x == 0) || (pa.y == 0 && pb.y == 0) || (pa.z == 0 && pb.z == 0);
    ASSERT_TRUE(boundary) << what << ": interior edge " << a << "-" << b << " has one side";
  }
}

TEST(TessellatorGpu, DiscardsNonPositiveAndNaNOuterLevels) {
  for (TessSpacing s : kSpacings)
    for (float bad : {0.0f, -0.0f, -1.0f, -kInf, kNaN})
      for (int e = 0; e < 3; ++e) {
        std::array<float, 3> o = {3, 3, 3};
        o[size_t(e)] = bad;
        EXPECT_TRUE(tessellateTriangle(o, 3, s).coords.empty()) << describe(o, 3, s);
        EXPECT_TRUE(triangleTessLevels(o, 3, s).discarded);
      }
  // A bad inner level is clamped, not a discard.
  for (TessSpacing s : kSpacings)
    for (float inner : {0.0f, -1.0f, kNaN, -kInf, kInf})
      EXPECT_FALSE(tessellateTriangle({2, 2, 2}, inner, s).indices.empty());
}

TEST(TessellatorGpu, LevelsAreClampedAndRoundedAsTheSpecSays) {
  for (TessSpacing s : kSpacings)
    for (float a : kLevels)
      for (float b : {1.0f, 4.7f, 64.0f, kInf})
        for (float i : {kNaN, 0.5f, 1.0f, 1.5f, 2.3f, 7.9f, 31.5f, 100.0f}) {
          const std::array<float, 3> o = {a, b, a};
          const TriangleTessLevels L = triangleTessLevels(o, i, s);
          ASSERT_FALSE(L.discarded);
          int want[3], wantInner = specSegments(i, s);
          bool anyAbove1 = false;
          for (int e = 0; e < 3; ++e) {
            want[e] = specSegments(o[size_t(e)], s);
            anyAbove1 = anyAbove1 || want[e] > 1;
          }
          if (wantInner == 1 && anyAbove1)  // inner 1 is taken as 1 + epsilon
            wantInner = s == TessSpacing::fractionalOdd ? 3 : 2;
          for (int e = 0; e < 3; ++e) EXPECT_EQ(L.outer[e], want[e]) << describe(o, i, s);
          EXPECT_EQ(L.inner, wantInner) << describe(o, i, s);
        }
}

TEST(TessellatorGpu, AllOnesIsOneTriangle) {
  for (TessSpacing s : {TessSpacing::equal, TessSpacing::fractionalOdd}) {
    const TessTriangles t = tessellateTriangle({1, 1, 1}, 1, s);
    ASSERT_EQ(t.triangleCount(), 1u);
    ASSERT_EQ(t.coords.size(), 3u);
    checkMesh(t, "all ones");
  }
  // fractional_even clamps to 2: never a single triangle.
  EXPECT_GT(tessellateTriangle({1, 1, 1}, 1, TessSpacing::fractionalEven).triangleCount(), 1u);
}

TEST(TessellatorGpu, OuterEdgesHaveTheirSegmentsAndTheMeshIsWatertight) {
  const std::vector<float> sub = {1, 1.5f, 2, 2.3f, 3, 4.7f, 7.9f, 13, 31.5f, 64};
  int combos = 0;
  for (TessSpacing s : kSpacings)
    for (float a : sub)
      for (float b : sub)
        for (float c : {1.0f, 2.3f, 8.0f, 64.0f})
          for (float i : {1.0f, 1.5f, 3.0f, 4.7f, 8.0f, 31.5f}) {
            const std::array<float, 3> o = {a, b, c};
            const std::string what = describe(o, i, s);
            const TessTriangles t = tessellateTriangle(o, i, s);
            const TriangleTessLevels L = triangleTessLevels(o, i, s);
            ++combos;
            const size_t zeroBefore = gZeroArea;
            checkMesh(t, what);
            if (gZeroArea != zeroBefore) {
              gZeroAreaCases.push_back(what);
              // Only fractional_odd's inner 1 + 2^-16 (inner <= 1 with an outer level above 1)
              // makes zero-area triangles: its first ring lies on the outer edges.
              EXPECT_TRUE(s == TessSpacing::fractionalOdd && i <= 1) << what;
            }
            if (HasFatalFailure()) return;
            // The outer ring comes first: outer[0] points on u = 0 from the corner v = 1, then
            // outer[1] on v = 0 from w = 1, then outer[2] on w = 0 from u = 1.
            size_t next = 0;
            for (int e = 0; e < 3; ++e) {
              EXPECT_EQ(L.outer[e], specSegments(o[size_t(e)], s)) << what;
              ASSERT_LE(next + size_t(L.outer[e]), t.coords.size()) << what;
              EXPECT_EQ(t.coords[next][(e + 1) % 3], 1.0f) << what << " edge " << e;
              for (int k = 0; k < L.outer[e]; ++k, ++next)
                EXPECT_EQ(t.coords[next][e], 0.0f) << what << " edge " << e << " point " << k;
            }
            EXPECT_LE(t.triangleCount(), size_t(6 * 64 * 64));
          }
  std::cout << combos << " level combinations: watertight, none clockwise, area 1; " << gZeroArea
            << " zero-area triangles, in " << gZeroAreaCases.size() << " combinations, e.g.\n";
  for (size_t k = 0; k < gZeroAreaCases.size(); k += std::max<size_t>(1, gZeroAreaCases.size() / 8))
    std::cout << "  " << gZeroAreaCases[k] << "\n";
}

TEST(TessellatorGpu, ClockwiseSwapsTheLastTwoVertices) {
  for (TessSpacing s : kSpacings) {
    const TessTriangles a = tessellateTriangle({2.3f, 7.9f, 5}, 4.7f, s, TessVertexOrder::ccw);
    const TessTriangles b = tessellateTriangle({2.3f, 7.9f, 5}, 4.7f, s, TessVertexOrder::cw);
    ASSERT_EQ(a.coords, b.coords);
    ASSERT_EQ(a.indices.size(), b.indices.size());
    for (size_t k = 0; k < a.indices.size(); k += 3) {
      EXPECT_EQ(a.indices[k], b.indices[k]);
      EXPECT_EQ(a.indices[k + 1], b.indices[k + 2]);
      EXPECT_EQ(a.indices[k + 2], b.indices[k + 1]);
    }
  }
}

TEST(TessellatorGpu, LargestPatchIsBounded) {
  // Levels far beyond the maximum clamp to 64: the largest output there is.
  for (TessSpacing s : kSpacings) {
    const TessTriangles t = tessellateTriangle({kInf, 1e30f, 64}, kInf, s);
    checkMesh(t, "largest");
    EXPECT_EQ(t.indices, tessellateTriangle({64, 64, 64}, 64, s).indices);
  }
}

}  // namespace
