// GLSL's angle and trigonometry functions (sin, cos, tan, asin, acos, atan) and the geometric
// functions refract and faceforward, for float, for both lane types and element-wise on glm
// vectors of either.
//
// No libm: glibc picks FMA/AVX2 variants of sinf, atan2f, ... at run time, whose last bits differ
// between CPUs. These are built from +, -, *, /, sqrt, floor and bit operations only, in a fixed
// order, so they give the same bits for float, simd::qfloat and scalar::qfloat on every x86-64.
// The algorithms are Cephes' single-precision ones (S. L. Moshier, sinf.c, tanf.c, asinf.c,
// atanf.c) with fdlibm's hi/lo constant splitting (asin, acos, atan2).
//
// Accuracy, in ulp of the correctly rounded result (measured by tests/shading/test_lane_math.cpp
// over dense samples; docs/shading-maths.md has the table and the command that reproduces it):
//   sin, cos   2 ulp for |x| <= 8192; results below 2^-11 in magnitude: 2 ulp of 2^-11 (2^-33)
//              absolute, because the reduction keeps an absolute error (~|x| 2^-49) near the zeros.
//   tan        3 ulp for |x| <= 8192 (below 2^-11: 3 ulp of 2^-11 absolute), where x is not within
//              2^-20 |x| of a pole (there the reduced argument's error dominates).
//   asin 3 ulp, acos 2 ulp, on [-1, 1].   atan 3 ulp.   atan(y, x) 3 ulp.
//   refract    8 units of 2^-24 (eta + eta^2 / sqrt(k)) per component, for unit I and N.
// Beyond |x| = 8192 sin, cos and tan stay finite (sin and cos in [-1, 1]) but lose accuracy.
// For a float scalar call tessera::sin (or call from inside namespace tessera): where `using
// namespace glm` is in effect, GLM's `using std::sin` beats a template for a float argument.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "tessera/shading/glsl.h"

namespace tessera {

namespace detail {

/// Cody-Waite reduction x = n pi/2 + r with |r| <= pi/4 (plus rounding). pi/2 = C1 + C2 + C3:
/// C1 (8 significant bits) and C2 (11 bits) make n C1 and n C2 exact for |n| < 2^13, so the two
/// first subtractions are exact for |x| <= 8192; C3 is the float nearest the rest (pi/2 - C1 - C2
/// - C3 = -1.7e-15). Returns r (clamped to [-1, 1], which only matters beyond |x| = 8192) and the
/// quadrant n mod 4, computed in float so that no float-to-int conversion can overflow.
template <shader_float T>
inline T reduceHalfPi(T x, detail::int_t<T>& quadrant) {
  using I = detail::int_t<T>;
  T n = floor(x * T(0x1.45f306p-1f) + T(0.5f));  // 2 / pi
  T r = x - n * T(0x1.92p+0f);
  r = r - n * T(0x1.fb4p-12f);
  r = r - n * T(0x1.4442d2p-24f);
  r = min(max(r, T(-1.0f)), T(1.0f));
  // n mod 4 exactly for every float n: for |n| >= 2^24 all the steps are exact and give 0.
  T q = n - T(4.0f) * floor(n * T(0.25f));
  quadrant = toInt(q) & I(3);  // NaN gives INT32_MIN & 3 = 0; the caller returns NaN anyway
  return r;
}
/// sin(r) on [-pi/4, pi/4] (Cephes sinf's minimax polynomial).
template <shader_float T>
inline T sinKernel(T r) {
  T z = r * r;
  T p = T(-1.9515295891e-4f);
  p = p * z + T(8.3321608736e-3f);
  p = p * z + T(-1.6666654611e-1f);
  return r + r * z * p;
}
/// cos(r) on [-pi/4, pi/4] (Cephes cosf's).
template <shader_float T>
inline T cosKernel(T r) {
  T z = r * r;
  T p = T(2.443315711809948e-5f);
  p = p * z + T(-1.388731625493765e-3f);
  p = p * z + T(4.166664568298827e-2f);
  return (T(1.0f) - T(0.5f) * z) + z * z * p;
}
/// tan(r) on [-pi/4, pi/4] (Cephes tanf's).
template <shader_float T>
inline T tanKernel(T r) {
  T z = r * r;
  T p = T(9.38540185543e-3f);
  p = p * z + T(3.11992232697e-3f);
  p = p * z + T(2.44301354525e-2f);
  p = p * z + T(5.34112807005e-2f);
  p = p * z + T(1.33387994085e-1f);
  p = p * z + T(3.33331568548e-1f);
  return r + r * z * p;
}
/// asin(s) - s on [0, 0.5], as s z P(z), z = s^2 (Cephes asinf's polynomial).
template <shader_float T>
inline T asinTail(T s, T z) {
  T p = T(4.2163199048e-2f);
  p = p * z + T(2.4181311049e-2f);
  p = p * z + T(4.5470025998e-2f);
  p = p * z + T(7.4953002686e-2f);
  p = p * z + T(1.6666752422e-1f);
  return s * z * p;
}
/// atan(u) - u on [-tan(pi/8), tan(pi/8)] (Cephes atanf's polynomial).
template <shader_float T>
inline T atanTail(T u) {
  T z = u * u;
  T p = T(8.05374449538e-2f);
  p = p * z + T(-1.38776856032e-1f);
  p = p * z + T(1.99777106478e-1f);
  p = p * z + T(-3.33329491539e-1f);
  return u * z * p;
}
/// Cephes' reduction for atan(t), t >= 0 (inf included): atan(t) = k pi/4 + atan(u) with
/// k = 2, u = -1/t above tan(3pi/8); k = 1, u = (t - 1)/(t + 1) above tan(pi/8); else k = 0.
template <shader_float T>
inline T atanReduce(T t, T& k) {
  auto above3 = t > T(2.41421356f);
  auto above1 = t > T(0.414213562f);
  T u = select(above1, (t - T(1.0f)) / (t + T(1.0f)), t);
  u = select(above3, T(-1.0f) / t, u);
  k = select(above3, T(2.0f), select(above1, T(1.0f), T(0.0f)));
  return u;
}
/// k pi/4 + v for k in {0, 1, 2, 3, 4}, with k pi/4 split into a float and its remainder (fdlibm's
/// hi/lo) so that the constant adds no rounding error of its own: (hi + (v + lo)).
template <shader_float T>
inline T addQuarterPis(T k, T v) {
  T hi = select(k == T(1.0f), T(0x1.921fb6p-1f), T(0.0f));
  T lo = select(k == T(1.0f), T(-0x1.777a5cp-26f), T(0.0f));
  hi = select(k == T(2.0f), T(0x1.921fb6p+0f), hi);
  lo = select(k == T(2.0f), T(-0x1.777a5cp-25f), lo);
  hi = select(k == T(3.0f), T(0x1.2d97c8p+1f), hi);
  lo = select(k == T(3.0f), T(-0x1.99bc5cp-28f), lo);
  hi = select(k == T(4.0f), T(0x1.921fb6p+1f), hi);
  lo = select(k == T(4.0f), T(-0x1.777a5cp-24f), lo);
  return hi + (v + lo);
}
/// |a| with the sign bit of s.
template <shader_float T>
inline T withSignOf(T a, T s) {
  using I = detail::int_t<T>;
  return floatFromBits((bitsOf(a) & I(0x7fffffff)) | (bitsOf(s) & I(INT32_MIN)));
}
template <shader_float T>
inline auto isNanOrInf(T x) {
  return !(x - x == T(0.0f));
}

}  // namespace detail

// --- Angle and trigonometry functions (deterministic, no libm) ----------------------------------

/// sin(x): 2 ulp for |x| <= 8192 (2^-33 absolute where |sin x| < 2^-11); sin(-0) = -0;
/// sin(+-inf) = sin(NaN) = NaN. Finite and in [-1, 1] for every finite x.
template <shader_float T>
inline T sin(T x) {
  using I = detail::int_t<T>;
  I q;
  T r = detail::reduceHalfPi(x, q);
  T s = detail::sinKernel(r), c = detail::cosKernel(r);
  T v = select((q & I(1)) == I(1), c, s);
  v = select((q & I(2)) == I(2), -v, v);
  v = select(x == T(0.0f), x, v);  // the kernel's r + r z p gives +0 for r = -0
  return select(detail::isNanOrInf(x), x - x, v);
}
/// cos(x): 2 ulp for |x| <= 8192 (2^-33 absolute where |cos x| < 2^-11); cos(+-inf) = NaN.
template <shader_float T>
inline T cos(T x) {
  using I = detail::int_t<T>;
  I q;
  T r = detail::reduceHalfPi(x, q);
  T s = detail::sinKernel(r), c = detail::cosKernel(r);
  T v = select((q & I(1)) == I(1), -s, c);
  v = select((q & I(2)) == I(2), -v, v);
  return select(detail::isNanOrInf(x), x - x, v);
}
/// tan(x): 3 ulp for |x| <= 8192 (3 x 2^-34 absolute where |tan x| < 2^-11), except within 2^-20
/// |x| of a pole; tan(-0) = -0; tan(+-inf) = NaN.
template <shader_float T>
inline T tan(T x) {
  using I = detail::int_t<T>;
  I q;
  T r = detail::reduceHalfPi(x, q);
  T t = detail::tanKernel(r);
  T v = select((q & I(1)) == I(1), T(-1.0f) / t, t);
  return select(detail::isNanOrInf(x), x - x, v);
}
/// asin(x) in [-pi/2, pi/2]: 3 ulp on [-1, 1]; NaN outside [-1, 1] and for NaN; asin(-0) = -0.
/// |x| > 0.5 uses asin(x) = pi/2 - 2 asin(sqrt((1 - |x|) / 2)).
template <shader_float T>
inline T asin(T x) {
  T a = abs(x);
  auto big = a > T(0.5f);
  T z = select(big, T(0.5f) * (T(1.0f) - a), a * a);  // 1 - a is exact for a in [0.5, 1]
  T s = select(big, sqrt(z), a);
  T tail = detail::asinTail(s, z);
  // fdlibm's order for the big branch: pio2_hi - (2 (s + tail) - pio2_lo).
  T vbig = T(0x1.921fb6p+0f) - (T(2.0f) * (s + tail) - T(-0x1.777a5cp-25f));
  T v = select(big, vbig, s + tail);
  v = detail::withSignOf(v, x);
  return select(a > T(1.0f) || x != x, T(__builtin_nanf("")), v);
}
/// acos(x) in [0, pi]: 2 ulp on [-1, 1]; NaN outside [-1, 1] and for NaN; acos(1) = +0.
/// |x| > 0.5 uses acos(x) = 2 asin(sqrt((1 - x) / 2)) and acos(-x) = pi - acos(x).
template <shader_float T>
inline T acos(T x) {
  T a = abs(x);
  auto big = a > T(0.5f);
  T z = select(big, T(0.5f) * (T(1.0f) - a), x * x);
  T s = select(big, sqrt(z), x);
  T tail = detail::asinTail(s, z);
  // |x| <= 0.5: pi/2 - asin(x) = pio2_hi - (x - (pio2_lo - tail)).
  T vsmall = T(0x1.921fb6p+0f) - (s - (T(-0x1.777a5cp-25f) - tail));
  // x > 0.5: 2 (s + tail).   x < -0.5: pi - 2 (s + tail) = 2 (pio2_hi - (s + (tail - pio2_lo))).
  T vpos = T(2.0f) * (s + tail);
  T vneg = T(2.0f) * (T(0x1.921fb6p+0f) - (s + (tail - T(-0x1.777a5cp-25f))));
  T v = select(big, select(x < T(0.0f), vneg, vpos), vsmall);
  return select(a > T(1.0f) || x != x, T(__builtin_nanf("")), v);
}
/// atan(x) in [-pi/2, pi/2]: 3 ulp; atan(+-inf) = +-pi/2 (the float nearest), atan(-0) = -0,
/// atan(NaN) = NaN.
template <shader_float T>
inline T atan(T x) {
  T k;
  T u = detail::atanReduce(abs(x), k);
  T v = detail::addQuarterPis(k, u + detail::atanTail(u));
  v = detail::withSignOf(v, x);
  return select(x != x, x, v);
}
/// GLSL's two-argument atan(y, x): the angle of (x, y) in [-pi, pi], 3 ulp. Special values as
/// C99's atan2: atan(+-0, +0) = +-0, atan(+-0, -0) = +-pi, atan(+-0, x < 0) = +-pi,
/// atan(y != 0, +-0) = +-pi/2, atan(+-y, -inf) = +-pi and atan(+-y, +inf) = +-0 for finite y,
/// atan(+-inf, x finite) = +-pi/2, atan(+-inf, -inf) = +-3pi/4, atan(+-inf, +inf) = +-pi/4;
/// NaN in either gives NaN. (GLSL leaves x = y = 0 undefined; this follows C99.)
template <shader_float T>
inline T atan(T y, std::type_identity_t<T> x) {
  T ay = abs(y), ax = abs(x);
  T t = ay / ax;  // 0/0 and inf/inf are NaN: replaced below
  t = select(ay == T(0.0f), T(0.0f), t);
  t = select(ay == T(__builtin_inff()) && ax == T(__builtin_inff()), T(1.0f), t);
  T k;
  T u = detail::atanReduce(t, k);
  T a = u + detail::atanTail(u);
  // Left half-plane (sign bit of x set, -0 included): pi - atan(t) = (4 - k) pi/4 - atan(u).
  auto left = detail::withSignOf(T(1.0f), x) < T(0.0f);
  T v = detail::addQuarterPis(select(left, T(4.0f) - k, k), select(left, -a, a));
  v = detail::withSignOf(v, y);
  return select(x != x || y != y, x + y, v);
}
/// atan2 is not a GLSL name; the alias is for code ported from C or HLSL.
template <shader_float T>
inline T atan2(T y, std::type_identity_t<T> x) {
  return atan(y, x);
}

// --- Geometric functions -----------------------------------------------------------------------

namespace detail {
template <glm::length_t L, typename T, glm::qualifier Q, class M>
inline glm::vec<L, T, Q> selectVec(M m, glm::vec<L, T, Q> const& a, glm::vec<L, T, Q> const& b) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = select(m, a[i], b[i]);
  return r;
}
}  // namespace detail

/// GLSL refract (4.60, 8.5): k = 1 - eta^2 (1 - dot(N, I)^2); vec(0) where k < 0 (total internal
/// reflection), else eta I - (eta dot(N, I) + sqrt(k)) N. I and N should be normalized. For lanes
/// and for float (GLM's has a scalar branch; this one keeps one name and one order of operations).
template <glm::length_t L, typename T, glm::qualifier Q>
requires shader_float<T>
inline glm::vec<L, T, Q> refract(glm::vec<L, T, Q> const& I, glm::vec<L, T, Q> const& N, T eta) {
  T d = glm::dot(N, I);
  T k = T(1.0f) - eta * eta * (T(1.0f) - d * d);
  T kk = max(T(0.0f), k);  // no sqrt of a negative in lanes that return vec(0); NaN stays NaN
  glm::vec<L, T, Q> r = eta * I - (eta * d + sqrt(kk)) * N;
  return detail::selectVec(k < T(0.0f), glm::vec<L, T, Q>(T(0.0f)), r);
}
/// GLSL faceforward: N if dot(Nref, I) < 0, else -N.
template <glm::length_t L, typename T, glm::qualifier Q>
requires shader_float<T>
inline glm::vec<L, T, Q> faceforward(glm::vec<L, T, Q> const& N, glm::vec<L, T, Q> const& I,
                                     glm::vec<L, T, Q> const& Nref) {
  return detail::selectVec(glm::dot(Nref, I) < T(0.0f), N, -N);
}

// --- Element-wise on vectors of lanes and of float (GLM's versions would call libm) -------------

#define TESSERA_TRIG_VEC1(name)                               \
  template <glm::length_t L, typename T, glm::qualifier Q>    \
  requires shader_float<T>                                    \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& x) { \
    glm::vec<L, T, Q> r;                                      \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(x[i]);  \
    return r;                                                 \
  }
TESSERA_TRIG_VEC1(sin)
TESSERA_TRIG_VEC1(cos)
TESSERA_TRIG_VEC1(tan)
TESSERA_TRIG_VEC1(asin)
TESSERA_TRIG_VEC1(acos)
TESSERA_TRIG_VEC1(atan)
#undef TESSERA_TRIG_VEC1

#define TESSERA_TRIG_VEC2(name)                                                           \
  template <glm::length_t L, typename T, glm::qualifier Q>                                \
  requires shader_float<T>                                                                \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& y, glm::vec<L, T, Q> const& x) { \
    glm::vec<L, T, Q> r;                                                                  \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(y[i], x[i]);                        \
    return r;                                                                             \
  }
TESSERA_TRIG_VEC2(atan)
TESSERA_TRIG_VEC2(atan2)
#undef TESSERA_TRIG_VEC2

}  // namespace tessera
