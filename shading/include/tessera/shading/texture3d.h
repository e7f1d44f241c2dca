// 3D textures (volumes) with a 3D mip chain, and the GLSL lookups on sampler3D.
//
// Storage follows Texture2D (texture.h): 8-bit formats as four bytes per texel, every wider
// format as four floats; texel (x, y, z) of a level is at offset + (z * height + y) * width + x.
// Level i is max(1, floor(n / 2^i)) on each axis n, down to 1x1x1 (Vulkan's mip level sizing);
// generated levels are 2x2x2 box averages in linear space, dropping the last slice/row/column of
// an odd axis as the 2D pyramid does (and 1 x 2 x 2 etc. once an axis has reached 1).
//
// Filtering is the spec's ("Texel Filtering"), in three dimensions: nearest takes
// (floor(u), floor(v), floor(w)); linear takes the 2x2x2 texels from floor(u - 0.5) etc. with
// weights alpha = fract(u - 0.5), beta, gamma: w_ijk = ((1 - alpha or alpha) * (1 - beta or
// beta)) * (1 - gamma or gamma), summed as ((w000 c000 + w100 c100) + (w010 c010 + w110 c110)) +
// ((w001 c001 + w101 c101) + (w011 c011 + w111 c111)). Mipmapping between levels (trilinear in
// the 2D sense) and the LOD rules are sampler.h's, with the scale factor of three coordinates:
// rho = max(|(du/dx, dv/dx, dw/dx)|, |(du/dy, dv/dy, dw/dy)|) in texels of level 0 (maxAbs: the
// largest of the six magnitudes). Offsets (textureOffset, textureLodOffset, textureGradOffset,
// texelFetchOffset) add an ivec3 to the integer texel coordinates; the sampler's precision bits
// apply as in 2D; maxAnisotropy is ignored (2D only).
//
// Both lane types run the same per-lane scalar kernel (texture3d.cpp): identical bits.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/shading/derivatives.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/lanes.h"
#include "tessera/shading/lookup_trace.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"

namespace tessera {

struct MipLevel3D {
  int32_t width = 0, height = 0, depth = 0;
  size_t offset = 0;  // in texels
};

/// Number of levels in a full 3D mip chain.
int fullMipCount3D(int32_t width, int32_t height, int32_t depth);

class Texture3D {
 public:
  Texture3D() = default;

  /// From tightly packed texels, x fastest, then y, then z (slice 0 first). `channels` 1..4 of
  /// `componentBytes` 1 (u8), 2 (u16 UNORM) or 4 (f32) each, with Texture2D::fromPixels' format
  /// and component-substitution rules. Throws std::invalid_argument for sizes outside 1..2048 per
  /// axis or a bad layout.
  static Texture3D fromPixels(int32_t width, int32_t height, int32_t depth, int channels,
                              int componentBytes, const void* data, bool srgb = false,
                              bool mipmaps = true);
  /// Explicitly given levels (each levels[i] holds width_i * height_i * depth_i texels, x fastest);
  /// byte formats are quantized as Texture2D::fromLevels does.
  static Texture3D fromLevels(Format format, const std::vector<std::vector<glm::vec4>>& levels,
                              int32_t width, int32_t height, int32_t depth);

  /// Replaces levels 1.. by a 2x2x2 box chain computed from level 0.
  void generateMipmaps();

  Format format() const { return format_; }
  bool srgb() const { return format_ == Format::rgba8Srgb; }
  bool empty() const { return levels_.empty(); }
  int levels() const { return int(levels_.size()); }
  int32_t width(int level = 0) const { return levels_[size_t(level)].width; }
  int32_t height(int level = 0) const { return levels_[size_t(level)].height; }
  int32_t depth(int level = 0) const { return levels_[size_t(level)].depth; }
  const MipLevel3D& level(int i) const { return levels_[size_t(i)]; }
  /// Texel (x, y, z) of a level, decoded to linear float RGBA.
  glm::vec4 texel(int level, int32_t x, int32_t y, int32_t z) const;

  const uint32_t* bytes() const { return bytes_.data(); }
  const glm::vec4* floats() const { return floats_.data(); }

 private:
  Format format_ = Format::rgba8Unorm;
  std::vector<MipLevel3D> levels_;
  std::vector<uint32_t> bytes_;
  std::vector<glm::vec4> floats_;
  void layout(int32_t w, int32_t h, int32_t d, bool mipmaps);
  void store(size_t index, const glm::vec4& linear);
};

/// Sampler state for 3D textures: a Sampler plus the wrap mode of the third coordinate.
struct Sampler3D {
  Sampler sampler;
  AddressMode addressModeW = AddressMode::repeat;
};

namespace detail {

/// lambda_base from the derivatives of (s, t, r) in normalized coordinates (one lane).
float lambdaBase3D(const Sampler& s, glm::vec3 dPdx, glm::vec3 dPdy, glm::vec3 size);
/// Filters one lookup at normalized (s, t, r) (lambda has the bias and clamps applied); `offset`
/// is added to the integer texel coordinates (textureOffset and friends).
glm::vec4 sample3DLane(const Texture3D& tex, const Sampler3D& s, glm::vec3 str, float lambda,
                       glm::ivec3 offset = glm::ivec3(0));
/// sample3DLane, recording the lookup in `trace` (lookup_trace.h).
glm::vec4 sample3DLaneTraced(const Texture3D& tex, const Sampler3D& s, glm::vec3 str, float lambda,
                             glm::ivec3 offset, LookupTrace& trace);

template <class T>
inline glm::vec3 lane3(const glm::vec<3, T>& v, int lane) {
  return glm::vec3(v.x[lane], v.y[lane], v.z[lane]);
}

template <class T>
inline T lambdaBase3DLanes(const Texture3D& tex, const Sampler& s, const glm::vec<3, T>& dPdx,
                           const glm::vec<3, T>& dPdy) {
  const glm::vec3 size(float(tex.width()), float(tex.height()), float(tex.depth()));
  alignas(16) float r[4];
  for (int lane = 0; lane < 4; ++lane)
    r[lane] = lambdaBase3D(s, lane3(dPdx, lane), lane3(dPdy, lane), size);
  return T::load(r);
}

template <class T>
inline T implicitLambda3D(const Texture3D& tex, const Sampler& s, const glm::vec<3, T>& p) {
  if (s.lodDerivatives == LodDerivatives::perQuad)
    return lambdaBase3DLanes(tex, s, dFdxCoarse(p), dFdyCoarse(p));
  return lambdaBase3DLanes(tex, s, dFdxFine(p), dFdyFine(p));
}

template <class T>
inline glm::vec<4, T> sample3D(const Texture3D& tex, const Sampler3D& s, const glm::vec<3, T>& p,
                               T lambda, glm::ivec3 offset = glm::ivec3(0)) {
  alignas(16) float c[4][4];
  LookupTrace* const trace = activeLookupTrace();
  for (int lane = 0; lane < 4; ++lane) {
    const glm::vec4 r =
        trace && lane == trace->lane
            ? sample3DLaneTraced(tex, s, lane3(p, lane), lambda[lane], offset, *trace)
            : sample3DLane(tex, s, lane3(p, lane), lambda[lane], offset);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

}  // namespace detail

// --- Lookups (sampler3D)
// --------------------------------------------------------------------------

/// texture(sampler3D, P [, bias]): implicit LOD from the quad's derivatives of P.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const Texture3D& tex, const Sampler3D& s, const glm::vec<3, T>& p,
                              float bias = 0.0f) {
  const T lambda =
      detail::biasAndClamp(s.sampler, detail::implicitLambda3D(tex, s.sampler, p), bias);
  return detail::sample3D(tex, s, p, lambda);
}

/// textureOffset(sampler3D, P, offset [, bias]): `offset` added to the integer texel coordinates
/// of every level read (docs/sampling.md, Offsets).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureOffset(const Texture3D& tex, const Sampler3D& s,
                                    const glm::vec<3, T>& p, glm::ivec3 offset, float bias = 0.0f) {
  const T lambda =
      detail::biasAndClamp(s.sampler, detail::implicitLambda3D(tex, s.sampler, p), bias);
  return detail::sample3D(tex, s, p, lambda, offset);
}

/// textureLodOffset(sampler3D, P, lod, offset).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLodOffset(const Texture3D& tex, const Sampler3D& s,
                                       const glm::vec<3, T>& p, std::type_identity_t<T> lod,
                                       glm::ivec3 offset) {
  return detail::sample3D(tex, s, p, detail::biasAndClamp(s.sampler, lod, 0.0f), offset);
}

/// textureGradOffset(sampler3D, P, dPdx, dPdy, offset).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGradOffset(const Texture3D& tex, const Sampler3D& s,
                                        const glm::vec<3, T>& p, const glm::vec<3, T>& dPdx,
                                        const glm::vec<3, T>& dPdy, glm::ivec3 offset) {
  const T base = detail::lambdaBase3DLanes(tex, s.sampler, dPdx, dPdy);
  return detail::sample3D(tex, s, p, detail::biasAndClamp(s.sampler, base, 0.0f), offset);
}

/// textureLod(sampler3D, P, lod).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const Texture3D& tex, const Sampler3D& s, const glm::vec<3, T>& p,
                                 std::type_identity_t<T> lod) {
  return detail::sample3D(tex, s, p, detail::biasAndClamp(s.sampler, lod, 0.0f));
}

/// textureGrad(sampler3D, P, dPdx, dPdy).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const Texture3D& tex, const Sampler3D& s, const glm::vec<3, T>& p,
                                  const glm::vec<3, T>& dPdx, const glm::vec<3, T>& dPdy) {
  const T base = detail::lambdaBase3DLanes(tex, s.sampler, dPdx, dPdy);
  return detail::sample3D(tex, s, p, detail::biasAndClamp(s.sampler, base, 0.0f));
}

/// textureQueryLod(sampler3D, P): x = level accessed, y = lambda' (as the 2D overload).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const Texture3D& tex, const Sampler3D& s,
                                      const glm::vec<3, T>& p) {
  return detail::queryLod(s.sampler, detail::implicitLambda3D(tex, s.sampler, p), tex.levels());
}

/// texelFetch(sampler3D, P, lod): one texel, no filtering; coordinates outside the level (or a
/// level outside the chain) give 0.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texelFetch(const Texture3D& tex, qint_for<T> x, qint_for<T> y, qint_for<T> z,
                                 int lod) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    glm::vec4 t(0.0f);
    if (lod >= 0 && lod < tex.levels() && x[lane] >= 0 && y[lane] >= 0 && z[lane] >= 0 &&
        x[lane] < tex.width(lod) && y[lane] < tex.height(lod) && z[lane] < tex.depth(lod))
      t = tex.texel(lod, x[lane], y[lane], z[lane]);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = t[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

/// texelFetchOffset(sampler3D, P, lod, offset): texelFetch at P + offset.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texelFetchOffset(const Texture3D& tex, qint_for<T> x, qint_for<T> y,
                                       qint_for<T> z, int lod, glm::ivec3 offset) {
  using I = qint_for<T>;
  return texelFetch<T>(tex, x + I(offset.x), y + I(offset.y), z + I(offset.z), lod);
}

inline glm::ivec3 textureSize(const Texture3D& tex, int lod) {
  return glm::ivec3(tex.width(lod), tex.height(lod), tex.depth(lod));
}
inline int textureQueryLevels(const Texture3D& tex) { return tex.levels(); }

}  // namespace tessera
