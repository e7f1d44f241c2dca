// Environment maps: the four ways of storing the radiance arriving from every direction, and the
// lookups a fragment shader makes into each. The GLSL twins are in envmap.glsl, beside this file.
//
// All directions are world space, +Y up, and need not be unit. Image coordinates (u, v) are those
// of every tessera texture: u to the right, v downwards, (0, 0) the top-left corner.
//
//   cube        six square faces, Vulkan's face table (texture_cube.h). Seamless filtering: no
//               seams, no singularities. The texel solid angle varies by 5.2x between a face's
//               centre and its corners.
//   latLong     equirectangular, 2:1. u = 0.5 + atan(z, x) / 2pi, v = acos(y) / pi: -X at the left
//               and right edges, -Z at u = 0.25, +X in the middle, +Z at u = 0.75, +Y the top row.
//               Seen from inside it is not mirrored (Blender's, three.js's and the glTF sample
//               viewer's convention, so that an HDRI faces the same way as there). Singular at the
//               poles (a whole row is one direction) and seamed at u = 0/1: a quad that straddles
//               the seam sees du of about 1, so implicit LOD picks the smallest mip there, a line
//               of blurred pixels, as on a GPU (textureGrad with wrapped derivatives avoids it).
//   sphere      the image of a mirror ball seen from +Z with an orthographic camera (OpenGL's
//               GL_SPHERE_MAP), square: the centre reflects +Z, the disc's rim is -Z, +X is to the
//               right and +Y up. (u, v) = (0.5 + x / m, 0.5 - y / m), m = 2 sqrt(x^2 + y^2 +
//               (z + 1)^2) for unit d. Equal-area (dOmega = 16 du dv) but the whole rim is one
//               direction (-Z): lookups near -Z are unstable and filter across the rim, and
//               sphereMapUv of exactly -Z is 0 / 0 (NaN, which the sampler clamps; mapUvD gives
//               a rim point). Texels outside the disc hold the rim's value.
//   paraboloid  two paraboloid images side by side, 2:1: the left square the hemisphere z >= 0
//               seen from +Z (+X to the right), the right square z < 0 seen from -Z (+X to the
//               left), +Y up in both. In each square, with (a, b) in [-1, 1] from left to right and
//               bottom to top, a direction is (2a, 2b, 1 - a^2 - b^2) / (1 + a^2 + b^2) (front) or
//               (-2a, 2b, a^2 + b^2 - 1) / (1 + a^2 + b^2) (back). The hemispheres meet on the
//               circle a^2 + b^2 = 1; texels outside it hold the directions the same formula
//               gives there (beyond the equator), so bilinear filtering near the circle never
//               reads the other square. The seam is the equator z = 0: a quad straddling it takes
//               its LOD from a jump of half the image, as the lat-long's seam does.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <glm/glm.hpp>

#include "tessera/shading/glsl.h"
#include "tessera/shading/glsl_trig.h"
#include "tessera/shading/glsl_types.h"
#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"

namespace tessera::techniques::env {

enum class Mapping { cube, latLong, sphere, paraboloid };
/// "cube", "latlong", "sphere", "paraboloid".
const char* mappingName(Mapping m);
/// The mapping named (those names), nullopt for anything else.
std::optional<Mapping> parseMapping(std::string_view name);

// --- Direction to image coordinates, for lanes and for float
// ---------------------------------------

template <class T>
inline glm::vec<2, T> latLongUv(const glm::vec<3, T>& d) {
  TESSERA_GLSL_TYPES(T);
  constexpr float kInvTwoPi = 0.159154943091895335768883763372514362f;
  constexpr float kInvPi = 0.318309886183790671537767526745028724f;
  const T horizontal = sqrt(d.x * d.x + d.z * d.z);
  // acos(y / |d|) as atan(horizontal, y): accurate at the poles and for any length of d.
  return vec2(0.5f + atan(d.z, d.x) * kInvTwoPi, atan(horizontal, d.y) * kInvPi);
}

template <class T>
inline glm::vec<2, T> sphereMapUv(const glm::vec<3, T>& dir) {
  TESSERA_GLSL_TYPES(T);
  const vec3 d = normalize(dir);
  const T m = 2.0f * sqrt(d.x * d.x + d.y * d.y + (d.z + 1.0f) * (d.z + 1.0f));
  return vec2(0.5f + d.x / m, 0.5f - d.y / m);
}

template <class T>
inline glm::vec<2, T> paraboloidUv(const glm::vec<3, T>& dir) {
  TESSERA_GLSL_TYPES(T);
  const vec3 d = normalize(dir);
  const auto front = d.z >= 0.0f;
  const T k = 1.0f + abs(d.z);
  const T a = select(front, d.x, -d.x) / k, b = d.y / k;
  return vec2(select(front, T(0.25f), T(0.75f)) + 0.25f * a, 0.5f - 0.5f * b);
}

/// The image coordinates of a direction in a 2D mapping (not cube).
template <class T>
inline glm::vec<2, T> mapUv(Mapping m, const glm::vec<3, T>& d) {
  switch (m) {
    case Mapping::sphere:
      return sphereMapUv(d);
    case Mapping::paraboloid:
      return paraboloidUv(d);
    default:
      return latLongUv(d);
  }
}

// --- Image coordinates to direction, and solid angles (double: the tools' side) ------------------

/// The unit direction at image coordinates (u, v) of a 2D mapping. Sphere: points outside the disc
/// give the rim's direction (-Z). Paraboloid: u outside [0, 1] is clamped.
glm::dvec3 mapDirection(Mapping m, glm::dvec2 uv);
/// Double-precision twins of the lane functions above (the tools use these).
glm::dvec2 mapUvD(Mapping m, glm::dvec3 d);
/// dOmega / (du dv) at (u, v): the solid angle per unit of image area (4 pi over the whole image
/// for lat-long and sphere; paraboloid: over the two discs, 0 outside them).
double solidAngleDensity(Mapping m, glm::dvec2 uv);
/// The exact solid angle of texel (i, j) of a cube face of `size` texels (the integral of the
/// face's area element over the texel: four atan2 terms).
double cubeTexelSolidAngle(int32_t i, int32_t j, int32_t size);
/// The direction through the centre of texel (i, j) of face `face` of a cube of `size` texels
/// (the face's major component is +-1).
glm::dvec3 cubeTexelDirection(int face, int32_t i, int32_t j, int32_t size);
/// The direction at face coordinates (s, t) in [0, 1] of face `face` (the face table read
/// backwards; the major component is +-1).
glm::dvec3 cubeFaceDirection(int face, double s, double t);

// --- An environment in any mapping, and the shader's lookup
// ------------------------------------------

/// An environment map: a cube, or one 2D image in a 2D mapping (lat-long 2N x N, sphere N x N,
/// paraboloid 2N x N). Linear radiance; the 2D image's sampler wraps u for lat-long and clamps
/// otherwise (samplerFor).
struct EnvMap {
  Mapping mapping = Mapping::cube;
  TextureCube cube;
  Texture2D image;
  bool empty() const { return mapping == Mapping::cube ? cube.empty() : image.empty(); }
  int levels() const { return mapping == Mapping::cube ? cube.levels() : image.levels(); }
};

/// The sampler state of a 2D environment map: trilinear, u repeats for lat-long (its seam) and
/// clamps for the others, v clamps.
Sampler envSampler2D(Mapping m);

/// A uniform of a shader that reads an environment in any mapping: the GLSL side binds a
/// samplerCube or a sampler2D and a mapping number (envmap.glsl).
struct samplerEnv {
  Mapping mapping = Mapping::cube;
  samplerCube cube;  // mapping == cube
  sampler2D image;   // otherwise
  explicit operator bool() const { return mapping == Mapping::cube ? bool(cube) : bool(image); }
};
/// The samplerEnv of a map: trilinear, seamless for cubes.
samplerEnv bindEnv(const EnvMap& m);

/// texture(env, dir): implicit LOD from the quad's derivatives of the direction (cube) or of the
/// mapped coordinate (2D mappings), as a GPU computes them.
template <class T>
inline glm::vec<4, T> textureEnv(const samplerEnv& e, const glm::vec<3, T>& dir) {
  if (e.mapping == Mapping::cube) return texture(e.cube, dir);
  return texture(e.image, mapUv(e.mapping, dir));
}
/// textureLod(env, dir, lod).
template <class T>
inline glm::vec<4, T> textureEnvLod(const samplerEnv& e, const glm::vec<3, T>& dir,
                                    std::type_identity_t<T> lod) {
  if (e.mapping == Mapping::cube) return textureLod(e.cube, dir, lod);
  return textureLod(e.image, mapUv(e.mapping, dir), lod);
}

}  // namespace tessera::techniques::env
