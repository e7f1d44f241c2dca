// The tile stage: rasterize a set-up triangle into 2x2 quads, interpolate, shade, merge.
//
// For one triangle inside one tile:
//   1. 8x8 blocks: each edge function is evaluated at the block's corners (64-bit). A block outside
//      any edge is skipped; a block inside all three is fully covered (no per-pixel edge tests); a
//      block that an edge crosses is stepped quad by quad in 32-bit lanes (the values of a crossing
//      edge are bounded by 7 (|dx| + |dy|) < 2^28 there).
//   2. Each quad with at least one covered pixel is shaded on all four lanes: the uncovered ones
//      are helper lanes.
//   3. Early depth (when the functor allows it), perspective-correct varyings, the fragment
//   functor,
//      late depth, blending and the write to the target.
// The lane type T decides SIMD or scalar; the arithmetic is identical.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "tessera/raster/fragment.h"
#include "tessera/raster/output_merger.h"
#include "tessera/raster/setup.h"
#include "tessera/raster/state.h"
#include "tessera/raster/target.h"
#include "tessera/raster/trace.h"
#include "tessera/shading/derivatives.h"
#include "tessera/shading/lookup_trace.h"

namespace tessera {

/// Counts of what a draw did, summed over tiles in tile order.
struct DrawStats {
  uint64_t triangles = 0;       // assembled input triangles
  uint64_t clipped = 0;         // input triangles that needed clipping
  uint64_t dropped = 0;         // input triangles with NaN or Inf positions
  uint64_t setupTriangles = 0;  // triangles that reached rasterization (after clip and cull)
  uint64_t quads = 0;           // quads shaded (fragment functor invocations)
  uint64_t fragments = 0;       // covered lanes shaded
  uint64_t helperLanes = 0;     // helper lanes shaded
  uint64_t earlyRejected = 0;   // covered lanes rejected by early depth before shading
  uint64_t written = 0;         // fragments that reached the colour or depth target
  DrawStats& operator+=(const DrawStats& o) {
    triangles += o.triangles;
    clipped += o.clipped;
    dropped += o.dropped;
    setupTriangles += o.setupTriangles;
    quads += o.quads;
    fragments += o.fragments;
    helperLanes += o.helperLanes;
    earlyRejected += o.earlyRejected;
    written += o.written;
    return *this;
  }
};

namespace detail {

/// Where a draw writes: the framebuffer seen in window coordinates of the convention.
struct TargetView {
  uint8_t* color = nullptr;
  size_t colorPitch = 0;
  size_t colorBpp = 0;
  Format format = Format::rgba8Unorm;
  float* depth = nullptr;
  size_t depthPitch = 0;  // floats
  int32_t width = 0, height = 0;
  bool flipY = false;  // GL: window row y is picture row height - 1 - y
  // The pixel that color and depth point at: (0, 0) for the whole target, the tile's first pixel
  // for a render pass's tile buffers (which hold window rows, flipY false). width and height stay
  // the target's.
  int32_t originX = 0, originY = 0;
  int32_t pictureRow(int32_t y) const { return flipY ? height - 1 - y : y; }
  uint8_t* colorAt(int32_t x, int32_t y) const {
    return color + ptrdiff_t(pictureRow(y) - originY) * ptrdiff_t(colorPitch) +
           ptrdiff_t(x - originX) * ptrdiff_t(colorBpp);
  }
  float* depthAt(int32_t x, int32_t y) const {
    return depth + ptrdiff_t(pictureRow(y) - originY) * ptrdiff_t(depthPitch) + (x - originX);
  }
};

/// The target rows of one quad row: window rows qy (lanes 0, 1) and qy + 1 (lanes 2, 3), at x = x0.
/// When qy + 1 lies outside the target (odd heights), both point at row qy.
struct QuadRows {
  uint8_t* color[2] = {nullptr, nullptr};  // at x = x0
  float* depth[2] = {nullptr, nullptr};
  int32_t x0 = 0;        // the target view's originX: the pointers never point before its memory
  bool bothRows = true;  // row qy + 1 exists
};

inline QuadRows quadRows(const TargetView& tv, int32_t qy) {
  QuadRows r;
  r.x0 = tv.originX;
  r.bothRows = qy + 1 < tv.height;
  const int32_t y1 = r.bothRows ? qy + 1 : qy;
  if (tv.color) {
    r.color[0] = tv.colorAt(tv.originX, qy);
    r.color[1] = tv.colorAt(tv.originX, y1);
  }
  if (tv.depth) {
    r.depth[0] = tv.depthAt(tv.originX, qy);
    r.depth[1] = tv.depthAt(tv.originX, y1);
  }
  return r;
}

/// Per-draw state of the fragment and output-merger stages.
struct ShadeState {
  DepthState depth;
  BlendState blend;
  float minDepth = 0.0f, maxDepth = 1.0f;
  uint32_t stride = 0;
  bool anyNoPerspective = false;
  std::vector<uint8_t> noPerspective;  // per varying float
};

/// Packs the interpolated varyings (stride lanes) into the functor's struct.
template <class VT, class T>
inline void packVaryings(VT& out, const T* values) {
  static_assert(std::is_trivially_copyable_v<VT>, "varyings must be trivially copyable");
  std::memcpy(static_cast<void*>(&out), values, sizeof(VT));
}

template <class T, class VT, class FS, class Trace>
class QuadShader {
 public:
  using B = qbool_for<T>;
  static constexpr bool kLateDepth = fsDiscards<FS>() || fsWritesDepth<FS>();
  static constexpr uint32_t kStride = sizeof(VT) / sizeof(T);

  QuadShader(const ShadeState& st, const FS& fs, const TargetView& tv, Trace* trace, int32_t traceX,
             int32_t traceY)
      : st_(st), fs_(fs), tv_(tv), trace_(trace), traceX_(traceX), traceY_(traceY) {}

  /// The screen-space barycentrics l1, l2 of the quad's lanes and their window depth, clamped to
  /// the depth range.
  T barycentricsAndDepth(const TriangleSetup& t, int32_t qx, int32_t qy, T& l1, T& l2) const {
    // Lane pixels relative to the triangle's reference pixel (small integers: exact).
    const T dx = T(float(qx - t.refX)) + T(0.0f, 1.0f, 0.0f, 1.0f);
    const T dy = T(float(qy - t.refY)) + T(0.0f, 0.0f, 1.0f, 1.0f);
    l1 = T(t.l1r) + T(t.l1x) * dx + T(t.l1y) * dy;
    l2 = T(t.l2r) + T(t.l2x) * dx + T(t.l2y) * dy;
    const T z = T(t.z0) + l1 * T(t.dz1) + l2 * T(t.dz2);
    return min(max(z, T(st_.minDepth)), T(st_.maxDepth));
  }

  /// Shades the quad with top-left (window) pixel (qx, qy); `mask` = covered lanes. With
  /// `kDepthResolved` (the second pass of hidden-surface removal) the depth test has already been
  /// done by resolve() and `mask` holds exactly the lanes this triangle wins.
  template <bool kDepthResolved = false>
  void shade(const TriangleSetup& t, const float* vary, int32_t qx, int32_t qy, unsigned mask,
             const QuadRows& rows, DrawStats& stats) {
    const unsigned covered = mask;
    T l1, l2;
    const T z = barycentricsAndDepth(t, qx, qy, l1, l2);

    // All four pixels inside the target: whole-quad vector loads and stores are safe. Otherwise
    // (odd sizes, at the target's right or top edge) lanes are accessed one by one.
    const bool full = rows.bothRows && qx + 1 < tv_.width;

    // Early depth.
    const bool depthTest = st_.depth.testEnable && tv_.depth && !kDepthResolved;
    T stored(0.0f);
    if (depthTest) stored = loadDepth(rows, qx, mask, full);
    if constexpr (!kLateDepth) {
      if (depthTest) {
        unsigned pass = depthCompare(st_.depth.compareOp, z, stored).bits();
        if constexpr (Trace::enabled) traceEarly(t, qx, qy, covered, z, stored, pass);
        stats.earlyRejected += popcount4(mask & ~pass);
        mask &= pass;
        if (!mask) return;
        if (st_.depth.writeEnable) storeDepth(rows, qx, z, stored, mask, full);
      }
    }

    // Perspective-correct barycentrics: interpolate 1/w and l_k / w_k linearly, then divide.
    const T q = T(t.q0) + l1 * T(t.q1 - t.q0) + l2 * T(t.q2 - t.q0);
    const T rq = T(1.0f) / q;
    const T p1 = l1 * T(t.q1) * rq;
    const T p2 = l2 * T(t.q2) * rq;

    T values[kStride > 0 ? kStride : 1];
    const uint32_t n = st_.stride;
    const float* v0 = vary;
    const float* d1 = vary + n;
    const float* d2 = vary + 2 * n;
    if (!st_.anyNoPerspective) {
      for (uint32_t k = 0; k < kStride; ++k) values[k] = T(v0[k]) + p1 * T(d1[k]) + p2 * T(d2[k]);
    } else {
      for (uint32_t k = 0; k < kStride; ++k) {
        bool np = st_.noPerspective[k];
        values[k] = T(v0[k]) + (np ? l1 : p1) * T(d1[k]) + (np ? l2 : p2) * T(d2[k]);
      }
    }
    VT in;
    packVaryings(in, values);

    Fragment<T> frag;
    frag.gl_FragCoord = glm::vec<4, T>(T(float(qx) + 0.5f) + T(0.0f, 1.0f, 0.0f, 1.0f),
                                       T(float(qy) + 0.5f) + T(0.0f, 0.0f, 1.0f, 1.0f), z, q);
    frag.gl_FrontFacing = t.frontFacing;
    frag.gl_PrimitiveID = int32_t(t.primitiveId);
    if constexpr (kDepthResolved) {
      frag.gl_HelperInvocation = HelperInvocation<B>::guarded();
    } else {
      frag.gl_HelperInvocation = !B::fromBits(mask);
    }
    // The traced pixel's lane records its texture lookups while the functor runs (lookup_trace.h).
    // (An empty struct without a trace: nothing is constructed per quad.)
    struct NoLookups {};
    [[maybe_unused]] std::conditional_t<Trace::enabled, LookupTrace, NoLookups> lookups;
    [[maybe_unused]] const int tracedLane = Trace::enabled ? traceLane(qx, qy) : -1;
    if constexpr (Trace::enabled) {
      if (tracedLane >= 0) {
        lookups.lane = tracedLane;
        const LookupTraceScope scope(&lookups);
        fs_(in, frag);
      } else {
        fs_(in, frag);
      }
    } else {
      fs_(in, frag);
    }

    stats.quads += 1;
    stats.fragments += popcount4(mask);
    stats.helperLanes += 4 - popcount4(mask);

    unsigned live = mask;
    unsigned killed = frag.killed.bits();
    if constexpr (!fsDiscards<FS>()) {
      if (killed)
        throw std::logic_error(
            "fragment functor called discard() without declaring `static constexpr bool discards "
            "= true` (needed to disable early depth)");
    }
    live &= ~killed;
    T fragDepth = z;
    unsigned depthPass = live;
    if constexpr (kLateDepth) {
      if constexpr (fsWritesDepth<FS>()) {
        fragDepth = min(max(frag.gl_FragDepth, T(st_.minDepth)), T(st_.maxDepth));
      }
      if (depthTest) {
        depthPass = live & depthCompare(st_.depth.compareOp, fragDepth, stored).bits();
        if (st_.depth.writeEnable && depthPass)
          storeDepth(rows, qx, fragDepth, stored, depthPass, full);
      }
    }
    [[maybe_unused]] FragmentRecord* record = nullptr;
    if constexpr (Trace::enabled) {
      if (tracedLane >= 0) {
        if (!((mask >> tracedLane) & 1u)) {
          traceHelper(t, qx, qy, covered, tracedLane, values, frag.color, lookups);
        } else if constexpr (kDepthResolved) {
          record = traceResolvedShading(tracedLane, values, frag.color);
        } else {
          record = traceShaded(t, qx, qy, covered, tracedLane, killed, depthPass, fragDepth, stored,
                               values, frag.color);
        }
        if (record) {
          record->lookups = std::move(lookups.lookups);
          record->blended = record->written && st_.blend.enable;
          if (record->written) record->colorBefore = tracedPixel(rows, qx, tracedLane);
        }
      }
    }
    if (tv_.color && depthPass) storeColor(rows, qx, frag.color, depthPass, full);
    if constexpr (Trace::enabled) {
      if (record && record->written) record->colorAfter = tracedPixel(rows, qx, tracedLane);
    }
    stats.written += popcount4(depthPass);
  }

  /// Hidden-surface removal, pass 1: the depth test and depth write of the quad, as shade() would
  /// do them, recording in `winner` (the tile's pixels, row stride kTileSize, origin (ox, oy)) that
  /// triangle `k` of the tile now owns the lanes that passed. No shading.
  void resolve(const TriangleSetup& t, uint32_t k, int32_t qx, int32_t qy, unsigned mask,
               const QuadRows& rows, uint32_t* winner, int32_t ox, int32_t oy, DrawStats& stats) {
    const unsigned covered = mask;
    T l1, l2;
    const T z = barycentricsAndDepth(t, qx, qy, l1, l2);
    const bool full = rows.bothRows && qx + 1 < tv_.width;
    if (st_.depth.testEnable && tv_.depth) {
      T stored = loadDepth(rows, qx, mask, full);
      unsigned pass = depthCompare(st_.depth.compareOp, z, stored).bits();
      if constexpr (Trace::enabled) traceResolve(t, k, qx, qy, covered, z, stored, pass);
      stats.earlyRejected += popcount4(mask & ~pass);
      mask &= pass;
      if (!mask) return;
      if (st_.depth.writeEnable) storeDepth(rows, qx, z, stored, mask, full);
    } else if constexpr (Trace::enabled) {
      traceResolve(t, k, qx, qy, covered, z, T(0.0f), covered);
    }
    // The winner buffer is the tile's own: a whole-quad read-modify-write is always safe.
    using I = qint_for<T>;
    uint32_t* w0 = winner + size_t(qy - oy) * kTileSize + size_t(qx - ox);
    select(qbool_for<T>::fromBits(mask), I(int32_t(k)), I::load2x2(w0, w0 + kTileSize))
        .store2x2(w0, w0 + kTileSize);
  }

  /// The target rows of the quad row at window y = qy.
  QuadRows rows(int32_t qy) const { return quadRows(tv_, qy); }

 private:
  // Baseline x86-64 has no popcnt instruction; a 16-entry table is faster than libgcc's call.
  static unsigned popcount4(unsigned m) { return (0x4332322132212110ull >> ((m & 15u) * 4)) & 15u; }

  float* depthLane(const QuadRows& rows, int32_t qx, int lane) const {
    return rows.depth[lane >> 1] + (qx - rows.x0) + (lane & 1);
  }
  uint8_t* colorLane(const QuadRows& rows, int32_t qx, int lane) const {
    return rows.color[lane >> 1] + size_t(qx - rows.x0 + (lane & 1)) * tv_.colorBpp;
  }

  T loadDepth(const QuadRows& rows, int32_t qx, unsigned mask, bool full) const {
    if (full) return T::load2x2(rows.depth[0] + (qx - rows.x0), rows.depth[1] + (qx - rows.x0));
    // Lanes outside the target read the first covered lane's pixel instead (never written).
    alignas(16) float d[4];
    const int first = __builtin_ctz(mask);
    for (int i = 0; i < 4; ++i) d[i] = *depthLane(rows, qx, ((mask >> i) & 1u) ? i : first);
    return T::load(d);
  }

  void storeDepth(const QuadRows& rows, int32_t qx, T z, T stored, unsigned mask, bool full) const {
    if (full) {
      // The tile owns all four pixels: write back the old values where the mask is clear.
      (mask == 15u ? z : select(qbool_for<T>::fromBits(mask), z, stored))
          .store2x2(rows.depth[0] + (qx - rows.x0), rows.depth[1] + (qx - rows.x0));
      return;
    }
    alignas(16) float zs[4];
    z.store(zs);
    for (int i = 0; i < 4; ++i)
      if ((mask >> i) & 1u) *depthLane(rows, qx, i) = zs[i];
  }

  void storeColor(const QuadRows& rows, int32_t qx, const glm::vec<4, T>& c, unsigned mask,
                  bool full) const {
    using I = qint_for<T>;
    if (tv_.format == Format::rgba8Unorm && !st_.blend.enable && st_.blend.writeMask == RGBA) {
      // UNORM8 in lanes: round(clamp(c, 0, 1) * 255), as floatToUnorm8 (NaN -> 0 through max's
      // operand order), packed R lowest.
      auto unorm = [](T v) { return toInt(min(max(v, T(0.0f)), T(1.0f)) * T(255.0f) + T(0.5f)); };
      I px = unorm(c.x) | (unorm(c.y) << 8) | (unorm(c.z) << 16) | (unorm(c.w) << 24);
      auto* r0 = reinterpret_cast<uint32_t*>(rows.color[0]) + (qx - rows.x0);
      auto* r1 = reinterpret_cast<uint32_t*>(rows.color[1]) + (qx - rows.x0);
      if (full) {
        if (mask == 15u) {
          px.store2x2(r0, r1);  // the whole quad: no need to read what is there
          return;
        }
        I old = I::load2x2(r0, r1);
        select(qbool_for<T>::fromBits(mask), px, old).store2x2(r0, r1);
        return;
      }
      alignas(16) int32_t p[4];
      px.store(p);
      for (int i = 0; i < 4; ++i)
        if ((mask >> i) & 1u) *reinterpret_cast<uint32_t*>(colorLane(rows, qx, i)) = uint32_t(p[i]);
      return;
    }
    uint8_t* px[4];
    const int first = __builtin_ctz(mask);
    for (int i = 0; i < 4; ++i) px[i] = colorLane(rows, qx, ((mask >> i) & 1u) ? i : first);
    mergeColor(tv_.format, st_.blend, c, mask, px);
  }

  // --- trace hooks (compiled only for an enabled trace policy) ---
  int traceLane(int32_t qx, int32_t qy) const {
    int32_t dx = traceX_ - qx, dy = traceY_ - qy;
    if (dx < 0 || dx > 1 || dy < 0 || dy > 1) return -1;
    return int(dx + 2 * dy);
  }
  void traceEarly(const TriangleSetup& t, int32_t qx, int32_t qy, unsigned covered, T z, T stored,
                  unsigned pass) {
    int lane = traceLane(qx, qy);
    if (lane < 0 || !((covered >> lane) & 1u) || ((pass >> lane) & 1u)) return;
    // Rejected by early depth: the functor will not run for this quad's lane.
    FragmentRecord r = baseRecord(t, qx, qy, lane, covered);
    r.depth = z[lane];
    r.storedDepth = stored[lane];
    r.depthTested = true;
    r.earlyDepth = true;
    r.depthPassed = false;
    push(std::move(r));
  }
  // The varyings of the lane and their fine derivatives.
  void traceInputs(FragmentRecord& r, int lane, const T* values) const {
    for (uint32_t k = 0; k < kStride; ++k) {
      r.varyings.push_back(values[k][lane]);
      r.ddx.push_back(dFdxFine(values[k])[lane]);
      r.ddy.push_back(dFdyFine(values[k])[lane]);
    }
  }
  static glm::vec4 laneColor(const glm::vec<4, T>& c, int lane) {
    return glm::vec4(c.x[lane], c.y[lane], c.z[lane], c.w[lane]);
  }
  glm::vec4 tracedPixel(const QuadRows& rows, int32_t qx, int lane) const {
    return decodePixel(tv_.format, colorLane(rows, qx, lane));
  }
  FragmentRecord* push(FragmentRecord&& r) {
    r.sequence = trace_->nextSequence++;
    trace_->fragments.push_back(std::move(r));
    return &trace_->fragments.back();
  }
  FragmentRecord* traceShaded(const TriangleSetup& t, int32_t qx, int32_t qy, unsigned covered,
                              int lane, unsigned killed, unsigned depthPass, T depth, T stored,
                              const T* values, const glm::vec<4, T>& color) {
    FragmentRecord r = baseRecord(t, qx, qy, lane, covered);
    const bool depthTest = st_.depth.testEnable && tv_.depth;
    r.depth = depth[lane];
    r.storedDepth = stored[lane];
    r.depthTested = depthTest;
    r.earlyDepth = depthTest && !kLateDepth;
    r.shaded = true;
    r.discarded = (killed >> lane) & 1u;
    r.depthPassed = r.discarded ? false : ((depthPass >> lane) & 1u) != 0;
    r.written = ((depthPass >> lane) & 1u) && tv_.color;
    traceInputs(r, lane, values);
    r.color = laneColor(color, lane);
    return push(std::move(r));
  }
  void traceHelper(const TriangleSetup& t, int32_t qx, int32_t qy, unsigned covered, int lane,
                   const T* values, const glm::vec<4, T>& color, LookupTrace& lookups) {
    FragmentRecord r = baseRecord(t, qx, qy, lane, covered);
    r.helper = true;
    r.shaded = true;
    r.depthPassed = false;
    traceInputs(r, lane, values);
    r.color = laneColor(color, lane);
    r.lookups = std::move(lookups.lookups);
    r.sequence = trace_->nextSequence++;
    trace_->helpers.push_back(std::move(r));
  }
  // Pass 1 records every covered fragment of the pixel with its depth test; pass 2 completes the
  // record of the one that won (the others were never shaded: their surface was hidden).
  void traceResolve(const TriangleSetup& t, uint32_t k, int32_t qx, int32_t qy, unsigned covered,
                    T z, T stored, unsigned pass) {
    int lane = traceLane(qx, qy);
    if (lane < 0 || !((covered >> lane) & 1u)) return;
    FragmentRecord r = baseRecord(t, qx, qy, lane, covered);
    const bool depthTest = st_.depth.testEnable && tv_.depth;
    r.depth = z[lane];
    r.storedDepth = stored[lane];
    r.depthTested = depthTest;
    r.earlyDepth = depthTest;
    r.depthPassed = (pass >> lane) & 1u;
    if (r.depthPassed && tv_.color) {  // (a depth-only draw has no pass 2: nothing is shaded)
      // The previous owner of the pixel will not be shaded after all.
      for (FragmentRecord& f : trace_->fragments) f.pendingWinner = false;
      r.pendingWinner = true;
    }
    (void)k;
    push(std::move(r));
  }
  FragmentRecord* traceResolvedShading(int lane, const T* values, const glm::vec<4, T>& color) {
    for (FragmentRecord& r : trace_->fragments) {
      if (!r.pendingWinner || r.drawIndex != trace_->drawIndex) continue;
      r.pendingWinner = false;
      r.shaded = true;
      r.written = tv_.color != nullptr;
      traceInputs(r, lane, values);
      r.color = laneColor(color, lane);
      return &r;
    }
    return nullptr;
  }
  FragmentRecord baseRecord(const TriangleSetup& t, int32_t qx, int32_t qy, int lane,
                            unsigned covered) const {
    FragmentRecord r;
    r.drawIndex = trace_->drawIndex;
    r.primitiveId = t.primitiveId;
    r.frontFacing = t.frontFacing;
    r.quadX = qx;
    r.quadY = qy;
    r.lane = lane;
    r.coverageMask = covered;
    r.colorTarget = tv_.color != nullptr;
    // The barycentrics as shade() computes them: screen-space l1, l2 at the lane's pixel centre,
    // then perspective-correct by 1/w.
    T l1, l2;
    barycentricsAndDepth(t, qx, qy, l1, l2);
    const T q = T(t.q0) + l1 * T(t.q1 - t.q0) + l2 * T(t.q2 - t.q0);
    const T rq = T(1.0f) / q;
    const float p1 = (l1 * T(t.q1) * rq)[lane], p2 = (l2 * T(t.q2) * rq)[lane];
    r.barycentric = glm::vec3(1.0f - p1 - p2, p1, p2);
    r.screenBarycentric = glm::vec3(1.0f - l1[lane] - l2[lane], l1[lane], l2[lane]);
    return r;
  }

  const ShadeState& st_;
  const FS& fs_;
  const TargetView& tv_;
  Trace* trace_;
  int32_t traceX_, traceY_;
};

/// Rasterizes triangle `t` inside `area` (a tile intersected with the draw's bounds; its origin is
/// a multiple of 8) and calls visit(qx, qy, mask, rows) for every quad with a covered pixel, row by
/// row, where rows = rowsOf(qy).
template <class T, class RowsOf, class Visit>
void rasterizeTriangle(const TriangleSetup& t, const PixelRect& area, const RowsOf& rowsOf,
                       Visit&& visit) {
  using I = qint_for<T>;
  PixelRect r;
  r.x0 = std::max(t.bbox.x0, area.x0);
  r.y0 = std::max(t.bbox.y0, area.y0);
  r.x1 = std::min(t.bbox.x1, area.x1);
  r.y1 = std::min(t.bbox.y1, area.y1);
  if (r.empty()) return;

  for (int32_t by = r.y0 & ~7; by <= r.y1; by += 8) {
    for (int32_t bx = r.x0 & ~7; bx <= r.x1; bx += 8) {
      // Classify the block against each edge (64-bit).
      int64_t origin[3];
      bool crosses[3];
      bool skip = false;
      for (int k = 0; k < 3; ++k) {
        const EdgeFunction& e = t.edge[k];
        int64_t o = e.at(bx, by);
        int64_t sa = int64_t(e.a) * 7, sb = int64_t(e.b) * 7;
        int64_t lo = o + std::min<int64_t>(0, sa) + std::min<int64_t>(0, sb);
        int64_t hi = o + std::max<int64_t>(0, sa) + std::max<int64_t>(0, sb);
        if (hi < 0) {
          skip = true;
          break;
        }
        origin[k] = o;
        crosses[k] = lo < 0;
      }
      if (skip) continue;

      const int32_t qx0 = std::max(bx, r.x0) & ~1, qx1 = std::min(bx + 7, r.x1);
      const int32_t qy0 = std::max(by, r.y0) & ~1, qy1 = std::min(by + 7, r.y1);
      const bool anyCross = crosses[0] || crosses[1] || crosses[2];
      // Edge values of the quad at (qx0, qy) in 32 bits; edges that do not cross the block hold 0.
      I ev[3], stepX[3], stepY[3];
      for (int k = 0; k < 3; ++k) {
        if (crosses[k]) {
          const EdgeFunction& e = t.edge[k];
          int32_t base = int32_t(origin[k] + int64_t(qx0 - bx) * e.a + int64_t(qy0 - by) * e.b);
          ev[k] = I(base, base + e.a, base + e.b, base + e.a + e.b);
          stepX[k] = I(2 * e.a);
          stepY[k] = I(2 * e.b);
        } else {
          ev[k] = I(0);
          stepX[k] = I(0);
          stepY[k] = I(0);
        }
      }
      for (int32_t qy = qy0; qy <= qy1; qy += 2) {
        const QuadRows rows = rowsOf(qy);
        I e0 = ev[0], e1 = ev[1], e2 = ev[2];
        for (int32_t qx = qx0; qx <= qx1; qx += 2) {
          unsigned mask = 15u;
          if (anyCross) {
            // A lane is covered when no edge value is negative.
            mask = ~((e0 | e1 | e2) < I(0)).bits() & 15u;
            e0 += stepX[0];
            e1 += stepX[1];
            e2 += stepX[2];
          }
          if (qx < area.x0 || qx + 1 > area.x1 || qy < area.y0 || qy + 1 > area.y1) {
            // The quad straddles the draw's bounds (scissor, viewport, target edge).
            if (qx < area.x0) mask &= ~0x5u;
            if (qx + 1 > area.x1) mask &= ~0xAu;
            if (qy < area.y0) mask &= ~0x3u;
            if (qy + 1 > area.y1) mask &= ~0xCu;
          }
          if (mask) visit(qx, qy, mask, rows);
        }
        for (int k = 0; k < 3; ++k) ev[k] += stepY[k];
      }
    }
  }
}

}  // namespace detail
}  // namespace tessera
