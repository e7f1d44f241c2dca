// GLSL's types for functors: the vector aliases of a lane type, and sampler objects.
//
// A GLSL shader declares `uniform sampler2D baseColorTexture;` and calls
// `texture(baseColorTexture, uv)`: the sampler object carries both the image and how to filter it.
// sampler2D, samplerCube and sampler3D here do the same, binding a texture to its sampler state,
// so a functor reads like its shader. They are non-owning views: the texture must outlive them. A
// default-constructed one is unbound (`if (baseColorTexture)` tests it, as a shader would test a
// `bool hasBaseColorTexture` uniform).
//
// Inside a functor's `template <class T> void operator()(...)`, TESSERA_GLSL_TYPES(T) declares
// vec2, vec3, vec4, bvec (the lane mask), mat3 and mat4 of that lane type, as GLSL names them.
// Uniforms stay plain glm types; `vec3(u)` converts one to lanes (every lane the same value).
#pragma once

#include <glm/glm.hpp>

#include "tessera/shading/glsl.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"
#include "tessera/shading/texture3d.h"
#include "tessera/shading/texture_cube.h"

/// GLSL's vector and matrix names for lane type T, declared in the enclosing scope.
#define TESSERA_GLSL_TYPES(T)                        \
  using vec2 [[maybe_unused]] = ::glm::vec<2, T>;    \
  using vec3 [[maybe_unused]] = ::glm::vec<3, T>;    \
  using vec4 [[maybe_unused]] = ::glm::vec<4, T>;    \
  using mat3 [[maybe_unused]] = ::glm::mat<3, 3, T>; \
  using mat4 [[maybe_unused]] = ::glm::mat<4, 4, T>; \
  using bvec [[maybe_unused]] = ::tessera::qbool_for_t<T>

namespace tessera {

/// The mask type of a shader float: qbool for lanes, bool for float.
template <class T>
using qbool_for_t = detail::bool_t<T>;

/// GLSL's sampler2D: a 2D texture and the sampler it is read with.
struct sampler2D {
  const Texture2D* image = nullptr;
  Sampler sampler;
  explicit operator bool() const { return image != nullptr; }
};
/// GLSL's samplerCube (seamless filtering and per-pixel LOD by default: texture_cube.h).
struct samplerCube {
  const TextureCube* image = nullptr;
  CubeSampler sampler;
  explicit operator bool() const { return image != nullptr; }
};
/// GLSL's sampler3D.
struct sampler3D {
  const Texture3D* image = nullptr;
  Sampler3D sampler;
  explicit operator bool() const { return image != nullptr; }
};

template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const sampler2D& s, const glm::vec<2, T>& uv, float bias = 0.0f) {
  return texture(*s.image, s.sampler, uv, bias);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const sampler2D& s, const glm::vec<2, T>& uv,
                                 std::type_identity_t<T> lod) {
  return textureLod(*s.image, s.sampler, uv, lod);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const sampler2D& s, const glm::vec<2, T>& uv,
                                  const glm::vec<2, T>& dPdx, const glm::vec<2, T>& dPdy) {
  return textureGrad(*s.image, s.sampler, uv, dPdx, dPdy);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const sampler2D& s, const glm::vec<2, T>& uv) {
  return textureQueryLod(*s.image, s.sampler, uv);
}
inline glm::ivec2 textureSize(const sampler2D& s, int lod) { return textureSize(*s.image, lod); }
inline int textureQueryLevels(const sampler2D& s) { return s.image->levels(); }

template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const samplerCube& s, const glm::vec<3, T>& dir, float bias = 0.0f) {
  return texture(*s.image, s.sampler, dir, bias);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const samplerCube& s, const glm::vec<3, T>& dir,
                                 std::type_identity_t<T> lod) {
  return textureLod(*s.image, s.sampler, dir, lod);
}
inline int textureQueryLevels(const samplerCube& s) { return s.image->levels(); }

template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const sampler3D& s, const glm::vec<3, T>& p, float bias = 0.0f) {
  return texture(*s.image, s.sampler, p, bias);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const sampler3D& s, const glm::vec<3, T>& p,
                                 std::type_identity_t<T> lod) {
  return textureLod(*s.image, s.sampler, p, lod);
}

}  // namespace tessera
