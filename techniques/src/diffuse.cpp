// diffuse's registration: the irradiance map of the environment (env::filterIrradiance, 64 texels
// per face), made once per environment.
#include "tessera/techniques/diffuse.h"

#include "env_program.h"
#include "tessera/raster/pipeline.h"
#include "tessera/techniques/env_filter.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char diffuse_frag[];
}  // namespace glsl

namespace {

class DiffuseProgram final : public EnvProgram {
 public:
  DiffuseProgram(const ParameterValues& v, const FrameInputs& frame)
      : EnvProgram("diffuse", frame) {
    const std::shared_ptr<const TextureCube> irradiance =
        deriveFromEnvironment<TextureCube>(frame, "irradiance 64", [&] {
          env::Progress progress;
          if (frame.progress)
            progress = [&](double f) { frame.progress("irradiance of the environment", f); };
          return env::filterIrradiance(*frame.environment.radiance, 64, progress);
        });
    lookUp(irradiance.get(), env::Mapping(v.choice("map")), "irradiance 64", irradiance);
    u_.irradiance = env();
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, diffuse::FS{&s.material, &u_}, trace);
  }

 private:
  diffuse::Uniforms u_;
};

}  // namespace

const Technique& diffuseTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "diffuse";
    t.description = "Lambertian: the base colour times the environment's irradiance at the normal";
    t.parameters = {mapParameter()};
    t.needs.normals = true;
    t.needs.tangents = true;
    t.needs.environment = Needs::Environment::required;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture"};
    t.glsl = {glsl::lit_vert, glsl::diffuse_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<DiffuseProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
