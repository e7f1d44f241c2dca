#include "tessera/shading/exactmath.h"

#include <bit>
#include <cstdint>
#include <limits>

namespace tessera::exact {
namespace {

constexpr double kLn2 = 0.69314718055994530942;
constexpr double kInvLn2 = 1.44269504088896340736;

// Splits a positive finite x into m * 2^e with m in [sqrt(1/2), sqrt(2)), by bit manipulation.
void split(double x, double& m, int& e) {
  uint64_t bits = std::bit_cast<uint64_t>(x);
  int exponent = int((bits >> 52) & 0x7ff);
  int bias = 0;
  if (exponent == 0) {         // subnormal: scale into the normal range first (exact)
    x *= 18014398509481984.0;  // 2^54
    bits = std::bit_cast<uint64_t>(x);
    exponent = int((bits >> 52) & 0x7ff);
    bias = 54;
  }
  e = exponent - 1023 - bias;
  m = std::bit_cast<double>((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);  // [1, 2)
  if (m > 1.41421356237309504880) {
    m *= 0.5;
    e += 1;
  }
}

}  // namespace

double log2(double x) {
  if (x != x || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (x == std::numeric_limits<double>::infinity()) return x;
  double m;
  int e;
  split(x, m, e);
  // ln(m) = 2 atanh(t), t = (m - 1) / (m + 1), |t| <= 0.1716: the odd series converges fast.
  double t = (m - 1.0) / (m + 1.0);
  double t2 = t * t;
  double sum = 0.0;
  for (int k = 23; k >= 1; k -= 2) sum = sum * t2 + 1.0 / double(k);
  return double(e) + 2.0 * t * sum * kInvLn2;
}

double exp2(double x) {
  if (x != x) return x;
  if (x >= 1024.0) return std::numeric_limits<double>::infinity();
  if (x <= -1075.0) return 0.0;
  // x = n + f with f in [-0.5, 0.5]; 2^f = e^(f ln 2) by its Taylor series.
  double n = double(int64_t(x < 0.0 ? x - 0.5 : x + 0.5));
  double r = (x - n) * kLn2;
  double sum = 1.0;
  for (int k = 20; k >= 1; --k) sum = 1.0 + sum * r / double(k);
  // Scale by 2^n in two exact steps so that subnormal results stay right.
  int ni = int(n);
  int half = ni / 2;
  double s1 = std::bit_cast<double>(uint64_t(int64_t(half) + 1023) << 52);
  double s2 = std::bit_cast<double>(uint64_t(int64_t(ni - half) + 1023) << 52);
  return sum * s1 * s2;
}

double pow(double x, double y) {
  if (y == 0.0) return 1.0;
  if (x == 0.0) return y > 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  if (x == 1.0) return 1.0;
  return exp2(y * log2(x));
}

namespace {

// sin and cos on [-pi/4, pi/4] by their Taylor series (error below 1e-17 there).
double sinKernel(double x) {
  double x2 = x * x, term = x, sum = x;
  for (int k = 1; k <= 11; ++k) {
    term = -term * x2 / double((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}
double cosKernel(double x) {
  double x2 = x * x, term = 1.0, sum = 1.0;
  for (int k = 1; k <= 11; ++k) {
    term = -term * x2 / double((2 * k - 1) * (2 * k));
    sum += term;
  }
  return sum;
}

// x = n * pi/2 + r with |r| <= pi/4; pi/2 split in two parts (Cody-Waite) for exact reduction.
int reduce(double x, double& r) {
  constexpr double kPio2Hi = 1.5707963267341256e+00;  // 33 bits of pi/2
  constexpr double kPio2Lo = 6.0771005065061922e-11;  // pi/2 - kPio2Hi
  double n = x * 0.63661977236758134308;              // 2 / pi
  n = double(int64_t(n < 0.0 ? n - 0.5 : n + 0.5));
  r = (x - n * kPio2Hi) - n * kPio2Lo;
  return int(int64_t(n) & 3);
}

}  // namespace

double sin(double x) {
  if (!(x - x == 0.0)) return std::numeric_limits<double>::quiet_NaN();  // inf or NaN
  double r;
  switch (reduce(x, r)) {
    case 0:
      return sinKernel(r);
    case 1:
      return cosKernel(r);
    case 2:
      return -sinKernel(r);
    default:
      return -cosKernel(r);
  }
}

double cos(double x) {
  if (!(x - x == 0.0)) return std::numeric_limits<double>::quiet_NaN();
  double r;
  switch (reduce(x, r)) {
    case 0:
      return cosKernel(r);
    case 1:
      return -sinKernel(r);
    case 2:
      return -cosKernel(r);
    default:
      return sinKernel(r);
  }
}

double tan(double x) { return sin(x) / cos(x); }

namespace {

constexpr double kPi = 3.14159265358979323846;

/// atan(t) for t >= 0 (t finite): for t > 1, pi/2 - atan(1/t); the argument halved twice with
/// atan(t) = 2 atan(t / (1 + sqrt(1 + t^2))), so |t| <= tan(pi/16) < 0.2, then 24 terms of the
/// Taylor series (below 1e-17).
double atanNonNegative(double t) {
  const bool inverted = t > 1.0;
  if (inverted) t = 1.0 / t;
  for (int k = 0; k < 2; ++k) t = t / (1.0 + __builtin_sqrt(1.0 + t * t));
  const double t2 = t * t;
  double sum = 0.0, term = t;
  for (int n = 0; n < 24; ++n) {
    sum += (n % 2 ? -term : term) / double(2 * n + 1);
    term *= t2;
  }
  const double a = 4.0 * sum;
  return inverted ? 0.5 * kPi - a : a;
}

}  // namespace

double atan(double x) { return x < 0.0 ? -atanNonNegative(-x) : atanNonNegative(x); }

double atan2(double y, double x) {
  const double ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  if (ax == 0.0 && ay == 0.0) return 0.0;
  double a = ay <= ax ? atanNonNegative(ay / ax) : 0.5 * kPi - atanNonNegative(ax / ay);
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

}  // namespace tessera::exact
