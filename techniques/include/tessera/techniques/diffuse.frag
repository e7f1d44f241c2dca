#version 330 core
// diffuse's fragment shader: the GLSL twin of diffuse::FS (diffuse.h); vertex shader: lit.vert.
// envCube or envImage hold the irradiance map.
#include "shaderlib.glsl"
#include "envmap.glsl"

in vec3 vPosition, vNormal, vTangent, vBitangent;
in vec2 vBaseUv, vNormalUv;
in vec4 vColor;

uniform vec4 baseColorFactor;
uniform sampler2D baseColorTexture, normalTexture;
uniform bool hasBaseColorTexture, hasNormalTexture;
uniform float normalScale;

out vec4 fragColor;

void main() {
  vec4 base = baseColorFactor;
  if (hasBaseColorTexture) base = base * texture(baseColorTexture, vBaseUv);
  base = base * vColor;
  // The shading normal: interpolated frame, reversed on back faces, the map's texel moved into it.
  float facing = gl_FrontFacing ? 1.0 : -1.0;
  vec3 n = safeNormalize(vNormal) * facing;
  if (hasNormalTexture) {
    vec3 t = safeNormalize(vTangent) * facing;
    vec3 b = safeNormalize(vBitangent) * facing;
    n = perturbNormal(n, t, b, decodeNormal(texture(normalTexture, vNormalUv), normalScale));
  }
  fragColor = vec4(base.rgb * textureEnvLod(n, 0.0).rgb, 1.0);
}
