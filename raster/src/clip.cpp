#include "tessera/raster/clip.h"

#include <cmath>
#include <cstring>

namespace tessera {

uint32_t ClipPlanes::outcode(const glm::vec4& p) const {
  uint32_t code = 0;
  for (int i = 0; i < kCount; ++i) {
    // "not inside" rather than "outside", so NaN counts as outside every plane.
    if (!(plane[i].distance(p) >= 0.0f)) code |= 1u << i;
  }
  return code;
}

ClipPlanes makeClipPlanes(Convention convention, const Viewport& vp, GuardBand gb) {
  ClipPlanes c;
  c.plane[0] = convention == Convention::vulkan ? ClipPlane{{0, 0, 1, 0}, 0.0f}   // z >= 0
                                                : ClipPlane{{0, 0, 1, 1}, 0.0f};  // z >= -w
  c.plane[1] = ClipPlane{{0, 0, -1, 1}, 0.0f};                                    // z <= w
  c.plane[2] = ClipPlane{{0, 0, 0, 1}, -kMinW};                                   // w >= kMinW
  // Window x = x_ndc * px + ox; the guard band |x_w| <= limit in NDC is [lo, hi].
  float px = vp.width * 0.5f, ox = vp.x + px;
  float py = vp.height * 0.5f, oy = vp.y + py;
  float xlo = (-gb.limit - ox) / px, xhi = (gb.limit - ox) / px;
  float ylo = (-gb.limit - oy) / py, yhi = (gb.limit - oy) / py;
  c.plane[3] = ClipPlane{{1, 0, 0, -xlo}, 0.0f};  // x >= xlo * w
  c.plane[4] = ClipPlane{{-1, 0, 0, xhi}, 0.0f};  // x <= xhi * w
  c.plane[5] = ClipPlane{{0, 1, 0, -ylo}, 0.0f};
  c.plane[6] = ClipPlane{{0, -1, 0, yhi}, 0.0f};
  return c;
}

namespace {

// Where edge (in -> out) meets the plane: the point p = in + t (out - in), t = din / (din - dout).
// It is interpolated from the endpoint nearer to it, from `in` with t when t <= 1/2 and from
// `out` with s = 1 - t = dout / (dout - din) otherwise, so that the parameter is always small and
// keeps its precision: with w ranging over 1e34 along an edge (a vertex at w = 1e34, another at
// w = 1), the point sits within 1e-32 of one end in t, which no float or double near 1 can hold.
// The choice depends only on which vertex is inside, not on the edge's direction in the
// triangle, so two triangles sharing a clipped edge still get bit-identical new vertices.
template <class F>
ClipVertex lerpFromNearerEnd(const ClipVertex& in, F din, const ClipVertex& out, F dout,
                             uint32_t stride, float* v) {
  const F t = din / (din - dout);
  const bool fromIn = !(t > F(0.5));  // NaN: from `in` (the caller checks for finite results)
  const ClipVertex& a = fromIn ? in : out;
  const ClipVertex& b = fromIn ? out : in;
  const F u = fromIn ? t : dout / (dout - din);
  auto lerp = [u](float x, float y) { return float(F(x) + u * (F(y) - F(x))); };
  ClipVertex r;
  r.position = glm::vec4(lerp(a.position.x, b.position.x), lerp(a.position.y, b.position.y),
                         lerp(a.position.z, b.position.z), lerp(a.position.w, b.position.w));
  for (uint32_t k = 0; k < stride; ++k) v[k] = lerp(a.varyings[k], b.varyings[k]);
  r.varyings = v;
  return r;
}

bool finite(const glm::vec4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

// The intersection in float, and in double where float overflows: with |w| near 1e34 and beyond
// a plane's distance, the difference of two distances or of two coordinates can be infinite.
// In double every distance is finite (ClipPlane::distanceWide), and a point between two floats
// rounds back to a finite float.
ClipVertex intersect(const ClipVertex& in, float din, const ClipVertex& out, float dout,
                     const ClipPlane& plane, uint32_t stride, float*& scratch) {
  float* v = scratch;
  scratch += stride;
  ClipVertex r = lerpFromNearerEnd(in, din, out, dout, stride, v);
  bool ok = std::isfinite(din - dout) && finite(r.position);  // din - dout: the denominator
  for (uint32_t k = 0; k < stride && ok; ++k)
    ok = std::isfinite(v[k]) || !std::isfinite(in.varyings[k]) || !std::isfinite(out.varyings[k]);
  if (ok) return r;
  return lerpFromNearerEnd(in, plane.distanceWide(in.position), out,
                           plane.distanceWide(out.position), stride, v);
}

}  // namespace

int clipTriangle(const ClipVertex in[3], const ClipPlanes& planes, uint32_t planeMask,
                 uint32_t stride, ClipVertex* out, float* scratch) {
  ClipVertex bufA[kMaxClippedVertices], bufB[kMaxClippedVertices];
  ClipVertex* cur = bufA;
  ClipVertex* next = bufB;
  int n = 3, newVertices = 0;
  for (int i = 0; i < 3; ++i) cur[i] = in[i];
  for (int p = 0; p < ClipPlanes::kCount && n > 0; ++p) {
    if (!(planeMask & (1u << p))) continue;
    const ClipPlane& plane = planes.plane[p];
    float dist[kMaxClippedVertices];
    bool anyOut = false;
    for (int i = 0; i < n; ++i) {
      dist[i] = plane.distance(cur[i].position);
      if (!(dist[i] >= 0.0f)) anyOut = true;
    }
    if (!anyOut) continue;
    int m = 0;
    for (int i = 0; i < n; ++i) {
      int j = (i + 1) % n;
      bool inI = dist[i] >= 0.0f, inJ = dist[j] >= 0.0f;
      // A convex polygon gains at most one vertex per plane and two new ones; rounding can make
      // a nearly degenerate polygon cross a plane more often. Such a sliver is dropped rather
      // than overflow the buffers.
      if (m + int(inI) + int(inI != inJ) > kMaxClippedVertices) return 0;
      if (inI) next[m++] = cur[i];
      if (inI != inJ) {
        if (newVertices++ == kClipScratchVertices) return 0;
        next[m++] = inI ? intersect(cur[i], dist[i], cur[j], dist[j], plane, stride, scratch)
                        : intersect(cur[j], dist[j], cur[i], dist[i], plane, stride, scratch);
      }
    }
    n = m;
    ClipVertex* t = cur;
    cur = next;
    next = t;
  }
  for (int i = 0; i < n; ++i) out[i] = cur[i];
  return n;
}

}  // namespace tessera
