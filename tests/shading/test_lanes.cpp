// Lane types, GLSL maths and derivatives: the SIMD and scalar lanes agree bit for bit, and the
// functions agree with their definitions.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

#include "tessera/raster/fragment.h"
#include "tessera/shading/derivatives.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/glsl.h"

using namespace tessera;

namespace {

template <class T>
T fromArray(const float* a) {
  return T(a[0], a[1], a[2], a[3]);
}
template <class T>
std::array<uint32_t, 4> bits(T v) {
  return {std::bit_cast<uint32_t>(v[0]), std::bit_cast<uint32_t>(v[1]),
          std::bit_cast<uint32_t>(v[2]), std::bit_cast<uint32_t>(v[3])};
}

// A shader-like expression exercising most lane functions.
template <class T>
T expression(T x, T y) {
  T r = clamp(x * y + T(0.25f), T(-2.0f), T(3.0f));
  r = r + fract(x) * floor(y) - ceil(x * T(0.3f)) + trunc(y * T(1.7f));
  r = r + select(x < y, sqrt(abs(x)), min(x, y) / max(abs(y), T(1e-3f)));
  r = r + mix(x, y, T(0.3f)) + step(T(0.5f), x) + smoothstep(T(-1.0f), T(1.0f), y);
  r = r + log2(abs(x) + T(1e-6f)) + exp2(clamp(y, T(-20.0f), T(20.0f))) + mod(x, T(0.7f));
  r = r + pow(abs(y) + T(0.5f), T(2.2f)) + sign(x) * inversesqrt(abs(y) + T(0.1f));
  return r + dFdx(x * y) - dFdyCoarse(y) + fwidth(x);
}

}  // namespace

TEST(Lanes, SimdAndScalarAgreeToTheBit) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-50.0f, 50.0f);
  for (int i = 0; i < 20000; ++i) {
    float a[4], b[4];
    for (int k = 0; k < 4; ++k) {
      a[k] = d(rng);
      b[k] = (i % 7 == 0) ? a[k] : d(rng) * ((i % 11 == 0) ? 1e-30f : 1.0f);
    }
    if (i % 13 == 0) a[i % 4] = -0.0f;
    if (i % 17 == 0) a[i % 4] = std::floor(a[i % 4]);
    auto s = expression(fromArray<simd::qfloat>(a), fromArray<simd::qfloat>(b));
    auto r = expression(fromArray<scalar::qfloat>(a), fromArray<scalar::qfloat>(b));
    ASSERT_EQ(bits(s), bits(r)) << "case " << i;
  }
}

TEST(Lanes, FloorTruncAndConversionsAreExact) {
  for (float f : {-2.5f, -1.0f, -0.5f, -0.0f, 0.0f, 0.5f, 1.0f, 2.5f, 8388607.5f, -8388607.5f,
                  8388608.0f, 1e20f, -1e20f, 0.99999994f, -0.99999994f}) {
    simd::qfloat q(f);
    EXPECT_EQ(std::bit_cast<uint32_t>(floor(q)[0]), std::bit_cast<uint32_t>(std::floor(f))) << f;
    EXPECT_EQ(std::bit_cast<uint32_t>(trunc(q)[0]), std::bit_cast<uint32_t>(std::trunc(f))) << f;
    EXPECT_EQ(std::bit_cast<uint32_t>(ceil(q)[0]), std::bit_cast<uint32_t>(std::ceil(f))) << f;
  }
  EXPECT_EQ(toInt(simd::qfloat(std::nanf("")))[0], INT32_MIN);
  EXPECT_EQ(toInt(scalar::qfloat(std::nanf("")))[0], INT32_MIN);
  EXPECT_EQ((simd::qint(7, -3, 100000, -100000) * simd::qint(-5, 9, 30000, 30000))[2],
            int32_t(uint32_t(100000) * 30000u));
}

TEST(ExactMath, TranscendentalsAgreeWithLibmClosely) {
  // Accuracy against libm (the check is on our functions; libm's last bits vary by CPU).
  double maxLog = 0, maxExp = 0;
  for (float x = 1e-30f; x < 1e30f; x *= 1.37f) {
    maxLog = std::max(maxLog, std::fabs(double(log2(x)) - std::log2(double(x))) /
                                  std::max(1.0, std::fabs(std::log2(double(x)))));
  }
  for (float x = -120.0f; x < 120.0f; x += 0.173f) {
    double e = std::exp2(double(x));
    maxExp = std::max(maxExp, std::fabs(double(exp2(x)) - e) / e);
  }
  EXPECT_LT(maxLog, 2.5e-7);
  EXPECT_LT(maxExp, 2.5e-7);
  EXPECT_EQ(log2(8.0f), 3.0f);
  EXPECT_EQ(log2(0.125f), -3.0f);
  EXPECT_EQ(exp2(10.0f), 1024.0f);
  EXPECT_TRUE(std::isinf(log2(0.0f)) && log2(0.0f) < 0);
  EXPECT_TRUE(std::isnan(log2(-1.0f)));
  EXPECT_NEAR(exact::pow(2.0, 0.5), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(exact::log2(10.0), std::log2(10.0), 1e-15);
  EXPECT_NEAR(exact::exp2(-3.3), std::exp2(-3.3), 1e-16);
  for (double x = -20.0; x < 20.0; x += 0.0137) {
    ASSERT_NEAR(exact::sin(x), std::sin(x), 2e-15) << x;
    ASSERT_NEAR(exact::cos(x), std::cos(x), 2e-15) << x;
  }
  EXPECT_NEAR(exact::tan(0.5), std::tan(0.5), 1e-15);
}

TEST(Derivatives, OfKnownFunctionsOnAQuad) {
  using T = simd::qfloat;
  // x at the lanes of the quad at (10, 20): 10.5, 11.5 / 10.5, 11.5; y: 20.5, 20.5 / 21.5, 21.5.
  T x(10.5f, 11.5f, 10.5f, 11.5f), y(20.5f, 20.5f, 21.5f, 21.5f);
  T f = x * x + T(3.0f) * y;
  // Fine dFdx of x^2 is the forward difference (x + 1)^2 - x^2 = 2x + 1 on each row.
  T dx = dFdxFine(f), dy = dFdyFine(f);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(dx[i], 2.0f * 10.5f + 1.0f);
    EXPECT_EQ(dy[i], 3.0f);
  }
  T g = x * y;  // dFdy varies with x per column in the fine version, not in the coarse one
  T gy = dFdyFine(g), gc = dFdyCoarse(g);
  EXPECT_EQ(gy[0], 10.5f);
  EXPECT_EQ(gy[1], 11.5f);
  EXPECT_EQ(gc[1], 10.5f);
  EXPECT_EQ(dFdxCoarse(g)[2], 20.5f);  // the top row's difference, for every lane
  EXPECT_EQ(fwidth(f)[0], 22.0f + 3.0f);
}

namespace {
template <class T>
struct Vary {
  glm::vec<2, T> uv;
};
// A functor whose output depends on a derivative of a derived expression.
struct DerivFS {
  template <class T>
  void operator()(const Vary<T>& in, Fragment<T>& f) const {
    T q = in.uv.x * in.uv.x;
    f.color = glm::vec<4, T>(dFdx(q), dFdy(in.uv.y), in.uv.x, T(1.0f));
  }
};
}  // namespace

TEST(Derivatives, FunctorCalledOnOnePixelWithGivenDerivatives) {
  Vary<float> in{{2.0f, 5.0f}}, ddx{{0.5f, 0.0f}}, ddy{{0.0f, 0.25f}};
  Fragment<scalar::qfloat> f = shadePixel<Vary>(DerivFS{}, in, ddx, ddy);
  // dFdx(u^2) across the quad = (2.5^2 - 2^2) = 2.25; dFdy(v) = 0.25.
  EXPECT_EQ(f.color.x[0], 2.25f);
  EXPECT_EQ(f.color.y[0], 0.25f);
  EXPECT_EQ(f.color.z[0], 2.0f);
  EXPECT_FALSE(f.gl_HelperInvocation[0]);
  EXPECT_TRUE(f.gl_HelperInvocation[1]);
}
