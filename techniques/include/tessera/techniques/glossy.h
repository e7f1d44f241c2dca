// glossy: a Phong-lobe reflection from a pre-filtered environment (Heidrich and Seidel 1999,
// "Realistic, hardware-accelerated shading and lighting"; the CubeMapGen / cmft mip convention).
// GLSL twin: glossy.frag beside this file (vertex shader: lit.vert).
//
//   I     = normalize(p_world - eye)        (orthographic cameras: the camera's direction)
//   R     = reflect(I, normalize(n_world))  (as mirror: no back-face flip)
//   color = textureLod(phong, R, level),  level = env::phongLevel(exponent, levels)
// where level l of `phong` (env::filterPhong: 256 texels per face, 8 levels, glossScale 10,
// glossBias 1) is the environment convolved with the normalized lobe (n + 1) / 2pi max(0, R.w)^n,
// n(l) = 2^(10 (1 - l / 7) + 1): 2048 at level 0 down to 2 at level 7. A fractional level blends
// the two lobes around the exponent asked for (trilinear). The pre-filter is made once per
// environment (DerivedMaps). `phong` is the pre-filtered map in any of envmap.h's mappings (map=:
// each level converted on its own, so every level keeps its lobe).
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/lit.h"
#include "tessera/techniques/mirror.h"

namespace tessera::techniques::glossy {

struct Uniforms {
  env::samplerEnv phong;
  float level = 0.0f;  // env::phongLevel(exponent, levels)
  Viewer viewer;
};

struct FS {
  const Uniforms* u;
  template <class T>
  void operator()(const lit::EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec3 I = incident<T>(u->viewer, in.position);
    const vec3 R = reflect(I, normalize(in.normal));
    frag.color = vec4(vec3(env::textureEnvLod(u->phong, R, u->level)), 1.0f);
  }
};

}  // namespace tessera::techniques::glossy
