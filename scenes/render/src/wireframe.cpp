#include "tessera/scenes/wireframe.h"

#include <algorithm>
#include <cmath>

#include "tessera/raster/clip.h"
#include "tessera/raster/setup.h"
#include "tessera/shading/color.h"

namespace tessera::scene {

void drawWireframe(ColorTarget& color, const DepthTarget& depth, const WireframeMesh& mesh,
                   Convention convention, glm::vec4 rgba) {
  const int32_t w = color.width(), h = color.height();
  if (color.format() != Format::rgba8Unorm && color.format() != Format::rgba8Srgb) return;
  if (depth.width() != w || depth.height() != h) return;
  const Viewport vp{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  uint8_t px[4];
  for (int k = 0; k < 4; ++k) px[k] = floatToUnorm8(rgba[k]);
  auto nearDistance = [&](const glm::vec4& p) {
    return std::min(convention == Convention::gl ? p.z + p.w : p.z, p.w - kMinW);
  };
  auto plot = [&](float x, float y, float z) {
    const int32_t wx = int32_t(std::floor(x)), wy = int32_t(std::floor(y));
    if (wx < 0 || wy < 0 || wx >= w || wy >= h) return;
    const int32_t row = convention == Convention::gl ? h - 1 - wy : wy;  // window to image rows
    if (!(z <= depth.read(wx, row) + 1.0f / 2048.0f)) return;
    std::copy(px, px + 4, color.row(row) + size_t(wx) * 4);
  };
  auto edge = [&](glm::vec4 a, glm::vec4 b) {
    const float da = nearDistance(a), db = nearDistance(b);
    if (!(da >= 0.0f) && !(db >= 0.0f)) return;  // behind (or NaN)
    if (da < 0.0f) a = a + (b - a) * (da / (da - db));
    if (db < 0.0f) b = b + (a - b) * (db / (db - da));
    const WindowVertex p = toWindow(a.x, a.y, a.z, a.w, convention, vp);
    const WindowVertex q = toWindow(b.x, b.y, b.z, b.w, convention, vp);
    if (!std::isfinite(p.x + p.y + q.x + q.y)) return;
    // The part inside the target (Liang-Barsky), so that a long edge costs its visible pixels.
    float t0 = 0.0f, t1 = 1.0f;
    const float dx = q.x - p.x, dy = q.y - p.y;
    auto inside = [&](float d, float lo, float hi, float o) {  // lo <= o + d t <= hi
      if (d == 0.0f) return o >= lo && o <= hi;
      float a = (lo - o) / d, b = (hi - o) / d;
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a), t1 = std::min(t1, b);
      return t0 <= t1;
    };
    if (!inside(dx, 0.0f, float(w), p.x) || !inside(dy, 0.0f, float(h), p.y)) return;
    const float x0 = p.x + dx * t0, y0 = p.y + dy * t0, z0 = p.z + (q.z - p.z) * t0;
    const float ex = dx * (t1 - t0), ey = dy * (t1 - t0), ez = (q.z - p.z) * (t1 - t0);
    const int n = std::max(1, int(std::ceil(std::max(std::fabs(ex), std::fabs(ey)))));
    for (int i = 0; i <= n; ++i) {
      const float t = float(i) / float(n);
      plot(x0 + ex * t, y0 + ey * t, z0 + ez * t);
    }
  };
  const size_t count = mesh.clip.size();
  for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) {
      const uint32_t i = mesh.indices[t + size_t(e)], j = mesh.indices[t + size_t(e + 1) % 3];
      if (i >= count || j >= count) continue;
      edge(mesh.clip[i], mesh.clip[j]);
    }
}

}  // namespace tessera::scene
