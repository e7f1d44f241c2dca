#version 330 core
// toon's fragment shader: the GLSL twin of toon::FS (toon.h). Vertex shader: lit.vert.
#include "shaderlib.glsl"

in vec3 vPosition, vNormal, vTangent, vBitangent;
in vec2 vBaseUv, vNormalUv, vEmissiveUv, vMetallicRoughnessUv, vOcclusionUv;
in vec4 vColor;

uniform vec4 baseColorFactor;
uniform sampler2D baseColorTexture, normalTexture;
uniform bool hasBaseColorTexture, hasNormalTexture;
uniform float normalScale;
uniform vec3 light;  // the parameters: world space, unit
uniform float ambient;
uniform int bands;
out vec4 fragColor;

void main() {
  vec4 base = baseColorFactor;
  if (hasBaseColorTexture) base = base * texture(baseColorTexture, vBaseUv);
  base = base * vColor;
  float facing = gl_FrontFacing ? 1.0 : -1.0;
  vec3 n = safeNormalize(vNormal) * facing;
  if (hasNormalTexture)
    n = perturbNormal(n, safeNormalize(vTangent) * facing, safeNormalize(vBitangent) * facing,
                      decodeNormal(texture(normalTexture, vNormalUv), normalScale));
  float diffuse = floor(max(dot(n, light), 0.0) * float(bands)) / float(bands);
  fragColor = vec4(base.rgb * (ambient + (1.0 - ambient) * diffuse), 1.0);
}
