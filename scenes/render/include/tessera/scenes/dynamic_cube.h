// Dynamic cube maps: the scene rendered from a point into the six faces of a cube, through
// tessera's own pipeline (render to texture, raster/render_to_texture.h), for techniques that
// reflect the scene itself instead of a captured environment.
//
// Each face is one frame of a SceneRenderer whose camera is the face's: cubeFaceView (a mirroring
// view, so front faces swap winding) and cubeFaceProjection, 90 degrees square, the face's own
// texels as its pixels. The six faces are independent frames, rendered in parallel (each frame's
// own draws are parallel too); each writes only its face, so the cube is the same bytes with any
// thread count. Looking through the cube from its centre reproduces the direct render of the
// scene from there (tests/scenes/test_dynamic_cube.cpp).
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "tessera/scenes/render.h"
#include "tessera/shading/texture_cube.h"

namespace tessera::scene {

struct CubeCapture {
  glm::vec3 centre{0.0f};
  int32_t size = 256;  ///< texels per face
  float zNear = 0.01f, zFar = 100.0f;
  /// The view that view-space parameters (lit's light) are relative to: the main camera's, for
  /// a cube seen in its frame. The default, identity, reads them as world-space directions. (Each
  /// face's own view would give every face a different light.)
  glm::mat4 viewer{1.0f};
};

/// Renders `scene` with `settings` (technique, view, environment, ...; its size and camera are
/// replaced by the capture's) into a cube of the frame's colour format (targetFormat(): RGBA32F
/// for shaded frames) with a box-filtered mip chain. Throws what SceneRenderer throws, and
/// SettingsError for a size outside 1..4096 or a near/far pair that is not 0 < zNear < zFar.
TextureCube renderCubeMap(const Scene& scene, const RenderSettings& settings,
                          const CubeCapture& capture);

}  // namespace tessera::scene
