// Texel filtering kernels: a per-lane scalar reference, and the SSE2 path for the SIMD lanes.
// Both evaluate the same expressions in the same order (see sampleLevelRef), so they agree to
// the bit; tests/shading/test_sampler.cpp checks it.
#include <emmintrin.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "sampling_common.h"
#include "tessera/shading/color.h"
#include "tessera/shading/sampler.h"

namespace tessera::detail {

// sampler_avx2.cpp. `offX`, `offY`: texel offsets added to the integer coordinates; `snapBits`:
// Sampler::subTexelPrecisionBits as used (0 = off).
void bilinearPotRepeatAvx2(const uint32_t* texels, int32_t width, int32_t height, int shift,
                           __m128 sc, __m128 tc, int offX, int offY, int snapBits, __m128 out[4]);
void trilinearPotRepeatAvx2(const uint32_t* texels, const int32_t offset[2], const int32_t width[2],
                            const int32_t height[2], const int shift[2], __m128 sc, __m128 tc,
                            float delta, int offX, int offY, int snapBits, __m128 out[4]);

namespace {

bool avx2Default() {
  const char* v = std::getenv("TESSERA_AVX2");
  if (v && (std::strcmp(v, "0") == 0 || std::strcmp(v, "off") == 0)) return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
}
std::atomic<bool> gAvx2{avx2Default()};

// --- The reference: one lane, one level ---------------------------------------------------------

// Levels are filtered in "stored units" (codes for UNORM8); the border colour is converted to
// them with `border` (the border colour times the divisor). `off` is added to the integer texel
// coordinates (before wrapping), as the spec adds the instruction's offset to (u, v).
template <class Log = NoTexelLog>
glm::vec4 sampleLevelRef(const LevelView& lv, const Sampler& s, const glm::vec4& border,
                         Filter filter, float sc, float tc, glm::ivec2 off, Log log = {}) {
  const float u = sc * float(lv.width), v = tc * float(lv.height);
  if (filter == Filter::nearest) {
    int32_t i = wrap(s.addressModeU, toTexelInt(std::floor(u)) + off.x, lv.width);
    int32_t j = wrap(s.addressModeV, toTexelInt(std::floor(v)) + off.y, lv.height);
    if constexpr (logs<Log>)
      log.read(-1, i, j, 0, 1.0f, (i < 0 || j < 0) ? border : decode(lv, i, j), i < 0 || j < 0);
    if (i < 0 || j < 0) return border;
    return decode(lv, i, j);
  }
  // u - 0.5, snapped to subTexelPrecisionBits when that is on.
  const float up = linearCoord(s, u), vp = linearCoord(s, v);
  const float fu = std::floor(up), fv = std::floor(vp);
  const float a = up - fu, b = vp - fv;
  const int32_t i0 = toTexelInt(fu) + off.x, j0 = toTexelInt(fv) + off.y;
  const int32_t iw0 = wrap(s.addressModeU, i0, lv.width),
                iw1 = wrap(s.addressModeU, i0 + 1, lv.width);
  const int32_t jw0 = wrap(s.addressModeV, j0, lv.height),
                jw1 = wrap(s.addressModeV, j0 + 1, lv.height);
  auto fetch = [&](int32_t i, int32_t j) { return (i < 0 || j < 0) ? border : decode(lv, i, j); };
  const glm::vec4 c00 = fetch(iw0, jw0), c10 = fetch(iw1, jw0);
  const glm::vec4 c01 = fetch(iw0, jw1), c11 = fetch(iw1, jw1);
  // Vulkan's weights: (1-a)(1-b), a(1-b), (1-a)b, ab; summed in pairs.
  const float w00 = (1.0f - a) * (1.0f - b), w10 = a * (1.0f - b);
  const float w01 = (1.0f - a) * b, w11 = a * b;
  if constexpr (logs<Log>) {
    log.read(-1, iw0, jw0, 0, w00, c00, iw0 < 0 || jw0 < 0);
  }
  if constexpr (logs<Log>) {
    log.read(-1, iw1, jw0, 0, w10, c10, iw1 < 0 || jw0 < 0);
  }
  if constexpr (logs<Log>) {
    log.read(-1, iw0, jw1, 0, w01, c01, iw0 < 0 || jw1 < 0);
  }
  if constexpr (logs<Log>) {
    log.read(-1, iw1, jw1, 0, w11, c11, iw1 < 0 || jw1 < 0);
  }
  glm::vec4 r;
  for (int ch = 0; ch < 4; ++ch)
    r[ch] = (w00 * c00[ch] + w10 * c10[ch]) + (w01 * c01[ch] + w11 * c11[ch]);
  return r;
}

template <class Record = NoRecord>
glm::vec4 sampleRef(const Texture2D& tex, const Sampler& s, float u, float v, float lambda,
                    glm::ivec2 off, Record rec = {}) {
  LevelChoice c = chooseLevels(tex.levels(), s, lambda);
  rec.choice(c, lambda);
  const glm::vec4 div = divisorOf(tex);
  const glm::vec4 border(s.borderColor.x * div.x, s.borderColor.y * div.y, s.borderColor.z * div.z,
                         s.borderColor.w * div.w);
  glm::vec4 r = sampleLevelRef(view(tex, c.hi), s, border, c.filter, u, v, off,
                               rec.level(c.hi, c.lo != c.hi ? 1.0f - c.delta : 1.0f, div));
  if (c.lo != c.hi) {
    glm::vec4 lo = sampleLevelRef(view(tex, c.lo), s, border, c.filter, u, v, off,
                                  rec.level(c.lo, c.delta, div));
    for (int ch = 0; ch < 4; ++ch) r[ch] = (1.0f - c.delta) * r[ch] + c.delta * lo[ch];
  }
  for (int ch = 0; ch < 4; ++ch) r[ch] = r[ch] / div[ch];
  rec.result(r);
  return r;
}

// --- The SSE2 path
// --------------------------------------------------------------------------------

// Bilinear filtering of four lanes on one UNORM8 (non-sRGB) level, wrap modes other than
// clampToBorder, in structure-of-arrays form: the result's channel c holds the four lanes'
// filtered codes. Per channel and lane this is exactly sampleLevelRef's
// (w00 c00 + w10 c10) + (w01 c01 + w11 c11).
glm::vec<4, simd::qfloat> bilinearBytesSse(const LevelView& lv, const Sampler& s, simd::qfloat sc,
                                           simd::qfloat tc, glm::ivec2 offset) {
  using simd::qfloat;
  using simd::qint;
  const int snapBits = precisionBits(s.subTexelPrecisionBits);
  const bool pot = (lv.width & (lv.width - 1)) == 0 && (lv.height & (lv.height - 1)) == 0;
  const bool repeat =
      s.addressModeU == AddressMode::repeat && s.addressModeV == AddressMode::repeat;
  if (pot && repeat && gAvx2.load(std::memory_order_relaxed)) {
    int shift = 0;
    while ((1 << shift) < lv.width) ++shift;
    __m128 o[4];
    bilinearPotRepeatAvx2(lv.bytes, lv.width, lv.height, shift, sc.v, tc.v, offset.x, offset.y,
                          snapBits, o);
    return {qfloat(o[0]), qfloat(o[1]), qfloat(o[2]), qfloat(o[3])};
  }
  const qfloat up = snapToBits(sc * qfloat(float(lv.width)) - qfloat(0.5f), snapBits);
  const qfloat vp = snapToBits(tc * qfloat(float(lv.height)) - qfloat(0.5f), snapBits);
  const qfloat fu = floor(up), fv = floor(vp);
  const qfloat a = up - fu, b = vp - fv;
  const qfloat ia = qfloat(1.0f) - a, ib = qfloat(1.0f) - b;
  const qfloat w00 = ia * ib, w10 = a * ib, w01 = ia * b, w11 = a * b;
  // Integer texel coordinates; the clamp keeps absurd coordinates (and NaN, via max/min's operand
  // order) inside int range, as toTexelInt does for the reference.
  const qfloat lim(1073741824.0f);
  const qint i0 = toInt(min(max(fu, -lim), lim)) + qint(offset.x);
  const qint j0 = toInt(min(max(fv, -lim), lim)) + qint(offset.y);
  alignas(16) int32_t off[4][4];  // [corner][lane]
  if (pot && repeat) {
    const qint mx(lv.width - 1), my(lv.height - 1);
    int shift = 0;
    while ((1 << shift) < lv.width) ++shift;
    const qint x0 = i0 & mx, x1 = (i0 + qint(1)) & mx;
    const qint r0 = (j0 & my) << shift, r1 = ((j0 + qint(1)) & my) << shift;
    (r0 + x0).store(off[0]);
    (r0 + x1).store(off[1]);
    (r1 + x0).store(off[2]);
    (r1 + x1).store(off[3]);
  } else {
    alignas(16) int32_t ii[4], jj[4];
    i0.store(ii);
    j0.store(jj);
    for (int lane = 0; lane < 4; ++lane) {
      int32_t x0 = wrap(s.addressModeU, ii[lane], lv.width);
      int32_t x1 = wrap(s.addressModeU, ii[lane] + 1, lv.width);
      int32_t r0 = wrap(s.addressModeV, jj[lane], lv.height) * lv.width;
      int32_t r1 = wrap(s.addressModeV, jj[lane] + 1, lv.height) * lv.width;
      off[0][lane] = r0 + x0;
      off[1][lane] = r0 + x1;
      off[2][lane] = r1 + x0;
      off[3][lane] = r1 + x1;
    }
  }
  const uint32_t* t = lv.bytes;
  auto gather = [&](const int32_t* o) {
    return _mm_setr_epi32(int(t[o[0]]), int(t[o[1]]), int(t[o[2]]), int(t[o[3]]));
  };
  const __m128i c00 = gather(off[0]), c10 = gather(off[1]), c01 = gather(off[2]),
                c11 = gather(off[3]);
  const __m128i low = _mm_set1_epi32(0xff);
  auto channel = [&](__m128i v, int ch) {
    return qfloat(_mm_cvtepi32_ps(_mm_and_si128(_mm_srli_epi32(v, 8 * ch), low)));
  };
  glm::vec<4, qfloat> r;
  for (int ch = 0; ch < 4; ++ch) {
    r[ch] = (w00 * channel(c00, ch) + w10 * channel(c10, ch)) +
            (w01 * channel(c01, ch) + w11 * channel(c11, ch));
  }
  return r;
}

template <class T>
glm::vec<4, T> perLane(const Texture2D& tex, const Sampler& s, T u, T v, T lambda, glm::ivec2 off) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    glm::vec4 r = sampleRef(tex, s, u[lane], v[lane], lambda[lane], off);
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

// perLane, recording the traced lane's lookup (lookup_trace.h).
template <class T>
glm::vec<4, T> perLaneTraced(const Texture2D& tex, const Sampler& s, T u, T v, T lambda,
                             glm::ivec2 off, LookupTrace& trace) {
  alignas(16) float c[4][4];
  for (int lane = 0; lane < 4; ++lane) {
    glm::vec4 r;
    if (lane == trace.lane) {
      TextureLookup l;
      l.kind = TextureLookup::Kind::texture2D;
      l.coord = glm::vec3(u[lane], v[lane], 0.0f);
      r = sampleRef(tex, s, u[lane], v[lane], lambda[lane], off, LookupRecord{&l});
      trace.lookups.push_back(std::move(l));
    } else {
      r = sampleRef(tex, s, u[lane], v[lane], lambda[lane], off);
    }
    for (int ch = 0; ch < 4; ++ch) c[ch][lane] = r[ch];
  }
  return glm::vec<4, T>(T::load(c[0]), T::load(c[1]), T::load(c[2]), T::load(c[3]));
}

thread_local LookupTrace* tActiveLookupTrace = nullptr;

}  // namespace

LookupTrace* activeLookupTrace() { return tActiveLookupTrace; }
void setActiveLookupTrace(LookupTrace* trace) { tActiveLookupTrace = trace; }

bool avx2Enabled() { return gAvx2.load(); }
void setAvx2Enabled(bool on) {
  __builtin_cpu_init();
  gAvx2.store(on && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt"));
}

template <>
glm::vec<4, scalar::qfloat> sample2D(const Texture2D& tex, const Sampler& s, scalar::qfloat u,
                                     scalar::qfloat v, scalar::qfloat lambda, glm::ivec2 offset) {
  if (LookupTrace* trace = tActiveLookupTrace) [[unlikely]]
    return perLaneTraced(tex, s, u, v, lambda, offset, *trace);
  return perLane(tex, s, u, v, lambda, offset);
}

template <>
glm::vec<4, simd::qfloat> sample2D(const Texture2D& tex, const Sampler& s, simd::qfloat u,
                                   simd::qfloat v, simd::qfloat lambda, glm::ivec2 offset) {
  // The fast path: one lambda for the quad (the default per-quad LOD), linear filtering of UNORM8
  // texels without border colour. Everything else goes lane by lane through the reference, and
  // so does a traced lookup (the same bits: the kernels below are exact twins of the reference).
  if (LookupTrace* trace = tActiveLookupTrace) [[unlikely]]
    return perLaneTraced(tex, s, u, v, lambda, offset, *trace);
  const float l0 = lambda[0];
  const bool uniform = all(lambda == simd::qfloat(l0));
  const bool fastFormat = isByteFormat(tex.format()) && !tex.srgb();
  const bool noBorder =
      s.addressModeU != AddressMode::clampToBorder && s.addressModeV != AddressMode::clampToBorder;
  if (!uniform || !fastFormat || !noBorder) return perLane(tex, s, u, v, lambda, offset);
  LevelChoice c = chooseLevels(tex.levels(), s, l0);
  if (c.filter != Filter::linear) return perLane(tex, s, u, v, lambda, offset);
  if (c.lo != c.hi && tex.isPowerOfTwo() && s.addressModeU == AddressMode::repeat &&
      s.addressModeV == AddressMode::repeat && gAvx2.load(std::memory_order_relaxed)) {
    const MipLevel& h = tex.level(c.hi);
    const MipLevel& l = tex.level(c.lo);
    const int32_t levelOffset[2] = {int32_t(h.offset), int32_t(l.offset)};
    const int32_t width[2] = {h.width, l.width}, height[2] = {h.height, l.height};
    const int shift[2] = {__builtin_ctz(uint32_t(h.width)), __builtin_ctz(uint32_t(l.width))};
    __m128 o[4];
    trilinearPotRepeatAvx2(tex.bytes(), levelOffset, width, height, shift, u.v, v.v, c.delta,
                           offset.x, offset.y, precisionBits(s.subTexelPrecisionBits), o);
    return {simd::qfloat(o[0]), simd::qfloat(o[1]), simd::qfloat(o[2]), simd::qfloat(o[3])};
  }
  glm::vec<4, simd::qfloat> r = bilinearBytesSse(view(tex, c.hi), s, u, v, offset);
  if (c.lo != c.hi) {
    glm::vec<4, simd::qfloat> lo = bilinearBytesSse(view(tex, c.lo), s, u, v, offset);
    const simd::qfloat wd(c.delta), wh(1.0f - c.delta);
    for (int ch = 0; ch < 4; ++ch) r[ch] = wh * r[ch] + wd * lo[ch];
  }
  const simd::qfloat div(255.0f);
  return {r.x / div, r.y / div, r.z / div, r.w / div};
}

glm::vec<4, simd::qfloat> sample2DHinted(const Texture2D& tex, const Sampler& s, simd::qfloat u,
                                         simd::qfloat v, simd::qfloat lambda, glm::ivec2 offset,
                                         int levelHint) {
  // The trilinear kernel starts on the levels the hint names while lambda (products, a log2 and
  // the clamps) is still being computed: the kernel reads lambda only for its last blend, and
  // the check below comes after the call, where the branch predictor lets the CPU run ahead. The
  // result is kept only when it is exactly the computation sample2D would do (levels floor(d) and
  // floor(d) + 1 mixed by d - floor(d), as chooseLevels picks them); otherwise sample2D runs.
  const int q = tex.levels() - 1;
  if (q >= 1 && s.mipmapMode == MipmapMode::linear && s.minFilter == Filter::linear &&
      s.magFilter == Filter::linear && isByteFormat(tex.format()) && !tex.srgb() &&
      tex.isPowerOfTwo() && s.addressModeU == AddressMode::repeat &&
      s.addressModeV == AddressMode::repeat && gAvx2.load(std::memory_order_relaxed)) {
    const int fl = levelHint < 0 ? 0 : (levelHint > q - 1 ? q - 1 : levelHint);
    const float l0 = lambda[0];
    const float d = linearMipCoordinate(q, s, l0);
    const MipLevel& h = tex.level(fl);
    const MipLevel& l = tex.level(fl + 1);
    const int32_t levelOffset[2] = {int32_t(h.offset), int32_t(l.offset)};
    const int32_t width[2] = {h.width, l.width}, height[2] = {h.height, l.height};
    const int shift[2] = {__builtin_ctz(uint32_t(h.width)), __builtin_ctz(uint32_t(l.width))};
    __m128 o[4];
    trilinearPotRepeatAvx2(tex.bytes(), levelOffset, width, height, shift, u.v, v.v, d - float(fl),
                           offset.x, offset.y, precisionBits(s.subTexelPrecisionBits), o);
    // A traced lookup goes through sample2D, whose reference kernel records it (same bits).
    if (float(fl) <= d && d < float(fl + 1) && all(lambda == simd::qfloat(l0)) &&
        !tActiveLookupTrace) [[likely]]
      return {simd::qfloat(o[0]), simd::qfloat(o[1]), simd::qfloat(o[2]), simd::qfloat(o[3])};
  }
  return sample2D(tex, s, u, v, lambda, offset);
}

// --- textureGather
// --------------------------------------------------------------------------------

glm::vec4 gatherLane(const Texture2D& tex, const Sampler& s, float sc, float tc, int comp,
                     glm::ivec2 offset, const glm::ivec2* offsets) {
  // The spec's Texel Gathering: the VK_FILTER_LINEAR rules pick the texels, on the base level.
  comp = comp < 0 ? 0 : (comp > 3 ? 3 : comp);
  const int32_t w = tex.width(0), h = tex.height(0);
  const float up = linearCoord(s, sc * float(w)), vp = linearCoord(s, tc * float(h));
  const int32_t i0 = toTexelInt(std::floor(up)), j0 = toTexelInt(std::floor(vp));
  int32_t ti[4], tj[4];
  if (offsets) {
    // ConstOffsets: texel k is (i0, j0) + offsets[k].
    for (int k = 0; k < 4; ++k) ti[k] = i0 + offsets[k].x, tj[k] = j0 + offsets[k].y;
  } else {
    const int32_t a = i0 + offset.x, b = j0 + offset.y;
    // R = (i0, j1), G = (i1, j1), B = (i1, j0), A = (i0, j0).
    ti[0] = a, tj[0] = b + 1;
    ti[1] = a + 1, tj[1] = b + 1;
    ti[2] = a + 1, tj[2] = b;
    ti[3] = a, tj[3] = b;
  }
  glm::vec4 r;
  for (int k = 0; k < 4; ++k) {
    const int32_t x = wrap(s.addressModeU, ti[k], w), y = wrap(s.addressModeV, tj[k], h);
    r[k] = (x < 0 || y < 0) ? s.borderColor[comp] : tex.texel(0, x, y)[comp];
  }
  return r;
}

}  // namespace tessera::detail
