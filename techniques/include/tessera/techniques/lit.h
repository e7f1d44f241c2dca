// lit: the default technique. Its GLSL counterpart is lit.vert and lit.frag, beside this file.
//
// Without an environment: Lambert's cosine law under one directional light plus a constant
// ambient term, emissive added on top, the plainest shading that shows geometry, textures and
// normal maps:
//   color = base.rgb * (ambient + (1 - ambient) * max(dot(n, toLight), 0)) + emissive
//
// With an environment, it is the only light (image-based): glTF's metallic-roughness material
// under it, kept to what a short shader does without pre-filtered maps or a BRDF table:
//   v         = unit vector towards the viewer,  r = reflect(-v, n)
//   F0        = mix(0.04, base, metallic)
//   F         = fresnelSchlickRoughness(F0, n.v, roughness)
//   diffuse   = (1 - F) (1 - metallic) base x irradiance(n)
//   specular  = F x textureLod(radiance, r, roughness x (levels - 1))
//   color     = (diffuse + specular) x occlusion + emissive
// A white dielectric or a white metal under a constant environment c comes out as exactly c.
//
// Normal mapping is glTF's (glTF 2.0, 3.9.3 and the TANGENT attribute's definition): the normal
// map's texel decoded by decodeNormal, in the frame (tangent, bitangent = cross(normal, tangent) *
// tangent.w, normal); back faces (of double-sided materials) see the reversed frame. Alpha: MASK
// discards below the cutoff, BLEND writes the base colour's alpha, OPAQUE writes 1.
#pragma once

#include <glm/glm.hpp>

#include "tessera/raster/fragment.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/techniques/shaderlib.h"
#include "tessera/techniques/surface.h"

namespace tessera::techniques::lit {

/// The directional light: a unit direction towards it (world space) and the ambient term.
struct Light {
  glm::vec3 toLight{0.0f, 0.0f, 1.0f};
  float ambient = 0.15f;
};

/// The image-based light: the environment's cubes and where the viewer is.
struct ImageLight {
  samplerCube radiance, irradiance;  // trilinear, seamless
  float maxLevel = 0.0f;             // the radiance cube's last mip level
  glm::vec3 eye{0.0f};
  bool orthographic = false;
  glm::vec3 towardsViewer{0.0f, 0.0f, 1.0f};  // world space, orthographic cameras
};

template <class T>
struct Varyings {
  glm::vec<3, T> normal, tangent, bitangent;  // world space, interpolated (not unit)
  glm::vec<2, T> baseUv, normalUv, emissiveUv;
  glm::vec<4, T> color;
};

struct VS {
  const Surface* s;
  Varyings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    const VertexInputs& v = s->vertices;
    const Material& m = s->material;
    gl_Position = s->mvp * glm::vec4(v.positions[i], 1.0f);
    Varyings<float> out{};
    out.normal = worldNormalOf(*s, i);
    if (i < v.tangents.size() && i < v.normals.size()) {
      // Tangent and bitangent are directions along the surface, so the model matrix moves them
      // (normals take its inverse transpose). The bitangent is formed in object space, where the
      // file defines it; formed in world space it would flip under a mirroring node transform.
      const glm::vec3 t(v.tangents[i]);
      out.tangent = s->model * t;
      out.bitangent = s->model * (glm::cross(v.normals[i], t) * v.tangents[i].w);
    }
    out.baseUv = texcoordOf(v, m.baseColor, i);
    out.normalUv = texcoordOf(v, m.normal, i);
    out.emissiveUv = texcoordOf(v, m.emissive, i);
    out.color = colorOf(v, i);
    return out;
  }
};

// The parts that do not depend on the light, shared by both variants.
template <class T, class In>
glm::vec<4, T> baseColor(const Material& m, const In& in) {
  TESSERA_GLSL_TYPES(T);
  vec4 base = vec4(m.baseColorFactor);
  if (m.baseColor) base = base * texture(m.baseColor.map, in.baseUv);
  return base * in.color;
}
/// The shading normal: interpolated, reversed on back faces, then normal-mapped.
template <class T, class In>
glm::vec<3, T> shadingNormal(const Material& m, const In& in, bool frontFacing) {
  TESSERA_GLSL_TYPES(T);
  const T facing = frontFacing ? 1.0f : -1.0f;
  vec3 n = safeNormalize(in.normal) * facing;
  if (m.normal) {
    const vec3 t = safeNormalize(in.tangent) * facing;
    const vec3 b = safeNormalize(in.bitangent) * facing;
    n = perturbNormal(n, t, b, decodeNormal(texture(m.normal.map, in.normalUv), m.normalScale));
  }
  return n;
}
template <class T, class In>
glm::vec<3, T> emission(const Material& m, const In& in) {
  TESSERA_GLSL_TYPES(T);
  vec3 e = vec3(m.emissiveFactor);
  if (m.emissive) e = e * vec3(texture(m.emissive.map, in.emissiveUv));
  return e;
}

template <bool kAlphaMask>
struct FS {
  const Material* m;
  Light light;
  static constexpr bool discards = kAlphaMask;  // alphaMode MASK discards below the cutoff
  template <class T>
  void operator()(const Varyings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec4 base = baseColor<T>(*m, in);
    if constexpr (kAlphaMask) frag.discard(base.w < m->alphaCutoff);
    const vec3 n = shadingNormal<T>(*m, in, frag.gl_FrontFacing);
    const T diffuse = max(dot(n, vec3(light.toLight)), 0.0f);
    const vec3 c = vec3(base) * (light.ambient + (1.0f - light.ambient) * diffuse);
    const vec3 e = emission<T>(*m, in);
    const T alpha = m->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = vec4(c + e, alpha);
  }
};

// --- With an environment -------------------------------------------------------------------------

template <class T>
struct EnvVaryings {
  glm::vec<3, T> position, normal, tangent, bitangent;  // world space, interpolated
  glm::vec<2, T> baseUv, normalUv, emissiveUv, metallicRoughnessUv, occlusionUv;
  glm::vec<4, T> color;
};
struct EnvVS {
  const Surface* s;
  EnvVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    const VertexInputs& v = s->vertices;
    const Varyings<float> lit = VS{s}(i, gl_Position);
    EnvVaryings<float> out{};
    out.position = glm::vec3(s->world * glm::vec4(v.positions[i], 1.0f));
    out.normal = lit.normal;
    out.tangent = lit.tangent;
    out.bitangent = lit.bitangent;
    out.baseUv = lit.baseUv;
    out.normalUv = lit.normalUv;
    out.emissiveUv = lit.emissiveUv;
    out.metallicRoughnessUv = texcoordOf(v, s->material.metallicRoughness, i);
    out.occlusionUv = texcoordOf(v, s->material.occlusion, i);
    out.color = lit.color;
    return out;
  }
};

/// glTF's roughness, metallic and occlusion at a fragment: the factors times the
/// metallicRoughnessTexture's G and B, occlusion from its R (or occlusionTexture's), both clamped.
template <class T>
struct MetallicRoughness {
  T roughness, metallic, occlusion;
};
template <class T, class In>
MetallicRoughness<T> metallicRoughness(const Material& m, const In& in) {
  TESSERA_GLSL_TYPES(T);
  T roughness = m.roughness, metallic = m.metallic, occlusion = 1.0f;
  if (m.metallicRoughness) {
    const vec4 mr = texture(m.metallicRoughness.map, in.metallicRoughnessUv);
    roughness = roughness * mr.y;
    metallic = metallic * mr.z;
    if (m.occlusionInMetallicRoughness) occlusion = 1.0f + m.occlusionStrength * (mr.x - 1.0f);
  }
  if (m.occlusion && !m.occlusionInMetallicRoughness) {
    const T ao = texture(m.occlusion.map, in.occlusionUv).x;
    occlusion = 1.0f + m.occlusionStrength * (ao - 1.0f);
  }
  return {clamp(roughness, 0.0f, 1.0f), clamp(metallic, 0.0f, 1.0f), occlusion};
}

template <bool kAlphaMask>
struct EnvFS {
  const Material* m;
  const ImageLight* light;
  static constexpr bool discards = kAlphaMask;
  template <class T>
  void operator()(const EnvVaryings<T>& in, Fragment<T>& frag) const {
    TESSERA_GLSL_TYPES(T);
    const vec4 base = baseColor<T>(*m, in);
    if constexpr (kAlphaMask) frag.discard(base.w < m->alphaCutoff);
    const vec3 n = shadingNormal<T>(*m, in, frag.gl_FrontFacing);
    const vec3 v = light->orthographic ? vec3(light->towardsViewer)
                                       : safeNormalize(vec3(light->eye) - in.position);

    const MetallicRoughness<T> mr = metallicRoughness<T>(*m, in);
    const T roughness = mr.roughness, metallic = mr.metallic, occlusion = mr.occlusion;

    const T nv = dot(n, v);
    const vec3 r = n * (2.0f * nv) - v;  // reflect(-v, n)
    const vec3 f0 = vec3(0.04f) * (1.0f - metallic) + vec3(base) * metallic;
    const vec3 f = fresnelSchlickRoughness(f0, nv, roughness);
    const vec3 irradiance = vec3(textureLod(light->irradiance, n, 0.0f));
    const vec3 radiance = vec3(textureLod(light->radiance, r, roughness * light->maxLevel));
    const vec3 diffuse = (vec3(1.0f) - f) * (1.0f - metallic) * vec3(base) * irradiance;
    const vec3 color = (diffuse + f * radiance) * occlusion + emission<T>(*m, in);
    const T alpha = m->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = vec4(color, alpha);
  }
};

}  // namespace tessera::techniques::lit
