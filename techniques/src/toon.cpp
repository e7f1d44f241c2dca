// toon's registration (docs/techniques.md walks through it).
#include "tessera/techniques/toon.h"

#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char toon_frag[];
}  // namespace glsl

namespace {

class ToonProgram final : public TraceableProgram {
 public:
  ToonProgram(const ParameterValues& v, const FrameInputs& frame)
      : light_(worldDirection(frame, v.vec3("light"))),
        ambient_(v.number("ambient")),
        bands_(float(v.integer("bands"))) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::VS{&s},
                                  toon::FS{&s.material, light_, ambient_, bands_}, trace);
  }

 private:
  glm::vec3 light_;
  float ambient_, bands_;
};

}  // namespace

const Technique& toonTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "toon";
    t.description =
        "cel shading: the light in flat bands (the worked example of docs/techniques.md)";
    t.parameters = {
        {"light",
         ParameterType::direction,
         "direction towards the light in view space",
         {-0.4f, 0.6f, 0.7f},
         0.0f,
         0.0f},
        {"ambient", ParameterType::number, "the light's floor", {0.2f}, 0.0f, 1.0f},
        {"bands", ParameterType::integer, "how many steps the light has", {3.0f}, 1.0f, 16.0f},
    };
    t.needs.tangents = true;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture"};
    t.glsl = {glsl::lit_vert, glsl::toon_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<ToonProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
