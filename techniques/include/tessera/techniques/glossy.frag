#version 330 core
// glossy's fragment shader: the GLSL twin of glossy::FS (glossy.h); vertex shader: lit.vert.
// envCube or envImage hold the Phong pre-filtered environment.
#include "envmap.glsl"

in vec3 vPosition, vNormal;

uniform vec3 eye;
uniform bool orthographic;
uniform vec3 towardsViewer;
uniform float level;  // phongLevel(exponent, levels)

out vec4 fragColor;

void main() {
  vec3 I = orthographic ? -towardsViewer : normalize(vPosition - eye);
  vec3 R = reflect(I, normalize(vNormal));
  fragColor = vec4(textureEnvLod(R, level).rgb, 1.0);
}
