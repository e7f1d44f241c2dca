// The AVX2 kernel of bilinear UNORM8 filtering, for power-of-two levels with repeat wrapping.
//
// This file is compiled with -mavx2 and called only when the CPU has AVX2 (sampler.cpp checks).
// It includes no tessera or GLM header: inline functions compiled here with AVX2 encodings must
// not be shared with the rest of the program (the linker could pick them for CPUs without AVX2).
// It performs exactly the reference's float operations (sampler.cpp, sampleLevelRef) per lane and
// channel: floor, fract, the four weights, (w00 c00 + w10 c10) + (w01 c01 + w11 c11).
#include <immintrin.h>

#include <cstdint>

namespace tessera::detail {

void bilinearPotRepeatAvx2(const uint32_t* texels, int32_t width, int32_t height, int shift,
                           __m128 sc, __m128 tc, __m128 out[4]) {
  const __m128 up = _mm_sub_ps(_mm_mul_ps(sc, _mm_set1_ps(float(width))), _mm_set1_ps(0.5f));
  const __m128 vp = _mm_sub_ps(_mm_mul_ps(tc, _mm_set1_ps(float(height))), _mm_set1_ps(0.5f));
  const __m128 fu = _mm_floor_ps(up), fv = _mm_floor_ps(vp);
  const __m128 a = _mm_sub_ps(up, fu), b = _mm_sub_ps(vp, fv);
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 ia = _mm_sub_ps(one, a), ib = _mm_sub_ps(one, b);
  const __m256 wTop = _mm256_set_m128(_mm_mul_ps(a, ib), _mm_mul_ps(ia, ib));  // [w00 | w10]
  const __m256 wBot = _mm256_set_m128(_mm_mul_ps(a, b), _mm_mul_ps(ia, b));    // [w01 | w11]
  // Integer coordinates, clamped as the reference clamps them (NaN -> -2^30 by the operand order
  // of max/min, which the reference's toTexelInt mirrors... and any value wraps the same way).
  const __m128 lim = _mm_set1_ps(1073741824.0f), nlim = _mm_set1_ps(-1073741824.0f);
  const __m128i i0 = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(fu, nlim), lim));
  const __m128i j0 = _mm_cvttps_epi32(_mm_min_ps(_mm_max_ps(fv, nlim), lim));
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

}  // namespace tessera::detail
