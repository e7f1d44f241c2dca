// The draw call: tessera's graphics pipeline, stage by stage.
//
//   input assembly     topology + indices -> triangle list             (bin.h: assembleTriangles)
//   vertex stage       vertex functor once per referenced vertex      (here: runVertexStage)
//   [tessellation]     optional: edge factors, tessellator, domain    (tessellation.h)
//   primitive assembly facing and zero-area culling, clipping          (clip.h, setup.h)
//   setup              fixed-point edges, interpolation planes        (setup.h)
//   binning            triangles into 64x64 tiles, in order           (bin.h)
//   tiles              per tile: quads, fragment functor, merge        (quad.h, output_merger.h)
//
// A vertex functor pulls its own attributes:
//
//     template <class T> struct MyVaryings { glm::vec<2, T> uv; };
//     struct MyVertexShader {
//       const glm::vec3* positions; const glm::vec2* uvs; glm::mat4 mvp;
//       MyVaryings<float> operator()(uint32_t vertexIndex, glm::vec4& gl_Position) const {
//         gl_Position = mvp * glm::vec4(positions[vertexIndex], 1.0f);
//         return {uvs[vertexIndex]};
//       }
//     };
//
// The varyings struct is a template on the scalar type; the pipeline instantiates it for the quad
// lane types to hand the fragment functor (fragment.h) its interpolated inputs. Its members must be
// floats (or glm vectors of them) only, nothing else.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <type_traits>
#include <vector>

#include "tessera/raster/bin.h"
#include "tessera/raster/clip.h"
#include "tessera/raster/fragment.h"
#include "tessera/raster/quad.h"
#include "tessera/raster/render_pass.h"
#include "tessera/raster/resolve_avx2.h"
#include "tessera/raster/setup.h"
#include "tessera/raster/state.h"
#include "tessera/raster/target.h"
#include "tessera/raster/tessellation.h"
#include "tessera/raster/threading.h"
#include "tessera/raster/trace.h"
#include "tessera/shading/sampler.h"

namespace tessera {

/// What to draw: the vertex count and an optional index buffer, plus the pipeline state.
struct DrawCall {
  PipelineState state;
  uint32_t vertexCount = 0;
  IndexType indexType = IndexType::none;
  const void* indices = nullptr;
  uint32_t indexCount = 0;  // with indexType none, vertexCount vertices are drawn in order
  /// gl_PrimitiveID per assembled triangle (a triangle list drawn after tessellation: each
  /// triangle's patch), or null: the triangle's index.
  const uint32_t* primitiveIds = nullptr;
};

/// No tessellation stage: the vertex stage's triangles go straight to primitive assembly.
struct NoTessellation {};

namespace detail {

template <class V>
struct varyings_of;
template <template <class> class V>
struct varyings_of<V<float>> {
  template <class T>
  using type = V<T>;
};

// Sets up everything that does not depend on the functors' types.
struct DrawPlan {
  AssemblyParams assembly;
  ShadeState shade;
  TileGrid grid;
  PixelRect bounds;
  PixelRect viewportBounds;  // bounds without the scissor
  bool scissored = false;
  TargetView target;
};

DrawPlan planDraw(const DrawCall& call, const Framebuffer& fb, uint32_t stride);
/// The framebuffer's width and height; throws std::invalid_argument ("WHO: ...") when it has no
/// attachment or its two differ in size.
void framebufferExtent(const Framebuffer& fb, const char* who, int32_t& w, int32_t& h);

/// Memory a draw needs between its stages. Taken from a pool for the length of one draw and then
/// handed to the next, so that a frame of many draws does not allocate (and page-fault) its
/// buffers again each time, and draws in flight at once (from several threads, or nested in
/// another draw's parallel task) never share one.
struct DrawScratch {
  VertexStageOutput vertices;
  std::vector<uint8_t> referenced;
  VertexClipData clip;
  std::vector<SetupChunk> chunks;
  size_t chunkCount = 0;  // chunks in use by the current draw
  std::vector<DrawStats> tileStats;
};
/// A DrawScratch of the pool's, owned until destruction.
class ScratchLease {
 public:
  ScratchLease();
  ~ScratchLease();
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  DrawScratch& operator*() const { return *scratch_; }

 private:
  DrawScratch* scratch_;
};

/// Primitive assembly, setup and binning of all triangles, in parallel chunks
/// (scratch.chunks[0 .. scratch.chunkCount)).
void assembleAndBin(const DrawPlan& plan, DrawScratch& scratch);

/// Records in `out` the triangles whose footprint (unclipped, uncull, unscissored) holds window
/// pixel (x, y) but which the pipeline gave no fragment there, and why (trace.h). The same
/// clipping, viewport transform and setup functions as assembleAndBin, with the one rule lifted.
void traceMissedPrimitives(const DrawPlan& plan, const DrawScratch& scratch, int32_t x, int32_t y,
                           uint32_t drawIndex, std::vector<PrimitiveRecord>& out,
                           uint32_t& sequence);

/// Converts output-image coordinates to window coordinates of the draw's convention.
inline void outputToWindow(const TargetView& tv, int32_t x, int32_t y, int32_t& wx, int32_t& wy) {
  wx = x;
  wy = tv.flipY ? tv.height - 1 - y : y;
}

/// The AVX2 pass 1's view of triangle `t` in a tile (resolve_avx2.h).
inline ResolveJob resolveJob(const DrawPlan& plan, const TargetView& tv, const TriangleSetup& t,
                             const PixelRect& area, uint32_t* winner, int32_t ox, int32_t oy,
                             uint32_t k) {
  ResolveJob j;
  for (int e = 0; e < 3; ++e) {
    j.edgeC[e] = t.edge[e].c;
    j.edgeA[e] = t.edge[e].a;
    j.edgeB[e] = t.edge[e].b;
  }
  j.refX = t.refX, j.refY = t.refY;
  j.l1r = t.l1r, j.l1x = t.l1x, j.l1y = t.l1y;
  j.l2r = t.l2r, j.l2x = t.l2x, j.l2y = t.l2y;
  j.z0 = t.z0, j.dz1 = t.dz1, j.dz2 = t.dz2;
  j.x0 = std::max(t.bbox.x0, area.x0), j.y0 = std::max(t.bbox.y0, area.y0);
  j.x1 = std::min(t.bbox.x1, area.x1), j.y1 = std::min(t.bbox.y1, area.y1);
  j.minDepth = plan.shade.minDepth, j.maxDepth = plan.shade.maxDepth;
  j.depth = tv.depth;
  j.depthPitch = int64_t(tv.depthPitch);
  j.width = tv.width, j.height = tv.height;
  j.flipY = tv.flipY;
  j.originX = tv.originX, j.originY = tv.originY;
  j.depthTest = plan.shade.depth.testEnable && tv.depth;
  j.depthWrite = plan.shade.depth.writeEnable;
  j.compareOp = int(plan.shade.depth.compareOp);
  j.winner = winner;
  j.ox = ox, j.oy = oy;
  j.k = k;
  return j;
}

/// Rasterizes, shades and merges the triangles of the draw binned to `tile`, writing through `tv`:
/// the framebuffer itself (a draw outside a render pass) or the tile's own buffers in a render
/// pass (render_pass.h). Either way the same operations in the same order: the same bytes.
template <class T, class VS, class FS, class Trace>
void runTile(const DrawPlan& plan, const DrawScratch& scratch, const FS& fs, Trace* trace,
             size_t tile, const TargetView& tv, DrawStats& stats) {
  using VF = std::invoke_result_t<const VS&, uint32_t, glm::vec4&>;
  using VT = typename varyings_of<VF>::template type<T>;
  static_assert(sizeof(VT) == sizeof(VF) * (sizeof(T) / sizeof(float)),
                "the varyings template must hold only floats (and glm vectors of floats)");
  int32_t traceX = -1, traceY = -1;
  if constexpr (Trace::enabled) outputToWindow(plan.target, trace->x, trace->y, traceX, traceY);

  const TileGrid& grid = plan.grid;
  const SetupChunk* chunks = scratch.chunks.data();
  const size_t chunkCount = scratch.chunkCount;
  // Hidden-surface removal (as tile-based GPUs do it): when the result of a pixel is simply the
  // colour of the last fragment that passed the depth test, a tile first resolves visibility for
  // all its triangles and then shades only the winners. Every written value is bit-identical to
  // shading in submission order; the functor just runs less often.
  // A functor that reads gl_HelperInvocation would see the visible lanes only (fragment.h).
  constexpr bool kPure = !fsDiscards<FS>() && !fsWritesDepth<FS>() && !fsHasSideEffects<FS>() &&
                         !fsReadsHelperInvocation<FS>();
  const bool hsr = kPure && !plan.shade.blend.enable;
  // Pass 1 on rows of eight pixels where the CPU has AVX2 (resolve_avx2.h: the same results).
  const bool avx2Resolve = hsr && avx2Enabled();

  const int32_t tx = int32_t(tile) % grid.tilesX, ty = int32_t(tile) / grid.tilesX;
  const int32_t ox = grid.originX + tx * kTileSize, oy = grid.originY + ty * kTileSize;
  PixelRect area;
  area.x0 = std::max(ox, plan.bounds.x0);
  area.y0 = std::max(oy, plan.bounds.y0);
  area.x1 = std::min(ox + kTileSize - 1, plan.bounds.x1);
  area.y1 = std::min(oy + kTileSize - 1, plan.bounds.y1);
  bool any = false;
  for (size_t c = 0; c < chunkCount && !any; ++c)
    any = chunks[c].binOffset[tile] != chunks[c].binOffset[tile + 1];
  if (!any) return;  // nothing binned here
  QuadShader<T, VT, FS, Trace> shader(plan.shade, fs, tv, trace, traceX, traceY);
  auto rowsOf = [&](int32_t qy) { return shader.rows(qy); };
  auto forEachTriangle = [&](auto&& body) {
    uint32_t k = 0;
    for (size_t c = 0; c < chunkCount; ++c) {
      const SetupChunk& chunk = chunks[c];
      for (uint32_t i = chunk.binOffset[tile]; i < chunk.binOffset[tile + 1]; ++i, ++k)
        body(chunk.triangles[chunk.binItems[i]], chunk.varyings.data(), k);
    }
  };
  if (!hsr) {
    forEachTriangle([&](const TriangleSetup& t, const float* vary, uint32_t) {
      const float* v = vary + t.varyings;
      rasterizeTriangle<T>(t, area, rowsOf,
                           [&](int32_t qx, int32_t qy, unsigned mask, const QuadRows& rows) {
                             shader.shade(t, v, qx, qy, mask, rows, stats);
                           });
    });
    return;
  }
  // Pass 1: depth test and depth writes, recording which triangle owns each pixel.
  struct Owner {
    const TriangleSetup* t;
    const float* varyings;
  };
  // The winner buffer is all ~0u between tiles: each tile resets what it wrote, so a tile with
  // a few small triangles neither clears nor scans the whole 64x64 buffer.
  thread_local std::vector<uint32_t> winner;
  thread_local std::vector<Owner> owners;
  if (winner.size() != size_t(kTileSize) * kTileSize)
    winner.assign(size_t(kTileSize) * kTileSize, ~0u);
  owners.clear();
  PixelRect used;  // union of the triangles' bounding boxes within the tile
  used.x0 = area.x1 + 1, used.y0 = area.y1 + 1, used.x1 = area.x0 - 1, used.y1 = area.y0 - 1;
  // Clears what this tile wrote (the union of its triangles' boxes, widened to whole quads).
  auto reset = [&] {
    if (used.empty()) return;
    const int32_t x0 = used.x0 & ~1, x1 = used.x1 | 1;
    for (int32_t y = used.y0 & ~1; y <= (used.y1 | 1); ++y) {
      uint32_t* row = winner.data() + size_t(y - oy) * kTileSize;
      std::fill(row + (x0 - ox), row + (x1 - ox) + 1, ~0u);
    }
  };
  try {
    forEachTriangle([&](const TriangleSetup& t, const float* vary, uint32_t k) {
      owners.push_back({&t, vary + t.varyings});
      used.x0 = std::min(used.x0, std::max(t.bbox.x0, area.x0));
      used.y0 = std::min(used.y0, std::max(t.bbox.y0, area.y0));
      used.x1 = std::max(used.x1, std::min(t.bbox.x1, area.x1));
      used.y1 = std::max(used.y1, std::min(t.bbox.y1, area.y1));
      if constexpr (!Trace::enabled && std::is_same_v<T, simd::qfloat>) {
        if (avx2Resolve) {
          stats.earlyRejected +=
              resolveTriangleAvx2(resolveJob(plan, tv, t, area, winner.data(), ox, oy, k));
          return;
        }
      }
      rasterizeTriangle<T>(t, area, rowsOf,
                           [&](int32_t qx, int32_t qy, unsigned mask, const QuadRows& rows) {
                             shader.resolve(t, k, qx, qy, mask, rows, winner.data(), ox, oy, stats);
                           });
    });
    if (!used.empty() && tv.color) {
      // Pass 2: every quad of the region, once per triangle that owns some of its pixels, on
      // exactly those lanes. Each pixel is written once, so the order of these calls cannot
      // matter. (Depth-only draws are done after pass 1.)
      for (int32_t qy = used.y0 & ~1; qy <= used.y1; qy += 2) {
        const QuadRows rows = rowsOf(qy);
        const uint32_t* w0 = winner.data() + size_t(qy - oy) * kTileSize;
        const uint32_t* w1 = w0 + kTileSize;
        for (int32_t qx = used.x0 & ~1; qx <= used.x1; qx += 2) {
          const size_t x = size_t(qx - ox);
          uint32_t id[4] = {w0[x], w0[x + 1], w1[x], w1[x + 1]};
          unsigned left = (id[0] != ~0u ? 1u : 0u) | (id[1] != ~0u ? 2u : 0u) |
                          (id[2] != ~0u ? 4u : 0u) | (id[3] != ~0u ? 8u : 0u);
          while (left) {
            const uint32_t k = id[__builtin_ctz(left)];
            unsigned own = 0;
            for (int i = 0; i < 4; ++i) own |= (id[i] == k ? 1u : 0u) << i;
            left &= ~own;
            shader.template shade<true>(*owners[k].t, owners[k].varyings, qx, qy, own, rows, stats);
          }
        }
      }
    }
  } catch (...) {
    reset();  // keep the buffer all ~0u for the next tile, even when a functor throws
    throw;
  }
  reset();
}

/// All tiles of a draw outside a render pass, in parallel, straight into the framebuffer.
template <class T, class VS, class FS, class Trace>
DrawStats runTiles(const DrawPlan& plan, DrawScratch& scratch, const FS& fs, Trace* trace) {
  std::vector<DrawStats>& tileStats = scratch.tileStats;
  tileStats.assign(size_t(plan.grid.count()), DrawStats{});
  parallelFor(size_t(plan.grid.count()), [&](size_t tile) {
    runTile<T, VS>(plan, scratch, fs, trace, tile, plan.target, tileStats[tile]);
  });
  DrawStats total;
  for (const DrawStats& s : tileStats) total += s;  // tile order: deterministic
  return total;
}

/// A draw recorded into a render pass: its plan and front-end results, and a copy of its fragment
/// functor, until the pass runs its tiles.
struct RecordedDraw {
  DrawPlan plan;
  std::unique_ptr<ScratchLease> scratch;
  virtual ~RecordedDraw() = default;
  /// runTile() for this draw.
  virtual void runTile(size_t tile, const TargetView& tv, DrawStats& stats) const = 0;
};

template <class VS, class FS>
struct RecordedDrawOf final : RecordedDraw {
  RecordedDrawOf(const FS& f, bool s) : fs(f), simd(s) {}
  FS fs;
  bool simd;  // the lanes chosen when the draw was recorded
  void runTile(size_t tile, const TargetView& tv, DrawStats& stats) const override {
    NoTrace* none = nullptr;
    if (simd) {
      detail::runTile<simd::qfloat, VS>(plan, **scratch, fs, none, tile, tv, stats);
    } else {
      detail::runTile<scalar::qfloat, VS>(plan, **scratch, fs, none, tile, tv, stats);
    }
  }
};

}  // namespace detail

/// Runs the vertex functor on every vertex the triangle list references (in parallel), caching
/// the results by index.
/// Unreferenced vertices' slots are left as they are (never read).
template <class VS>
void runVertexStage(const VS& vs, uint32_t vertexCount, VertexStageOutput& out,
                    std::vector<uint8_t>& referenced) {
  using VF = std::invoke_result_t<const VS&, uint32_t, glm::vec4&>;
  static_assert(std::is_trivially_copyable_v<VF> && sizeof(VF) % sizeof(float) == 0,
                "vertex functors return a struct of floats");
  out.stride = uint32_t(sizeof(VF) / sizeof(float));
  out.position.resize(vertexCount);
  out.varyings.resize(size_t(vertexCount) * out.stride);
  referenced.assign(vertexCount, 0);
  for (uint32_t v : out.triangles) referenced[v] = 1;
  constexpr uint32_t kBlock = 1024;
  parallelFor((size_t(vertexCount) + kBlock - 1) / kBlock, [&](size_t block) {
    uint32_t begin = uint32_t(block) * kBlock, end = std::min(vertexCount, begin + kBlock);
    for (uint32_t v = begin; v < end; ++v) {
      if (!referenced[v]) continue;
      VF r = vs(v, out.position[v]);
      std::memcpy(out.varyings.data() + size_t(v) * out.stride, &r, sizeof(VF));
    }
  });
}

/// Draws. Throws std::invalid_argument for an invalid call (an index past the vertex count,
/// attachments of different sizes, no attachment at all) before anything is written.
/// `tess`, a Tessellation (tessellation.h), runs the tessellation stage on the triangles; its
/// errors (a bad weld) are std::invalid_argument, also before anything is written.
/// `trace`, when given, records the history of one pixel (trace.h).
template <class VS, class FS, class Tess = NoTessellation, class Trace = NoTrace>
DrawStats draw(const DrawCall& call, const Framebuffer& fb, const VS& vs, const FS& fs,
               const Tess& tess = {}, Trace* trace = nullptr) {
  using VF = std::invoke_result_t<const VS&, uint32_t, glm::vec4&>;
  const PinnedFloatingPoint pinned;  // the caller's rounding mode and FTZ/DAZ change nothing
  const uint32_t count = call.indexType == IndexType::none ? call.vertexCount : call.indexCount;
  detail::DrawPlan plan = detail::planDraw(call, fb, uint32_t(sizeof(VF) / sizeof(float)));
  if constexpr (Trace::enabled) {
    if (fb.pass)
      throw std::invalid_argument(
          "draw: a traced draw cannot be recorded into a render pass (trace without one)");
  }
  auto lease = std::make_unique<detail::ScratchLease>();
  detail::DrawScratch& scratch = **lease;
  VertexStageOutput& vertices = scratch.vertices;
  vertices.primitiveId.clear();
  assembleTriangles(call.state.topology, call.state.raster.provokingVertex, call.indexType,
                    call.indices, count, call.vertexCount, vertices.triangles);
  if (call.primitiveIds) {
    if (call.state.topology != Topology::triangleList)
      throw std::invalid_argument("draw: primitiveIds need a triangle list");
    vertices.primitiveId.assign(call.primitiveIds,
                                call.primitiveIds + vertices.triangles.size() / 3);
  }
  runVertexStage(vs, call.vertexCount, vertices, scratch.referenced);
  if constexpr (!std::is_same_v<Tess, NoTessellation>) {
    runTessellationStage<VF>(tess, plan.assembly.convention, plan.assembly.viewport, vertices);
    // Every generated vertex is referenced by a generated triangle.
    scratch.referenced.assign(vertices.position.size(), 1);
  }
  detail::assembleAndBin(plan, scratch);
  if constexpr (Trace::enabled) {
    int32_t wx, wy;
    detail::outputToWindow(plan.target, trace->x, trace->y, wx, wy);
    detail::traceMissedPrimitives(plan, scratch, wx, wy, trace->drawIndex, trace->missed,
                                  trace->nextSequence);
  }
  DrawStats stats;
  stats.triangles = vertices.triangles.size() / 3;  // after tessellation
  for (size_t c = 0; c < scratch.chunkCount; ++c) {
    stats.clipped += scratch.chunks[c].clipped;
    stats.dropped += scratch.chunks[c].dropped;
    stats.setupTriangles += scratch.chunks[c].triangles.size();
  }
  if constexpr (!Trace::enabled) {
    if (fb.pass) {  // the tiles run when the pass ends (render_pass.h)
      auto recorded = std::make_unique<detail::RecordedDrawOf<VS, FS>>(fs, simdEnabled());
      recorded->plan = std::move(plan);
      recorded->scratch = std::move(lease);
      fb.pass->record(std::move(recorded));
      return stats;
    }
  }
  if (simdEnabled()) {
    stats += detail::runTiles<simd::qfloat, VS>(plan, scratch, fs, trace);
  } else {
    stats += detail::runTiles<scalar::qfloat, VS>(plan, scratch, fs, trace);
  }
  return stats;
}

namespace detail {
// The traced draw, out of line and marked cold: a renderer that can trace instantiates both
// draws, and the traced one must not take the untraced one's share of the compiler's inlining.
template <class VS, class FS, class Tess>
[[gnu::cold, gnu::noinline]] DrawStats drawTracedCold(const DrawCall& call, const Framebuffer& fb,
                                                      const VS& vs, const FS& fs, PixelTrace& trace,
                                                      const Tess& tess) {
  return draw(call, fb, vs, fs, tess, &trace);
}
}  // namespace detail

/// draw() recording into `trace` when one is given, else the untraced draw: for renderers that
/// trace on request (both are instantiated).
template <class VS, class FS, class Tess = NoTessellation>
DrawStats drawTraceable(const DrawCall& call, const Framebuffer& fb, const VS& vs, const FS& fs,
                        PixelTrace* trace, const Tess& tess = {}) {
  if (trace) [[unlikely]]
    return detail::drawTracedCold(call, fb, vs, fs, *trace, tess);
  return draw(call, fb, vs, fs, tess);
}

/// Draws with a pixel trace: the same code path as draw(), recording into `trace`.
template <class VS, class FS, class Tess = NoTessellation>
DrawStats drawTraced(const DrawCall& call, const Framebuffer& fb, const VS& vs, const FS& fs,
                     PixelTrace& trace, const Tess& tess = {}) {
  return draw(call, fb, vs, fs, tess, &trace);
}

}  // namespace tessera
