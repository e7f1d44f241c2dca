// Colour encodings: sRGB transfer function, UNORM and half-float conversions.
//
// Everything here is computed without libm: the sRGB curve uses tessera's own pow (exactmath.h), so
// tables and results are the same bits on every x86-64 whatever variant of libm glibc picks.
#pragma once

#include <cstdint>

namespace tessera {

/// sRGB EOTF of an 8-bit code: the linear value, exactly rounded to float. (Table lookup.)
float srgb8ToLinear(uint8_t code);
/// The 8-bit sRGB code nearest to the encoding of `linear` (clamped to 0..1; NaN gives 0).
/// Round to nearest: the result is the number of codes k in 0..254 whose upper threshold (the
/// linear value whose encoding is (k + 0.5) / 255, rounded to float) is <= `linear`.
uint8_t linearToSrgb8(float linear);
/// The continuous sRGB curves (IEC 61966-2-1), in float.
float srgbToLinear(float encoded);
float linearToSrgb(float linear);

/// UNORM8 <-> float as Vulkan converts them: c / 255, and round(clamp(f, 0, 1) * 255) with ties
/// away from zero (NaN gives 0).
float unorm8ToFloat(uint8_t code);
inline uint8_t floatToUnorm8(float f) {
  // The comparison form sends NaN to 0.
  if (!(f > 0.0f)) return 0;
  if (f >= 1.0f) return 255;
  return uint8_t(int(f * 255.0f + 0.5f));
}

/// IEEE-754 binary16 conversions; float -> half rounds to nearest even, overflows to infinity and
/// keeps NaN a NaN.
uint16_t floatToHalf(float f);
float halfToFloat(uint16_t h);

}  // namespace tessera
