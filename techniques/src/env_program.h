// What the environment-mapping techniques (mirror, glass, diffuse, glossy) share: the viewer, the
// environment's maps looked up through a samplerEnv, the environment as the background, and the
// GLSL bindings of envmap.glsl (envCube or envImage, envMapping).
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tessera/techniques/envmap.h"
#include "tessera/techniques/mirror.h"
#include "tessera/techniques/shaderlib.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

/// A map derived from the frame's environment, made once per environment when the environment
/// keeps a DerivedMaps (scene::Environment does), else once per program.
template <class M, class Make>
std::shared_ptr<const M> deriveFromEnvironment(const FrameInputs& frame, const std::string& key,
                                               Make&& make) {
  if (frame.environment.derived) return frame.environment.derived->get<M>(key, make);
  return std::make_shared<const M>(make());
}

/// map=cube|latlong|sphere|paraboloid: the mapping the environment is converted into (once, with
/// env::convert) and looked up in. Its index is env::Mapping's.
Parameter mapParameter();

/// Every level of `cube` converted into the 2D mapping `to` on its own (env::convert of that level
/// alone), as the levels of one image: a pre-filtered chain keeps its lobes. Level 0 is
/// env::defaultSize rounded to a multiple of 2^(levels - 1), so that the sizes halve exactly.
env::EnvMap convertEachLevel(const TextureCube& cube, env::Mapping to);

class EnvProgram : public TraceableProgram {
 public:
  /// Throws ParameterError when the frame has no environment. env() is the radiance cube until
  /// lookUp() says otherwise.
  EnvProgram(const std::string& technique, const FrameInputs& frame);

  bool hasBackground() const override { return true; }
  DrawStats renderBackground(const Framebuffer& fb, PixelTrace* trace) const override;
  /// envmap.glsl's uniforms (the map this program looks up) and the technique's own (uniforms_).
  GlslBindings glslBindings(const DrawCall& call, const Surface& surface) const override;

 protected:
  /// Makes `cube` (the environment's radiance, or a map derived from it and kept alive by `keep`)
  /// what env() looks up, converted into `mapping` (at env::defaultSize, kept with the
  /// environment under `key`) unless that is the cube.
  void lookUp(const TextureCube* cube, env::Mapping mapping, const std::string& key,
              std::shared_ptr<const void> keep = {});
  /// Makes `map` (kept alive with the program) what env() looks up.
  void lookUp(std::shared_ptr<const env::EnvMap> map);
  const env::samplerEnv& env() const { return env_; }

  FrameInputs frame_;
  Viewer viewer_;
  std::vector<std::pair<std::string, std::vector<float>>> uniforms_;  // float uniforms of the GLSL

 private:
  env::samplerEnv env_;
  std::vector<std::shared_ptr<const void>> keep_;
};

}  // namespace tessera::techniques
