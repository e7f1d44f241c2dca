// Comparing two images: what agreeing means (Threshold), and what the comparison found
// (CompareResult). docs/image-compare.md says when to use which mode.
//
// Units. When either image is eightBit, differences and tolerances are counted in 1/255 steps
// (8-bit pixels are compared by their code values, exactly; a float image against an 8-bit one
// is scaled by 255 and not rounded); otherwise they are absolute float differences.
//
// Modes (each decides, per pixel, whether it passes; a pixel passes when all its channels do):
//   exact      every channel has the same bits (+0 and -0 differ, equal NaN bits agree); two
//              8-bit images, the same code values.
//   threshold  |actual - expected| <= tol in every channel.
//   ulp        every channel is at most `ulps` representable floats away from the other
//              (+0 and -0 are 0 apart; two NaNs agree, a NaN and a number never do). Two 8-bit
//              images count code steps instead: the 8-bit unit in the last place is 1/255.
//   fuzzy      after dEQP's bilinear compare (tcu::bilinearCompare, the Khronos conformance
//              tests'): a pixel of one image matches the other image when it lies within tol
//              (as in threshold) of a pixel of the other in its 3x3 neighbourhood, or of a
//              bilinear blend of the other anywhere in the 2x2-pixel square around it (the four
//              cells that have the pixel as a corner). A pixel passes when this holds both ways
//              round: actual's pixel against expected, and expected's against actual. An edge
//              that moved by up to a pixel, sharp or anti-aliased, passes; a wrong colour does
//              not, nor does a one-pixel hole or speck (dEQP accepts a pixel when either way
//              holds, which lets a missing pixel in a flat area pass). Where dEQP tries 28
//              fixed points of the square, the blends here are searched exactly along one axis
//              of each cell for every 1/16 of the other, both ways.
// Pixels outside the image are not neighbours (the neighbourhood is clamped at the borders).
//
// A comparison passes when at least minMatch of the pixels pass (minMatch 1: all of them) and,
// when minPsnr > 0, the PSNR is at least minPsnr. Images of different sizes or channel counts
// fail with a message saying how they differ; they never throw.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tessera/imagecompare/image.h"

namespace tessera {

enum class CompareMode { exact, threshold, ulp, fuzzy };

/// "exact", "threshold", "ulp", "fuzzy".
const char* compareModeName(CompareMode mode);

/// What two images must satisfy to agree. Aggregate: Threshold{.mode = CompareMode::fuzzy,
/// .tol = 2}, or the helpers: Threshold::fuzzy(2).withMinMatch(0.999).
struct Threshold {
  CompareMode mode = CompareMode::exact;
  /// threshold and fuzzy: the largest difference per channel that passes (1/255 steps when
  /// either image is 8-bit, absolute otherwise). At least 0.
  double tol = 0.0;
  /// ulp: the largest distance per channel in units in the last place.
  uint64_t ulps = 0;
  /// The fraction of pixels (0..1) that must pass.
  double minMatch = 1.0;
  /// When > 0, the PSNR (dB) the comparison must also reach.
  double minPsnr = 0.0;

  static Threshold exact() { return {}; }
  static Threshold tolerance(double tol) { return {CompareMode::threshold, tol}; }
  static Threshold ulp(uint64_t ulps) { return {CompareMode::ulp, 0.0, ulps}; }
  static Threshold fuzzy(double tol) { return {CompareMode::fuzzy, tol}; }
  Threshold withMinMatch(double fraction) const {
    Threshold t = *this;
    t.minMatch = fraction;
    return t;
  }
  Threshold withMinPsnr(double db) const {
    Threshold t = *this;
    t.minPsnr = db;
    return t;
  }
};

/// One pixel that differs. (x, y) counts from the top-left pixel, (0, 0).
struct PixelDifference {
  int x = 0;
  int y = 0;
  std::vector<float> actual;    // every channel, as stored
  std::vector<float> expected;  // every channel, as stored
  /// The largest |actual - expected| over the channels, in value units (code / 255 for 8-bit);
  /// infinite where one is NaN or infinite and the other is not.
  double difference = 0.0;
  /// The largest distance over the channels in units in the last place (code steps for 8-bit).
  uint64_t ulps = 0;
  /// Whether the pixel passes the comparison's mode (in fuzzy mode a pixel can differ a lot
  /// from the pixel at the same place and still pass).
  bool passes = false;
};

struct CompareResult {
  /// The images agree as the threshold asks.
  bool passed = false;
  /// Why the images could not be compared (sizes or channel counts differ); empty otherwise.
  std::string error;
  Threshold threshold;
  int width = 0;
  int height = 0;
  int channels = 0;
  /// Differences are in 1/255 steps (either image is eightBit).
  bool eightBit = false;

  uint64_t pixels = 0;  // pixels compared: width * height
  /// Pixels whose every channel has the same bits (the same code values for two 8-bit images).
  uint64_t identical = 0;
  uint64_t withinThreshold = 0;  // pixels that pass the mode (identical ones included)
  /// Per channel, the largest |actual - expected| (value units); NaN-free: see difference.
  std::vector<double> maxDifference;
  double maxDifferenceAll = 0.0;  // the largest of maxDifference
  uint64_t maxUlps = 0;           // the largest distance in ulps (code steps for 8-bit)
  /// 10 log10(1 / MSE), the mean of squared differences over every channel of every pixel in
  /// value units (a peak of 1: 255 in code values); +infinity for identical images, -infinity
  /// when a difference is infinite.
  double psnr = 0.0;
  /// The pixels that differ, worst first: pixels that fail before pixels that pass, then by
  /// difference, then in raster order; at most the number asked for.
  std::vector<PixelDifference> worst;

  uint64_t failing() const { return pixels - withinThreshold; }
  /// withinThreshold / pixels (1 for no pixels).
  double matchFraction() const;
};

/// Compares `actual` with `expected` as `threshold` says, reporting the `worstCount` worst
/// pixels. Throws std::invalid_argument for a threshold out of range (tol < 0 or NaN, minMatch
/// outside 0..1, minPsnr NaN) or an image whose pixels do not match its size.
CompareResult compareImages(const Image& actual, const Image& expected, const Threshold& threshold,
                            size_t worstCount = 10);

/// Compares two image files (loadImage: throws std::runtime_error for a file that cannot be
/// read).
CompareResult compareImageFiles(const std::string& actual, const std::string& expected,
                                const Threshold& threshold, size_t worstCount = 10);

}  // namespace tessera
