#include "tessera/raster/setup.h"

#include <algorithm>
#include <cmath>

namespace tessera {

WindowVertex toWindow(float x, float y, float z, float w, Convention convention,
                      const Viewport& vp) {
  // The reciprocal first, then products: the order llvmpipe's draw module uses, so that window
  // coordinates (and with them the snapped vertices) agree bit for bit where it matters.
  float invW = 1.0f / w;
  float nx = x * invW, ny = y * invW, nz = z * invW;
  float px = vp.width * 0.5f, py = vp.height * 0.5f;
  WindowVertex r;
  r.x = nx * px + (vp.x + px);
  r.y = ny * py + (vp.y + py);
  if (convention == Convention::vulkan) {
    r.z = nz * (vp.maxDepth - vp.minDepth) + vp.minDepth;
  } else {
    r.z = nz * ((vp.maxDepth - vp.minDepth) * 0.5f) + (vp.maxDepth + vp.minDepth) * 0.5f;
  }
  r.invW = invW;
  return r;
}

namespace {

EdgeFunction makeEdge(int32_t ax, int32_t ay, int32_t bx, int32_t by, int s) {
  int64_t dx = int64_t(bx) - ax, dy = int64_t(by) - ay;
  bool topLeft = dy < 0 || (dy == 0 && dx > 0);
  int64_t h = int64_t(1) << (s - 1);
  int64_t k = (h - ay) * dx - (h - ax) * dy + (topLeft ? 0 : -1);
  EdgeFunction e;
  e.c = k >> s;  // floor division (arithmetic shift)
  e.a = int32_t(-dy);
  e.b = int32_t(dx);
  return e;
}

}  // namespace

bool setupTriangle(const SetupParams& p, const WindowVertex v[3], TriangleSetup& t) {
  const int s = p.subPixelBits;
  const float scale = float(1 << s);
  int32_t X[3], Y[3];
  for (int k = 0; k < 3; ++k) {
    // Round half to even (the pinned MXCSR rounding mode), as llvmpipe's subpixel_snap.
    X[k] = int32_t(std::lrint(v[k].x * scale));
    Y[k] = int32_t(std::lrint(v[k].y * scale));
  }
  int64_t area = (int64_t(Y[2]) - Y[0]) * (int64_t(X[1]) - X[0]) -
                 (int64_t(X[2]) - X[0]) * (int64_t(Y[1]) - Y[0]);
  if (area == 0) return false;

  // Facing, as seen in the picture: Vulkan's window y points down, GL's up.
  bool ccwInPicture = p.convention == Convention::vulkan ? area < 0 : area > 0;
  bool front = (p.frontFace == FrontFace::counterClockwise) == ccwInPicture;
  if (p.cullMode == CullMode::back && !front) return false;
  if (p.cullMode == CullMode::front && front) return false;
  t.frontFacing = front;

  // Pixel bounding box: first and last pixel centres inside the vertices' extent.
  int32_t minX = std::min({X[0], X[1], X[2]}), maxX = std::max({X[0], X[1], X[2]});
  int32_t minY = std::min({Y[0], Y[1], Y[2]}), maxY = std::max({Y[0], Y[1], Y[2]});
  const int32_t h = 1 << (s - 1), one = 1 << s;
  PixelRect bb;
  bb.x0 = std::max((minX - h + one - 1) >> s, p.bounds.x0);
  bb.y0 = std::max((minY - h + one - 1) >> s, p.bounds.y0);
  bb.x1 = std::min((maxX - h) >> s, p.bounds.x1);
  bb.y1 = std::min((maxY - h) >> s, p.bounds.y1);
  if (bb.empty()) return false;
  t.bbox = bb;

  // Edges of the clockwise (area > 0) ordering: edge k is opposite vertex k.
  int i1 = 1, i2 = 2;
  if (area < 0) std::swap(i1, i2);
  t.edge[0] = makeEdge(X[i1], Y[i1], X[i2], Y[i2], s);
  t.edge[1] = makeEdge(X[i2], Y[i2], X[0], Y[0], s);
  t.edge[2] = makeEdge(X[0], Y[0], X[i1], Y[i1], s);

  // Interpolation planes from the snapped positions, in double, rounded once to float.
  double inv = double(one) / double(area);  // area is in fixed-point units squared
  t.x0 = float(X[0]) / scale;
  t.y0 = float(Y[0]) / scale;
  t.l1x = float(double(int64_t(Y[2]) - Y[0]) * inv);
  t.l1y = float(-double(int64_t(X[2]) - X[0]) * inv);
  t.l2x = float(-double(int64_t(Y[1]) - Y[0]) * inv);
  t.l2y = float(double(int64_t(X[1]) - X[0]) * inv);
  t.z0 = v[0].z;
  t.dz1 = v[1].z - v[0].z;
  t.dz2 = v[2].z - v[0].z;
  t.q0 = v[0].invW;
  t.q1 = v[1].invW;
  t.q2 = v[2].invW;
  return true;
}

}  // namespace tessera
