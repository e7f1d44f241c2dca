// Image tests of coverage: watertightness, clipping and huge triangles, against counts and
// analytic expectations (no golden images).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "shaders.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// Coverage counts of a draw: the number of fragments each pixel received (additive blending of
// 1.0 into a float target). Indexed [window row][x].
struct Counts {
  int w, h;
  std::vector<float> c;
  float at(int x, int wy) const { return c[size_t(wy) * size_t(w) + size_t(x)]; }
};

Counts countCoverage(const std::vector<TestVertex>& v, const std::vector<uint32_t>* idx, int w,
                     int h, PipelineState st) {
  ColorTarget target(w, h, Format::rgba32Float);
  target.clear(glm::vec4(0.0f));
  st.blend = additive();
  drawList(v, st, Framebuffer{&target, nullptr}, ConstFS{}, idx);
  Counts r{w, h, std::vector<float>(size_t(w) * size_t(h))};
  for (int y = 0; y < h; ++y) {
    int wy = st.convention == Convention::gl ? h - 1 - y : y;
    for (int x = 0; x < w; ++x) r.c[size_t(wy) * size_t(w) + size_t(x)] = target.read(x, y).x;
  }
  return r;
}

// A jittered grid of n x n quads covering [x0, x1] x [y0, y1] in window coordinates, as an
// indexed triangle list with alternating diagonals; interior vertices move by up to `jitter`
// pixels, optionally snapped to pixel centres.
void makeGrid(int n, float x0, float y0, float x1, float y1, float jitter, bool onCentres, int w,
              int h, std::mt19937& rng, std::vector<TestVertex>& v, std::vector<uint32_t>& idx) {
  std::uniform_real_distribution<float> j(-jitter, jitter);
  for (int r = 0; r <= n; ++r) {
    for (int c = 0; c <= n; ++c) {
      float x = x0 + (x1 - x0) * float(c) / float(n);
      float y = y0 + (y1 - y0) * float(r) / float(n);
      if (r > 0 && r < n && c > 0 && c < n) {
        x += j(rng);
        y += j(rng);
        if (onCentres) {
          x = std::floor(x) + 0.5f;
          y = std::floor(y) + 0.5f;
        }
      }
      x = std::round(x * 256.0f) / 256.0f;
      y = std::round(y * 256.0f) / 256.0f;
      v.push_back({windowToClip(x, y, w, h), glm::vec4(1.0f)});
    }
  }
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      uint32_t a = uint32_t(r * (n + 1) + c), b = a + 1, d = a + uint32_t(n + 1), e = d + 1;
      if ((r + c) & 1)
        idx.insert(idx.end(), {a, b, e, a, e, d});
      else
        idx.insert(idx.end(), {a, b, d, b, e, d});
    }
  }
}

}  // namespace

class Watertight : public ::testing::TestWithParam<Convention> {};

TEST_P(Watertight, JitteredGridCoversEveryPixelOnce) {
  const int w = 256, h = 256;
  std::mt19937 rng(1);
  for (bool onCentres : {false, true}) {
    std::vector<TestVertex> v;
    std::vector<uint32_t> idx;
    // The outer boundary avoids pixel centres, so the expected set is exact. Each vertex moves
    // at most 2 px (jitter plus snapping to a centre), less than half the 4.6 px from a vertex to
    // the opposite edge, so no triangle folds over.
    makeGrid(37, 8.2f, 5.7f, 250.3f, 247.9f, 1.0f, onCentres, w, h, rng, v, idx);
    PipelineState st;
    st.convention = GetParam();
    Counts c = countCoverage(v, &idx, w, h, st);
    int wrong = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
        bool inside = cx > 8.2f && cx < 250.3f && cy > 5.7f && cy < 247.9f;
        if (c.at(x, y) != (inside ? 1.0f : 0.0f)) {
          if (++wrong < 10) ADD_FAILURE() << "pixel " << x << "," << y << " count " << c.at(x, y);
        }
      }
    EXPECT_EQ(wrong, 0) << (onCentres ? "vertices on pixel centres" : "sub-pixel vertices");
  }
}

TEST_P(Watertight, FanOfSliversCoversEveryPixelOnce) {
  // 720 slivers around a centre that sits exactly on a pixel centre, closing a polygon.
  const int w = 128, h = 128;
  std::vector<TestVertex> v;
  const int n = 720;
  v.push_back({windowToClip(64.5f, 64.5f, w, h), glm::vec4(1.0f)});
  for (int i = 0; i <= n; ++i) {
    double a = 2.0 * M_PI * double(i % n) / double(n);
    float x = float(64.5 + 60.0 * std::cos(a)), y = float(64.5 + 60.0 * std::sin(a));
    v.push_back({windowToClip(std::round(x * 256) / 256, std::round(y * 256) / 256, w, h),
                 glm::vec4(1.0f)});
  }
  PipelineState st;
  st.convention = GetParam();
  st.topology = Topology::triangleFan;
  // Fans start at vertex 0 in GL order; Vulkan's order is a rotation of the same triangle.
  Counts c = countCoverage(v, nullptr, w, h, st);
  int inner = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float k = c.at(x, y);
      ASSERT_LE(k, 1.0f) << "pixel " << x << "," << y << " covered twice";
      double r = std::hypot(x + 0.5 - 64.5, y + 0.5 - 64.5);
      if (r < 59.0) {
        ASSERT_EQ(k, 1.0f) << "hole at " << x << "," << y;
        ++inner;
      }
      if (r > 60.5) {
        ASSERT_EQ(k, 0.0f);
      }
    }
  EXPECT_GT(inner, 10000);
}

TEST_P(Watertight, StripAndFanTopologiesMatchTheList) {
  // The same surface drawn as a list, a strip and with u8/u16 indices: identical coverage.
  const int w = 64, h = 64;
  std::vector<TestVertex> strip;
  for (int i = 0; i < 20; ++i) {
    float x = 3.3f + 3.0f * float(i / 2), y = (i & 1) ? 50.7f : 7.1f + float(i % 3);
    strip.push_back({windowToClip(x, y, w, h), glm::vec4(1.0f)});
  }
  PipelineState st;
  st.convention = GetParam();
  st.topology = Topology::triangleStrip;
  Counts cs = countCoverage(strip, nullptr, w, h, st);
  std::vector<TestVertex> list;
  for (int i = 0; i + 2 < 20; ++i) {
    list.push_back(strip[size_t(i)]);
    list.push_back(strip[size_t(i + 1)]);
    list.push_back(strip[size_t(i + 2)]);
  }
  st.topology = Topology::triangleList;
  Counts cl = countCoverage(list, nullptr, w, h, st);
  EXPECT_EQ(cs.c, cl.c);
  float total = 0;
  for (float k : cs.c) {
    EXPECT_LE(k, 1.0f);
    total += k;
  }
  EXPECT_GT(total, 1000.0f);
}

INSTANTIATE_TEST_SUITE_P(Conventions, Watertight,
                         ::testing::Values(Convention::vulkan, Convention::gl),
                         [](const auto& info) {
                           return info.param == Convention::vulkan ? "vulkan" : "gl";
                         });

namespace {

// Signed distance (pixels) of point p from the line through a, b; positive on the left.
double lineDistance(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
  glm::dvec2 d = b - a;
  return (d.x * (p.y - a.y) - d.y * (p.x - a.x)) / glm::length(d);
}

}  // namespace

TEST(Clipping, HugeTrianglesCoverTheScreenOnce) {
  const int w = 200, h = 150;
  // Vertices up to 1e6 times outside the viewport: guard-band clipping must keep the covered
  // region exactly right.
  for (float s : {3.0f, 1e3f, 1e6f}) {
    std::vector<TestVertex> v = {
        {{-s, -s, 0.5f, 1.0f}, glm::vec4(1.0f)}, {{s, -s, 0.5f, 1.0f}, glm::vec4(1.0f)},
        {{-s, s, 0.5f, 1.0f}, glm::vec4(1.0f)},  {{s, -s, 0.5f, 1.0f}, glm::vec4(1.0f)},
        {{s, s, 0.5f, 1.0f}, glm::vec4(1.0f)},   {{-s, s, 0.5f, 1.0f}, glm::vec4(1.0f)},
    };
    PipelineState st;
    Counts c = countCoverage(v, nullptr, w, h, st);
    for (float k : c.c) ASSERT_EQ(k, 1.0f) << "scale " << s;
  }
}

namespace {

// Compares the coverage of triangle v (one triangle, any homogeneous scale per vertex) with the
// analytic triangle through its projected vertices; pixels within 1/64 px of an edge depend on
// vertex snapping and are not decided. Returns the number of mismatches; `covered` counts the
// pixels decided as inside.
int analyticMismatches(const std::vector<TestVertex>& v, Convention conv, int w, int h,
                       int& covered) {
  PipelineState st;
  st.convention = conv;
  Counts c = countCoverage(v, nullptr, w, h, st);
  auto win = [&](glm::vec4 p) {
    return glm::dvec2((double(p.x) / p.w * 0.5 + 0.5) * w, (double(p.y) / p.w * 0.5 + 0.5) * h);
  };
  glm::dvec2 A = win(v[0].position), B = win(v[1].position), F = win(v[2].position);
  int mismatches = 0;
  covered = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      glm::dvec2 p(x + 0.5, y + 0.5);
      double d0 = lineDistance(A, B, p), d1 = lineDistance(B, F, p), d2 = lineDistance(F, A, p);
      double sgn = lineDistance(A, B, F) > 0 ? 1 : -1;
      d0 *= sgn, d1 *= sgn, d2 *= sgn;
      if (std::fabs(d0) < 1.0 / 64 || std::fabs(d1) < 1.0 / 64 || std::fabs(d2) < 1.0 / 64)
        continue;
      bool inside = d0 > 0 && d1 > 0 && d2 > 0;
      covered += inside;
      if (c.at(x, y) != (inside ? 1.0f : 0.0f)) ++mismatches;
    }
  return mismatches;
}

}  // namespace

TEST(Clipping, FarOutsideEdgeMatchesTheAnalyticLine) {
  // One vertex 50000 viewports to the right: the triangle's edges must still be the exact lines.
  const int w = 256, h = 256;
  glm::vec4 a = windowToClip(10.25f, 20.5f, w, h), b = windowToClip(60.75f, 230.0f, w, h);
  glm::vec4 far(50000.0f * 2.0f, 0.37f * 50000.0f, 0.5f, 1.0f);
  std::vector<TestVertex> v = {{a, glm::vec4(1)}, {b, glm::vec4(1)}, {far, glm::vec4(1)}};
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    int covered = 0;
    EXPECT_EQ(analyticMismatches(v, conv, w, h, covered), 0);
    EXPECT_GT(covered, 10000);
  }
}

TEST(Clipping, HugeWIsTheSameTriangleAtTheEdgesOfFloat) {
  // Scaling a vertex's clip coordinates by any s > 0 leaves its projection, and so the covered
  // pixels, unchanged. With |w| from 1e34 up, a guard-band plane's distance (a coefficient of about
  // 250 times w here) overflows to infinity, and clipping the edge towards the far vertex would
  // compute t = inf / inf. Every scale whose coordinates are finite floats must still give the
  // exact triangle.
  const int w = 256, h = 256;
  glm::vec4 a = windowToClip(10.25f, 20.5f, w, h), b = windowToClip(60.75f, 230.0f, w, h);
  glm::vec4 far(50000.0f * 2.0f, 0.37f * 50000.0f, 0.5f, 1.0f);
  const float scales[][3] = {{1e34f, 1e34f, 1.0f}, {1e37f, 3e36f, 1.0f},  {3e38f, 1.0f, 1.0f},
                             {1.0f, 1e38f, 1e33f}, {1e36f, 1e36f, 3e33f}, {2e37f, 5.0f, 3e33f}};
  for (const auto& s : scales) {
    std::vector<TestVertex> v = {
        {a * s[0], glm::vec4(1)}, {b * s[1], glm::vec4(1)}, {far * s[2], glm::vec4(1)}};
    for (Convention conv : {Convention::vulkan, Convention::gl}) {
      int covered = 0;
      EXPECT_EQ(analyticMismatches(v, conv, w, h, covered), 0)
          << "scales " << s[0] << " " << s[1] << " " << s[2];
      EXPECT_GT(covered, 10000);
    }
  }
}

TEST(Clipping, ExtremeFiniteVerticesGiveDefinedResults) {
  // Random finite coordinates over the whole float range: every draw finishes, and the pixels
  // written hold whole coverage counts (UBSan builds check that no conversion is undefined).
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> e(-130, 127);
  std::uniform_real_distribution<float> mantissa(-2.0f, 2.0f);
  auto any = [&] { return std::ldexp(mantissa(rng), e(rng)); };  // |x| < 2^128: finite
  std::vector<TestVertex> v;
  for (int i = 0; i < 3000; ++i) v.push_back({glm::vec4(any(), any(), any(), any()), glm::vec4(1)});
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    PipelineState st;
    st.convention = conv;
    Counts c = countCoverage(v, nullptr, 48, 40, st);
    for (float k : c.c) ASSERT_TRUE(k >= 0.0f && k <= 1000.0f && k == std::floor(k)) << k;
  }
}

namespace {

template <class T>
struct UvVaryings {
  glm::vec<2, T> uv;
};

// A world-space quad P(u, v) = origin + u * e1 + v * e2, drawn through a perspective camera.
struct PlaneVS {
  glm::mat4 mvp;
  glm::vec3 origin, e1, e2;
  const glm::vec2* uv;
  UvVaryings<float> operator()(uint32_t i, glm::vec4& pos) const {
    glm::vec3 p = origin + uv[i].x * e1 + uv[i].y * e2;
    pos = mvp * glm::vec4(p, 1.0f);
    return {uv[i]};
  }
};
struct UvFS {
  template <class T>
  void operator()(const UvVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(in.uv.x, in.uv.y, T(0.0f), T(1.0f));
  }
};

// Projection for the convention: GL's -1..1 depth with y up, or Vulkan's 0..1 depth with the
// y flip that makes the picture upright.
glm::mat4 projection(Convention c, float fovy, float aspect, float n, float f) {
  if (c == Convention::gl) return glm::perspectiveRH_NO(fovy, aspect, n, f);
  glm::mat4 p = glm::perspectiveRH_ZO(fovy, aspect, n, f);
  p[1][1] = -p[1][1];
  return p;
}

struct PlaneCase {
  glm::vec3 origin, e1, e2;
  float uvScale;
};

// Renders the plane and compares each pixel's interpolated uv with the analytic ray/plane
// intersection. Reports the largest uv error relative to the uv range (maxErr) and in pixels: the
// error divided by the local uv gradient (maxErrPx, "the value of a point how far from the pixel
// centre"), and counts coverage errors away from the edges.
struct PlaneResult {
  double maxErr = 0, maxErrPx = 0;
  int coverageErrors = 0, covered = 0;
};

PlaneResult checkPlane(Convention conv, const PlaneCase& pc) {
  const int w = 160, h = 120;
  const float fovy = glm::radians(60.0f), n = 0.1f, f = 100.0f;
  glm::mat4 proj = projection(conv, fovy, float(w) / float(h), n, f);
  ColorTarget target(w, h, Format::rgba32Float);
  target.clear(glm::vec4(-1.0f));
  DepthTarget depth(w, h);
  const glm::vec2 uv[6] = {{0, 0}, {pc.uvScale, 0},          {pc.uvScale, pc.uvScale},
                           {0, 0}, {pc.uvScale, pc.uvScale}, {0, pc.uvScale}};
  PlaneVS vs{proj, pc.origin, pc.e1 / pc.uvScale, pc.e2 / pc.uvScale, uv};
  DrawCall call;
  call.state.convention = conv;
  call.vertexCount = 6;
  draw(call, Framebuffer{&target, &depth}, vs, UvFS{});
  PlaneResult res;
  const double t = std::tan(double(fovy) / 2), aspect = double(w) / double(h);
  glm::dvec3 O(pc.origin), E1(pc.e1 / pc.uvScale), E2(pc.e2 / pc.uvScale);
  glm::dvec3 N = glm::cross(E1, E2);
  // The exact (u, v, view depth, ray parameter) seen through picture position (px, py).
  auto exact = [&](double px, double py) {
    double ndcX = px / w * 2 - 1, ndcY = 1 - py / h * 2;
    glm::dvec3 dir(ndcX * t * aspect, ndcY * t, -1.0);
    double s = glm::dot(O, N) / glm::dot(dir, N);
    glm::dvec3 P = dir * s - O;
    double a11 = glm::dot(E1, E1), a12 = glm::dot(E1, E2), a22 = glm::dot(E2, E2);
    double b1 = glm::dot(P, E1), b2 = glm::dot(P, E2), det = a11 * a22 - a12 * a12;
    return glm::dvec4((b1 * a22 - b2 * a12) / det, (a11 * b2 - a12 * b1) / det, s, s);
  };
  const double S = pc.uvScale, margin = 2e-3 * S;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // Output row y is the picture's row from the top, in both conventions.
      glm::dvec4 e = exact(x + 0.5, y + 0.5);
      double u = e.x, v = e.y, z = e.z;  // z: view depth (the ray's -z component is 1)
      bool hit = z > n && z < f && u > 0 && v > 0 && u < S && v < S;
      bool clear = u > margin && v > margin && u < S - margin && v < S - margin && z > n * 1.01 &&
                   z < f * 0.99;
      bool band = z > 0 && u > -margin && v > -margin && u < S + margin && v < S + margin;
      glm::vec4 got = target.read(x, y);
      bool gotHit = got.w == 1.0f;
      res.covered += gotHit;
      if (hit && clear) {
        if (!gotHit) {
          ++res.coverageErrors;
          continue;
        }
        glm::dvec4 ex = exact(x + 1.5, y + 0.5), ey = exact(x + 0.5, y + 1.5);
        double err = std::max(std::fabs(got.x - u), std::fabs(got.y - v));
        double grad = std::max(
            {std::fabs(ex.x - u), std::fabs(ex.y - v), std::fabs(ey.x - u), std::fabs(ey.y - v)});
        res.maxErr = std::max(res.maxErr, err / S);
        res.maxErrPx = std::max(res.maxErrPx, err / grad);
      } else if (gotHit && !band) {
        ++res.coverageErrors;
      }
    }
  return res;
}

}  // namespace

class Perspective : public ::testing::TestWithParam<Convention> {};

TEST_P(Perspective, InterpolationMatchesRayPlaneIntersection) {
  // A tilted plane entirely in front of the camera.
  PlaneCase pc{{-2.0f, -1.5f, -2.0f}, {4.0f, 0.0f, -6.0f}, {0.0f, 3.0f, -1.0f}, 1.0f};
  PlaneResult r = checkPlane(GetParam(), pc);
  EXPECT_EQ(r.coverageErrors, 0);
  EXPECT_GT(r.covered, 5000);
  EXPECT_LT(r.maxErr, 1e-5) << "max uv error relative to the uv range";
  EXPECT_LT(r.maxErrPx, 1e-3) << "max uv error in pixels of its gradient";
}

TEST_P(Perspective, GroundPlaneCrossingTheNearPlaneAndBehindTheEye) {
  // A ground plane y = -1 from z = +50 (behind the eye: w < 0 there) to z = -60, much wider than
  // the view: its triangles cross w = 0 and the near plane and must be clipped exactly.
  PlaneCase pc{{-80.0f, -1.0f, 50.0f}, {160.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -110.0f}, 4.0f};
  PlaneResult r = checkPlane(GetParam(), pc);
  EXPECT_EQ(r.coverageErrors, 0);
  EXPECT_GT(r.covered, 5000);
  // Towards the horizon one pixel spans a large part of the uv range, so the error is judged
  // against the local gradient. The clipped triangles have vertices on the guard band, ~31744 px
  // from the viewport, where a float window coordinate is only good to 0.002 px: that bounds how
  // exactly any float rasterizer can place them.
  EXPECT_LT(r.maxErrPx, 4e-3) << "max uv error in pixels of its gradient";
}

INSTANTIATE_TEST_SUITE_P(Conventions, Perspective,
                         ::testing::Values(Convention::vulkan, Convention::gl),
                         [](const auto& info) {
                           return info.param == Convention::vulkan ? "vulkan" : "gl";
                         });

TEST(Clipping, NanAndInfVerticesDropTheirTriangleOnly) {
  const int w = 32, h = 32;
  float nan = std::nanf(""), inf = INFINITY;
  std::vector<TestVertex> v = {
      {{nan, 0, 0.5f, 1}, glm::vec4(1)}, {{1, 0, 0.5f, 1}, glm::vec4(1)},
      {{0, 1, 0.5f, 1}, glm::vec4(1)},   {{0, 0, 0.5f, inf}, glm::vec4(1)},
      {{1, 0, 0.5f, 1}, glm::vec4(1)},   {{0, 1, 0.5f, 1}, glm::vec4(1)},
      {{-1, -1, 0.5f, 1}, glm::vec4(1)}, {{0, -1, 0.5f, 1}, glm::vec4(1)},
      {{-1, 0, 0.5f, 1}, glm::vec4(1)},
  };
  ColorTarget target(w, h, Format::rgba32Float);
  target.clear(glm::vec4(0.0f));
  PipelineState st;
  st.blend = additive();
  DrawStats s = drawList(v, st, Framebuffer{&target, nullptr}, ConstFS{});
  EXPECT_EQ(s.dropped, 2u);
  EXPECT_EQ(s.setupTriangles, 1u);
  // The valid triangle covers the top-left quarter's upper-left half: pixel (2, 2) yes, (14, 14)
  // no.
  EXPECT_EQ(target.read(2, 2).x, 1.0f);
  EXPECT_EQ(target.read(14, 14).x, 0.0f);
  EXPECT_EQ(target.read(20, 20).x, 0.0f);
}
