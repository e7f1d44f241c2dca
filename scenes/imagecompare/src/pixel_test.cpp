// The exact, threshold and ulp tests of one pixel, and the checks on what a comparison is given.
// The fuzzy test is in fuzzy.cpp.
#include "pixel_test.h"

#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tessera::detail {
namespace {

/// A float's position on the number line of representable floats: adjacent floats differ by 1,
/// and +0 and -0 are both 0.
int64_t orderedBits(float f) {
  const uint32_t bits = std::bit_cast<uint32_t>(f);
  const int64_t magnitude = int64_t(bits & 0x7fffffffu);
  return (bits & 0x80000000u) ? -magnitude : magnitude;
}

std::string sizeText(const Image& i) {
  return std::to_string(i.width) + "x" + std::to_string(i.height);
}

}  // namespace

void checkThreshold(const Threshold& t) {
  if (!(t.tol >= 0.0))
    throw std::invalid_argument("threshold: tol must be 0 or more, not " + std::to_string(t.tol));
  if (!(t.minMatch >= 0.0 && t.minMatch <= 1.0))
    throw std::invalid_argument("threshold: minMatch must lie in 0..1, not " +
                                std::to_string(t.minMatch));
  if (std::isnan(t.minPsnr)) throw std::invalid_argument("threshold: minPsnr is NaN");
}

void checkImage(const Image& image, const char* which) {
  if (image.width < 1 || image.height < 1 || image.channels < 1)
    throw std::invalid_argument(std::string(which) + " image: size " + sizeText(image) + " with " +
                                std::to_string(image.channels) +
                                " channels (width, height and channels must be 1 or more)");
  const size_t n = size_t(image.width) * size_t(image.height) * size_t(image.channels);
  if (image.pixels.size() != n)
    throw std::invalid_argument(std::string(which) +
                                " image: " + std::to_string(image.pixels.size()) + " values for " +
                                sizeText(image) + " x " + std::to_string(image.channels) +
                                " channels (" + std::to_string(n) + ")");
}

std::string mismatch(const Image& actual, const Image& expected) {
  if (actual.width != expected.width || actual.height != expected.height)
    return "the images differ in size: actual " + sizeText(actual) + ", expected " +
           sizeText(expected);
  if (actual.channels != expected.channels)
    return "the images differ in channel count: actual " + std::to_string(actual.channels) +
           ", expected " + std::to_string(expected.channels);
  return "";
}

PixelTest::PixelTest(const Image& actual, const Image& expected, const Threshold& t)
    : a_(actual), b_(expected), t_(t) {
  scale_ = actual.eightBit || expected.eightBit ? 255.0 : 1.0;
  bothEightBit_ = actual.eightBit && expected.eightBit;
  tol_ = t.tol;
}

bool PixelTest::identical(size_t pixel) const {
  const size_t c = size_t(a_.channels), first = pixel * c;
  if (bothEightBit_) {
    for (size_t i = first; i < first + c; ++i)
      if (unit(a_, i) != unit(b_, i)) return false;
    return true;
  }
  return std::memcmp(&a_.pixels[first], &b_.pixels[first], c * sizeof(float)) == 0;
}

uint64_t PixelTest::ulps(size_t value) const {
  if (bothEightBit_) return uint64_t(std::abs(unit(a_, value) - unit(b_, value)));
  const float a = a_.pixels[value], b = b_.pixels[value];
  if (std::isnan(a) || std::isnan(b))
    return std::isnan(a) && std::isnan(b) ? 0 : std::numeric_limits<uint64_t>::max();
  const int64_t d = orderedBits(a) - orderedBits(b);
  return uint64_t(d < 0 ? -d : d);
}

bool PixelTest::passes(int x, int y) const {
  const size_t pixel = size_t(y) * size_t(a_.width) + size_t(x);
  const size_t c = size_t(a_.channels), first = pixel * c;
  switch (t_.mode) {
    case CompareMode::exact:
      return identical(pixel);
    case CompareMode::threshold:
      for (size_t i = first; i < first + c; ++i)
        if (!within(i)) return false;
      return true;
    case CompareMode::ulp:
      for (size_t i = first; i < first + c; ++i)
        if (ulps(i) > t_.ulps) return false;
      return true;
    case CompareMode::fuzzy:
      return fuzzyMatch(a_, b_, x, y) && fuzzyMatch(b_, a_, x, y);
  }
  return false;
}

}  // namespace tessera::detail
