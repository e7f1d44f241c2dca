// The fuzzy test (compare.h): a pixel against the other image's 3x3 neighbourhood and the
// bilinear blends of the four cells around it, after dEQP's tcu::bilinearCompare. PixelTest::passes
// asks it both ways round.
//
// Why blends: a rasterizer whose edge lies a fraction of a pixel away from the other's gives an
// edge pixel the colour of the neighbour across the edge (a sharp edge: the 3x3 search finds
// it), or, with anti-aliasing or filtering, a mix of the colours on either side: a point of the
// bilinear surface between the neighbours. A wrong colour lies on neither.
//
// The blend of a cell with corners p00, p10, p01, p11 at (s, t) in [0, 1]^2 is
//   (1 - t) ((1 - s) p00 + s p10) + t ((1 - s) p01 + s p11),
// for fixed s a segment in t (and for fixed t one in s). Along a segment from p to q, channel c
// lies within tol of the pixel's value v for the t in one interval (|p + t (q - p) - v| <= tol is
// linear in t), so whether some point of the segment passes every channel is an intersection of
// intervals: exact. The other coordinate is taken every 1/16, both ways round.
#include <algorithm>
#include <cmath>

#include "pixel_test.h"

namespace tessera::detail {
namespace {

constexpr int kMaxChannels = 64;  // more channels than this: the blends are not searched
constexpr int kSteps = 16;        // the fixed coordinate of a cell's segments, every 1/kSteps

/// Whether some t in [0, 1] puts p + t (q - p) within tol of v in all n channels.
bool segmentPasses(const double* v, const double* p, const double* q, int n, double tol) {
  double lo = 0.0, hi = 1.0;
  for (int c = 0; c < n; ++c) {
    const double d = q[c] - p[c], e = p[c] - v[c];
    if (d == 0.0) {
      if (std::abs(e) > tol) return false;
      continue;
    }
    double t0 = (-tol - e) / d, t1 = (tol - e) / d;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  return true;
}

}  // namespace

bool PixelTest::fuzzyMatch(const Image& p, const Image& q, int x, int y) const {
  const int n = p.channels, w = p.width, h = p.height;
  auto index = [&](int px, int py) { return (size_t(py) * size_t(w) + size_t(px)) * size_t(n); };
  // The 3x3 neighbourhood, the pixel's own place first: most pixels pass there.
  const size_t self = index(x, y);
  for (int dy : {0, -1, 1})
    for (int dx : {0, -1, 1}) {
      const int nx = x + dx, ny = y + dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      const size_t other = index(nx, ny);
      bool ok = true;
      for (int c = 0; c < n && ok; ++c)
        ok = distance(unit(p, self + size_t(c)), unit(q, other + size_t(c))) <= tol_;
      if (ok) return true;
    }
  if (n > kMaxChannels) return false;

  double v[kMaxChannels];
  for (int c = 0; c < n; ++c) {
    v[c] = unit(p, self + size_t(c));
    if (!std::isfinite(v[c])) return false;  // a NaN or infinity matches only itself (above)
  }
  // The four cells with (x, y) as a corner, clamped at the borders.
  for (int cy : {y - 1, y})
    for (int cx : {x - 1, x}) {
      const int x0 = std::clamp(cx, 0, w - 1), x1 = std::clamp(cx + 1, 0, w - 1);
      const int y0 = std::clamp(cy, 0, h - 1), y1 = std::clamp(cy + 1, 0, h - 1);
      if (x0 == x1 && y0 == y1) continue;  // a single pixel: the 3x3 search covered it
      double c00[kMaxChannels], c10[kMaxChannels], c01[kMaxChannels], c11[kMaxChannels];
      bool usable = true;
      for (int c = 0; c < n && usable; ++c) {
        c00[c] = unit(q, index(x0, y0) + size_t(c));
        c10[c] = unit(q, index(x1, y0) + size_t(c));
        c01[c] = unit(q, index(x0, y1) + size_t(c));
        c11[c] = unit(q, index(x1, y1) + size_t(c));
        const double lo = std::min({c00[c], c10[c], c01[c], c11[c]});
        const double hi = std::max({c00[c], c10[c], c01[c], c11[c]});
        // Every blend lies between the corners' least and greatest value, channel by channel;
        // a NaN corner makes the comparisons false and the cell unusable.
        usable = v[c] >= lo - tol_ && v[c] <= hi + tol_ && std::isfinite(lo) && std::isfinite(hi);
      }
      if (!usable) continue;
      double from[kMaxChannels], to[kMaxChannels];
      for (int k = 0; k <= kSteps; ++k) {
        const double f = double(k) / kSteps;
        for (int c = 0; c < n; ++c) {  // s = f: from the top edge's point to the bottom edge's
          from[c] = c00[c] + f * (c10[c] - c00[c]);
          to[c] = c01[c] + f * (c11[c] - c01[c]);
        }
        if (segmentPasses(v, from, to, n, tol_)) return true;
        for (int c = 0; c < n; ++c) {  // t = f: from the left edge's point to the right edge's
          from[c] = c00[c] + f * (c01[c] - c00[c]);
          to[c] = c10[c] + f * (c11[c] - c10[c]);
        }
        if (segmentPasses(v, from, to, n, tol_)) return true;
      }
    }
  return false;
}

}  // namespace tessera::detail
