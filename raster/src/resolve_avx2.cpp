// Hidden-surface removal, pass 1, on rows of eight pixels (resolve_avx2.h says what it must
// match). Compiled with -mavx2 -mpopcnt; pipeline.h calls it only when the CPU has both.
#include "tessera/raster/resolve_avx2.h"

#include <immintrin.h>

namespace tessera::detail {

namespace {

constexpr int32_t kTile = 64;  // kTileSize (bin.h), not included here: see the header

// The SSE2 lanes' comparisons (lanes.h) as AVX predicates: cmplt/cmple/cmpgt/cmpge are ordered
// (false on NaN), cmpeq ordered, cmpneq unordered (true on NaN).
inline __m256 compare(int op, __m256 z, __m256 stored) {
  switch (op) {
    case 0:  // never
      return _mm256_setzero_ps();
    case 1:  // less
      return _mm256_cmp_ps(z, stored, _CMP_LT_OS);
    case 2:  // equal
      return _mm256_cmp_ps(z, stored, _CMP_EQ_OQ);
    case 3:  // lessOrEqual
      return _mm256_cmp_ps(z, stored, _CMP_LE_OS);
    case 4:  // greater
      return _mm256_cmp_ps(z, stored, _CMP_GT_OS);
    case 5:  // notEqual
      return _mm256_cmp_ps(z, stored, _CMP_NEQ_UQ);
    case 6:  // greaterOrEqual
      return _mm256_cmp_ps(z, stored, _CMP_GE_OS);
    default:  // always
      return _mm256_castsi256_ps(_mm256_set1_epi32(-1));
  }
}

inline int64_t min0(int64_t v) { return v < 0 ? v : 0; }
inline int64_t max0(int64_t v) { return v > 0 ? v : 0; }

}  // namespace

uint64_t resolveTriangleAvx2(const ResolveJob& j) {
  uint64_t rejected = 0;
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 l1r = _mm256_set1_ps(j.l1r), l1x = _mm256_set1_ps(j.l1x),
               l1y = _mm256_set1_ps(j.l1y);
  const __m256 l2r = _mm256_set1_ps(j.l2r), l2x = _mm256_set1_ps(j.l2x),
               l2y = _mm256_set1_ps(j.l2y);
  const __m256 z0 = _mm256_set1_ps(j.z0), dz1 = _mm256_set1_ps(j.dz1), dz2 = _mm256_set1_ps(j.dz2);
  const __m256 minD = _mm256_set1_ps(j.minDepth), maxD = _mm256_set1_ps(j.maxDepth);
  const __m256i kv = _mm256_set1_epi32(int32_t(j.k));

  for (int32_t by = j.y0 & ~7; by <= j.y1; by += 8) {
    for (int32_t bx = j.x0 & ~7; bx <= j.x1; bx += 8) {
      // Classify the block against each edge in 64 bits, as rasterizeTriangle does.
      int64_t origin[3];
      bool crosses[3], skip = false;
      for (int e = 0; e < 3; ++e) {
        const int64_t o = j.edgeC[e] + int64_t(bx) * j.edgeA[e] + int64_t(by) * j.edgeB[e];
        const int64_t sa = int64_t(j.edgeA[e]) * 7, sb = int64_t(j.edgeB[e]) * 7;
        if (o + max0(sa) + max0(sb) < 0) {
          skip = true;
          break;
        }
        origin[e] = o;
        crosses[e] = o + min0(sa) + min0(sb) < 0;
      }
      if (skip) continue;
      // Columns of the block inside [x0, x1].
      const int32_t c0 = (bx > j.x0 ? bx : j.x0) - bx, c1 = (bx + 7 < j.x1 ? bx + 7 : j.x1) - bx;
      const __m256i cols = _mm256_and_si256(_mm256_cmpgt_epi32(lane, _mm256_set1_epi32(c0 - 1)),
                                            _mm256_cmpgt_epi32(_mm256_set1_epi32(c1 + 1), lane));
      const __m256 dx = _mm256_cvtepi32_ps(_mm256_add_epi32(lane, _mm256_set1_epi32(bx - j.refX)));
      const __m256 l1xDx = _mm256_mul_ps(l1x, dx), l2xDx = _mm256_mul_ps(l2x, dx);
      const bool inTarget = bx + 7 < j.width;
      const int32_t ya = by > j.y0 ? by : j.y0, yb = by + 7 < j.y1 ? by + 7 : j.y1;
      for (int32_t y = ya; y <= yb; ++y) {
        // Edge values of the row in 32 bits (exact: a crossed block spans less than 2^28).
        __m256i neg = _mm256_setzero_si256();
        for (int e = 0; e < 3; ++e) {
          if (!crosses[e]) continue;
          const int32_t base = int32_t(origin[e] + int64_t(y - by) * j.edgeB[e]);
          const __m256i v = _mm256_add_epi32(
              _mm256_set1_epi32(base), _mm256_mullo_epi32(lane, _mm256_set1_epi32(j.edgeA[e])));
          neg = _mm256_or_si256(neg, v);
        }
        const __m256 cov =
            _mm256_castsi256_ps(_mm256_andnot_si256(_mm256_srai_epi32(neg, 31), cols));
        const int covBits = _mm256_movemask_ps(cov);
        if (!covBits) continue;
        // z exactly as barycentricsAndDepth: l = (lr + lx dx) + ly dy; z = (z0 + l1 dz1) + l2 dz2.
        const __m256 dy = _mm256_set1_ps(float(y - j.refY));
        const __m256 l1 = _mm256_add_ps(_mm256_add_ps(l1r, l1xDx), _mm256_mul_ps(l1y, dy));
        const __m256 l2 = _mm256_add_ps(_mm256_add_ps(l2r, l2xDx), _mm256_mul_ps(l2y, dy));
        __m256 z = _mm256_add_ps(_mm256_add_ps(z0, _mm256_mul_ps(l1, dz1)), _mm256_mul_ps(l2, dz2));
        z = _mm256_min_ps(_mm256_max_ps(z, minD), maxD);
        __m256 pass = cov;
        if (j.depthTest) {
          float* row = j.depth + int64_t((j.flipY ? j.height - 1 - y : y) - j.originY) * j.depthPitch +
                       (bx - j.originX);
          const __m256i m = _mm256_castps_si256(cov);
          const __m256 stored = inTarget ? _mm256_loadu_ps(row) : _mm256_maskload_ps(row, m);
          pass = _mm256_and_ps(cov, compare(j.compareOp, z, stored));
          const int passBits = _mm256_movemask_ps(pass);
          rejected += uint64_t(_mm_popcnt_u32(unsigned(covBits & ~passBits)));
          if (!passBits) continue;
          if (j.depthWrite) {
            if (inTarget) {
              _mm256_storeu_ps(row, _mm256_blendv_ps(stored, z, pass));
            } else {
              _mm256_maskstore_ps(row, _mm256_castps_si256(pass), z);
            }
          }
        }
        uint32_t* w = j.winner + int64_t(y - j.oy) * kTile + (bx - j.ox);
        const __m256i old = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(w));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(w),
                            _mm256_blendv_epi8(old, kv, _mm256_castps_si256(pass)));
      }
    }
  }
  return rejected;
}

}  // namespace tessera::detail
