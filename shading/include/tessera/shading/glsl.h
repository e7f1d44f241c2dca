// GLSL's built-in functions, for the quad lane types and for float, element-wise on glm vectors.
//
// GLM already provides dot, cross, normalize, length, reflect, mix and matrix maths for any IEEE
// float type, lanes included. What it cannot do for lanes (functions with an internal branch or a
// libm call) is here, under GLSL's names, so that a functor reads like the shader it was ported
// from. The overloads for vectors of lanes are constrained templates with GLM's own signatures, so
// with both `using namespace glm` and `using namespace tessera` the call is never ambiguous.
//
// Transcendentals (exp2, log2, pow, exp, log here; sin, cos, tan, asin, acos, atan, refract and
// faceforward in glsl_trig.h, included at the end) are tessera's own, built from basic IEEE
// operations: the same bits on every CPU, for float and for both lane types. Their accuracy (a few
// ulp; see each function) is what GPUs give, not what libm gives.
#pragma once

#include <bit>
#include <cstdint>

#include <glm/glm.hpp>

#include "tessera/shading/lanes.h"

namespace tessera {

// Scalar counterparts of the lane primitives, so that one template serves float and lanes.
inline float select(bool m, float a, float b) { return m ? a : b; }
inline int32_t select(bool m, int32_t a, int32_t b) { return m ? a : b; }
inline int32_t bitsOf(float f) { return std::bit_cast<int32_t>(f); }
inline float floatFromBits(int32_t i) { return std::bit_cast<float>(i); }
inline float toFloat(int32_t i) { return float(i); }
inline int32_t toInt(float f) {
  return (f >= -2147483648.0f && f < 2147483648.0f) ? int32_t(f) : INT32_MIN;
}
// min/max with the lanes' operand order ((a < b) ? a : b), so float and lane code agree even on
// signed zeros and NaN.
inline float min(float a, float b) { return a < b ? a : b; }
inline float max(float a, float b) { return a > b ? a : b; }
inline float floor(float x) { return __builtin_floorf(x); }
inline float ceil(float x) { return __builtin_ceilf(x); }
inline float trunc(float x) { return __builtin_truncf(x); }
inline float abs(float x) { return __builtin_fabsf(x); }
inline float sqrt(float x) { return __builtin_sqrtf(x); }

template <class T>
concept lane_float = is_quad_lane_v<T>;
template <class T>
concept shader_float = is_quad_lane_v<T> || std::is_same_v<T, float>;

namespace detail {
template <class T>
struct int_of {
  using type = qint_for<T>;
};
template <>
struct int_of<float> {
  using type = int32_t;
};
template <class T>
using int_t = typename int_of<T>::type;
template <class T>
struct bool_of {
  using type = qbool_for<T>;
};
template <>
struct bool_of<float> {
  using type = bool;
};
template <class T>
using bool_t = typename bool_of<T>::type;
}  // namespace detail

// --- Common functions --------------------------------------------------------------------------

template <lane_float T>
inline T clamp(T x, std::type_identity_t<T> lo, std::type_identity_t<T> hi) {
  return min(max(x, lo), hi);
}
template <lane_float T>
inline T fract(T x) {
  return x - floor(x);
}
/// GLSL mod: x - y * floor(x / y).
template <lane_float T>
inline T mod(T x, std::type_identity_t<T> y) {
  return x - y * floor(x / y);
}
/// GLSL mix: x * (1 - a) + y * a.
template <lane_float T>
inline T mix(T x, std::type_identity_t<T> y, std::type_identity_t<T> a) {
  return x * (T(1.0f) - a) + y * a;
}
template <lane_float T>
inline T step(std::type_identity_t<T> edge, T x) {
  return select(x < edge, T(0.0f), T(1.0f));
}
template <lane_float T>
inline T smoothstep(std::type_identity_t<T> e0, std::type_identity_t<T> e1, T x) {
  T t = clamp((x - e0) / (e1 - e0), T(0.0f), T(1.0f));
  return t * t * (T(3.0f) - T(2.0f) * t);
}
template <lane_float T>
inline T sign(T x) {
  return select(x > T(0.0f), T(1.0f), select(x < T(0.0f), T(-1.0f), T(0.0f)));
}
template <shader_float T>
inline T inversesqrt(T x) {
  return T(1.0f) / sqrt(x);
}

// --- Exponential functions (deterministic, no libm) ---------------------------------------------

/// log2 with an error below 4 ulp for normal and subnormal x (3.7 measured, near x = 1.407);
/// log2(0) = -inf, log2(x < 0) = NaN, log2(+inf) = +inf. Exact for powers of two.
template <shader_float T>
inline T log2(T x) {
  using I = detail::int_t<T>;
  // Subnormals: scale by 2^23 first (exact) and correct the exponent.
  auto sub = x < T(1.17549435e-38f);
  T xs = select(sub, x * T(8388608.0f), x);
  I bits = bitsOf(xs);
  I e = ((bits >> 23) & I(0xff)) - I(127) - select(sub, I(23), I(0));
  T m = floatFromBits((bits & I(0x007fffff)) | I(0x3f800000));  // [1, 2)
  auto big = m > T(1.41421356f);
  m = select(big, m * T(0.5f), m);
  e = e + select(big, I(1), I(0));
  // ln(m) = 2 atanh(t), t = (m - 1) / (m + 1), |t| <= 0.1716.
  T t = (m - T(1.0f)) / (m + T(1.0f));
  T t2 = t * t;
  T s = T(1.0f / 9.0f);
  s = s * t2 + T(1.0f / 7.0f);
  s = s * t2 + T(1.0f / 5.0f);
  s = s * t2 + T(1.0f / 3.0f);
  s = s * t2 + T(1.0f);
  T r = toFloat(e) + (t * s) * T(2.88539008f);  // 2 / ln 2
  r = select(x == T(0.0f), T(-__builtin_inff()), r);
  r = select(x < T(0.0f) || x != x, T(__builtin_nanf("")), r);
  r = select(x == T(__builtin_inff()), x, r);
  return r;
}

/// 2^x with an error below 2 ulp (1.15 measured); underflows to 0 below -150, overflows to +inf at
/// 128.
template <shader_float T>
inline T exp2(T x) {
  using I = detail::int_t<T>;
  T xc = min(max(x, T(-151.0f)), T(129.0f));
  T n = floor(xc + T(0.5f));
  T f = xc - n;  // [-0.5, 0.5]
  T r = f * T(0.693147181f);
  // e^r, Taylor series to r^8 (|r| <= 0.347: truncation error below 1e-9).
  T p = T(1.0f / 40320.0f);
  p = p * r + T(1.0f / 5040.0f);
  p = p * r + T(1.0f / 720.0f);
  p = p * r + T(1.0f / 120.0f);
  p = p * r + T(1.0f / 24.0f);
  p = p * r + T(1.0f / 6.0f);
  p = p * r + T(0.5f);
  p = p * r + T(1.0f);
  p = p * r + T(1.0f);
  // Scale by 2^n in two steps, each a normal power of two, so subnormal results come out right.
  I ni = toInt(n);
  I h = ni >> 1;
  T s1 = floatFromBits((h + I(127)) << 23);
  T s2 = floatFromBits(((ni - h) + I(127)) << 23);
  T res = p * s1 * s2;
  res = select(x != x, x, res);
  return res;
}

/// e^x = exp2(x log2 e): 2 ulp for |x| <= 1, 10 ulp for |x| <= 10, 64 ulp up to the overflow
/// (the product's rounding is magnified by exp2).
template <shader_float T>
inline T exp(T x) {
  return exp2(x * T(1.44269504f));
}
/// ln x = log2(x) ln 2: 4 ulp.
template <shader_float T>
inline T log(T x) {
  return log2(x) * T(0.693147181f);
}
/// x^y = exp2(y * log2(x)) for x >= 0 (GLSL leaves x < 0 undefined; here it gives NaN);
/// pow(x, 0) = 1, pow(0, y > 0) = 0. Error 4 ulp where |y log2 x| <= 1, 14 ulp where <= 10, 48
/// ulp where <= 40 (exp2 turns log2's absolute error into a relative one).
template <shader_float T>
inline T pow(T x, std::type_identity_t<T> y) {
  T r = exp2(y * log2(x));
  r = select(x == T(0.0f), select(y > T(0.0f), T(0.0f), T(__builtin_inff())), r);
  r = select(y == T(0.0f), T(1.0f), r);
  return r;
}

// --- Element-wise on vectors of lanes
// -------------------------------------------------------------

#define TESSERA_VEC1(name)                                    \
  template <glm::length_t L, typename T, glm::qualifier Q>    \
  requires is_quad_lane_v<T>                                  \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& x) { \
    glm::vec<L, T, Q> r;                                      \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(x[i]);  \
    return r;                                                 \
  }
TESSERA_VEC1(floor)
TESSERA_VEC1(ceil)
TESSERA_VEC1(trunc)
TESSERA_VEC1(fract)
TESSERA_VEC1(abs)
TESSERA_VEC1(sign)
TESSERA_VEC1(sqrt)
TESSERA_VEC1(inversesqrt)
TESSERA_VEC1(exp2)
TESSERA_VEC1(log2)
TESSERA_VEC1(exp)
TESSERA_VEC1(log)
#undef TESSERA_VEC1

// Deterministic transcendentals for float vectors too (GLM's would call libm).
#define TESSERA_VEC1F(name)                                   \
  template <glm::length_t L, typename T, glm::qualifier Q>    \
  requires std::is_same_v<T, float>                           \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& x) { \
    glm::vec<L, T, Q> r;                                      \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(x[i]);  \
    return r;                                                 \
  }
TESSERA_VEC1F(exp2)
TESSERA_VEC1F(log2)
TESSERA_VEC1F(exp)
TESSERA_VEC1F(log)
#undef TESSERA_VEC1F
template <glm::length_t L, typename T, glm::qualifier Q>
requires std::is_same_v<T, float>
inline glm::vec<L, T, Q> pow(glm::vec<L, T, Q> const& x, glm::vec<L, T, Q> const& y) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = pow(x[i], y[i]);
  return r;
}

#define TESSERA_VEC2(name)                                                                \
  template <glm::length_t L, typename T, glm::qualifier Q>                                \
  requires is_quad_lane_v<T>                                                              \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& x, glm::vec<L, T, Q> const& y) { \
    glm::vec<L, T, Q> r;                                                                  \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(x[i], y[i]);                        \
    return r;                                                                             \
  }                                                                                       \
  template <glm::length_t L, typename T, glm::qualifier Q>                                \
  requires is_quad_lane_v<T>                                                              \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& x, T y) {                        \
    glm::vec<L, T, Q> r;                                                                  \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(x[i], y);                           \
    return r;                                                                             \
  }
TESSERA_VEC2(min)
TESSERA_VEC2(max)
TESSERA_VEC2(mod)
TESSERA_VEC2(pow)
#undef TESSERA_VEC2

template <glm::length_t L, typename T, glm::qualifier Q>
requires is_quad_lane_v<T>
inline glm::vec<L, T, Q> clamp(glm::vec<L, T, Q> const& x, T lo, T hi) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = clamp(x[i], lo, hi);
  return r;
}
template <glm::length_t L, typename T, glm::qualifier Q>
requires is_quad_lane_v<T>
inline glm::vec<L, T, Q> clamp(glm::vec<L, T, Q> const& x, glm::vec<L, T, Q> const& lo,
                               glm::vec<L, T, Q> const& hi) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = clamp(x[i], lo[i], hi[i]);
  return r;
}
template <glm::length_t L, typename T, glm::qualifier Q>
requires is_quad_lane_v<T>
inline glm::vec<L, T, Q> step(T edge, glm::vec<L, T, Q> const& x) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = step(edge, x[i]);
  return r;
}
template <glm::length_t L, typename T, glm::qualifier Q>
requires is_quad_lane_v<T>
inline glm::vec<L, T, Q> smoothstep(T e0, T e1, glm::vec<L, T, Q> const& x) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = smoothstep(e0, e1, x[i]);
  return r;
}
/// Per-lane choice between two vectors (the vector form of a divergent branch).
template <glm::length_t L, typename T, glm::qualifier Q>
requires is_quad_lane_v<T>
inline glm::vec<L, T, Q> select(qbool_for<T> m, glm::vec<L, T, Q> const& a,
                                glm::vec<L, T, Q> const& b) {
  glm::vec<L, T, Q> r;
  for (glm::length_t i = 0; i < L; ++i) r[i] = select(m, a[i], b[i]);
  return r;
}

// Mixed lane/float arithmetic on vectors: GLM's operators deduce one T from both operands, so
// `v * 0.5f` would not compile for a vector of lanes without these.
#define TESSERA_VEC_SCALAR_OP(op)                                                                 \
  template <glm::length_t L, typename T, glm::qualifier Q>                                        \
  requires is_quad_lane_v<T>                                                                      \
  inline glm::vec<L, T, Q> operator op(glm::vec<L, T, Q> const& v, float s) { return v op T(s); } \
  template <glm::length_t L, typename T, glm::qualifier Q>                                        \
  requires is_quad_lane_v<T>                                                                      \
  inline glm::vec<L, T, Q> operator op(float s, glm::vec<L, T, Q> const& v) { return T(s) op v; }
TESSERA_VEC_SCALAR_OP(*)
TESSERA_VEC_SCALAR_OP(/)
TESSERA_VEC_SCALAR_OP(+)
TESSERA_VEC_SCALAR_OP(-)
#undef TESSERA_VEC_SCALAR_OP

}  // namespace tessera

// The mixed operators must be visible to argument-dependent lookup, which searches the lane
// types' namespaces.
namespace tessera::simd {
using tessera::operator*;
using tessera::operator/;
using tessera::operator+;
using tessera::operator-;
}  // namespace tessera::simd
namespace tessera::scalar {
using tessera::operator*;
using tessera::operator/;
using tessera::operator+;
using tessera::operator-;
}  // namespace tessera::scalar

#include "tessera/shading/glsl_trig.h"
