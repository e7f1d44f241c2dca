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
//     the border colour outside;
//   - anisotropic filtering (Sampler::maxAnisotropy > 1): the spec's example rule, N = ceil(eta)
//     isotropic samples along the major screen axis, eta = min(rho_max / rho_min, maxAnisotropy),
//     lambda_base = log2(rho_max / eta);
//   - offsets (textureOffset, ...) are added to the integer texel coordinates; textureGather
//     returns the 2 x 2 linear footprint of level 0 in the spec's order i0j1, i1j1, i1j0, i0j0;
//   - Sampler::subTexelPrecisionBits / mipmapPrecisionBits quantize the filter fractions as GPUs
//     do (0, the default, keeps full float).
// docs/sampling.md states every rule and choice.
// Implicit derivatives (texture()) come from the quad, as on a GPU: by default one LOD per quad
// from the coarse derivatives (llvmpipe does the same); LodDerivatives::perPixel uses each lane's
// fine derivatives instead.
//
// Two implementations compute every lookup: the SIMD lanes use an SSE2 kernel, the scalar lanes a
// plain per-lane reference; they perform the same float operations and return the same bits.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <type_traits>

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
/// The LOD of an anisotropic lookup: the spec's lambda_base = log2(rho_max / eta) (`ratio`, the
/// default), or log2(rho_max / N) with the sample count N = ceil(eta) in place of eta
/// (`sampleCount`, which the spec allows: "an implementation may use N as an approximation of
/// eta"). They agree whenever eta is an integer (e.g. clamped to maxAnisotropy).
enum class AnisotropyLod { ratio, sampleCount };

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
  /// Anisotropic filtering of 2D lookups with derivatives (texture, textureGrad and their Offset
  /// forms): 1 is off (Vulkan's anisotropyEnable = false); values are clamped to
  /// [1, kMaxSamplerAnisotropy]. Cube and 3D lookups ignore it.
  float maxAnisotropy = 1.0f;
  AnisotropyLod anisotropyLod = AnisotropyLod::ratio;
  /// Vulkan's subTexelPrecisionBits: 0 (the default) keeps the linear filter's fractions in full
  /// float; 1..16 snaps u - 0.5 and v - 0.5 (and w - 0.5 in 3D) to the nearest multiple of 2^-bits
  /// before the integer coordinates and fractions are taken, so every weight is a multiple of
  /// 2^-bits (GPUs have 8; Vulkan requires at least 4). Nearest filtering is not affected.
  int subTexelPrecisionBits = 0;
  /// Vulkan's mipmapPrecisionBits: 0 keeps the mip fraction delta in full float; 1..16 snaps d to
  /// the nearest multiple of 2^-bits for MipmapMode::linear (GPUs have 8; Vulkan requires 4).
  int mipmapPrecisionBits = 0;
};

/// Largest |mipLodBias + bias| (Vulkan's maxSamplerLodBias on common desktop GPUs).
inline constexpr float kMaxSamplerLodBias = 16.0f;
/// Largest maxAnisotropy (Vulkan's maxSamplerAnisotropy on desktop GPUs).
inline constexpr float kMaxSamplerAnisotropy = 16.0f;

namespace detail {

/// Whether the SIMD lanes use the AVX2 kernels, the sampler's and pass 1 of hidden-surface removal
/// (on CPUs that have AVX2 and POPCNT; the environment
/// variable TESSERA_AVX2=0 turns them off). Same bits either way; the switch is for tests.
bool avx2Enabled();
void setAvx2Enabled(bool on);

/// A precision-bits setting as used: 0 (off) or 1..16.
constexpr int precisionBits(int bits) { return bits <= 0 ? 0 : (bits > 16 ? 16 : bits); }
/// The effective maxAnisotropy: clamped to [1, 16], NaN gives 1 (off).
constexpr float effectiveMaxAnisotropy(float a) {
  return a > 1.0f ? (a < kMaxSamplerAnisotropy ? a : kMaxSamplerAnisotropy) : 1.0f;
}
/// The sub-texel / mip-fraction snap: x rounded to the nearest multiple of 2^-bits (halves up),
/// or x unchanged when bits is 0. Lanes and floats take the same operations.
template <class T>
inline T snapToBits(T x, int bits) {
  if (bits == 0) return x;
  const float scale = float(1 << bits);
  return floor(x * T(scale) + T(0.5f)) * T(1.0f / scale);
}

/// Filters lanes at normalized (s, t) with per-lane lambda (bias and clamps already applied);
/// `offset` is added to the integer texel coordinates (textureOffset and friends).
/// Explicitly instantiated for simd::qfloat and scalar::qfloat in sampler.cpp.
template <class T>
glm::vec<4, T> sample2D(const Texture2D& tex, const Sampler& s, T u, T v, T lambda,
                        glm::ivec2 offset = glm::ivec2(0));

/// sample2D with a guess of floor(lambda) (the level to start reading before lambda is known).
/// Same result as sample2D for any guess; a right one is faster.
glm::vec<4, simd::qfloat> sample2DHinted(const Texture2D& tex, const Sampler& s, simd::qfloat u,
                                         simd::qfloat v, simd::qfloat lambda, glm::ivec2 offset,
                                         int levelHint);

/// One lane of textureGather: the component `comp` of the four texels of level 0's linear 2 x 2
/// footprint at (s, t), in the order (i0, j1), (i1, j1), (i1, j0), (i0, j0), each texel moved by
/// `offset`; or, with `offsets` (textureGatherOffsets), texel k is (i0, j0) + offsets[k].
glm::vec4 gatherLane(const Texture2D& tex, const Sampler& s, float sc, float tc, int comp,
                     glm::ivec2 offset, const glm::ivec2* offsets);

/// The table of lodHalfLog2: for c_j = 1 + j / 128, log2(c_j) and 1 / c_j rounded to float.
/// Built by the compiler (constant evaluation of +, -, *, / in double is IEEE's, so the table is
/// the same bits with every compiler and on every machine): ln c = 2 atanh(t), t = (c - 1)/(c + 1)
/// <= 1/3, summed to t^51 (truncation below 1e-24).
struct HalfLog2Table {
  float log2c[128];
  float invc[128];
};
constexpr HalfLog2Table makeHalfLog2Table() {
  HalfLog2Table table{};
  for (int j = 0; j < 128; ++j) {
    const double c = 1.0 + double(j) / 128.0, t = (c - 1.0) / (c + 1.0), t2 = t * t;
    double sum = 0.0, power = t;
    for (int k = 0; k < 26; ++k, power *= t2) sum += power / double(2 * k + 1);
    table.log2c[j] = float(2.0 * sum / 0.69314718055994530942);
    table.invc[j] = float(1.0 / c);
  }
  return table;
}
inline constexpr HalfLog2Table kHalfLog2Table = makeHalfLog2Table();

/// log2(x) / 2, i.e. log2(sqrt(x)), for the isotropic LOD lambda_base = log2(rho) from
/// x = rho^2: no square root and no division on the lookup's critical path. x = 2^e m with
/// m in [c_j, c_j + 2^-7); log2(x) = e + log2(c_j) + log2(1 + r), r = (m - c_j) / c_j (m - c_j
/// is exact), the last by its series to r^4 (truncation below 1e-11). Absolute error below 2^-23
/// where |lambda| < 1 and below one ulp of lambda beyond; exact at powers of two (where lambda is
/// a multiple of 1/2). 0 -> -inf, +inf -> +inf, negative or NaN -> NaN.
inline float lodHalfLog2(float x) {
  uint32_t b = std::bit_cast<uint32_t>(x);
  if (b - 1u >= 0x7f7fffffu) [[unlikely]] {  // 0, +inf, NaN, negative (the sign bit)
    if (x == 0.0f) return -__builtin_inff();
    return x > 0.0f ? x : __builtin_nanf("");
  }
  int e = int(b >> 23) - 127;
  if (b < 0x00800000u) [[unlikely]] {  // subnormal: scale by 2^23 (exact)
    b = std::bit_cast<uint32_t>(x * 8388608.0f);
    e = int(b >> 23) - 127 - 23;
  }
  const uint32_t j = (b >> 16) & 127u;
  const float m = std::bit_cast<float>((b & 0x007fffffu) | 0x3f800000u);
  const float c = std::bit_cast<float>(0x3f800000u | (j << 16));  // 1 + j / 128
  const float r = (m - c) * kHalfLog2Table.invc[j];
  // log2(1 + r) = r (k1 + k2 r + k3 r^2 + k4 r^3), k_n = (-1)^(n+1) / (n ln 2); Estrin's scheme.
  const float r2 = r * r;
  const float p = (1.44269504f + r * -0.72134752f) + r2 * (0.48089835f + r * -0.36067376f);
  // The fraction first (in [0, 1], error near 2^-24), then the exponent: one rounding of the sum.
  return 0.5f * (float(e) + (kHalfLog2Table.log2c[j] + r * p));
}

/// lodHalfLog2 on every lane (once when the lanes agree, as with per-quad derivatives).
template <class T>
inline T lodHalfLog2Lanes(T x) {
  if constexpr (std::is_same_v<T, float>) {
    return lodHalfLog2(x);
  } else {
    const float x0 = x[0];
    if (all(x == T(x0))) return T(lodHalfLog2(x0));
    alignas(16) float v[4];
    x.store(v);
    for (float& f : v) f = lodHalfLog2(f);
    return T::load(v);
  }
}

/// The isotropic scale factor from the derivatives of (s, t) in normalized coordinates, in the
/// form lambda_base is taken from: rho^2 for LodApproximation::exact (log2(max(sqrt(a), sqrt(b)))
/// = log2(max(a, b)) / 2, no square root), rho itself for maxAbs.
template <class T>
inline T scaleFactorForLod(const Sampler& s, T dsdx, T dtdx, T dsdy, T dtdy, float width,
                           float height) {
  T dudx = dsdx * T(width), dvdx = dtdx * T(height);
  T dudy = dsdy * T(width), dvdy = dtdy * T(height);
  if (s.lodApproximation == LodApproximation::exact)
    return max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
  return max(max(abs(dudx), abs(dvdx)), max(abs(dudy), abs(dvdy)));
}

/// lambda_base = log2(rho) from scaleFactorForLod's value.
template <class T>
inline T lambdaBaseFromScale(const Sampler& s, T scale) {
  return s.lodApproximation == LodApproximation::exact ? lodHalfLog2Lanes(scale) : log2(scale);
}

/// lambda_base from the derivatives of (s, t) in normalized coordinates (isotropic).
template <class T>
inline T lambdaBase(const Sampler& s, T dsdx, T dtdx, T dsdy, T dtdy, float width, float height) {
  return lambdaBaseFromScale(s, scaleFactorForLod(s, dsdx, dtdx, dsdy, dtdy, width, height));
}

/// The anisotropic footprint of one lookup (Vulkan's "Scale Factor Operation" and its example
/// anisotropic rule): rho_x, rho_y per screen axis (the sampler's LodApproximation),
/// eta = min(rho_max / rho_min, maxAnisotropy) (1 for a point footprint, maxAnisotropy for a
/// line), N = ceil(eta) samples along x when rho_x > rho_y, else along y, and
/// lambda_base = log2(rho_max / eta) (or / N, AnisotropyLod::sampleCount).
template <class T>
struct AnisoFootprint {
  T rhoX, rhoY;
  T eta;
  T lambdaBase;
  qint_for<T> samples;  // N, 1..16
  qbool_for<T> alongX;  // the major axis is screen x
};

template <class T>
inline AnisoFootprint<T> anisotropicFootprint(const Sampler& s, T dsdx, T dtdx, T dsdy, T dtdy,
                                              float width, float height) {
  const T dudx = dsdx * T(width), dvdx = dtdx * T(height);
  const T dudy = dsdy * T(width), dvdy = dtdy * T(height);
  AnisoFootprint<T> f;
  if (s.lodApproximation == LodApproximation::exact) {
    f.rhoX = sqrt(dudx * dudx + dvdx * dvdx);
    f.rhoY = sqrt(dudy * dudy + dvdy * dvdy);
  } else {
    f.rhoX = max(abs(dudx), abs(dvdx));
    f.rhoY = max(abs(dudy), abs(dvdy));
  }
  const T rhoMax = max(f.rhoX, f.rhoY), rhoMin = min(f.rhoX, f.rhoY);
  // rho_min = 0 gives +inf and eta = maxAnisotropy (a line footprint, as the spec says); NaN
  // (both zero, or NaN derivatives) gives maxAnisotropy by min's operand order and is then
  // replaced by 1: a point footprint is isotropic.
  T eta = min(rhoMax / rhoMin, T(effectiveMaxAnisotropy(s.maxAnisotropy)));
  eta = select(rhoMax > T(0.0f), eta, T(1.0f));
  f.eta = eta;
  const T n = ceil(eta);
  f.samples = toInt(n);
  f.alongX = f.rhoX > f.rhoY;
  f.lambdaBase = log2(rhoMax / (s.anisotropyLod == AnisotropyLod::ratio ? eta : n));
  return f;
}

template <class T>
inline T clampedBias(const Sampler& s, float shaderBias) {
  float bias = s.mipLodBias + shaderBias;
  bias = bias < -kMaxSamplerLodBias ? -kMaxSamplerLodBias
                                    : (bias > kMaxSamplerLodBias ? kMaxSamplerLodBias : bias);
  return T(bias);
}

template <class T>
inline T biasAndClamp(const Sampler& s, T lambdaBase, float shaderBias) {
  T l = lambdaBase + clampedBias<T>(s, shaderBias);
  // max first, then min: lambda > maxLod gives maxLod even when minLod > maxLod (undefined in
  // the spec; this choice is documented and stable). NaN (zero derivatives give -inf, not NaN)
  // becomes minLod.
  l = max(l, T(s.minLod));
  return min(l, T(s.maxLod));
}

/// A guess of floor(lambda) for lane 0: floor(log2(rho)) from the exponent bits of
/// scaleFactorForLod's value (halved for rho^2), plus floor of the clamped bias. Integer
/// operations only, so it is ready long before lambda; sample2DHinted checks it.
template <class T>
inline int levelHint(const Sampler& s, T scale, float shaderBias) {
  const int e = int((std::bit_cast<uint32_t>(scale[0]) >> 23) & 0xffu) - 127;
  const float b = clampedBias<float>(s, shaderBias);
  int fb = int(b);
  if (float(fb) > b) --fb;  // floor
  return (s.lodApproximation == LodApproximation::exact ? e >> 1 : e) + fb;
}

/// textureQueryLod's pair from lambda_base, for every texture type (GLSL's textureQueryLod and
/// its ComputeAccessedLod pseudo-code): y = lambda', the biased LOD before the minLod/maxLod
/// clamp; x = the level accessed: lambda clamped to [minLod, maxLod] and to [0, levels - 1], then
/// 0 without mipmapping, ceil(d + 0.5) - 1 for nearest mipmapping, d for linear (d snapped as the
/// lookup snaps it with mipmapPrecisionBits).
template <class T>
inline glm::vec<2, T> queryLod(const Sampler& s, T base, int levels) {
  const T lambdaPrime = base + clampedBias<T>(s, 0.0f);
  const T lambda = biasAndClamp(s, base, 0.0f);
  const T d = min(max(lambda, T(0.0f)), T(float(levels - 1)));
  T level;
  switch (s.mipmapMode) {
    case MipmapMode::none:
      level = T(0.0f);
      break;
    case MipmapMode::nearest:
      level = ceil(d + T(0.5f)) - T(1.0f);
      break;
    default:
      level = snapToBits(d, precisionBits(s.mipmapPrecisionBits));
      break;
  }
  return glm::vec<2, T>(level, lambdaPrime);
}

/// An anisotropic lookup from its footprint: the mean of N isotropic lookups (sample2D, with
/// lambda from the footprint) at P + (i / (N + 1) - 1/2) dP/d(major axis), i = 1..N, summed in
/// order of i and divided by N. Lanes with N = 1 read P itself. Both lane types run this same
/// code over sample2D, so they agree to the bit when sample2D does.
template <class T>
inline glm::vec<4, T> sample2DAniso(const Texture2D& tex, const Sampler& s, T u, T v, T lambda,
                                    const AnisoFootprint<T>& f, T dsdx, T dtdx, T dsdy, T dtdy,
                                    glm::ivec2 offset) {
  using I = qint_for<T>;
  int nmax = 1;
  for (int lane = 0; lane < 4; ++lane) nmax = f.samples[lane] > nmax ? f.samples[lane] : nmax;
  if (nmax == 1) return sample2D(tex, s, u, v, lambda, offset);
  const T du = select(f.alongX, dsdx, dsdy), dv = select(f.alongX, dtdx, dtdy);
  const T nPlus1 = toFloat(f.samples + I(1));
  const auto single = f.samples == I(1);
  glm::vec<4, T> acc(T(0.0f));
  for (int i = 1; i <= nmax; ++i) {
    const T t = T(float(i)) / nPlus1 - T(0.5f);
    const T ui = select(single, u, u + t * du), vi = select(single, v, v + t * dv);
    const glm::vec<4, T> r = sample2D(tex, s, ui, vi, lambda, offset);
    const auto active = !(I(i) > f.samples);
    for (int ch = 0; ch < 4; ++ch) acc[ch] = select(active, acc[ch] + r[ch], acc[ch]);
  }
  const T n = toFloat(f.samples);
  return glm::vec<4, T>(acc.x / n, acc.y / n, acc.z / n, acc.w / n);
}

/// The anisotropic branch of sampleWithDerivatives, kept out of line so that the isotropic
/// lookup stays small enough to inline into the functor.
template <class T>
[[gnu::noinline]] glm::vec<4, T> sampleAnisotropic(const Texture2D& tex, const Sampler& s,
                                                   const glm::vec<2, T>& uv, T dsdx, T dtdx, T dsdy,
                                                   T dtdy, float bias, glm::ivec2 offset) {
  const AnisoFootprint<T> f =
      anisotropicFootprint(s, dsdx, dtdx, dsdy, dtdy, float(tex.width()), float(tex.height()));
  return sample2DAniso(tex, s, uv.x, uv.y, biasAndClamp(s, f.lambdaBase, bias), f, dsdx, dtdx, dsdy,
                       dtdy, offset);
}

/// A lookup with derivatives (texture, textureGrad): isotropic, or anisotropic when the sampler
/// asks for it.
template <class T>
inline glm::vec<4, T> sampleWithDerivatives(const Texture2D& tex, const Sampler& s,
                                            const glm::vec<2, T>& uv, T dsdx, T dtdx, T dsdy,
                                            T dtdy, float bias, glm::ivec2 offset) {
  if (effectiveMaxAnisotropy(s.maxAnisotropy) > 1.0f) [[unlikely]]
    return sampleAnisotropic(tex, s, uv, dsdx, dtdx, dsdy, dtdy, bias, offset);
  const T scale =
      scaleFactorForLod(s, dsdx, dtdx, dsdy, dtdy, float(tex.width()), float(tex.height()));
  const T lambda = biasAndClamp(s, lambdaBaseFromScale(s, scale), bias);
  if constexpr (std::is_same_v<T, simd::qfloat>) {
    if (s.lodDerivatives == LodDerivatives::perQuad)
      return sample2DHinted(tex, s, uv.x, uv.y, lambda, offset, levelHint(s, scale, bias));
  }
  return sample2D(tex, s, uv.x, uv.y, lambda, offset);
}

/// The implicit derivatives of a quad's (s, t): coarse (one per quad) or fine (per row/column).
template <class T>
inline void implicitDerivatives(const Sampler& s, const glm::vec<2, T>& uv, T& dsdx, T& dtdx,
                                T& dsdy, T& dtdy) {
  if (s.lodDerivatives == LodDerivatives::perQuad) {
    dsdx = dFdxCoarse(uv.x), dtdx = dFdxCoarse(uv.y);
    dsdy = dFdyCoarse(uv.x), dtdy = dFdyCoarse(uv.y);
  } else {
    dsdx = dFdxFine(uv.x), dtdx = dFdxFine(uv.y);
    dsdy = dFdyFine(uv.x), dtdy = dFdyFine(uv.y);
  }
}

/// The implicit lambda_base of a quad (anisotropic when the sampler asks for it).
template <class T>
inline T implicitLambda(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv) {
  T dsdx, dtdx, dsdy, dtdy;
  implicitDerivatives(s, uv, dsdx, dtdx, dsdy, dtdy);
  const float w = float(tex.width()), h = float(tex.height());
  if (effectiveMaxAnisotropy(s.maxAnisotropy) > 1.0f)
    return anisotropicFootprint(s, dsdx, dtdx, dsdy, dtdy, w, h).lambdaBase;
  return lambdaBase(s, dsdx, dtdx, dsdy, dtdy, w, h);
}

template <class T>
inline glm::vec<4, T> gather(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                             int comp, glm::ivec2 offset, const glm::ivec2* offsets) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    const glm::vec4 r = gatherLane(tex, s, uv.x[lane], uv.y[lane], comp, offset, offsets);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

}  // namespace detail

/// texture(sampler2D, P [, bias]): implicit LOD from the quad's derivatives of P.
template <class T>
requires is_quad_lane_v<T>
[[gnu::always_inline]] inline glm::vec<4, T> texture(const Texture2D& tex, const Sampler& s,
                                                     const glm::vec<2, T>& uv, float bias = 0.0f) {
  T dsdx, dtdx, dsdy, dtdy;
  detail::implicitDerivatives(s, uv, dsdx, dtdx, dsdy, dtdy);
  return detail::sampleWithDerivatives(tex, s, uv, dsdx, dtdx, dsdy, dtdy, bias, glm::ivec2(0));
}

/// textureOffset(sampler2D, P, offset [, bias]): texture() with `offset` added to the integer
/// texel coordinates of every level read (GLSL requires a constant offset in
/// [-8, 7], gl_MinProgramTexelOffset..gl_MaxProgramTexelOffset; any value works here).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureOffset(const Texture2D& tex, const Sampler& s,
                                    const glm::vec<2, T>& uv, glm::ivec2 offset,
                                    float bias = 0.0f) {
  T dsdx, dtdx, dsdy, dtdy;
  detail::implicitDerivatives(s, uv, dsdx, dtdx, dsdy, dtdy);
  return detail::sampleWithDerivatives(tex, s, uv, dsdx, dtdx, dsdy, dtdy, bias, offset);
}

/// textureLod(sampler2D, P, lod): explicit level of detail (the sampler's bias still applies,
/// as in Vulkan). No derivatives, so never anisotropic.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLod(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                                 std::type_identity_t<T> lod) {
  T lambda = detail::biasAndClamp(s, lod, 0.0f);
  return detail::sample2D(tex, s, uv.x, uv.y, lambda);
}

/// textureLodOffset(sampler2D, P, lod, offset).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureLodOffset(const Texture2D& tex, const Sampler& s,
                                       const glm::vec<2, T>& uv, std::type_identity_t<T> lod,
                                       glm::ivec2 offset) {
  return detail::sample2D(tex, s, uv.x, uv.y, detail::biasAndClamp(s, lod, 0.0f), offset);
}

/// textureGrad(sampler2D, P, dPdx, dPdy): explicit derivatives, per lane.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGrad(const Texture2D& tex, const Sampler& s, const glm::vec<2, T>& uv,
                                  const glm::vec<2, T>& dPdx, const glm::vec<2, T>& dPdy) {
  return detail::sampleWithDerivatives(tex, s, uv, dPdx.x, dPdx.y, dPdy.x, dPdy.y, 0.0f,
                                       glm::ivec2(0));
}

/// textureGradOffset(sampler2D, P, dPdx, dPdy, offset).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGradOffset(const Texture2D& tex, const Sampler& s,
                                        const glm::vec<2, T>& uv, const glm::vec<2, T>& dPdx,
                                        const glm::vec<2, T>& dPdy, glm::ivec2 offset) {
  return detail::sampleWithDerivatives(tex, s, uv, dPdx.x, dPdx.y, dPdy.x, dPdy.y, 0.0f, offset);
}

/// textureQueryLod: x = the mipmap level that would be accessed (relative to level 0; with
/// nearest mipmapping the chosen level, with linear the fractional d, with none 0), y = lambda'
/// (biased, before the min/max LOD clamp), as GLSL's textureQueryLod defines it. With
/// anisotropic filtering, lambda_base is the anisotropic one (log2(rho_max / eta)).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<2, T> textureQueryLod(const Texture2D& tex, const Sampler& s,
                                      const glm::vec<2, T>& uv) {
  return detail::queryLod(s, detail::implicitLambda(tex, s, uv), tex.levels());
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

/// texelFetchOffset(sampler2D, P, lod, offset): texelFetch at P + offset.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> texelFetchOffset(const Texture2D& tex, qint_for<T> x, qint_for<T> y, int lod,
                                       glm::ivec2 offset) {
  return texelFetch<T>(tex, x + qint_for<T>(offset.x), y + qint_for<T>(offset.y), lod);
}

/// textureGather(sampler2D, P [, comp]): component `comp` (0..3 = R, G, B, A; clamped) of the
/// four texels that linear filtering of level 0 would read, in the spec's order
/// (i0, j1), (i1, j1), (i1, j0), (i0, j0) as x, y, z, w. The sampler's address modes and border
/// colour apply; its filters, LOD and anisotropy do not.
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGather(const Texture2D& tex, const Sampler& s,
                                    const glm::vec<2, T>& uv, int comp = 0) {
  return detail::gather(tex, s, uv, comp, glm::ivec2(0), nullptr);
}

/// textureGatherOffset(sampler2D, P, offset [, comp]): the footprint moved by `offset` texels
/// (GLSL: [-32, 31], gl_Min/MaxProgramTextureGatherOffset).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGatherOffset(const Texture2D& tex, const Sampler& s,
                                          const glm::vec<2, T>& uv, glm::ivec2 offset,
                                          int comp = 0) {
  return detail::gather(tex, s, uv, comp, offset, nullptr);
}

/// textureGatherOffsets(sampler2D, P, offsets[4] [, comp]): texel k is (i0, j0) + offsets[k]
/// (the spec's ConstOffsets form).
template <class T>
requires is_quad_lane_v<T>
inline glm::vec<4, T> textureGatherOffsets(const Texture2D& tex, const Sampler& s,
                                           const glm::vec<2, T>& uv,
                                           const std::array<glm::ivec2, 4>& offsets, int comp = 0) {
  return detail::gather(tex, s, uv, comp, glm::ivec2(0), offsets.data());
}

inline glm::ivec2 textureSize(const Texture2D& tex, int lod) {
  return glm::ivec2(tex.width(lod), tex.height(lod));
}
inline int textureQueryLevels(const Texture2D& tex) { return tex.levels(); }

}  // namespace tessera
