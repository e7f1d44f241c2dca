// The adaptive edge-split tessellator (tessellator_adaptive.h). Round by round:
//   1. every active triangle asks for the decision of each of its edges (one decision per edge
//      for the whole tessellation, cached by the edge's point ids, so both sides read the same
//      one even in different rounds: a side whose triangle went final with the edge unsplit
//      must never see its neighbour split that edge later);
//   2. the triangle count after the round is computed; over the cap, the round is not applied;
//   3. midpoints are found or created (keyed canonically, see below) and evaluated once;
//   4. each split triangle is replaced by its pattern, rotated onto it.
// Both triangles beside an edge meet it for the first time in the same round (by induction: the
// input edges in round 1, a half edge in the round after its parent's split, which both sides
// make in the same round), so the point caches are needed for one round only, and are cleared.
#include "tessera/raster/tessellator_adaptive.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace tessera::detail {
namespace {

// Barycentric coordinates in units of 2^-16: exact for every point down to depth 16.
constexpr uint32_t kOne = uint32_t(1) << kMaxAdaptiveDepth;
using Bary = std::array<uint32_t, 3>;

float toFloat(uint32_t x) { return float(x) / float(kOne); }  // exact: x <= 2^16
glm::vec3 toVec(const Bary& b) { return {toFloat(b[0]), toFloat(b[1]), toFloat(b[2])}; }

struct Work {
  uint32_t patch;
  uint32_t path;  // child indices, 2 bits per level from the top: sorts in depth-first order
  uint32_t point[3];
  Bary bary[3];
  uint8_t depth;
};

// The patterns in their canonical rotation. Slots 0, 1, 2 are the rotated corners, 3, 4, 5 the
// midpoints of rotated edges 0, 1, 2.
struct Pattern {
  int count;
  int tri[4][3];
};
constexpr Pattern kOneSplit = {2, {{0, 3, 2}, {3, 1, 2}}};              // edge 0
constexpr Pattern kTwoSplits = {3, {{3, 1, 4}, {0, 3, 2}, {3, 4, 2}}};  // edges 0, 1
constexpr Pattern kThreeSplits = {4, {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}}};

// The pattern for a mask and the rotation r that maps rotated corner i to corner (i + r) % 3.
std::pair<const Pattern*, int> patternFor(unsigned mask) {
  switch (mask) {
    case 1:
      return {&kOneSplit, 0};
    case 2:
      return {&kOneSplit, 1};
    case 4:
      return {&kOneSplit, 2};
    case 3:
      return {&kTwoSplits, 0};  // unsplit edge 2
    case 6:
      return {&kTwoSplits, 1};  // unsplit edge 0: rotated edge 2 is edge (2 + 1) % 3
    case 5:
      return {&kTwoSplits, 2};  // unsplit edge 1
    case 7:
      return {&kThreeSplits, 0};
    default:
      return {nullptr, 0};
  }
}
constexpr int kChildCount[8] = {1, 2, 2, 3, 2, 3, 3, 4};

struct KeyHash {
  size_t operator()(const std::array<uint32_t, 3>& k) const {
    uint64_t h = (uint64_t(k[0]) << 32 | k[1]) * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) + uint64_t(k[2]) * 0xBF58476D1CE4E5B9ull;
    return size_t(h ^ (h >> 32));
  }
};

uint64_t edgeKey(uint32_t a, uint32_t b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(a) << 32) | b;
}

void fail(const std::string& what) { throw std::invalid_argument("tessellateAdaptive: " + what); }

}  // namespace

AdaptiveMesh tessellateAdaptive(std::span<const uint32_t> indices, std::span<const uint32_t> weld,
                                uint32_t vertexCount, int maxDepth, size_t maxTriangles,
                                AdaptiveEvaluate evaluate,
                                FunctionRef<bool(uint32_t, uint32_t)> split) {
  // --- validation ------------------------------------------------------------------------------
  if (indices.size() % 3 != 0)
    fail("indices.size() = " + std::to_string(indices.size()) + " is not a multiple of 3");
  if (indices.size() / 3 > size_t(UINT32_MAX)) fail("more than 2^32 - 1 triangles");
  if (!weld.empty() && weld.size() != vertexCount)
    fail("weld.size() = " + std::to_string(weld.size()) + " but vertexCount = " +
         std::to_string(vertexCount) + " (weld must be empty or one id per vertex)");
  for (size_t i = 0; i < weld.size(); ++i)
    if (weld[i] >= vertexCount)
      fail("weld[" + std::to_string(i) + "] = " + std::to_string(weld[i]) +
           " is out of range (vertexCount = " + std::to_string(vertexCount) + ")");
  for (size_t i = 0; i < indices.size(); ++i)
    if (indices[i] >= vertexCount)
      fail("indices[" + std::to_string(i) + "] = " + std::to_string(indices[i]) +
           " is out of range (vertexCount = " + std::to_string(vertexCount) + ")");
  maxDepth = std::clamp(maxDepth, 0, kMaxAdaptiveDepth);
  auto weldOf = [&](uint32_t v) { return weld.empty() ? v : weld[v]; };

  AdaptiveMesh out;
  // Points are evaluated in batches, before any decision reads them: the caller may evaluate a
  // batch in parallel.
  uint32_t evaluated = 0;
  auto addPoint = [&](const AdaptivePoint& p) {
    out.points.push_back(p);
    return uint32_t(out.points.size() - 1);
  };
  auto evaluateNew = [&] {
    const uint32_t end = uint32_t(out.points.size());
    if (end != evaluated) evaluate(out.points, evaluated, end);
    evaluated = end;
  };

  // --- input vertices: one point per welded id, in ascending welded id ------------------------
  const uint32_t patchCount = uint32_t(indices.size() / 3);
  constexpr uint32_t kNone = UINT32_MAX;
  std::vector<uint32_t> representative(vertexCount, kNone), firstPatch(vertexCount, kNone);
  std::vector<uint8_t> firstCorner(vertexCount, 0);
  for (uint32_t t = 0; t < patchCount; ++t)
    for (int c = 0; c < 3; ++c) {
      const uint32_t v = indices[3 * size_t(t) + size_t(c)], w = weldOf(v);
      representative[w] = std::min(representative[w], v);
      if (firstPatch[w] == kNone) firstPatch[w] = t, firstCorner[w] = uint8_t(c);
    }
  std::vector<uint32_t> vertexPoint(vertexCount, kNone);  // by welded id
  for (uint32_t w = 0; w < vertexCount; ++w) {
    if (representative[w] == kNone) continue;
    AdaptivePoint p;
    p.kind = AdaptivePoint::Kind::vertex;
    p.corners[0] = p.corners[1] = p.corners[2] = representative[w];
    p.patch = firstPatch[w];
    p.bary = glm::vec3(0.0f);
    p.bary[firstCorner[w]] = 1.0f;
    vertexPoint[w] = addPoint(p);
  }
  evaluateNew();

  std::vector<Work> active, next, done;
  active.reserve(patchCount);
  for (uint32_t t = 0; t < patchCount; ++t) {
    Work w{t, 0, {}, {}, 0};
    for (int c = 0; c < 3; ++c) {
      w.point[c] = vertexPoint[weldOf(indices[3 * size_t(t) + size_t(c)])];
      w.bary[c] = {0, 0, 0};
      w.bary[c][c] = kOne;
    }
    active.push_back(w);
  }

  // --- rounds ------------------------------------------------------------------------------------
  // Lookups only, never iterated: the hash order cannot reach the output.
  std::unordered_map<uint64_t, bool> decision;  // by point-id pair, for the whole tessellation
  std::unordered_map<std::array<uint32_t, 3>, uint32_t, KeyHash> edgePoint, innerPoint;
  std::vector<uint8_t> masks;

  // The midpoint of the sub-edge from corner i to corner j of w.
  auto midpoint = [&](const Work& w, int i, int j) -> uint32_t {
    Bary m;
    for (int k = 0; k < 3; ++k) m[size_t(k)] = (w.bary[i][size_t(k)] + w.bary[j][size_t(k)]) / 2;
    const uint32_t* idx = &indices[3 * size_t(w.patch)];
    // On input edge e (corner e to e + 1) when both ends have no weight at the third corner.
    for (int e = 0; e < 3; ++e) {
      const size_t opposite = size_t((e + 2) % 3);
      if (w.bary[i][opposite] != 0 || w.bary[j][opposite] != 0) continue;
      uint32_t wa = weldOf(idx[e]), wb = weldOf(idx[(e + 1) % 3]);
      uint32_t k = m[size_t((e + 1) % 3)];  // parameter from corner e
      if (wa > wb) std::swap(wa, wb), k = kOne - k;
      const std::array<uint32_t, 3> key = {wa, wb, k};
      auto [it, inserted] = edgePoint.try_emplace(key, 0);
      if (inserted) {
        AdaptivePoint p;
        p.kind = AdaptivePoint::Kind::edge;
        p.corners[0] = representative[wa];
        p.corners[1] = p.corners[2] = representative[wb];
        p.weights = glm::vec3(toFloat(kOne - k), toFloat(k), 0.0f);
        p.patch = w.patch;
        p.bary = toVec(m);
        it->second = addPoint(p);
      }
      return it->second;
    }
    const std::array<uint32_t, 3> key = {w.patch, std::min(w.point[i], w.point[j]),
                                         std::max(w.point[i], w.point[j])};
    auto [it, inserted] = innerPoint.try_emplace(key, 0);
    if (inserted) {
      AdaptivePoint p;
      p.kind = AdaptivePoint::Kind::interior;
      for (int c = 0; c < 3; ++c) p.corners[c] = idx[c];
      p.weights = toVec(m);
      p.patch = w.patch;
      p.bary = p.weights;
      it->second = addPoint(p);
    }
    return it->second;
  };

  for (int round = 0; round < maxDepth && !active.empty(); ++round) {
    // 1. decisions
    masks.assign(active.size(), 0);
    size_t total = done.size();
    bool anySplit = false;
    for (size_t n = 0; n < active.size(); ++n) {
      const Work& w = active[n];
      unsigned mask = 0;
      for (int e = 0; e < 3; ++e) {
        const uint32_t a = w.point[e], b = w.point[(e + 1) % 3];
        if (a == b) continue;  // a degenerate edge: nothing to split
        auto [it, inserted] = decision.try_emplace(edgeKey(a, b), false);
        if (inserted) it->second = split(std::min(a, b), std::max(a, b));
        if (it->second) mask |= 1u << e;
      }
      masks[n] = uint8_t(mask);
      total += size_t(kChildCount[mask]);
      anySplit |= mask != 0;
    }
    if (!anySplit) break;
    // 2. the cap: the round is applied whole or not at all
    if (total > maxTriangles) {
      out.capped = true;
      break;
    }
    // 3, 4. midpoints and patterns
    edgePoint.clear();
    innerPoint.clear();
    next.clear();
    for (size_t n = 0; n < active.size(); ++n) {
      const Work& w = active[n];
      if (masks[n] == 0) {
        done.push_back(w);
        continue;
      }
      const auto [pattern, r] = patternFor(masks[n]);
      uint32_t slotPoint[6];
      Bary slotBary[6];
      for (int i = 0; i < 3; ++i) {
        const int c = (i + r) % 3;
        slotPoint[i] = w.point[c];
        slotBary[i] = w.bary[c];
        if (masks[n] & (1u << c)) {
          const int d = (c + 1) % 3;
          slotPoint[3 + i] = midpoint(w, c, d);
          for (int k = 0; k < 3; ++k)
            slotBary[3 + i][size_t(k)] = (w.bary[c][size_t(k)] + w.bary[d][size_t(k)]) / 2;
        }
      }
      const int shift = 2 * (kMaxAdaptiveDepth - 1 - int(w.depth));
      for (int t = 0; t < pattern->count; ++t) {
        Work child{w.patch, w.path | (uint32_t(t) << shift), {}, {}, uint8_t(w.depth + 1)};
        for (int c = 0; c < 3; ++c) {
          child.point[c] = slotPoint[pattern->tri[t][c]];
          child.bary[c] = slotBary[pattern->tri[t][c]];
        }
        next.push_back(child);
      }
    }
    evaluateNew();
    active.swap(next);
    out.depth = round + 1;
  }
  done.insert(done.end(), active.begin(), active.end());

  // --- output: by patch, then depth first in child order ---------------------------------------
  // A counting sort by patch (linear), then each patch's few triangles by path.
  std::vector<uint32_t> start(size_t(patchCount) + 1, 0);
  for (const Work& w : done) ++start[size_t(w.patch) + 1];
  for (uint32_t t = 0; t < patchCount; ++t) start[t + 1] += start[t];
  std::vector<Work> sorted(done.size());
  {
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (const Work& w : done) sorted[fill[w.patch]++] = w;
  }
  for (uint32_t t = 0; t < patchCount; ++t)
    std::sort(sorted.begin() + start[t], sorted.begin() + start[t + 1],
              [](const Work& a, const Work& b) { return a.path < b.path; });
  out.triangles.reserve(sorted.size());
  for (const Work& w : sorted) {
    AdaptiveTriangle t;
    t.patch = w.patch;
    t.depth = w.depth;
    for (int c = 0; c < 3; ++c) {
      t.point[c] = w.point[c];
      t.bary[c] = toVec(w.bary[c]);
    }
    out.triangles.push_back(t);
  }
  return out;
}

}  // namespace tessera::detail
