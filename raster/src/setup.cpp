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
  // The fixed-point range (clip.h, GuardBand): clipping keeps vertices inside it; a vertex beyond
  // it (or NaN) could not be converted to fixed point with a defined result, so the triangle is
  // not drawn.
  const float limit = float(1 << (23 - s));
  for (int k = 0; k < 3; ++k)
    if (!(std::fabs(v[k].x) <= limit && std::fabs(v[k].y) <= limit)) return false;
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

  // Interpolation planes. Coverage uses the snapped vertices, but the barycentrics come from the
  // unsnapped float positions (as llvmpipe's setup does): snapping moves a vertex by up to 1/512
  // pixel, which would shift every interpolated value by that much of its gradient. A triangle so
  // small that its float orientation disagrees with the snapped one falls back to the snapped
  // positions.
  double fx0 = v[0].x, fy0 = v[0].y;
  double ex1 = double(v[1].x) - fx0, ey1 = double(v[1].y) - fy0;
  double ex2 = double(v[2].x) - fx0, ey2 = double(v[2].y) - fy0;
  double det = ex1 * ey2 - ex2 * ey1;
  if (!(det * double(area) > 0.0)) {
    fx0 = double(X[0]) / scale;
    fy0 = double(Y[0]) / scale;
    ex1 = double(int64_t(X[1]) - X[0]) / scale;
    ey1 = double(int64_t(Y[1]) - Y[0]) / scale;
    ex2 = double(int64_t(X[2]) - X[0]) / scale;
    ey2 = double(int64_t(Y[2]) - Y[0]) / scale;
    det = ex1 * ey2 - ex2 * ey1;
  }
  const double inv = 1.0 / det;
  const double l1x = ey2 * inv, l1y = -ex2 * inv, l2x = -ey1 * inv, l2y = ex1 * inv;
  t.refX = bb.x0;
  t.refY = bb.y0;
  const double rx = double(bb.x0) + 0.5 - fx0, ry = double(bb.y0) + 0.5 - fy0;
  t.l1r = float(l1x * rx + l1y * ry);
  t.l2r = float(l2x * rx + l2y * ry);
  t.l1x = float(l1x);
  t.l1y = float(l1y);
  t.l2x = float(l2x);
  t.l2y = float(l2y);
  t.z0 = v[0].z;
  t.dz1 = v[1].z - v[0].z;
  t.dz2 = v[2].z - v[0].z;
  t.q0 = v[0].invW;
  t.q1 = v[1].invW;
  t.q2 = v[2].invW;
  return true;
}

}  // namespace tessera
