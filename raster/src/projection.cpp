#include "tessera/raster/projection.h"

#include "tessera/shading/exactmath.h"

namespace tessera {

glm::mat4 perspective(float fovy, float aspect, float n, float f, Convention c) {
  const float t = float(1.0 / exact::tan(double(fovy) * 0.5));
  glm::mat4 p(0.0f);
  p[0][0] = t / aspect;
  p[1][1] = c == Convention::vulkan ? -t : t;
  p[2][3] = -1.0f;
  if (f == 0.0f) {  // infinite far plane: the limit of the finite matrix
    p[2][2] = -1.0f;
    p[3][2] = c == Convention::vulkan ? -n : -2.0f * n;
  } else if (c == Convention::vulkan) {
    p[2][2] = f / (n - f);
    p[3][2] = -(f * n) / (f - n);
  } else {
    p[2][2] = -(f + n) / (f - n);
    p[3][2] = -(2.0f * f * n) / (f - n);
  }
  return p;
}

glm::mat4 orthographic(float xmag, float ymag, float n, float f, Convention c) {
  glm::mat4 p(1.0f);
  p[0][0] = 1.0f / xmag;
  p[1][1] = c == Convention::vulkan ? -1.0f / ymag : 1.0f / ymag;
  if (c == Convention::vulkan) {
    p[2][2] = -1.0f / (f - n);
    p[3][2] = -n / (f - n);
  } else {
    p[2][2] = -2.0f / (f - n);
    p[3][2] = -(f + n) / (f - n);
  }
  return p;
}

}  // namespace tessera
