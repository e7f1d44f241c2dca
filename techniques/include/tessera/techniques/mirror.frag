#version 330 core
// mirror's fragment shader: the GLSL twin of mirror::FS (mirror.h); vertex shader: lit.vert.
#include "envmap.glsl"

in vec3 vPosition, vNormal;

uniform vec3 eye;
uniform bool orthographic;
uniform vec3 towardsViewer;

out vec4 fragColor;

void main() {
  vec3 I = orthographic ? -towardsViewer : normalize(vPosition - eye);
  vec3 R = reflect(I, normalize(vNormal));
  fragColor = vec4(textureEnv(R).rgb, 1.0);
}
