// The surface-detail techniques' registrations: parallax, offset-limited, pom and relief. What
// they share (parameters, the height map, the surfaces' tangent vectors, the per-draw uniforms)
// is DetailProgram; each technique adds its own parameters and fragment functor.
#include <array>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <tuple>

#include "tessera/raster/pipeline.h"
#include "tessera/techniques/bake.h"
#include "tessera/techniques/cone.h"
#include "tessera/techniques/displacement.h"
#include "tessera/techniques/dual_depth.h"
#include "tessera/techniques/horizon.h"
#include "tessera/techniques/parallax.h"
#include "tessera/techniques/relief.h"
#include "tessera/techniques/relief_prewarp.h"
#include "tessera/techniques/technique.h"

namespace tessera::techniques {

namespace glsl {
extern const char surface_detail_vert[];
extern const char parallax_frag[];
extern const char offset_limited_frag[];
extern const char pom_frag[];
extern const char relief_frag[];
extern const char cone_frag[];
extern const char relaxed_cone_frag[];
extern const char sphere_trace_frag[];
extern const char horizon_frag[];
extern const char dual_depth_relief_frag[];
extern const char relief_prewarp_frag[];
}  // namespace glsl

namespace {

using namespace detail_map;

class DetailProgram : public TraceableProgram {
 public:
  DetailProgram(const std::string& name, const ParameterValues& v, const FrameInputs& frame)
      : name_(name), frame_(frame) {
    auto it = frame.images.find("height");
    if (it == frame.images.end() || !it->second)
      throw ParameterError(name +
                           " needs --param height=PATH: a grey height map (1 on the "
                           "polygon, 0 at --param depth below it)");
    height_ = {it->second, {}};  // trilinear, repeat: heights tile like the textures they go with
    depth_ = v.number("depth");
    toLight_ = worldDirection(frame, v.vec3("light"));
    ambient_ = v.number("ambient");
    towardsViewer_ = worldDirection(frame, glm::vec3(0.0f, 0.0f, 1.0f));
  }

 protected:
  /// The draw's triangles as a list of 32-bit indices (input assembly, as the draw does it:
  /// any topology and index type, an index past the vertices an error).
  static std::vector<uint32_t> triangles(const DrawCall& call) {
    std::vector<uint32_t> r;
    const uint32_t count = call.indexType == IndexType::none ? call.vertexCount : call.indexCount;
    assembleTriangles(call.state.topology, call.state.raster.provokingVertex, call.indexType,
                      call.indices, count, call.vertexCount, r);
    return r;
  }

  template <class FS>
  DrawStats drawWith(const DrawCall& call, const Framebuffer& fb, const Surface& s, FS fs,
                     PixelTrace* trace) const {
    const VertexInputs& v = s.vertices;
    if (v.normals.size() != v.positions.size() || v.texcoords[0].size() != v.positions.size())
      throw std::runtime_error(name_ +
                               ": a surface without vertex normals or TEXCOORD_0 cannot carry a "
                               "height field (the technique needs both)");
    const std::shared_ptr<const SurfaceDerivatives> d = derivatives(s, call);
    const glm::mat3 toObject = glm::inverse(s.model);
    VS vs{&s, d->dpdu.data(), d->dpdv.data()};
    vs.eye = glm::vec3(glm::inverse(s.world) * glm::vec4(frame_.eye, 1.0f));
    vs.orthographic = frame_.orthographic;
    vs.towardsViewer = glm::normalize(toObject * towardsViewer_);
    Uniforms& u = fs.u;
    u.height = height_;
    u.depth = depth_;
    u.material = &s.material;
    u.normalMatrix = s.normalMatrix;
    u.mvp = s.mvp;
    u.toLight = toLight_;
    u.toLightObject = toObject * toLight_;
    u.ambient = ambient_;
    u.convention = frame_.convention;
    u.output = frame_.output;
    return tessera::drawTraceable(call, fb, vs, fs, trace);
  }

  /// The height map, the tangent vectors and the output mode; each technique adds its maps.
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b;
    b.textures.push_back({"height", height_.image});
    b.derivatives = derivatives(s, call);
    b.intUniforms.push_back({"outputMode", int(frame_.output)});
    return b;
  }

 private:
  /// The surface's dp/du and dp/dv per vertex, computed on its first draw and kept.
  std::shared_ptr<const SurfaceDerivatives> derivatives(const Surface& s,
                                                        const DrawCall& call) const {
    const Key key{s.vertices.positions.data(), s.vertices.positions.size(), call.indices,
                  call.indexCount};
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    if (cache_.size() > 1024) cache_.clear();  // surfaces that change every frame
    auto d = std::make_shared<const SurfaceDerivatives>(
        surfaceDerivatives(s.vertices.positions, s.vertices.texcoords[0], triangles(call)));
    return cache_.emplace(key, std::move(d)).first->second;
  }

  using Key = std::tuple<const void*, size_t, const void*, uint32_t>;

 protected:
  std::string name_;
  FrameInputs frame_;
  sampler2D height_;
  float depth_ = 0.0f;
  glm::vec3 toLight_{0.0f}, towardsViewer_{0.0f};
  float ambient_ = 0.0f;

 private:
  mutable std::mutex mutex_;
  mutable std::map<Key, std::shared_ptr<const SurfaceDerivatives>> cache_;
};

template <ParallaxKind kKind>
class ParallaxProgram final : public DetailProgram {
 public:
  ParallaxProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f), bias_(v.number("bias")) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    ParallaxFS<kKind> fs;
    fs.bias = bias_;
    return drawWith(call, fb, s, fs, trace);
  }

 private:
  float bias_;
};

class PomProgram final : public DetailProgram {
 public:
  PomProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f), steps_(v.integer("steps")) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    PomFS fs;
    fs.steps = steps_;
    return drawWith(call, fb, s, fs, trace);
  }

 private:
  int steps_;
};

class ReliefProgram final : public DetailProgram {
 public:
  ReliefProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f),
        steps_(v.integer("steps")),
        refine_(v.integer("refine")),
        shadows_(v.boolean("shadows")) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    ReliefFS fs;
    fs.steps = steps_;
    fs.refine = refine_;
    fs.shadows = shadows_;
    return drawWith(call, fb, s, fs, trace);
  }

 private:
  int steps_, refine_;
  bool shadows_;
};

// --- Baked maps ---------------------------------------------------------------------------------
//
// A technique given no baked map bakes its own from the height map when its program is created,
// once per height map's content and kind: repeated frames (and the scenes of one `tessera
// defaults` run) share it.

/// FNV-1a of the height map's level-0 texels (the cache key: a texture's address can be reused).
uint64_t contentHash(const Texture2D& t) {
  const bake::HeightField h = bake::heightField(t);
  uint64_t x = 1469598103934665603ull ^ uint64_t(h.width) ^ (uint64_t(h.height) << 32);
  for (float f : h.h) {
    uint32_t b;
    std::memcpy(&b, &f, 4);
    x = (x ^ b) * 1099511628211ull;
  }
  return x;
}

template <class Tex>
class BakeCache {
 public:
  template <class Make>
  std::shared_ptr<const Tex> get(uint64_t key, const Make& make) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    if (cache_.size() >= 8) cache_.clear();
    return cache_[key] = std::make_shared<const Tex>(make());
  }

 private:
  std::mutex mutex_;
  std::map<uint64_t, std::shared_ptr<const Tex>> cache_;
};

/// The frame's progress report for one bake, as bake.h's Progress.
bake::Progress reporter(const FrameInputs& frame, std::string what) {
  if (!frame.progress) return {};
  return [&frame, what = std::move(what)](double fraction) { frame.progress(what, fraction); };
}

/// The cone or relaxed cone map: the file given, or baked from the height map.
std::shared_ptr<const Texture2D> coneMapFor(const std::string& name, bool relaxed,
                                            const ParameterValues& v, const Texture2D& height,
                                            const FrameInputs& frame) {
  const bake::MapKind kind = relaxed ? bake::MapKind::relaxedCone : bake::MapKind::cone;
  const std::string path = v.path("cone");
  if (!path.empty()) {
    const bake::Map m = bake::loadMap(kind, path);
    if (m.width != height.width(0) || m.height != height.height(0))
      throw ParameterError(name + ": --param cone=" + path + " is " + std::to_string(m.width) +
                           "x" + std::to_string(m.height) + ", the height map " +
                           std::to_string(height.width(0)) + "x" +
                           std::to_string(height.height(0)) + " (bake it from the same map)");
    return std::make_shared<const Texture2D>(coneTexture(m));
  }
  static BakeCache<Texture2D> cache;
  return cache.get(contentHash(height) ^ (relaxed ? 0x9E3779B97F4A7C15ull : 0), [&] {
    const bake::HeightField h = bake::heightField(height);
    return coneTexture(
        relaxed ? bake::relaxedConeMap(h, bake::Relief::linear,
                                       reporter(frame, name + ": baking the relaxed cone map"))
                : bake::coneMap(h, reporter(frame, name + ": baking the cone map")));
  });
}

template <bool kRelaxed>
class ConeProgram final : public DetailProgram {
 public:
  ConeProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f),
        steps_(v.integer("steps")),
        refine_(kRelaxed ? v.integer("refine") : 0),
        cones_(coneMapFor(name, kRelaxed, v, *f.images.at("height"), f)) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    ConeFS<kRelaxed> fs;
    fs.steps = steps_;
    fs.refine = refine_;
    Sampler nearest;
    nearest.magFilter = nearest.minFilter = Filter::nearest;
    nearest.mipmapMode = MipmapMode::none;
    fs.cones = {cones_.get(), nearest};
    return drawWith(call, fb, s, fs, trace);
  }
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b = DetailProgram::glslBindings(call, s);
    GlslBindings::Texture t{"cones", cones_.get()};
    t.nearest = true;
    b.textures.push_back(t);
    return b;
  }

 private:
  int steps_, refine_;
  std::shared_ptr<const Texture2D> cones_;
};

/// The distance volume: the file given, or baked from the height map resampled to at most
/// 256 x 256 texels, `slices` deep.
std::shared_ptr<const Texture3D> distanceVolumeFor(const ParameterValues& v,
                                                   const Texture2D& height,
                                                   const FrameInputs& frame) {
  const std::string path = v.path("distance");
  if (!path.empty())
    return std::make_shared<const Texture3D>(distanceTexture(bake::loadVolume(path)));
  const int slices = v.integer("slices");
  static BakeCache<Texture3D> cache;
  return cache.get(contentHash(height) + uint64_t(slices), [&] {
    return distanceTexture(defaultDistanceVolume(
        height, slices, reporter(frame, "sphere-trace: baking the distance map")));
  });
}

class SphereTraceProgram final : public DetailProgram {
 public:
  SphereTraceProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f),
        steps_(v.integer("steps")),
        refine_(v.integer("refine")),
        volume_(distanceVolumeFor(v, *f.images.at("height"), f)) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    SphereTraceFS fs;
    fs.steps = steps_;
    fs.refine = refine_;
    Sampler3D trilinear;  // repeat in u and v; the depth axis stops at the polygon and the floor
    trilinear.sampler.mipmapMode = MipmapMode::none;
    trilinear.addressModeW = AddressMode::clampToEdge;
    fs.distance = {volume_.get(), trilinear};
    fs.size = glm::vec3(float(volume_->width()), float(volume_->height()), float(volume_->depth()));
    return drawWith(call, fb, s, fs, trace);
  }
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b = DetailProgram::glslBindings(call, s);
    GlslBindings::Texture t{"distance"};
    t.texture3D = volume_.get();
    b.textures.push_back(t);
    b.uniforms.push_back(
        {"volumeSize",
         {float(volume_->width()), float(volume_->height()), float(volume_->depth())}});
    return b;
  }

 private:
  int steps_, refine_;
  std::shared_ptr<const Texture3D> volume_;
};

using HorizonTextures = std::array<Texture2D, 2>;

std::shared_ptr<const HorizonTextures> horizonMapFor(const std::string& name,
                                                     const ParameterValues& v,
                                                     const Texture2D& height,
                                                     const FrameInputs& frame) {
  const std::string path = v.path("horizon");
  if (!path.empty()) {
    const bake::Map m = bake::loadMap(bake::MapKind::horizon, path);
    if (m.width != height.width(0) || m.height != height.height(0))
      throw ParameterError(name + ": --param horizon=" + path + " is " + std::to_string(m.width) +
                           "x" + std::to_string(m.height) + ", the height map " +
                           std::to_string(height.width(0)) + "x" +
                           std::to_string(height.height(0)) + " (bake it from the same map)");
    return std::make_shared<const HorizonTextures>(horizonTextures(m));
  }
  static BakeCache<HorizonTextures> cache;
  return cache.get(contentHash(height) ^ 0xC2B2AE3D27D4EB4Full, [&] {
    return horizonTextures(bake::horizonMap(bake::heightField(height),
                                            reporter(frame, name + ": baking the horizon map")));
  });
}

class HorizonProgram final : public DetailProgram {
 public:
  HorizonProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f),
        softness_(v.number("softness")),
        maps_(horizonMapFor(name, v, *f.images.at("height"), f)) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    HorizonFS fs;
    fs.softness = softness_;
    fs.horizon0123 = {&(*maps_)[0], {}};
    fs.horizon4567 = {&(*maps_)[1], {}};
    return drawWith(call, fb, s, fs, trace);
  }
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b = DetailProgram::glslBindings(call, s);
    b.textures.push_back({"horizon0123", &(*maps_)[0]});
    b.textures.push_back({"horizon4567", &(*maps_)[1]});
    return b;
  }

 private:
  float softness_;
  std::shared_ptr<const HorizonTextures> maps_;
};

class DualDepthProgram final : public DetailProgram {
 public:
  DualDepthProgram(const std::string& name, const ParameterValues& v, const FrameInputs& f)
      : DetailProgram(name, v, f), steps_(v.integer("steps")), refine_(v.integer("refine")) {}
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    DualDepthFS fs;
    fs.steps = steps_;
    fs.refine = refine_;
    return drawWith(call, fb, s, fs, trace);
  }

 private:
  int steps_, refine_;
};

class ReliefPrewarpProgram final : public DetailProgram {
 public:
  using DetailProgram::DetailProgram;
  DrawStats render(const DrawCall& call, const Framebuffer& fb, const Surface& s,
                   PixelTrace* trace) const override {
    const PrewarpedImage w = warp(call, s);
    // Made for this draw: a render pass (raster/render_pass.h) shades it after render() returns.
    const auto warped = std::make_shared<const Texture2D>(prewarpTexture(w));
    if (fb.pass) fb.pass->keep(warped);
    ReliefPrewarpFS fs;
    fs.warped = {warped.get(), nearest()};
    fs.uvOrigin = w.uvOrigin;
    fs.uvExtent = w.uvExtent();
    return drawWith(call, fb, s, fs, trace);
  }
  GlslBindings glslBindings(const DrawCall& call, const Surface& s) const override {
    GlslBindings b = DetailProgram::glslBindings(call, s);
    const PrewarpedImage w = warp(call, s);
    auto warped = std::make_shared<const Texture2D>(prewarpTexture(w));
    GlslBindings::Texture t{"warped", warped.get()};
    t.nearest = t.clampToEdge = true;
    b.textures.push_back(t);
    b.keepAlive.push_back(warped);
    b.uniforms.push_back({"uvOrigin", {w.uvOrigin.x, w.uvOrigin.y}});
    b.uniforms.push_back({"uvExtent", {w.uvExtent().x, w.uvExtent().y}});
    return b;
  }

 private:
  static Sampler nearest() {
    Sampler n;
    n.magFilter = n.minFilter = Filter::nearest;
    n.mipmapMode = MipmapMode::none;
    n.addressModeU = n.addressModeV = AddressMode::clampToEdge;
    return n;
  }
  // The surface's image warped for this frame's eye (CPU, once per draw).
  PrewarpedImage warp(const DrawCall& call, const Surface& s) const {
    const std::vector<uint32_t> indices = triangles(call);
    const VertexInputs& v = s.vertices;
    if (v.normals.size() != v.positions.size() || v.texcoords[0].size() != v.positions.size())
      throw std::runtime_error(name_ +
                               ": a surface without vertex normals or TEXCOORD_0 cannot carry a "
                               "relief texture");
    glm::vec2 uvMin, uvMax;
    const PlanarFrame plane = planarFrame(s, indices, uvMin, uvMax);
    const glm::vec3 eye = glm::vec3(glm::inverse(s.world) * glm::vec4(frame_.eye, 1.0f));
    const glm::vec3 towards = glm::normalize(glm::inverse(s.model) * towardsViewer_);
    return prewarp(*height_.image, plane, depth_, eye, frame_.orthographic, towards, uvMin, uvMax);
  }
};

/// A technique of the family: the height map, its depth and the light, then its own
/// parameters; its program P made as P(name, values, frame).
template <class P>
Technique detailTechnique(const char* name, const char* description, const char* fragment,
                          std::vector<Parameter> own = {}) {
  Technique t;
  t.name = name;
  t.description = description;
  t.parameters = {
      {"height",
       ParameterType::image,
       "grey height map at TEXCOORD_0 (8/16-bit PNG or EXR; 1 = the polygon, 0 = the deepest "
       "point; a colour image's first channel)",
       {},
       0.0f,
       0.0f,
       ParameterUse::always,
       true},
      {"depth",
       ParameterType::number,
       "depth of the relief in object-space units along the normal (as --displace-scale D "
       "--displace-bias -D builds it); 0: flat",
       {0.05f},
       0.0f,
       1e4f},
  };
  for (Parameter& p : directionalLightParameters(ParameterUse::always)) t.parameters.push_back(p);
  for (Parameter& p : own) t.parameters.push_back(std::move(p));
  t.needs.normals = true;
  t.needs.materialTextures = {"baseColorTexture"};
  t.glsl = {glsl::surface_detail_vert, fragment};
  t.detailViews = true;
  t.create = [name](const ParameterValues& v, const FrameInputs& f) -> std::unique_ptr<Program> {
    return std::make_unique<P>(name, v, f);
  };
  return t;
}

Parameter steps(const char* what, float defaultSteps) {
  return {"steps", ParameterType::integer, what, {defaultSteps}, 1.0f, 1024.0f};
}
Parameter refine(const char* what, float defaultSteps) {
  return {"refine", ParameterType::integer, what, {defaultSteps}, 0.0f, 64.0f};
}
Parameter bias() {
  return {"bias",
          ParameterType::number,
          "h_n = (h + bias) * depth: -0.5 is the classic -s/2, -1 puts the polygon on top as the "
          "displaced geometry has it",
          {-0.5f},
          -1.0f,
          0.0f};
}
/// A map baked beforehand (`tessera bake KIND`); none given: baked when the program is made.
Parameter baked(const char* name, const char* what, const char* kind) {
  return {name,
          ParameterType::file,
          std::string(what) + " from `tessera bake " + kind +
              "` of the same height map; none: baked when the program is made",
          {},
          0.0f,
          0.0f};
}

}  // namespace

namespace detail_map {

Texture2D coneTexture(const bake::Map& m) {
  return Texture2D::fromPixels(m.width, m.height, 1, 4, m.data.data(), false, false);
}

Texture3D distanceTexture(const bake::Volume& v) {
  return Texture3D::fromPixels(v.width, v.height, v.depth, 1, 4, v.data.data(), false, false);
}

bake::Volume defaultDistanceVolume(const Texture2D& height, int slices,
                                   const bake::Progress& progress) {
  bake::HeightField h = bake::heightField(height);
  if (h.width > 256 || h.height > 256)
    h = bake::resample(h, std::min(h.width, 256), std::min(h.height, 256));
  return bake::distanceMap(h, slices, progress);
}

std::array<Texture2D, 2> horizonTextures(const bake::Map& m, bool mipmaps) {
  std::array<Texture2D, 2> r;
  for (int half = 0; half < 2; ++half) {
    std::vector<float> texels;
    texels.reserve(size_t(m.width) * size_t(m.height) * 4);
    for (int y = 0; y < m.height; ++y)
      for (int x = 0; x < m.width; ++x)
        for (int c = 0; c < 4; ++c) texels.push_back(m.at(x, y, half * 4 + c));
    r[size_t(half)] = Texture2D::fromPixels(m.width, m.height, 4, 4, texels.data(), false, mipmaps);
  }
  return r;
}

}  // namespace detail_map

const Technique& parallaxTechnique() {
  static const Technique t = detailTechnique<ParallaxProgram<ParallaxKind::parallax>>(
      "parallax", "parallax mapping: one height lookup shifts uv by h_n V.xy / V.z",
      glsl::parallax_frag, {bias()});
  return t;
}

const Technique& offsetLimitedTechnique() {
  static const Technique t = detailTechnique<ParallaxProgram<ParallaxKind::offsetLimited>>(
      "offset-limited", "parallax mapping with offset limiting: uv shifted by h_n V.xy",
      glsl::offset_limited_frag, {bias()});
  return t;
}

const Technique& pomTechnique() {
  static const Technique t = detailTechnique<PomProgram>(
      "pom",
      "parallax occlusion mapping: a linear search down the view ray, the last step interpolated",
      glsl::pom_frag, {steps("steps of the linear search, polygon to deepest point", 16.0f)});
  return t;
}

const Technique& reliefTechnique() {
  static const Technique t = detailTechnique<ReliefProgram>(
      "relief",
      "relief mapping: linear then binary search down the view ray, self-shadows, corrected depth",
      glsl::relief_frag,
      {steps("linear search steps head-on (up to twice that at grazing angles); also the shadow "
             "ray's",
             16.0f),
       refine("binary search steps after the linear search", 6.0f),
       {"shadows",
        ParameterType::boolean,
        "self-shadowing by a second search towards the light",
        {1.0f},
        0.0f,
        1.0f}});
  return t;
}

const Technique& coneTechnique() {
  static const Technique t = detailTechnique<ConeProgram<false>>(
      "cone", "cone step mapping: the ray advances to the edge of each texel's empty cone",
      glsl::cone_frag, {steps("cone steps", 16.0f), baked("cone", "a cone map", "cone")});
  return t;
}

const Technique& relaxedConeTechnique() {
  static const Technique t = detailTechnique<ConeProgram<true>>(
      "relaxed-cone",
      "relaxed cone stepping: wider cones that the ray may overshoot once, then a binary search",
      glsl::relaxed_cone_frag,
      {steps("cone steps", 8.0f), refine("binary search steps after the cone steps", 6.0f),
       baked("cone", "a relaxed cone map", "relaxed-cone")});
  return t;
}

const Technique& sphereTraceTechnique() {
  static const Technique t = detailTechnique<SphereTraceProgram>(
      "sphere-trace", "sphere tracing: the ray advances by the distance a 3D distance map stores",
      glsl::sphere_trace_frag,
      {steps("sphere-tracing steps", 16.0f),
       refine("binary search steps in the last two voxels (0: the plain march)", 4.0f),
       {"slices",
        ParameterType::integer,
        "depth of the baked distance volume (its width and height: the height map's, at most 256)",
        {32.0f},
        2.0f,
        256.0f},
       baked("distance", "a distance volume (TSDF)", "distance")});
  return t;
}

const Technique& horizonTechnique() {
  static const Technique t = detailTechnique<HorizonProgram>(
      "horizon",
      "horizon mapping: the height field's normals, soft self-shadows from 8 horizon angles",
      glsl::horizon_frag,
      {{"softness",
        ParameterType::number,
        "the light fades in over sin(elevation) within +-softness of the horizon",
        {0.05f},
        0.001f,
        1.0f},
       baked("horizon", "a horizon map", "horizon")});
  return t;
}

const Technique& dualDepthReliefTechnique() {
  static const Technique t = [] {
    Technique t = detailTechnique<DualDepthProgram>(
        "dual-depth-relief",
        "relief mapping of closed objects: the solid between a front (R) and a back (G) layer",
        glsl::dual_depth_relief_frag,
        {steps("linear search steps, polygon to deepest point (thin objects need more)", 32.0f),
         refine("binary search steps after the linear search", 6.0f)});
    t.parameters[0].description =
        "dual-depth map at TEXCOORD_0: R the front layer's height, G the back layer's (1 = the "
        "polygon, 0 = the deepest point); the solid lies between them";
    t.parameters[0].firstChannel = false;
    return t;
  }();
  return t;
}

const Technique& reliefPrewarpTechnique() {
  static const Technique t = detailTechnique<ReliefPrewarpProgram>(
      "relief-prewarp",
      "relief texture mapping: the texture pre-warped for the view in two 1D passes, then mapped "
      "(planar surfaces)",
      glsl::relief_prewarp_frag);
  return t;
}

}  // namespace tessera::techniques
