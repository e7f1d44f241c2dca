// mirror's registration: it needs an environment, which it reflects and draws behind.
#include "tessera/techniques/mirror.h"

#include "env_program.h"
#include "tessera/raster/pipeline.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char mirror_frag[];
}  // namespace glsl

namespace {

class MirrorProgram final : public EnvProgram {
 public:
  MirrorProgram(const ParameterValues& v, const FrameInputs& frame) : EnvProgram("mirror", frame) {
    lookUp(frame.environment.radiance, env::Mapping(v.choice("map")), "radiance");
    u_.env = env();
    u_.viewer = viewer_;
  }
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, mirror::FS{&u_}, trace);
  }

 private:
  mirror::Uniforms u_;
};

}  // namespace

const Technique& mirrorTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "mirror";
    t.description = "a perfect mirror: the environment looked up with reflect(I, n)";
    t.parameters.push_back(mapParameter());
    t.needs.normals = true;
    t.needs.environment = Needs::Environment::required;
    t.glsl = {glsl::lit_vert, glsl::mirror_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<MirrorProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
