// The fixed-function tessellator of a GPU, for the triangle domain: what the tessellation
// primitive generator of OpenGL / Vulkan produces from a patch's tessellation levels, reproduced
// point for point and triangle for triangle as Mesa llvmpipe (and Direct3D 11 class hardware)
// produce it. docs/tessellation.md, section "The GPU tessellator", has the full story and a
// picture.
//
// Inputs are the patch's three outer levels, its inner level and the spacing (the TES layout
// qualifiers equal_spacing, fractional_odd_spacing, fractional_even_spacing). Outer level i
// belongs to the edge where coordinate i is zero, exactly as gl_TessLevelOuter does for triangles:
// outer[0] is the edge u = 0 (from v = 1 to w = 1), outer[1] the edge v = 0, outer[2] the edge
// w = 0. Outputs are the domain points (gl_TessCoord, u + v + w = 1) and a triangle list over them.
//
// What the specifications fix (GL 4.6 and Vulkan, "Tessellation Primitive Generation"):
//   - A patch with any outer level <= 0 or NaN is discarded: no point, no triangle.
//   - Levels are clamped, then rounded, by the spacing, with maxLevel = 64 (GL_MAX_TESS_GEN_LEVEL
//     on llvmpipe): equal: clamp to [1, 64], round up to an integer n, n equal segments.
//     fractional_even: clamp to [2, 64], n = the next even integer; fractional_odd: clamp to
//     [1, 63], n = the next odd integer. A fractional level f < n gives n - 2 equal segments and
//     two equal shorter ones placed symmetrically, whose length grows continuously with f.
//     A NaN inner level counts as the lower bound of the clamp.
//   - If the inner level rounds to 1 while an outer level is above 1, the inner level is taken as
//     1 + epsilon: two segments (equal, fractional_even) or three (fractional_odd). If every level
//     is 1 (equal or fractional_odd), the patch is one triangle, its three corners.
//   - The inner levels make concentric rings: a triangle of n inner segments has rings with n - 2,
//     n - 4, ... segments per side, down to a single point (n even) or a triangle (n odd); the
//     outer ring's sides are subdivided by the outer levels instead, and the region between the
//     outer edge and the first inner ring is filled by an implementation-dependent triangulation.
//
// What the specifications leave to the implementation and this function takes from the Direct3D
// 11 reference tessellator that llvmpipe runs (Mesa src/gallium/auxiliary/tessellator/):
//   - Positions are computed in unsigned 16.16 fixed point (so 1.0 = 65536), with a rounded
//     reciprocal per segment count; the exact fixed-point values become floats exactly, and
//     w = (1 - u) - v is computed in float, as llvmpipe computes it.
//     Levels are converted to 16.16 (nearest, ties to even) after clamping, so a level less
//     than 2^-17 above an integer counts as that integer (fractional_even 2.0000002: 2 segments).
//   - Fractional levels are placed by "split points": half of an edge (the other half mirrors it)
//     is built from the floor and ceiling of half the level, and the one point that differs
//     between them slides with the fraction; which point that is follows a ruler-function order.
//   - Equal spacing keeps a parity per level (even or odd integer), which decides whether an edge
//     has a middle point and how the first ring is stitched to it.
//   - The point order (outer ring first, starting at v = 1 and walking u = 0, v = 0, w = 0; then
//     each inner ring the same way, spiralling in; then the centre point for even inner
//     subdivision) and the triangle order (ring by ring from the outside in, per ring the edges
//     u = 0, v = 0, w = 0, then the centre triangle for odd inner subdivision).
//
// Winding: with TessVertexOrder::ccw (GL's default `ccw`) every triangle is counter-clockwise in
// the (u, v) plane drawn with u to the right and v up, i.e. its signed area
// ((b - a) x (c - a)) / 2 over (u, v) is positive; `cw` reverses each triangle's last two
// vertices. The triangles cover the domain exactly once (watertight, no overlap). Zero-area
// triangles occur in one case: fractional_odd with an inner level <= 1 and an outer level above 1,
// where the inner level 1 + 2^-16 puts the first ring within 16.16 rounding of the outer edges
// (llvmpipe emits the same ones).
//
// Determinism: integer arithmetic, plus IEEE float subtraction for w; no libm. Any float input,
// NaN and infinities included, gives a defined result.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/vec3.hpp>

namespace tessera {

/// GL_MAX_TESS_GEN_LEVEL as llvmpipe reports it: the upper clamp of every level.
inline constexpr int kMaxTessGenLevel = 64;

/// The tessellation evaluation shader's spacing qualifier.
enum class TessSpacing { equal, fractionalOdd, fractionalEven };

/// The tessellation evaluation shader's vertex order qualifier (GL default: ccw).
enum class TessVertexOrder { ccw, cw };

/// The generated primitives of one triangle patch.
struct TessTriangles {
  /// The domain points, in the order the tessellator generates them: gl_TessCoord (u, v, w).
  std::vector<glm::vec3> coords;
  /// Three indices into coords per triangle, triangles in emission order.
  std::vector<uint32_t> indices;
  size_t triangleCount() const { return indices.size() / 3; }
};

/// A patch's levels after the spec's clamping and rounding: the number of segments on each outer
/// edge and on each side of the outermost inner ring's triangle (inner), or discarded.
struct TriangleTessLevels {
  bool discarded = false;
  int outer[3] = {0, 0, 0};  ///< segments on the edges u = 0, v = 0, w = 0
  int inner = 0;             ///< inner subdivision: rings of inner - 2, inner - 4, ... segments
};

/// The effective segment counts for outer levels (gl_TessLevelOuter[0..2]), inner level
/// (gl_TessLevelInner[0]) and spacing; `discarded` when an outer level is <= 0 or NaN. When all
/// levels come out at 1 (equal or fractional_odd spacing), every count is 1 and the patch is one
/// triangle.
TriangleTessLevels triangleTessLevels(const std::array<float, 3>& outer, float inner,
                                      TessSpacing spacing);

/// Tessellates one triangle patch as llvmpipe does: the domain points and triangles, in llvmpipe's
/// order. Empty when the patch is discarded. Between 1 and 6 * 64 * 64 triangles otherwise.
TessTriangles tessellateTriangle(const std::array<float, 3>& outer, float inner,
                                 TessSpacing spacing, TessVertexOrder order = TessVertexOrder::ccw);

}  // namespace tessera
