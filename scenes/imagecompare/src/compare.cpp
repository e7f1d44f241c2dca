// compareImages: every pixel through PixelTest, the counts, maxima, PSNR and the worst pixels.
#include "tessera/imagecompare/compare.h"

#include <algorithm>
#include <cmath>

#include "pixel_test.h"

namespace tessera {

const char* compareModeName(CompareMode mode) {
  switch (mode) {
    case CompareMode::exact:
      return "exact";
    case CompareMode::threshold:
      return "threshold";
    case CompareMode::ulp:
      return "ulp";
    case CompareMode::fuzzy:
      return "fuzzy";
  }
  return "?";
}

double CompareResult::matchFraction() const {
  return pixels == 0 ? 1.0 : double(withinThreshold) / double(pixels);
}

namespace {

/// A pixel that differs, ranked: failing before passing, then by difference, then raster order.
struct Candidate {
  bool passes;
  double difference;
  size_t pixel;
  bool operator<(const Candidate& o) const {
    if (passes != o.passes) return !passes;
    if (difference != o.difference) return difference > o.difference;
    return pixel < o.pixel;
  }
};

}  // namespace

CompareResult compareImages(const Image& actual, const Image& expected, const Threshold& threshold,
                            size_t worstCount) {
  detail::checkThreshold(threshold);
  detail::checkImage(actual, "actual");
  detail::checkImage(expected, "expected");
  CompareResult r;
  r.threshold = threshold;
  r.eightBit = actual.eightBit || expected.eightBit;
  r.error = detail::mismatch(actual, expected);
  if (!r.error.empty()) return r;

  r.width = actual.width;
  r.height = actual.height;
  r.channels = actual.channels;
  r.pixels = uint64_t(r.width) * uint64_t(r.height);
  // No more worst pixels than pixels: also keeps 4 * worstCount + 64 below from overflowing.
  worstCount = size_t(std::min<uint64_t>(worstCount, r.pixels));
  r.maxDifference.assign(size_t(r.channels), 0.0);
  const detail::PixelTest test(actual, expected, threshold);
  const size_t channels = size_t(r.channels);
  double squares = 0.0;
  std::vector<Candidate> worst;
  for (int y = 0; y < r.height; ++y)
    for (int x = 0; x < r.width; ++x) {
      const size_t pixel = size_t(y) * size_t(r.width) + size_t(x);
      const bool identical = test.identical(pixel);
      const bool passes = test.passes(x, y);
      r.identical += identical;
      r.withinThreshold += passes;
      if (identical) continue;
      double difference = 0.0;
      for (size_t c = 0; c < channels; ++c) {
        const double d = test.difference(pixel * channels + c);
        squares += d * d;
        r.maxDifference[c] = std::max(r.maxDifference[c], d);
        difference = std::max(difference, d);
        r.maxUlps = std::max(r.maxUlps, test.ulps(pixel * channels + c));
      }
      if (worstCount == 0) continue;
      worst.push_back({passes, difference, pixel});
      if (worst.size() >= 4 * worstCount + 64) {  // keep the best worstCount, amortised
        std::nth_element(worst.begin(), worst.begin() + ptrdiff_t(worstCount), worst.end());
        worst.resize(worstCount);
      }
    }
  for (double d : r.maxDifference) r.maxDifferenceAll = std::max(r.maxDifferenceAll, d);
  const double mse = squares / (double(r.pixels) * double(channels));
  r.psnr = mse == 0.0 ? HUGE_VAL : 10.0 * std::log10(1.0 / mse);

  std::sort(worst.begin(), worst.end());
  if (worst.size() > worstCount) worst.resize(worstCount);
  for (const Candidate& c : worst) {
    PixelDifference d;
    d.x = int(c.pixel % size_t(r.width));
    d.y = int(c.pixel / size_t(r.width));
    d.difference = c.difference;
    d.passes = c.passes;
    const auto first = actual.pixels.begin() + ptrdiff_t(c.pixel * channels);
    d.actual.assign(first, first + ptrdiff_t(channels));
    const auto efirst = expected.pixels.begin() + ptrdiff_t(c.pixel * channels);
    d.expected.assign(efirst, efirst + ptrdiff_t(channels));
    for (size_t k = 0; k < channels; ++k)
      d.ulps = std::max(d.ulps, test.ulps(c.pixel * channels + k));
    r.worst.push_back(std::move(d));
  }

  r.passed = double(r.withinThreshold) >= threshold.minMatch * double(r.pixels) &&
             (threshold.minPsnr <= 0.0 || r.psnr >= threshold.minPsnr);
  return r;
}

CompareResult compareImageFiles(const std::string& actual, const std::string& expected,
                                const Threshold& threshold, size_t worstCount) {
  detail::checkThreshold(threshold);
  const Image a = loadImage(actual);
  const Image b = loadImage(expected);
  return compareImages(a, b, threshold, worstCount);
}

}  // namespace tessera
