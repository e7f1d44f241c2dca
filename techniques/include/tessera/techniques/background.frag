#version 330 core
// The environment background's fragment shader: the GLSL twin of BackgroundFS (shaderlib.h).
uniform samplerCube environment;
in vec3 vDir;
out vec4 fragColor;
void main() { fragColor = vec4(texture(environment, vDir).rgb, 1.0); }
