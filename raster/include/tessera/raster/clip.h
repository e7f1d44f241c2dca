// Primitive assembly, part 1: homogeneous clipping.
//
// A triangle is clipped in clip space (before the perspective divide) against:
//   - the near and far planes, always (Vulkan: 0 <= z <= w; GL: -w <= z <= w);
//   - w >= kMinW, so that no vertex reaches the divide with w <= 0 (the near plane implies this for
//     ordinary projections, but not for every clip-space input);
//   - the four guard-band planes, only when a vertex lies beyond them. The guard band is the range
//     of window coordinates the fixed-point rasterizer can represent (GuardBand); inside it,
//     triangles that leave the viewport are not clipped at all, the rasterizer's bounding box and
//     scissor cut them at pixel precision instead, exactly as a GPU's guard band does.
// Triangles crossing w = 0 (a vertex behind the eye) are handled by the near/w planes: the part in
// front of the eye is kept and no pixel is lost or added.
//
// Each new vertex is interpolated from the edge's endpoint nearer to it (the parameter stays
// small and precise even when w spans 1e34 along the edge), chosen by which endpoint is inside,
// whatever the edge's direction in the triangle, so that two triangles sharing a clipped edge get
// bit-identical new vertices and the mesh stays watertight after clipping. Where float overflows
// (|w| from about 1e34, a plane distance becomes infinite) the edge is computed in double; any
// finite input gives finite, correctly placed vertices.
#pragma once

#include <cstdint>

#include <glm/vec4.hpp>

#include "tessera/raster/state.h"

namespace tessera {

/// Smallest w a vertex may have after clipping.
inline constexpr float kMinW = 1.0e-5f;

/// The window-space rectangle the fixed-point rasterizer represents: |x|, |y| <= limit pixels.
/// With s sub-pixel bits, snapped coordinates are s-bit fixed point in an int32 with 8 bits of
/// headroom, so that edge-function deltas fit 25 bits: limit = 0.96875 * 2^(23 - s) pixels
/// (31744 pixels for s = 8).
struct GuardBand {
  float limit;
  static GuardBand forSubPixelBits(int s) { return {0.96875f * float(1 << (23 - s))}; }
};

/// A clip plane: a vertex p is inside when dot(n, p) + d >= 0.
struct ClipPlane {
  glm::vec4 n;
  float d;
  float distance(const glm::vec4& p) const {
    // Written out, in a fixed order, so the result does not depend on how GLM sums.
    return ((n.x * p.x + n.y * p.y) + (n.z * p.z + n.w * p.w)) + d;
  }
  /// The same sum in double: finite for any finite p (products of floats stay below 2^256).
  double distanceWide(const glm::vec4& p) const {
    return ((double(n.x) * p.x + double(n.y) * p.y) + (double(n.z) * p.z + double(n.w) * p.w)) +
           double(d);
  }
};

/// The planes a draw clips against, in a fixed order: near, far, w, then -x, +x, -y, +y guard band.
struct ClipPlanes {
  static constexpr int kCount = 7;
  static constexpr uint32_t kAlwaysMask = 0x7;  // near, far, w: clipped whenever crossed
  ClipPlane plane[kCount];
  /// Bit i set when p is outside plane i. NaN coordinates give all bits set.
  uint32_t outcode(const glm::vec4& p) const;
};

/// The planes for a viewport (viewport in window coordinates of the convention).
ClipPlanes makeClipPlanes(Convention convention, const Viewport& viewport, GuardBand guardBand);

/// A vertex during clipping: clip position and its varyings (stride floats).
struct ClipVertex {
  glm::vec4 position;
  const float* varyings;
};

/// Maximum number of vertices of a clipped triangle (3 plus one per plane).
inline constexpr int kMaxClippedVertices = 3 + ClipPlanes::kCount;

/// Most new vertices one clip can create (two per plane).
inline constexpr int kClipScratchVertices = 2 * ClipPlanes::kCount;

/// Clips triangle `in` against the planes in `planeMask`. Writes the resulting convex polygon to
/// `out` (at most kMaxClippedVertices), the varyings of new vertices to `scratch` (room for
/// kClipScratchVertices * stride floats); returns the vertex count (0 when nothing is left).
int clipTriangle(const ClipVertex in[3], const ClipPlanes& planes, uint32_t planeMask,
                 uint32_t stride, ClipVertex* out, float* scratch);

}  // namespace tessera
