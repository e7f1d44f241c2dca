// glass: refraction by Snell's law with Fresnel's reflection (the classic environment-mapped glass
// of Lindholm et al.'s GPU Gems "refraction and dispersion", after Snell and Fresnel). GLSL twin:
// glass.frag beside this file (vertex shader: lit.vert).
//
// A single interface: the view ray refracts once, at the surface drawn, and looks the environment
// up in its new direction (the object's far side is not traced). For a front face the ray goes
// from the air into the object, eta = 1 / ior; a back face (an open or double-sided mesh seen
// from inside) is the way out, eta = ior with the normal turned towards the viewer, and there
// total internal reflection can happen.
//   I = normalize(p_world - eye),  N = normalize(n_world)     (orthographic: the camera's I)
//   R = reflect(I, N),  T = refract(I, N, eta),  cos_i = -dot(N, I),  cos_t = -dot(N, T)
//   F = Schlick:  F0 + (1 - F0) (1 - cos)^5,  F0 = ((1 - eta) / (1 + eta))^2, cos = cos_i from
//                 the thinner side, cos_t from the denser one (eta > 1)           (fresnel=schlick)
//       exact:    (rs^2 + rp^2) / 2,  rs = (eta cos_i - cos_t) / (eta cos_i + cos_t),
//                 rp = (cos_i - eta cos_t) / (cos_i + eta cos_t)   (unpolarised)  (fresnel=exact)
//       total internal reflection (refract gives 0): F = 1, reflection only
//   color = mix(texture(env, T), texture(env, R), F)
// Dispersion: each channel its own index, ior - d, ior, ior + d for R, G, B (d = dispersion), its
// own T and F; the reflection is the same for all three. `env` is the environment in any of
// envmap.h's mappings (map=), every lookup texture() with its implicit level of detail.
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_trig.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/lit.h"
#include "tessera/techniques/mirror.h"

namespace tessera::techniques::glass {

enum class Fresnel { schlick, exact };

struct Uniforms {
  env::samplerEnv env;
  Viewer viewer;
  float ior = 1.5f;
  float dispersion = 0.0f;
  Fresnel fresnel = Fresnel::schlick;
};

/// The share reflected at an interface with relative index eta = n1 / n2 (see the top of the file).
template <class T>
T reflectance(Fresnel mode, T cosi, T cost, float eta) {
  if (mode == Fresnel::exact) {
    const T rs = (eta * cosi - cost) / (eta * cosi + cost);
    const T rp = (cosi - eta * cost) / (cosi + eta * cost);
    return 0.5f * (rs * rs + rp * rp);
  }
  float f0 = (1.0f - eta) / (1.0f + eta);
  f0 = f0 * f0;
  const T c = 1.0f - (eta > 1.0f ? cost : cosi);
  return f0 + (1.0f - f0) * c * c * c * c * c;
}

struct FS {
  const Uniforms* u;
  template <class T>
  void operator()(const lit::EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    vec3 N = normalize(in.normal);
    glm::vec3 etas(u->ior - u->dispersion, u->ior, u->ior + u->dispersion);
    if (frag.gl_FrontFacing)
      etas = 1.0f / etas;  // from the air into the object
    else
      N = -N;  // inside, on the way out
    const vec3 I = incident<T>(u->viewer, in.position);
    const vec3 R = reflect(I, N);
    const vec3 reflected = vec3(env::textureEnv(u->env, R));
    const T cosi = clamp(-dot(N, I), 0.0f, 1.0f);
    vec3 color;
    for (int c = 0; c < 3; ++c) {
      const vec3 Tc = refract(I, N, T(etas[c]));
      const auto tir = dot(Tc, Tc) == 0.0f;
      const T F = select(tir, T(1.0f), reflectance(u->fresnel, cosi, -dot(N, Tc), etas[c]));
      color[c] = mix(env::textureEnv(u->env, select(tir, R, Tc))[c], reflected[c], F);
    }
    frag.color = vec4(color, 1.0f);
  }
};

}  // namespace tessera::techniques::glass
