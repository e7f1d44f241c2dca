// Lane types: the four invocations of a 2x2 quad, computed in lockstep.
//
// A GPU shades fragments in 2x2 quads so that derivatives (dFdx, dFdy) and the implicit LOD of
// texture() are differences between neighbouring lanes. tessera's fragment functors are templates
// on a lane type and run on a whole quad at once. Two lane types exist with the same interface:
//
//   simd::qfloat    four floats in one SSE2 register (the fast path),
//   scalar::qfloat  four floats in a plain array, one loop per operation (the reference path).
//
// Both perform the same IEEE-754 single-precision operations in the same order on each lane, so
// they give identical bits; a test checks this, and the pipeline selects one at run time
// (tessera::setSimdEnabled). No approximate instructions (rcpps, rsqrtps) are used, only
// correctly rounded ones; only SSE2 is required, so the fast path runs on every x86-64.
//
// Lane order, in the window coordinates of the pipeline's convention:
//   lane 0 = (x, y)   lane 1 = (x + 1, y)   lane 2 = (x, y + 1)   lane 3 = (x + 1, y + 1)
//
// Divergent control flow becomes masks: a comparison gives a qbool, select(m, a, b) picks per
// lane, any()/all() reduce. This is what a GPU does with branches, too.
#pragma once

#include <emmintrin.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace tessera {

namespace simd {

struct qfloat;
struct qint;

/// Per-lane boolean: all bits set (true) or clear (false) in each lane.
struct qbool {
  __m128 m;
  qbool() = default;
  explicit qbool(__m128 v) : m(v) {}
  qbool(bool b) : m(_mm_castsi128_ps(_mm_set1_epi32(b ? -1 : 0))) {}
  static qbool fromBits(unsigned bits) {
    return qbool(_mm_castsi128_ps(
        _mm_set_epi32(bits & 8 ? -1 : 0, bits & 4 ? -1 : 0, bits & 2 ? -1 : 0, bits & 1 ? -1 : 0)));
  }
  /// Bit i set when lane i is true.
  unsigned bits() const { return unsigned(_mm_movemask_ps(m)); }
  bool operator[](int lane) const { return (bits() >> lane) & 1u; }
  friend qbool operator&(qbool a, qbool b) { return qbool(_mm_and_ps(a.m, b.m)); }
  friend qbool operator|(qbool a, qbool b) { return qbool(_mm_or_ps(a.m, b.m)); }
  friend qbool operator^(qbool a, qbool b) { return qbool(_mm_xor_ps(a.m, b.m)); }
  friend qbool operator!(qbool a) {
    return qbool(_mm_xor_ps(a.m, _mm_castsi128_ps(_mm_set1_epi32(-1))));
  }
  friend qbool operator&&(qbool a, qbool b) { return a & b; }
  friend qbool operator||(qbool a, qbool b) { return a | b; }
  qbool& operator&=(qbool o) { return *this = *this & o; }
  qbool& operator|=(qbool o) { return *this = *this | o; }
};
inline bool any(qbool a) { return a.bits() != 0; }
inline bool all(qbool a) { return a.bits() == 15; }
inline bool none(qbool a) { return a.bits() == 0; }

/// Four 32-bit signed integers.
struct qint {
  __m128i v;
  qint() = default;
  explicit qint(__m128i x) : v(x) {}
  qint(int32_t s) : v(_mm_set1_epi32(s)) {}
  qint(int32_t a, int32_t b, int32_t c, int32_t d) : v(_mm_setr_epi32(a, b, c, d)) {}
  int32_t operator[](int lane) const {
    alignas(16) int32_t t[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(t), v);
    return t[lane];
  }
  void store(int32_t* p) const { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
  static qint load2x2(const uint32_t* r0, const uint32_t* r1) {
    __m128i lo = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r0));
    __m128i hi = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r1));
    return qint(_mm_unpacklo_epi64(lo, hi));
  }
  void store2x2(uint32_t* r0, uint32_t* r1) const {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(r0), v);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(r1), _mm_unpackhi_epi64(v, v));
  }
  friend qint operator+(qint a, qint b) { return qint(_mm_add_epi32(a.v, b.v)); }
  friend qint operator-(qint a, qint b) { return qint(_mm_sub_epi32(a.v, b.v)); }
  friend qint operator-(qint a) { return qint(_mm_sub_epi32(_mm_setzero_si128(), a.v)); }
  friend qint operator*(qint a, qint b) {
    // SSE2 has no 32-bit lane multiply; combine the even and odd 64-bit products.
    __m128i even = _mm_mul_epu32(a.v, b.v);
    __m128i odd = _mm_mul_epu32(_mm_srli_epi64(a.v, 32), _mm_srli_epi64(b.v, 32));
    return qint(_mm_unpacklo_epi32(_mm_shuffle_epi32(even, _MM_SHUFFLE(0, 0, 2, 0)),
                                   _mm_shuffle_epi32(odd, _MM_SHUFFLE(0, 0, 2, 0))));
  }
  friend qint operator&(qint a, qint b) { return qint(_mm_and_si128(a.v, b.v)); }
  friend qint operator|(qint a, qint b) { return qint(_mm_or_si128(a.v, b.v)); }
  friend qint operator^(qint a, qint b) { return qint(_mm_xor_si128(a.v, b.v)); }
  friend qint operator<<(qint a, int n) { return qint(_mm_slli_epi32(a.v, n)); }
  friend qint operator>>(qint a, int n) { return qint(_mm_srai_epi32(a.v, n)); }
  qint& operator+=(qint o) { return *this = *this + o; }
  qint& operator-=(qint o) { return *this = *this - o; }
  friend qbool operator<(qint a, qint b) {
    return qbool(_mm_castsi128_ps(_mm_cmplt_epi32(a.v, b.v)));
  }
  friend qbool operator>(qint a, qint b) {
    return qbool(_mm_castsi128_ps(_mm_cmpgt_epi32(a.v, b.v)));
  }
  friend qbool operator==(qint a, qint b) {
    return qbool(_mm_castsi128_ps(_mm_cmpeq_epi32(a.v, b.v)));
  }
  friend qbool operator!=(qint a, qint b) { return !(a == b); }
  friend qbool operator<=(qint a, qint b) { return !(a > b); }
  friend qbool operator>=(qint a, qint b) { return !(a < b); }
};

/// Four IEEE-754 single-precision floats.
struct qfloat {
  __m128 v;
  qfloat() = default;
  explicit qfloat(__m128 x) : v(x) {}
  qfloat(float s) : v(_mm_set1_ps(s)) {}
  qfloat(float a, float b, float c, float d) : v(_mm_setr_ps(a, b, c, d)) {}
  static qfloat load(const float* p) { return qfloat(_mm_loadu_ps(p)); }
  void store(float* p) const { _mm_storeu_ps(p, v); }
  /// A quad's pixels from two rows: lanes 0, 1 from r0[0..1], lanes 2, 3 from r1[0..1].
  static qfloat load2x2(const float* r0, const float* r1) {
    __m128 lo = _mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(r0)));
    return qfloat(_mm_loadh_pi(lo, reinterpret_cast<const __m64*>(r1)));
  }
  void store2x2(float* r0, float* r1) const {
    _mm_storel_pi(reinterpret_cast<__m64*>(r0), v);
    _mm_storeh_pi(reinterpret_cast<__m64*>(r1), v);
  }
  float operator[](int lane) const {
    alignas(16) float t[4];
    _mm_store_ps(t, v);
    return t[lane];
  }
  friend qfloat operator+(qfloat a, qfloat b) { return qfloat(_mm_add_ps(a.v, b.v)); }
  friend qfloat operator-(qfloat a, qfloat b) { return qfloat(_mm_sub_ps(a.v, b.v)); }
  friend qfloat operator*(qfloat a, qfloat b) { return qfloat(_mm_mul_ps(a.v, b.v)); }
  friend qfloat operator/(qfloat a, qfloat b) { return qfloat(_mm_div_ps(a.v, b.v)); }
  friend qfloat operator-(qfloat a) { return qfloat(_mm_xor_ps(a.v, _mm_set1_ps(-0.0f))); }
  friend qfloat operator+(qfloat a) { return a; }
  qfloat& operator+=(qfloat o) { return *this = *this + o; }
  qfloat& operator-=(qfloat o) { return *this = *this - o; }
  qfloat& operator*=(qfloat o) { return *this = *this * o; }
  qfloat& operator/=(qfloat o) { return *this = *this / o; }
  friend qbool operator<(qfloat a, qfloat b) { return qbool(_mm_cmplt_ps(a.v, b.v)); }
  friend qbool operator<=(qfloat a, qfloat b) { return qbool(_mm_cmple_ps(a.v, b.v)); }
  friend qbool operator>(qfloat a, qfloat b) { return qbool(_mm_cmpgt_ps(a.v, b.v)); }
  friend qbool operator>=(qfloat a, qfloat b) { return qbool(_mm_cmpge_ps(a.v, b.v)); }
  friend qbool operator==(qfloat a, qfloat b) { return qbool(_mm_cmpeq_ps(a.v, b.v)); }
  friend qbool operator!=(qfloat a, qfloat b) { return qbool(_mm_cmpneq_ps(a.v, b.v)); }
};

inline qfloat select(qbool m, qfloat a, qfloat b) {
  return qfloat(_mm_or_ps(_mm_and_ps(m.m, a.v), _mm_andnot_ps(m.m, b.v)));
}
inline qint select(qbool m, qint a, qint b) {
  __m128i mi = _mm_castps_si128(m.m);
  return qint(_mm_or_si128(_mm_and_si128(mi, a.v), _mm_andnot_si128(mi, b.v)));
}
inline qbool select(qbool m, qbool a, qbool b) { return (m & a) | ((!m) & b); }
/// (a < b) ? a : b per lane, as minps computes it (b when either is NaN).
inline qfloat min(qfloat a, qfloat b) { return qfloat(_mm_min_ps(a.v, b.v)); }
/// (a > b) ? a : b per lane, as maxps computes it (b when either is NaN).
inline qfloat max(qfloat a, qfloat b) { return qfloat(_mm_max_ps(a.v, b.v)); }
inline qint min(qint a, qint b) { return select(a < b, a, b); }
inline qint max(qint a, qint b) { return select(a > b, a, b); }
inline qfloat abs(qfloat a) {
  return qfloat(_mm_and_ps(a.v, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))));
}
inline qfloat sqrt(qfloat a) { return qfloat(_mm_sqrt_ps(a.v)); }
/// Truncation towards zero, as (int)x; lanes outside the int range give INT32_MIN, and so does
/// NaN (made explicit: compilers fold the instruction for constant NaN differently).
inline qint toInt(qfloat a) {
  __m128i r = _mm_cvttps_epi32(a.v);
  __m128i nan = _mm_castps_si128(_mm_cmpunord_ps(a.v, a.v));
  return qint(
      _mm_or_si128(_mm_andnot_si128(nan, r), _mm_and_si128(nan, _mm_set1_epi32(INT32_MIN))));
}
inline qfloat toFloat(qint a) { return qfloat(_mm_cvtepi32_ps(a.v)); }
inline qint bitsOf(qfloat a) { return qint(_mm_castps_si128(a.v)); }
inline qfloat floatFromBits(qint a) { return qfloat(_mm_castsi128_ps(a.v)); }
/// Round towards negative infinity. Exact for every float: values of magnitude 2^23 or more are
/// already integers and pass through unchanged (as do NaN and infinities).
inline qfloat floor(qfloat a) {
  qbool small = abs(a) < qfloat(8388608.0f);
  qfloat t = toFloat(toInt(select(small, a, qfloat(0.0f))));
  t = t - select(t > a, qfloat(1.0f), qfloat(0.0f));
  // Keep the sign of zero as floorf does (floor(-0.0) = -0.0, floor(-0.5) = -1).
  t = qfloat(_mm_or_ps(t.v, _mm_and_ps(a.v, _mm_set1_ps(-0.0f))));
  return select(small, t, a);
}
inline qfloat trunc(qfloat a) {
  qbool small = abs(a) < qfloat(8388608.0f);
  qfloat t = toFloat(toInt(select(small, a, qfloat(0.0f))));
  t = qfloat(_mm_or_ps(t.v, _mm_and_ps(a.v, _mm_set1_ps(-0.0f))));
  return select(small, t, a);
}
inline qfloat ceil(qfloat a) { return -floor(-a); }

/// Lane permutation: result lane i = a[Ii].
template <int I0, int I1, int I2, int I3>
inline qfloat shuffle(qfloat a) {
  return qfloat(_mm_shuffle_ps(a.v, a.v, _MM_SHUFFLE(I3, I2, I1, I0)));
}

}  // namespace simd

namespace scalar {

struct qfloat;
struct qint;

struct qbool {
  uint32_t m[4];
  qbool() = default;
  qbool(bool b) {
    for (auto& x : m) x = b ? ~0u : 0u;
  }
  static qbool fromBits(unsigned bits) {
    qbool r;
    for (int i = 0; i < 4; ++i) r.m[i] = ((bits >> i) & 1u) ? ~0u : 0u;
    return r;
  }
  unsigned bits() const {
    unsigned b = 0;
    for (int i = 0; i < 4; ++i) b |= (m[i] >> 31) << i;
    return b;
  }
  bool operator[](int lane) const { return m[lane] != 0; }
  friend qbool operator&(qbool a, qbool b) {
    for (int i = 0; i < 4; ++i) a.m[i] &= b.m[i];
    return a;
  }
  friend qbool operator|(qbool a, qbool b) {
    for (int i = 0; i < 4; ++i) a.m[i] |= b.m[i];
    return a;
  }
  friend qbool operator^(qbool a, qbool b) {
    for (int i = 0; i < 4; ++i) a.m[i] ^= b.m[i];
    return a;
  }
  friend qbool operator!(qbool a) {
    for (int i = 0; i < 4; ++i) a.m[i] = ~a.m[i];
    return a;
  }
  friend qbool operator&&(qbool a, qbool b) { return a & b; }
  friend qbool operator||(qbool a, qbool b) { return a | b; }
  qbool& operator&=(qbool o) { return *this = *this & o; }
  qbool& operator|=(qbool o) { return *this = *this | o; }
};
inline bool any(qbool a) { return a.bits() != 0; }
inline bool all(qbool a) { return a.bits() == 15; }
inline bool none(qbool a) { return a.bits() == 0; }

namespace detail {
inline uint32_t maskOf(bool b) { return b ? ~0u : 0u; }
}  // namespace detail

#define TESSERA_LANEWISE(expr) \
  for (int i = 0; i < 4; ++i) r[i] = (expr)

struct qint {
  int32_t v[4];
  qint() = default;
  qint(int32_t s) : v{s, s, s, s} {}
  qint(int32_t a, int32_t b, int32_t c, int32_t d) : v{a, b, c, d} {}
  int32_t operator[](int lane) const { return v[lane]; }
  int32_t& operator[](int lane) { return v[lane]; }
  void store(int32_t* p) const { std::memcpy(p, v, sizeof v); }
  static qint load2x2(const uint32_t* r0, const uint32_t* r1) {
    return qint(int32_t(r0[0]), int32_t(r0[1]), int32_t(r1[0]), int32_t(r1[1]));
  }
  void store2x2(uint32_t* r0, uint32_t* r1) const {
    r0[0] = uint32_t(v[0]);
    r0[1] = uint32_t(v[1]);
    r1[0] = uint32_t(v[2]);
    r1[1] = uint32_t(v[3]);
  }
  // Wrapping arithmetic, as the SIMD instructions do.
  friend qint operator+(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(int32_t(uint32_t(a[i]) + uint32_t(b[i])));
    return r;
  }
  friend qint operator-(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(int32_t(uint32_t(a[i]) - uint32_t(b[i])));
    return r;
  }
  friend qint operator-(qint a) { return qint(0) - a; }
  friend qint operator*(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(int32_t(uint32_t(a[i]) * uint32_t(b[i])));
    return r;
  }
  friend qint operator&(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(a[i] & b[i]);
    return r;
  }
  friend qint operator|(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(a[i] | b[i]);
    return r;
  }
  friend qint operator^(qint a, qint b) {
    qint r;
    TESSERA_LANEWISE(a[i] ^ b[i]);
    return r;
  }
  friend qint operator<<(qint a, int n) {
    qint r;
    TESSERA_LANEWISE(int32_t(uint32_t(a[i]) << n));
    return r;
  }
  friend qint operator>>(qint a, int n) {
    qint r;
    TESSERA_LANEWISE(a[i] >> n);
    return r;
  }
  qint& operator+=(qint o) { return *this = *this + o; }
  qint& operator-=(qint o) { return *this = *this - o; }
  friend qbool operator<(qint a, qint b) {
    qbool r;
    for (int i = 0; i < 4; ++i) r.m[i] = detail::maskOf(a[i] < b[i]);
    return r;
  }
  friend qbool operator>(qint a, qint b) { return b < a; }
  friend qbool operator==(qint a, qint b) {
    qbool r;
    for (int i = 0; i < 4; ++i) r.m[i] = detail::maskOf(a[i] == b[i]);
    return r;
  }
  friend qbool operator!=(qint a, qint b) { return !(a == b); }
  friend qbool operator<=(qint a, qint b) { return !(a > b); }
  friend qbool operator>=(qint a, qint b) { return !(a < b); }
};

struct qfloat {
  float v[4];
  qfloat() = default;
  qfloat(float s) : v{s, s, s, s} {}
  qfloat(float a, float b, float c, float d) : v{a, b, c, d} {}
  static qfloat load(const float* p) { return qfloat(p[0], p[1], p[2], p[3]); }
  void store(float* p) const { std::memcpy(p, v, sizeof v); }
  static qfloat load2x2(const float* r0, const float* r1) {
    return qfloat(r0[0], r0[1], r1[0], r1[1]);
  }
  void store2x2(float* r0, float* r1) const {
    r0[0] = v[0];
    r0[1] = v[1];
    r1[0] = v[2];
    r1[1] = v[3];
  }
  float operator[](int lane) const { return v[lane]; }
  float& operator[](int lane) { return v[lane]; }
  friend qfloat operator+(qfloat a, qfloat b) {
    qfloat r;
    TESSERA_LANEWISE(a[i] + b[i]);
    return r;
  }
  friend qfloat operator-(qfloat a, qfloat b) {
    qfloat r;
    TESSERA_LANEWISE(a[i] - b[i]);
    return r;
  }
  friend qfloat operator*(qfloat a, qfloat b) {
    qfloat r;
    TESSERA_LANEWISE(a[i] * b[i]);
    return r;
  }
  friend qfloat operator/(qfloat a, qfloat b) {
    qfloat r;
    TESSERA_LANEWISE(a[i] / b[i]);
    return r;
  }
  friend qfloat operator-(qfloat a) {
    qfloat r;
    TESSERA_LANEWISE(-a[i]);
    return r;
  }
  friend qfloat operator+(qfloat a) { return a; }
  qfloat& operator+=(qfloat o) { return *this = *this + o; }
  qfloat& operator-=(qfloat o) { return *this = *this - o; }
  qfloat& operator*=(qfloat o) { return *this = *this * o; }
  qfloat& operator/=(qfloat o) { return *this = *this / o; }
#define TESSERA_CMP(op)                                                \
  friend qbool operator op(qfloat a, qfloat b) {                       \
    qbool r;                                                           \
    for (int i = 0; i < 4; ++i) r.m[i] = detail::maskOf(a[i] op b[i]); \
    return r;                                                          \
  }
  TESSERA_CMP(<)
  TESSERA_CMP(<=)
  TESSERA_CMP(>)
  TESSERA_CMP(>=)
  TESSERA_CMP(==)
  TESSERA_CMP(!=)
#undef TESSERA_CMP
};

inline qfloat select(qbool m, qfloat a, qfloat b) {
  qfloat r;
  TESSERA_LANEWISE(m[i] ? a[i] : b[i]);
  return r;
}
inline qint select(qbool m, qint a, qint b) {
  qint r;
  TESSERA_LANEWISE(m[i] ? a[i] : b[i]);
  return r;
}
inline qbool select(qbool m, qbool a, qbool b) { return (m & a) | ((!m) & b); }
inline qfloat min(qfloat a, qfloat b) {
  qfloat r;
  TESSERA_LANEWISE(a[i] < b[i] ? a[i] : b[i]);
  return r;
}
inline qfloat max(qfloat a, qfloat b) {
  qfloat r;
  TESSERA_LANEWISE(a[i] > b[i] ? a[i] : b[i]);
  return r;
}
inline qint min(qint a, qint b) { return select(a < b, a, b); }
inline qint max(qint a, qint b) { return select(a > b, a, b); }
inline qfloat abs(qfloat a) {
  qfloat r;
  TESSERA_LANEWISE(std::fabs(a[i]));
  return r;
}
inline qfloat sqrt(qfloat a) {
  qfloat r;
  TESSERA_LANEWISE(std::sqrt(a[i]));  // correctly rounded by IEEE-754, like sqrtps
  return r;
}
inline qint toInt(qfloat a) {
  qint r;
  // cvttps2dq semantics: out-of-range and NaN lanes give INT32_MIN.
  TESSERA_LANEWISE((a[i] >= -2147483648.0f && a[i] < 2147483648.0f) ? int32_t(a[i]) : INT32_MIN);
  return r;
}
inline qfloat toFloat(qint a) {
  qfloat r;
  TESSERA_LANEWISE(float(a[i]));
  return r;
}
inline qint bitsOf(qfloat a) {
  qint r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}
inline qfloat floatFromBits(qint a) {
  qfloat r;
  std::memcpy(r.v, a.v, sizeof r.v);
  return r;
}
inline qfloat floor(qfloat a) {
  qfloat r;
  TESSERA_LANEWISE(std::floor(a[i]));  // exact: no rounding involved
  return r;
}
inline qfloat trunc(qfloat a) {
  qfloat r;
  TESSERA_LANEWISE(std::trunc(a[i]));
  return r;
}
inline qfloat ceil(qfloat a) { return -floor(-a); }

template <int I0, int I1, int I2, int I3>
inline qfloat shuffle(qfloat a) {
  return qfloat(a[I0], a[I1], a[I2], a[I3]);
}

#undef TESSERA_LANEWISE

}  // namespace scalar

/// A lane family: the float, int and bool types that belong together.
template <class F>
struct lane_traits;
template <>
struct lane_traits<simd::qfloat> {
  using qfloat = simd::qfloat;
  using qint = simd::qint;
  using qbool = simd::qbool;
};
template <>
struct lane_traits<scalar::qfloat> {
  using qfloat = scalar::qfloat;
  using qint = scalar::qint;
  using qbool = scalar::qbool;
};
template <class F>
using qint_for = typename lane_traits<F>::qint;
template <class F>
using qbool_for = typename lane_traits<F>::qbool;

template <class F>
inline constexpr bool is_quad_lane_v = false;
template <>
inline constexpr bool is_quad_lane_v<simd::qfloat> = true;
template <>
inline constexpr bool is_quad_lane_v<scalar::qfloat> = true;

}  // namespace tessera

// GLM checks std::numeric_limits<T>::is_iec559 before it accepts a type in dot, cross, normalize
// and friends; the lanes are IEEE-754 floats, lane by lane.
namespace std {
template <>
struct numeric_limits<tessera::simd::qfloat> : numeric_limits<float> {};
template <>
struct numeric_limits<tessera::scalar::qfloat> : numeric_limits<float> {};
template <>
struct numeric_limits<tessera::simd::qint> : numeric_limits<int32_t> {};
template <>
struct numeric_limits<tessera::scalar::qint> : numeric_limits<int32_t> {};
}  // namespace std
