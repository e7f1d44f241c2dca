#version 330 core
// pbr's fragment shader: the GLSL twin of pbr::FS (pbr.h); vertex shader: lit.vert. The GGX
// pre-filtered chain is envmap.glsl's environment (envCube or envImage).
#include "shaderlib.glsl"
#include "envmap.glsl"

in vec3 vPosition, vNormal, vTangent, vBitangent;
in vec2 vBaseUv, vNormalUv, vEmissiveUv, vMetallicRoughnessUv, vOcclusionUv;
in vec4 vColor;

// The material (glTF metallic-roughness); has* say whether a texture is bound.
uniform vec4 baseColorFactor;
uniform sampler2D baseColorTexture, normalTexture, emissiveTexture;
uniform sampler2D metallicRoughnessTexture, occlusionTexture;
uniform bool hasBaseColorTexture, hasNormalTexture, hasEmissiveTexture;
uniform bool hasMetallicRoughnessTexture, hasOcclusionTexture, occlusionInMetallicRoughness;
uniform float normalScale;
uniform vec3 emissiveFactor;
uniform float metallicFactor, roughnessFactor, occlusionStrength;
uniform int alphaMode;  // 0 opaque, 1 mask, 2 blend
uniform float alphaCutoff;

uniform samplerCube irradiance;
uniform sampler2D brdf;
uniform float maxLevel;  // the GGX chain's last level
uniform vec3 eye;
uniform bool orthographic;
uniform vec3 towardsViewer;

out vec4 fragColor;

void main() {
  vec4 base = baseColorFactor;
  if (hasBaseColorTexture) base = base * texture(baseColorTexture, vBaseUv);
  base = base * vColor;
  if (alphaMode == 1 && base.a < alphaCutoff) discard;

  float facing = gl_FrontFacing ? 1.0 : -1.0;
  vec3 n = safeNormalize(vNormal) * facing;
  if (hasNormalTexture) {
    vec3 t = safeNormalize(vTangent) * facing;
    vec3 b = safeNormalize(vBitangent) * facing;
    n = perturbNormal(n, t, b, decodeNormal(texture(normalTexture, vNormalUv), normalScale));
  }
  vec3 e = emissiveFactor;
  if (hasEmissiveTexture) e = e * texture(emissiveTexture, vEmissiveUv).rgb;
  float alpha = alphaMode == 2 ? base.a : 1.0;
  vec3 v = orthographic ? towardsViewer : normalize(eye - vPosition);

  float roughness = roughnessFactor, metallic = metallicFactor, occlusion = 1.0;
  if (hasMetallicRoughnessTexture) {
    vec4 mr = texture(metallicRoughnessTexture, vMetallicRoughnessUv);
    roughness *= mr.g;
    metallic *= mr.b;
    if (occlusionInMetallicRoughness) occlusion = 1.0 + occlusionStrength * (mr.r - 1.0);
  }
  if (hasOcclusionTexture && !occlusionInMetallicRoughness) {
    float ao = texture(occlusionTexture, vOcclusionUv).r;
    occlusion = 1.0 + occlusionStrength * (ao - 1.0);
  }
  roughness = clamp(roughness, 0.0, 1.0);
  metallic = clamp(metallic, 0.0, 1.0);

  float nv = dot(n, v);
  vec3 r = n * (2.0 * nv) - v;  // reflect(-v, n)
  vec3 f0 = mix(vec3(0.04), base.rgb, metallic);
  vec2 ab = texture(brdf, vec2(max(nv, 0.0), roughness)).rg;
  vec3 specular = textureEnvLod(r, roughness * maxLevel).rgb * (f0 * ab.x + ab.y);
  vec3 f = fresnelSchlickRoughness(f0, nv, roughness);
  vec3 diffuse = (1.0 - f) * (1.0 - metallic) * base.rgb * textureLod(irradiance, n, 0.0).rgb;
  fragColor = vec4((diffuse + specular) * occlusion + e, alpha);
}
