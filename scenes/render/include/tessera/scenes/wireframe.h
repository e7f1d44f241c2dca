// The wireframe overlay (--view wireframe): triangle edges drawn over a rendered frame, one pixel
// wide, for looking at what the tessellation stage generated.
//
// Each edge is clipped to the near plane (z >= 0 in Vulkan, z >= -w in GL, and w > 0), projected
// with the full-target viewport and walked one pixel per step along its longer axis (a DDA, the
// pixel holding the point is written). A pixel is written where the edge's window depth there
// (interpolated linearly in screen space) is at most the depth buffer's plus 2^-11: edges on the
// visible surface show, edges behind it do not. Serial and in index order: the same pixels on
// every run.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "tessera/raster/state.h"
#include "tessera/raster/target.h"

namespace tessera::scene {

/// A triangle list in clip space.
struct WireframeMesh {
  std::vector<glm::vec4> clip;
  std::vector<uint32_t> indices;
};

/// Draws every edge of `mesh` into `color` (RGBA8, UNORM or sRGB: `rgba` is written as bytes of
/// its 0..1 values) against `depth`, as the file comment says.
void drawWireframe(ColorTarget& color, const DepthTarget& depth, const WireframeMesh& mesh,
                   Convention convention, glm::vec4 rgba);

}  // namespace tessera::scene
