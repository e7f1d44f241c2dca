#include "tessera/scenes/dynamic_cube.h"

#include <array>
#include <memory>
#include <string>

#include "tessera/raster/render_to_texture.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/camera.h"

namespace tessera::scene {

TextureCube renderCubeMap(const Scene& scene, const RenderSettings& settings,
                          const CubeCapture& capture) {
  if (capture.size < 1 || capture.size > 4096)
    throw SettingsError("dynamic cube map: a face size of " + std::to_string(capture.size) +
                        " is outside 1..4096");
  if (!(capture.zNear > 0.0f && capture.zNear < capture.zFar))
    throw SettingsError("dynamic cube map: near and far must satisfy 0 < near < far");
  // One renderer per face: the same settings but the face's camera and size.
  std::array<std::unique_ptr<SceneRenderer>, 6> faces;
  for (int f = 0; f < 6; ++f) {
    RenderSettings rs = settings;
    rs.width = rs.height = capture.size;
    rs.camera = CameraChoice{};
    rs.camera.view = cubeFaceView(CubeFace(f), capture.centre);
    rs.camera.projection = cubeFaceProjection(capture.zNear, capture.zFar, settings.convention);
    rs.camera.zNear = capture.zNear;
    rs.camera.zFar = capture.zFar;
    rs.camera.parameterView = capture.viewer;
    faces[size_t(f)] = std::make_unique<SceneRenderer>(scene, rs);
  }
  TextureCube cube = TextureCube::create(faces[0]->targetFormat(), capture.size, true);
  parallelFor(6, [&](size_t f) {
    ColorTarget color = renderTarget(cube, CubeFace(f));
    DepthTarget depth(capture.size, capture.size);
    faces[f]->render(color, depth);
  });
  cube.generateMipmaps();
  return cube;
}

}  // namespace tessera::scene
