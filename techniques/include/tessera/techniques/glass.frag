#version 330 core
// glass's fragment shader: the GLSL twin of glass::FS (glass.h); vertex shader: lit.vert.
#include "envmap.glsl"

in vec3 vPosition, vNormal;

uniform vec3 eye;
uniform bool orthographic;
uniform vec3 towardsViewer;
uniform float ior, dispersion;
uniform int fresnel;  // 0 Schlick, 1 exact

out vec4 fragColor;

// The share reflected at an interface with relative index eta = n1 / n2.
float reflectance(float cosi, float cost, float eta) {
  if (fresnel == 1) {
    float rs = (eta * cosi - cost) / (eta * cosi + cost);
    float rp = (cosi - eta * cost) / (cosi + eta * cost);
    return 0.5 * (rs * rs + rp * rp);
  }
  float f0 = (1.0 - eta) / (1.0 + eta);
  f0 = f0 * f0;
  float c = 1.0 - (eta > 1.0 ? cost : cosi);
  return f0 + (1.0 - f0) * c * c * c * c * c;
}

void main() {
  vec3 N = normalize(vNormal);
  vec3 etas = vec3(ior - dispersion, ior, ior + dispersion);
  if (gl_FrontFacing)
    etas = 1.0 / etas;  // from the air into the object
  else
    N = -N;  // inside, on the way out
  vec3 I = orthographic ? -towardsViewer : normalize(vPosition - eye);
  vec3 R = reflect(I, N);
  vec3 reflected = textureEnv(R).rgb;
  float cosi = clamp(-dot(N, I), 0.0, 1.0);
  vec3 color;
  for (int c = 0; c < 3; ++c) {
    vec3 T = refract(I, N, etas[c]);
    bool tir = dot(T, T) == 0.0;
    float F = tir ? 1.0 : reflectance(cosi, -dot(N, T), etas[c]);
    color[c] = mix(textureEnv(tir ? R : T)[c], reflected[c], F);
  }
  fragColor = vec4(color, 1.0);
}
