// Renders the pictures of docs/architecture.md and docs/tessellation.md with tessera itself.
//
//   build/bin/tessera_figures docs/images
//
// Each figure is drawn in two steps: a small "experiment" render whose fragment functor records
// what the pipeline did at each pixel (covered, helper lane, which tile), then a large "diagram"
// render that draws that record as coloured cells, grid lines, pixel centres and the triangle's
// snapped edges, all as triangles through the same pipeline.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/setup.h"
#include "tessera/raster/tessellator_adaptive.h"
#include "tessera/raster/tessellator_gpu.h"

using namespace tessera;

namespace {

template <class T>
struct Color {
  glm::vec<4, T> c;
};

struct ColorFS {
  template <class T>
  void operator()(const Color<T>& in, Fragment<T>& f) const {
    f.color = in.c;
  }
};

// --- the diagram canvas: solid triangles in pixel coordinates (y down) ----------------------

struct Canvas {
  int w, h;
  std::vector<glm::vec4> pos;
  std::vector<glm::vec4> col;
  void tri(glm::vec2 a, glm::vec2 b, glm::vec2 c, glm::vec4 colour) {
    for (glm::vec2 p : {a, b, c}) {
      pos.push_back(
          glm::vec4(p.x / float(w) * 2.0f - 1.0f, p.y / float(h) * 2.0f - 1.0f, 0.5f, 1.0f));
      col.push_back(colour);
    }
  }
  void rect(float x0, float y0, float x1, float y1, glm::vec4 c) {
    tri({x0, y0}, {x1, y0}, {x1, y1}, c);
    tri({x0, y0}, {x1, y1}, {x0, y1}, c);
  }
  void line(glm::vec2 a, glm::vec2 b, float width, glm::vec4 c) {
    glm::vec2 d = glm::normalize(b - a), n(-d.y, d.x);
    n *= width * 0.5f;
    tri(a - n, b - n, b + n, c);
    tri(a - n, b + n, a + n, c);
  }
  void dot(glm::vec2 p, float r, glm::vec4 c) {
    const int k = 12;
    for (int i = 0; i < k; ++i) {
      // cos/sin of multiples of 30 degrees, written out (no libm needed for a figure either)
      static const float cs[13][2] = {
          {1, 0},  {0.866f, 0.5f},   {0.5f, 0.866f},   {0, 1},  {-0.5f, 0.866f}, {-0.866f, 0.5f},
          {-1, 0}, {-0.866f, -0.5f}, {-0.5f, -0.866f}, {0, -1}, {0.5f, -0.866f}, {0.866f, -0.5f},
          {1, 0}};
      tri(p, p + r * glm::vec2(cs[i][0], cs[i][1]), p + r * glm::vec2(cs[i + 1][0], cs[i + 1][1]),
          c);
    }
  }
  void save(const std::string& path) const {
    ColorTarget target(w, h, Format::rgba8Srgb);
    target.clear(glm::vec4(1.0f));
    struct VS {
      const Canvas* c;
      Color<float> operator()(uint32_t i, glm::vec4& p) const {
        p = c->pos[i];
        return {c->col[i]};
      }
    };
    DrawCall call;
    call.vertexCount = uint32_t(pos.size());
    call.state.blend.enable = true;
    call.state.blend.srcColorFactor = BlendFactor::srcAlpha;
    call.state.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
    call.state.blend.dstAlphaFactor = BlendFactor::oneMinusSrcAlpha;  // keep the picture opaque
    draw(call, Framebuffer{&target, nullptr}, VS{this}, ColorFS{});
    writeImage(target, path);
    std::printf("wrote %s\n", path.c_str());
  }
};

// --- the experiment: one triangle on a small target, recording coverage and helper lanes -------

enum Cell : uint8_t { kOutside = 0, kCovered = 1, kHelper = 2 };

struct RecordFS {
  std::vector<uint8_t>* cells;
  int w;
  static constexpr bool sideEffects = true;  // it records every invocation
  static constexpr bool readsHelperInvocation = true;
  template <class T>
  void operator()(const Color<T>&, Fragment<T>& f) const {
    for (int lane = 0; lane < 4; ++lane) {
      int x = int(f.gl_FragCoord.x[lane]), y = int(f.gl_FragCoord.y[lane]);
      uint8_t& c = (*cells)[size_t(y) * size_t(w) + size_t(x)];
      if (c != kCovered) c = f.gl_HelperInvocation[lane] ? kHelper : kCovered;
    }
    f.color = glm::vec<4, T>(T(1.0f));
  }
};

const glm::vec4 kCoveredColour(0.25f, 0.45f, 0.85f, 1.0f), kHelperColour(1.0f, 0.75f, 0.35f, 1.0f);
const glm::vec4 kGrid(0.75f, 0.75f, 0.78f, 1.0f), kEdge(0.85f, 0.1f, 0.1f, 1.0f);

struct Experiment {
  int w, h;
  std::vector<uint8_t> cells;
};

Experiment runTriangle(int w, int h, const glm::vec2 v[3]) {
  Experiment e{w, h, std::vector<uint8_t>(size_t(w) * size_t(h), kOutside)};
  ColorTarget t(w, h, Format::rgba8Unorm);
  struct VS {
    const glm::vec2* v;
    int w, h;
    Color<float> operator()(uint32_t i, glm::vec4& p) const {
      p = glm::vec4(v[i].x / float(w) * 2.0f - 1.0f, v[i].y / float(h) * 2.0f - 1.0f, 0.5f, 1.0f);
      return {glm::vec4(1.0f)};
    }
  };
  DrawCall call;
  call.vertexCount = 3;
  setThreadCount(1);  // the record is written per pixel; one thread keeps the figure simple
  draw(call, Framebuffer{&t, nullptr}, VS{v, w, h}, RecordFS{&e.cells, w});
  setThreadCount(0);
  return e;
}

void drawCells(Canvas& cv, const Experiment& e, float s) {
  for (int y = 0; y < e.h; ++y)
    for (int x = 0; x < e.w; ++x) {
      uint8_t c = e.cells[size_t(y) * size_t(e.w) + size_t(x)];
      if (c == kCovered) cv.rect(x * s, y * s, (x + 1) * s, (y + 1) * s, kCoveredColour);
      if (c == kHelper) cv.rect(x * s, y * s, (x + 1) * s, (y + 1) * s, kHelperColour);
    }
  for (int x = 0; x <= e.w; ++x) cv.rect(x * s - 0.5f, 0, x * s + 0.5f, e.h * s, kGrid);
  for (int y = 0; y <= e.h; ++y) cv.rect(0, y * s - 0.5f, e.w * s, y * s + 0.5f, kGrid);
}

// Figure 1: the snapped triangle, its edges, pixel centres and the covered pixels.
void coverageFigure(const std::string& dir) {
  const int w = 20, h = 14;
  const float s = 32.0f;
  const glm::vec2 v[3] = {{2.3f, 1.6f}, {17.7f, 5.2f}, {6.1f, 12.8f}};
  Experiment e = runTriangle(w, h, v);
  Canvas cv{int(w * s), int(h * s), {}, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (e.cells[size_t(y) * size_t(w) + size_t(x)] == kCovered)
        cv.rect(x * s, y * s, (x + 1) * s, (y + 1) * s, kCoveredColour);
  for (int x = 0; x <= w; ++x) cv.rect(x * s - 0.5f, 0, x * s + 0.5f, h * s, kGrid);
  for (int y = 0; y <= h; ++y) cv.rect(0, y * s - 0.5f, w * s, y * s + 0.5f, kGrid);
  // The snapped vertices (8 sub-pixel bits) and the edges between them.
  glm::vec2 sv[3];
  for (int k = 0; k < 3; ++k) sv[k] = glm::round(v[k] * 256.0f) / 256.0f * s;
  for (int k = 0; k < 3; ++k) cv.line(sv[k], sv[(k + 1) % 3], 2.5f, kEdge);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      cv.dot({(x + 0.5f) * s, (y + 0.5f) * s}, 2.5f, glm::vec4(0.1f, 0.1f, 0.1f, 1));
  for (int k = 0; k < 3; ++k) cv.dot(sv[k], 6.0f, kEdge);
  cv.save(dir + "/coverage.png");
}

// Figure 2: the quads the fragment stage runs: covered lanes and helper lanes.
void quadFigure(const std::string& dir) {
  const int w = 20, h = 14;
  const float s = 32.0f;
  const glm::vec2 v[3] = {{2.3f, 1.6f}, {17.7f, 5.2f}, {6.1f, 12.8f}};
  Experiment e = runTriangle(w, h, v);
  Canvas cv{int(w * s), int(h * s), {}, {}};
  drawCells(cv, e, s);
  // Quad outlines every 2 pixels.
  for (int x = 0; x <= w; x += 2)
    cv.rect(x * s - 1.5f, 0, x * s + 1.5f, h * s, glm::vec4(0.2f, 0.2f, 0.2f, 1));
  for (int y = 0; y <= h; y += 2)
    cv.rect(0, y * s - 1.5f, w * s, y * s + 1.5f, glm::vec4(0.2f, 0.2f, 0.2f, 1));
  glm::vec2 sv[3];
  for (int k = 0; k < 3; ++k) sv[k] = glm::round(v[k] * 256.0f) / 256.0f * s;
  for (int k = 0; k < 3; ++k) cv.line(sv[k], sv[(k + 1) % 3], 2.5f, kEdge);
  cv.save(dir + "/quads.png");
}

// Figure 3: the tile grid. Random triangles, each tile tinted by how many triangles it was
// binned (bounding-box overlap, as the binner does).
void tileFigure(const std::string& dir) {
  const int w = 320, h = 192, tile = kTileSize;
  const int tx = (w + tile - 1) / tile, ty = (h + tile - 1) / tile;
  std::vector<glm::vec2> tris;
  uint32_t seed = 12345;
  auto rnd = [&]() {
    seed = seed * 1664525u + 1013904223u;
    return float(seed >> 8) / float(1 << 24);
  };
  for (int i = 0; i < 24; ++i) {
    glm::vec2 c(rnd() * w, rnd() * h);
    float r = 10.0f + 50.0f * rnd();
    for (int k = 0; k < 3; ++k)
      tris.push_back(c + glm::vec2((rnd() - 0.5f) * 2 * r, (rnd() - 0.5f) * 2 * r));
  }
  std::vector<int> count(size_t(tx * ty), 0);
  for (size_t t = 0; t < tris.size(); t += 3) {
    glm::vec2 lo = glm::min(glm::min(tris[t], tris[t + 1]), tris[t + 2]);
    glm::vec2 hi = glm::max(glm::max(tris[t], tris[t + 1]), tris[t + 2]);
    int x0 = std::max(0, int(lo.x) / tile), x1 = std::min(tx - 1, int(hi.x) / tile);
    int y0 = std::max(0, int(lo.y) / tile), y1 = std::min(ty - 1, int(hi.y) / tile);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ++count[size_t(y * tx + x)];
  }
  const float s = 2.0f;
  Canvas cv{int(w * s), int(h * s), {}, {}};
  for (int y = 0; y < ty; ++y)
    for (int x = 0; x < tx; ++x) {
      float k = std::min(1.0f, float(count[size_t(y * tx + x)]) / 8.0f);
      cv.rect(x * tile * s, y * tile * s, (x + 1) * tile * s, (y + 1) * tile * s,
              glm::vec4(1.0f, 1.0f - 0.5f * k, 1.0f - 0.8f * k, 1.0f));
    }
  for (size_t t = 0; t < tris.size(); t += 3)
    cv.tri(tris[t] * s, tris[t + 1] * s, tris[t + 2] * s, glm::vec4(0.25f, 0.45f, 0.85f, 0.55f));
  for (int x = 0; x <= tx; ++x)
    cv.rect(x * tile * s - 1.5f, 0, x * tile * s + 1.5f, h * s, glm::vec4(0.2f, 0.2f, 0.2f, 1));
  for (int y = 0; y <= ty; ++y)
    cv.rect(0, y * tile * s - 1.5f, w * s, y * tile * s + 1.5f, glm::vec4(0.2f, 0.2f, 0.2f, 1));
  cv.save(dir + "/tiles.png");
}

// Figure 4 (docs/tessellation.md): the GPU tessellator's triangles for three spacings (columns)
// and two level sets (rows). Each triangle is filled by its place in the emission order (blue
// first, orange last) and outlined. The domain is drawn with u = 1 at the lower right, v = 1 at
// the top and w = 1 at the lower left, so GL's ccw triangles are counter-clockwise on the page.
void tessellationFigure(const std::string& dir) {
  const float panel = 230, margin = 14;
  struct Set {
    std::array<float, 3> outer;
    float inner;
  };
  const Set sets[2] = {{{3.5f, 3.5f, 3.5f}, 3.5f}, {{1, 4.7f, 7.9f}, 2.3f}};
  const TessSpacing spacings[3] = {TessSpacing::equal, TessSpacing::fractionalOdd,
                                   TessSpacing::fractionalEven};
  Canvas cv{int(3 * panel), int(2 * panel), {}, {}};
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      const TessTriangles t = tessellateTriangle(sets[row].outer, sets[row].inner, spacings[col]);
      const float x0 = col * panel + margin, x1 = (col + 1) * panel - margin;
      const float yTop = row * panel + margin, yBottom = (row + 1) * panel - margin;
      // Canvas y grows downwards on the page here (the diagram's own convention).
      const glm::vec2 A(x1, yBottom), B((x0 + x1) / 2, yTop), C(x0, yBottom);  // u, v, w = 1
      auto at = [&](uint32_t i) {
        const glm::vec3& c = t.coords[i];
        return c.x * A + c.y * B + c.z * C;
      };
      const size_t n = t.triangleCount();
      for (size_t k = 0; k < n; ++k) {
        const float f = n > 1 ? float(k) / float(n - 1) : 0.0f;
        const glm::vec4 fill(0.55f + 0.45f * f, 0.70f + 0.05f * f, 0.95f - 0.55f * f, 1.0f);
        cv.tri(at(t.indices[3 * k]), at(t.indices[3 * k + 1]), at(t.indices[3 * k + 2]), fill);
      }
      for (size_t k = 0; k < n; ++k)
        for (int e = 0; e < 3; ++e) {
          const glm::vec2 a = at(t.indices[3 * k + size_t(e)]);
          const glm::vec2 b = at(t.indices[3 * k + size_t((e + 1) % 3)]);
          if (a != b) cv.line(a, b, 1.2f, glm::vec4(0.1f, 0.1f, 0.15f, 1.0f));
        }
    }
  cv.save(dir + "/tessellation.png");
}

// Figure 5 (docs/tessellation.md): the adaptive tessellator's seven patterns at depth 1, masks
// 1, 2, 4 (one edge), 3, 6, 5 (two edges) and 7, then an adaptive example: a triangle split
// wherever an edge is longer than a target that shrinks towards corner 0 (lower right). Split
// edges are drawn red, their midpoints as dots; children are filled by their order.
void adaptiveFigure(const std::string& dir) {
  const float panel = 190, margin = 16;
  const unsigned masks[7] = {1, 2, 4, 3, 6, 5, 7};
  Canvas cv{int(4 * panel), int(2 * panel), {}, {}};
  for (int k = 0; k < 8; ++k) {
    const int col = k % 4, row = k / 4;
    const float x0 = col * panel + margin, x1 = (col + 1) * panel - margin;
    const float yTop = row * panel + margin, yBottom = (row + 1) * panel - margin;
    // Corners 0, 1, 2 counter-clockwise on the page: lower right, top, lower left.
    const std::vector<glm::vec2> C = {{x1, yBottom}, {(x0 + x1) / 2, yTop}, {x0, yBottom}};
    const std::vector<uint32_t> idx = {0, 1, 2};
    auto evaluate = [&](const AdaptivePoint& p) {
      return p.weights[0] * C[p.corners[0]] + p.weights[1] * C[p.corners[1]] +
             p.weights[2] * C[p.corners[2]];
    };
    const unsigned mask = k < 7 ? masks[k] : 0;
    auto byMask = [&](const glm::vec2& a, const glm::vec2& b) {
      for (int e = 0; e < 3; ++e) {
        const glm::vec2 p = C[size_t(e)], q = C[size_t((e + 1) % 3)];
        if ((a == p && b == q) || (a == q && b == p)) return (mask >> e & 1u) != 0;
      }
      return false;
    };
    auto byLength = [&](const glm::vec2& a, const glm::vec2& b) {
      const glm::vec2 d = a - b, m = (a + b) * 0.5f - C[0];
      const float target = 6.0f + 0.35f * glm::length(m);  // finer near corner 0
      return glm::dot(d, d) > target * target;
    };
    const auto t = k < 7 ? tessellateAdaptive(idx, {}, 3, 1, 1000, evaluate, byMask)
                         : tessellateAdaptive(idx, {}, 3, 6, 100000, evaluate, byLength);
    const size_t n = t.triangles.size();
    for (size_t i = 0; i < n; ++i) {
      const float f = n > 1 ? float(i) / float(n - 1) : 0.0f;
      const glm::vec4 fill(0.55f + 0.45f * f, 0.70f + 0.05f * f, 0.95f - 0.55f * f, 1.0f);
      const AdaptiveTriangle& tri = t.triangles[i];
      cv.tri(t.positions[tri.point[0]], t.positions[tri.point[1]], t.positions[tri.point[2]], fill);
    }
    for (const AdaptiveTriangle& tri : t.triangles)
      for (int e = 0; e < 3; ++e)
        cv.line(t.positions[tri.point[e]], t.positions[tri.point[(e + 1) % 3]], k < 7 ? 1.5f : 0.8f,
                glm::vec4(0.1f, 0.1f, 0.15f, 1.0f));
    if (k < 7)
      for (int e = 0; e < 3; ++e)
        if (mask >> e & 1u) {
          const glm::vec2 a = C[size_t(e)], b = C[size_t((e + 1) % 3)];
          cv.line(a, b, 4.0f, kEdge);
          cv.dot((a + b) * 0.5f, 6.0f, kEdge);
        }
  }
  cv.save(dir + "/tessellation_adaptive.png");
}
}  // namespace

int main(int argc, char** argv) {
  std::string dir = argc > 1 ? argv[1] : "docs/images";
  std::filesystem::create_directories(dir);
  try {
    coverageFigure(dir);
    quadFigure(dir);
    tileFigure(dir);
    tessellationFigure(dir);
    adaptiveFigure(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera_figures: %s\n", e.what());
    return 1;
  }
  return 0;
}
