#include "tessera/scenes/render.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "tessera/scenes/dynamic_cube.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/tangents.h"
#include "tessera/scenes/wireframe.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/texture_cube.h"
#include "tessera/techniques/displacement.h"
#include "tessera/techniques/shaderlib.h"
#include "tessera/techniques/technique.h"

namespace tessera::scene {

std::optional<View> parseView(const std::string& n) {
  static const std::map<std::string, View> names = {
      {"uv", View::uv},
      {"normal", View::normal},
      {"depth", View::depth},
      {"primitive", View::primitive},
      {"lod", View::lod},
      {"basecolor", View::basecolor},
      {"overdraw", View::overdraw},
      {"wireframe", View::wireframe},
  };
  auto it = names.find(n);
  if (it == names.end()) return std::nullopt;
  return it->second;
}

const char* viewName(View v) {
  switch (v) {
    case View::shaded:
      return "shaded";
    case View::uv:
      return "uv";
    case View::normal:
      return "normal";
    case View::depth:
      return "depth";
    case View::primitive:
      return "primitive";
    case View::lod:
      return "lod";
    case View::basecolor:
      return "basecolor";
    case View::overdraw:
      return "overdraw";
    case View::wireframe:
      return "wireframe";
  }
  return "?";
}

Subdivision parseSubdivision(const std::string& text) {
  // A bound as the message prints it: 1.0, 64.0, 0.25.
  auto rangeEnd = [](float f) {
    char b[32];
    std::snprintf(b, sizeof b, f == std::floor(f) ? "%.1f" : "%g", double(f));
    return std::string(b);
  };
  Subdivision s;
  const size_t colon = text.find(':');
  const std::string mode = text.substr(0, colon);
  const std::string arg = colon == std::string::npos ? "" : text.substr(colon + 1);
  auto number = [&](const std::string& item, float lo, float hi) {
    char* end = nullptr;
    const float f = std::strtof(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(f) || f < lo || f > hi)
      throw SettingsError("--subdivide " + text + ": '" + item + "' is not a number in [" +
                          rangeEnd(lo) + ", " + rangeEnd(hi) + "]");
    return f;
  };
  if (mode == "off" && colon == std::string::npos) {
    s.mode = Subdivision::Mode::off;
  } else if (mode == "adaptive") {
    s.mode = Subdivision::Mode::adaptive;
    s.pixels = arg.empty() ? 4.0f : number(arg, 0.25f, 100000.0f);
  } else if (mode == "uniform") {
    s.mode = Subdivision::Mode::uniform;
    const float n = number(arg, 0.0f, float(kMaxAdaptiveDepth));
    if (n != std::floor(n)) throw SettingsError("--subdivide " + text + ": N must be an integer");
    s.levels = int(n);
  } else if (mode == "gpu") {
    s.mode = Subdivision::Mode::gpu;
    std::vector<std::string> items;
    for (size_t pos = 0;;) {
      const size_t comma = arg.find(',', pos);
      items.push_back(
          arg.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (items.size() < 2 || items.size() > 3)
      throw SettingsError("--subdivide " + text + ": expected gpu:OUTER,INNER[,equal|odd|even]");
    s.outer = number(items[0], 1.0f, float(kMaxTessGenLevel));
    s.inner = number(items[1], 1.0f, float(kMaxTessGenLevel));
    if (items.size() == 3) {
      if (items[2] == "equal")
        s.spacing = TessSpacing::equal;
      else if (items[2] == "odd")
        s.spacing = TessSpacing::fractionalOdd;
      else if (items[2] == "even")
        s.spacing = TessSpacing::fractionalEven;
      else
        throw SettingsError("--subdivide " + text + ": spacing '" + items[2] +
                            "' is not equal, odd or even");
    }
  } else {
    throw SettingsError(
        "--subdivide: expected off, adaptive:PX, uniform:N or "
        "gpu:OUTER,INNER[,equal|odd|even], got '" +
        text + "'");
  }
  return s;
}

std::string subdivisionName(const Subdivision& s) {
  auto num = [](float f) {
    std::string t = std::to_string(f);
    t.erase(t.find_last_not_of('0') + 1);
    if (!t.empty() && t.back() == '.') t.pop_back();
    return t;
  };
  switch (s.mode) {
    case Subdivision::Mode::off:
      return "off";
    case Subdivision::Mode::adaptive:
      return "adaptive:" + num(s.pixels);
    case Subdivision::Mode::uniform:
      return "uniform:" + std::to_string(s.levels);
    case Subdivision::Mode::gpu:
      return "gpu:" + num(s.outer) + "," + num(s.inner) + "," +
             (s.spacing == TessSpacing::equal           ? "equal"
              : s.spacing == TessSpacing::fractionalOdd ? "odd"
                                                        : "even");
  }
  return "?";
}

std::shared_ptr<const Texture2D> loadHeightMap(const std::string& path) {
  try {
    return std::make_shared<const Texture2D>(Texture2D::load(path, false, true));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.find(path) == std::string::npos
                                 ? path + ": cannot be used as a height map (" + what + ")"
                                 : what);
  }
}

/// An image parameter's file (`--param height=PATH`): linear data, first channel used.
std::shared_ptr<const Texture2D> loadImageParameter(const std::string& path) {
  try {
    return std::make_shared<const Texture2D>(Texture2D::load(path, false, true));
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.find(path) == std::string::npos
                                 ? path + ": cannot be read as an image (" + what + ")"
                                 : what);
  }
}

tessera::Sampler toSampler(const scene::Sampler& g) {
  tessera::Sampler s;
  s.magFilter = g.magFilter == 9728 ? Filter::nearest : Filter::linear;
  switch (g.minFilter) {
    case 9728:
      s.minFilter = Filter::nearest;
      s.mipmapMode = MipmapMode::none;
      break;
    case 9729:
      s.minFilter = Filter::linear;
      s.mipmapMode = MipmapMode::none;
      break;
    case 9984:
      s.minFilter = Filter::nearest;
      s.mipmapMode = MipmapMode::nearest;
      break;
    case 9985:
      s.minFilter = Filter::linear;
      s.mipmapMode = MipmapMode::nearest;
      break;
    case 9986:
      s.minFilter = Filter::nearest;
      s.mipmapMode = MipmapMode::linear;
      break;
    default:
      s.minFilter = Filter::linear;
      s.mipmapMode = MipmapMode::linear;
      break;
  }
  auto wrap = [](int w) {
    return w == 33071 ? AddressMode::clampToEdge
                      : (w == 33648 ? AddressMode::mirroredRepeat : AddressMode::repeat);
  };
  s.addressModeU = wrap(g.wrapS);
  s.addressModeV = wrap(g.wrapT);
  return s;
}

Texture2D toTexture(const Image& im, bool srgb) {
  const int bytes = im.type == Image::Type::u8 ? 1 : (im.type == Image::Type::u16 ? 2 : 4);
  // An image file: grey and grey + alpha are expanded by the rule every file follows.
  return Texture2D::fromImage(im.width, im.height, im.channels, bytes, im.data.data(), srgb);
}

glm::vec4 overdrawColor(float count) {
  static const glm::vec4 ramp[9] = {
      {0, 0, 0, 1},    {0, 0, 1, 1}, {0, 1, 1, 1}, {0, 1, 0, 1}, {1, 1, 0, 1},
      {1, 0.5f, 0, 1}, {1, 0, 0, 1}, {1, 0, 1, 1}, {1, 1, 1, 1},
  };
  int i = count < 0 ? 0 : (count > 8 ? 8 : int(count));
  return ramp[i];
}

/// KHR_texture_transform as a 3x3 matrix on (u, v, 1): T * R * S.
glm::mat3 textureTransformMatrix(const TextureRef& t) {
  if (!t.transform) return glm::mat3(1.0f);
  const TextureTransform& x = *t.transform;
  const float c = float(exact::cos(double(x.rotation))), s = float(exact::sin(double(x.rotation)));
  glm::mat3 T(1.0f), R(1.0f), S(1.0f);
  T[2] = glm::vec3(x.offset, 1.0f);
  R[0] = glm::vec3(c, -s, 0.0f);
  R[1] = glm::vec3(s, c, 0.0f);
  S[0][0] = x.scale.x;
  S[1][1] = x.scale.y;
  return T * R * S;
}

int textureCoordSet(const TextureRef& t) {
  int set = t.transform && t.transform->texCoord >= 0 ? t.transform->texCoord : t.texCoord;
  return set == 1 ? 1 : 0;
}

namespace {

using techniques::colorOf;
using techniques::safeNormalize;
using techniques::texcoordOf;

// --- Per-draw data: the surface a technique or view shades ---------------------------------------

struct DrawData {
  const Primitive* prim = nullptr;  // the file's, or one with computed normals / tangents
  techniques::Surface surface;      // its vertices, transforms and material
  // Tessellation: welded positions, and (where displaced) the tangent vectors per unit of uv.
  std::vector<uint32_t> weld;
  bool displaced = false;
  techniques::SurfaceDerivatives derivatives;
  std::string label;  // for the pixel history: mesh, primitive, node, material
};

techniques::VertexInputs vertexInputs(const Primitive& p) {
  techniques::VertexInputs v;
  v.positions = p.positions;
  v.normals = p.normals;
  v.tangents = p.tangents;
  v.texcoords[0] = p.texcoords[0];
  v.texcoords[1] = p.texcoords[1];
  v.colors = p.colors;
  return v;
}

// --- Views --------------------------------------------------------------------------------------

template <class T>
struct BaseVaryings {
  glm::vec<2, T> uv;
  glm::vec<4, T> color;
};
struct BaseVS {
  const DrawData* d;
  BaseVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->surface.mvp * glm::vec4(d->surface.vertices.positions[i], 1.0f);
    return {texcoordOf(d->surface.vertices, d->surface.material.baseColor, i),
            colorOf(d->surface.vertices, i)};
  }
};
struct BaseColorFS {
  const DrawData* d;
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    const techniques::Material& m = d->surface.material;
    glm::vec<4, T> c(T(m.baseColorFactor.x), T(m.baseColorFactor.y), T(m.baseColorFactor.z),
                     T(1.0f));
    if (m.baseColor) c = c * texture(m.baseColor.map, in.uv);
    c = c * in.color;
    frag.color = glm::vec<4, T>(c.x, c.y, c.z, T(1.0f));
  }
};
// Without COLOR_0 the colour is a constant 1: a primitive that has none is drawn with these
// instead, which interpolate two floats rather than six. Same pixels (x * 1 == x).
template <class T>
struct UvOnlyVaryings {
  glm::vec<2, T> uv;
};
struct BaseUvVS {
  const DrawData* d;
  UvOnlyVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->surface.mvp * glm::vec4(d->surface.vertices.positions[i], 1.0f);
    return {texcoordOf(d->surface.vertices, d->surface.material.baseColor, i)};
  }
};
struct BaseColorNoVertexColorFS {
  const DrawData* d;
  template <class T>
  void operator()(const UvOnlyVaryings<T>& in, Fragment<T>& frag) const {
    const techniques::Material& m = d->surface.material;
    glm::vec<4, T> c(T(m.baseColorFactor.x), T(m.baseColorFactor.y), T(m.baseColorFactor.z),
                     T(1.0f));
    if (m.baseColor) c = c * texture(m.baseColor.map, in.uv);
    frag.color = glm::vec<4, T>(c.x, c.y, c.z, T(1.0f));
  }
};
struct LodFS {
  const DrawData* d;
  const Texture2D* fallback;  // 256x256, full chain, LINEAR_MIPMAP_LINEAR
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    const sampler2D& base = d->surface.material.baseColor.map;
    const Texture2D& t = base ? *base.image : *fallback;
    const tessera::Sampler s = base ? base.sampler : tessera::Sampler{};
    T l = textureQueryLod(t, s, in.uv).x * T(1.0f / 8.0f);
    frag.color = glm::vec<4, T>(l, l, l, T(1.0f));
  }
};

template <class T>
struct UvVaryings {
  glm::vec<2, T> uv;
};
struct UvVS {
  const DrawData* d;
  UvVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->surface.mvp * glm::vec4(d->surface.vertices.positions[i], 1.0f);
    return {texcoordOf(d->surface.vertices, 0, i)};
  }
};
struct UvFS {
  template <class T>
  void operator()(const UvVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(fract(in.uv.x), fract(in.uv.y), T(0.0f), T(1.0f));
  }
};

template <class T>
struct NormalVaryings {
  glm::vec<3, T> n;
};
struct NormalVS {
  const DrawData* d;
  NormalVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->surface.mvp * glm::vec4(d->surface.vertices.positions[i], 1.0f);
    return {techniques::worldNormalOf(d->surface, i)};
  }
};
struct NormalFS {
  template <class T>
  void operator()(const NormalVaryings<T>& in, Fragment<T>& frag) const {
    // A zero normal (a triangle with no area) shows as mid grey rather than NaN.
    glm::vec<3, T> n = safeNormalize(in.n) * T(0.5f) + glm::vec<3, T>(T(0.5f));
    frag.color = glm::vec<4, T>(n, T(1.0f));
  }
};

template <class T>
struct NoVaryings {
  T unused;
};
struct PositionVS {
  const DrawData* d;
  NoVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->surface.mvp * glm::vec4(d->surface.vertices.positions[i], 1.0f);
    return {0.0f};
  }
};
struct DepthFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    T z = frag.gl_FragCoord.z;
    frag.color = glm::vec<4, T>(z, z, z, T(1.0f));
  }
};
struct PrimitiveFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    uint32_t id = uint32_t(frag.gl_PrimitiveID) + 1u;
    frag.color = glm::vec<4, T>(T(float(id & 0xff) / 255.0f), T(float((id >> 8) & 0xff) / 255.0f),
                                T(float((id >> 16) & 0xff) / 255.0f), T(1.0f));
  }
};
/// Adds 1 per covered fragment (additive blending, no depth test): the overdraw view.
struct CountFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(1.0f), T(0.0f), T(0.0f), T(1.0f));
  }
};

/// Whether two texture references make the same lookup (same image, sampler, coordinates).
bool sameLookup(const TextureRef& a, const TextureRef& b) {
  return a.image == b.image && a.sampler.magFilter == b.sampler.magFilter &&
         a.sampler.minFilter == b.sampler.minFilter && a.sampler.wrapS == b.sampler.wrapS &&
         a.sampler.wrapT == b.sampler.wrapT && textureCoordSet(a) == textureCoordSet(b) &&
         textureTransformMatrix(a) == textureTransformMatrix(b);
}

}  // namespace

struct SceneRenderer::Impl {
  const Scene& scene;
  RenderSettings settings;
  ResolvedCamera camera;
  // The technique's program for this frame (shaded only).
  std::unique_ptr<techniques::Program> program;
  size_t opaqueDraws = 0;  // draws in `order` before the blended ones (the background goes there)
  std::map<std::pair<int, bool>, Texture2D> textures;
  Texture2D lodFallback;  // the lod view's stand-in: 256x256 with a full chain
  // Primitives with computed attributes, by (mesh, primitive): flat normals, tangents.
  std::map<std::pair<int, int>, std::unique_ptr<Primitive>> derived;
  std::vector<DrawData> draws;
  std::vector<PipelineState> states;
  std::vector<size_t> order;  // draw order: opaque and mask first, then blend (stable)
  uint64_t triangles = 0;
  mutable SceneRenderer::TessellationTotals tessTotals;
  std::vector<std::shared_ptr<const Texture2D>> images;  // the technique's image parameters
  // Dynamic cube maps, one per draw, when the technique asked (Surface::reflection points here).
  std::vector<TextureCube> reflections;

  /// The draw's surface after tessellation (Subdivision on).
  techniques::TessellatedSurface tessellate(const DrawData& d, const PipelineState& st) const {
    const Subdivision& sub = settings.subdivision;
    techniques::Displace dom;
    if (d.displaced && settings.displacement) {
      dom.settings.height = {settings.displacement->height.get(), heightSampler()};
      dom.settings.scale = settings.displacement->scale;
      dom.settings.bias = settings.displacement->bias;
      dom.settings.keepNormals = settings.displacement->keepNormals;
    }
    dom.mvp = d.surface.mvp;
    dom.viewport = glm::vec2(float(settings.width), float(settings.height));
    TessellationState ts;
    ts.maxDepth = sub.maxDepth;
    ts.maxTriangles = sub.maxTriangles;
    ts.weld = d.weld;
    const glm::ivec2 size(settings.width, settings.height);
    if (sub.mode == Subdivision::Mode::gpu) {
      ts.tessellator = Tessellator::gpu;
      ts.innerLevel = sub.inner;
      ts.spacing = sub.spacing;
      return techniques::tessellateSurface(
          d.surface, d.prim->indices, &d.derivatives,
          Tessellation<ConstantEdgeFactor, techniques::Displace>{ts, {sub.outer}, dom}, st, size);
    }
    if (sub.mode == Subdivision::Mode::uniform) {
      ts.tessellator = Tessellator::uniform;
      ts.uniformDepth = sub.levels;
    } else {
      ts.tessellator = Tessellator::adaptive;
      dom.edgePixels = sub.pixels;
    }
    return techniques::tessellateSurface(
        d.surface, d.prim->indices, &d.derivatives,
        Tessellation<ScreenSpaceEdgeFactor, techniques::Displace>{ts, {sub.pixels}, dom}, st, size);
  }
  static tessera::Sampler heightSampler() {
    tessera::Sampler s;  // trilinear, repeat: heights tile like the textures they go with
    return s;
  }

  const Texture2D* texture(const TextureRef& ref, bool srgb) {
    if (!ref.valid()) return nullptr;
    if (size_t(ref.image) >= scene.images.size())
      throw std::runtime_error(scene.path + ": image " + std::to_string(ref.image) +
                               ": a texture refers to it, but the file has no such image");
    const Image& im = scene.images[size_t(ref.image)];
    if (im.width <= 0 || im.data.empty()) return nullptr;  // loaded without images
    srgb = srgb && !settings.linear;
    auto key = std::make_pair(ref.image, srgb);
    auto it = textures.find(key);
    if (it == textures.end()) {
      try {
        it = textures.emplace(key, toTexture(im, srgb)).first;
      } catch (const std::exception& e) {
        throw std::runtime_error(scene.path + ": image " + std::to_string(ref.image) +
                                 ": cannot be used as a texture (" + e.what() + ")");
      }
    }
    return &it->second;
  }

  techniques::MaterialTexture binding(const TextureRef& ref, bool srgb) {
    techniques::MaterialTexture b;
    b.map = {texture(ref, srgb), toSampler(ref.sampler)};
    b.uvTransform = textureTransformMatrix(ref);
    b.set = textureCoordSet(ref);
    return b;
  }

  /// The primitive a draw uses: the file's, or a copy with what glTF says to compute when the file
  /// leaves it out (flat normals without NORMAL; MikkTSpace tangents for a normal map without
  /// TANGENT). `tangentSet` < 0: no tangents needed.
  const Primitive* prepare(const DrawItem& item, bool needNormals, int tangentSet) {
    const Primitive& p = scene.meshes[size_t(item.mesh)].primitives[size_t(item.primitive)];
    const bool flat = needNormals && p.normals.empty() && !p.positions.empty();
    const bool tangents = tangentSet >= 0 && p.tangents.empty() &&
                          p.texcoords[tangentSet].size() == p.positions.size() &&
                          !p.positions.empty();
    if (!flat && !tangents) return &p;
    auto key = std::make_pair(item.mesh, item.primitive);
    auto it = derived.find(key);
    if (it != derived.end()) return it->second.get();
    auto q = std::make_unique<Primitive>(flat ? withFlatNormals(p) : p);
    if (tangents) *q = withGeneratedTangents(*q, tangentSet);
    return derived.emplace(key, std::move(q)).first->second.get();
  }
};

techniques::AlphaMode toAlphaMode(AlphaMode a) {
  return a == AlphaMode::mask    ? techniques::AlphaMode::mask
         : a == AlphaMode::blend ? techniques::AlphaMode::blend
                                 : techniques::AlphaMode::opaque;
}

SceneRenderer::SceneRenderer(const Scene& scene, const RenderSettings& settings)
    : impl_(new Impl{scene, settings, {}, {}, 0, {}, {}, {}, {}, {}, {}, 0, {}, {}, {}}) {
  Impl& m = *impl_;
  const bool shaded = settings.view == View::shaded;
  const techniques::Technique* technique = nullptr;
  if (shaded) {
    technique = techniques::findTechnique(settings.technique);
    if (!technique)
      throw SettingsError("unknown technique '" + settings.technique +
                          "' (available: " + techniques::techniqueNameList() + ")");
  }
  // The uv and depth views of a technique that shades another point than the rasterized one
  // (surface detail) are the technique's own: the point it ended on.
  if (settings.view == View::uv || settings.view == View::depth) {
    technique = techniques::findTechnique(settings.technique);
    if (technique && !technique->detailViews) technique = nullptr;
  }
  const float aspect = float(settings.width) / float(settings.height);
  m.camera = resolveCamera(scene, settings.camera, aspect, settings.convention);
  bool wantsReflections = false;
  const Environment* env = shaded ? settings.environment.get() : nullptr;
  if (technique) {
    techniques::FrameInputs frame;
    frame.view = m.camera.view;
    frame.projection = m.camera.projection;
    if (settings.camera.view && settings.camera.projection)
      frame.parameterView = settings.camera.parameterView;
    frame.eye = m.camera.eye;
    frame.orthographic = m.camera.orthographic;
    frame.convention = settings.convention;
    frame.progress = settings.preparationProgress;
    if (env) frame.environment = {&env->radiance, &env->irradiance, env->derived.get()};
    if (!shaded)
      frame.output = settings.view == View::uv ? techniques::FrameOutput::texcoord
                                               : techniques::FrameOutput::depth;
    try {
      if (technique->needs.environment == techniques::Needs::Environment::required && !env)
        throw techniques::ParameterError(technique->name + " needs an environment (--env)");
      if (technique->needs.environment == techniques::Needs::Environment::none && env)
        throw techniques::ParameterError(technique->name + " does not use an environment (--env)");
      const techniques::ParameterValues values =
          techniques::parseParameters(*technique, settings.params, env != nullptr);
      wantsReflections = !technique->needs.reflectionParameter.empty() &&
                         values.boolean(technique->needs.reflectionParameter);
      for (const techniques::Parameter& p : technique->parameters)
        if (p.type == techniques::ParameterType::image && !values.path(p.name).empty()) {
          m.images.push_back(loadImageParameter(values.path(p.name)));
          frame.images[p.name] = m.images.back().get();
        }
      m.program = technique->create(values, frame);
    } catch (const techniques::ParameterError& e) {
      throw SettingsError(std::string("--param ") + e.what());
    }
  }
  const glm::mat4 viewProj = m.camera.projection * m.camera.view;
  {
    std::vector<uint8_t> grey(256 * 256 * 4, 128);
    m.lodFallback = Texture2D::fromPixels(256, 256, 4, 1, grey.data(), false);
  }
  static const Material defaultMaterial;
  for (const DrawItem& item : scene.draws) {
    const Primitive& prim = scene.meshes[size_t(item.mesh)].primitives[size_t(item.primitive)];
    const Material* mat =
        prim.material >= 0 ? &scene.materials[size_t(prim.material)] : &defaultMaterial;
    DrawData d;
    {
      const Mesh& mesh = scene.meshes[size_t(item.mesh)];
      const std::string meshName = mesh.name.empty() ? std::to_string(item.mesh) : mesh.name;
      d.label = "mesh \"" + meshName + "\" primitive " + std::to_string(item.primitive);
      const std::string& nodeName = scene.nodes[size_t(item.node)].name;
      if (!nodeName.empty()) d.label += ", node \"" + nodeName + "\"";
      if (prim.material >= 0 && !mat->name.empty()) d.label += ", material \"" + mat->name + "\"";
    }
    techniques::Surface& sf = d.surface;
    techniques::Material& mt = sf.material;
    sf.mvp = viewProj * item.world;
    sf.world = item.world;
    sf.model = glm::mat3(item.world);
    sf.normalMatrix = glm::transpose(glm::inverse(sf.model));
    mt.baseColorFactor = mat->baseColorFactor;
    mt.alphaMode = toAlphaMode(mat->alphaMode);
    mt.alphaCutoff = mat->alphaCutoff;
    mt.baseColor = m.binding(mat->baseColorTexture, true);
    if (shaded) {
      mt.normal = m.binding(mat->normalTexture, false);
      mt.normalScale = mat->normalTexture.scale;
      mt.emissive = m.binding(mat->emissiveTexture, true);
      mt.emissiveFactor = mat->emissiveFactor * mat->emissiveStrength;
    }
    if (env) {
      mt.metallicRoughness = m.binding(mat->metallicRoughnessTexture, false);
      mt.occlusion = m.binding(mat->occlusionTexture, false);
      mt.metallic = mat->metallicFactor;
      mt.roughness = mat->roughnessFactor;
      mt.occlusionStrength = mat->occlusionTexture.scale;
      mt.occlusionInMetallicRoughness =
          mt.metallicRoughness && mt.occlusion &&
          sameLookup(mat->metallicRoughnessTexture, mat->occlusionTexture);
    }
    const bool needNormals = (technique && technique->needs.normals) ||
                             settings.view == View::normal || settings.view == View::wireframe;
    const bool needTangents = shaded && technique->needs.tangents && mt.normal;
    d.prim = m.prepare(item, needNormals, needTangents ? mt.normal.set : -1);
    sf.vertices = vertexInputs(*d.prim);
    if (settings.subdivision.mode != Subdivision::Mode::off) {
      d.weld = weldPositions(d.prim->positions);
      // Displacement needs the file's own normals and TEXCOORD_0 (glTF's flat normals would
      // move the faces apart).
      d.displaced = settings.displacement && !prim.normals.empty() &&
                    prim.texcoords[0].size() == prim.positions.size() && !prim.positions.empty();
      if (d.displaced)
        d.derivatives = techniques::surfaceDerivatives(d.prim->positions, d.prim->texcoords[0],
                                                       d.prim->indices);
    }
    // A normal map needs a tangent frame: without one (no texture coordinates to make it from),
    // the draw is shaded with its vertex normals.
    if (mt.normal && d.prim->tangents.size() != d.prim->positions.size())
      mt.normal.map.image = nullptr;
    m.draws.push_back(std::move(d));

    PipelineState st;
    st.convention = settings.convention;
    st.raster.cullMode = settings.cull.value_or(mat->doubleSided ? CullMode::none : CullMode::back);
    // A mirroring node and a mirroring view (a cube face's) each swap the winding.
    const bool mirrored = item.mirrored != (glm::determinant(glm::mat3(m.camera.view)) < 0.0f);
    st.raster.frontFace = mirrored ? FrontFace::clockwise : FrontFace::counterClockwise;
    st.depth = {true, true, CompareOp::less};
    if (settings.view == View::overdraw) {
      st.depth = {false, false, CompareOp::always};
      st.blend.enable = true;
      st.blend.srcColorFactor = st.blend.dstColorFactor = BlendFactor::one;
      st.blend.srcAlphaFactor = BlendFactor::one;
      st.blend.dstAlphaFactor = BlendFactor::zero;
    } else if (shaded && mat->alphaMode == AlphaMode::blend) {
      st.depth.writeEnable = false;
      st.blend.enable = true;
      st.blend.srcColorFactor = BlendFactor::srcAlpha;
      st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
      st.blend.srcAlphaFactor = BlendFactor::one;
      st.blend.dstAlphaFactor = BlendFactor::oneMinusSrcAlpha;
    }
    m.states.push_back(st);
    m.triangles += prim.indices.size() / 3;
  }
  for (size_t pass = 0; pass < 2; ++pass)
    for (size_t i = 0; i < m.draws.size(); ++i) {
      if (settings.hiddenDraw && i == *settings.hiddenDraw) continue;
      const bool blend =
          shaded && m.draws[i].surface.material.alphaMode == techniques::AlphaMode::blend;
      if (blend == (pass == 1)) m.order.push_back(i);
      if (pass == 0) m.opaqueDraws = m.order.size();
    }
  // Each draw's dynamic cube map: the scene without that draw, seen from the centre of its world
  // bounds (dynamic_cube.h), shaded as the frame would be without the technique that asked (pbr
  // with an environment, lit without): one bounce, never a mirror inside a mirror.
  if (wantsReflections) {
    const float radius = std::max(glm::length(scene.boundsMax - scene.boundsMin) * 0.5f, 1e-4f);
    RenderSettings capture = settings;
    capture.technique = settings.environment ? "pbr" : "lit";
    capture.params.clear();
    capture.preparationProgress = {};
    m.reflections.resize(m.draws.size());
    for (size_t i = 0; i < m.draws.size(); ++i) {
      const techniques::Surface& sf = m.draws[i].surface;
      glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
      for (const glm::vec3& p : sf.vertices.positions) {
        const glm::vec3 w = glm::vec3(sf.world * glm::vec4(p, 1.0f));
        lo = glm::min(lo, w), hi = glm::max(hi, w);
      }
      if (sf.vertices.positions.empty()) continue;
      capture.hiddenDraw = i;
      m.reflections[i] = renderCubeMap(
          scene, capture,
          CubeCapture{(lo + hi) * 0.5f, 256, radius * 1e-3f, radius * 20.0f, m.camera.view});
      m.draws[i].surface.reflection = &m.reflections[i];
    }
  }
}

SceneRenderer::~SceneRenderer() = default;

Format SceneRenderer::targetFormat() const {
  switch (impl_->settings.view) {
    case View::shaded:
    case View::overdraw:
      return Format::rgba32Float;
    case View::basecolor:
      return impl_->settings.linear ? Format::rgba8Unorm : Format::rgba8Srgb;
    default:
      return Format::rgba8Unorm;
  }
}

const ResolvedCamera& SceneRenderer::camera() const { return impl_->camera; }

std::vector<SceneRenderer::PreparedDraw> SceneRenderer::preparedDraws() const {
  const Impl& m = *impl_;
  std::vector<PreparedDraw> r;
  for (size_t i : m.order)
    r.push_back({&m.draws[i].surface, &m.states[i], m.draws[i].prim->indices});
  return r;
}

const Texture2D& SceneRenderer::lodFallback() const { return impl_->lodFallback; }

glm::vec4 SceneRenderer::clearColor() const {
  const View view = impl_->settings.view;
  if (view == View::primitive || view == View::overdraw) return glm::vec4(0.0f);
  return view == View::shaded ? glm::vec4(0.05f, 0.05f, 0.06f, 1.0f) : glm::vec4(0, 0, 0, 1);
}
uint64_t SceneRenderer::triangleCount() const { return impl_->triangles; }
const SceneRenderer::TessellationTotals& SceneRenderer::lastTessellation() const {
  return impl_->tessTotals;
}

techniques::GlslBindings SceneRenderer::glslBindings(const PreparedDraw& d) const {
  if (!impl_->program) return {};
  DrawCall call;
  call.state = *d.state;
  call.vertexCount = uint32_t(d.surface->vertices.positions.size());
  call.indexType = IndexType::u32;
  call.indices = d.indices.data();
  call.indexCount = uint32_t(d.indices.size());
  return impl_->program->glslBindings(call, *d.surface);
}

std::vector<std::string> SceneRenderer::drawLabels() const {
  const Impl& m = *impl_;
  std::vector<std::string> r;
  for (size_t k = 0; k < m.order.size(); ++k) {
    if (m.program && m.program->hasBackground() && k == m.opaqueDraws) r.push_back("background");
    r.push_back(m.draws[m.order[k]].label);
  }
  if (m.program && m.program->hasBackground() && m.opaqueDraws == m.order.size())
    r.push_back("background");
  if (m.settings.view == View::wireframe) r.push_back("wireframe overlay (the edges, untraced)");
  return r;
}

DrawStats SceneRenderer::render(ColorTarget& color, DepthTarget& depth, const Progress& progress,
                                PixelTrace* trace) const {
  const Impl& m = *impl_;
  const View view = m.settings.view;
  // The frame is one render pass (raster/render_pass.h): every draw is set up and binned as it
  // comes, then each tile is done once for all of them. A traced frame draws each draw at once
  // instead (the trace follows the pixel draw by draw), and so does the wireframe view, whose
  // edges are drawn into the attachments between the draws and the background. The tiles run the
  // same code either way: the same bytes.
  std::optional<RenderPass> pass;
  Framebuffer fb{&color, &depth};
  if (m.settings.renderPass && !trace && view != View::wireframe) {
    pass.emplace(fb, clearColor(), 1.0f);
    fb = pass->framebuffer();
  } else {
    color.clear(clearColor());
    depth.clear(1.0f);
  }
  // What the recorded draws' functors point at, kept until the pass ends.
  std::deque<techniques::TessellatedSurface> generatedKept;
  std::deque<DrawData> tessellatedKept;
  DrawStats total;
  size_t done = 0;
  const bool background = m.program && m.program->hasBackground();
  const size_t steps = m.order.size() + (background ? 1 : 0) + (pass ? 1 : 0);  // + the tiles
  uint32_t drawIndex = 0;  // the trace's: draws and the background in the order they are made
  auto drawBackground = [&] {
    if (trace) {
      trace->drawIndex = drawIndex;
      total += m.program->drawBackgroundTraced(fb, *trace);
    } else {
      total += m.program->drawBackground(fb);
    }
    ++drawIndex;
    if (progress) progress(++done, steps);
  };
  const bool tessellated = m.settings.subdivision.mode != Subdivision::Mode::off;
  m.tessTotals = {};
  // The wireframe view's edges: every draw's rasterized triangles, drawn over the frame at the end.
  std::vector<WireframeMesh> wires;
  for (size_t k = 0; k < m.order.size(); ++k) {
    if (background && k == m.opaqueDraws) drawBackground();
    const size_t i = m.order[k];
    const DrawData& file = m.draws[i];
    DrawCall call;
    call.state = m.states[i];
    // Tessellation replaces the draw's vertices and triangles by the generated ones.
    const DrawData* dp = &file;
    std::span<const uint32_t> indices = file.prim->indices;
    m.tessTotals.inputTriangles += indices.size() / 3;
    if (tessellated) {
      const auto t0 = std::chrono::steady_clock::now();
      techniques::TessellatedSurface& generated =
          generatedKept.emplace_back(m.tessellate(file, call.state));
      m.tessTotals.milliseconds +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (generated.stats.capped) ++m.tessTotals.cappedDraws;
      DrawData& tessellatedDraw = tessellatedKept.emplace_back();
      tessellatedDraw.prim = file.prim;
      tessellatedDraw.surface = generated.surface;
      tessellatedDraw.surface.reflection = file.surface.reflection;
      dp = &tessellatedDraw;
      indices = generated.indices;
      call.primitiveIds = generated.primitiveIds.data();
    }
    m.tessTotals.triangles += indices.size() / 3;
    const DrawData& d = *dp;
    call.vertexCount = uint32_t(d.surface.vertices.positions.size());
    call.indexType = IndexType::u32;
    call.indices = indices.data();
    call.indexCount = uint32_t(indices.size());
    if (view == View::wireframe) {
      WireframeMesh w;
      w.clip.resize(d.surface.vertices.positions.size());
      for (size_t v = 0; v < w.clip.size(); ++v)
        w.clip[v] = d.surface.mvp * glm::vec4(d.surface.vertices.positions[v], 1.0f);
      w.indices.assign(indices.begin(), indices.end());
      wires.push_back(std::move(w));
    }
    DrawStats s;
    if (trace) trace->drawIndex = drawIndex;
    ++drawIndex;
    // Every draw goes through drawTraceable or the program's drawTraced when tracing: the same
    // functors and pipeline as the untraced frame.
    auto program = [&] {
      return trace ? m.program->drawTraced(call, fb, d.surface, *trace)
                   : m.program->draw(call, fb, d.surface);
    };
    switch (view) {
      case View::basecolor:
        if (d.surface.vertices.colors.empty()) {
          s = drawTraceable(call, fb, BaseUvVS{&d}, BaseColorNoVertexColorFS{&d}, trace);
        } else {
          s = drawTraceable(call, fb, BaseVS{&d}, BaseColorFS{&d}, trace);
        }
        break;
      case View::lod:
        s = drawTraceable(call, fb, BaseVS{&d}, LodFS{&d, &m.lodFallback}, trace);
        break;
      case View::uv:
        s = m.program ? program() : drawTraceable(call, fb, UvVS{&d}, UvFS{}, trace);
        break;
      case View::normal:
      case View::wireframe:
        s = drawTraceable(call, fb, NormalVS{&d}, NormalFS{}, trace);
        break;
      case View::depth:
        s = m.program ? program() : drawTraceable(call, fb, PositionVS{&d}, DepthFS{}, trace);
        break;
      case View::primitive:
        s = drawTraceable(call, fb, PositionVS{&d}, PrimitiveFS{}, trace);
        break;
      case View::overdraw:
        s = drawTraceable(call, fb, PositionVS{&d}, CountFS{}, trace);
        break;
      case View::shaded:
        s = program();
        break;
    }
    total += s;
    if (progress) progress(++done, steps);
  }
  if (view == View::wireframe && trace) {
    // The edges are drawn by wireframe.h's line rasterizer, not through draw(): said, not traced.
    if (background && m.opaqueDraws == m.order.size()) ++drawIndex;
    trace->untracedDraws.push_back(drawIndex);
  }
  if (view == View::wireframe)
    for (const WireframeMesh& w : wires)
      drawWireframe(color, depth, w, m.settings.convention, glm::vec4(1.0f));
  if (background && m.opaqueDraws == m.order.size()) drawBackground();
  if (pass) {
    total += pass->end();
    if (progress) progress(++done, steps);
  }
  return total;
}

}  // namespace tessera::scene
