// Primitive assembly, part 2, and triangle setup: perspective divide, viewport transform, culling,
// fixed-point snapping, edge functions with the top-left rule, and the interpolation planes.
//
// Snapping. Window coordinates are rounded to s sub-pixel bits (RasterizationState::subPixelBits,
// default 8) with round-half-to-even, as llvmpipe does. Everything about coverage is then exact
// integer arithmetic: no pixel centre along a shared edge is ever claimed by two triangles or by
// none.
//
// Edge functions. For the edge from a to b (fixed point) and a point P,
//     E(P) = (P.y - a.y) * (b.x - a.x) - (P.x - a.x) * (b.y - a.y),
// positive inside a triangle whose vertices run clockwise on a y-down screen (the setup reorders
// the other winding). A pixel centre with E = 0 belongs to the triangle only for a top or left
// edge: dy < 0, or dy == 0 and dx > 0 (the rule is applied in the convention's own window
// coordinates, which for GL makes it own the picture's left and bottom edges).
//
// Pixel centres are at (i + 1/2, j + 1/2), so in fixed point P = (i 2^s + h, j 2^s + h) with
// h = 2^(s-1), and E at pixel (i, j) is 2^s (j dx - i dy) + K for a constant K. Since only the sign
// matters, the rasterizer steps e(i, j) = floor(K / 2^s) + j dx - i dy, with the fill rule folded
// into K (K - 1 for edges that do not own their centres): e >= 0 exactly when the pixel is
// covered, and the per-pixel steps are the plain deltas dx, dy (at most 25 bits), so an 8x8 block
// that an edge crosses is stepped in 32-bit lanes.
#pragma once

#include <cstdint>

#include "tessera/raster/state.h"

namespace tessera {

/// A vertex after the perspective divide and viewport transform.
struct WindowVertex {
  float x, y;  // window coordinates of the convention, pixels
  float z;     // window depth
  float invW;  // 1 / w_clip
};

/// The viewport transform: NDC = clip.xyz / clip.w, then window = NDC * scale + offset (depth range
/// per convention: Vulkan maps 0..1, GL maps -1..1 onto [minDepth, maxDepth]).
WindowVertex toWindow(float x, float y, float z, float w, Convention convention,
                      const Viewport& viewport);

/// The pixel rectangle that rasterization may touch (scissor & viewport & target), inclusive.
struct PixelRect {
  int32_t x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x1 < x0 || y1 < y0; }
};

struct SetupParams {
  Convention convention = Convention::vulkan;
  CullMode cullMode = CullMode::none;
  FrontFace frontFace = FrontFace::counterClockwise;
  int subPixelBits = 8;
  PixelRect bounds;
};

/// One edge, stepped per pixel: e(i, j) = c + i * a + j * b; covered where e >= 0 for all three.
struct EdgeFunction {
  int64_t c;  // at pixel (0, 0), fill-rule bias included
  int32_t a;  // step per pixel in +x  (= -dy)
  int32_t b;  // step per pixel in +y  (= +dx)
  int64_t at(int32_t i, int32_t j) const { return c + int64_t(i) * a + int64_t(j) * b; }
};

/// Everything the rasterizer and the interpolators need of one (possibly clipped) triangle.
struct TriangleSetup {
  EdgeFunction edge[3];
  PixelRect bbox;  // covered pixels lie inside; already intersected with SetupParams::bounds
  // Screen-space barycentrics of vertices 1 and 2 at pixel centre (x + 1/2, y + 1/2):
  //   l1 = l1r + l1x * (x - refX) + l1y * (y - refY), l2 likewise.
  // The reference pixel is the bounding box's first pixel, not a vertex: clipped triangles reach
  // far outside the viewport, and measuring from a vertex 30000 pixels away would cost the
  // barycentrics float precision.
  int32_t refX, refY;
  float l1r, l2r;
  float l1x, l1y, l2x, l2y;
  float z0, dz1, dz2;  // window depth: z = z0 + l1 dz1 + l2 dz2 (screen-linear)
  float q0, q1, q2;    // 1 / w at the vertices (perspective correction)
  uint32_t primitiveId;
  uint32_t varyings;  // offset of [v0 | v1 - v0 | v2 - v0] in the chunk's varying storage
  bool frontFacing;
};

/// Sets up the triangle (v0, v1, v2) in that vertex order. Returns false when it covers no pixel
/// centre for certain: zero area after snapping, culled by facing, or outside `bounds`.
/// The caller has made sure all coordinates lie inside the guard band (clip.h); a vertex beyond
/// the fixed-point range (2^(23 - s) pixels) or NaN also gives false, never an undefined
/// conversion.
bool setupTriangle(const SetupParams& params, const WindowVertex v[3], TriangleSetup& out);

/// Is the pixel (i, j) covered by the setup's edge functions? (The reference definition that the
/// rasterizer's block stepping must agree with; used by tests.)
inline bool covers(const TriangleSetup& t, int32_t i, int32_t j) {
  return t.edge[0].at(i, j) >= 0 && t.edge[1].at(i, j) >= 0 && t.edge[2].at(i, j) >= 0;
}

}  // namespace tessera
