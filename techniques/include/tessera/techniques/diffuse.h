// diffuse: a Lambertian surface lit by the whole environment, through its irradiance map (Miller
// and Hoffman 1984, "Illumination and reflection maps"; Ramamoorthi and Hanrahan 2001). GLSL
// twin: diffuse.frag beside this file (vertex shader: lit.vert).
//
//   E(n)  = (1 / pi) integral L(w) max(0, dot(n, w)) dw   (env::filterIrradiance, 64 per face)
//   color = albedo * textureLod(irradiance, n, 0)
// albedo is the material's base colour (factor x baseColorTexture x vertex colour; white without
// a material), n the shading normal as lit has it (reversed on back faces, normal-mapped). The
// irradiance map has one level: there is no level of detail to choose. A white surface under a
// constant environment c shows exactly c (the map of a constant is that constant). Opaque: alpha
// is 1. `irradiance` is the map in any of envmap.h's mappings (map=).
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/lit.h"

namespace tessera::techniques::diffuse {

struct Uniforms {
  env::samplerEnv irradiance;
};

struct FS {
  const Material* m;
  const Uniforms* u;
  template <class T>
  void operator()(const lit::EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec3 albedo = vec3(lit::baseColor<T>(*m, in));
    const vec3 n = lit::shadingNormal<T>(*m, in, frag.gl_FrontFacing);
    frag.color = vec4(albedo * vec3(env::textureEnvLod(u->irradiance, n, 0.0f)), 1.0f);
  }
};

}  // namespace tessera::techniques::diffuse
