// Level of detail against analytic values: a textured plane seen by a pinhole camera, where the
// derivatives of (s, t) with respect to the window coordinates are known in closed form.
//
// The camera sits at the origin looking down -z with a focal length of f pixels; pixel (x, y)
// (relative to the principal point) has the ray (x / f, y / f, -1). The plane passes through
// (0, 0, -d) and is tilted by theta about the x axis: its points are (a, b cos(theta),
// -d - b sin(theta)), textured with s = a / L, t = b / L. Intersecting the ray gives, with
// rx = x / f, ry = y / f and D = cos(theta) - ry sin(theta):
//     a = d cos(theta) rx / D,     b = d ry / D,
//     da/dx = d cos(theta) / (f D),   da/dy = d cos(theta) sin(theta) rx / (f D^2),
//     db/dx = 0,                      db/dy = d cos(theta) / (f D^2).
// So rho_x = (W / L) |da/dx| and rho_y = (W / L) sqrt(da/dy^2 + db/dy^2) exactly.
//
// Two ways in: textureGrad with these derivatives (the LOD read back through a float texture whose
// level l holds the value l, so trilinear filtering returns d itself), and textureQueryLod on
// quads of (s, t) lanes, whose implicit derivatives are finite differences between neighbouring
// pixels: there the reference is the analytic finite difference (in double), not the derivative.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "tessera/shading/sampler.h"

using namespace tessera;

namespace {

using Q = simd::qfloat;
using S = scalar::qfloat;

constexpr int kSize = 256;

// A float texture whose every texel of level l is (l, l, l, 1).
Texture2D levelIndexTexture() {
  std::vector<std::vector<glm::vec4>> levels;
  int n = kSize;
  for (int l = 0; l < fullMipCount(kSize, kSize); ++l) {
    levels.emplace_back(size_t(n) * size_t(n), glm::vec4(float(l), float(l), float(l), 1.0f));
    n = std::max(1, n / 2);
  }
  return Texture2D::fromLevels(Format::rgba32Float, levels, kSize, kSize);
}

struct Plane {
  double f = 400.0;    // focal length in pixels
  double d = 2.0;      // distance of the plane's reference point
  double theta = 0.0;  // tilt (radians)
  double L = 1.0;      // world size of one texture period

  double D(double y) const { return std::cos(theta) - (y / f) * std::sin(theta); }
  glm::dvec2 st(double x, double y) const {
    const double rx = x / f, ry = y / f, D0 = D(y);
    return {d * std::cos(theta) * rx / D0 / L, d * ry / D0 / L};
  }
  // d(s, t)/dx and d(s, t)/dy, analytically.
  void derivatives(double x, double y, glm::dvec2& ddx, glm::dvec2& ddy) const {
    const double rx = x / f, D0 = D(y), c = std::cos(theta), sn = std::sin(theta);
    ddx = {d * c / (f * D0) / L, 0.0};
    ddy = {d * c * sn * rx / (f * D0 * D0) / L, d * c / (f * D0 * D0) / L};
  }
};

// The spec's scale factors from derivatives of (s, t) (in double).
struct Rho {
  double x, y;
};
Rho rhoOf(glm::dvec2 ddx, glm::dvec2 ddy) {
  return {double(kSize) * std::sqrt(ddx.x * ddx.x + ddx.y * ddx.y),
          double(kSize) * std::sqrt(ddy.x * ddy.x + ddy.y * ddy.y)};
}
double isotropicLambda(Rho r) { return std::log2(std::max(r.x, r.y)); }
double anisotropicLambda(Rho r, double maxAniso) {
  const double mx = std::max(r.x, r.y), mn = std::min(r.x, r.y);
  const double eta = std::min(mx / mn, maxAniso);
  return std::log2(mx / eta);
}

// The theta values and pixels the tests sweep: from a plane facing the camera to a grazing one.
const double kThetaDeg[] = {0.0, 30.0, 60.0, 75.0, 82.0};

}  // namespace

TEST(lod, TextureGradMatchesTheAnalyticPlane) {
  // Isotropic (maxAnisotropy 1) and anisotropic (16x) LOD from the exact derivatives.
  const Texture2D tex = levelIndexTexture();
  double worst[2] = {0.0, 0.0};
  int checked = 0;
  for (int aniso = 0; aniso < 2; ++aniso) {
    Sampler s;
    s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
    s.maxAnisotropy = aniso ? 16.0f : 1.0f;
    for (double deg : kThetaDeg) {
      Plane p;
      p.theta = deg * 3.14159265358979323846 / 180.0;
      p.L = 0.5;
      for (int yi = -150; yi <= 150; yi += 30)
        for (int xi = -150; xi <= 150; xi += 30) {
          if (p.D(yi + 1) < 0.02) continue;  // at or beyond the horizon
          glm::dvec2 ddx, ddy;
          p.derivatives(xi, yi, ddx, ddy);
          const Rho r = rhoOf(ddx, ddy);
          const double expect = aniso ? anisotropicLambda(r, 16.0) : isotropicLambda(r);
          // Only where the LOD lies strictly inside the chain (the read-back is d, clamped).
          if (!(expect > 0.02 && expect < 7.98)) continue;
          const glm::dvec2 st = p.st(xi, yi);
          const glm::vec<2, Q> uv{Q(float(st.x)), Q(float(st.y))};
          const glm::vec<2, Q> gx{Q(float(ddx.x)), Q(float(ddx.y))};
          const glm::vec<2, Q> gy{Q(float(ddy.x)), Q(float(ddy.y))};
          const float got = textureGrad(tex, s, uv, gx, gy).x[0];
          worst[aniso] = std::max(worst[aniso], std::abs(double(got) - expect));
          ++checked;
          ASSERT_NEAR(got, expect, 1e-4)
              << "theta " << deg << " pixel " << xi << "," << yi << " aniso " << aniso;
        }
    }
  }
  EXPECT_GT(checked, 200);
  std::printf("textureGrad LOD vs analytic: max error %.3g levels (isotropic), %.3g (16x)\n",
              worst[0], worst[1]);
}

TEST(lod, QueryLodOfQuadsMatchesTheAnalyticFiniteDifferences) {
  // Quads of (s, t) at pixels (x, y), (x+1, y), (x, y+1), (x+1, y+1): per-pixel LOD uses each
  // lane's own row and column differences, which are compared with the same differences of the
  // analytic (s, t), in double.
  const Texture2D tex = levelIndexTexture();
  double worst[2] = {0.0, 0.0}, worstVsDerivative = 0.0;
  int checked = 0;
  for (int aniso = 0; aniso < 2; ++aniso) {
    Sampler s;
    s.lodDerivatives = LodDerivatives::perPixel;
    s.maxAnisotropy = aniso ? 16.0f : 1.0f;
    for (double deg : kThetaDeg) {
      Plane p;
      p.theta = deg * 3.14159265358979323846 / 180.0;
      p.L = 0.5;
      for (int yi = -150; yi <= 150; yi += 25)
        for (int xi = -150; xi <= 150; xi += 25) {
          if (p.D(yi + 1) < 0.02) continue;  // at or beyond the horizon
          // The texture is translated so that (s, t) = 0 at lane 0 (which changes no
          // derivative): the lanes then carry the differences with float's full relative
          // precision, instead of losing up to ulp(s) of them (5e-5 levels here) to rounding.
          const glm::dvec2 origin = p.st(xi, yi);
          glm::dvec2 st[4];
          float su[4], sv[4];
          for (int lane = 0; lane < 4; ++lane) {
            st[lane] = p.st(xi + (lane & 1), yi + (lane >> 1)) - origin;
            su[lane] = float(st[lane].x);
            sv[lane] = float(st[lane].y);
          }
          const glm::vec<2, Q> uv{Q::load(su), Q::load(sv)};
          const glm::vec<2, Q> q = textureQueryLod(tex, s, uv);
          const glm::vec<2, S> qs =
              textureQueryLod(tex, s, glm::vec<2, S>{S::load(su), S::load(sv)});
          for (int lane = 0; lane < 4; ++lane) {
            // Lane's fine derivatives: the difference along its row and along its column.
            const int row = lane & 2, col = lane & 1;
            const glm::dvec2 dx = st[row | 1] - st[row];
            const glm::dvec2 dy = st[col | 2] - st[col];
            const Rho r = rhoOf(dx, dy);
            const double expect = aniso ? anisotropicLambda(r, 16.0) : isotropicLambda(r);
            const double err = std::abs(double(q.y[lane]) - expect);
            worst[aniso] = std::max(worst[aniso], err);
            ASSERT_LT(err, 1e-4) << "theta " << deg << " pixel " << xi << "," << yi << " lane "
                                 << lane << " aniso " << aniso;
            ASSERT_EQ(q.y[lane], qs.y[lane]);
            ++checked;
          }
          // For the record: finite differences against the true derivative at lane 0.
          glm::dvec2 ddx, ddy;
          p.derivatives(xi, yi, ddx, ddy);
          const double exact =
              aniso ? anisotropicLambda(rhoOf(ddx, ddy), 16.0) : isotropicLambda(rhoOf(ddx, ddy));
          worstVsDerivative = std::max(worstVsDerivative, std::abs(double(q.y[0]) - exact));
        }
    }
  }
  EXPECT_GT(checked, 2000);
  std::printf(
      "textureQueryLod vs analytic finite differences: max error %.3g levels "
      "(isotropic), %.3g (16x); vs the derivative itself %.3g\n",
      worst[0], worst[1], worstVsDerivative);
}

TEST(lod, FacingPlaneHasTheClosedFormLod) {
  // theta = 0: rho_x = rho_y = W d / (f L) everywhere, lambda = log2(256 * 2 / (400 * 0.5 / 4)).
  Plane p;
  p.L = 0.125;
  const double expect = std::log2(double(kSize) * p.d / (p.f * p.L));  // log2(10.24)
  glm::dvec2 ddx, ddy;
  p.derivatives(37, -12, ddx, ddy);
  EXPECT_NEAR(isotropicLambda(rhoOf(ddx, ddy)), expect, 1e-12);
  const Texture2D tex = levelIndexTexture();
  Sampler s;
  const glm::vec<2, Q> uv{Q(0.3f), Q(0.6f)};
  const glm::vec<2, Q> gx{Q(float(ddx.x)), Q(0.0f)}, gy{Q(0.0f), Q(float(ddy.y))};
  EXPECT_NEAR(textureGrad(tex, s, uv, gx, gy).x[0], expect, 1e-5);
  // A facing plane is isotropic: anisotropic filtering changes nothing.
  s.maxAnisotropy = 16.0f;
  EXPECT_NEAR(textureGrad(tex, s, uv, gx, gy).x[0], expect, 1e-5);
}

TEST(lod, AnisotropicFootprintSamplesAndLambda) {
  // A footprint 1 texel wide in x and 6.5 texels long in y: eta = 6.5, N = 7 samples along y,
  // lambda = log2(6.5 / 6.5) = 0 (the spec's rho_max / eta), or log2(6.5 / 7) with N for eta.
  Sampler s;
  s.maxAnisotropy = 16.0f;
  const float w = 64.0f, h = 32.0f;
  auto f = detail::anisotropicFootprint(s, Q(1.0f / w), Q(0.0f), Q(0.0f), Q(6.5f / h), w, h);
  EXPECT_EQ(f.samples[0], 7);
  EXPECT_FALSE(f.alongX[0]);
  EXPECT_FLOAT_EQ(f.eta[0], 6.5f);
  EXPECT_NEAR(f.lambdaBase[0], 0.0f, 1e-6f);
  s.anisotropyLod = AnisotropyLod::sampleCount;
  f = detail::anisotropicFootprint(s, Q(1.0f / w), Q(0.0f), Q(0.0f), Q(6.5f / h), w, h);
  EXPECT_NEAR(f.lambdaBase[0], std::log2(6.5 / 7.0), 1e-6);
  // 40 : 1 along x (a diagonal in texture space, 40 texels long) with maxAnisotropy 8: eta is
  // clamped to 8, N = 8 along x, lambda = log2(40 / 8).
  s.anisotropyLod = AnisotropyLod::ratio;
  s.maxAnisotropy = 8.0f;
  const float c = 40.0f / std::sqrt(2.0f);
  f = detail::anisotropicFootprint(s, Q(c / w), Q(c / h), Q(-0.5f / w),
                                   Q(0.5f * std::sqrt(3.0f) / h), w, h);
  EXPECT_EQ(f.samples[0], 8);
  EXPECT_TRUE(f.alongX[0]);
  EXPECT_NEAR(f.lambdaBase[0], std::log2(5.0), 1e-5);
  // A line footprint (rho_min = 0) takes maxAnisotropy, a point footprint is isotropic.
  f = detail::anisotropicFootprint(s, Q(0.0f), Q(0.0f), Q(0.0f), Q(3.0f / h), w, h);
  EXPECT_EQ(f.samples[0], 8);
  EXPECT_NEAR(f.lambdaBase[0], std::log2(3.0 / 8.0), 1e-6);
  f = detail::anisotropicFootprint(s, Q(0.0f), Q(0.0f), Q(0.0f), Q(0.0f), w, h);
  EXPECT_EQ(f.samples[0], 1);
  EXPECT_EQ(f.lambdaBase[0], -std::numeric_limits<float>::infinity());
  // maxAnisotropy 1 is off: eta = 1, the isotropic lambda.
  s.maxAnisotropy = 1.0f;
  f = detail::anisotropicFootprint(s, Q(1.0f / w), Q(0.0f), Q(0.0f), Q(6.5f / h), w, h);
  EXPECT_EQ(f.samples[0], 1);
  EXPECT_NEAR(f.lambdaBase[0], std::log2(6.5), 1e-6);
}

TEST(lod, GrazingPlaneSampleCountAndLambda) {
  // At 82 degrees the footprint is elongated along screen y: check N = ceil(eta) and the lambda
  // of the anisotropic lookup against the analytic derivatives, for maxAnisotropy 4, 8 and 16.
  Plane p;
  p.theta = 82.0 * 3.14159265358979323846 / 180.0;
  p.L = 0.5;
  const Texture2D tex = levelIndexTexture();
  for (float maxAniso : {4.0f, 8.0f, 16.0f}) {
    Sampler s;
    s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
    s.maxAnisotropy = maxAniso;
    for (int yi : {-100, 0, 40}) {
      glm::dvec2 ddx, ddy;
      p.derivatives(20, yi, ddx, ddy);
      const Rho r = rhoOf(ddx, ddy);
      ASSERT_GT(r.y, r.x);
      const double eta = std::min(r.y / r.x, double(maxAniso));
      const auto f =
          detail::anisotropicFootprint(s, Q(float(ddx.x)), Q(float(ddx.y)), Q(float(ddy.x)),
                                       Q(float(ddy.y)), float(kSize), float(kSize));
      EXPECT_EQ(f.samples[0], int(std::ceil(eta))) << maxAniso << " " << yi;
      EXPECT_FALSE(f.alongX[0]);
      const double expect = anisotropicLambda(r, maxAniso);
      EXPECT_NEAR(f.lambdaBase[0], expect, 1e-5);
      const glm::dvec2 st = p.st(20, yi);
      const float got = textureGrad(tex, s, glm::vec<2, Q>{Q(float(st.x)), Q(float(st.y))},
                                    glm::vec<2, Q>{Q(float(ddx.x)), Q(float(ddx.y))},
                                    glm::vec<2, Q>{Q(float(ddy.x)), Q(float(ddy.y))})
                            .x[0];
      if (expect > 0.0 && expect < 8.0) {
        EXPECT_NEAR(got, expect, 1e-4) << maxAniso << " " << yi;
      }
    }
  }
}
