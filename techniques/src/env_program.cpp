#include "env_program.h"

#include <algorithm>
#include <array>
#include <vector>

#include "tessera/techniques/env_convert.h"

namespace tessera::techniques {

Parameter mapParameter() {
  Parameter p{"map",
              ParameterType::choice,
              "the environment converted into this mapping and looked up there",
              {0.0f}};
  for (env::Mapping m :
       {env::Mapping::cube, env::Mapping::latLong, env::Mapping::sphere, env::Mapping::paraboloid})
    p.choices.push_back(env::mappingName(m));
  return p;
}

EnvProgram::EnvProgram(const std::string& technique, const FrameInputs& frame) : frame_(frame) {
  if (!frame.environment) throw ParameterError(technique + " needs an environment (--env)");
  viewer_.eye = frame.eye;
  viewer_.orthographic = frame.orthographic;
  viewer_.towardsViewer = worldDirection(frame, glm::vec3(0.0f, 0.0f, 1.0f));
  lookUp(frame.environment.radiance, env::Mapping::cube, "radiance");
}

void EnvProgram::lookUp(const TextureCube* cube, env::Mapping mapping, const std::string& key,
                        std::shared_ptr<const void> keep) {
  if (keep) keep_.push_back(std::move(keep));
  env_ = {};
  if (mapping == env::Mapping::cube) {
    env_.cube = {cube, {}};  // trilinear, seamless
    return;
  }
  const std::shared_ptr<const env::EnvMap> converted =
      deriveFromEnvironment<env::EnvMap>(frame_, key + " as " + env::mappingName(mapping), [&] {
        env::EnvMap from;
        from.cube = *cube;
        return env::convert(from, mapping, env::defaultSize(from, mapping));
      });
  env_ = env::bindEnv(*converted);
  keep_.push_back(converted);
}

void EnvProgram::lookUp(std::shared_ptr<const env::EnvMap> map) {
  env_ = env::bindEnv(*map);
  keep_.push_back(std::move(map));
}

env::EnvMap convertEachLevel(const TextureCube& cube, env::Mapping to) {
  const int levels = cube.levels();
  env::EnvMap whole;
  whole.cube = cube;
  const int32_t step = int32_t(1) << (levels - 1);
  const int32_t size0 = std::max(step, (env::defaultSize(whole, to) + step / 2) / step * step);
  std::vector<std::vector<glm::vec4>> data(static_cast<size_t>(levels));
  glm::ivec2 wh0{0};
  for (int l = 0; l < levels; ++l) {
    const int32_t n = cube.size(l);
    std::array<std::vector<std::vector<glm::vec4>>, 6> faces;
    for (int f = 0; f < 6; ++f) {
      std::vector<glm::vec4> texels;
      texels.reserve(size_t(n) * size_t(n));
      for (int32_t y = 0; y < n; ++y)
        for (int32_t x = 0; x < n; ++x) texels.push_back(cube.texel(f, l, x, y));
      faces[size_t(f)] = {std::move(texels)};
    }
    env::EnvMap one;
    one.cube = TextureCube::fromLevels(Format::rgba32Float, faces, n);
    const env::EnvMap out = env::convert(one, to, std::max(1, size0 >> l));
    const int32_t w = out.image.width(0), h = out.image.height(0);
    if (l == 0) wh0 = {w, h};
    for (int32_t y = 0; y < h; ++y)
      for (int32_t x = 0; x < w; ++x) data[size_t(l)].push_back(out.image.texel(0, x, y));
  }
  env::EnvMap r;
  r.mapping = to;
  r.image = Texture2D::fromLevels(Format::rgba32Float, data, wh0.x, wh0.y);
  return r;
}

DrawStats EnvProgram::renderBackground(const Framebuffer& fb, PixelTrace* trace) const {
  return drawEnvironmentBackground(fb, frame_, samplerCube{frame_.environment.radiance, {}}, trace);
}

GlslBindings EnvProgram::glslBindings(const DrawCall&, const Surface&) const {
  GlslBindings b;
  GlslBindings::Texture cube;
  cube.uniform = "envCube";
  // A 2D mapping still binds a cube to envCube: two sampler types on one unit are an error.
  cube.textureCube =
      env_.mapping == env::Mapping::cube ? env_.cube.image : frame_.environment.radiance;
  b.textures.push_back(cube);
  if (env_.mapping != env::Mapping::cube) {
    GlslBindings::Texture image;
    image.uniform = "envImage";
    image.texture2D = env_.image.image;
    image.sampler = env_.image.sampler;
    b.textures.push_back(image);
  }
  b.intUniforms.push_back({"envMapping", int(env_.mapping)});
  b.uniforms = uniforms_;
  b.keepAlive = keep_;
  return b;
}

}  // namespace tessera::techniques
