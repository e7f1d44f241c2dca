#version 330 core
// The environment background's vertex shader: the GLSL twin of BackgroundVS (shaderlib.h). One
// triangle covering the screen at the far plane; `dirs` are the view-ray directions at its
// corners (world space).
uniform vec3 dirs[3];
out vec3 vDir;
void main() {
  const vec2 corner[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
  gl_Position = vec4(corner[gl_VertexID], 1.0, 1.0);
  vDir = dirs[gl_VertexID];
}
