// Pre-filtered environment maps (the CubeMapGen / cmft toolset): the convolutions that turn a
// radiance cube into what glossy, diffuse and pbr look up with one textureLod.
//
// Every filter integrates over the source cube's texels, each weighted by its exact solid angle
// (envmap.h, cubeTexelSolidAngle), across face edges as the sphere has no edges: the output is
// continuous across the cube's seams. Each output texel is computed on its own from its centre's
// direction, so the result is the same bits with any thread count. Each output is normalized by
// the discrete sum of its weights: a constant environment filters to that constant. Bad arguments
// (an empty cube, a size outside 1..16384, more levels than the chain of `size`) throw
// std::invalid_argument. How it is made fast: env_filter.cpp.
//
//   phong       level l holds the normalized Phong lobe (n + 1) / 2pi max(0, dot(r, w))^n around r,
//               n = phongExponent(l): cmft's glossScale/glossBias mapping
//                 n(l) = 2^(glossScale (1 - l / (levels - 1)) + glossBias)
//               (10 and 1 by default: n from 2048 at level 0 down to 2 at the last level). A shader
//               looks up textureLod(R, phongLevel(n)). The lobe is cut where cos^n < 1e-4 (the
//               normalized lobe's energy beyond is below 1e-4).
//   ggx         level l holds the split-sum's pre-filtered radiance for roughness l / (levels - 1)
//               (Karis 2013, with n = v = r): the integral of D_GGX(h) max(0, n.l) L(l), alpha =
//               roughness^2, over the cone holding 99 % of D(h) (n.h) dh (GGX's tails are heavy;
//               the 1 % left out is renormalized away). Level 0 (roughness 0, a mirror) is the
//               solid-angle-weighted mean of the source texels inside each output texel.
//   irradiance  (1 / pi) integral L(w) max(0, n.w) dw for every n: the Lambertian diffuse term
//               (albedo x this), by brute force over the source's 32-texel level.
//   sh          the nine spherical-harmonic coefficients of the radiance (bands 0..2) and the
//               irradiance they give (Ramamoorthi and Hanrahan 2001).
#pragma once

#include <array>
#include <cstdint>
#include <functional>

#include <glm/glm.hpp>

#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"

namespace tessera::techniques::env {

/// Called now and then with the fraction done (0..1), from the calling thread.
using Progress = std::function<void(double fraction)>;

struct PhongOptions {
  int32_t size = 256;  ///< texels per face of level 0
  int levels = 8;      ///< levels written (at most the full chain of `size`)
  double glossScale = 10.0, glossBias = 1.0;
};
/// The exponent n of level `level` of `levels`.
double phongExponent(int level, int levels, double glossScale = 10.0, double glossBias = 1.0);
/// The (fractional) level whose exponent is n: the inverse of phongExponent, clamped to the chain.
double phongLevel(double exponent, int levels, double glossScale = 10.0, double glossBias = 1.0);
/// Pre-filters `radiance` (any size, linear) with the Phong lobe: RGBA32F, `levels` levels.
TextureCube filterPhong(const TextureCube& radiance, const PhongOptions& options,
                        const Progress& progress = {});

struct GgxOptions {
  int32_t size = 256;
  int levels = 8;
};
/// Pre-filters `radiance` with the GGX lobe: level l for roughness l / (levels - 1). RGBA32F.
TextureCube filterGgx(const TextureCube& radiance, const GgxOptions& options,
                      const Progress& progress = {});

/// The irradiance cube of `radiance`, `size` texels per face, one level, RGBA32F.
TextureCube filterIrradiance(const TextureCube& radiance, int32_t size = 64,
                             const Progress& progress = {});

/// Nine RGB coefficients of the radiance, in the order (l, m) = (0,0), (1,-1), (1,0), (1,1),
/// (2,-2), (2,-1), (2,0), (2,1), (2,2), with the real basis of Ramamoorthi and Hanrahan (their
/// eq. 3 on world x, y, z: Y_1,-1 = 0.4886 y, Y_1,0 = 0.4886 z, Y_2,0 = 0.3154 (3 z^2 - 1), ...),
/// projected from level 0 with exact texel solid angles.
struct SphericalHarmonics9 {
  std::array<glm::dvec3, 9> c{};
};
SphericalHarmonics9 projectSH9(const TextureCube& radiance);
/// The irradiance (1 / pi) E(n) the coefficients give for a unit normal n.
glm::dvec3 irradianceSH9(const SphericalHarmonics9& sh, glm::dvec3 n);
/// A cube of irradianceSH9, `size` texels per face, one level, RGBA32F.
TextureCube irradianceCubeSH9(const SphericalHarmonics9& sh, int32_t size = 64);

/// The split-sum's BRDF table (Karis 2013): texel (i, j) at n.v = (i + 0.5) / size, roughness =
/// (j + 0.5) / size holds the scale (R) and bias (G) of F0 in the specular term. RGBA32F. GGX with
/// alpha = roughness^2 and Smith-Schlick G (k = alpha / 2), importance sampled with 1024
/// Hammersley points (within 3e-3 of a fine midpoint quadrature: the test).
Texture2D brdfLut(int32_t size = 64);

namespace detail {
/// c^n as the Phong filter computes it (float; +, -, *, / and bit operations only, the same bits
/// on every CPU): relative error below 4e-6 for c in [1e-4^(1/n), 1], n >= 1. For its test.
float phongPow(float c, float n);
/// filterIrradiance with every texel's term added one by one (its rows of texels in the eight-lane
/// kernel): the plain reference for filterIrradiance's sums by rows. For its test.
TextureCube filterIrradianceTexelByTexel(const TextureCube& radiance, int32_t size = 64);
}  // namespace detail

}  // namespace tessera::techniques::env
