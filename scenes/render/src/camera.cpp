#include "tessera/scenes/camera.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "tessera/scenes/scene.h"
#include "tessera/shading/exactmath.h"

namespace tessera::scene {

glm::mat4 lookAt(glm::vec3 eye, glm::vec3 centre, glm::vec3 up) {
  // glm::lookAtRH, written out so that only basic operations and sqrt are involved.
  glm::vec3 f = glm::normalize(centre - eye);
  glm::vec3 s = glm::normalize(glm::cross(f, up));
  glm::vec3 u = glm::cross(s, f);
  glm::mat4 m(1.0f);
  m[0][0] = s.x;
  m[1][0] = s.y;
  m[2][0] = s.z;
  m[0][1] = u.x;
  m[1][1] = u.y;
  m[2][1] = u.z;
  m[0][2] = -f.x;
  m[1][2] = -f.y;
  m[2][2] = -f.z;
  m[3][0] = -glm::dot(s, eye);
  m[3][1] = -glm::dot(u, eye);
  m[3][2] = glm::dot(f, eye);
  return m;
}

ResolvedCamera resolveCamera(const Scene& scene, const CameraChoice& choice, float aspect,
                             Convention conv) {
  ResolvedCamera r;
  const glm::vec3 lo = scene.boundsMin, hi = scene.boundsMax;
  const glm::vec3 centre = (lo + hi) * 0.5f;
  const float radius = std::max(glm::length(hi - lo) * 0.5f, 1e-4f);
  const float defaultFov = 45.0f;
  float fovy = float(double(choice.fovDegrees.value_or(defaultFov)) * M_PI / 180.0);

  if (choice.view && choice.projection) {
    r.view = *choice.view;
    r.projection = *choice.projection;
    // The view is a rotation (or a reflection) and a translation: the eye is -R^T t.
    r.eye = -(glm::transpose(glm::mat3(r.view)) * glm::vec3(r.view[3]));
    r.zNear = choice.zNear.value_or(0.1f);
    r.zFar = choice.zFar.value_or(100.0f);
    r.source = "explicit";
    return r;
  }
  if (choice.index >= 0 && size_t(choice.index) >= scene.cameraInstances.size()) {
    throw SettingsError("--camera " + std::to_string(choice.index) + ": the scene has " +
                        std::to_string(scene.cameraInstances.size()) + " camera(s)");
  }
  const bool useGltf = !choice.eye && !scene.cameraInstances.empty();
  if (useGltf) {
    const CameraInstance& ci = scene.cameraInstances[size_t(std::max(choice.index, 0))];
    const Camera& cam = scene.cameras[size_t(ci.camera)];
    // The camera looks down its node's -z; the view matrix is the inverse of its (rigid) world
    // transform. Scale in the node is removed by normalising the axes.
    glm::vec3 y = glm::normalize(glm::vec3(ci.world[1]));
    glm::vec3 z = glm::normalize(glm::vec3(ci.world[2]));
    r.eye = glm::vec3(ci.world[3]);
    r.view = lookAt(r.eye, r.eye - z, y);
    r.zNear = choice.zNear.value_or(cam.znear);
    if (cam.type == Camera::Type::perspective) {
      if (!choice.fovDegrees) fovy = cam.yfov;
      r.zFar = choice.zFar.value_or(cam.zfar);
      r.projection = perspective(fovy, aspect, r.zNear, r.zFar, conv);
    } else {
      r.orthographic = true;
      r.zFar = choice.zFar.value_or(cam.zfar > 0 ? cam.zfar : 100.0f);
      r.projection = orthographic(cam.ymag * aspect, cam.ymag, r.zNear, r.zFar, conv);
    }
    r.source = "glTF camera";
    return r;
  }
  if (choice.eye) {
    r.eye = *choice.eye;
    r.view =
        lookAt(*choice.eye, choice.centre.value_or(centre), choice.up.value_or(glm::vec3(0, 1, 0)));
    float dist = glm::length(centre - r.eye);
    r.zNear = choice.zNear.value_or(std::max(dist - radius * 1.5f, radius * 1e-3f));
    r.zFar = choice.zFar.value_or(dist + radius * 1.5f);
    r.source = "look-at";
  } else {
    // Frame the bounding sphere: far enough that it fits the narrower field of view.
    // sin of the horizontal half-angle from its tangent, tan(fovy / 2) * aspect.
    double sy = exact::sin(double(fovy) * 0.5);
    double tx = exact::tan(double(fovy) * 0.5) * double(aspect);
    double sx = tx / std::sqrt(1.0 + tx * tx);
    float dist = float(double(radius) / std::min(sx, sy)) * 1.05f;
    r.eye = centre + glm::vec3(0.0f, 0.0f, dist);
    r.view = lookAt(r.eye, centre, glm::vec3(0, 1, 0));
    r.zNear = choice.zNear.value_or(std::max(dist - radius * 1.5f, dist * 1e-3f));
    r.zFar = choice.zFar.value_or(dist + radius * 1.5f);
  }
  r.projection = perspective(fovy, aspect, r.zNear, r.zFar, conv);
  return r;
}

}  // namespace tessera::scene
