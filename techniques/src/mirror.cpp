// mirror's registration: it needs an environment, which it reflects and draws behind; with
// dynamic=1, each surface reflects its own dynamic cube map of the rest of the scene instead.
#include "tessera/techniques/mirror.h"

#include <map>
#include <mutex>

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
    if (s.reflection) {
      // dynamic=1: this surface's own cube of the rest of the scene, in uniforms that live as
      // long as the program (a draw recorded into a render pass reads them when the pass ends).
      return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, mirror::FS{&own(s.reflection)},
                                    trace);
    }
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, mirror::FS{&u_}, trace);
  }
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b = EnvProgram::glslBindings(call, s);
    if (s.reflection) {
      b.textures.clear();
      GlslBindings::Texture cube;
      cube.uniform = "envCube";
      cube.textureCube = s.reflection;
      b.textures.push_back(cube);
      for (auto& [name, value] : b.intUniforms)
        if (name == "envMapping") value = int(env::Mapping::cube);
    }
    return b;
  }

 private:
  const mirror::Uniforms& own(const TextureCube* reflection) const {
    const std::lock_guard<std::mutex> lock(ownMutex_);
    auto [it, added] = own_.try_emplace(reflection, u_);
    if (added) {
      it->second.env = {};
      it->second.env.cube = {reflection, {}};
    }
    return it->second;
  }
  mirror::Uniforms u_;
  mutable std::mutex ownMutex_;
  mutable std::map<const TextureCube*, mirror::Uniforms> own_;  // per dynamic cube
};

}  // namespace

const Technique& mirrorTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "mirror";
    t.description = "a perfect mirror: the environment looked up with reflect(I, n)";
    t.parameters.push_back(mapParameter());
    t.parameters.push_back({"dynamic",
                            ParameterType::boolean,
                            "1: reflect the scene's other surfaces, each surface through a dynamic "
                            "cube map rendered from its centre (then map= does not apply)",
                            {0.0f}});
    t.needs.reflectionParameter = "dynamic";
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
