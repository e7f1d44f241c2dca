// The GLSL twins of envmap.h's lookups: an environment in any of the four mappings. A shader
// binds either envCube (envMapping == 0) or envImage (1 lat-long, 2 sphere, 3 paraboloid).
uniform int envMapping;
uniform samplerCube envCube;
uniform sampler2D envImage;

const float kInvPi = 0.318309886183790671537767526745028724;
const float kInvTwoPi = 0.159154943091895335768883763372514362;

vec2 latLongUv(vec3 d) {
  return vec2(0.5 + atan(d.z, d.x) * kInvTwoPi, atan(length(d.xz), d.y) * kInvPi);
}
vec2 sphereMapUv(vec3 dir) {
  vec3 d = normalize(dir);
  float m = 2.0 * sqrt(d.x * d.x + d.y * d.y + (d.z + 1.0) * (d.z + 1.0));
  return vec2(0.5 + d.x / m, 0.5 - d.y / m);
}
vec2 paraboloidUv(vec3 dir) {
  vec3 d = normalize(dir);
  bool front = d.z >= 0.0;
  float k = 1.0 + abs(d.z);
  float a = (front ? d.x : -d.x) / k, b = d.y / k;
  return vec2((front ? 0.25 : 0.75) + 0.25 * a, 0.5 - 0.5 * b);
}
vec2 mapUv(vec3 d) {
  if (envMapping == 2) return sphereMapUv(d);
  if (envMapping == 3) return paraboloidUv(d);
  return latLongUv(d);
}
vec4 textureEnv(vec3 d) {
  return envMapping == 0 ? texture(envCube, d) : texture(envImage, mapUv(d));
}
vec4 textureEnvLod(vec3 d, float lod) {
  return envMapping == 0 ? textureLod(envCube, d, lod) : textureLod(envImage, mapUv(d), lod);
}
