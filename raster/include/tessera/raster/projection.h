// Projection matrices for each clip-space convention (state.h, Convention).
//
// The two conventions differ in clip space: GL's has y up and depth -1..1, Vulkan's has y down
// and depth 0..1. glm::perspective and glm::ortho build GL's. Drawn under the Vulkan convention
// (tessera's default), a GL projection shows its picture upside down, as Vulkan itself would,
// and clips away the near half of its depth range. These build the right matrix for the
// convention the draw uses, so one camera gives the same upright picture in both:
//
//     call.state.convention = Convention::vulkan;
//     glm::mat4 mvp = tessera::perspective(fovy, aspect, zNear, zFar, call.state.convention) *
//                     glm::lookAt(eye, centre, up);
//
// Both are glm's right-handed layouts (the camera looks down -z); they use exact::tan, not
// std::tan, so a camera gives the same matrix on every CPU.
#pragma once

#include <glm/mat4x4.hpp>

#include "tessera/raster/state.h"

namespace tessera {

/// Right-handed perspective projection into the convention's clip space, vertical field of view
/// `fovyRadians`; zFar = 0 means an infinite far plane. With Convention::gl this is the matrix
/// glm::perspective builds (to rounding: the tangent is exact::tan's).
glm::mat4 perspective(float fovyRadians, float aspect, float zNear, float zFar, Convention c);

/// Right-handed orthographic projection of the view volume with half-extents xmag, ymag. With
/// Convention::gl this is glm::ortho(-xmag, xmag, -ymag, ymag, zNear, zFar).
glm::mat4 orthographic(float xmag, float ymag, float zNear, float zFar, Convention c);

}  // namespace tessera
