#include "tessera/raster/render_to_texture.h"

#include <stdexcept>
#include <string>

#include "tessera/raster/projection.h"

namespace tessera {

namespace {

void checkInPlace(Format f, const char* what) {
  if (!isRenderableInPlace(f)) {
    throw std::invalid_argument(std::string(what) + ": cannot render into a " + formatName(f) +
                                " texture, whose texture storage differs from a colour target's "
                                "(rgba8Unorm, rgba8Srgb and rgba32Float can)");
  }
}

}  // namespace

ColorTarget renderTarget(Texture2D& texture, int level) {
  checkInPlace(texture.format(), "renderTarget");
  void* pixels = texture.levelData(level);  // throws for a level outside the chain
  return ColorTarget::view(pixels, texture.width(level), texture.height(level), texture.format());
}

ColorTarget renderTarget(TextureCube& cube, CubeFace face, int level) {
  checkInPlace(cube.format(), "renderTarget (cube map)");
  void* pixels = cube.levelData(face, level);  // throws for a bad face or level
  return ColorTarget::view(pixels, cube.size(level), cube.size(level), cube.format());
}

glm::mat4 cubeFaceView(CubeFace face, glm::vec3 centre) {
  // Rows of the rotation part: view x = sc, view y = -tc, view z = -|rc| for a direction r whose
  // major axis is the face's (texture_cube.h's table). The projection puts view x at s_face and
  // view -y at t_face (row 0 at the top, in both conventions), dividing by -z = |rc|.
  static const float kRows[6][3][3] = {
      {{0, 0, -1}, {0, 1, 0}, {-1, 0, 0}},  // +X: sc = -rz, tc = -ry, |rc| = rx
      {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}},    // -X: sc = +rz, tc = -ry, |rc| = -rx
      {{1, 0, 0}, {0, 0, -1}, {0, -1, 0}},  // +Y: sc = +rx, tc = +rz, |rc| = ry
      {{1, 0, 0}, {0, 0, 1}, {0, 1, 0}},    // -Y: sc = +rx, tc = -rz, |rc| = -ry
      {{1, 0, 0}, {0, 1, 0}, {0, 0, -1}},   // +Z: sc = +rx, tc = -ry, |rc| = rz
      {{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}},   // -Z: sc = -rx, tc = -ry, |rc| = -rz
  };
  const int f = int(face);
  if (f < 0 || f >= 6)
    throw std::invalid_argument("cubeFaceView: face " + std::to_string(f) + " is not one of 0..5");
  glm::mat4 v(1.0f);  // glm is column-major: v[column][row]
  for (int r = 0; r < 3; ++r) {
    float t = 0.0f;
    for (int c = 0; c < 3; ++c) {
      v[c][r] = kRows[f][r][c];
      t -= kRows[f][r][c] * centre[c];
    }
    v[3][r] = t;
  }
  return v;
}

glm::mat4 cubeFaceProjection(float zNear, float zFar, Convention c) {
  glm::mat4 p = perspective(1.5707963267948966f, 1.0f, zNear, zFar, c);
  // The tangent of the half angle is 1; pi / 2 in float is not exactly pi / 2, so the matrix
  // from the angle is a rounding away from it.
  p[0][0] = 1.0f;
  p[1][1] = c == Convention::vulkan ? -1.0f : 1.0f;
  return p;
}

}  // namespace tessera
