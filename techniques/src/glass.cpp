// glass's registration: index of refraction, dispersion and the Fresnel formula as parameters.
#include "tessera/techniques/glass.h"

#include "env_program.h"
#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char glass_frag[];
}  // namespace glsl

namespace {

class GlassProgram final : public EnvProgram {
 public:
  GlassProgram(const ParameterValues& v, const FrameInputs& frame) : EnvProgram("glass", frame) {
    lookUp(frame.environment.radiance, env::Mapping(v.choice("map")), "radiance");
    u_.env = env();
    u_.viewer = viewer_;
    u_.ior = v.number("ior");
    u_.dispersion = v.number("dispersion");
    u_.fresnel = glass::Fresnel(v.choice("fresnel"));
    if (u_.ior - u_.dispersion < 1.0f)
      throw ParameterError("glass: dispersion " + std::to_string(u_.dispersion) +
                           " makes red's index ior - dispersion less than 1");
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, glass::FS{&u_}, trace);
  }

 private:
  glass::Uniforms u_;
};

}  // namespace

const Technique& glassTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "glass";
    t.description =
        "refraction by Snell's law at one interface, Fresnel's reflection, optional dispersion";
    Parameter fresnel{"fresnel",
                      ParameterType::choice,
                      "Schlick's approximation or the exact unpolarised dielectric formula",
                      {0.0f}};
    fresnel.choices = {"schlick", "exact"};
    t.parameters = {
        {"ior",
         ParameterType::number,
         "the object's index of refraction (the air's is 1)",
         {1.5f},
         1.0f,
         4.0f},
        {"dispersion",
         ParameterType::number,
         "the indices of red, green, blue are ior - dispersion, ior, ior + dispersion",
         {0.0f},
         0.0f,
         0.5f},
        fresnel,
    };
    t.parameters.push_back(mapParameter());
    t.needs.normals = true;
    t.needs.environment = Needs::Environment::required;
    t.glsl = {glsl::lit_vert, glsl::glass_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<GlassProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
