// The per-pixel tests of compare.h's modes, shared by compareImages and heatMap so that the two
// can never disagree about which pixels pass.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/image.h"

namespace tessera::detail {

/// |a - b| for values in comparison units: 0 for two NaNs or equal infinities (whose difference
/// would be NaN), infinite for a NaN against anything else.
inline double distance(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0.0 : HUGE_VAL;
  return a == b ? 0.0 : std::abs(a - b);
}

/// Throws std::invalid_argument for a threshold out of compare.h's ranges.
void checkThreshold(const Threshold& t);
/// Throws std::invalid_argument for an image whose pixels do not match its size (`which` names
/// it in the message).
void checkImage(const Image& image, const char* which);
/// Why two images cannot be compared (size, channels), or "" when they can.
std::string mismatch(const Image& actual, const Image& expected);

/// Two images of the same size and channel count, and a valid threshold.
class PixelTest {
 public:
  PixelTest(const Image& actual, const Image& expected, const Threshold& t);

  /// Units per value: 255 when either image is 8-bit, else 1 (compare.h, "Units").
  double scale() const { return scale_; }
  bool eightBit() const { return scale_ == 255.0; }

  /// Every channel the same bits (two 8-bit images: the same codes).
  bool identical(size_t pixel) const;
  /// |actual - expected| of one channel in value units; 0 for two NaNs or equal infinities,
  /// infinite for one NaN or infinity against anything else.
  double difference(size_t value) const { return unitDifference(value) / scale_; }
  /// The distance of one channel in units in the last place (code steps for two 8-bit images).
  uint64_t ulps(size_t value) const;
  /// Whether pixel (x, y) passes the threshold's mode.
  bool passes(int x, int y) const;

 private:
  /// Value `index` of `image` in comparison units (codes for 8-bit images when scale is 255).
  double unit(const Image& image, size_t index) const {
    const double v = image.pixels[index];
    if (!image.eightBit || scale_ == 1.0) return v * scale_;
    return std::nearbyint(v * 255.0);
  }
  double unitDifference(size_t value) const { return distance(unit(a_, value), unit(b_, value)); }
  bool within(size_t value) const { return unitDifference(value) <= tol_; }
  /// The fuzzy test one way round: pixel (x, y) of `p` against `q`'s neighbourhood and blends.
  bool fuzzyMatch(const Image& p, const Image& q, int x, int y) const;

  const Image& a_;
  const Image& b_;
  Threshold t_;
  double scale_ = 1.0;
  double tol_ = 0.0;  // in units
  bool bothEightBit_ = false;
};

}  // namespace tessera::detail
