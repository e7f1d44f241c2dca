// Pre-filtered environment maps by windowed integration over the source cube's texels (the
// CubeMapGen / cmft approach), made fast by choosing the source resolution per output level and
// integrating only inside each lobe's cut-off cone.
//
// Source pyramid. Level 0 of the input is read once; coarser levels halve the face size while it
// is even, each texel holding the sum of its four children's radiance x solid angle (so energy is
// kept exactly). A level chosen as a source also gets its texels' unit directions and exact solid
// angles (the four-atan2 integral of envmap.h, cubeTexelSolidAngle, evaluated once per grid corner
// and shared by the six faces), as float arrays in rows padded to the vector width.
//
// Level choice. A lobe of angular standard deviation sigma is integrated from the coarsest source
// level whose mean texel angle sqrt(4 pi / 6) / m is at most sigma / 3 (three texels per sigma),
// but never coarser than 32 texels per face, so that a small bright source (the sun) keeps its
// position within 1/64 of a face. Phong: sigma = 1 / sqrt(n) (cos^n ~ exp(-n theta^2 / 2)); GGX:
// the Phong exponent of the same width in l, 1 / (2 alpha^2) - 1/2. Irradiance: the 32-texel
// level (16 moves venice's irradiance by 2.6 %, 32 by 0.08 % from the renderer's own).
//
// Cut-off. Phong: only texels with cos^n >= 1e-4 (c >= c_min = 1e-4^(1/n)) count. The
// normalized lobe's energy beyond that cone is exactly c_min^(n+1) < 1e-4. GGX: the cone in h
// outside which a fraction kGgxTail = 1e-2 of the distribution D(h) (n.h) dh lies, tan^2 theta_h
// = alpha^2 (1 / kGgxTail - 1) (GGX's closed-form CDF), doubled in l (n = v = r); GGX's tails
// are heavy, so 1 % is the price of a windowed integration of bounded cost. That cone is wide
// (0.4 rad at roughness 1/7) but the tail is smooth: beyond 4 sigma it is integrated in rings of
// doubling radius, each from the coarsest level with three texels per theta / 4 (the scale over
// which D changes there), half the time of one level for all of it; on venice the rings move the
// result by 0.08 % at the 99th percentile and 3 % at most (next to the sun), 5e-4 of each level's
// largest value.
// Irradiance: the hemisphere (nothing is cut). Each output texel visits, on each face, only the
// rows and columns of the cone's bounding box: the extremes of sc = a / c over the cone are where
// a plane through the face's other axis is tangent to it, a quadratic with a closed-form solution
// (a cone that crosses a face's plane gets the whole face, and a narrow one that does cannot reach
// the face); wide cones also clip each row to the hemisphere (a half-line), and chunks of eight
// texels wholly outside the cone are skipped. The cosine lobe is linear where it is not clamped:
// a face wholly in the hemisphere adds r . (its sums of d x radiance x dOmega), and a row that
// the hemisphere's boundary crosses adds r . (a difference of two running sums along the row),
// exactly the sum of its texels' terms (detail::filterIrradianceTexelByTexel adds them one by
// one, the reference the test compares with).
//
// Normalization. Each output is sum(weight x radiance x dOmega) / sum(weight x dOmega) over the
// visited texels: a constant environment filters to that constant up to rounding, whatever the
// cut-off or the level's discretization.
//
// cos^n. phongPow computes exp(n ln c) in float with +, -, *, / and exact bit operations: ln c as
// 2 atanh((c - 1) / (c + 1)) with as few series terms as keep n ln c within 1e-7 when c_min >=
// sqrt(1/2) (two at n = 2048), else after taking the exponent apart (m in [sqrt(1/2), sqrt(2)),
// five terms); exp by Cody-Waite reduction and a degree-7 Taylor polynomial. Relative error below
// 4e-6 over the cut-off cone (1.6e-6 measured; dominated by the rounding of n ln c, at most 9.2).
//
// Kernels. The integration loop is written once on eight-lane vector types and compiled twice: for
// the x86-64 baseline (SSE2) and with AVX2, chosen at run time (setSimdEnabled(false) forces the
// baseline). Both do the same IEEE operations in the same order, so they give the same bits.
//
// Determinism. Every output texel is computed alone from its own centre's direction, in one fixed
// order (faces, rows, eight-lane chunks whose float lane sums over a face are added in lane order
// into doubles), so it is the same bits with any thread count; parallelFor pins the floating-point
// environment, and nothing here calls libm.
#include "tessera/techniques/env_filter.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "tessera/raster/threading.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/fpenv.h"
#include "tessera/techniques/envmap.h"

namespace tessera::techniques::env {

namespace {

// Eight lanes as GCC/Clang vector types: on the x86-64 baseline each operation is two SSE ones, in
// the AVX2 build of the kernel (integrateAvx2) one AVX one; both do the same IEEE operations in
// the same order, so they give the same bits (no FMA: the build disables contraction). Every
// function taking these types is inlined into the two kernels, so no value crosses an ABI
// boundary and GCC's -Wpsabi note about AVX arguments does not apply.
// (-Wno-psabi for this file: techniques/CMakeLists.txt.)
constexpr int kLanes = 8;
using v8f = float __attribute__((vector_size(32)));
using v8i = int32_t __attribute__((vector_size(32)));
#define TESSERA_LANES inline __attribute__((always_inline))

constexpr double kPi = 3.141592653589793238462643383279502884;
constexpr double kPhongCutoff = 1e-4;  // of the lobe's peak
constexpr double kGgxTail = 1e-2;      // of D(h) (n.h) dh, left out
constexpr double kTexelsPerSigma = 3.0;
constexpr int32_t kMinSourceSize = 32;
constexpr int32_t kMaxSize = 16384;
constexpr int32_t kIrradianceSourceSize = 32;

TESSERA_LANES v8f load(const float* p) {
  v8f v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
TESSERA_LANES v8f select(v8i mask, v8f a, v8f b) {
  return (v8f)((mask & (v8i)a) | (~mask & (v8i)b));
}
TESSERA_LANES v8f splat(float x) { return v8f{} + x; }
TESSERA_LANES bool none(v8i mask) {
  uint64_t half[4];
  std::memcpy(half, &mask, sizeof half);
  return (half[0] | half[1] | half[2] | half[3]) == 0;
}
// ceil(p / q) for q > 0.
inline int32_t ceilDiv(int64_t p, int64_t q) {
  return int32_t(p >= 0 ? (p + q - 1) / q : -(-p / q));
}

// ln c = 2 atanh t, t = (c - 1) / (c + 1), by Terms terms of the series t + t^3/3 + t^5/5 + ...
// (c - 1 is exact for c in [1/2, 2]).
template <int Terms>
TESSERA_LANES v8f lnNearOne(v8f c) {
  const v8f t = (c - 1.0f) / (c + 1.0f), t2 = t * t;
  v8f series = splat(1.0f / float(2 * Terms - 1));
  for (int k = Terms - 1; k >= 1; --k) series = 1.0f / float(2 * k - 1) + t2 * series;
  return 2.0f * t * series;
}

// ln c for any positive normal c: c = 2^e m, m in [sqrt(1/2), sqrt(2)), five terms (|t| < 0.1716,
// the next term below 1e-9 relative).
TESSERA_LANES v8f lnAny(v8f c) {
  const v8i bits = (v8i)c;
  v8i e = ((bits >> 23) & 0xff) - 127;
  v8f m = (v8f)((bits & 0x7fffff) | 0x3f800000);  // [1, 2)
  const v8i big = m > splat(1.41421356f);
  m = select(big, m * 0.5f, m);
  e -= big;  // big is -1 where true
  return __builtin_convertvector(e, v8f) * 0.693147180559945f + lnNearOne<5>(m);
}

// exp(y) for y in [ln(1e-4) - 1e-5, 1e-5]: 2^k exp(r), r = y - k ln 2 in [-0.35, 0.35] (ln 2 split
// so that k ln2_hi is exact), exp(r) by its degree-7 Taylor polynomial in Estrin's form (error
// below 6e-9), 2^k added to the exponent bits (k >= -14: no denormals).
TESSERA_LANES v8f expNegative(v8f y) {
  const v8i k = __builtin_convertvector(y * 1.44269504088896f - 0.5f, v8i);
  const v8f kf = __builtin_convertvector(k, v8f);
  const v8f r = (y - kf * 0.693145751953125f) - kf * 1.428606820309417e-06f;
  const v8f r2 = r * r, r4 = r2 * r2;
  const v8f lo = (1.0f + r) + r2 * (0.5f + r * (1.0f / 6.0f));
  const v8f hi = (1.0f / 24.0f + r * (1.0f / 120.0f)) + r2 * (1.0f / 720.0f + r * (1.0f / 5040.0f));
  const v8f p = lo + r4 * hi;
  return (v8f)((v8i)p + (k << 23));
}

// c^n for c in [c_min, 1] (the caller clamps): Terms > 0 when c_min >= sqrt(1/2), so that the
// exponent need not be taken apart.
template <int Terms>
TESSERA_LANES v8f phongPowLanes(v8f c, float n) {
  const v8f lnc = Terms > 0 ? lnNearOne<(Terms > 0 ? Terms : 1)>(c) : lnAny(c);
  return expNegative(n * lnc);
}

// --- The source pyramid
// ---------------------------------------------------------------------------

struct SourceLevel {
  int32_t size = 0, stride = 0;
  // Six faces of size rows of stride floats; the padding is zero (no weight, no direction). The
  // premultiplied radiance rw, gw, bw always; the unit directions and solid angles w once the
  // level is chosen as a source (withGeometry), with each face's first moments: the sums of d
  // times (rw, gw, bw, w), for the linear (cosine) lobe's whole faces.
  std::vector<float> dx, dy, dz, w, rw, gw, bw;
  std::array<std::array<double, 12>, 6> moments{};
  bool geometry = false;
  size_t index(int f, int32_t j, int32_t i) const {
    return (size_t(f) * size_t(size) + size_t(j)) * size_t(stride) + size_t(i);
  }
};

// The exact solid angles of a face's texels (cubeTexelSolidAngle's formula with each corner's
// atan2 evaluated once: the same values, the same order of terms, so the same bits).
std::vector<double> faceSolidAngles(int32_t m) {
  std::vector<double> F(size_t(m + 1) * size_t(m + 1));
  const double inv = 2.0 / double(m);
  parallelFor(size_t(m + 1), [&](size_t row) {
    const int32_t j = int32_t(row);
    for (int32_t i = 0; i <= m; ++i) {
      const double x = double(i) * inv - 1.0, y = double(j) * inv - 1.0;
      F[size_t(j) * size_t(m + 1) + size_t(i)] =
          exact::atan2(x * y, __builtin_sqrt(x * x + y * y + 1.0));
    }
  });
  std::vector<double> omega(size_t(m) * size_t(m));
  auto at = [&](int32_t i, int32_t j) { return F[size_t(j) * size_t(m + 1) + size_t(i)]; };
  for (int32_t j = 0; j < m; ++j)
    for (int32_t i = 0; i < m; ++i)
      omega[size_t(j) * size_t(m) + size_t(i)] =
          at(i + 1, j + 1) - at(i, j + 1) - at(i + 1, j) + at(i, j);
  return omega;
}

SourceLevel allocateLevel(int32_t m) {
  SourceLevel s;
  s.size = m;
  s.stride = (m + kLanes - 1) / kLanes * kLanes + kLanes;
  const size_t n = size_t(6) * size_t(m) * size_t(s.stride);
  for (std::vector<float>* v : {&s.rw, &s.gw, &s.bw}) v->assign(n, 0.0f);
  return s;
}

// Directions, solid angles and moments of a level, once.
const SourceLevel& withGeometry(SourceLevel& s) {
  if (s.geometry) return s;
  const int32_t m = s.size;
  const std::vector<double> omega = faceSolidAngles(m);
  const size_t n = size_t(6) * size_t(m) * size_t(s.stride);
  for (std::vector<float>* v : {&s.dx, &s.dy, &s.dz, &s.w}) v->assign(n, 0.0f);
  parallelFor(size_t(6) * size_t(m), [&](size_t item) {
    const int f = int(item / size_t(m));
    const int32_t j = int32_t(item % size_t(m));
    for (int32_t i = 0; i < m; ++i) {
      glm::dvec3 d = cubeTexelDirection(f, i, j, m);
      d /= __builtin_sqrt(glm::dot(d, d));
      const size_t k = s.index(f, j, i);
      s.dx[k] = float(d.x), s.dy[k] = float(d.y), s.dz[k] = float(d.z);
      s.w[k] = float(omega[size_t(j) * size_t(m) + size_t(i)]);
    }
  });
  parallelFor(6, [&](size_t f) {
    std::array<double, 12> sum{};
    for (int32_t j = 0; j < m; ++j)
      for (int32_t i = 0; i < m; ++i) {
        const size_t k = s.index(int(f), j, i);
        const double e[4] = {s.rw[k], s.gw[k], s.bw[k], s.w[k]};
        for (int q = 0; q < 4; ++q) {
          sum[size_t(q)] += double(s.dx[k]) * e[q];
          sum[size_t(4 + q)] += double(s.dy[k]) * e[q];
          sum[size_t(8 + q)] += double(s.dz[k]) * e[q];
        }
      }
    s.moments[f] = sum;
  });
  s.geometry = true;
  return s;
}

std::vector<SourceLevel> buildPyramid(const TextureCube& radiance, int32_t coarsest) {
  std::vector<SourceLevel> levels;
  const int32_t m0 = radiance.size(0);
  levels.push_back(allocateLevel(m0));
  {
    SourceLevel& s = levels.back();
    const std::vector<double> omega = faceSolidAngles(m0);
    parallelFor(size_t(6) * size_t(m0), [&](size_t item) {
      const int f = int(item / size_t(m0));
      const int32_t j = int32_t(item % size_t(m0));
      for (int32_t i = 0; i < m0; ++i) {
        const glm::vec4 L = radiance.texel(f, 0, i, j);
        const double o = omega[size_t(j) * size_t(m0) + size_t(i)];
        const size_t k = s.index(f, j, i);
        s.rw[k] = float(double(L.r) * o), s.gw[k] = float(double(L.g) * o);
        s.bw[k] = float(double(L.b) * o);
      }
    });
  }
  while (levels.back().size % 2 == 0 && levels.back().size / 2 >= coarsest) {
    const SourceLevel& fine = levels.back();
    SourceLevel s = allocateLevel(fine.size / 2);
    parallelFor(size_t(6) * size_t(s.size), [&](size_t item) {
      const int f = int(item / size_t(s.size));
      const int32_t j = int32_t(item % size_t(s.size));
      for (int32_t i = 0; i < s.size; ++i) {
        const size_t a = fine.index(f, 2 * j, 2 * i), b = fine.index(f, 2 * j + 1, 2 * i);
        auto sum4 = [&](const std::vector<float>& v) {
          return float((double(v[a]) + double(v[a + 1])) + (double(v[b]) + double(v[b + 1])));
        };
        const size_t k = s.index(f, j, i);
        s.rw[k] = sum4(fine.rw), s.gw[k] = sum4(fine.gw), s.bw[k] = sum4(fine.bw);
      }
    });
    levels.push_back(std::move(s));
  }
  return levels;
}

// The coarsest pyramid level with at least three texels per sigma (and kMinSourceSize).
const SourceLevel& sourceFor(std::vector<SourceLevel>& pyramid, double sigma) {
  const double meanTexelAngle = 1.4472025091165353;  // sqrt(4 pi / 6)
  for (size_t l = pyramid.size(); l-- > 0;) {
    SourceLevel& s = pyramid[l];
    if (s.size >= kMinSourceSize && meanTexelAngle / double(s.size) * kTexelsPerSigma <= sigma)
      return withGeometry(s);
  }
  return withGeometry(pyramid.front());
}

// --- The cone's footprint on a face -------------------------------------------------------------

// R in face f's local frame: (a, b) along (sc, tc), c along the face's outward axis.
inline glm::dvec3 faceLocal(int f, glm::dvec3 r) {
  switch (f) {
    case 0:
      return {-r.z, -r.y, r.x};
    case 1:
      return {r.z, -r.y, -r.x};
    case 2:
      return {r.x, r.z, r.y};
    case 3:
      return {r.x, -r.z, -r.y};
    case 4:
      return {r.x, -r.y, r.z};
    default:
      return {-r.x, -r.y, -r.z};
  }
}

struct Cone {
  double cosAngle;  // c_min; <= 0 for a hemisphere
  double sinAngle;
};

// The range of sc = a / c over the cone within the face's half-space, from the planes through
// the face's other axis tangent to the cone: (R_c^2 - s^2) t^2 - 2 R_a R_c t + R_a^2 - s^2 = 0.
// False when the cone cannot reach the face.
bool coneExtent(const Cone& cone, double ra, double rc, double& lo, double& hi) {
  lo = -1.0, hi = 1.0;
  if (cone.cosAngle <= 0.0) return true;
  const double s = cone.sinAngle;
  if (rc <= s) {
    // The cone crosses (or lies behind) the face's plane. All of a face lies within 54.74
    // degrees of its axis; a cone of less than 17.6 degrees that crosses the plane cannot reach it.
    return rc >= -s && cone.cosAngle < 0.953;
  }
  const double A = rc * rc - s * s;
  const double root = s * __builtin_sqrt(ra * ra + rc * rc - s * s);
  lo = (ra * rc - root) / A, hi = (ra * rc + root) / A;
  return hi >= -1.0 && lo <= 1.0;
}

// Texel indices whose centres (2 i + 1) / m - 1 may lie in [lo, hi] (one texel of margin; the
// per-texel test decides).
inline void indexRange(double lo, double hi, int32_t m, int32_t& i0, int32_t& i1) {
  const double a = ((lo + 1.0) * double(m) - 1.0) * 0.5, b = ((hi + 1.0) * double(m) - 1.0) * 0.5;
  i0 = a <= 0.0 ? 0 : int32_t(a) - 1;
  i1 = b >= double(m - 1) ? m - 1 : int32_t(b) + 1;
  if (i0 < 0) i0 = 0;
  if (i1 > m - 1) i1 = m - 1;
}

// --- The lobes
// ------------------------------------------------------------------------------------

template <int Terms>
struct PhongLobe {
  float cMin, n;
  TESSERA_LANES v8i inside(v8f c) const { return c >= splat(cMin); }
  TESSERA_LANES v8f weight(v8f c) const {
    return phongPowLanes<Terms>(select(c >= splat(cMin), c, splat(cMin)), n);
  }
};

// D_GGX(h) (n.l) with (n.h)^2 = (1 + c) / 2, constant factors left out (they cancel): the
// denominator (1 - x) + x alpha^2 is written so that 1 - c is exact near the peak.
struct GgxLobe {
  float cMin, cMax, alpha2;  // the ring cMin <= c < cMax
  TESSERA_LANES v8i inside(v8f c) const { return (c >= splat(cMin)) & (c < splat(cMax)); }
  TESSERA_LANES v8f weight(v8f c) const {
    const v8f d = 0.5f * (1.0f - c) + (0.5f * (1.0f + c)) * alpha2;
    return c / (d * d);
  }
};

struct CosineLobe {
  TESSERA_LANES v8i inside(v8f c) const { return c > v8f{}; }
  TESSERA_LANES v8f weight(v8f c) const { return c; }
};

// The sums of weight x (radiance, 1) x dOmega over the texels inside the lobe (see normalized).
template <class Lobe>
TESSERA_LANES glm::dvec4 integrateBody(const SourceLevel& s, const Cone& cone, glm::dvec3 r,
                                       const Lobe& lobe, bool clipRowsToHemisphere) {
  const int32_t m = s.size;
  const v8f rx = splat(float(r.x)), ry = splat(float(r.y)), rz = splat(float(r.z));
  const v8i laneIndex = {0, 1, 2, 3, 4, 5, 6, 7};
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 local = faceLocal(f, r);
    double sLo, sHi, tLo, tHi;
    if (!coneExtent(cone, local.x, local.z, sLo, sHi)) continue;
    if (!coneExtent(cone, local.y, local.z, tLo, tHi)) continue;
    int32_t i0, i1, j0, j1;
    // Float lane sums over one face (a few hundred terms at most), then doubles in lane order.
    v8f aw{}, ar{}, ag{}, ab{};
    indexRange(sLo, sHi, m, i0, i1);
    indexRange(tLo, tHi, m, j0, j1);
    for (int32_t j = j0; j <= j1; ++j) {
      int32_t a = i0, b = i1;
      if (clipRowsToHemisphere) {
        // dot(R, (x, t, 1)) > 0 along the row: a half-line in x = (2 i + 1) / m - 1, i.e. in i
        // beyond k (one texel of margin again).
        const double t = (2.0 * double(j) + 1.0) / double(m) - 1.0;
        const double rest = local.y * t + local.z;
        if (local.x == 0.0) {
          if (rest <= 0.0) continue;
        } else {
          const double k = ((-rest / local.x + 1.0) * double(m) - 1.0) * 0.5;
          if (local.x > 0.0) {
            if (k > double(m)) continue;
            if (k > double(a)) a = int32_t(k);
          } else {
            if (k < -1.0) continue;
            if (k < double(b)) b = k < 0.0 ? 0 : int32_t(k) + 1;
          }
        }
      }
      const size_t base = s.index(f, j, 0);
      for (int32_t i = a; i <= b; i += kLanes) {
        const size_t k = base + size_t(i);
        const v8f c = rx * load(&s.dx[k]) + ry * load(&s.dy[k]) + rz * load(&s.dz[k]);
        const v8i keep = lobe.inside(c) & ((laneIndex + i) <= (v8i{} + b));
        if (none(keep)) continue;  // a corner of the cone's box: nothing to add
        const v8f wt = select(keep, lobe.weight(c), v8f{});
        aw += wt * load(&s.w[k]);
        ar += wt * load(&s.rw[k]);
        ag += wt * load(&s.gw[k]);
        ab += wt * load(&s.bw[k]);
      }
    }
    for (int l = 0; l < kLanes; ++l) {
      sum[0] += double(ar[l]), sum[1] += double(ag[l]), sum[2] += double(ab[l]);
      sum[3] += double(aw[l]);
    }
  }
  return glm::dvec4(sum[0], sum[1], sum[2], sum[3]);
}

glm::vec4 normalized(glm::dvec4 sum) {
  if (!(sum.w > 0.0)) return glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  return glm::vec4(float(sum.x / sum.w), float(sum.y / sum.w), float(sum.z / sum.w), 1.0f);
}

template <class Lobe>
glm::dvec4 integrateBaseline(const SourceLevel& s, const Cone& cone, glm::dvec3 r, const Lobe& lobe,
                             bool clip) {
  return integrateBody(s, cone, r, lobe, clip);
}
template <class Lobe>
__attribute__((target("avx2"))) glm::dvec4 integrateAvx2(const SourceLevel& s, const Cone& cone,
                                                         glm::dvec3 r, const Lobe& lobe,
                                                         bool clip) {
  return integrateBody(s, cone, r, lobe, clip);
}

// The kernel for this CPU: AVX2 where there is one, unless the scalar-reference switch
// (setSimdEnabled(false), threading.h) asks for the baseline, which gives the same bits.
template <class Lobe>
auto kernelFor() {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 && simdEnabled() ? &integrateAvx2<Lobe> : &integrateBaseline<Lobe>;
}

// --- Output
// ---------------------------------------------------------------------------------------

using CubeLevels = std::array<std::vector<std::vector<glm::vec4>>, 6>;

int chainLength(int32_t size) {
  int n = 1;
  while (size > 1) size /= 2, ++n;
  return n;
}

void checkSize(const char* what, int32_t size) {
  if (size < 1 || size > kMaxSize)
    throw std::invalid_argument(std::string(what) + ": size " + std::to_string(size) +
                                " is outside 1.." + std::to_string(kMaxSize));
}
void checkLevels(const char* what, int32_t size, int levels) {
  checkSize(what, size);
  if (levels < 1 || levels > chainLength(size))
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(levels) +
                                " levels requested, a " + std::to_string(size) +
                                "-texel face has a chain of " + std::to_string(chainLength(size)));
}
void checkInput(const char* what, const TextureCube& radiance) {
  if (radiance.empty()) throw std::invalid_argument(std::string(what) + ": empty radiance cube");
}

glm::dvec3 unitTexelDirection(int f, int32_t i, int32_t j, int32_t n) {
  const glm::dvec3 d = cubeTexelDirection(f, i, j, n);
  return d / __builtin_sqrt(glm::dot(d, d));
}

// One output level: body(face, i, j) for every texel, rows in parallel, a face at a time so that
// progress is reported from the calling thread.
template <class Body>
void forEachTexel(CubeLevels& out, int level, int32_t n, const Body& body,
                  const std::function<void(int face)>& faceDone) {
  for (int f = 0; f < 6; ++f) {
    std::vector<glm::vec4>& px = out[size_t(f)][size_t(level)];
    px.assign(size_t(n) * size_t(n), glm::vec4(0.0f));
    parallelFor(size_t(n), [&](size_t row) {
      const int32_t j = int32_t(row);
      for (int32_t i = 0; i < n; ++i) px[size_t(j) * size_t(n) + size_t(i)] = body(f, i, j);
    });
    faceDone(f);
  }
}

// Fractions of the work done: level l weighted by its texel count.
struct ProgressByLevel {
  const Progress& progress;
  int32_t size;
  int levels;
  double total = 0.0, done = 0.0;
  ProgressByLevel(const Progress& p, int32_t s, int l) : progress(p), size(s), levels(l) {
    for (int k = 0; k < levels; ++k) total += weight(k);
  }
  double weight(int k) const {
    const double n = double(std::max(1, size >> k));
    return n * n;
  }
  void faceDone(int level) {
    done += weight(level) / 6.0;
    if (progress) progress(std::min(1.0, done / total));
  }
};

TextureCube toCube(const CubeLevels& out, int32_t size) {
  return TextureCube::fromLevels(Format::rgba32Float, out, size);
}

}  // namespace

namespace {

// The number of atanh terms for a Phong level: 0 (the exponent taken apart) below sqrt(1/2),
// else the fewest that keep n ln c within 1e-7 over [c_min, 1].
int phongTerms(double cMin, double n) {
  if (cMin < 0.70710678118654752) return 0;
  const double t = (1.0 - cMin) / (1.0 + cMin);
  double tk = t * t * t;  // t^(2K+1)
  for (int k = 1; k < 5; ++k, tk *= t * t)
    if (n * 2.0 * tk / double(2 * k + 1) < 1e-7) return k;
  return 5;
}

template <class F>
auto withPhongTerms(int terms, const F& f) {
  switch (terms) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 5:
      return f(std::integral_constant<int, 5>{});
    default:
      return f(std::integral_constant<int, 0>{});
  }
}

double phongCutoffCosine(double n) { return exact::exp2(exact::log2(kPhongCutoff) / n); }

}  // namespace

namespace detail {
float phongPow(float c, float n) {
  return withPhongTerms(phongTerms(phongCutoffCosine(n), n), [&](auto terms) {
    return float(phongPowLanes<decltype(terms)::value>(splat(c), n)[0]);
  });
}
}  // namespace detail

double phongExponent(int level, int levels, double glossScale, double glossBias) {
  const double x = levels > 1 ? double(level) / double(levels - 1) : 0.0;
  return exact::exp2(glossScale * (1.0 - x) + glossBias);
}

double phongLevel(double exponent, int levels, double glossScale, double glossBias) {
  if (levels <= 1 || !(exponent > 0.0)) return 0.0;
  const double l = double(levels - 1) * (1.0 - (exact::log2(exponent) - glossBias) / glossScale);
  return l < 0.0 ? 0.0 : (l > double(levels - 1) ? double(levels - 1) : l);
}

TextureCube filterPhong(const TextureCube& radiance, const PhongOptions& options,
                        const Progress& progress) {
  checkInput("filterPhong", radiance);
  checkLevels("filterPhong", options.size, options.levels);
  PinnedFloatingPoint pinned;
  std::vector<SourceLevel> pyramid = buildPyramid(radiance, kMinSourceSize);
  CubeLevels out;
  for (auto& face : out) face.resize(size_t(options.levels));
  ProgressByLevel report(progress, options.size, options.levels);
  for (int l = 0; l < options.levels; ++l) {
    const int32_t n = std::max(1, options.size >> l);
    const double e = phongExponent(l, options.levels, options.glossScale, options.glossBias);
    const double cMin = phongCutoffCosine(e);
    const Cone cone{cMin, __builtin_sqrt(1.0 - cMin * cMin)};
    const SourceLevel& src = sourceFor(pyramid, 1.0 / __builtin_sqrt(e));
    withPhongTerms(phongTerms(cMin, e), [&](auto terms) {
      const PhongLobe<decltype(terms)::value> lobe{float(cMin), float(e)};
      const auto integrate = kernelFor<decltype(lobe)>();
      forEachTexel(
          out, l, n,
          [&](int f, int32_t i, int32_t j) {
            return normalized(
                integrate(src, cone, unitTexelDirection(f, i, j, n), lobe, cMin < 0.7));
          },
          [&](int) { report.faceDone(l); });
    });
  }
  return toCube(out, options.size);
}

TextureCube filterGgx(const TextureCube& radiance, const GgxOptions& options,
                      const Progress& progress) {
  checkInput("filterGgx", radiance);
  checkLevels("filterGgx", options.size, options.levels);
  PinnedFloatingPoint pinned;
  std::vector<SourceLevel> pyramid = buildPyramid(radiance, kMinSourceSize);
  CubeLevels out;
  for (auto& face : out) face.resize(size_t(options.levels));
  ProgressByLevel report(progress, options.size, options.levels);
  const SourceLevel& finest = withGeometry(pyramid.front());
  for (int l = 0; l < options.levels; ++l) {
    const int32_t n = std::max(1, options.size >> l);
    const double roughness = options.levels > 1 ? double(l) / double(options.levels - 1) : 0.0;
    const double alpha = roughness * roughness;
    if (alpha == 0.0) {
      // A mirror: the solid-angle-weighted mean of the source texels whose centres fall inside
      // the output texel (the finest texel under its centre when the source is coarser).
      forEachTexel(
          out, l, n,
          [&](int f, int32_t i, int32_t j) {
            // Source texel a's centre (a + 1/2) / m lies in [i / n, (i + 1) / n).
            const int64_t m = finest.size;
            const int32_t a0 = ceilDiv(2 * i * m - n, 2 * n);
            const int32_t b0 = ceilDiv(2 * j * m - n, 2 * n);
            int32_t a1 = ceilDiv(2 * (i + 1) * m - n, 2 * n) - 1;
            int32_t b1 = ceilDiv(2 * (j + 1) * m - n, 2 * n) - 1;
            const int32_t aNear = int32_t((2 * i + 1) * m / (2 * int64_t(n)));
            const int32_t bNear = int32_t((2 * j + 1) * m / (2 * int64_t(n)));
            const int32_t aLo = a1 < a0 ? aNear : a0, bLo = b1 < b0 ? bNear : b0;
            if (a1 < a0) a1 = aNear;
            if (b1 < b0) b1 = bNear;
            double sum[4] = {0.0, 0.0, 0.0, 0.0};
            for (int32_t b = bLo; b <= b1; ++b)
              for (int32_t a = aLo; a <= a1; ++a) {
                const size_t k = finest.index(f, b, a);
                sum[0] += finest.rw[k], sum[1] += finest.gw[k], sum[2] += finest.bw[k];
                sum[3] += finest.w[k];
              }
            return glm::vec4(float(sum[0] / sum[3]), float(sum[1] / sum[3]), float(sum[2] / sum[3]),
                             1.0f);
          },
          [&](int) { report.faceDone(l); });
      continue;
    }
    // The cone in l holding all but kGgxTail of the distribution: theta_l = 2 theta_h, T^2 =
    // tan^2 theta_h = alpha^2 (1 / kGgxTail - 1); at most the hemisphere.
    const double t2 = alpha * alpha * (1.0 / kGgxTail - 1.0);
    const double thetaCut = std::min(0.5 * kPi, 2.0 * exact::atan(__builtin_sqrt(t2)));
    const double nEquivalent = std::max(1.0, 0.5 / (alpha * alpha) - 0.5);
    const double sigma = 1.0 / __builtin_sqrt(nEquivalent);
    // Rings: the core (4 sigma) from the level of three texels per sigma, then rings of doubling
    // radius, each from the coarsest level with three texels per theta / 4 at its inner radius
    // (the scale over which GGX's tail changes); neighbours on one level merged.
    struct Ring {
      GgxLobe lobe;
      Cone cone;
      const SourceLevel* source;
    };
    std::vector<Ring> rings;
    for (double lo = 0.0; lo < thetaCut;) {
      const double hi = std::min(thetaCut, std::max(4.0 * sigma, 2.0 * lo));
      const SourceLevel* src = &sourceFor(pyramid, std::max(sigma, lo * (3.0 / 12.0)));
      const double cLo = hi >= 0.5 * kPi ? 0.0 : exact::cos(hi);
      const float cHi = lo == 0.0 ? 2.0f : float(exact::cos(lo));
      if (!rings.empty() && rings.back().source == src) {
        rings.back().lobe.cMin = float(cLo);
        rings.back().cone = {cLo, __builtin_sqrt(1.0 - cLo * cLo)};
      } else {
        rings.push_back(
            {{float(cLo), cHi, float(alpha * alpha)}, {cLo, __builtin_sqrt(1.0 - cLo * cLo)}, src});
      }
      lo = hi;
    }
    const auto integrate = kernelFor<GgxLobe>();
    forEachTexel(
        out, l, n,
        [&](int f, int32_t i, int32_t j) {
          const glm::dvec3 r = unitTexelDirection(f, i, j, n);
          glm::dvec4 sum(0.0);
          for (const Ring& ring : rings)
            sum += integrate(*ring.source, ring.cone, r, ring.lobe, ring.cone.cosAngle < 0.7);
          return normalized(sum);
        },
        [&](int) { report.faceDone(l); });
  }
  return toCube(out, options.size);
}

namespace {

// Per row of each face, the running sums of d x (rw, gw, bw, w) (the moments' layout): entry i
// sums the row's texels before i.
std::vector<double> rowPrefixSums(const SourceLevel& s) {
  const int32_t m = s.size;
  // (The texel centres' face coordinates follow the sums.)
  std::vector<double> prefix(size_t(6) * size_t(m) * size_t(m + 1) * 12 + size_t(m), 0.0);
  for (int32_t i = 0; i < m; ++i)
    prefix[prefix.size() - size_t(m) + size_t(i)] = (2.0 * double(i) + 1.0) / double(m) - 1.0;
  parallelFor(size_t(6) * size_t(m), [&](size_t row) {
    double* p = &prefix[row * size_t(m + 1) * 12];
    const size_t base = s.index(int(row / size_t(m)), int32_t(row % size_t(m)), 0);
    for (int32_t i = 0; i < m; ++i, p += 12) {
      const size_t k = base + size_t(i);
      const double e[4] = {s.rw[k], s.gw[k], s.bw[k], s.w[k]};
      const double d[3] = {s.dx[k], s.dy[k], s.dz[k]};
      for (int a = 0; a < 3; ++a)
        for (int q = 0; q < 4; ++q) p[12 + 4 * a + q] = p[4 * a + q] + d[a] * e[q];
    }
  });
  return prefix;
}

// The cosine convolution at r: the sum over the texels with dot(r, d) > 0 of dot(r, d) x (rw, gw,
// bw, w). The clamped cosine is linear where it is not clamped, so a face wholly in the
// hemisphere adds r . its moments, and a row crossed by the hemisphere's boundary adds r . (the
// difference of two running sums) over the texels on the positive side (found in double from
// the row's line, the same test for every texel).
glm::dvec4 irradianceSums(const SourceLevel& s, const std::vector<double>& prefix, glm::dvec3 r) {
  const int32_t m = s.size;
  double sum[12] = {};
  const double* centre = &prefix[prefix.size() - size_t(m)];  // (2 i + 1) / m - 1
  for (int f = 0; f < 6; ++f) {
    const glm::dvec3 local = faceLocal(f, r);
    const double lowest = local.z - std::abs(local.x) - std::abs(local.y);
    if (lowest > 1e-5) {  // every corner (+-1, +-1, 1), so every texel, well inside
      for (size_t q = 0; q < 12; ++q) sum[q] += s.moments[size_t(f)][q];
      continue;
    }
    if (local.z + std::abs(local.x) + std::abs(local.y) <= 0.0) continue;  // wholly behind
    for (int32_t j = 0; j < m; ++j) {
      const double rest = local.y * centre[j] + local.z;
      auto positive = [&](int32_t i) { return local.x * centre[i] + rest > 0.0; };
      int32_t a = 0, b = m;  // texels [a, b)
      if (local.x == 0.0) {
        if (rest <= 0.0) continue;
      } else {
        // The crossing, then moved onto the first texel of the other side by the test itself.
        const double k = ((-rest / local.x + 1.0) * double(m) - 1.0) * 0.5;
        int32_t c = k < 0.0 ? 0 : (k > double(m) ? m : int32_t(k));
        if (local.x > 0.0) {  // positive beyond the crossing
          while (c > 0 && positive(c - 1)) --c;
          while (c < m && !positive(c)) ++c;
          a = c;
        } else {  // positive before it
          while (c > 0 && !positive(c - 1)) --c;
          while (c < m && positive(c)) ++c;
          b = c;
        }
      }
      if (a >= b) continue;
      const double* row = &prefix[(size_t(f) * size_t(m) + size_t(j)) * size_t(m + 1) * 12];
      for (size_t q = 0; q < 12; ++q) sum[q] += row[size_t(b) * 12 + q] - row[size_t(a) * 12 + q];
    }
  }
  glm::dvec4 e;
  for (int q = 0; q < 4; ++q) e[q] = r.x * sum[q] + r.y * sum[4 + q] + r.z * sum[8 + q];
  return e;
}

template <class Sums>
TextureCube irradianceCube(const TextureCube& radiance, int32_t size, const Progress& progress,
                           const char* what, const Sums& sums) {
  checkInput(what, radiance);
  checkSize(what, size);
  PinnedFloatingPoint pinned;
  std::vector<SourceLevel> pyramid = buildPyramid(radiance, kIrradianceSourceSize);
  const SourceLevel& src = withGeometry(pyramid.back());  // the coarsest of >= 32 texels
  CubeLevels out;
  for (auto& face : out) face.resize(1);
  ProgressByLevel report(progress, size, 1);
  const auto sumsAt = sums(src);
  forEachTexel(
      out, 0, size,
      [&](int f, int32_t i, int32_t j) {
        return normalized(sumsAt(unitTexelDirection(f, i, j, size)));
      },
      [&](int) { report.faceDone(0); });
  return toCube(out, size);
}

}  // namespace

TextureCube filterIrradiance(const TextureCube& radiance, int32_t size, const Progress& progress) {
  return irradianceCube(radiance, size, progress, "filterIrradiance", [](const SourceLevel& src) {
    return [&src, prefix = rowPrefixSums(src)](glm::dvec3 r) {
      return irradianceSums(src, prefix, r);
    };
  });
}

namespace detail {
TextureCube filterIrradianceTexelByTexel(const TextureCube& radiance, int32_t size) {
  return irradianceCube(radiance, size, {}, "filterIrradianceTexelByTexel",
                        [](const SourceLevel& src) {
                          return [&src, integrate = kernelFor<CosineLobe>()](glm::dvec3 r) {
                            return integrate(src, Cone{0.0, 1.0}, r, CosineLobe{}, true);
                          };
                        });
}
}  // namespace detail

namespace {

// The real SH basis of bands 0..2 (Ramamoorthi and Hanrahan 2001, eq. 3), in the header's order.
std::array<double, 9> shBasis(glm::dvec3 d) {
  const double x = d.x, y = d.y, z = d.z;
  return {0.282094791773878143,
          0.488602511902919921 * y,
          0.488602511902919921 * z,
          0.488602511902919921 * x,
          1.092548430592079070 * x * y,
          1.092548430592079070 * y * z,
          0.315391565252520006 * (3.0 * z * z - 1.0),
          1.092548430592079070 * x * z,
          0.546274215296039535 * (x * x - y * y)};
}

}  // namespace

SphericalHarmonics9 projectSH9(const TextureCube& radiance) {
  checkInput("projectSH9", radiance);
  PinnedFloatingPoint pinned;
  const int32_t m = radiance.size(0);
  const std::vector<double> omega = faceSolidAngles(m);
  // Per-row partial sums, added in row order: the same bits with any thread count.
  std::vector<SphericalHarmonics9> rows(size_t(6) * size_t(m));
  parallelFor(rows.size(), [&](size_t item) {
    const int f = int(item / size_t(m));
    const int32_t j = int32_t(item % size_t(m));
    SphericalHarmonics9& acc = rows[item];
    for (int32_t i = 0; i < m; ++i) {
      const glm::dvec3 L = glm::dvec3(glm::vec3(radiance.texel(f, 0, i, j))) *
                           omega[size_t(j) * size_t(m) + size_t(i)];
      const std::array<double, 9> y = shBasis(unitTexelDirection(f, i, j, m));
      for (size_t k = 0; k < 9; ++k) acc.c[k] += L * y[k];
    }
  });
  SphericalHarmonics9 sh;
  for (const SphericalHarmonics9& r : rows)
    for (size_t k = 0; k < 9; ++k) sh.c[k] += r.c[k];
  return sh;
}

glm::dvec3 irradianceSH9(const SphericalHarmonics9& sh, glm::dvec3 n) {
  // E(n) / pi = sum_l (A_l / pi) c_lm Y_lm(n), A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4 (R&H eq. 8).
  static constexpr double kBand[9] = {1.0,  2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 0.25,
                                      0.25, 0.25,      0.25,      0.25};
  const std::array<double, 9> y = shBasis(n);
  glm::dvec3 e(0.0);
  for (size_t k = 0; k < 9; ++k) e += sh.c[k] * (kBand[k] * y[k]);
  return e;
}

TextureCube irradianceCubeSH9(const SphericalHarmonics9& sh, int32_t size) {
  checkSize("irradianceCubeSH9", size);
  PinnedFloatingPoint pinned;
  CubeLevels out;
  for (auto& face : out) face.resize(1);
  forEachTexel(
      out, 0, size,
      [&](int f, int32_t i, int32_t j) {
        const glm::dvec3 e = irradianceSH9(sh, unitTexelDirection(f, i, j, size));
        return glm::vec4(float(e.x), float(e.y), float(e.z), 1.0f);
      },
      [](int) {});
  return toCube(out, size);
}

namespace {

// Van der Corput's radical inverse in base 2 (Hammersley's second coordinate), exact.
double radicalInverse(uint32_t k) {
  k = (k << 16) | (k >> 16);
  k = ((k & 0x55555555u) << 1) | ((k & 0xaaaaaaaau) >> 1);
  k = ((k & 0x33333333u) << 2) | ((k & 0xccccccccu) >> 2);
  k = ((k & 0x0f0f0f0fu) << 4) | ((k & 0xf0f0f0f0u) >> 4);
  k = ((k & 0x00ff00ffu) << 8) | ((k & 0xff00ff00u) >> 8);
  return double(k) * (1.0 / 4294967296.0);
}

}  // namespace

Texture2D brdfLut(int32_t size) {
  checkSize("brdfLut", size);
  PinnedFloatingPoint pinned;
  // Karis 2013: GGX importance sampling of h with 1024 Hammersley points, Smith-Schlick G with
  // k = alpha / 2, alpha = roughness^2.
  constexpr int kSamples = 1024;
  std::vector<double> cosPhi(kSamples), sinPhi(kSamples), u2(kSamples);
  for (int k = 0; k < kSamples; ++k) {
    const double phi = 2.0 * kPi * (double(k) + 0.5) / double(kSamples);
    cosPhi[size_t(k)] = exact::cos(phi), sinPhi[size_t(k)] = exact::sin(phi);
    u2[size_t(k)] = radicalInverse(uint32_t(k));
  }
  std::vector<glm::vec4> px(size_t(size) * size_t(size));
  parallelFor(size_t(size), [&](size_t row) {
    const double roughness = (double(row) + 0.5) / double(size);
    const double alpha = roughness * roughness, a2 = alpha * alpha, kG = alpha * 0.5;
    for (int32_t i = 0; i < size; ++i) {
      const double nv = (double(i) + 0.5) / double(size);
      const glm::dvec3 v(__builtin_sqrt(1.0 - nv * nv), 0.0, nv);
      const double gv = nv / (nv * (1.0 - kG) + kG);
      double scale = 0.0, bias = 0.0;
      for (int k = 0; k < kSamples; ++k) {
        const double u = u2[size_t(k)];
        const double cosT = __builtin_sqrt((1.0 - u) / (1.0 + (a2 - 1.0) * u));
        const double sinT = __builtin_sqrt(1.0 - cosT * cosT);
        const glm::dvec3 h(sinT * cosPhi[size_t(k)], sinT * sinPhi[size_t(k)], cosT);
        const double vh = glm::dot(v, h);
        const double nl = 2.0 * vh * h.z - nv;
        if (nl <= 0.0 || vh <= 0.0) continue;
        const double g = gv * (nl / (nl * (1.0 - kG) + kG));
        const double gVis = g * vh / (h.z * nv);
        const double fc5 = 1.0 - vh, fc = fc5 * fc5 * fc5 * fc5 * fc5;
        scale += (1.0 - fc) * gVis;
        bias += fc * gVis;
      }
      px[row * size_t(size) + size_t(i)] =
          glm::vec4(float(scale / kSamples), float(bias / kSamples), 0.0f, 1.0f);
    }
  });
  return Texture2D::fromLevels(Format::rgba32Float, {px}, size, size);
}

}  // namespace tessera::techniques::env
