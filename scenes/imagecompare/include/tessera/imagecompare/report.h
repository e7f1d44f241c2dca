// A comparison's result as text for people (summary) and as JSON for tools (jsonReport); both
// give the same facts. Pixel coordinates count from the top-left pixel, (0, 0). Differences of
// 8-bit comparisons are shown in 1/255 steps and their pixels as code values.
#pragma once

#include <string>

#include "tessera/imagecompare/compare.h"

namespace tessera {

/// Several lines, each ending in '\n': the size, the mode and its tolerance, the identical and
/// passing pixel counts and fractions, the largest difference per channel, the PSNR, the worst
/// pixels with both values, and a last line that starts with "PASS" or "FAIL" and says why.
std::string summary(const CompareResult& result);

/// One JSON object (no trailing newline): passed, error, width, height, channels, eight_bit,
/// mode, tol, ulps, min_match, min_psnr, pixels, identical, within_threshold, match_fraction,
/// max_difference (per channel), max_difference_all, max_ulps, psnr, and worst: [{x, y, actual,
/// expected, difference, ulps, passes}]. Differences are in value units (code / 255 for 8-bit),
/// tol in the comparison's unit as given; an infinite PSNR or difference is the string "inf" (or
/// "-inf"), which JSON numbers cannot hold, and a NaN pixel value is null.
std::string jsonReport(const CompareResult& result);

}  // namespace tessera
