#include "tessera/scenes/render.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>

#include "tessera/scenes/environment.h"
#include "tessera/scenes/tangents.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/texture_cube.h"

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
  }
  return "?";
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

const std::vector<std::string>& techniqueNames() {
  static const std::vector<std::string> names = {"lit"};
  return names;
}

namespace {

// --- Per-draw constants: what a shader would have as uniforms ------------------------------------

/// A texture as a material binds it: the texture (null: none), its sampler, and which coordinates
/// it reads (TEXCOORD set and KHR_texture_transform).
struct Binding {
  const Texture2D* texture = nullptr;
  tessera::Sampler sampler;
  glm::mat3 uvTransform{1.0f};
  int set = 0;
};

struct DrawData {
  const Primitive* prim = nullptr;  // the file's, or one with computed normals / tangents
  glm::mat4 mvp{1.0f};
  glm::mat4 world{1.0f};         // object to world space (positions)
  glm::mat3 model{1.0f};         // moves directions on the surface (tangents)
  glm::mat3 normalMatrix{1.0f};  // inverse transpose of `model`: moves normals
  Binding base, normal, emissive;
  Binding metalRough, occlusion;       // only with an environment
  bool occlusionInMetalRough = false;  // one lookup serves both (an ORM texture)
  float metallic = 1.0f, roughness = 1.0f, occlusionStrength = 1.0f;
  glm::vec4 baseFactor{1.0f};
  glm::vec3 emissiveFactor{0.0f};
  float normalScale = 1.0f;
  AlphaMode alphaMode = AlphaMode::opaque;
  float alphaCutoff = 0.5f;
};

/// The lit technique's light: a direction towards it (world space, unit) and the ambient term.
struct Lighting {
  glm::vec3 toLight{0.0f, 0.0f, 1.0f};
  float ambient = 0.15f;
};

/// The lit technique's image-based light (with an environment): the cubes, their sampler, and
/// where the viewer is (the eye for perspective cameras; a constant direction for orthographic).
struct EnvLighting {
  const Environment* env = nullptr;
  CubeSampler sampler;    // trilinear, seamless
  float maxLevel = 0.0f;  // the radiance cube's last mip level
  glm::vec3 eye{0.0f};
  bool orthographic = false;
  glm::vec3 towardsViewer{0.0f, 0.0f, 1.0f};  // world space, orthographic cameras
};

inline glm::vec2 uvOf(const Primitive& p, int set, uint32_t i) {
  const auto& t = p.texcoords[set];
  return i < t.size() ? t[i] : glm::vec2(0.0f);
}
inline glm::vec2 uvOf(const Primitive& p, const Binding& b, uint32_t i) {
  return glm::vec2(b.uvTransform * glm::vec3(uvOf(p, b.set, i), 1.0f));
}
inline glm::vec4 colorOf(const Primitive& p, uint32_t i) {
  return i < p.colors.size() ? p.colors[i] : glm::vec4(1.0f);
}
inline glm::vec3 normalOf(const DrawData& d, uint32_t i) {
  return i < d.prim->normals.size() ? d.normalMatrix * d.prim->normals[i] : glm::vec3(0.0f);
}

template <class T>
glm::vec<3, T> splat(glm::vec3 v) {
  return {T(v.x), T(v.y), T(v.z)};
}
template <class T>
glm::vec<4, T> splat(glm::vec4 v) {
  return {T(v.x), T(v.y), T(v.z), T(v.w)};
}
/// normalize() that maps a zero vector (a missing or degenerate normal) to zero instead of NaN.
template <class T>
glm::vec<3, T> safeNormalize(const glm::vec<3, T>& v) {
  return v * inversesqrt(max(dot(v, v), T(1e-30f)));
}

// --- Views
// ------------------------------------------------------------------------------------------

template <class T>
struct BaseVaryings {
  glm::vec<2, T> uv;
  glm::vec<4, T> color;
};
struct BaseVS {
  const DrawData* d;
  BaseVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    return {uvOf(*d->prim, d->base, i), colorOf(*d->prim, i)};
  }
};
struct BaseColorFS {
  const DrawData* d;
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    glm::vec<4, T> c(T(d->baseFactor.x), T(d->baseFactor.y), T(d->baseFactor.z), T(1.0f));
    if (d->base.texture) c = c * texture(*d->base.texture, d->base.sampler, in.uv);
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
    gl_Position = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    return {uvOf(*d->prim, d->base, i)};
  }
};
struct BaseColorNoVertexColorFS {
  const DrawData* d;
  template <class T>
  void operator()(const UvOnlyVaryings<T>& in, Fragment<T>& frag) const {
    glm::vec<4, T> c(T(d->baseFactor.x), T(d->baseFactor.y), T(d->baseFactor.z), T(1.0f));
    if (d->base.texture) c = c * texture(*d->base.texture, d->base.sampler, in.uv);
    frag.color = glm::vec<4, T>(c.x, c.y, c.z, T(1.0f));
  }
};
struct LodFS {
  const DrawData* d;
  const Texture2D* fallback;  // 256x256, full chain, LINEAR_MIPMAP_LINEAR
  template <class T>
  void operator()(const BaseVaryings<T>& in, Fragment<T>& frag) const {
    const Texture2D& t = d->base.texture ? *d->base.texture : *fallback;
    const tessera::Sampler s = d->base.texture ? d->base.sampler : tessera::Sampler{};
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
    gl_Position = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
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
  NormalVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
    return {normalOf(*d, i)};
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
    gl_Position = d->mvp * glm::vec4(d->prim->positions[i], 1.0f);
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

// --- The "lit" technique -------------------------------------------------------------------------
//
// Lambert's cosine law under one directional light plus a constant ambient term, emissive added on
// top: the plainest shading that shows geometry, textures and normal maps. Normal mapping is glTF's
// (glTF 2.0, 3.9.3 and the TANGENT attribute's definition): the tangent-space normal
// n_ts = texture(normalTexture).rgb * 2 - 1 with x and y scaled by normalTexture.scale, in the
// frame (tangent, bitangent = cross(normal, tangent) * tangent.w, normal), +Y green.

template <class T>
struct LitVaryings {
  glm::vec<3, T> normal, tangent, bitangent;  // world space, interpolated (not unit)
  glm::vec<2, T> baseUv, normalUv, emissiveUv;
  glm::vec<4, T> color;
};
struct LitVS {
  const DrawData* d;
  LitVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    const Primitive& p = *d->prim;
    gl_Position = d->mvp * glm::vec4(p.positions[i], 1.0f);
    LitVaryings<float> out{};
    out.normal = normalOf(*d, i);
    if (i < p.tangents.size() && i < p.normals.size()) {
      // Tangent and bitangent are directions along the surface, so the model matrix moves them
      // (normals take its inverse transpose). The bitangent is formed in object space, where the
      // file defines it; formed in world space it would flip under a mirroring node transform.
      const glm::vec3 t(p.tangents[i]);
      out.tangent = d->model * t;
      out.bitangent = d->model * (glm::cross(p.normals[i], t) * p.tangents[i].w);
    }
    out.baseUv = uvOf(p, d->base, i);
    out.normalUv = uvOf(p, d->normal, i);
    out.emissiveUv = uvOf(p, d->emissive, i);
    out.color = colorOf(p, i);
    return out;
  }
};
// The parts of the lit shading that do not depend on the light, shared by both variants.
template <class T, class In>
glm::vec<4, T> litBaseColor(const DrawData& d, const In& in) {
  glm::vec<4, T> base = splat<T>(d.baseFactor);
  if (d.base.texture) base = base * texture(*d.base.texture, d.base.sampler, in.baseUv);
  return base * in.color;
}
/// The shading normal: interpolated, reversed on back faces, then normal-mapped.
template <class T, class In>
glm::vec<3, T> litNormal(const DrawData& d, const In& in, bool frontFacing) {
  using vec3 = glm::vec<3, T>;
  // Back faces (of double-sided materials) see the reversed normal and tangent frame.
  const T facing = T(frontFacing ? 1.0f : -1.0f);
  vec3 n = safeNormalize(in.normal) * facing;
  if (d.normal.texture) {
    vec3 m = vec3(texture(*d.normal.texture, d.normal.sampler, in.normalUv)) * T(2.0f) - T(1.0f);
    m = vec3(m.x * T(d.normalScale), m.y * T(d.normalScale), m.z);
    vec3 t = safeNormalize(in.tangent) * facing;
    vec3 b = safeNormalize(in.bitangent) * facing;
    n = safeNormalize(t * m.x + b * m.y + n * m.z);
  }
  return n;
}
template <class T, class In>
glm::vec<3, T> litEmissive(const DrawData& d, const In& in) {
  glm::vec<3, T> e = splat<T>(d.emissiveFactor);
  if (d.emissive.texture)
    e = e * glm::vec<3, T>(texture(*d.emissive.texture, d.emissive.sampler, in.emissiveUv));
  return e;
}

template <bool kAlphaMask>
struct LitFS {
  const DrawData* d;
  Lighting light;
  static constexpr bool discards = kAlphaMask;  // alphaMode MASK discards below the cutoff
  template <class T>
  void operator()(const LitVaryings<T>& in, Fragment<T>& frag) const {
    using vec3 = glm::vec<3, T>;
    using vec4 = glm::vec<4, T>;
    const vec4 base = litBaseColor<T>(*d, in);
    if constexpr (kAlphaMask) frag.discard(base.w < T(d->alphaCutoff));
    const vec3 n = litNormal<T>(*d, in, frag.gl_FrontFacing);
    T diffuse = max(dot(n, splat<T>(light.toLight)), T(0.0f));
    vec3 c = vec3(base) * (T(light.ambient) + T(1.0f - light.ambient) * diffuse);
    const vec3 e = litEmissive<T>(*d, in);
    const T alpha = d->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = vec4(c + e, alpha);
  }
};

// --- The "lit" technique with an environment: image-based light -------------------------------
//
// The environment is the only light (docs/scenes.md, "The lit technique"): glTF's metallic-
// roughness material under it, kept to what a short shader does without pre-filtered maps or a
// BRDF table:
//   v         = unit vector towards the viewer,  r = reflect(-v, n)
//   F0        = mix(0.04, base, metallic)
//   F         = F0 + (max(1 - roughness, F0) - F0) (1 - n.v)^5     (Schlick, roughness-damped)
//   diffuse   = (1 - F) (1 - metallic) base x irradiance(n)
//   specular  = F x textureLod(radiance, r, roughness x (levels - 1))
//   color     = (diffuse + specular) x occlusion + emissive
// A white dielectric or a white metal under a constant environment c comes out as exactly c.

template <class T>
struct LitEnvVaryings {
  glm::vec<3, T> position, normal, tangent, bitangent;  // world space, interpolated
  glm::vec<2, T> baseUv, normalUv, emissiveUv, metalRoughUv, occlusionUv;
  glm::vec<4, T> color;
};
struct LitEnvVS {
  const DrawData* d;
  LitEnvVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    const Primitive& p = *d->prim;
    LitVaryings<float> lit = LitVS{d}(i, gl_Position);
    LitEnvVaryings<float> out{};
    out.position = glm::vec3(d->world * glm::vec4(p.positions[i], 1.0f));
    out.normal = lit.normal;
    out.tangent = lit.tangent;
    out.bitangent = lit.bitangent;
    out.baseUv = lit.baseUv;
    out.normalUv = lit.normalUv;
    out.emissiveUv = lit.emissiveUv;
    out.metalRoughUv = uvOf(p, d->metalRough, i);
    out.occlusionUv = uvOf(p, d->occlusion, i);
    out.color = lit.color;
    return out;
  }
};
template <bool kAlphaMask>
struct LitEnvFS {
  const DrawData* d;
  const EnvLighting* light;
  static constexpr bool discards = kAlphaMask;
  template <class T>
  void operator()(const LitEnvVaryings<T>& in, Fragment<T>& frag) const {
    using vec3 = glm::vec<3, T>;
    using vec4 = glm::vec<4, T>;
    const Environment& env = *light->env;
    const vec4 base = litBaseColor<T>(*d, in);
    if constexpr (kAlphaMask) frag.discard(base.w < T(d->alphaCutoff));
    const vec3 n = litNormal<T>(*d, in, frag.gl_FrontFacing);
    const vec3 v = light->orthographic ? splat<T>(light->towardsViewer)
                                       : safeNormalize(splat<T>(light->eye) - in.position);

    // Material: roughness in G and metallic in B of metallicRoughnessTexture, occlusion in R.
    T roughness = T(d->roughness), metallic = T(d->metallic), occlusion = T(1.0f);
    if (d->metalRough.texture) {
      const vec4 mr = texture(*d->metalRough.texture, d->metalRough.sampler, in.metalRoughUv);
      roughness = roughness * mr.y;
      metallic = metallic * mr.z;
      if (d->occlusionInMetalRough)
        occlusion = T(1.0f) + T(d->occlusionStrength) * (mr.x - T(1.0f));
    }
    if (d->occlusion.texture && !d->occlusionInMetalRough) {
      const T ao = texture(*d->occlusion.texture, d->occlusion.sampler, in.occlusionUv).x;
      occlusion = T(1.0f) + T(d->occlusionStrength) * (ao - T(1.0f));
    }
    roughness = clamp(roughness, 0.0f, 1.0f);
    metallic = clamp(metallic, 0.0f, 1.0f);

    const T nv = dot(n, v);
    const vec3 r = n * (T(2.0f) * nv) - v;  // reflect(-v, n)
    const T c = T(1.0f) - max(nv, T(0.0f));
    const T fresnel = c * c * c * c * c;
    const vec3 f0 = vec3(T(0.04f)) * (T(1.0f) - metallic) + vec3(base) * metallic;
    const vec3 f = f0 + (max(vec3(T(1.0f) - roughness), f0) - f0) * fresnel;
    const vec3 irradiance = vec3(textureLod(env.irradiance, light->sampler, n, T(0.0f)));
    const vec3 radiance =
        vec3(textureLod(env.radiance, light->sampler, r, roughness * T(light->maxLevel)));
    const vec3 diffuse = (vec3(T(1.0f)) - f) * (T(1.0f) - metallic) * vec3(base) * irradiance;
    const vec3 color = (diffuse + f * radiance) * occlusion + litEmissive<T>(*d, in);
    const T alpha = d->alphaMode == AlphaMode::blend ? base.w : T(1.0f);
    frag.color = vec4(color, alpha);
  }
};

// --- The environment as the background ----------------------------------------------------------
//
// One triangle covering the screen, at the far plane (clip z = w, window depth 1), drawn after the
// opaque draws with depth test LESS_OR_EQUAL and no depth writes: it shades exactly the pixels no
// geometry covers. Its varying is the world-space direction of the view ray through the pixel
// (linear in screen space for both projections, so interpolating it is exact).

template <class T>
struct BackgroundVaryings {
  glm::vec<3, T> dir;
};
struct BackgroundVS {
  const glm::vec3* dirs;  // the three corners' ray directions
  BackgroundVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    static const glm::vec2 corner[3] = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
    gl_Position = glm::vec4(corner[i], 1.0f, 1.0f);
    return {dirs[i]};
  }
};
struct BackgroundFS {
  const EnvLighting* light;
  template <class T>
  void operator()(const BackgroundVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<4, T> c = texture(light->env->radiance, light->sampler, in.dir);
    frag.color = glm::vec<4, T>(c.x, c.y, c.z, T(1.0f));
  }
};

std::vector<float> parseNumbers(const std::string& key, const std::string& value, size_t n) {
  std::vector<float> r;
  size_t pos = 0;
  while (pos <= value.size()) {
    size_t comma = value.find(',', pos);
    if (comma == std::string::npos) comma = value.size();
    const std::string item = value.substr(pos, comma - pos);
    char* end = nullptr;
    const float f = std::strtof(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(f))
      throw SettingsError("--param " + key + ": '" + item + "' is not a number");
    r.push_back(f);
    pos = comma + 1;
  }
  if (r.size() != n)
    throw SettingsError("--param " + key + ": expected " + std::to_string(n) +
                        (n == 1 ? " number" : " comma-separated numbers"));
  return r;
}

Lighting litParameters(const std::map<std::string, std::string>& params, const glm::mat4& view,
                       bool environment) {
  Lighting l;
  glm::vec3 toLight(-0.4f, 0.6f, 0.7f);  // view space
  for (const auto& [key, value] : params) {
    if (environment && (key == "light" || key == "ambient")) {
      throw SettingsError("--param " + key +
                          ": not used with an environment (--env): the environment is the light");
    } else if (key == "light") {
      const std::vector<float> v = parseNumbers(key, value, 3);
      toLight = glm::vec3(v[0], v[1], v[2]);
      if (toLight == glm::vec3(0.0f))
        throw SettingsError("--param light: the direction must not be zero");
    } else if (key == "ambient") {
      l.ambient = parseNumbers(key, value, 1)[0];
      if (!(l.ambient >= 0.0f && l.ambient <= 1.0f))
        throw SettingsError("--param ambient: must be between 0 and 1");
    } else {
      throw SettingsError("--param " + key +
                          ": the lit technique has no such parameter (light, ambient)");
    }
  }
  // The view matrix is a rotation and a translation: its transpose takes view directions to world.
  l.toLight = glm::normalize(glm::transpose(glm::mat3(view)) * toLight);
  return l;
}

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
  Lighting lighting;
  EnvLighting envLighting;  // env null: no environment
  glm::vec3 backgroundDirs[3]{};
  size_t opaqueDraws = 0;  // draws in `order` before the blended ones (the background goes there)
  std::map<std::pair<int, bool>, Texture2D> textures;
  Texture2D lodFallback;  // the lod view's stand-in: 256x256 with a full chain
  // Primitives with computed attributes, by (mesh, primitive): flat normals, tangents.
  std::map<std::pair<int, int>, std::unique_ptr<Primitive>> derived;
  std::vector<DrawData> draws;
  std::vector<PipelineState> states;
  std::vector<size_t> order;  // draw order: opaque and mask first, then blend (stable)
  uint64_t triangles = 0;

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

  Binding binding(const TextureRef& ref, bool srgb) {
    Binding b;
    b.texture = texture(ref, srgb);
    b.sampler = toSampler(ref.sampler);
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

SceneRenderer::SceneRenderer(const Scene& scene, const RenderSettings& settings)
    : impl_(new Impl{scene, settings, {}, {}, {}, {}, 0, {}, {}, {}, {}, {}, {}, 0}) {
  Impl& m = *impl_;
  const bool shaded = settings.view == View::shaded;
  if (shaded && settings.technique != "lit") {
    throw SettingsError("unknown technique '" + settings.technique + "' (available: lit)");
  }
  const float aspect = float(settings.width) / float(settings.height);
  m.camera = resolveCamera(scene, settings.camera, aspect, settings.convention);
  const Environment* env = shaded ? settings.environment.get() : nullptr;
  if (shaded) m.lighting = litParameters(settings.params, m.camera.view, env != nullptr);
  const glm::mat4 viewProj = m.camera.projection * m.camera.view;
  if (env) {
    EnvLighting& l = m.envLighting;
    l.env = env;
    l.maxLevel = float(env->radiance.levels() - 1);
    l.eye = m.camera.eye;
    l.orthographic = m.camera.orthographic;
    // The view matrix is a rotation and a translation: its transpose takes view directions to
    // world space. The viewer is towards +Z of view space.
    const glm::mat3 toWorld = glm::transpose(glm::mat3(m.camera.view));
    l.towardsViewer = glm::normalize(toWorld * glm::vec3(0.0f, 0.0f, 1.0f));
    // The background's ray directions at the corners of its triangle (NDC (-1,-1), (3,-1),
    // (-1,3)): the point on the near plane that unprojects there (perspective: the ray from the
    // eye through it), or the view direction (orthographic).
    const glm::mat4 inverseProjection = glm::inverse(m.camera.projection);
    const float nearZ = settings.convention == Convention::vulkan ? 0.0f : -1.0f;
    const glm::vec2 corner[3] = {{-1.0f, -1.0f}, {3.0f, -1.0f}, {-1.0f, 3.0f}};
    for (int i = 0; i < 3; ++i) {
      glm::vec3 dir(0.0f, 0.0f, -1.0f);
      if (!m.camera.orthographic) {
        const glm::vec4 p = inverseProjection * glm::vec4(corner[i], nearZ, 1.0f);
        dir = glm::vec3(p) / p.w;
      }
      m.backgroundDirs[i] = toWorld * dir;
    }
  }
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
    d.mvp = viewProj * item.world;
    d.world = item.world;
    d.model = glm::mat3(item.world);
    d.normalMatrix = glm::transpose(glm::inverse(d.model));
    d.baseFactor = mat->baseColorFactor;
    d.alphaMode = mat->alphaMode;
    d.alphaCutoff = mat->alphaCutoff;
    d.base = m.binding(mat->baseColorTexture, true);
    if (shaded) {
      d.normal = m.binding(mat->normalTexture, false);
      d.normalScale = mat->normalTexture.scale;
      d.emissive = m.binding(mat->emissiveTexture, true);
      d.emissiveFactor = mat->emissiveFactor * mat->emissiveStrength;
    }
    if (env) {
      d.metalRough = m.binding(mat->metallicRoughnessTexture, false);
      d.occlusion = m.binding(mat->occlusionTexture, false);
      d.metallic = mat->metallicFactor;
      d.roughness = mat->roughnessFactor;
      d.occlusionStrength = mat->occlusionTexture.scale;
      d.occlusionInMetalRough = d.metalRough.texture && d.occlusion.texture &&
                                sameLookup(mat->metallicRoughnessTexture, mat->occlusionTexture);
    }
    const bool needNormals = shaded || settings.view == View::normal;
    const int tangentSet = d.normal.texture ? d.normal.set : -1;
    d.prim = m.prepare(item, needNormals, tangentSet);
    // A normal map needs a tangent frame: without one (no texture coordinates to make it from),
    // the draw is shaded with its vertex normals.
    if (d.normal.texture && d.prim->tangents.size() != d.prim->positions.size())
      d.normal.texture = nullptr;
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
      const bool blend = shaded && m.draws[i].alphaMode == AlphaMode::blend;
      if (blend == (pass == 1)) m.order.push_back(i);
      if (pass == 0) m.opaqueDraws = m.order.size();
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
uint64_t SceneRenderer::triangleCount() const { return impl_->triangles; }

DrawStats SceneRenderer::render(ColorTarget& color, DepthTarget& depth,
                                const Progress& progress) const {
  const Impl& m = *impl_;
  const View view = m.settings.view;
  color.clear(view == View::shaded ? glm::vec4(0.05f, 0.05f, 0.06f, 1.0f) : glm::vec4(0, 0, 0, 1));
  if (view == View::primitive || view == View::overdraw) color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  Framebuffer fb{&color, &depth};
  DrawStats total;
  size_t done = 0;
  const bool background = m.envLighting.env != nullptr;
  const size_t steps = m.order.size() + (background ? 1 : 0);
  auto drawBackground = [&] {
    DrawCall call;
    call.state.convention = m.settings.convention;
    call.state.raster.cullMode = CullMode::none;
    call.state.depth = {true, false, CompareOp::lessOrEqual};
    call.vertexCount = 3;
    total += draw(call, fb, BackgroundVS{m.backgroundDirs}, BackgroundFS{&m.envLighting});
    if (progress) progress(++done, steps);
  };
  for (size_t k = 0; k < m.order.size(); ++k) {
    if (background && k == m.opaqueDraws) drawBackground();
    const size_t i = m.order[k];
    const DrawData& d = m.draws[i];
    DrawCall call;
    call.state = m.states[i];
    call.vertexCount = uint32_t(d.prim->positions.size());
    call.indexType = IndexType::u32;
    call.indices = d.prim->indices.data();
    call.indexCount = uint32_t(d.prim->indices.size());
    DrawStats s;
    switch (view) {
      case View::basecolor:
        if (d.prim->colors.empty()) {
          s = draw(call, fb, BaseUvVS{&d}, BaseColorNoVertexColorFS{&d});
        } else {
          s = draw(call, fb, BaseVS{&d}, BaseColorFS{&d});
        }
        break;
      case View::lod:
        s = draw(call, fb, BaseVS{&d}, LodFS{&d, &m.lodFallback});
        break;
      case View::uv:
        s = draw(call, fb, UvVS{&d}, UvFS{});
        break;
      case View::normal:
        s = draw(call, fb, NormalVS{&d}, NormalFS{});
        break;
      case View::depth:
        s = draw(call, fb, PositionVS{&d}, DepthFS{});
        break;
      case View::primitive:
        s = draw(call, fb, PositionVS{&d}, PrimitiveFS{});
        break;
      case View::overdraw:
        s = draw(call, fb, PositionVS{&d}, CountFS{});
        break;
      case View::shaded:
        if (background) {
          if (d.alphaMode == AlphaMode::mask) {
            s = draw(call, fb, LitEnvVS{&d}, LitEnvFS<true>{&d, &m.envLighting});
          } else {
            s = draw(call, fb, LitEnvVS{&d}, LitEnvFS<false>{&d, &m.envLighting});
          }
        } else if (d.alphaMode == AlphaMode::mask) {
          s = draw(call, fb, LitVS{&d}, LitFS<true>{&d, m.lighting});
        } else {
          s = draw(call, fb, LitVS{&d}, LitFS<false>{&d, m.lighting});
        }
        break;
    }
    total += s;
    if (progress) progress(++done, steps);
  }
  if (background && m.opaqueDraws == m.order.size()) drawBackground();
  return total;
}

}  // namespace tessera::scene
