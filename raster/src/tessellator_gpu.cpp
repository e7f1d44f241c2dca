// The triangle-domain fixed-function tessellator (tessellator_gpu.h). The rules are described in
// docs/tessellation.md, "The GPU tessellator"; this file follows that description step by step:
//   1. levels: discard test, clamp, round (float), then 16.16 fixed point;
//   2. per level, its "half-edge" description: how many points half an edge has, where the
//      fractional split point is, the reciprocals of the floor and ceiling segment counts;
//   3. points: the outer ring edge by edge, then the inner rings spiralling in;
//   4. triangles: the first inner ring stitched to the outer edges by the ruler-function
//      transition, each further ring stitched to the next one regularly, then the centre.
#include "tessera/raster/tessellator_gpu.h"

#include <algorithm>
#include <cassert>

namespace tessera {
namespace {

// --- 16.16 fixed point -----------------------------------------------------------------------
// Unsigned, with wrap-around uint32 arithmetic throughout (every intermediate below stays under
// 2^32, see the comments).
using Fixed = uint32_t;
constexpr int kFracBits = 16;
constexpr Fixed kOne = Fixed(1) << kFracBits;
constexpr Fixed kHalf = kOne / 2;
constexpr Fixed kOneThird = 0x5555;   // 1/3 truncated to 16 bits
constexpr Fixed kTwoThirds = 0xaaaa;  // 2/3 truncated to 16 bits

Fixed floorFx(Fixed x) { return x & ~(kOne - 1); }
Fixed ceilFx(Fixed x) { return (x & (kOne - 1)) ? floorFx(x) + kOne : x; }

// 1/n in 16.16, rounded to nearest, for a segment count n in [1, 64].
Fixed reciprocal(int n) { return (kOne + Fixed(n) / 2) / Fixed(n); }

bool isNaN(float x) { return x != x; }

// A level already clamped to [1, 64] (finite) to 16.16, rounded to nearest, ties to even. x * 2^16
// is exact in float; its integer part and remainder are exact too.
Fixed toFixed(float x) {
  const float scaled = x * float(kOne);
  Fixed i = Fixed(scaled);  // 65536 <= scaled <= 2^22: in range
  const float rest = scaled - float(i);
  if (rest > 0.5f || (rest == 0.5f && (i & 1))) ++i;
  return i;
}

// The smallest integer >= x, for a finite x in [1, 64].
float ceilLevel(float x) {
  const int i = int(x);
  return float(i) < x ? float(i + 1) : float(i);
}

// Clamps to [lo, hi]; NaN gives lo.
float clampLevel(float x, float lo, float hi) {
  if (isNaN(x)) return lo;
  return std::min(hi, std::max(lo, x));
}

// Clears the highest set bit of a small non-negative value (0 stays 0).
int withoutTopBit(int v) {
  int top = 1;
  while (top * 2 <= v) top *= 2;
  return v == 0 ? 0 : v - top;
}

// --- The half-edge description of one level --------------------------------------------------
// A subdivision of [0, 1] with n segments is symmetric about 1/2, so the tessellator describes
// the half [0, 1/2] and mirrors it. Half a fractional level lies between two integers, floor and
// ceiling; the half edge has as many points as the ceiling, and exactly one of them (the split
// point) is absent from the floor subdivision. Each point is placed by lerping its position on
// the floor subdivision and on the ceiling subdivision by the fraction of the half level.
struct HalfEdge {
  bool odd = false;        // odd parity: the middle of the edge is a segment, not a point
  Fixed fraction = 0;      // fractional part of half the level
  int halfPoints = 0;      // points on the half edge, the end at 0 counted, the middle not
  int splitPoint = 0;      // the point that appears only on the ceiling subdivision
  Fixed invFloorSegs = 0;  // 1 / (segments of the floor level)
  Fixed invCeilSegs = 0;   // 1 / (segments of the ceiling level)
};

// Points on a full edge (both ends) for a 16.16 level of the given parity.
int pointsForLevel(Fixed level, bool odd) {
  const Fixed half = (level + 1) / 2;  // rounded halving
  if (odd) return int((ceilFx(kHalf + half) * 2) >> kFracBits);
  return int((ceilFx(half) * 2) >> kFracBits) + 1;
}

HalfEdge halfEdge(Fixed level, bool odd) {
  HalfEdge h;
  h.odd = odd;
  Fixed half = (level + 1) / 2;
  // Odd parity shifts by a half segment so the middle segment is whole; an even-parity level of 1
  // (equal spacing's inner level 1) is treated as the even level 2 would be on its half.
  if (odd || half == kHalf) half += kHalf;
  const Fixed lo = floorFx(half), hi = ceilFx(half);
  h.fraction = half - lo;
  h.halfPoints = int(hi >> kFracBits);
  const int loInt = int(lo >> kFracBits);
  if (lo == hi)
    h.splitPoint = h.halfPoints + 1;  // no split: a value no point index reaches
  else if (odd)
    h.splitPoint = lo == kOne ? 0 : (withoutTopBit(loInt - 1) << 1) + 1;
  else
    h.splitPoint = (withoutTopBit(loInt) << 1) + 1;
  int loSegs = int((lo * 2) >> kFracBits), hiSegs = int((hi * 2) >> kFracBits);
  if (odd) --loSegs, --hiSegs;
  h.invFloorSegs = reciprocal(loSegs);
  h.invCeilSegs = reciprocal(hiSegs);
  return h;
}

// The 16.16 position in [0, 1] of point `point` (0 = one end) of the edge described by h.
Fixed placePoint(const HalfEdge& h, int point) {
  bool mirrored = false;
  if (point >= h.halfPoints) {
    point = 2 * h.halfPoints - point - (h.odd ? 1 : 0);
    mirrored = true;
  }
  if (point == h.halfPoints) return kHalf;  // the middle, exactly
  const Fixed onCeil = Fixed(point);
  const Fixed onFloor = point > h.splitPoint ? onCeil - 1 : onCeil;
  // Both positions are at most 1/2 (0x8000), so each product and their sum stay under 2^31.
  const Fixed posFloor = onFloor * h.invFloorSegs;
  const Fixed posCeil = onCeil * h.invCeilSegs;
  Fixed pos = posFloor * (kOne - h.fraction) + posCeil * h.fraction;
  pos = (pos + kHalf) >> kFracBits;
  return mirrored ? kOne - pos : pos;
}

// --- Output ----------------------------------------------------------------------------------
// Builds the lists. Triangles are given in the tessellator's canonical order, which is clockwise
// with v pointing down (counter-clockwise with GL's u right, v up, i.e. GL's ccw).
class Builder {
 public:
  Builder(TessTriangles& out, TessVertexOrder order) : out_(out), order_(order) {}
  uint32_t point(Fixed u, Fixed v) {
    // 16.16 values up to 1.0 are exact in float.
    const float fu = float(u) / float(kOne), fv = float(v) / float(kOne);
    out_.coords.emplace_back(fu, fv, (1.0f - fu) - fv);
    return uint32_t(out_.coords.size() - 1);
  }
  void triangle(uint32_t a, uint32_t b, uint32_t c) {
    out_.indices.push_back(a);
    out_.indices.push_back(order_ == TessVertexOrder::ccw ? b : c);
    out_.indices.push_back(order_ == TessVertexOrder::ccw ? c : b);
  }

 private:
  TessTriangles& out_;
  TessVertexOrder order_;
};

// One side of a ring: its points' indices from one corner to the next, both corners included.
using Row = std::vector<uint32_t>;

// Position of point i on a half edge in the order points are added as a level grows: the ruler
// function order over a half edge of up to 32 segments. Entry i is the rank at which the point at
// position i appears; the transition stitch walks positions and emits a triangle for each row
// that has the point at that rank.
constexpr int kRulerRank[33] = {0, 32, 16, 8,  17, 4,  18, 9,  19, 2,  20, 10, 21, 5,  22, 11, 23,
                                1, 24, 12, 25, 6,  26, 13, 27, 3,  28, 14, 29, 7,  30, 15, 31};

// Stitches the outer edge `out` (its own parity and half-point count) to the first inner ring's
// side `in`, walking both rows from their start: first half by the ruler order, the middle by the
// parities, the second half mirrored.
void stitchTransition(Builder& b, const Row& in, int inHalf, bool inOdd, const Row& out,
                      int outHalf, bool outOdd) {
  if (inOdd) --inHalf;
  if (outOdd) --outHalf;
  size_t i = 0, o = 0;
  auto advanceOut = [&] {
    b.triangle(out.at(o), out.at(o + 1), in.at(i));
    ++o;
  };
  auto advanceIn = [&] {
    b.triangle(in.at(i), out.at(o), in.at(i + 1));
    ++i;
  };
  if (kRulerRank[0] < outHalf) advanceOut();
  for (int k = 1; k <= 32; ++k) {
    if (kRulerRank[k] < inHalf) advanceIn();
    if (kRulerRank[k] < outHalf) advanceOut();
  }
  if (inOdd && outOdd) {  // a quad across the middle
    b.triangle(in.at(i), out.at(o), in.at(i + 1));
    b.triangle(in.at(i + 1), out.at(o), out.at(o + 1));
    ++i, ++o;
  } else if (outOdd) {  // the outer row's middle segment, a triangle pointing in
    b.triangle(in.at(i), out.at(o), out.at(o + 1));
    ++o;
  } else if (inOdd) {  // the inner row's middle segment, a triangle pointing out
    b.triangle(in.at(i), out.at(o), in.at(i + 1));
    ++i;
  }
  for (int k = 32; k >= 1; --k) {
    if (kRulerRank[k] < outHalf) advanceOut();
    if (kRulerRank[k] < inHalf) advanceIn();
  }
  if (kRulerRank[0] < outHalf) advanceOut();
  assert(i + 1 == in.size() && o + 1 == out.size());
}

// Stitches a ring side `out` (n + 2 points) to the next inner side `in` (n points): a triangle at
// each end, and between them quads whose diagonals mirror about the middle.
void stitchRegular(Builder& b, const Row& in, const Row& out) {
  const size_t n = in.size();
  size_t i = 0, o = 0;
  b.triangle(out.at(o), out.at(o + 1), in.at(i));
  ++o;
  for (size_t p = 0; p + 1 < n; ++p, ++i, ++o) {
    if (p < n / 2) {
      b.triangle(out.at(o), in.at(i + 1), in.at(i));
      b.triangle(out.at(o), out.at(o + 1), in.at(i + 1));
    } else {
      b.triangle(in.at(i), out.at(o), out.at(o + 1));
      b.triangle(in.at(i), out.at(o + 1), in.at(i + 1));
    }
  }
  b.triangle(out.at(o), out.at(o + 1), in.at(i));
}

struct Levels {
  bool discarded = false, single = false;
  Fixed outer[3] = {0, 0, 0}, inner = 0;
  bool outerOdd[3] = {false, false, false}, innerOdd = false;
  int outerPoints[3] = {0, 0, 0}, innerPoints = 0;
};

Levels processLevels(const std::array<float, 3>& outerIn, float innerIn, TessSpacing spacing) {
  Levels L;
  for (float o : outerIn)
    if (!(o > 0.0f)) {  // NaN fails the comparison too
      L.discarded = true;
      return L;
    }
  const float lo = spacing == TessSpacing::fractionalEven ? 2.0f : 1.0f;
  const float hi =
      spacing == TessSpacing::fractionalOdd ? float(kMaxTessGenLevel - 1) : float(kMaxTessGenLevel);
  float outer[3], inner;
  for (int e = 0; e < 3; ++e) {
    outer[e] = clampLevel(outerIn[e], lo, hi);
    if (spacing == TessSpacing::equal) outer[e] = ceilLevel(outer[e]);
  }
  // fractional_odd: an inner level of 1 with an outer level above 1 (by more than half a 16.16
  // step) is raised to 1 + 2^-16, so it becomes three segments. Equal spacing gets the same
  // effect from its parity rule below (an inner 1 is treated as even: two segments).
  float innerLo = lo;
  if (spacing == TessSpacing::fractionalOdd) {
    const float oneAndHalfStep = 1.0f + 1.0f / float(2 * kOne);
    if (outer[0] > oneAndHalfStep || outer[1] > oneAndHalfStep || outer[2] > oneAndHalfStep)
      innerLo = 1.0f + 1.0f / float(kOne);
  }
  inner = clampLevel(innerIn, innerLo, hi);
  if (spacing == TessSpacing::equal) inner = ceilLevel(inner);

  for (int e = 0; e < 3; ++e) {
    L.outer[e] = toFixed(outer[e]);
    L.outerOdd[e] = spacing == TessSpacing::equal ? (int(outer[e]) & 1) != 0
                                                  : spacing == TessSpacing::fractionalOdd;
  }
  L.inner = toFixed(inner);
  L.innerOdd = spacing == TessSpacing::equal ? ((int(inner) & 1) != 0 && inner != 1.0f)
                                             : spacing == TessSpacing::fractionalOdd;
  if (spacing != TessSpacing::fractionalEven && L.inner == kOne && L.outer[0] == kOne &&
      L.outer[1] == kOne && L.outer[2] == kOne) {
    L.single = true;
    return L;
  }
  for (int e = 0; e < 3; ++e) L.outerPoints[e] = pointsForLevel(L.outer[e], L.outerOdd[e]);
  // At least one inner ring: 3 points a side (even: a centre point) or 4 (odd: a centre
  // triangle), even where the inner level asks for fewer.
  L.innerPoints = std::max(L.innerOdd ? 4 : 3, pointsForLevel(L.inner, L.innerOdd));
  return L;
}

}  // namespace

TriangleTessLevels triangleTessLevels(const std::array<float, 3>& outer, float inner,
                                      TessSpacing spacing) {
  const Levels L = processLevels(outer, inner, spacing);
  TriangleTessLevels t;
  t.discarded = L.discarded;
  if (L.discarded) return t;
  if (L.single) {
    t.outer[0] = t.outer[1] = t.outer[2] = t.inner = 1;
    return t;
  }
  for (int e = 0; e < 3; ++e) t.outer[e] = L.outerPoints[e] - 1;
  t.inner = L.innerPoints - 1;
  return t;
}

TessTriangles tessellateTriangle(const std::array<float, 3>& outer, float inner,
                                 TessSpacing spacing, TessVertexOrder order) {
  TessTriangles out;
  const Levels L = processLevels(outer, inner, spacing);
  if (L.discarded) return out;
  Builder b(out, order);
  if (L.single) {
    b.point(0, kOne);  // v = 1
    b.point(0, 0);     // w = 1
    b.point(kOne, 0);  // u = 1
    b.triangle(0, 1, 2);
    return out;
  }

  // Points of the outer ring, from the corner v = 1: the edge u = 0 towards w = 1, the edge v = 0
  // towards u = 1, the edge w = 0 back towards v = 1. Each edge's last point is the next edge's
  // first, so it is not repeated. Edges 0 and 2 run against their 1D parameter (v, resp. u,
  // decreases along them), so their points are placed mirrored.
  HalfEdge outerEdge[3];
  Row outerRow[3];
  for (int e = 0; e < 3; ++e) {
    outerEdge[e] = halfEdge(L.outer[e], L.outerOdd[e]);
    const int last = L.outerPoints[e] - 1;
    for (int p = 0; p < last; ++p) {
      const Fixed t = placePoint(outerEdge[e], e == 1 ? p : last - p);
      const uint32_t id = e == 0 ? b.point(0, t) : e == 1 ? b.point(t, 0) : b.point(t, kOne - t);
      outerRow[e].push_back(id);
    }
  }
  for (int e = 0; e < 3; ++e) outerRow[e].push_back(outerRow[(e + 1) % 3].front());

  // Inner rings. Ring r's sides are the inner subdivision with r points cut from each end; the
  // ring is pushed inwards by the position of point r scaled by 2/3 (the distance from an edge to
  // the centre in barycentric units), and its points slide by half that along the side.
  const HalfEdge innerEdge = halfEdge(L.inner, L.innerOdd);
  const int n = L.innerPoints;
  std::vector<std::array<Row, 3>> rings;  // rings[r - 1]
  for (int r = 1; r < n / 2; ++r) {
    const int first = r, last = n - 1 - r;
    Fixed inset = placePoint(innerEdge, first) * kTwoThirds;  // <= 0x8000 * 0xaaaa < 2^31
    inset = (inset + kHalf) >> kFracBits;
    const Fixed slide = (inset + 1) / 2;
    std::array<Row, 3> ring;
    for (int e = 0; e < 3; ++e) {
      for (int p = first; p < last; ++p) {
        const Fixed t = placePoint(innerEdge, e == 1 ? p : last - (p - first)) - slide;
        const uint32_t id = e == 0   ? b.point(inset, t)
                            : e == 1 ? b.point(t, inset)
                                     : b.point(t, kOne - t - inset);
        ring[e].push_back(id);
      }
    }
    for (int e = 0; e < 3; ++e) ring[e].push_back(ring[(e + 1) % 3].front());
    rings.push_back(std::move(ring));
  }
  if (!L.innerOdd) {  // even inner subdivision: the innermost "ring" is the centre point
    const uint32_t centre = b.point(kOneThird, kOneThird);
    rings.push_back({Row{centre}, Row{centre}, Row{centre}});
  }

  // Triangles, ring by ring from the outside in, each ring's sides in the order u = 0, v = 0,
  // w = 0. Between the outer edges and the first ring the rows have unrelated point counts and
  // are stitched by the transition rule; further rings differ by two points a side.
  for (size_t r = 0; r < rings.size(); ++r) {
    for (int e = 0; e < 3; ++e) {
      if (r == 0)
        stitchTransition(b, rings[0][e], innerEdge.halfPoints, L.innerOdd, outerRow[e],
                         outerEdge[e].halfPoints, L.outerOdd[e]);
      else
        stitchRegular(b, rings[r][e], rings[r - 1][e]);
    }
  }
  if (L.innerOdd) {  // odd inner subdivision: the innermost ring is one triangle
    const Row& side = rings.back()[0];
    b.triangle(side[0], side[0] + 1, side[0] + 2);
  }
  return out;
}

}  // namespace tessera
