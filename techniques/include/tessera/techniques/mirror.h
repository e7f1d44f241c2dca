// mirror: a perfect mirror, the environment reflected about the surface normal (Blinn and Newell
// 1976, "Texture and reflection in computer generated images"). GLSL twin: mirror.frag beside
// this file (vertex shader: lit.vert).
//
//   I     = normalize(p_world - eye)        (orthographic cameras: the camera's direction)
//   R     = reflect(I, normalize(n_world))  = I - 2 dot(n, I) n
//   color = texture(env, R)
// No back-face flip: the normal is the mesh's, as interpolated. texture() takes its level of detail
// from R's quad derivatives (implicit LOD, trilinear, seamless on the cube), so a curved mirror
// filters the reflection as it shrinks it; the cube's mips are the box-filtered chain the
// environment carries. `env` is the environment in any of envmap.h's mappings (map=).
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/lit.h"

namespace tessera::techniques {

/// Where the viewer is, for the techniques that look the environment up along a view ray.
struct Viewer {
  glm::vec3 eye{0.0f};  // world space, perspective cameras
  bool orthographic = false;
  glm::vec3 towardsViewer{0.0f, 0.0f, 1.0f};  // world space, orthographic cameras
};

/// The incident direction I: from the eye to the shaded point, unit.
template <class T>
glm::vec<3, T> incident(const Viewer& v, const glm::vec<3, T>& position) {
  TESSERA_GLSL_TYPES(T);
  return v.orthographic ? -vec3(v.towardsViewer) : normalize(position - vec3(v.eye));
}

namespace mirror {

struct Uniforms {
  env::samplerEnv env;
  Viewer viewer;
};

struct FS {
  const Uniforms* u;
  template <class T>
  void operator()(const lit::EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec3 I = incident<T>(u->viewer, in.position);
    const vec3 R = reflect(I, normalize(in.normal));
    frag.color = vec4(vec3(env::textureEnv(u->env, R)), 1.0f);
  }
};

}  // namespace mirror
}  // namespace tessera::techniques
