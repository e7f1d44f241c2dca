// Rendering a scene straight into a sphere map or a paraboloid map: a vertex stage whose projection
// is the mapping itself (envmap.h), as the dual-paraboloid shadow and environment maps of real-time
// renderers do it in one pass per hemisphere instead of six cube faces.
//
//   gl_Position = (x_ndc, y_ndc, |p - centre| / far, 1),   (x_ndc, y_ndc) = the mapping's image
//   coordinates of the direction p - centre, scaled to [-1, 1] (Vulkan's y: -1 is the top row)
//
// The pipeline still draws straight edges and interpolates linearly between the projected
// vertices, while the mapping bends every straight line of the scene: a large triangle is drawn
// in the wrong place (its edges should be curves) and shaded with varyings spread along the wrong
// lines. The error shrinks with the triangles' angular size, quadratically for a smooth mapping,
// so the fix is to subdivide large triangles before they are projected (the tessellation stage,
// or finer meshes). docs/environment-maps.md shows the error and its fix.
//
// Where the mapping is discontinuous the projection cannot work at all: a triangle that spans a
// paraboloid's equator has vertices on both sides of the hemisphere, and one around a sphere map's
// -Z is stretched across the whole image. The paraboloid's fragment test (visibleIn) discards what
// lies in the other hemisphere, drawing every triangle into both halves; the sphere map has no
// such test, and scenes drawn into one must leave the directions around -Z out.
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/techniques/envmap.h"

namespace tessera::techniques::env {

/// Which image a projection draws: a sphere map, or one hemisphere of a paraboloid pair (the
/// left square, z >= 0, or the right one, z < 0), each into its own square target.
struct MapProjection {
  Mapping mapping = Mapping::paraboloid;  ///< sphere or paraboloid
  bool back = false;                      ///< paraboloid: the z < 0 hemisphere
  glm::vec3 centre{0.0f};                 ///< where the map is seen from
  float far = 100.0f;                     ///< the depth range: distances 0..far
};

/// The clip-space position of world point p (the formula above). Undefined (not finite) for p at
/// the centre and, for a paraboloid half, exactly at its opposite pole.
inline glm::vec4 projectToMap(const MapProjection& m, glm::vec3 p) {
  const glm::vec3 r = p - m.centre;
  const float dist = glm::length(r);
  const glm::vec3 d = r / dist;
  float x, y;
  if (m.mapping == Mapping::sphere) {
    const float k = 2.0f * glm::sqrt(d.x * d.x + d.y * d.y + (d.z + 1.0f) * (d.z + 1.0f));
    x = 2.0f * d.x / k, y = -2.0f * d.y / k;
  } else {
    // The square's own (a, b): the hemisphere's formula, continued beyond its rim.
    const float k = m.back ? 1.0f - d.z : 1.0f + d.z;
    x = (m.back ? -d.x : d.x) / k, y = -d.y / k;
  }
  return glm::vec4(x, y, dist / m.far, 1.0f);
}

/// Whether a fragment whose direction from the centre is `dir` belongs in the image: a paraboloid
/// half keeps its own hemisphere (a triangle spanning the equator is drawn into both halves, each
/// keeping its side); a sphere map keeps everything.
template <class T>
inline auto visibleIn(const MapProjection& m, const glm::vec<3, T>& dir) {
  if (m.mapping == Mapping::sphere) return dir.z == dir.z;  // all true (dir is finite)
  return m.back ? dir.z < T(0.0f) : dir.z >= T(0.0f);
}

}  // namespace tessera::techniques::env
