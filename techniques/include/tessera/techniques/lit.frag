#version 330 core
// lit's fragment shader: the GLSL twin of lit::FS and lit::EnvFS (lit.h). `imageBased` picks
// the variant with an environment.
#include "shaderlib.glsl"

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

// The parameters: the direction towards the light (world space, unit) and the ambient term.
uniform vec3 light;
uniform float ambient;

// The image-based light.
uniform bool imageBased;
uniform samplerCube radiance, irradiance;
uniform float maxLevel;  // the radiance cube's last mip level
uniform vec3 eye;
uniform bool orthographic;
uniform vec3 towardsViewer;

out vec4 fragColor;

void main() {
  vec4 base = baseColorFactor;
  if (hasBaseColorTexture) base = base * texture(baseColorTexture, vBaseUv);
  base = base * vColor;
  if (alphaMode == 1 && base.a < alphaCutoff) discard;

  // The shading normal: interpolated, reversed on back faces, then normal-mapped.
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

  if (!imageBased) {
    float diffuse = max(dot(n, light), 0.0);
    vec3 c = base.rgb * (ambient + (1.0 - ambient) * diffuse);
    fragColor = vec4(c + e, alpha);
    return;
  }

  vec3 v = orthographic ? towardsViewer : safeNormalize(eye - vPosition);
  // Roughness in G and metallic in B of metallicRoughnessTexture, occlusion in R.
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
  vec3 f = fresnelSchlickRoughness(f0, nv, roughness);
  vec3 diffuse = (1.0 - f) * (1.0 - metallic) * base.rgb * textureLod(irradiance, n, 0.0).rgb;
  vec3 specular = f * textureLod(radiance, r, roughness * maxLevel).rgb;
  fragColor = vec4((diffuse + specular) * occlusion + e, alpha);
}
