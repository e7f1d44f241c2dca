// glossy's registration: the Phong pre-filter of the environment, made once per environment, and
// the level an exponent reads.
#include "tessera/techniques/glossy.h"

#include "env_program.h"
#include "tessera/raster/pipeline.h"
#include "tessera/techniques/env_filter.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char glossy_frag[];
}  // namespace glsl

namespace {

class GlossyProgram final : public EnvProgram {
 public:
  GlossyProgram(const ParameterValues& v, const FrameInputs& frame) : EnvProgram("glossy", frame) {
    const env::PhongOptions o;  // 256 texels, 8 levels, glossScale 10, glossBias 1
    const std::shared_ptr<const TextureCube> phong =
        deriveFromEnvironment<TextureCube>(frame, "phong 256 8", [&] {
          env::Progress progress;
          if (frame.progress)
            progress = [&](double f) { frame.progress("Phong pre-filter of the environment", f); };
          return env::filterPhong(*frame.environment.radiance, o, progress);
        });
    const env::Mapping mapping = env::Mapping(v.choice("map"));
    if (mapping == env::Mapping::cube) {
      lookUp(phong.get(), mapping, "phong 256 8", phong);
    } else {
      // Each level on its own: converting level 0 and box-filtering would lose the lobes.
      lookUp(deriveFromEnvironment<env::EnvMap>(
          frame, std::string("phong 256 8 as ") + env::mappingName(mapping),
          [&] { return convertEachLevel(*phong, mapping); }));
    }
    u_.phong = env();
    u_.viewer = viewer_;
    u_.level = float(env::phongLevel(v.number("exponent"), o.levels));
    uniforms_.push_back({"level", {u_.level}});
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, glossy::FS{&u_}, trace);
  }

 private:
  glossy::Uniforms u_;
};

}  // namespace

const Technique& glossyTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "glossy";
    t.description =
        "a Phong lobe: textureLod(Phong pre-filtered environment, R, level of exponent)";
    t.parameters = {
        {"exponent",
         ParameterType::number,
         "the Phong exponent n of the lobe max(0, dot(R, w))^n (levels hold 2048 down to 2)",
         {64.0f},
         1.0f,
         4096.0f},
        mapParameter(),
    };
    t.needs.normals = true;
    t.needs.environment = Needs::Environment::required;
    t.glsl = {glsl::lit_vert, glsl::glossy_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<GlossyProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
