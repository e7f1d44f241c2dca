// The AVX2 kernel of bilinear UNORM8 filtering, for power-of-two levels with repeat wrapping.
//
// This file is compiled with -mavx2 and called only when the CPU has AVX2 (sampler.cpp checks).
// It includes no tessera or GLM header: inline functions compiled here with AVX2 encodings must
// not be shared with the rest of the program (the linker could pick them for CPUs without AVX2).
// It performs exactly the reference's float operations (sampler.cpp, sampleLevelRef) per lane and
// channel: u - 0.5 (snapped to 2^-snapBits when snapBits > 0: floor(x * 2^bits + 0.5) * 2^-bits),
// floor, fract, the four weights, (w00 c00 + w10 c10) + (w01 c01 + w11 c11); the texel offsets
// (offX, offY) are added to the integer coordinates before wrapping.
#include <immintrin.h>

#include <cstdint>

namespace tessera::detail {

namespace {

// The reference's snapToBits on four or eight lanes.
inline __m128 snap4(__m128 x, int bits) {
  if (bits == 0) return x;
  const float scale = float(1 << bits);
  return _mm_mul_ps(_mm_floor_ps(_mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(scale)), _mm_set1_ps(0.5f))),
                    _mm_set1_ps(1.0f / scale));
}
inline __m256 snap8(__m256 x, int bits) {
  if (bits == 0) return x;
  const float scale = float(1 << bits);
  return _mm256_mul_ps(
      _mm256_floor_ps(_mm256_add_ps(_mm256_mul_ps(x, _mm256_set1_ps(scale)), _mm256_set1_ps(0.5f))),
      _mm256_set1_ps(1.0f / scale));
}

}  // namespace

namespace {

template <bool kExtras>
inline void bilinearKernel(const uint32_t* texels, int32_t width, int32_t height, int shift,
                           __m128 sc, __m128 tc, int offX, int offY, int snapBits, __m128 out[4]) {
  if (!kExtras) offX = offY = snapBits = 0;
  const __m128 up =
      snap4(_mm_sub_ps(_mm_mul_ps(sc, _mm_set1_ps(float(width))), _mm_set1_ps(0.5f)), snapBits);
  const __m128 vp =
      snap4(_mm_sub_ps(_mm_mul_ps(tc, _mm_set1_ps(float(height))), _mm_set1_ps(0.5f)), snapBits);
  const __m128 fu = _mm_floor_ps(up), fv = _mm_floor_ps(vp);
  const __m128 a = _mm_sub_ps(up, fu), b = _mm_sub_ps(vp, fv);
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 ia = _mm_sub_ps(one, a), ib = _mm_sub_ps(one, b);
  const __m256 wTop = _mm256_set_m128(_mm_mul_ps(a, ib), _mm_mul_ps(ia, ib));  // [w00 | w10]
  const __m256 wBot = _mm256_set_m128(_mm_mul_ps(a, b), _mm_mul_ps(ia, b));    // [w01 | w11]
  // Integer coordinates, clamped as the reference clamps them (NaN -> -2^30 by the operand order
  // of max/min, which the reference's toTexelInt mirrors... and any value wraps the same way).
  const __m128 lim = _mm_set1_ps(1073741824.0f), nlim = _mm_set1_ps(-1073741824.0f);
  const __m128i i0 =
      _mm_add_epi32(_mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(fu, nlim), lim)), _mm_set1_epi32(offX));
  const __m128i j0 =
      _mm_add_epi32(_mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(fv, nlim), lim)), _mm_set1_epi32(offY));
  const __m128i mx = _mm_set1_epi32(width - 1), my = _mm_set1_epi32(height - 1);
  const __m128i one_i = _mm_set1_epi32(1);
  const __m128i x0 = _mm_and_si128(i0, mx), x1 = _mm_and_si128(_mm_add_epi32(i0, one_i), mx);
  const __m128i r0 = _mm_slli_epi32(_mm_and_si128(j0, my), shift);
  const __m128i r1 = _mm_slli_epi32(_mm_and_si128(_mm_add_epi32(j0, one_i), my), shift);
  const __m256i idxTop = _mm256_set_m128i(_mm_add_epi32(r0, x1), _mm_add_epi32(r0, x0));
  const __m256i idxBot = _mm256_set_m128i(_mm_add_epi32(r1, x1), _mm_add_epi32(r1, x0));
  const int* base = reinterpret_cast<const int*>(texels);
  const __m256i gTop = _mm256_i32gather_epi32(base, idxTop, 4);
  const __m256i gBot = _mm256_i32gather_epi32(base, idxBot, 4);
  const __m256i low = _mm256_set1_epi32(0xff);
  for (int ch = 0; ch < 4; ++ch) {
    const __m128i sh = _mm_cvtsi32_si128(8 * ch);
    const __m256 cTop = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(gTop, sh), low));
    const __m256 cBot = _mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srl_epi32(gBot, sh), low));
    const __m256 mt = _mm256_mul_ps(cTop, wTop), mb = _mm256_mul_ps(cBot, wBot);
    const __m128 t = _mm_add_ps(_mm256_castps256_ps128(mt), _mm256_extractf128_ps(mt, 1));
    const __m128 u = _mm_add_ps(_mm256_castps256_ps128(mb), _mm256_extractf128_ps(mb, 1));
    out[ch] = _mm_add_ps(t, u);
  }
}

}  // namespace

void bilinearPotRepeatAvx2(const uint32_t* texels, int32_t width, int32_t height, int shift,
                           __m128 sc, __m128 tc, int offX, int offY, int snapBits, __m128 out[4]) {
  // The common case (no offset, full-float fractions) without the extra operations.
  if ((offX | offY | snapBits) == 0) {
    bilinearKernel<false>(texels, width, height, shift, sc, tc, 0, 0, 0, out);
  } else {
    bilinearKernel<true>(texels, width, height, shift, sc, tc, offX, offY, snapBits, out);
  }
}

}  // namespace tessera::detail

namespace tessera::detail {

// Trilinear filtering of four lanes between two power-of-two levels with repeat wrapping, both
// levels in one pass: the low 128 bits of every 256-bit value hold level `hi` (the larger), the
// high 128 bits level `lo`. Per lane and channel this is the reference's
//   r_hi = (w00 c00 + w10 c10) + (w01 c01 + w11 c11)   (likewise r_lo)
//   r = ((1 - delta) r_hi + delta r_lo) / 255.
void trilinearPotRepeatAvx2(const uint32_t* texels, const int32_t offset[2], const int32_t width[2],
                            const int32_t height[2], const int shift[2], __m128 sc, __m128 tc,
                            float delta, int offX, int offY, int snapBits, __m128 out[4]) {
  const __m256 s8 = _mm256_set_m128(sc, sc), t8 = _mm256_set_m128(tc, tc);
  const __m256 w8 = _mm256_set_m128(_mm_set1_ps(float(width[1])), _mm_set1_ps(float(width[0])));
  const __m256 h8 = _mm256_set_m128(_mm_set1_ps(float(height[1])), _mm_set1_ps(float(height[0])));
  const __m256 half = _mm256_set1_ps(0.5f), one = _mm256_set1_ps(1.0f);
  const __m256 up = snap8(_mm256_sub_ps(_mm256_mul_ps(s8, w8), half), snapBits);
  const __m256 vp = snap8(_mm256_sub_ps(_mm256_mul_ps(t8, h8), half), snapBits);
  const __m256 fu = _mm256_floor_ps(up), fv = _mm256_floor_ps(vp);
  const __m256 a = _mm256_sub_ps(up, fu), b = _mm256_sub_ps(vp, fv);
  const __m256 ia = _mm256_sub_ps(one, a), ib = _mm256_sub_ps(one, b);
  const __m256 w00 = _mm256_mul_ps(ia, ib), w10 = _mm256_mul_ps(a, ib);
  const __m256 w01 = _mm256_mul_ps(ia, b), w11 = _mm256_mul_ps(a, b);
  const __m256 lim = _mm256_set1_ps(1073741824.0f), nlim = _mm256_set1_ps(-1073741824.0f);
  const __m256i i0 = _mm256_add_epi32(
      _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(fu, nlim), lim)), _mm256_set1_epi32(offX));
  const __m256i j0 = _mm256_add_epi32(
      _mm256_cvttps_epi32(_mm256_min_ps(_mm256_max_ps(fv, nlim), lim)), _mm256_set1_epi32(offY));
  const __m256i mx = _mm256_set_m128i(_mm_set1_epi32(width[1] - 1), _mm_set1_epi32(width[0] - 1));
  const __m256i my = _mm256_set_m128i(_mm_set1_epi32(height[1] - 1), _mm_set1_epi32(height[0] - 1));
  const __m256i sh = _mm256_set_m128i(_mm_set1_epi32(shift[1]), _mm_set1_epi32(shift[0]));
  const __m256i base = _mm256_set_m128i(_mm_set1_epi32(offset[1]), _mm_set1_epi32(offset[0]));
  const __m256i one_i = _mm256_set1_epi32(1);
  const __m256i x0 = _mm256_and_si256(i0, mx),
                x1 = _mm256_and_si256(_mm256_add_epi32(i0, one_i), mx);
  const __m256i r0 = _mm256_add_epi32(base, _mm256_sllv_epi32(_mm256_and_si256(j0, my), sh));
  const __m256i r1 = _mm256_add_epi32(
      base, _mm256_sllv_epi32(_mm256_and_si256(_mm256_add_epi32(j0, one_i), my), sh));
  const int* t = reinterpret_cast<const int*>(texels);
  const __m256i c00 = _mm256_i32gather_epi32(t, _mm256_add_epi32(r0, x0), 4);
  const __m256i c10 = _mm256_i32gather_epi32(t, _mm256_add_epi32(r0, x1), 4);
  const __m256i c01 = _mm256_i32gather_epi32(t, _mm256_add_epi32(r1, x0), 4);
  const __m256i c11 = _mm256_i32gather_epi32(t, _mm256_add_epi32(r1, x1), 4);
  const __m128 wd = _mm_set1_ps(delta), wh = _mm_set1_ps(1.0f - delta), div = _mm_set1_ps(255.0f);
  for (int ch = 0; ch < 4; ++ch) {
    // One byte shuffle moves byte `ch` of every texel into its lane's low byte and zeroes the
    // rest (index bytes with the top bit set give 0): the channel's code as an int32.
    const char z = char(0x80), c = char(ch);
    const __m256i pick = _mm256_setr_epi8(c, z, z, z, char(4 + ch), z, z, z, char(8 + ch), z, z, z,
                                          char(12 + ch), z, z, z, c, z, z, z, char(4 + ch), z, z, z,
                                          char(8 + ch), z, z, z, char(12 + ch), z, z, z);
    auto code = [&](__m256i v) { return _mm256_cvtepi32_ps(_mm256_shuffle_epi8(v, pick)); };
    const __m256 top = _mm256_add_ps(_mm256_mul_ps(w00, code(c00)), _mm256_mul_ps(w10, code(c10)));
    const __m256 bot = _mm256_add_ps(_mm256_mul_ps(w01, code(c01)), _mm256_mul_ps(w11, code(c11)));
    const __m256 r = _mm256_add_ps(top, bot);
    const __m128 hi = _mm256_castps256_ps128(r), lo = _mm256_extractf128_ps(r, 1);
    out[ch] = _mm_div_ps(_mm_add_ps(_mm_mul_ps(wh, hi), _mm_mul_ps(wd, lo)), div);
  }
}

}  // namespace tessera::detail
