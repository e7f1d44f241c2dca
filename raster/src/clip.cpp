#include "tessera/raster/clip.h"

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

// The point where edge (in -> out) meets the plane, always interpolated from the inside vertex.
ClipVertex intersect(const ClipVertex& in, float din, const ClipVertex& out, float dout,
                     uint32_t stride, float*& scratch) {
  float t = din / (din - dout);
  ClipVertex r;
  r.position = glm::vec4(in.position.x + t * (out.position.x - in.position.x),
                         in.position.y + t * (out.position.y - in.position.y),
                         in.position.z + t * (out.position.z - in.position.z),
                         in.position.w + t * (out.position.w - in.position.w));
  float* v = scratch;
  for (uint32_t k = 0; k < stride; ++k)
    v[k] = in.varyings[k] + t * (out.varyings[k] - in.varyings[k]);
  scratch += stride;
  r.varyings = v;
  return r;
}

}  // namespace

int clipTriangle(const ClipVertex in[3], const ClipPlanes& planes, uint32_t planeMask,
                 uint32_t stride, ClipVertex* out, float* scratch) {
  ClipVertex bufA[kMaxClippedVertices], bufB[kMaxClippedVertices];
  ClipVertex* cur = bufA;
  ClipVertex* next = bufB;
  int n = 3;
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
      if (inI) next[m++] = cur[i];
      if (inI != inJ) {
        next[m++] = inI ? intersect(cur[i], dist[i], cur[j], dist[j], stride, scratch)
                        : intersect(cur[j], dist[j], cur[i], dist[i], stride, scratch);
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
