// Cube maps: six square faces with mip chains, and the GLSL lookups on samplerCube.
//
// The rules are the Vulkan specification's (chapter "Image Operations"; docs/sampling.md names the
// sections and explains each rule):
//   - Face selection ("Cube Map Face Selection"): the major axis is the component of largest
//     magnitude; ties follow the spec's recommended rule, rz wins over ry and rx, then ry wins
//     over rx (so (1, 1, 1) selects +Z and (1, 1, 0) selects +Y). The face is the positive one
//     unless the major component's sign bit is set (-0.0 counts as negative, as in llvmpipe).
//   - Face coordinates ("Cube Map Coordinate Transformation"): the table
//         face  sc    tc    rc          face  sc    tc    rc
//         +X    -rz   -ry   rx          -X    +rz   -ry   rx
//         +Y    +rx   +rz   ry          -Y    +rx   -rz   ry
//         +Z    +rx   -ry   rz          -Z    -rx   -ry   rz
//     and s_face = 0.5 * (sc / |rc|) + 0.5, t_face = 0.5 * (tc / |rc|) + 0.5. Row 0 of a face image
//     is t_face = 0 (the top row of the usual face files), column 0 is s_face = 0.
//   - Derivatives ("Cube Map Derivative Transformation"): the spec's quotient rule,
//         ds_face/dx = 0.5 * (|rc| * dsc/dx - sc * drc/dx) / rc^2
//     with dsc/dx, drc/dx taken from the direction's derivatives through the spec's derivative
//     table (drc/dx is the derivative of |rc|). The scale factor is then the 2D one with the face
//     size of level 0: rho = max(|(ds/dx, dt/dx)|, |(ds/dy, dt/dy)|) * size.
//   - Edges ("Cube Map Edge Handling"): a linear footprint that leaves the face reads the texels
//     of the adjacent face; at a cube corner, where only three of the four texels exist, the
//     missing one is the average of the three (the spec's "should"; llvmpipe does the same).
//     Nearest filtering within a level clamps to the face's edge. The sampler's address modes are
//     ignored (as the spec says for cube images) unless seamless filtering is switched off.
// Implicit LOD (texture(), textureQueryLod) is per pixel by default for cube maps: each lane
// evaluates the formula above with its own face and the fine derivatives of the direction. This
// is CubeSampler::lodDerivatives, not Sampler::lodDerivatives (whose default is perQuad for 2D):
// the face projection is not linear, so lane 0's LOD can be far from its neighbours' (a quad
// across a face edge, helper lanes outside a curved mirror's silhouette), and llvmpipe computes
// cube LOD per pixel for that reason (measured: per-quad LOD differs from it by up to 0.9 levels
// on a mirror sphere, per-pixel by at most 0.043). perQuad evaluates lane 0 with the coarse
// derivatives and uses it for the whole quad.
//
// Both lane types run the same per-lane scalar kernel (texture_cube.cpp), so simd::qfloat and
// scalar::qfloat give identical bits.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/shading/derivatives.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/lanes.h"
#include "tessera/shading/lookup_trace.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"

namespace tessera {

/// Face indices, in the order of the spec's layer numbers (and GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
enum class CubeFace : int { posX = 0, negX = 1, posY = 2, negY = 3, posZ = 4, negZ = 5 };

/// A cube map: six square Texture2D faces of one size, format and level count.
class TextureCube {
 public:
  TextureCube() = default;

  /// Six faces in the order +X, -X, +Y, -Y, +Z, -Z. Throws std::invalid_argument unless every
  /// face is square, and all share one size, one format and one level count.
  static TextureCube fromFaces(std::array<Texture2D, 6> faces);
  /// Six tightly packed face images (rows top first: row 0 is t_face = 0), each size x size, with
  /// Texture2D::fromPixels' channel layout rules.
  static TextureCube fromPixels(int32_t size, int channels, int componentBytes,
                                const std::array<const void*, 6>& faces, bool srgb,
                                bool mipmaps = true);
  /// Explicit levels per face (levels[face][level], each max(1, size >> level) squared texels),
  /// e.g. a pre-filtered chain; see Texture2D::fromLevels.
  static TextureCube fromLevels(Format format,
                                const std::array<std::vector<std::vector<glm::vec4>>, 6>& levels,
                                int32_t size);
  /// Six image files, +X, -X, +Y, -Y, +Z, -Z (Texture2D::load's format rules).
  static TextureCube load(const std::array<std::string, 6>& paths, bool srgb, bool mipmaps = true);
  /// A vertical strip: an image s wide and 6 s high holding +X, -X, +Y, -Y, +Z, -Z from top to
  /// bottom (level 0 of `strip` is used). Throws std::invalid_argument for other proportions.
  static TextureCube fromVerticalStrip(const Texture2D& strip, bool mipmaps = true);
  /// A horizontal cross, 4 s wide and 3 s high:
  ///         .  +Y  .   .
  ///        -X  +Z  +X  -Z
  ///         .  -Y  .   .
  /// Every face is cut out unrotated: this unfolding is consistent with the spec's face table
  /// (each shared edge of the cross is the same cube edge in both faces' coordinates).
  static TextureCube fromHorizontalCross(const Texture2D& cross, bool mipmaps = true);
  static TextureCube loadVerticalStrip(const std::string& path, bool srgb, bool mipmaps = true);
  static TextureCube loadHorizontalCross(const std::string& path, bool srgb, bool mipmaps = true);
  /// Six faces of `size` squared texels, all zero (Texture2D::create), with full mip chains when
  /// `mipmaps`: a cube to render into (raster/render_to_texture.h).
  static TextureCube create(Format format, int32_t size, bool mipmaps = true);

  /// Rebuilds levels 1.. of every face from its level 0 (Texture2D::generateMipmaps; all faces end
  /// up with the full chain, so they keep one level count). Filtering stays within each face.
  void generateMipmaps(MipFilter filter = MipFilter::box);
  /// The writable storage of one face's level (Texture2D::levelData, with its validity rule).
  /// Faces themselves are only readable, so that they keep one size, format and level count.
  /// Throws std::invalid_argument for a face outside +X..-Z or a level outside the chain.
  void* levelData(CubeFace face, int level);

  bool empty() const { return faces_[0].empty(); }
  int32_t size(int level = 0) const { return faces_[0].width(level); }
  int levels() const { return faces_[0].levels(); }
  Format format() const { return faces_[0].format(); }
  const Texture2D& face(int f) const { return faces_[size_t(f)]; }
  const Texture2D& face(CubeFace f) const { return faces_[size_t(f)]; }
  /// Texel (x, y) of a face's level, decoded to linear float RGBA.
  glm::vec4 texel(int face, int level, int32_t x, int32_t y) const {
    return faces_[size_t(face)].texel(level, x, y);
  }

 private:
  std::array<Texture2D, 6> faces_;
};

/// Sampler state for cube maps: a Sampler plus the seamless switch (Vulkan cube maps are always
/// seamless; VK_EXT_non_seamless_cube_map and GL without GL_TEXTURE_CUBE_MAP_SEAMLESS turn it
/// off, and then each face is sampled as a 2D texture with addressModeU/V).
struct CubeSampler {
  Sampler sampler;  ///< sampler.lodDerivatives is not used: see lodDerivatives below
  bool seamless = true;
  /// How implicit LOD takes its derivatives (see the top of this file).
  LodDerivatives lodDerivatives = LodDerivatives::perPixel;
};

/// Where a direction lands: the face, the face coordinates (s_face, t_face) in [0, 1], and the
/// spec's sc, tc and |rc|.
struct CubeCoords {
  int face;
  float s, t;
  float sc, tc, absRc;
};
/// Face selection and coordinate transformation for one direction (the rules above).
CubeCoords cubeFaceCoords(glm::vec3 dir);

/// The adjacent-face texel for an integer texel coordinate one step outside a face: (i, j) with
/// exactly one of them equal to -1 or size (the other inside 0..size-1) on face `face` becomes
/// the texel across that edge on the neighbouring face. Returns false (leaving the outputs
/// unchanged) when (i, j) is inside the face or off both axes (a corner).
bool cubeAdjacentTexel(int face, int32_t i, int32_t j, int32_t size, int& outFace, int32_t& outI,
                       int32_t& outJ);

namespace detail {

/// lambda_base of one lookup from the direction and its screen-space derivatives (the spec's
/// cube derivative transformation, then the sampler's scale-factor rule with the level-0 size).
float cubeLambdaBase(const Sampler& s, int32_t size, glm::vec3 dir, glm::vec3 dPdx, glm::vec3 dPdy);
/// Filters one lookup (lambda has the bias and clamps applied).
glm::vec4 sampleCubeLane(const TextureCube& tex, const CubeSampler& s, glm::vec3 dir, float lambda);
/// sampleCubeLane, recording the lookup in `trace` (lookup_trace.h).
glm::vec4 sampleCubeLaneTraced(const TextureCube& tex, const CubeSampler& s, glm::vec3 dir,
                               float lambda, LookupTrace& trace);

template <class T>
inline glm::vec3 laneOf(const glm::vec<3, T>& v, int lane) {
  return glm::vec3(v.x[lane], v.y[lane], v.z[lane]);
}

template <class T>
inline T cubeLambdaBaseLanes(const TextureCube& tex, const Sampler& s, const glm::vec<3, T>& dir,
                             const glm::vec<3, T>& dPdx, const glm::vec<3, T>& dPdy) {
  alignas(16) float r[4];
  for (int lane = 0; lane < 4; ++lane)
    r[lane] =
        cubeLambdaBase(s, tex.size(), laneOf(dir, lane), laneOf(dPdx, lane), laneOf(dPdy, lane));
  return T::load(r);
}

/// The implicit lambda_base of a quad (see the top of this file: each lane with fine derivatives
/// for perPixel, lane 0 with coarse derivatives for perQuad).
template <class T>
inline T cubeImplicitLambdaBase(const TextureCube& tex, const Sampler& s, LodDerivatives mode,
                                const glm::vec<3, T>& dir) {
  if (mode == LodDerivatives::perQuad) {
    const float l0 = cubeLambdaBase(s, tex.size(), laneOf(dir, 0), laneOf(dFdxCoarse(dir), 0),
                                    laneOf(dFdyCoarse(dir), 0));
    return T(l0);
  }
  return cubeLambdaBaseLanes(tex, s, dir, dFdxFine(dir), dFdyFine(dir));
}

template <class T>
inline glm::vec<4, T> sampleCube(const TextureCube& tex, const CubeSampler& s,
                                 const glm::vec<3, T>& dir, T lambda) {
  alignas(16) float c[4][4];
  LookupTrace* const trace = activeLookupTrace();
  for (int lane = 0; lane < 4; ++lane) {
    const glm::vec4 r = trace && lane == trace->lane
                            ? sampleCubeLaneTraced(tex, s, laneOf(dir, lane), lambda[lane], *trace)
                            : sampleCubeLane(tex, s, laneOf(dir, lane), lambda[lane]);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

/// textureQueryLod's pair from lambda_base, shared by the cube and 3D lookups (the same rules as
/// the 2D textureQueryLod in sampler.h).
template <class T>
inline glm::vec<2, T> queryLodFromBase(const Sampler& s, T base, int levels) {
  return queryLod(s, base, levels);
}

}  // namespace detail

// --- Lookups (samplerCube)
// ------------------------------------------------------------------------

/// texture(samplerCube, P [, bias]): implicit LOD from the quad's derivatives of the direction.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const TextureCube& tex, const CubeSampler& s,
                              const glm::vec<3, T>& dir, float bias = 0.0f) {
  const T lambda = detail::biasAndClamp(
      s.sampler, detail::cubeImplicitLambdaBase(tex, s.sampler, s.lodDerivatives, dir), bias);
  return detail::sampleCube(tex, s, dir, lambda);
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const TextureCube& tex, const Sampler& s, const glm::vec<3, T>& dir,
                              float bias = 0.0f) {
  return texture(tex, CubeSampler{s, true}, dir, bias);
}

/// textureLod(samplerCube, P, lod): explicit LOD (the sampler's bias still applies, as in Vulkan).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const TextureCube& tex, const CubeSampler& s,
                                 const glm::vec<3, T>& dir, std::type_identity_t<T> lod) {
  return detail::sampleCube(tex, s, dir, detail::biasAndClamp(s.sampler, lod, 0.0f));
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const TextureCube& tex, const Sampler& s,
                                 const glm::vec<3, T>& dir, std::type_identity_t<T> lod) {
  return textureLod(tex, CubeSampler{s, true}, dir, lod);
}

/// textureGrad(samplerCube, P, dPdx, dPdy): explicit derivatives of the direction, per lane.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const TextureCube& tex, const CubeSampler& s,
                                  const glm::vec<3, T>& dir, const glm::vec<3, T>& dPdx,
                                  const glm::vec<3, T>& dPdy) {
  const T base = detail::cubeLambdaBaseLanes(tex, s.sampler, dir, dPdx, dPdy);
  return detail::sampleCube(tex, s, dir, detail::biasAndClamp(s.sampler, base, 0.0f));
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const TextureCube& tex, const Sampler& s,
                                  const glm::vec<3, T>& dir, const glm::vec<3, T>& dPdx,
                                  const glm::vec<3, T>& dPdy) {
  return textureGrad(tex, CubeSampler{s, true}, dir, dPdx, dPdy);
}

/// textureQueryLod(samplerCube, P): x = the level accessed (see the 2D overload), y = lambda'.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const TextureCube& tex, const CubeSampler& s,
                                      const glm::vec<3, T>& dir) {
  return detail::queryLodFromBase(
      s.sampler, detail::cubeImplicitLambdaBase(tex, s.sampler, s.lodDerivatives, dir),
      tex.levels());
}
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const TextureCube& tex, const Sampler& s,
                                      const glm::vec<3, T>& dir) {
  return textureQueryLod(tex, CubeSampler{s, true}, dir);
}

inline glm::ivec2 textureSize(const TextureCube& tex, int lod) {
  return glm::ivec2(tex.size(lod), tex.size(lod));
}
inline int textureQueryLevels(const TextureCube& tex) { return tex.levels(); }

}  // namespace tessera
