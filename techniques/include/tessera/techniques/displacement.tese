#version 410 core
// Displacement: the GLSL twin of techniques::Displace (displacement.h), a tessellation
// evaluation shader. Its inputs are the patch's vertex outputs in object space, as
// techniques::AttributeVS writes them (a pass-through vertex and control shader in between);
// its outputs are the displaced attributes and gl_Position, for the technique's own shaders.
// The host sets `spacing` and `ccw` to match the tessellator it compares with.
layout(triangles, equal_spacing, ccw) in;

in vec3 tcPosition[], tcNormal[], tcDpdu[], tcDpdv[];
in vec4 tcTangent[], tcColor[];
in vec2 tcUv0[], tcUv1[];

uniform sampler2D height;  // R in 0..1; trilinear, REPEAT
uniform float scale;       // object-space units per unit of height
uniform float bias;
uniform bool keepNormals;
uniform mat4 mvp;
uniform vec2 viewport;     // pixels
uniform float edgePixels;  // the generated edges' length on screen; 0: level 0

out vec3 tePosition, teNormal;
out vec4 teTangent, teColor;
out vec2 teUv0, teUv1;

#define INTERPOLATE(a) (gl_TessCoord.x * a[0] + gl_TessCoord.y * a[1] + gl_TessCoord.z * a[2])

vec3 safeNormalize(vec3 v) { return v * inversesqrt(max(dot(v, v), 1e-30)); }

// lambda: the texels a generated edge of edgePixels spans, in the larger of u and v.
float levelOfDetail(vec3 p, vec3 dpdu, vec3 dpdv) {
  if (!(edgePixels > 0.0)) return 0.0;
  vec4 c = mvp * vec4(p, 1.0);
  if (!(c.w > 0.0)) return 0.0;
  vec4 cu = mvp * vec4(dpdu, 0.0), cv = mvp * vec4(dpdv, 0.0);
  float lu = length(0.5 * viewport * (cu.xy * c.w - c.xy * cu.w) / (c.w * c.w));
  float lv = length(0.5 * viewport * (cv.xy * c.w - c.xy * cv.w) / (c.w * c.w));
  vec2 size = vec2(textureSize(height, 0));
  float fu = lu > 0.0 ? edgePixels / lu * size.x : 0.0;
  float fv = lv > 0.0 ? edgePixels / lv * size.y : 0.0;
  float footprint = max(fu, fv);
  return footprint > 1.0 ? log2(footprint) : 0.0;
}

void main() {
  vec3 p = INTERPOLATE(tcPosition);
  vec3 n = safeNormalize(INTERPOLATE(tcNormal));
  vec3 dpdu = INTERPOLATE(tcDpdu), dpdv = INTERPOLATE(tcDpdv);
  teUv0 = INTERPOLATE(tcUv0);
  teUv1 = INTERPOLATE(tcUv1);
  teTangent = INTERPOLATE(tcTangent);
  teColor = INTERPOLATE(tcColor);

  float lambda = levelOfDetail(p, dpdu, dpdv);
  float h = textureLod(height, teUv0, lambda).r;
  tePosition = p + (h * scale + bias) * n;
  teNormal = n;
  if (!keepNormals && dot(dpdu, dpdu) > 0.0 && dot(dpdv, dpdv) > 0.0) {
    // Central differences one texel of level floor(lambda) apart.
    vec2 d = exp2(floor(max(lambda, 0.0))) / vec2(textureSize(height, 0));
    float hu = (textureLod(height, teUv0 + vec2(d.x, 0.0), lambda).r -
                textureLod(height, teUv0 - vec2(d.x, 0.0), lambda).r) / (2.0 * d.x);
    float hv = (textureLod(height, teUv0 + vec2(0.0, d.y), lambda).r -
                textureLod(height, teUv0 - vec2(0.0, d.y), lambda).r) / (2.0 * d.y);
    vec3 c = cross(dpdu + scale * hu * n, dpdv + scale * hv * n);
    if (dot(c, c) > 1e-30) teNormal = dot(c, n) < 0.0 ? -safeNormalize(c) : safeNormalize(c);
  }
  gl_Position = mvp * vec4(tePosition, 1.0);
}
