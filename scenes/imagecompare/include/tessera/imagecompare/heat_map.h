// The difference of two images as a picture a person can read at a glance.
//
// Black where the pixels are identical (every channel the same bits). Elsewhere a colour ramp by
// the pixel's largest channel difference d, on a log2 scale from one unit (1/255 when either
// image is 8-bit, 2^-24 otherwise: the smallest difference that can occur) to 1:
//   dark blue (one unit or less), cyan, green, yellow, red, white (1 or more, NaN, infinity),
// so that a single 1/255 step is plainly visible on black and a difference of 1/2 is nearly red.
// Pixels that pass the threshold although they differ (fuzzy edges, tolerated noise) are drawn at
// half brightness, so the pixels that fail stand out.
#pragma once

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/image.h"

namespace tessera {

/// The heat map of actual against expected: an 8-bit RGB image of their size (save it as .png).
/// Throws std::invalid_argument when the sizes or channel counts differ (compareImages says how)
/// or the threshold is out of range.
Image heatMap(const Image& actual, const Image& expected, const Threshold& threshold);

/// The colour the ramp gives a difference `d` in value units (`eightBit`: the unit is 1/255),
/// RGB in 0..1, before the halving for passing pixels; black for d == 0.
void heatMapColour(double d, bool eightBit, float rgb[3]);

}  // namespace tessera
