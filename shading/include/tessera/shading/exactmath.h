// Transcendental functions made of IEEE-754 basic operations only (+, -, *, /, sqrt and exact bit
// manipulation), so their results are the same bits on every CPU.
//
// glibc selects FMA/AVX2 variants of expf, powf, sinf, ... at run time, whose last bits differ from
// the SSE2 variants; an image that used libm could differ between two x86-64 machines. tessera's
// pixels never call libm; they call these. Accuracy is stated on each function; it is far below the
// 8-bit and half-float steps of the targets, and what matters most is that it is reproducible.
#pragma once

namespace tessera::exact {

/// log2(x) in double, relative error below 1e-15. log2(0) = -inf, log2(x < 0) = NaN.
double log2(double x);
/// 2^x in double, relative error below 1e-15.
double exp2(double x);
/// x^y for x >= 0 in double (x^0 = 1, 0^y = 0 for y > 0).
double pow(double x, double y);
/// sin, cos and tan in double, absolute error below 1e-15 for |x| < 1e6 (radians).
double sin(double x);
double cos(double x);
double tan(double x);
/// atan(x) in double, absolute error below 1e-16 (finite x).
double atan(double x);
/// atan2(y, x) in (-pi, pi], error below 1e-15; atan2(0, 0) = 0.
double atan2(double y, double x);

}  // namespace tessera::exact
