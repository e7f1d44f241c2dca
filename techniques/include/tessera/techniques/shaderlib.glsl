// The shader library every technique uses: the GLSL twins of shaderlib.h, function by function.

// normalize() that maps a zero vector to zero instead of NaN.
vec3 safeNormalize(vec3 v) { return v * inversesqrt(max(dot(v, v), 1e-30)); }

// glTF's normal texture: rgb * 2 - 1, x and y scaled by normalTexture.scale; +Y is "green up".
vec3 decodeNormal(vec4 texel, float scale) {
  vec3 m = texel.rgb * 2.0 - 1.0;
  return vec3(m.x * scale, m.y * scale, m.z);
}

// The tangent-space normal m in the frame (tangent, bitangent, normal), normalised.
vec3 perturbNormal(vec3 n, vec3 t, vec3 b, vec3 m) {
  return safeNormalize(t * m.x + b * m.y + n * m.z);
}

// Schlick's Fresnel term, its grazing limit lowered for rough surfaces.
vec3 fresnelSchlickRoughness(vec3 f0, float nv, float roughness) {
  float c = 1.0 - max(nv, 0.0);
  float fresnel = c * c * c * c * c;
  return f0 + (max(vec3(1.0 - roughness), f0) - f0) * fresnel;
}
