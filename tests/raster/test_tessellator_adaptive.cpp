// The adaptive (course) tessellator, tessellator_adaptive.h:
//   - the 7 patterns at depth 1: triangle counts, areas adding up, winding kept, the split edges'
//     midpoints used and the two-edge diagonal rule;
//   - crack-freeness on closed meshes with duplicated (seam) vertices welded by position, for
//     random decision functions: every output edge shared by exactly two triangles in opposite
//     directions, by point id and by displaced position bits; also with an asymmetric decision
//     function, which the component must canonicalize;
//   - per-side barycentric coordinates reproducing the shared positions;
//   - recursion (4^N per triangle), the cap (whole rounds only) and the depth clamp;
//   - validation and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "tessera/raster/tessellator_adaptive.h"

using namespace tessera;

namespace {

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  std::vector<uint32_t> weld;  // by exact position
};

using Bits = std::tuple<uint32_t, uint32_t, uint32_t>;
Bits bitsOf(const glm::vec3& p) {
  return {std::bit_cast<uint32_t>(p.x), std::bit_cast<uint32_t>(p.y), std::bit_cast<uint32_t>(p.z)};
}

void weldByPosition(Mesh& m) {
  std::map<Bits, uint32_t> first;
  m.weld.resize(m.positions.size());
  for (uint32_t v = 0; v < m.positions.size(); ++v)
    m.weld[v] = first.try_emplace(bitsOf(m.positions[v]), v).first->second;
}

// A cube of N x N quads per face with per-face vertices (seams along every cube edge, three
// copies at each corner), optionally projected onto the unit sphere; outward ccw.
Mesh cubeMesh(int n, bool sphere) {
  const glm::vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const glm::vec3 faces[6][3] = {{X, Y, Z},  {-X, Z, Y}, {Y, Z, X},
                                 {-Y, X, Z}, {Z, X, Y},  {-Z, Y, X}};  // normal, u, v: u x v = n
  Mesh m;
  for (const auto& f : faces) {
    const uint32_t base = uint32_t(m.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        glm::vec3 q = f[0] * float(n) + f[1] * float(2 * i - n) + f[2] * float(2 * j - n);
        m.positions.push_back(sphere ? q / std::sqrt(glm::dot(q, q)) : q);
      }
    auto at = [&](int i, int j) { return base + uint32_t(j * (n + 1) + i); };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      }
  }
  weldByPosition(m);
  return m;
}

// Every triangle its own three vertices (the worst case for welding).
Mesh unindexed(const Mesh& in) {
  Mesh m;
  for (uint32_t i : in.indices) {
    m.indices.push_back(uint32_t(m.positions.size()));
    m.positions.push_back(in.positions[i]);
  }
  weldByPosition(m);
  return m;
}

// The plain evaluation: the canonical combination of input positions.
struct Evaluate {
  const std::vector<glm::vec3>* positions;
  glm::vec3 operator()(const AdaptivePoint& p) const {
    const auto& P = *positions;
    return p.weights[0] * P[p.corners[0]] + p.weights[1] * P[p.corners[1]] +
           p.weights[2] * P[p.corners[2]];
  }
};

// Displaced radially by a polynomial height, once per point.
struct EvaluateDisplaced {
  const std::vector<glm::vec3>* positions;
  float amount;
  glm::vec3 operator()(const AdaptivePoint& p) const {
    const glm::vec3 q = Evaluate{positions}(p);
    const float h = q.x * q.y * 3.0f + q.z * q.z * q.x * 5.0f - q.y * q.y * q.y;
    return q * (1.0f + amount * h);
  }
};

uint64_t mix(uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdull;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ull;
  return x ^ (x >> 33);
}
uint64_t hashPoint(const glm::vec3& p, uint64_t seed) {
  auto [x, y, z] = bitsOf(p);
  return mix(mix(mix(seed ^ x) ^ y) ^ z);
}

// Symmetric: a hash of the two endpoints in sorted order.
struct SplitHash {
  uint64_t seed;
  unsigned percent;
  bool operator()(const glm::vec3& a, const glm::vec3& b) const {
    const bool ordered = bitsOf(a) < bitsOf(b);
    const glm::vec3& lo = ordered ? a : b;
    const glm::vec3& hi = ordered ? b : a;
    return mix(hashPoint(lo, seed) ^ hashPoint(hi, ~seed)) % 100 < percent;
  }
};

// Asymmetric on purpose: depends on which endpoint comes first.
struct SplitAsymmetric {
  uint64_t seed;
  bool operator()(const glm::vec3& a, const glm::vec3& b) const {
    return (mix(hashPoint(a, seed) + 3 * hashPoint(b, seed)) & 1) != 0;
  }
};

// Screen-space length under a random projection (perspective from far away) above a target.
struct SplitProjected {
  glm::vec3 row[3];
  glm::vec3 eye;
  float target;
  glm::vec2 project(const glm::vec3& p) const {
    const glm::vec3 d = p - eye;
    const float w = glm::dot(row[2], d);
    return glm::vec2(glm::dot(row[0], d), glm::dot(row[1], d)) * (500.0f / w);
  }
  bool operator()(const glm::vec3& a, const glm::vec3& b) const {
    const glm::vec2 e = project(a) - project(b);
    return glm::dot(e, e) > target * target;
  }
};

SplitProjected randomCamera(std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  glm::vec3 fwd;
  do fwd = glm::vec3(u(rng), u(rng), u(rng));
  while (glm::dot(fwd, fwd) < 0.1f);
  fwd = glm::normalize(fwd);
  const glm::vec3 side = glm::normalize(glm::cross(fwd, glm::vec3(u(rng), u(rng), u(rng))));
  const glm::vec3 up = glm::cross(side, fwd);
  const float dist = 3.0f + 4.0f * (u(rng) + 1.0f);
  return {{side, up, fwd}, -fwd * dist, 8.0f + 40.0f * (u(rng) + 1.0f)};
}

// Closed oriented 2-manifold: every directed edge exactly once and its reverse exactly once.
// `key` maps a point id to what identifies it (the id itself, or its position bits).
template <class Key>
::testing::AssertionResult closedManifold(const std::vector<AdaptiveTriangle>& tris, Key key) {
  using K = decltype(key(0u));
  std::map<std::pair<K, K>, int> directed;
  for (const AdaptiveTriangle& t : tris)
    for (int e = 0; e < 3; ++e) {
      const K a = key(t.point[e]), b = key(t.point[(e + 1) % 3]);
      if (a == b) return ::testing::AssertionFailure() << "degenerate triangle";
      ++directed[{a, b}];
    }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return ::testing::AssertionFailure() << "directed edge used " << count << "x";
    auto it = directed.find({edge.second, edge.first});
    if (it == directed.end())
      return ::testing::AssertionFailure() << "an edge with one triangle (crack / T-junction)";
  }
  return ::testing::AssertionSuccess();
}

double signedArea2D(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  return 0.5 *
         ((double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x));
}

}  // namespace

TEST(AdaptiveTessellator, SevenPatternsAtDepthOne) {
  const std::vector<glm::vec3> P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<uint32_t> idx = {0, 1, 2};
  const int expectedCount[8] = {1, 2, 2, 3, 2, 3, 3, 4};
  for (unsigned mask = 1; mask < 8; ++mask) {
    // Splits input edge e (corner e to e + 1) when bit e is set; asked only about input edges.
    auto split = [&](const glm::vec3& a, const glm::vec3& b) {
      for (int e = 0; e < 3; ++e) {
        const glm::vec3 &p = P[size_t(e)], &q = P[size_t((e + 1) % 3)];
        if ((a == p && b == q) || (a == q && b == p)) return (mask >> e & 1u) != 0;
      }
      ADD_FAILURE() << "asked about a non-input edge at depth 1";
      return false;
    };
    const auto r = tessellateAdaptive(idx, {}, 3, 1, 100, Evaluate{&P}, split);
    SCOPED_TRACE(mask);
    ASSERT_EQ(r.triangles.size(), size_t(expectedCount[mask]));
    EXPECT_EQ(r.points.size(), size_t(3 + std::popcount(mask)));
    EXPECT_FALSE(r.capped);
    EXPECT_EQ(r.depth, 1);
    double area = 0;
    for (const AdaptiveTriangle& t : r.triangles) {
      const double a =
          signedArea2D(r.positions[t.point[0]], r.positions[t.point[1]], r.positions[t.point[2]]);
      EXPECT_GT(a, 0.0) << "winding must be kept";
      area += a;
      EXPECT_EQ(t.depth, 1);
      EXPECT_EQ(t.patch, 0u);
    }
    EXPECT_EQ(area, 0.5);
    // Midpoints: exactly the split edges', each used by the output.
    auto find = [&](const glm::vec3& p) -> int {
      for (size_t i = 0; i < r.positions.size(); ++i)
        if (r.positions[i] == p) return int(i);
      return -1;
    };
    int mid[3];
    for (int e = 0; e < 3; ++e) {
      mid[e] = find(0.5f * (P[size_t(e)] + P[size_t((e + 1) % 3)]));
      EXPECT_EQ(mid[e] >= 0, (mask >> e & 1u) != 0) << "edge " << e;
      if (mid[e] >= 0) {
        EXPECT_EQ(r.points[size_t(mid[e])].kind, AdaptivePoint::Kind::edge);
      }
    }
    auto hasEdge = [&](int a, int b) {
      for (const AdaptiveTriangle& t : r.triangles)
        for (int e = 0; e < 3; ++e)
          if ((int(t.point[e]) == a && int(t.point[(e + 1) % 3]) == b) ||
              (int(t.point[e]) == b && int(t.point[(e + 1) % 3]) == a))
            return true;
      return false;
    };
    if (std::popcount(mask) == 2) {
      // The diagonal rule: unsplit edge u; the split edge after it, (u + 1) % 3, has its
      // midpoint joined to the corner opposite it, which is corner u.
      const int u = !(mask & 1) ? 0 : !(mask & 2) ? 1 : 2;
      EXPECT_TRUE(hasEdge(mid[(u + 1) % 3], find(P[size_t(u)])));
      EXPECT_FALSE(hasEdge(mid[(u + 2) % 3], find(P[size_t((u + 1) % 3)])));
    }
    if (mask == 7) {
      EXPECT_TRUE(hasEdge(mid[0], mid[1]) && hasEdge(mid[1], mid[2]));
    }
  }
}

TEST(AdaptiveTessellator, NoSplitPassesThrough) {
  const Mesh m = cubeMesh(1, false);
  const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 8, 1000,
                                    Evaluate{&m.positions},
                                    [](const glm::vec3&, const glm::vec3&) { return false; });
  ASSERT_EQ(r.triangles.size(), 12u);
  EXPECT_EQ(r.points.size(), 8u);  // 24 vertices welded to the cube's 8 corners
  EXPECT_EQ(r.depth, 0);
  for (size_t t = 0; t < 12; ++t) EXPECT_EQ(r.triangles[t].patch, uint32_t(t));
  EXPECT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
}

// Random symmetric decisions on closed meshes with seams: topologically closed, and the
// per-side barycentric coordinates give back the shared position (the cube's coordinates are
// small integers, so the dyadic combinations are exact).
TEST(AdaptiveTessellator, CrackFreeOnWeldedSeamsRandomDecisions) {
  const Mesh meshes[3] = {cubeMesh(1, false), cubeMesh(2, false), unindexed(cubeMesh(2, false))};
  int trials = 0;
  for (const Mesh& m : meshes)
    for (uint64_t seed = 0; seed < 100; ++seed) {
      const SplitHash split{seed, unsigned(20 + seed % 70)};
      const int depth = 1 + int(seed % 5);
      const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), depth,
                                        1u << 20, Evaluate{&m.positions}, split);
      SCOPED_TRACE(seed);
      ASSERT_FALSE(r.capped);
      ASSERT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
      ASSERT_TRUE(
          closedManifold(r.triangles, [&](uint32_t id) { return bitsOf(r.positions[id]); }));
      for (const AdaptiveTriangle& t : r.triangles)
        for (int c = 0; c < 3; ++c) {
          const uint32_t* v = &m.indices[3 * size_t(t.patch)];
          const glm::vec3 side = t.bary[c][0] * m.positions[v[0]] +
                                 t.bary[c][1] * m.positions[v[1]] +
                                 t.bary[c][2] * m.positions[v[2]];
          ASSERT_EQ(side, r.positions[t.point[c]]);
        }
      ++trials;
    }
  EXPECT_EQ(trials, 300);
}

// The decision function need not be symmetric: the component asks once per edge, with the
// endpoints in canonical order.
TEST(AdaptiveTessellator, CrackFreeWithAsymmetricDecision) {
  const Mesh m = unindexed(cubeMesh(2, true));
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 4, 1u << 20,
                                      Evaluate{&m.positions}, SplitAsymmetric{seed});
    SCOPED_TRACE(seed);
    ASSERT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
  }
}

// Not even purity is needed: a decision is asked once per edge and remembered, so a random
// answer per call still gives one answer per edge.
TEST(AdaptiveTessellator, CrackFreeWithImpureDecision) {
  const Mesh m = unindexed(cubeMesh(2, true));
  for (uint32_t seed = 0; seed < 100; ++seed) {
    std::mt19937 rng(seed);
    std::set<std::pair<Bits, Bits>> asked;
    bool twice = false;
    auto coin = [&](const glm::vec3& a, const glm::vec3& b) {
      twice |= !asked.insert({bitsOf(a), bitsOf(b)}).second;
      return (rng() & 1) != 0;
    };
    const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 5, 1u << 20,
                                      Evaluate{&m.positions}, coin);
    SCOPED_TRACE(seed);
    ASSERT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
    EXPECT_FALSE(twice) << "an edge was asked twice";
  }
}

// The contract itself: split is called with the lower point id first, once per edge.
TEST(AdaptiveTessellator, SplitCalledOncePerEdgeInCanonicalOrder) {
  const Mesh m = unindexed(cubeMesh(2, true));
  std::vector<std::pair<Bits, Bits>> calls;
  auto record = [&](const glm::vec3& a, const glm::vec3& b) {
    calls.push_back({bitsOf(a), bitsOf(b)});
    return SplitAsymmetric{7}(a, b);
  };
  const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 5, 1u << 20,
                                    Evaluate{&m.positions}, record);
  std::map<Bits, uint32_t> id;
  for (uint32_t i = 0; i < r.positions.size(); ++i)
    ASSERT_TRUE(id.emplace(bitsOf(r.positions[i]), i).second);  // distinct positions here
  std::set<std::pair<uint32_t, uint32_t>> seen;
  ASSERT_GT(calls.size(), 100u);
  for (const auto& [a, b] : calls) {
    const uint32_t ia = id.at(a), ib = id.at(b);
    EXPECT_LT(ia, ib);
    EXPECT_TRUE(seen.insert({std::min(ia, ib), std::max(ia, ib)}).second);
  }
}

// Displaced sphere, screen-space edge length under random cameras: closed by point id, and by
// the bits of the displaced positions (each edge's two triangles use the same two values).
TEST(AdaptiveTessellator, CrackFreeDisplacedRandomCameras) {
  const Mesh meshes[2] = {cubeMesh(2, true), unindexed(cubeMesh(1, true))};
  std::mt19937 rng(11);
  size_t total = 0;
  for (const Mesh& m : meshes)
    for (int trial = 0; trial < 150; ++trial) {
      const SplitProjected split = randomCamera(rng);
      const auto r = tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 6,
                                        1u << 20, EvaluateDisplaced{&m.positions, 0.1f}, split);
      SCOPED_TRACE(trial);
      ASSERT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
      ASSERT_TRUE(
          closedManifold(r.triangles, [&](uint32_t id) { return bitsOf(r.positions[id]); }));
      total += r.triangles.size();
    }
  EXPECT_GT(total, 300u * 48u);  // the cameras did split
}

TEST(AdaptiveTessellator, UniformSplittingGivesFourToTheN) {
  const std::vector<glm::vec3> P = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  auto always = [](const glm::vec3&, const glm::vec3&) { return true; };
  for (int n = 0; n <= 6; ++n) {
    const auto r = tessellateAdaptive(idx, {}, 4, n, 1u << 20, Evaluate{&P}, always);
    SCOPED_TRACE(n);
    EXPECT_EQ(r.triangles.size(), size_t(2) << (2 * n));
    EXPECT_EQ(r.points.size(), size_t(((1 << n) + 1) * ((1 << n) + 1)));
    EXPECT_EQ(r.depth, n);
    EXPECT_FALSE(r.capped);
    double area = 0;
    for (const AdaptiveTriangle& t : r.triangles) {
      EXPECT_EQ(t.depth, n);
      area +=
          signedArea2D(r.positions[t.point[0]], r.positions[t.point[1]], r.positions[t.point[2]]);
    }
    EXPECT_EQ(area, 1.0);
  }
}

// The cap stops before a round that would exceed it: whole rounds only, so still closed.
TEST(AdaptiveTessellator, CapAppliesWholeRoundsOnly) {
  const Mesh m = cubeMesh(1, true);
  const uint32_t V = uint32_t(m.positions.size());
  auto always = [](const glm::vec3&, const glm::vec3&) { return true; };
  struct Case {
    size_t cap;
    size_t triangles;
    int depth;
    bool capped;
  };
  // 12 -> 48 -> 192 -> 768 -> 3072
  for (const Case c : {Case{1000, 768, 3, true}, Case{768, 768, 3, true}, Case{767, 192, 2, true},
                       Case{3072, 3072, 4, false}, Case{5, 12, 0, true}, Case{0, 12, 0, true}}) {
    const auto r =
        tessellateAdaptive(m.indices, m.weld, V, 4, c.cap, Evaluate{&m.positions}, always);
    SCOPED_TRACE(c.cap);
    EXPECT_EQ(r.triangles.size(), c.triangles);
    EXPECT_EQ(r.depth, c.depth);
    EXPECT_EQ(r.capped, c.capped);
    EXPECT_TRUE(closedManifold(r.triangles, [](uint32_t id) { return id; }));
  }
  // Reaching maxDepth is not capping.
  const auto r = tessellateAdaptive(m.indices, m.weld, V, 2, 1000, Evaluate{&m.positions}, always);
  EXPECT_EQ(r.triangles.size(), 192u);
  EXPECT_FALSE(r.capped);
}

TEST(AdaptiveTessellator, DepthIsClamped) {
  const std::vector<glm::vec3> P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<uint32_t> idx = {0, 1, 2};
  // Splits only the edges at the origin: linear growth, so depth 16 is cheap.
  auto atOrigin = [](const glm::vec3& a, const glm::vec3& b) {
    return a == glm::vec3(0.0f) || b == glm::vec3(0.0f);
  };
  const auto deep = tessellateAdaptive(idx, {}, 3, 100, 1u << 20, Evaluate{&P}, atOrigin);
  EXPECT_EQ(deep.depth, kMaxAdaptiveDepth);
  int maxDepth = 0;
  double area = 0;
  for (const AdaptiveTriangle& t : deep.triangles) {
    maxDepth = std::max(maxDepth, int(t.depth));
    area += signedArea2D(deep.positions[t.point[0]], deep.positions[t.point[1]],
                         deep.positions[t.point[2]]);
  }
  EXPECT_EQ(maxDepth, kMaxAdaptiveDepth);
  EXPECT_EQ(area, 0.5);
  const auto none = tessellateAdaptive(idx, {}, 3, -3, 1u << 20, Evaluate{&P}, atOrigin);
  EXPECT_EQ(none.triangles.size(), 1u);
  EXPECT_EQ(none.depth, 0);
}

TEST(AdaptiveTessellator, InvalidInputThrows) {
  const std::vector<glm::vec3> P = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  auto never = [](const glm::vec3&, const glm::vec3&) { return false; };
  auto run = [&](std::vector<uint32_t> idx, std::vector<uint32_t> weld, uint32_t V) {
    tessellateAdaptive(idx, weld, V, 4, 100, Evaluate{&P}, never);
  };
  EXPECT_THROW(run({0, 1}, {}, 3), std::invalid_argument);            // not a multiple of 3
  EXPECT_THROW(run({0, 1, 3}, {}, 3), std::invalid_argument);         // index out of range
  EXPECT_THROW(run({0, 1, 2}, {0, 1}, 3), std::invalid_argument);     // weld size
  EXPECT_THROW(run({0, 1, 2}, {0, 1, 7}, 3), std::invalid_argument);  // weld id out of range
  EXPECT_NO_THROW(run({0, 1, 2}, {0, 1, 2}, 3));
  EXPECT_NO_THROW(run({}, {}, 0));
  try {
    run({0, 1, 9}, {}, 3);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("indices[2] = 9"), std::string::npos) << e.what();
  }
}

TEST(AdaptiveTessellator, DegenerateWeldedEdgeIsNeverSplit) {
  // A pole-like fan: triangle 0 has two corners welded together (zero-length edge).
  const std::vector<glm::vec3> P = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<uint32_t> idx = {0, 1, 2, 0, 2, 3};
  const std::vector<uint32_t> weld = {0, 1, 1, 3};
  auto always = [](const glm::vec3&, const glm::vec3&) { return true; };
  const auto r = tessellateAdaptive(idx, weld, 4, 1, 100, Evaluate{&P}, always);
  // Triangle 0: two edges split (3), triangle 1: all three (4).
  EXPECT_EQ(r.triangles.size(), 7u);
}

TEST(AdaptiveTessellator, Deterministic) {
  const Mesh m = unindexed(cubeMesh(2, true));
  std::mt19937 rng(5);
  const SplitProjected split = randomCamera(rng);
  auto once = [&] {
    return tessellateAdaptive(m.indices, m.weld, uint32_t(m.positions.size()), 6, 1u << 20,
                              EvaluateDisplaced{&m.positions, 0.1f}, split);
  };
  const auto a = once(), b = once();
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    EXPECT_EQ(a.triangles[i].patch, b.triangles[i].patch);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a.triangles[i].point[c], b.triangles[i].point[c]);
      EXPECT_EQ(a.triangles[i].bary[c], b.triangles[i].bary[c]);
    }
  }
  EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(),
                           a.positions.size() * sizeof(glm::vec3)));
  // Sorted by patch, and within a patch by position in the tree.
  for (size_t i = 1; i < a.triangles.size(); ++i)
    EXPECT_LE(a.triangles[i - 1].patch, a.triangles[i].patch);
}
