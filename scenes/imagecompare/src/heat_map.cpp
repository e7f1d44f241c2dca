// heatMap: the ramp of heat_map.h over PixelTest's differences.
#include "tessera/imagecompare/heat_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pixel_test.h"

namespace tessera {
namespace {

// Stops of the ramp over t = log2(d / unit) / log2(1 / unit): hues far apart, so that a glance
// tells one step from ten, and a first stop bright enough to see on black.
struct Stop {
  float t, rgb[3];
};
constexpr Stop kRamp[] = {
    {0.0f, {0.15f, 0.15f, 0.75f}},  // dark blue: one unit
    {0.25f, {0.0f, 0.75f, 0.9f}},   // cyan
    {0.5f, {0.1f, 0.85f, 0.1f}},    // green
    {0.7f, {1.0f, 0.9f, 0.0f}},     // yellow
    {0.9f, {1.0f, 0.1f, 0.0f}},     // red
    {1.0f, {1.0f, 1.0f, 1.0f}},     // white: 1 or more
};

}  // namespace

void heatMapColour(double d, bool eightBit, float rgb[3]) {
  if (d == 0.0) {
    rgb[0] = rgb[1] = rgb[2] = 0.0f;
    return;
  }
  const double octaves = eightBit ? std::log2(255.0) : 24.0;
  const double unit = eightBit ? 1.0 / 255.0 : std::ldexp(1.0, -24);
  // An infinite difference (a NaN or infinity against a number) is white, as is NaN.
  const double t = std::isfinite(d) ? std::clamp(std::log2(d / unit) / octaves, 0.0, 1.0) : 1.0;
  size_t i = 1;
  while (i + 1 < std::size(kRamp) && t > kRamp[i].t) ++i;
  const Stop &lo = kRamp[i - 1], &hi = kRamp[i];
  const float f = float((t - lo.t) / (hi.t - lo.t));
  for (int c = 0; c < 3; ++c) rgb[c] = lo.rgb[c] + f * (hi.rgb[c] - lo.rgb[c]);
}

Image heatMap(const Image& actual, const Image& expected, const Threshold& threshold) {
  detail::checkThreshold(threshold);
  detail::checkImage(actual, "actual");
  detail::checkImage(expected, "expected");
  const std::string why = detail::mismatch(actual, expected);
  if (!why.empty()) throw std::invalid_argument("heat map: " + why);
  const detail::PixelTest test(actual, expected, threshold);
  Image map;
  map.width = actual.width;
  map.height = actual.height;
  map.channels = 3;
  map.eightBit = true;
  map.pixels.assign(size_t(map.width) * size_t(map.height) * 3, 0.0f);
  const size_t channels = size_t(actual.channels);
  for (int y = 0; y < map.height; ++y)
    for (int x = 0; x < map.width; ++x) {
      const size_t pixel = size_t(y) * size_t(map.width) + size_t(x);
      if (test.identical(pixel)) continue;
      double d = 0.0;
      for (size_t c = 0; c < channels; ++c) d = std::max(d, test.difference(pixel * channels + c));
      float rgb[3];
      heatMapColour(d, test.eightBit(), rgb);
      // Differing but identical-looking (+0 against -0, two NaNs of other bits): the first stop.
      if (d == 0.0)
        heatMapColour(test.eightBit() ? 1.0 / 255.0 : std::ldexp(1.0, -24), test.eightBit(), rgb);
      const float brightness = test.passes(x, y) ? 0.5f : 1.0f;
      for (int c = 0; c < 3; ++c)
        map.pixels[pixel * 3 + size_t(c)] = std::nearbyint(rgb[c] * brightness * 255.0f) / 255.0f;
    }
  return map;
}

}  // namespace tessera
