// pbr's registration: the environment's GGX pre-filtered chain, irradiance map and the split-sum
// BRDF table, each made once per environment (DerivedMaps), and the functors for opaque and
// alpha-masked materials.
#include "tessera/techniques/pbr.h"

#include "env_program.h"
#include "tessera/raster/pipeline.h"
#include "tessera/techniques/env_filter.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char lit_vert[];
extern const char pbr_frag[];
}  // namespace glsl

namespace {

// The pre-filtered chain: 128 texels per face (a sharper level 0 only matters for mirrors, which
// `mirror` draws from the radiance itself), 8 levels of roughness 0, 1/7, ..., 1.
constexpr int32_t kGgxSize = 128;
constexpr int kGgxLevels = 8;
constexpr int32_t kIrradianceSize = 32;
constexpr int32_t kBrdfSize = 64;

class PbrProgram final : public EnvProgram {
 public:
  PbrProgram(const ParameterValues& v, const FrameInputs& frame) : EnvProgram("pbr", frame) {
    auto progress = [&](const char* what) {
      env::Progress p;
      if (frame.progress) p = [&frame, what](double f) { frame.progress(what, f); };
      return p;
    };
    const std::string ggxKey = "ggx " + std::to_string(kGgxSize) + " " + std::to_string(kGgxLevels);
    ggx_ = deriveFromEnvironment<TextureCube>(frame, ggxKey, [&] {
      env::GgxOptions o;
      o.size = kGgxSize, o.levels = kGgxLevels;
      return env::filterGgx(*frame.environment.radiance, o,
                            progress("GGX pre-filter of the environment"));
    });
    irradiance_ = deriveFromEnvironment<TextureCube>(
        frame, "irradiance " + std::to_string(kIrradianceSize), [&] {
          return env::filterIrradiance(*frame.environment.radiance, kIrradianceSize,
                                       progress("irradiance of the environment"));
        });
    brdf_ = deriveFromEnvironment<Texture2D>(frame, "brdf " + std::to_string(kBrdfSize),
                                             [&] { return env::brdfLut(kBrdfSize); });
    const env::Mapping mapping = env::Mapping(v.choice("map"));
    if (mapping == env::Mapping::cube) {
      lookUp(ggx_.get(), mapping, ggxKey, ggx_);
    } else {
      // Each level on its own: converting level 0 and box-filtering would lose the lobes.
      lookUp(deriveFromEnvironment<env::EnvMap>(frame, ggxKey + " as " + env::mappingName(mapping),
                                                [&] { return convertEachLevel(*ggx_, mapping); }));
    }
    u_.ggx = env();
    u_.irradiance = {irradiance_.get(), {}};
    u_.brdf.image = brdf_.get();
    u_.brdf.sampler = brdfSampler();
    u_.maxLevel = float(kGgxLevels - 1);
    u_.viewer = viewer_;
    uniforms_.push_back({"maxLevel", {u_.maxLevel}});
  }

  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    if (s.material.alphaMode == AlphaMode::mask)
      return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, pbr::FS<true>{&s.material, &u_},
                                    trace);
    return tessera::drawTraceable(call, fb, lit::EnvVS{&s}, pbr::FS<false>{&s.material, &u_},
                                  trace);
  }

  GlslBindings glslBindings(const DrawCall& call, const Surface& surface) const override {
    GlslBindings b = EnvProgram::glslBindings(call, surface);
    GlslBindings::Texture irradiance;
    irradiance.uniform = "irradiance";
    irradiance.textureCube = irradiance_.get();
    b.textures.push_back(irradiance);
    GlslBindings::Texture brdf;
    brdf.uniform = "brdf";
    brdf.texture2D = brdf_.get();
    brdf.sampler = brdfSampler();
    b.textures.push_back(brdf);
    b.keepAlive.push_back(irradiance_);
    b.keepAlive.push_back(brdf_);
    return b;
  }

 private:
  static Sampler brdfSampler() {
    Sampler s;
    s.magFilter = s.minFilter = Filter::linear;
    s.mipmapMode = MipmapMode::nearest;
    s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
    s.maxLod = 0.0f;
    return s;
  }

  std::shared_ptr<const TextureCube> ggx_, irradiance_;
  std::shared_ptr<const Texture2D> brdf_;
  pbr::Uniforms u_;
};

}  // namespace

const Technique& pbrTechnique() {
  static const Technique t = [] {
    Technique t;
    t.name = "pbr";
    t.description =
        "glTF metallic-roughness under the environment: GGX split sum (pre-filtered radiance, "
        "BRDF table) and irradiance; the default with --env";
    t.parameters = {mapParameter()};
    t.needs.normals = true;
    t.needs.tangents = true;
    t.needs.environment = Needs::Environment::required;
    t.needs.materialTextures = {"baseColorTexture", "normalTexture", "emissiveTexture",
                                "metallicRoughnessTexture", "occlusionTexture"};
    t.glsl = {glsl::lit_vert, glsl::pbr_frag};
    t.create = [](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
      return std::make_unique<PbrProgram>(v, f);
    };
    return t;
  }();
  return t;
}

}  // namespace tessera::techniques
