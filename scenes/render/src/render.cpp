#include "tessera/scenes/render.h"

#include <cmath>
#include <map>
#include <stdexcept>

#include "tessera/shading/exactmath.h"
#include "tessera/shading/glsl.h"

namespace tessera::scene {

std::optional<View> parseView(const std::string& n) {
  static const std::map<std::string, View> names = {
      {"uv", View::uv},         {"normal", View::normal},       {"depth", View::depth},
      {"primitive", View::primitive}, {"lod", View::lod},       {"basecolor", View::basecolor},
      {"overdraw", View::overdraw},
  };
  auto it = names.find(n);
  if (it == names.end()) return std::nullopt;
  return it->second;
}

const char* viewName(View v) {
  switch (v) {
    case View::shaded: return "shaded";
    case View::uv: return "uv";
    case View::normal: return "normal";
    case View::depth: return "depth";
    case View::primitive: return "primitive";
    case View::lod: return "lod";
    case View::basecolor: return "basecolor";
    case View::overdraw: return "overdraw";
  }
  return "?";
}

tessera::Sampler toSampler(const scene::Sampler& g) {
  tessera::Sampler s;
  s.magFilter = g.magFilter == 9728 ? Filter::nearest : Filter::linear;
  switch (g.minFilter) {
    case 9728: s.minFilter = Filter::nearest; s.mipmapMode = MipmapMode::none; break;
    case 9729: s.minFilter = Filter::linear; s.mipmapMode = MipmapMode::none; break;
    case 9984: s.minFilter = Filter::nearest; s.mipmapMode = MipmapMode::nearest; break;
    case 9985: s.minFilter = Filter::linear; s.mipmapMode = MipmapMode::nearest; break;
    case 9986: s.minFilter = Filter::nearest; s.mipmapMode = MipmapMode::linear; break;
    default: s.minFilter = Filter::linear; s.mipmapMode = MipmapMode::linear; break;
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
  if (im.channels >= 3) {
    return Texture2D::fromPixels(im.width, im.height, im.channels, bytes, im.data.data(), srgb);
  }
  // Luminance (and alpha): replicate into RGB.
  const size_t n = size_t(im.width) * size_t(im.height);
  std::vector<uint8_t> rgba(n * 4 * size_t(bytes));
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* src = im.data.data() + i * size_t(im.channels) * size_t(bytes);
    uint8_t* dst = rgba.data() + i * 4 * size_t(bytes);
    for (int c = 0; c < 3; ++c) std::memcpy(dst + c * bytes, src, size_t(bytes));
    if (im.channels == 2) {
      std::memcpy(dst + 3 * bytes, src + bytes, size_t(bytes));
    } else if (bytes == 1) {
      dst[3] = 255;
    } else if (bytes == 2) {
      uint16_t one = 65535;
      std::memcpy(dst + 6, &one, 2);
    } else {
      float one = 1.0f;
      std::memcpy(dst + 12, &one, 4);
    }
  }
  return Texture2D::fromPixels(im.width, im.height, 4, bytes, rgba.data(), srgb);
}

glm::vec4 overdrawColor(float count) {
  static const glm::vec4 ramp[9] = {
      {0, 0, 0, 1}, {0, 0, 1, 1}, {0, 1, 1, 1},   {0, 1, 0, 1}, {1, 1, 0, 1},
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

// --- Shaders ---------------------------------------------------------------------------------------

struct DrawData {
  const Primitive* prim;
  glm::mat4 mvp, model;
  glm::mat3 normalMatrix;
  glm::mat3 baseUv;  // base colour texture transform
  int baseSet;
  const Texture2D* base = nullptr;
  tessera::Sampler baseSampler;
  const Texture2D* emissive = nullptr;
  tessera::Sampler emissiveSampler;
  glm::mat3 emissiveUv;
  int emissiveSet = 0;
  glm::vec4 baseFactor;
  glm::vec3 emissiveFactor;
  const Material* material;
};

inline glm::vec2 uvOf(const Primitive& p, int set, uint32_t i) {
  const auto& t = p.texcoords[set];
  return i < t.size() ? t[i] : glm::vec2(0.0f);
}
inline glm::vec4 colorOf(const Primitive& p, uint32_t i) {
  return i < p.colors.size() ? p.colors[i] : glm::vec4(1.0f);
}

template <class T>
struct BaseVaryings {
  glm::vec<2, T> uv;
  glm::vec<4, T> color;
};
struct BaseVS {
  const DrawData* d;
  BaseVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    pos = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    glm::vec3 uv = d->baseUv * glm::vec3(uvOf(*d->prim, d->baseSet, i), 1.0f);
    return {glm::vec2(uv), colorOf(*d->prim, i)};
  }
};
struct BaseColorFS {
  const DrawData* d;
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    glm::vec<4, T> c(T(d->baseFactor.x), T(d->baseFactor.y), T(d->baseFactor.z), T(1.0f));
    if (d->base) c = c * texture(*d->base, d->baseSampler, in.uv);
    c = c * in.color;
    frag.color = glm::vec<4, T>(c.x, c.y, c.z, T(1.0f));
  }
};
struct LodFS {
  const DrawData* d;
  const Texture2D* fallback;
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    const Texture2D& t = d->base ? *d->base : *fallback;
    tessera::Sampler s = d->base ? d->baseSampler : tessera::Sampler{};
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
  UvVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    pos = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    return {uvOf(*d->prim, 0, i)};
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
  NormalVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    pos = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    glm::vec3 n = i < d->prim->normals.size() ? d->normalMatrix * d->prim->normals[i] : glm::vec3(0.0f);
    return {n};
  }
};
struct NormalFS {
  template <class T>
  void operator()(const NormalVaryings<T>& in, Fragment<T>& frag) const {
    T len2 = dot(in.n, in.n);
    // A missing normal (zero vector) shows as mid grey rather than NaN.
    T inv = select(len2 > T(0.0f), inversesqrt(len2), T(0.0f));
    glm::vec<3, T> n = in.n * inv * T(0.5f) + glm::vec<3, T>(T(0.5f));
    frag.color = glm::vec<4, T>(n, T(1.0f));
  }
};

template <class T>
struct NoVaryings {
  T unused;
};
struct PositionVS {
  const DrawData* d;
  NoVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    pos = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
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
struct CountFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(1.0f), T(0.0f), T(0.0f), T(1.0f));
  }
};

template <class T>
struct LitVaryings {
  glm::vec<3, T> worldPos;
  glm::vec<3, T> n;
  glm::vec<2, T> uv;
  glm::vec<2, T> emissiveUv;
  glm::vec<4, T> color;
};
struct LitVS {
  const DrawData* d;
  LitVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    glm::vec4 p(d->prim->positions[i], 1.0f);
    pos = d->mvp * p;
    glm::vec3 n = i < d->prim->normals.size() ? d->normalMatrix * d->prim->normals[i] : glm::vec3(0.0f);
    glm::vec3 uv = d->baseUv * glm::vec3(uvOf(*d->prim, d->baseSet, i), 1.0f);
    glm::vec3 euv = d->emissiveUv * glm::vec3(uvOf(*d->prim, d->emissiveSet, i), 1.0f);
    return {glm::vec3(d->model * p), n, glm::vec2(uv), glm::vec2(euv), colorOf(*d->prim, i)};
  }
};
/// The default technique: Lambert under a headlight plus a little ambient, emissive on top.
/// Alpha-masked materials discard below the cutoff.
struct LitFS {
  const DrawData* d;
  glm::vec3 eye;
  static constexpr bool discards = true;
  template <class T>
  void operator()(const LitVaryings<T>& in, Fragment<T>& frag) const {
    glm::vec<4, T> base(T(d->baseFactor.x), T(d->baseFactor.y), T(d->baseFactor.z),
                        T(d->baseFactor.w));
    if (d->base) base = base * texture(*d->base, d->baseSampler, in.uv);
    base = base * in.color;
    if (d->material && d->material->alphaMode == AlphaMode::mask) {
      frag.discard(base.w < T(d->material->alphaCutoff));
    }
    glm::vec<3, T> toEye = glm::vec<3, T>(T(eye.x), T(eye.y), T(eye.z)) - in.worldPos;
    glm::vec<3, T> l = toEye * inversesqrt(max(dot(toEye, toEye), T(1e-20f)));
    T len2 = dot(in.n, in.n);
    glm::vec<3, T> n = in.n * inversesqrt(max(len2, T(1e-20f)));
    // Two-sided lighting for double-sided materials (the back face sees the flipped normal).
    T ndl = abs(dot(n, l));
    ndl = select(len2 > T(0.0f), ndl, T(1.0f));
    T light = T(0.15f) + T(0.85f) * ndl;
    glm::vec<3, T> c = glm::vec<3, T>(base) * light;
    glm::vec<3, T> e(T(d->emissiveFactor.x), T(d->emissiveFactor.y), T(d->emissiveFactor.z));
    if (d->emissive) e = e * glm::vec<3, T>(texture(*d->emissive, d->emissiveSampler, in.emissiveUv));
    c = c + e;
    T alpha = d->material && d->material->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = glm::vec<4, T>(c, alpha);
  }
};

}  // namespace

struct SceneRenderer::Impl {
  const Scene& scene;
  RenderSettings settings;
  ResolvedCamera camera;
  std::map<std::pair<int, bool>, Texture2D> textures;
  Texture2D lodFallback;  // the lod view's stand-in: 256x256 with a full chain
  std::vector<DrawData> draws;
  std::vector<PipelineState> states;
  std::vector<size_t> order;  // draw order: opaque and mask first, then blend (stable)
  uint64_t triangles = 0;

  const Texture2D* texture(const TextureRef& ref, bool srgb) {
    if (!ref.valid()) return nullptr;
    if (size_t(ref.image) >= scene.images.size())
      throw std::runtime_error(scene.path + ": texture refers to missing image " + std::to_string(ref.image));
    const Image& im = scene.images[size_t(ref.image)];
    if (im.width <= 0 || im.data.empty()) return nullptr;  // loaded without images
    srgb = srgb && !settings.linear;
    auto key = std::make_pair(ref.image, srgb);
    auto it = textures.find(key);
    if (it == textures.end()) it = textures.emplace(key, toTexture(im, srgb)).first;
    return &it->second;
  }
};

SceneRenderer::SceneRenderer(const Scene& scene, const RenderSettings& settings)
    : impl_(new Impl{scene, settings, {}, {}, {}, {}, {}, {}, 0}) {
  Impl& m = *impl_;
  if (settings.view == View::shaded && settings.technique != "lit") {
    throw std::invalid_argument("unknown technique '" + settings.technique + "' (available: lit)");
  }
  const float aspect = float(settings.width) / float(settings.height);
  m.camera = resolveCamera(scene, settings.camera, aspect, settings.convention);
  const glm::mat4 viewProj = m.camera.projection * m.camera.view;
  {
    std::vector<uint8_t> grey(256 * 256 * 4, 128);
    m.lodFallback = Texture2D::fromPixels(256, 256, 4, 1, grey.data(), false);
  }
  static const Material defaultMaterial;
  for (const DrawItem& item : scene.draws) {
    const Primitive& prim = scene.meshes[size_t(item.mesh)].primitives[size_t(item.primitive)];
    const Material* mat = prim.material >= 0 ? &scene.materials[size_t(prim.material)] : &defaultMaterial;
    DrawData d;
    d.prim = &prim;
    d.model = item.world;
    d.mvp = viewProj * item.world;
    d.normalMatrix = glm::transpose(glm::inverse(glm::mat3(item.world)));
    d.material = mat;
    d.baseFactor = mat->baseColorFactor;
    d.base = m.texture(mat->baseColorTexture, true);
    d.baseSampler = toSampler(mat->baseColorTexture.sampler);
    d.baseUv = textureTransformMatrix(mat->baseColorTexture);
    d.baseSet = textureCoordSet(mat->baseColorTexture);
    d.emissiveFactor = mat->emissiveFactor * mat->emissiveStrength;
    d.emissive = m.texture(mat->emissiveTexture, true);
    d.emissiveSampler = toSampler(mat->emissiveTexture.sampler);
    d.emissiveUv = textureTransformMatrix(mat->emissiveTexture);
    d.emissiveSet = textureCoordSet(mat->emissiveTexture);
    m.draws.push_back(d);

    PipelineState st;
    st.convention = settings.convention;
    st.raster.cullMode = settings.cull.value_or(mat->doubleSided ? CullMode::none : CullMode::back);
    st.raster.frontFace = item.mirrored ? FrontFace::clockwise : FrontFace::counterClockwise;
    st.depth = {true, true, CompareOp::less};
    if (settings.view == View::overdraw) {
      st.depth = {false, false, CompareOp::always};
      st.blend.enable = true;
      st.blend.srcColorFactor = st.blend.dstColorFactor = BlendFactor::one;
      st.blend.srcAlphaFactor = BlendFactor::one;
      st.blend.dstAlphaFactor = BlendFactor::zero;
    } else if (settings.view == View::shaded && mat->alphaMode == AlphaMode::blend) {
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
      bool blend = settings.view == View::shaded && m.draws[i].material->alphaMode == AlphaMode::blend;
      if (blend == (pass == 1)) m.order.push_back(i);
    }
}

SceneRenderer::~SceneRenderer() = default;

Format SceneRenderer::targetFormat() const {
  switch (impl_->settings.view) {
    case View::shaded:
    case View::overdraw: return Format::rgba32Float;
    case View::basecolor: return impl_->settings.linear ? Format::rgba8Unorm : Format::rgba8Srgb;
    default: return Format::rgba8Unorm;
  }
}

const ResolvedCamera& SceneRenderer::camera() const { return impl_->camera; }
uint64_t SceneRenderer::triangleCount() const { return impl_->triangles; }

DrawStats SceneRenderer::render(ColorTarget& color, DepthTarget& depth) const {
  const Impl& m = *impl_;
  const View view = m.settings.view;
  color.clear(view == View::shaded ? glm::vec4(0.05f, 0.05f, 0.06f, 1.0f) : glm::vec4(0, 0, 0, 1));
  if (view == View::primitive || view == View::overdraw) color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  Framebuffer fb{&color, &depth};
  DrawStats total;
  for (size_t i : m.order) {
    const DrawData& d = m.draws[i];
    DrawCall call;
    call.state = m.states[i];
    call.vertexCount = uint32_t(d.prim->positions.size());
    call.indexType = IndexType::u32;
    call.indices = d.prim->indices.data();
    call.indexCount = uint32_t(d.prim->indices.size());
    DrawStats s;
    switch (view) {
      case View::basecolor: s = draw(call, fb, BaseVS{&d}, BaseColorFS{&d}); break;
      case View::lod: s = draw(call, fb, BaseVS{&d}, LodFS{&d, &m.lodFallback}); break;
      case View::uv: s = draw(call, fb, UvVS{&d}, UvFS{}); break;
      case View::normal: s = draw(call, fb, NormalVS{&d}, NormalFS{}); break;
      case View::depth: s = draw(call, fb, PositionVS{&d}, DepthFS{}); break;
      case View::primitive: s = draw(call, fb, PositionVS{&d}, PrimitiveFS{}); break;
      case View::overdraw: s = draw(call, fb, PositionVS{&d}, CountFS{}); break;
      case View::shaded: s = draw(call, fb, LitVS{&d}, LitFS{&d, m.camera.eye}); break;
    }
    total += s;
  }
  return total;
}

}  // namespace tessera::scene
