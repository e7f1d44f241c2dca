// Samplers and texture lookups, under GLSL's names, for fragment functors on quads.
//
// The rules are the Vulkan specification's ("Texel Input Operations" through "Texel Filtering"):
//   - scale factor: rho = max(sqrt(dudx^2 + dvdx^2), sqrt(dudy^2 + dvdy^2)) in texels of level 0
//     (LodApproximation::maxAbs switches to max(|dudx|, |dvdx|, |dudy|, |dvdy|), as some GPUs do);
//   - lambda_base = log2(rho); lambda' = lambda_base + clamp(mipLodBias + shader bias, -16, 16);
//     lambda = clamp(lambda', minLod, maxLod);
//   - lambda <= 0 magnifies (magFilter), else minifies (minFilter);
//   - level: d = clamp(lambda, 0, levels - 1); nearest mipmapping takes level ceil(d + 0.5) - 1,
//     linear takes floor(d) and the next level and mixes them by fract(d);
//   - texel coordinates u = s * width, v = t * height of the level; nearest takes floor(u);
//     linear takes floor(u - 0.5) and the next texel with weight fract(u - 0.5);
//   - wrap modes on integer texel coordinates as the spec's table defines them; clampToBorder reads
//     the border colour outside.
// Implicit derivatives (texture()) come from the quad, as on a GPU: by default one LOD per quad
// from the coarse derivatives (llvmpipe does the same); LodDerivatives::perPixel uses each lane's
// fine derivatives instead.
//
// Two implementations compute every lookup: the SIMD lanes use an SSE2 kernel, the scalar lanes a
// plain per-lane reference; they perform the same float operations and return the same bits.
#pragma once

#include <glm/glm.hpp>

#include "tessera/shading/derivatives.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/lanes.h"
#include "tessera/shading/texture.h"

namespace tessera {

enum class Filter { nearest, linear };
/// `none` samples level 0 only (glTF/GL's NEAREST and LINEAR minification filters).
enum class MipmapMode { none, nearest, linear };
enum class AddressMode { repeat, mirroredRepeat, clampToEdge, clampToBorder, mirrorClampToEdge };
enum class LodApproximation { exact, maxAbs };
enum class LodDerivatives { perQuad, perPixel };

/// Sampler state (Vulkan's VkSamplerCreateInfo, less what later issues add).
struct Sampler {
  Filter magFilter = Filter::linear;
  Filter minFilter = Filter::linear;
  MipmapMode mipmapMode = MipmapMode::linear;
  AddressMode addressModeU = AddressMode::repeat;
  AddressMode addressModeV = AddressMode::repeat;
  float mipLodBias = 0.0f;
  float minLod = 0.0f;
  float maxLod = 1000.0f;
  glm::vec4 borderColor{0.0f};
  LodApproximation lodApproximation = LodApproximation::exact;
  LodDerivatives lodDerivatives = LodDerivatives::perQuad;
};

/// Largest |mipLodBias + bias| (Vulkan's maxSamplerLodBias on common desktop GPUs).
inline constexpr float kMaxSamplerLodBias = 16.0f;

namespace detail {

/// Whether the SIMD lanes' sampler uses its AVX2 kernels (on CPUs that have AVX2; the environment
/// variable TESSERA_AVX2=0 turns them off). Same bits either way; the switch is for tests.
bool avx2Enabled();
void setAvx2Enabled(bool on);

/// Filters lanes at normalized (s, t) with per-lane lambda (bias and clamps already applied).
/// Explicitly instantiated for simd::qfloat and scalar::qfloat in sampler.cpp.
template <class T>
glm::vec<4, T> sample2D(const Texture2D& tex, const Sampler& s, T u, T v, T lambda);

/// lambda_base from the derivatives of (s, t) in normalized coordinates.
template <class T>
inline T lambdaBase(const Sampler& s, T dsdx, T dtdx, T dsdy, T dtdy, float width, float height) {
  T dudx = dsdx * T(width), dvdx = dtdx * T(height);
  T dudy = dsdy * T(width), dvdy = dtdy * T(height);
  T rho;
  if (s.lodApproximation == LodApproximation::exact) {
    // max(sqrt(a), sqrt(b)) == sqrt(max(a, b)) exactly (sqrt is monotonic and correctly rounded):
    // one square root instead of two.
    rho = sqrt(max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy));
  } else {
    rho = max(max(abs(dudx), abs(dvdx)), max(abs(dudy), abs(dvdy)));
  }
  return log2(rho);
}

template <class T>
inline T biasAndClamp(const Sampler& s, T lambdaBase, float shaderBias) {
  float bias = s.mipLodBias + shaderBias;
  bias = bias < -kMaxSamplerLodBias ? -kMaxSamplerLodBias
                                    : (bias > kMaxSamplerLodBias ? kMaxSamplerLodBias : bias);
  T l = lambdaBase + T(bias);
  // max first, then min: lambda > maxLod gives maxLod even when minLod > maxLod (undefined in
  // the spec; this choice is documented and stable). NaN (zero derivatives give -inf, not NaN)
  // becomes minLod.
  l = max(l, T(s.minLod));
  return min(l, T(s.maxLod));
}

template <class T>
inline T implicitLambda(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv) {
  if (s.lodDerivatives == LodDerivatives::perQuad) {
    return lambdaBase(s, dFdxCoarse(uv.x), dFdxCoarse(uv.y), dFdyCoarse(uv.x), dFdyCoarse(uv.y),
                      float(tex.width()), float(tex.height()));
  }
  return lambdaBase(s, dFdxFine(uv.x), dFdxFine(uv.y), dFdyFine(uv.x), dFdyFine(uv.y),
                    float(tex.width()), float(tex.height()));
}

}  // namespace detail

/// texture(sampler2D, P [, bias]): implicit LOD from the quad's derivatives of P.
template <class T>
  requires is_quad_lane_v<T>
inline glm::vec<4, T> texture(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                              float bias = 0.0f) {
  T lambda = detail::biasAndClamp(s, detail::implicitLambda(tex, s, uv), bias);
  return detail::sample2D(tex, s, uv.x, uv.y, lambda);
}

/// textureLod(sampler2D, P, lod): explicit level of detail (the sampler's bias still applies,
/// as in Vulkan).
template <class T>
  requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                                 std::type_identity_t<T> lod) {
  T lambda = detail::biasAndClamp(s, lod, 0.0f);
  return detail::sample2D(tex, s, uv.x, uv.y, lambda);
}

/// textureGrad(sampler2D, P, dPdx, dPdy): explicit derivatives, per lane.
template <class T>
  requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                                  const glm::vec<2, T>& dPdx, const glm::vec<2, T>& dPdy) {
  T base = detail::lambdaBase(s, dPdx.x, dPdx.y, dPdy.x, dPdy.y, float(tex.width()),
                              float(tex.height()));
  return detail::sample2D(tex, s, uv.x, uv.y, detail::biasAndClamp(s, base, 0.0f));
}

/// textureQueryLod: x = the mipmap level that would be accessed (relative to level 0; with
/// nearest mipmapping the chosen level, with linear the fractional d, with none 0), y = lambda'
/// (biased, before the min/max LOD clamp), as GLSL defines it.
template <class T>
  requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const Texture2D& tex, const Sampler& s,
                                      const glm::vec<2, T>& uv) {
  T base = detail::implicitLambda(tex, s, uv);
  float bias = s.mipLodBias;
  bias = bias < -kMaxSamplerLodBias ? -kMaxSamplerLodBias
                                    : (bias > kMaxSamplerLodBias ? kMaxSamplerLodBias : bias);
  T lambdaPrime = base + T(bias);
  T lambda = detail::biasAndClamp(s, base, 0.0f);
  T d = min(max(lambda, T(0.0f)), T(float(tex.levels() - 1)));
  T level;
  switch (s.mipmapMode) {
    case MipmapMode::none: level = T(0.0f); break;
    case MipmapMode::nearest: level = ceil(d + T(0.5f)) - T(1.0f); break;
    default: level = d; break;
  }
  return glm::vec<2, T>(level, lambdaPrime);
}

/// texelFetch(sampler2D, P, lod): one texel, no filtering; coordinates outside the level give 0.
template <class T>
  requires is_quad_lane_v<T>
inline glm::vec<4, T> texelFetch(const Texture2D& tex, qint_for<T> x, qint_for<T> y, int lod) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    glm::vec4 t(0.0f);
    if (lod >= 0 && lod < tex.levels() && x[lane] >= 0 && y[lane] >= 0 &&
        x[lane] < tex.width(lod) && y[lane] < tex.height(lod))
      t = tex.texel(lod, x[lane], y[lane]);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = t[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

inline glm::ivec2 textureSize(const Texture2D& tex, int lod) {
  return glm::ivec2(tex.width(lod), tex.height(lod));
}
inline int textureQueryLevels(const Texture2D& tex) { return tex.levels(); }

}  // namespace tessera
