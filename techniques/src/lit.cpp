// lit's registration: parameters, needs, GLSL counterpart, and the program that picks its
// functors (with or without an environment, alpha mask or not).
#include "tessera/techniques/lit.h"

#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char lit_frag[];
}  // namespace glsl

namespace {

class LitProgram final : public TraceableProgram {
 public:
  LitProgram(const ParameterValues& values, const FrameInputs& frame) : frame_(frame) {
    light_.toLight = worldDirection(frame, values.vec3("light"));
    light_.ambient = values.number("ambient");
    if (frame.environment) {
      image_.radiance = {frame.environment.radiance, {}};
      image_.irradiance = {frame.environment.irradiance, {}};
      image_.maxLevel = float(frame.environment.radiance->levels() - 1);
      image_.eye = frame.eye;
      image_.orthographic = frame.orthographic;
      // The viewer is towards +Z of view space.
      image_.towardsViewer = worldDirection(frame, glm::vec3(0.0f, 0.0f, 1.0f));
    }
  }

  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    const bool mask = s.material.alphaMode == AlphaMode::mask;
    if (frame_.environment) {
      if (mask)
        return tessera::drawTraceable(call, fb, lit::EnvVS{&s},
                                      lit::EnvFS<true>{&s.material, &image_}, trace);
      return tessera::drawTraceable(call, fb, lit::EnvVS{&s},
                                    lit::EnvFS<false>{&s.material, &image_}, trace);
    }
    if (mask)
      return tessera::drawTraceable(call, fb, lit::VS{&s}, lit::FS<true>{&s.material, light_},
                                    trace);
    return tessera::drawTraceable(call, fb, lit::VS{&s}, lit::FS<false>{&s.material, light_},
                                  trace);
  }

  bool hasBackground() const override { return bool(frame_.environment); }
  DrawStats renderBackground(const Framebuffer& fb, PixelTrace* trace) const override {
    return drawEnvironmentBackground(fb, frame_, image_.radiance, trace);
  }

 private:
  FrameInputs frame_;
  lit::Light light_;
  lit::ImageLight image_;
};

}  // namespace

const Technique& litTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "lit";
    t.description =
        "Lambert and ambient under one light, emissive, normal maps; with --env, image-based light";
    t.parameters = directionalLightParameters(ParameterUse::withoutEnvironment);
    t.needs.normals = true;
    t.needs.tangents = true;
    t.needs.environment = Needs::Environment::optional;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture", "emissiveTexture",
                                "metallicRoughnessTexture (with --env)",
                                "occlusionTexture (with --env)"};
    t.glsl = {glsl::lit_vert, glsl::lit_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<LitProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
