// pbr: glTF's metallic-roughness material under an environment with the split-sum approximation
// (Karis 2013, "Real Shading in Unreal Engine 4"): pre-filtered radiance mips for the specular
// lobe, a BRDF table for its scale and bias, and the irradiance map for the diffuse part. The
// default technique of scenes rendered with an environment. GLSL twin: pbr.frag beside this file
// (vertex shader: lit.vert).
//
//   v         = unit vector towards the viewer, n the shading normal (as lit has it), nv = n.v
//   r         = reflect(-v, n)
//   F0        = mix(0.04, base, metallic)
//   (A, B)    = texture(brdf, vec2(max(nv, 0), roughness)).rg       (env::brdfLut)
//   specular  = textureLod(ggx, r, roughness (levels - 1)) (F0 A + B)   (env::filterGgx)
//   F         = fresnelSchlickRoughness(F0, nv, roughness)
//   diffuse   = (1 - F) (1 - metallic) base x textureLod(irradiance, n, 0)  (env::filterIrradiance)
//   color     = (diffuse + specular) x occlusion + emissive
// Roughness is glTF's perceptual roughness (GGX alpha = roughness^2), so the pre-filtered level is
// linear in it. Under a constant environment c a white metal shows c (A + B) and a white
// dielectric c ((1 - F) + F0 A + B): the split sum does not conserve energy exactly (A + B < 1 at
// high roughness), as in every engine that uses it. Alpha as lit has it.
// `ggx` is the pre-filtered chain in any of envmap.h's mappings (map=); irradiance is a cube.
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/lit.h"
#include "tessera/techniques/mirror.h"

namespace tessera::techniques::pbr {

struct Uniforms {
  env::samplerEnv ggx;     // trilinear; level l is roughness l / (levels - 1)
  samplerCube irradiance;  // one level
  sampler2D brdf;          // bilinear, clamped: (A, B) in R and G
  float maxLevel = 0.0f;   // ggx's last level
  Viewer viewer;
};

template <bool kAlphaMask>
struct FS {
  const Material* m;
  const Uniforms* u;
  static constexpr bool discards = kAlphaMask;
  template <class T>
  void operator()(const lit::EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec4 base = lit::baseColor<T>(*m, in);
    if constexpr (kAlphaMask) frag.discard(base.w < m->alphaCutoff);
    const vec3 n = lit::shadingNormal<T>(*m, in, frag.gl_FrontFacing);
    const vec3 v = -incident<T>(u->viewer, in.position);

    const lit::MetallicRoughness<T> mr = lit::metallicRoughness<T>(*m, in);
    const T roughness = mr.roughness, metallic = mr.metallic, occlusion = mr.occlusion;

    const T nv = dot(n, v);
    const vec3 r = n * (2.0f * nv) - v;  // reflect(-v, n)
    const vec3 f0 = vec3(0.04f) * (1.0f - metallic) + vec3(base) * metallic;
    const vec2 ab = vec2(texture(u->brdf, vec2(max(nv, 0.0f), roughness)));
    const vec3 prefiltered = vec3(env::textureEnvLod(u->ggx, r, roughness * u->maxLevel));
    const vec3 specular = prefiltered * (f0 * ab.x + ab.y);
    const vec3 f = fresnelSchlickRoughness(f0, nv, roughness);
    const vec3 irradiance = vec3(textureLod(u->irradiance, n, 0.0f));
    const vec3 diffuse = (vec3(1.0f) - f) * (1.0f - metallic) * vec3(base) * irradiance;
    const vec3 color = (diffuse + specular) * occlusion + lit::emission<T>(*m, in);
    const T alpha = m->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = vec4(color, alpha);
  }
};

}  // namespace tessera::techniques::pbr
