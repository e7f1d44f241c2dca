// The tessellation stage: between the vertex stage and primitive assembly (pipeline.h), it
// replaces each input triangle (a "patch") by many, as a GPU's hull, tessellator and domain
// stages do:
//
//   edge factor    per patch edge, a tessellation level from the edge's two endpoints (clip
//                  space, with the viewport known: TessEdge, windowLength)
//   tessellator    fixed function, one of:
//                    adaptive  the course's edge-split patterns: an edge is split at its midpoint
//                              while its level is above 1, to maxDepth rounds
//                              (tessellator_adaptive.h)
//                    uniform   every edge split, `uniformDepth` rounds (4^N triangles a patch)
//                    gpu       the GPU's triangle tessellator with outer levels from the edge
//                              factor, an inner level and a spacing (tessellator_gpu.h)
//   domain         once per generated vertex, in parallel: its gl_Position and varyings from the
//                  patch's three vertex-stage outputs and gl_TessCoord (a tessellation evaluation
//                  shader; InterpolateDomain is the flat one, techniques/displacement.h displaces)
//
// The functors, as a user writes them (VF the vertex functor's varyings struct):
//
//     struct MyEdgeFactor {   // the level of one edge; > 1 splits it (adaptive)
//       float operator()(const TessEdge& e) const { return windowLength(e) / 4.0f; }
//     };
//     struct MyDomain {       // gl_in[i] = (patch.gl_Position[i], patch.in[i])
//       MyVaryings<float> operator()(const TessPatch<MyVaryings<float>>& patch,
//                                    glm::vec4& gl_Position) const;
//     };
//
// Both run on several threads at once: they must be const and safe to call concurrently.
//
// Crack-free (adaptive and uniform). Vertices that share a position (glTF duplicates them along
// UV seams) are welded (TessellationState::weld), and every generated point has one position,
// computed once: the domain is evaluated for a point with a canonical patch (the
// AdaptivePoint's corners and weights: an input vertex as (v, v, v) with weights (1, 0, 0), a
// point on an input edge from the edge's two ends in welded order), so both triangles beside an
// edge get the same gl_Position, bit for bit. Where a triangle's own input vertices differ
// from the canonical ones (the other side of a seam), the domain runs once more for that side
// with the triangle's own patch, and its varyings are kept (the side's TEXCOORD_0, say) but its
// gl_Position is not: positions always come from the canonical evaluation. The edge factor is
// called once per edge, lower point id first; windowLength is symmetric in the endpoints.
//
// The gpu tessellator is per patch, as on a GPU: the points of an edge shared by two patches are
// computed twice, from each patch's corners, and agree to rounding only. Outer level i belongs to
// the edge opposite corner i (gl_TessLevelOuter: outer[0] is the edge u = 0, corners 1 to 2);
// the triangles keep the patch's winding (the tessellator's `ccw` order, u weighting corner 0).
//
// The cap. TessellationState::maxTriangles bounds the triangles of one draw. The adaptive and
// uniform tessellators stop before the round that would pass it (the mesh of the last whole
// round: crack-free); the gpu tessellator draws the patches that would pass it untessellated
// (one triangle each). Either way TessellationStats::capped is set; the caller warns.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "tessera/raster/bin.h"
#include "tessera/raster/state.h"
#include "tessera/raster/tessellator_adaptive.h"
#include "tessera/raster/tessellator_gpu.h"
#include "tessera/raster/threading.h"

namespace tessera {

enum class Tessellator { adaptive, uniform, gpu };

struct TessellationState {
  Tessellator tessellator = Tessellator::adaptive;
  /// adaptive: the most refinement rounds (0..kMaxAdaptiveDepth).
  int maxDepth = 8;
  /// uniform: the rounds of splitting every edge (0..kMaxAdaptiveDepth).
  int uniformDepth = 1;
  /// gpu: the inner level (gl_TessLevelInner[0]); negative: the largest of the three outer
  /// levels the edge factor gives.
  float innerLevel = -1.0f;
  TessSpacing spacing = TessSpacing::equal;
  /// The most triangles one draw may generate (see the file comment).
  size_t maxTriangles = size_t(1) << 22;
  /// Per vertex, the id of its welded position (< vertex count), or empty: vertices are their
  /// own ids. weldPositions() makes one from positions.
  std::span<const uint32_t> weld;
};

/// What the stage did in one draw.
struct TessellationStats {
  uint64_t inputTriangles = 0;
  uint64_t triangles = 0;  ///< generated triangles (the primitive assembly's input)
  uint64_t points = 0;     ///< distinct positions (domain evaluations for positions)
  uint64_t vertices = 0;   ///< generated vertices (points plus the seam sides)
  int depth = 0;           ///< adaptive / uniform: rounds done
  bool capped = false;     ///< maxTriangles was reached
  /// Per generated vertex, the vertex holding its canonical evaluation (itself, but for a seam
  /// side): filled only when keepCanonical is set before the draw.
  bool keepCanonical = false;
  std::vector<uint32_t> canonicalVertex;
};

/// One patch edge as the edge factor sees it: the gl_Position of its two ends (the domain's
/// output there), the convention and viewport of the draw.
struct TessEdge {
  glm::vec4 clip[2];
  Convention convention = Convention::vulkan;
  Viewport viewport;
};

/// The edge's length in pixels on screen: the part of it in front of the near plane and inside
/// the guard band (the frustum widened to twice the viewport each way: |x|, |y| <= 2w), projected
/// by the viewport transform. 0 when no part is there (an edge wholly off screen is not split:
/// still crack-free, the decision being the edge's alone); symmetric in the two ends (bit for
/// bit); NaN ends give 0.
float windowLength(const TessEdge& e);

/// Adaptive subdivision by screen size: an edge is split while it is longer than targetPixels.
struct ScreenSpaceEdgeFactor {
  float targetPixels = 4.0f;
  float operator()(const TessEdge& e) const { return windowLength(e) / targetPixels; }
};
/// The same level on every edge (gpu:OUTER on the command line).
struct ConstantEdgeFactor {
  float level = 1.0f;
  float operator()(const TessEdge&) const { return level; }
};

/// What a domain functor receives: the patch's three vertex-stage outputs (gl_in) and the
/// generated vertex's coordinates in it.
template <class VF>
struct TessPatch {
  std::array<glm::vec4, 3> gl_Position;  ///< gl_in[i].gl_Position
  std::array<VF, 3> in;                  ///< the vertex functor's outputs
  glm::vec3 gl_TessCoord;                ///< weights of in[0], in[1], in[2]; sum 1
  uint32_t gl_PrimitiveID = 0;           ///< the patch's
};

/// The flat domain: gl_Position and every varying interpolated linearly in the patch.
struct InterpolateDomain {
  template <class VF>
  VF operator()(const TessPatch<VF>& p, glm::vec4& gl_Position) const {
    const glm::vec3& c = p.gl_TessCoord;
    gl_Position = c.x * p.gl_Position[0] + c.y * p.gl_Position[1] + c.z * p.gl_Position[2];
    constexpr size_t n = sizeof(VF) / sizeof(float);
    float a[3][n], r[n];
    for (int i = 0; i < 3; ++i) std::memcpy(a[i], &p.in[size_t(i)], sizeof(VF));
    for (size_t k = 0; k < n; ++k) r[k] = c.x * a[0][k] + c.y * a[1][k] + c.z * a[2][k];
    VF out;
    std::memcpy(&out, r, sizeof(VF));
    return out;
  }
};

/// The stage's full configuration: draw(call, fb, vs, fs, Tessellation{...}).
template <class EdgeFactor = ScreenSpaceEdgeFactor, class Domain = InterpolateDomain>
struct Tessellation {
  TessellationState state;
  EdgeFactor edgeFactor;
  Domain domain;
  TessellationStats* stats = nullptr;  ///< filled when not null
};

/// Per vertex, the smallest index of a vertex at the same position (bitwise equal; -0 and +0
/// differ, NaNs by their bits): the weld for TessellationState::weld.
std::vector<uint32_t> weldPositions(std::span<const glm::vec3> positions);

namespace detail {

/// The generated topology of the gpu tessellator for patches [first, first + count): per patch
/// the levels from `level(patch, edge)`, then the patch's domain points and triangles appended.
struct GpuTessBatch {
  std::vector<uint32_t> pointPatch;  // per point, the patch (index into the stage's input)
  std::vector<glm::vec3> coords;     // per point, gl_TessCoord
  std::vector<uint32_t> triangles;   // indices into the batch's points
};

/// Runs `body(i)` for i in [0, count) in parallel blocks (the stage's inner loops).
void parallelBlocks(size_t count, size_t block, const std::function<void(size_t, size_t)>& body);

template <class VF>
TessPatch<VF> patchOf(const VertexStageOutput& v, const uint32_t corner[3], const glm::vec3& coord,
                      uint32_t primitiveId) {
  TessPatch<VF> p;
  for (int i = 0; i < 3; ++i) {
    p.gl_Position[size_t(i)] = v.position[corner[i]];
    std::memcpy(&p.in[size_t(i)], v.varyings.data() + size_t(corner[i]) * v.stride, sizeof(VF));
  }
  p.gl_TessCoord = coord;
  p.gl_PrimitiveID = primitiveId;
  return p;
}

/// The adaptive and uniform tessellators' working memory, reused from draw to draw (a pool, as
/// DrawScratch's in pipeline.h): on the development machine (a VM) a first-touched page costs
/// about 20 us, and allocating these buffers afresh cost more than the tessellation itself.
struct TessellationScratch {
  AdaptiveTopology topology;
  std::vector<glm::vec4> position;  // per generated vertex
  std::vector<float> varyings;
  std::vector<uint32_t> triangles, primitiveId;
  struct Side {
    uint32_t point, patch;
    glm::vec3 bary;
  };
  std::vector<Side> sides;
  std::vector<std::vector<uint32_t>> blockSides;  // per block of triangles: corners that are sides
  std::unordered_map<uint64_t, uint32_t> sideIndex;  // lookups only, never iterated
};

/// An object from a pool of T's (made when the pool is empty), given back on destruction: memory
/// that draws reuse. Thread-safe; every lease in flight has its own object.
template <class T>
class PoolLease {
 public:
  PoolLease() {
    Pool& p = pool();
    std::lock_guard<std::mutex> lock(p.m);
    if (p.free.empty()) {
      object_ = new T;
    } else {
      object_ = p.free.back().release();
      p.free.pop_back();
    }
  }
  ~PoolLease() {
    Pool& p = pool();
    std::lock_guard<std::mutex> lock(p.m);
    p.free.emplace_back(object_);
  }
  PoolLease(const PoolLease&) = delete;
  PoolLease& operator=(const PoolLease&) = delete;
  T& operator*() const { return *object_; }

 private:
  struct Pool {
    std::mutex m;
    std::vector<std::unique_ptr<T>> free;
  };
  static Pool& pool() {
    static Pool p;
    return p;
  }
  T* object_;
};

}  // namespace detail

/// Runs the stage on the vertex stage's output `v` (its triangle list being the patches) and
/// replaces it by the generated vertices and triangles, each triangle's gl_PrimitiveID its
/// patch's. Throws std::invalid_argument for a weld of the wrong size or with ids out of range,
/// and for a varyings stride that is not VF's.
template <class VF, class EdgeFactor, class Domain>
void runTessellationStage(const Tessellation<EdgeFactor, Domain>& tess, Convention convention,
                          const Viewport& viewport, VertexStageOutput& v) {
  static_assert(
      std::is_same_v<std::invoke_result_t<const Domain&, const TessPatch<VF>&, glm::vec4&>, VF>,
      "the domain functor returns the vertex functor's varyings struct");
  const TessellationState& st = tess.state;
  const uint32_t vertexCount = uint32_t(v.position.size());
  if (v.stride != sizeof(VF) / sizeof(float))
    throw std::invalid_argument("tessellation: the varyings' stride is not the vertex functor's");
  const size_t stride = v.stride;
  const size_t patchCount = v.triangles.size() / 3;
  auto primitiveIdOf = [&](uint32_t patch) {
    return v.primitiveId.empty() ? patch : v.primitiveId[patch];
  };
  TessellationStats local;
  TessellationStats& stats = tess.stats ? *tess.stats : local;
  const bool keepCanonical = stats.keepCanonical;
  stats = TessellationStats{};
  stats.keepCanonical = keepCanonical;
  stats.inputTriangles = patchCount;

  if (st.tessellator == Tessellator::gpu) {
    VertexStageOutput out;
    out.stride = v.stride;
    auto evaluateInto = [&](size_t slot, const TessPatch<VF>& p) {
      glm::vec4 pos;
      const VF r = tess.domain(p, pos);
      out.position[slot] = pos;
      std::memcpy(out.varyings.data() + slot * stride, &r, sizeof(VF));
    };
    // Per patch, as on a GPU: the corners through the domain, the edge factors from them, the
    // tessellator, then the domain at every generated point.
    std::vector<std::array<glm::vec4, 3>> corners(patchCount);
    detail::parallelBlocks(patchCount, 256, [&](size_t b, size_t e) {
      for (size_t t = b; t < e; ++t)
        for (int c = 0; c < 3; ++c) {
          glm::vec3 coord(0.0f);
          coord[c] = 1.0f;
          glm::vec4 pos;
          tess.domain(
              detail::patchOf<VF>(v, &v.triangles[3 * t], coord, primitiveIdOf(uint32_t(t))), pos);
          corners[t][size_t(c)] = pos;
        }
    });
    std::vector<TessTriangles> generated(patchCount);
    std::vector<uint8_t> whole(patchCount, 1);  // 0: drawn untessellated (the cap)
    detail::parallelBlocks(patchCount, 64, [&](size_t b, size_t e) {
      for (size_t t = b; t < e; ++t) {
        auto level = [&](int i, int j) {
          TessEdge edge{{corners[t][size_t(i)], corners[t][size_t(j)]}, convention, viewport};
          return float(tess.edgeFactor(edge));
        };
        const std::array<float, 3> outer = {level(1, 2), level(2, 0), level(0, 1)};
        const float inner = st.innerLevel >= 0.0f
                                ? st.innerLevel
                                : std::max(outer[0], std::max(outer[1], outer[2]));
        generated[t] = tessellateTriangle(outer, inner, st.spacing, TessVertexOrder::ccw);
      }
    });
    size_t total = 0, pointTotal = 0;
    for (size_t t = 0; t < patchCount; ++t) {
      const size_t n = generated[t].triangleCount();
      // The cap: patches past it are drawn as themselves (n = 1 each, still counted).
      if (total + n + (patchCount - t - 1) > st.maxTriangles && n > 1) {
        whole[t] = 0;
        stats.capped = true;
        generated[t] = TessTriangles{};
        generated[t].coords = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        generated[t].indices = {0, 1, 2};
      }
      total += generated[t].triangleCount();
      pointTotal += generated[t].coords.size();
    }
    std::vector<size_t> firstPoint(patchCount + 1, 0), firstTriangle(patchCount + 1, 0);
    for (size_t t = 0; t < patchCount; ++t) {
      firstPoint[t + 1] = firstPoint[t] + generated[t].coords.size();
      firstTriangle[t + 1] = firstTriangle[t] + generated[t].indices.size();
    }
    out.position.resize(pointTotal);
    out.varyings.resize(pointTotal * stride);
    out.triangles.resize(firstTriangle[patchCount]);
    out.primitiveId.resize(total);
    detail::parallelBlocks(patchCount, 16, [&](size_t b, size_t e) {
      for (size_t t = b; t < e; ++t) {
        const TessTriangles& g = generated[t];
        const uint32_t id = primitiveIdOf(uint32_t(t));
        for (size_t i = 0; i < g.coords.size(); ++i)
          evaluateInto(firstPoint[t] + i,
                       detail::patchOf<VF>(v, &v.triangles[3 * t], g.coords[i], id));
        for (size_t i = 0; i < g.indices.size(); ++i)
          out.triangles[firstTriangle[t] + i] = uint32_t(firstPoint[t] + g.indices[i]);
        std::fill(out.primitiveId.begin() + ptrdiff_t(firstTriangle[t] / 3),
                  out.primitiveId.begin() + ptrdiff_t(firstTriangle[t + 1] / 3), id);
      }
    });
    stats.points = stats.vertices = pointTotal;
    stats.triangles = total;
    if (stats.keepCanonical) {
      stats.canonicalVertex.resize(pointTotal);
      for (size_t i = 0; i < pointTotal; ++i) stats.canonicalVertex[i] = uint32_t(i);
    }
    v = std::move(out);
    return;
  }

  // --- adaptive and uniform: points evaluated once per welded id, in parallel per round -------
  const bool uniform = st.tessellator == Tessellator::uniform;
  const detail::PoolLease<detail::TessellationScratch> lease;
  detail::TessellationScratch& s = *lease;
  // Per generated vertex: the points' evaluations, then the seam sides'.
  std::vector<glm::vec4>& position = s.position;
  std::vector<float>& varyings = s.varyings;
  auto evaluate = [&](const std::vector<AdaptivePoint>& points, uint32_t first, uint32_t end,
                      detail::FunctionRef<void()> alongside) {
    position.resize(end);
    varyings.resize(size_t(end) * stride);
    // The tessellator's serial preparation of the next round is one more item beside the blocks.
    constexpr size_t kBlock = 512;
    const size_t blocks = (end - first + kBlock - 1) / kBlock;
    parallelFor(1 + blocks, [&](size_t item) {
      if (item == 0) {
        alongside();
        return;
      }
      const size_t b = (item - 1) * kBlock, e = std::min(size_t(end - first), b + kBlock);
      // Runs of points share their canonical corners (a patch's interior points are made
      // together): the patch's gl_in is copied only when they change.
      TessPatch<VF> patch;
      uint32_t corners[3] = {UINT32_MAX, UINT32_MAX, UINT32_MAX};
      for (size_t i = first + b; i < first + e; ++i) {
        const AdaptivePoint& p = points[i];
        if (!std::equal(p.corners, p.corners + 3, corners)) {
          patch = detail::patchOf<VF>(v, p.corners, p.weights, 0);
          std::copy(p.corners, p.corners + 3, corners);
        }
        patch.gl_TessCoord = p.weights;
        patch.gl_PrimitiveID = primitiveIdOf(p.patch);
        glm::vec4 pos;
        const VF r = tess.domain(patch, pos);
        position[i] = pos;
        std::memcpy(varyings.data() + i * stride, &r, sizeof(VF));
      }
    });
  };
  // The edge factor is a function of the edge alone (and safe to call concurrently): a round's
  // new edges are decided in parallel, each into its own slot.
  auto split = [&](std::span<const detail::AdaptiveEdge> edges, std::span<uint8_t> decisions) {
    if (uniform) {
      std::fill(decisions.begin(), decisions.end(), uint8_t(1));
      return;
    }
    detail::parallelBlocks(edges.size(), 2048, [&](size_t b, size_t e) {
      for (size_t i = b; i < e; ++i) {
        const TessEdge edge{{position[edges[i].a], position[edges[i].b]}, convention, viewport};
        decisions[i] = float(tess.edgeFactor(edge)) > 1.0f;
      }
    });
  };
  detail::AdaptiveTopology& mesh = s.topology;
  detail::tessellateAdaptive(
      v.triangles, st.weld, vertexCount, uniform ? st.uniformDepth : st.maxDepth, st.maxTriangles,
      detail::AdaptiveEvaluate(evaluate), detail::AdaptiveSplit(split), mesh);

  // Output vertices: one per point, plus one per (point, patch) where the patch's own input
  // vertices differ from the point's canonical ones (the far side of a seam). Each triangle's
  // corners are classified in parallel; the sides are numbered serially, in output order.
  const size_t pointCount = mesh.points.size(), triangleCount = mesh.size();
  s.triangles.resize(3 * triangleCount);
  s.primitiveId.resize(triangleCount);
  constexpr size_t kBlock = 4096;
  s.blockSides.resize((triangleCount + kBlock - 1) / kBlock);
  detail::parallelBlocks(triangleCount, kBlock, [&](size_t b, size_t e) {
    std::vector<uint32_t>& sideCorners = s.blockSides[b / kBlock];
    sideCorners.clear();
    for (size_t n = b; n < e; ++n) {
      const detail::AdaptiveWork& t = mesh[n];
      const uint32_t* idx = &v.triangles[3 * size_t(t.patch)];
      s.primitiveId[n] = primitiveIdOf(t.patch);
      for (int c = 0; c < 3; ++c) {
        const uint32_t p = t.point[c];
        const AdaptivePoint& ap = mesh.points[p];
        bool own = true;
        if (ap.kind != AdaptivePoint::Kind::interior || ap.patch != t.patch) {
          // The input vertices this corner weights, against the canonical description's.
          uint32_t mine[2] = {UINT32_MAX, UINT32_MAX}, canon[2] = {UINT32_MAX, UINT32_MAX};
          int m = 0, k = 0;
          for (int i = 0; i < 3; ++i)
            if (t.bary[c][i] != 0 && m < 2) mine[m++] = idx[i];
          for (int i = 0; i < 3; ++i)
            if (ap.weights[i] != 0.0f && k < 2) canon[k++] = ap.corners[i];
          std::sort(mine, mine + 2);
          std::sort(canon, canon + 2);
          own = ap.kind != AdaptivePoint::Kind::interior && m == k && mine[0] == canon[0] &&
                mine[1] == canon[1];
        }
        s.triangles[3 * n + size_t(c)] = p;
        if (!own) sideCorners.push_back(uint32_t(3 * n + size_t(c)));
      }
    }
  });
  s.sides.clear();
  s.sideIndex.clear();
  for (const std::vector<uint32_t>& sideCorners : s.blockSides)
    for (const uint32_t corner : sideCorners) {
      const uint32_t p = s.triangles[corner], n = corner / 3, c = corner % 3;
      const detail::AdaptiveWork& t = mesh[n];
      const uint64_t key = (uint64_t(p) << 32) | t.patch;
      auto [it, inserted] = s.sideIndex.try_emplace(key, uint32_t(pointCount + s.sides.size()));
      if (inserted) s.sides.push_back({p, t.patch, t.coord(int(c))});
      s.triangles[corner] = it->second;
    }
  const size_t vertexTotal = pointCount + s.sides.size();
  position.resize(vertexTotal);
  varyings.resize(vertexTotal * stride);
  detail::parallelBlocks(s.sides.size(), 256, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      const detail::TessellationScratch::Side& side = s.sides[i];
      const size_t slot = pointCount + i;
      glm::vec4 pos;
      const VF r = tess.domain(detail::patchOf<VF>(v, &v.triangles[3 * size_t(side.patch)],
                                                   side.bary, primitiveIdOf(side.patch)),
                               pos);
      std::memcpy(varyings.data() + slot * stride, &r, sizeof(VF));
      position[slot] = position[side.point];  // the position is the point's, always
    }
  });
  if (stats.keepCanonical) {
    stats.canonicalVertex.resize(vertexTotal);
    for (size_t i = 0; i < pointCount; ++i) stats.canonicalVertex[i] = uint32_t(i);
    for (size_t i = 0; i < s.sides.size(); ++i)
      stats.canonicalVertex[pointCount + i] = s.sides[i].point;
  }
  stats.points = pointCount;
  stats.vertices = vertexTotal;
  stats.triangles = triangleCount;
  stats.depth = mesh.depth;
  stats.capped = mesh.capped;
  // The result goes to v; v's old buffers come back to the scratch, for the next draw to reuse.
  std::swap(v.position, position);
  std::swap(v.varyings, varyings);
  std::swap(v.triangles, s.triangles);
  std::swap(v.primitiveId, s.primitiveId);
}

}  // namespace tessera
