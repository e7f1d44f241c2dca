// Coverage identical to Mesa llvmpipe (GL convention), rendered through EGL surfaceless in the
// test itself: every pixel's last-writing triangle and its coverage count are compared.
// The test skips (visibly) where no EGL/GL is available.
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <iostream>
#include <random>

#include "shaders.h"
#include "tessera/glref/glref.h"

using namespace tessera;
using namespace tessera::test;

namespace {

const char* kVS = R"(#version 330 core
layout(location = 0) in vec4 position;
void main() { gl_Position = position; })";
const char* kIdFS = R"(#version 330 core
out uint id;
void main() { id = uint(gl_PrimitiveID + 1); })";
const char* kCountFS = R"(#version 330 core
out vec4 c;
void main() { c = vec4(1.0); })";

/// Writes gl_PrimitiveID + 1 (exact in a float target up to 2^24).
struct IdFS {
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>& frag) const {
    T id = T(float(frag.gl_PrimitiveID + 1));
    frag.color = glm::vec<4, T>(id, T(0.0f), T(0.0f), T(1.0f));
  }
};

struct Result {
  int w, h;
  std::vector<uint32_t> id;  // last writer per pixel (0 = none), top row first
  std::vector<float> count;  // fragments per pixel
};

Result renderTessera(const std::vector<glm::vec4>& clip, int w, int h) {
  std::vector<TestVertex> v;
  for (const glm::vec4& p : clip) v.push_back({p, glm::vec4(1.0f)});
  Result r{w, h, {}, {}};
  ColorTarget ids(w, h, Format::rgba32Float), counts(w, h, Format::rgba32Float);
  ids.clear(glm::vec4(0.0f));
  counts.clear(glm::vec4(0.0f));
  PipelineState st;
  st.convention = Convention::gl;
  drawList(v, st, Framebuffer{&ids, nullptr}, IdFS{});
  st.blend = additive();
  drawList(v, st, Framebuffer{&counts, nullptr}, ConstFS{});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      r.id.push_back(uint32_t(ids.read(x, y).x));
      r.count.push_back(counts.read(x, y).x);
    }
  return r;
}

Result renderGL(glref::Context& gl, const std::vector<glm::vec4>& clip, int w, int h) {
  Result r{w, h, {}, {}};
  glref::MeshDesc mesh;
  mesh.vertices = clip.data();
  mesh.vertexBytes = clip.size() * sizeof(glm::vec4);
  mesh.strideBytes = sizeof(glm::vec4);
  mesh.attributes = {{0, 4, 0}};
  mesh.vertexCount = uint32_t(clip.size());
  unsigned m = gl.mesh(mesh);
  unsigned idProg = gl.program(kVS, kIdFS), countProg = gl.program(kVS, kCountFS);
  unsigned idFb = gl.framebuffer(w, h, glref::ColorFormat::r32ui, false);
  unsigned countFb = gl.framebuffer(w, h, glref::ColorFormat::rgba32f, false);
  const float zero[4] = {0, 0, 0, 0};
  gl.clear(idFb, zero);
  gl.clear(countFb, zero);
  glref::DrawState st;
  gl.draw(idFb, idProg, m, st);
  st.blend = true;
  st.srcRGB = st.dstRGB = st.srcAlpha = st.dstAlpha = GL_ONE;
  gl.draw(countFb, countProg, m, st);
  r.id = gl.readR32UI(idFb);
  std::vector<float> c = gl.readRGBA32F(countFb);
  for (size_t i = 0; i < c.size(); i += 4) r.count.push_back(c[i]);
  gl.releaseMesh(m);
  gl.releaseProgram(idProg);
  gl.releaseProgram(countProg);
  gl.releaseFramebuffer(idFb);
  gl.releaseFramebuffer(countFb);
  return r;
}

struct Diff {
  int ids = 0, counts = 0, covered = 0;
};
Diff compare(const Result& a, const Result& b) {
  Diff d;
  for (size_t i = 0; i < a.id.size(); ++i) {
    d.ids += a.id[i] != b.id[i];
    d.counts += a.count[i] != b.count[i];
    d.covered += a.count[i] > 0;
  }
  return d;
}

class LlvmpipeCoverage : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    gl_ = glref::Context::create(&why);
    if (!gl_) TESSERA_NO_GL_REFERENCE(why);
    std::cout << "reference: " << gl_->renderer() << "\n";
  }
  std::unique_ptr<glref::Context> gl_;
};

// A window coordinate on the 1/256 sub-pixel grid, as NDC (exact for power-of-two sizes).
float ndc(float window, int size) { return window / float(size) * 2.0f - 1.0f; }

}  // namespace

TEST_F(LlvmpipeCoverage, RandomSubPixelTrianglesInsideTheViewport) {
  const int w = 256, h = 256;
  std::mt19937 rng(2026);
  std::uniform_int_distribution<int> pos(0, 256 * 256), off(-12 * 256, 12 * 256);
  std::vector<glm::vec4> clip;
  for (int i = 0; i < 4000; ++i) {
    int cx = pos(rng), cy = pos(rng);
    for (int k = 0; k < 3; ++k) {
      int x = std::clamp(cx + (i % 10 == 0 ? off(rng) * 6 : off(rng)), 0, 256 * 256);
      int y = std::clamp(cy + (i % 10 == 0 ? off(rng) * 6 : off(rng)), 0, 256 * 256);
      clip.push_back({ndc(float(x) / 256.0f, w), ndc(float(y) / 256.0f, h), 0.5f, 1.0f});
    }
  }
  Diff d = compare(renderTessera(clip, w, h), renderGL(*gl_, clip, w, h));
  std::cout << "random sub-pixel triangles: " << d.ids << " pixels with a different last triangle, "
            << d.counts << " with a different coverage count, of " << d.covered << " covered\n";
  EXPECT_EQ(d.ids, 0);
  EXPECT_EQ(d.counts, 0);
  EXPECT_GT(d.covered, 40000);
}

TEST_F(LlvmpipeCoverage, PerspectiveTriangles) {
  // w from 0.3 to 4: clip = ndc * w. Both renderers divide by w before snapping; tessera computes
  // x * (1 / w) as llvmpipe's draw module does.
  const int w = 256, h = 256;
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> p(-0.95f, 0.95f), d(-0.1f, 0.1f), ww(0.3f, 4.0f);
  std::vector<glm::vec4> clip;
  for (int i = 0; i < 3000; ++i) {
    glm::vec2 c(p(rng), p(rng));
    for (int k = 0; k < 3; ++k) {
      float wc = ww(rng);
      glm::vec2 n = glm::clamp(c + glm::vec2(d(rng), d(rng)), glm::vec2(-1.0f), glm::vec2(1.0f));
      clip.push_back({n.x * wc, n.y * wc, 0.5f * wc, wc});
    }
  }
  Diff df = compare(renderTessera(clip, w, h), renderGL(*gl_, clip, w, h));
  std::cout << "perspective triangles: " << df.ids << " id / " << df.counts
            << " count differences of " << df.covered << " covered pixels\n";
  EXPECT_EQ(df.ids, 0);
  EXPECT_EQ(df.counts, 0);
  EXPECT_GT(df.covered, 30000);
}

TEST_F(LlvmpipeCoverage, FansAndGridsWithVerticesOnPixelCentres) {
  const int w = 256, h = 256;
  std::vector<glm::vec4> clip;
  // A grid of 16x16 quads whose vertices are all pixel centres (x + 0.5, y + 0.5).
  for (int gy = 0; gy < 16; ++gy)
    for (int gx = 0; gx < 16; ++gx) {
      float x0 = 8.5f + gx * 15.0f, y0 = 8.5f + gy * 15.0f, x1 = x0 + 15.0f, y1 = y0 + 15.0f;
      glm::vec4 a(ndc(x0, w), ndc(y0, h), 0.5f, 1), b(ndc(x1, w), ndc(y0, h), 0.5f, 1);
      glm::vec4 c(ndc(x1, w), ndc(y1, h), 0.5f, 1), e(ndc(x0, w), ndc(y1, h), 0.5f, 1);
      clip.insert(clip.end(), {a, b, c, a, c, e});
    }
  // Fans of 64 slivers around pixel centres, rims on pixel centres as well.
  for (int f = 0; f < 9; ++f) {
    float cx = 40.5f + 85.0f * float(f % 3), cy = 40.5f + 85.0f * float(f / 3);
    for (int i = 0; i < 64; ++i) {
      auto rim = [&](int k) {
        double a = 2.0 * M_PI * double(k % 64) / 64.0;
        return glm::vec2(std::floor(cx + 35.0 * std::cos(a)) + 0.5f,
                         std::floor(cy + 35.0 * std::sin(a)) + 0.5f);
      };
      glm::vec2 r0 = rim(i), r1 = rim(i + 1);
      clip.push_back({ndc(cx, w), ndc(cy, h), 0.5f, 1});
      clip.push_back({ndc(r0.x, w), ndc(r0.y, h), 0.5f, 1});
      clip.push_back({ndc(r1.x, w), ndc(r1.y, h), 0.5f, 1});
    }
  }
  Diff d = compare(renderTessera(clip, w, h), renderGL(*gl_, clip, w, h));
  std::cout << "grids and fans on pixel centres: " << d.ids << " id / " << d.counts
            << " count differences of " << d.covered << " covered pixels\n";
  EXPECT_EQ(d.ids, 0);
  EXPECT_EQ(d.counts, 0);
  EXPECT_GT(d.covered, 50000);
}

TEST_F(LlvmpipeCoverage, TrianglesCutByTheViewportSides) {
  // Triangles reaching up to three viewports outside. llvmpipe clips them (snapping the new
  // vertices), tessera's guard band does not (its edges stay the original lines), so pixel centres
  // within a fraction of a pixel of such a triangle's edges may be decided differently. Asserted:
  // every differing pixel lies within 1 px of an edge of a triangle that leaves the viewport, and
  // they are fewer than 0.2% of the covered pixels.
  const int w = 256, h = 256;
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> p(-3.0f, 3.0f);
  std::vector<glm::vec4> clip;
  for (int i = 0; i < 300; ++i)
    for (int k = 0; k < 3; ++k) clip.push_back({p(rng), p(rng), 0.5f, 1.0f});
  Result a = renderTessera(clip, w, h), b = renderGL(*gl_, clip, w, h);
  auto win = [&](const glm::vec4& c) {
    return glm::dvec2((c.x * 0.5 + 0.5) * w, (c.y * 0.5 + 0.5) * h);
  };
  int differing = 0, offEdge = 0, covered = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      size_t i = size_t(y) * w + size_t(x);
      covered += a.count[i] > 0;
      if (a.id[i] == b.id[i] && a.count[i] == b.count[i]) continue;
      ++differing;
      // Window coordinates of the pixel centre (row y is from the top; GL's y is up).
      glm::dvec2 pc(x + 0.5, h - 1 - y + 0.5);
      double best = 1e30;
      for (size_t t = 0; t + 2 < clip.size(); t += 3)
        for (int e = 0; e < 3; ++e) {
          glm::dvec2 p0 = win(clip[t + e]), p1 = win(clip[t + (e + 1) % 3]);
          glm::dvec2 d = p1 - p0;
          double s = glm::clamp(glm::dot(pc - p0, d) / glm::dot(d, d), 0.0, 1.0);
          best = std::min(best, glm::length(pc - (p0 + s * d)));
        }
      offEdge += best > 1.0;
    }
  std::cout << "triangles cut by the viewport: " << differing << " differing pixels of " << covered
            << " covered (" << 100.0 * differing / covered << "%), " << offEdge
            << " farther than 1 px from an edge\n";
  EXPECT_EQ(offEdge, 0);
  EXPECT_LT(differing, covered / 500);
}
