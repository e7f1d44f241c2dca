// normalmap's registration: parameters, needs, GLSL counterpart, and its program.
#include "tessera/techniques/normalmap.h"

#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char normalmap_vert[];
extern const char normalmap_frag[];
}  // namespace glsl

namespace {

class NormalMapProgram final : public TraceableProgram {
 public:
  NormalMapProgram(const ParameterValues& v, const FrameInputs& frame) {
    light_.toLight = worldDirection(frame, v.vec3("light"));
    light_.ambient = v.number("ambient");
    light_.specular = v.number("specular");
    light_.shininess = v.number("shininess");
    light_.eye = frame.eye;
    light_.orthographic = frame.orthographic;
    light_.towardsViewer = worldDirection(frame, glm::vec3(0.0f, 0.0f, 1.0f));
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    const normalmap::VS vs{&s, light_};
    if (s.material.alphaMode == AlphaMode::mask)
      return tessera::drawTraceable(call, fb, vs, normalmap::FS<true>{&s.material, light_}, trace);
    return tessera::drawTraceable(call, fb, vs, normalmap::FS<false>{&s.material, light_}, trace);
  }

 private:
  normalmap::Light light_;
};

}  // namespace

const Technique& normalMapTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "normalmap";
    t.description =
        "normal mapping, the fast algorithm: light and half vectors in tangent space per vertex";
    t.parameters = directionalLightParameters(ParameterUse::always);
    t.parameters.insert(
        t.parameters.end(),
        {
            {"specular",
             ParameterType::number,
             "Blinn-Phong highlight strength (0: diffuse only, as lit)",
             {0.0f},
             0.0f,
             1.0f},
            {"shininess", ParameterType::number, "Blinn-Phong exponent", {32.0f}, 1.0f, 4096.0f},
        });
    t.needs.normals = true;
    t.needs.tangents = true;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture", "emissiveTexture"};
    t.glsl = {glsl::normalmap_vert, glsl::normalmap_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<NormalMapProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
