// emnm's registration: it needs an environment, which is its only light and its background.
#include "tessera/techniques/emnm.h"

#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char emnm_frag[];
}  // namespace glsl

namespace {

class EmnmProgram final : public TraceableProgram {
 public:
  EmnmProgram(const ParameterValues& v, const FrameInputs& frame) : frame_(frame) {
    if (!frame.environment) throw ParameterError("emnm needs an environment (--env)");
    u_.radiance = {frame.environment.radiance, {}};
    u_.irradiance = {frame.environment.irradiance, {}};
    u_.reflectance = v.number("reflectance");
    u_.eye = frame.eye;
    u_.orthographic = frame.orthographic;
    u_.towardsViewer = worldDirection(frame, glm::vec3(0.0f, 0.0f, 1.0f));
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, emnm::FS{&s.material, &u_}, trace);
  }
  bool hasBackground() const override { return true; }
  DrawStats renderBackground(const Framebuffer& fb, PixelTrace* trace) const override {
    return drawEnvironmentBackground(fb, frame_, u_.radiance, trace);
  }

 private:
  FrameInputs frame_;
  emnm::Uniforms u_;
};

}  // namespace

const Technique& emnmTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "emnm";
    t.description =
        "environment-mapped normal mapping: the normal-mapped reflection vector looks up --env";
    t.parameters = {
        {"reflectance",
         ParameterType::number,
         "the mirror's share; the rest is the base colour under the environment's irradiance",
         {1.0f},
         0.0f,
         1.0f},
    };
    t.needs.normals = true;
    t.needs.tangents = true;
    t.needs.environment = Needs::Environment::required;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture", "emissiveTexture"};
    t.glsl = {glsl::lit_vert, glsl::emnm_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<EmnmProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
