#version 330 core
// lit's vertex shader: the GLSL twin of lit::VS and lit::EnvVS (lit.h). Attributes a mesh lacks
// are given their glTF defaults by the host (normal and tangent 0, texture coordinates 0,
// colour 1).
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;  // w: the bitangent's sign
layout(location = 3) in vec2 texcoord0;
layout(location = 4) in vec2 texcoord1;
layout(location = 5) in vec4 color;

uniform mat4 mvp;
uniform mat4 world;         // object to world space (positions)
uniform mat3 model;         // moves directions along the surface (tangents)
uniform mat3 normalMatrix;  // inverse transpose of model: moves normals

// Which coordinates a material texture reads: its TEXCOORD set and KHR_texture_transform.
struct TextureCoords {
  mat3 transform;
  int set;
};
uniform TextureCoords baseColorCoords, normalCoords, emissiveCoords;
uniform TextureCoords metallicRoughnessCoords, occlusionCoords;

out vec3 vPosition, vNormal, vTangent, vBitangent;  // world space
out vec2 vBaseUv, vNormalUv, vEmissiveUv, vMetallicRoughnessUv, vOcclusionUv;
out vec4 vColor;

vec2 texcoordOf(TextureCoords c) {
  return (c.transform * vec3(c.set == 1 ? texcoord1 : texcoord0, 1.0)).xy;
}

void main() {
  gl_Position = mvp * vec4(position, 1.0);
  vPosition = (world * vec4(position, 1.0)).xyz;
  vNormal = normalMatrix * normal;
  // The bitangent is formed in object space, where the file defines it.
  vTangent = model * tangent.xyz;
  vBitangent = model * (cross(normal, tangent.xyz) * tangent.w);
  vBaseUv = texcoordOf(baseColorCoords);
  vNormalUv = texcoordOf(normalCoords);
  vEmissiveUv = texcoordOf(emissiveCoords);
  vMetallicRoughnessUv = texcoordOf(metallicRoughnessCoords);
  vOcclusionUv = texcoordOf(occlusionCoords);
  vColor = color;
}
