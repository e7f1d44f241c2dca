// Cameras: view and projection matrices in either convention, computed without libm.
//
// The projections map to the convention's clip space: GL's depth -1..1 with y up, Vulkan's depth
// 0..1 with y flipped (so that both conventions give the same upright picture for one camera).
// They use tessera::exact::tan, not std::tan, so a camera gives the same matrix on every CPU.
#pragma once

#include <glm/glm.hpp>
#include <optional>
#include <stdexcept>

#include "tessera/raster/projection.h"
#include "tessera/raster/state.h"

namespace tessera::scene {

struct Scene;

/// A setting the user chose that cannot be honoured (a camera the scene does not have, an unknown
/// technique or parameter): a bad argument, as opposed to a failure of the data.
class SettingsError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The projections for each convention (raster/projection.h).
using ::tessera::orthographic;
using ::tessera::perspective;
/// Right-handed look-at view matrix (glm::lookAt's).
glm::mat4 lookAt(glm::vec3 eye, glm::vec3 centre, glm::vec3 up);

/// How the user chose the camera (the CLI's --camera, --look-at, --fov, --near, --far).
struct CameraChoice {
  int index = -1;  ///< the Nth camera node in depth-first order; -1: the first, else automatic
  std::optional<glm::vec3> eye, centre, up;  ///< --look-at
  std::optional<float> fovDegrees, zNear, zFar;
  /// Both given: these matrices as they are (a cube face's, for a dynamic cube map), with zNear
  /// and zFar (default 0.1 and 100) for what the technique is told. A view matrix that mirrors
  /// (determinant < 0) swaps which faces are front faces.
  std::optional<glm::mat4> view, projection;
  /// With view and projection: the view that view-space technique parameters (lit's light) are
  /// relative to; unset, `view`'s own.
  std::optional<glm::mat4> parameterView;
};

struct ResolvedCamera {
  glm::mat4 view{1.0f}, projection{1.0f};
  glm::vec3 eye{0.0f};
  float zNear = 0.1f, zFar = 100.0f;
  bool orthographic = false;
  const char* source = "automatic";  ///< "glTF camera", "look-at", "automatic"
};

/// Chooses the camera for a scene and an output aspect ratio (the projection always uses that
/// aspect ratio, not the glTF camera's). Throws SettingsError when `choice.index` names a camera
/// the scene does not have.
ResolvedCamera resolveCamera(const Scene& scene, const CameraChoice& choice, float aspect,
                             Convention convention);

}  // namespace tessera::scene
