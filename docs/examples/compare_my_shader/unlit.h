// A technique of the user's own: "unlit", the base colour times a brightness, as a pair of C++
// functors and its GLSL twin, registered under a name so that tessera's scene renderer and the
// GL reference (tessera::glref::compareScene, or `tessera compare` in a program that registers
// it) both draw it. docs/debugging.md walks through it.
//
// The GLSL follows the protocol of technique.h's GlslSource: lit's vertex shader (attributes,
// uniforms and the varyings vBaseUv, vColor), the material's uniforms by lit.frag's names, and
// each parameter as a uniform of its own name (`brightness`).
#pragma once

#include <tessera/raster/pipeline.h>
#include <tessera/shading/sampler.h>
#include <tessera/techniques/surface.h>
#include <tessera/techniques/technique.h>

#include <memory>
#include <string>

namespace unlit {

using namespace tessera;
using namespace tessera::techniques;

inline const char* kFragmentShader = R"(#version 330 core
in vec2 vBaseUv;
in vec4 vColor;
uniform vec4 baseColorFactor;
uniform sampler2D baseColorTexture;
uniform bool hasBaseColorTexture;
uniform float brightness;
out vec4 fragColor;
void main() {
  vec4 c = baseColorFactor;
  if (hasBaseColorTexture) c *= texture(baseColorTexture, vBaseUv);
  c *= vColor;
  fragColor = vec4(c.rgb * brightness, 1.0);
})";

template <class T>
struct Varyings {
  glm::vec<2, T> uv;
  glm::vec<4, T> color;
};

// lit.vert's vBaseUv and vColor.
struct VS {
  const Surface* s;
  Varyings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = s->mvp * glm::vec4(s->vertices.positions[i], 1.0f);
    return {texcoordOf(s->vertices, s->material.baseColor, i), colorOf(s->vertices, i)};
  }
};

// The fragment shader above. `shift` is added to the texture coordinates: zero in the faithful
// port; half a texel in the mis-ported one, the kind of slip a comparison must catch.
struct FS {
  const Material* m;
  float brightness;
  glm::vec2 shift;
  template <class T>
  void operator()(const Varyings<T>& in, Fragment<T>& frag) const {
    glm::vec<4, T> c(T(m->baseColorFactor.x), T(m->baseColorFactor.y), T(m->baseColorFactor.z),
                     T(m->baseColorFactor.w));
    if (m->baseColor)
      c = c * texture(m->baseColor.map, in.uv + glm::vec<2, T>(T(shift.x), T(shift.y)));
    c = c * in.color;
    const T b(brightness);
    frag.color = glm::vec<4, T>(c.x * b, c.y * b, c.z * b, T(1.0f));
  }
};

class UnlitProgram final : public TraceableProgram {
 public:
  UnlitProgram(float brightness, bool halfTexelOff)
      : brightness_(brightness), halfTexelOff_(halfTexelOff) {}

 protected:
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    glm::vec2 shift(0.0f);
    if (halfTexelOff_ && s.material.baseColor) {
      const Texture2D& t = *s.material.baseColor.map.image;
      shift = glm::vec2(0.5f / float(t.width()), 0.5f / float(t.height()));
    }
    return drawTraceable(call, fb, VS{&s}, FS{&s.material, brightness_, shift}, trace);
  }

 private:
  float brightness_;
  bool halfTexelOff_;
};

/// The technique under `name`; `halfTexelOff` makes the mis-ported functor.
inline Technique technique(const std::string& name, bool halfTexelOff = false) {
  Technique t;
  t.name = name;
  t.description = "the base colour times a brightness (docs/examples/compare_my_shader)";
  t.parameters = {{"brightness", ParameterType::number, "scale of the colour", {1.0f}, 0.0f, 4.0f}};
  t.needs.normals = false;
  t.needs.materialTextures = {"baseColorTexture"};
  t.glsl = {findTechnique("lit")->glsl.vertex, kFragmentShader};
  t.create = [halfTexelOff](const ParameterValues& v, const FrameInputs&) {
    return std::make_unique<UnlitProgram>(v.number("brightness"), halfTexelOff);
  };
  return t;
}

}  // namespace unlit
