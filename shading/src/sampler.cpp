// Texel filtering kernels: a per-lane scalar reference, and the SSE2 path for the SIMD lanes.
// Both evaluate the same expressions in the same order (see sampleLevelRef), so they agree to
// the bit; tests/shading/test_sampler.cpp checks it.
#include <emmintrin.h>

#include <cmath>
#include <cstring>

#include "tessera/shading/color.h"
#include "tessera/shading/sampler.h"

namespace tessera::detail {
namespace {

// --- Wrap modes on integer texel coordinates (Vulkan's table) ---------------------------------

inline int32_t mirror(int32_t a) { return a >= 0 ? a : -(1 + a); }
inline int32_t positiveMod(int32_t a, int32_t n) {
  int32_t r = a % n;
  return r < 0 ? r + n : r;
}
/// The wrapped coordinate, or -1 for "outside: use the border colour".
inline int32_t wrap(AddressMode m, int32_t i, int32_t size) {
  switch (m) {
    case AddressMode::repeat: return positiveMod(i, size);
    case AddressMode::mirroredRepeat: return (size - 1) - mirror(positiveMod(i, 2 * size) - size);
    case AddressMode::clampToEdge: return i < 0 ? 0 : (i >= size ? size - 1 : i);
    case AddressMode::clampToBorder: return (i < 0 || i >= size) ? -1 : i;
    case AddressMode::mirrorClampToEdge: {
      int32_t r = mirror(i);
      return r >= size ? size - 1 : r;
    }
  }
  return 0;
}

// float -> int32 for texel coordinates: clamped so that absurd coordinates cannot overflow
// (they carry no sub-texel information anyway), NaN to 0.
inline int32_t toTexelInt(float f) {
  if (!(f == f)) return 0;
  f = f < -1073741824.0f ? -1073741824.0f : (f > 1073741824.0f ? 1073741824.0f : f);
  return int32_t(f);
}

struct LevelView {
  const uint32_t* bytes;
  const glm::vec4* floats;
  int32_t width, height;
  bool srgb;
};

LevelView view(const Texture2D& tex, int level) {
  const MipLevel& m = tex.level(level);
  LevelView v;
  v.bytes = isByteFormat(tex.format()) ? tex.bytes() + m.offset : nullptr;
  v.floats = isByteFormat(tex.format()) ? nullptr : tex.floats() + m.offset;
  v.width = m.width;
  v.height = m.height;
  v.srgb = tex.srgb();
  return v;
}

inline glm::vec4 decode(const LevelView& lv, int32_t x, int32_t y) {
  size_t i = size_t(y) * size_t(lv.width) + size_t(x);
  if (lv.floats) return lv.floats[i];
  uint32_t p = lv.bytes[i];
  if (lv.srgb) {
    return {srgb8ToLinear(uint8_t(p)), srgb8ToLinear(uint8_t(p >> 8)),
            srgb8ToLinear(uint8_t(p >> 16)), float(p >> 24) / 255.0f};
  }
  return {float(p & 0xff) / 255.0f, float((p >> 8) & 0xff) / 255.0f,
          float((p >> 16) & 0xff) / 255.0f, float(p >> 24) / 255.0f};
}

// --- The reference: one lane, one level ---------------------------------------------------------

glm::vec4 sampleLevelRef(const LevelView& lv, const Sampler& s, Filter filter, float sc, float tc) {
  const float u = sc * float(lv.width), v = tc * float(lv.height);
  if (filter == Filter::nearest) {
    int32_t i = wrap(s.addressModeU, toTexelInt(std::floor(u)), lv.width);
    int32_t j = wrap(s.addressModeV, toTexelInt(std::floor(v)), lv.height);
    if (i < 0 || j < 0) return s.borderColor;
    return decode(lv, i, j);
  }
  const float up = u - 0.5f, vp = v - 0.5f;
  const float fu = std::floor(up), fv = std::floor(vp);
  const float a = up - fu, b = vp - fv;
  const int32_t i0 = toTexelInt(fu), j0 = toTexelInt(fv);
  const int32_t iw0 = wrap(s.addressModeU, i0, lv.width), iw1 = wrap(s.addressModeU, i0 + 1, lv.width);
  const int32_t jw0 = wrap(s.addressModeV, j0, lv.height), jw1 = wrap(s.addressModeV, j0 + 1, lv.height);
  auto fetch = [&](int32_t i, int32_t j) {
    return (i < 0 || j < 0) ? s.borderColor : decode(lv, i, j);
  };
  const glm::vec4 c00 = fetch(iw0, jw0), c10 = fetch(iw1, jw0);
  const glm::vec4 c01 = fetch(iw0, jw1), c11 = fetch(iw1, jw1);
  // Vulkan's weights: (1-a)(1-b), a(1-b), (1-a)b, ab; summed in pairs.
  const float w00 = (1.0f - a) * (1.0f - b), w10 = a * (1.0f - b);
  const float w01 = (1.0f - a) * b, w11 = a * b;
  glm::vec4 r;
  for (int ch = 0; ch < 4; ++ch)
    r[ch] = (w00 * c00[ch] + w10 * c10[ch]) + (w01 * c01[ch] + w11 * c11[ch]);
  return r;
}

// Level selection for one lambda: the levels to read and the weight of the second.
struct LevelChoice {
  Filter filter;
  int hi, lo;    // level floor(d) and the next one (equal when only one is read)
  float delta;   // weight of `lo`
};

LevelChoice chooseLevels(const Texture2D& tex, const Sampler& s, float lambda) {
  LevelChoice c;
  c.filter = lambda <= 0.0f ? s.magFilter : s.minFilter;
  const int q = tex.levels() - 1;
  c.hi = c.lo = 0;
  c.delta = 0.0f;
  if (s.mipmapMode == MipmapMode::none || q == 0) return c;
  float d = lambda < 0.0f ? 0.0f : (lambda > float(q) ? float(q) : lambda);
  if (!(d == d)) d = 0.0f;
  if (s.mipmapMode == MipmapMode::nearest) {
    c.hi = c.lo = int(std::ceil(d + 0.5f)) - 1;  // the spec's preferred rounding
  } else {
    c.hi = int(std::floor(d));
    c.lo = c.hi + 1 > q ? q : c.hi + 1;
    c.delta = d - std::floor(d);
  }
  return c;
}

glm::vec4 sampleRef(const Texture2D& tex, const Sampler& s, float u, float v, float lambda) {
  LevelChoice c = chooseLevels(tex, s, lambda);
  glm::vec4 hi = sampleLevelRef(view(tex, c.hi), s, c.filter, u, v);
  if (c.lo == c.hi) return hi;
  glm::vec4 lo = sampleLevelRef(view(tex, c.lo), s, c.filter, u, v);
  glm::vec4 r;
  for (int ch = 0; ch < 4; ++ch) r[ch] = (1.0f - c.delta) * hi[ch] + c.delta * lo[ch];
  return r;
}

// --- The SSE2 path --------------------------------------------------------------------------------

inline __m128 decodeTexelSse(uint32_t p, const __m128& inv) {
  // Four UNORM8 channels to float, c / 255 exactly (a correctly rounded division, as in the table).
  __m128i b = _mm_cvtsi32_si128(int(p));
  b = _mm_unpacklo_epi8(b, _mm_setzero_si128());
  b = _mm_unpacklo_epi16(b, _mm_setzero_si128());
  return _mm_div_ps(_mm_cvtepi32_ps(b), inv);
}

// Bilinear filtering of four lanes on one UNORM8 (non-sRGB) level, wrap modes other than
// clampToBorder. out[lane] = RGBA of that lane.
void bilinearBytesSse(const LevelView& lv, const Sampler& s, simd::qfloat sc, simd::qfloat tc,
                      __m128 out[4]) {
  using simd::qfloat;
  const qfloat up = sc * qfloat(float(lv.width)) - qfloat(0.5f);
  const qfloat vp = tc * qfloat(float(lv.height)) - qfloat(0.5f);
  const qfloat fu = floor(up), fv = floor(vp);
  const qfloat a = up - fu, b = vp - fv;
  const qfloat ia = qfloat(1.0f) - a, ib = qfloat(1.0f) - b;
  const qfloat w00 = ia * ib, w10 = a * ib, w01 = ia * b, w11 = a * b;
  alignas(16) float fw00[4], fw10[4], fw01[4], fw11[4], ffu[4], ffv[4];
  w00.store(fw00);
  w10.store(fw10);
  w01.store(fw01);
  w11.store(fw11);
  fu.store(ffu);
  fv.store(ffv);
  const bool pot = (lv.width & (lv.width - 1)) == 0 && (lv.height & (lv.height - 1)) == 0;
  const bool repeat = s.addressModeU == AddressMode::repeat && s.addressModeV == AddressMode::repeat;
  const __m128 inv = _mm_set1_ps(255.0f);
  for (int lane = 0; lane < 4; ++lane) {
    int32_t i0 = toTexelInt(ffu[lane]), j0 = toTexelInt(ffv[lane]);
    int32_t iw0, iw1, jw0, jw1;
    if (pot && repeat) {
      iw0 = i0 & (lv.width - 1);
      iw1 = (i0 + 1) & (lv.width - 1);
      jw0 = j0 & (lv.height - 1);
      jw1 = (j0 + 1) & (lv.height - 1);
    } else {
      iw0 = wrap(s.addressModeU, i0, lv.width);
      iw1 = wrap(s.addressModeU, i0 + 1, lv.width);
      jw0 = wrap(s.addressModeV, j0, lv.height);
      jw1 = wrap(s.addressModeV, j0 + 1, lv.height);
    }
    const uint32_t* row0 = lv.bytes + size_t(jw0) * size_t(lv.width);
    const uint32_t* row1 = lv.bytes + size_t(jw1) * size_t(lv.width);
    __m128 c00 = decodeTexelSse(row0[iw0], inv), c10 = decodeTexelSse(row0[iw1], inv);
    __m128 c01 = decodeTexelSse(row1[iw0], inv), c11 = decodeTexelSse(row1[iw1], inv);
    __m128 t0 = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(fw00[lane]), c00),
                           _mm_mul_ps(_mm_set1_ps(fw10[lane]), c10));
    __m128 t1 = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(fw01[lane]), c01),
                           _mm_mul_ps(_mm_set1_ps(fw11[lane]), c11));
    out[lane] = _mm_add_ps(t0, t1);
  }
}

glm::vec<4, simd::qfloat> fromLanes(__m128 l0, __m128 l1, __m128 l2, __m128 l3) {
  _MM_TRANSPOSE4_PS(l0, l1, l2, l3);
  return {simd::qfloat(l0), simd::qfloat(l1), simd::qfloat(l2), simd::qfloat(l3)};
}

template <class T>
glm::vec<4, T> perLane(const Texture2D& tex, const Sampler& s, T u, T v, T lambda) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    glm::vec4 r = sampleRef(tex, s, u[lane], v[lane], lambda[lane]);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

}  // namespace

template <>
glm::vec<4, scalar::qfloat> sample2D(const Texture2D& tex, const Sampler& s, scalar::qfloat u,
                                     scalar::qfloat v, scalar::qfloat lambda) {
  return perLane(tex, s, u, v, lambda);
}

template <>
glm::vec<4, simd::qfloat> sample2D(const Texture2D& tex, const Sampler& s, simd::qfloat u,
                                   simd::qfloat v, simd::qfloat lambda) {
  // The fast path: one lambda for the quad (the default per-quad LOD), linear filtering of UNORM8
  // texels without border colour. Everything else goes lane by lane through the reference.
  const float l0 = lambda[0];
  const bool uniform = all(lambda == simd::qfloat(l0));
  const bool fastFormat = isByteFormat(tex.format()) && !tex.srgb();
  const bool noBorder = s.addressModeU != AddressMode::clampToBorder &&
                        s.addressModeV != AddressMode::clampToBorder;
  if (!uniform || !fastFormat || !noBorder) return perLane(tex, s, u, v, lambda);
  LevelChoice c = chooseLevels(tex, s, l0);
  if (c.filter != Filter::linear) return perLane(tex, s, u, v, lambda);
  __m128 hi[4];
  bilinearBytesSse(view(tex, c.hi), s, u, v, hi);
  if (c.lo != c.hi) {
    __m128 lo[4];
    bilinearBytesSse(view(tex, c.lo), s, u, v, lo);
    const __m128 wd = _mm_set1_ps(c.delta), wh = _mm_set1_ps(1.0f - c.delta);
    for (int lane = 0; lane < 4; ++lane)
      hi[lane] = _mm_add_ps(_mm_mul_ps(wh, hi[lane]), _mm_mul_ps(wd, lo[lane]));
  }
  return fromLanes(hi[0], hi[1], hi[2], hi[3]);
}

}  // namespace tessera::detail
