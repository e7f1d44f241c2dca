// GPU parity: one frame of a scene rendered by tessera and by OpenGL (Mesa llvmpipe through EGL,
// or another EGL device), with the same geometry, camera, textures and mip chains (scene_gl.h),
// both in GL's convention, compared pixel by pixel with the image-compare kit
// (imagecompare/compare.h). `tessera compare` is this with a report; a program of the user's can
// call it for a technique of its own (registerTechnique, with its GLSL: docs/debugging.md).
#pragma once

#include <stdexcept>
#include <string>

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/image.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"

namespace tessera::glref {

struct SceneComparison {
  CompareResult result;   ///< tessera's image as `actual`, GL's as `expected`
  Image tessera, gl;      ///< what was compared (8-bit codes / 255, or linear float)
  ColorTarget target;     ///< tessera's frame as rendered
  std::string reference;  ///< "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) ..."
};

/// A view or technique that the GL reference cannot draw, or no such EGL device: exit 2.
struct NotComparable : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// Renders `settings` (convention gl) with both and compares. `glDevice` -1 is the surfaceless
/// display (llvmpipe), else an EGL device's index. Throws NotComparable (above) and
/// std::runtime_error when no OpenGL context can be made.
SceneComparison compareScene(const scene::Scene& scene, const scene::RenderSettings& settings,
                           int glDevice, const Threshold& threshold, size_t worst);

}  // namespace tessera::glref
