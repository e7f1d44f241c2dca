// The comparisons of tessera/imagecompare/compare.h on images made by hand, each expectation
// worked out from the definition: exact, threshold (1/255 steps for 8-bit, absolute for float),
// ulp, fuzzy (a sub-pixel edge shift passes, a wrong colour and a one-pixel hole do not), PSNR
// against its formula, minMatch and minPsnr, mismatched images, the worst pixels, the heat map
// and the reports.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/heat_map.h"
#include "tessera/imagecompare/report.h"

using tessera::compareImages;
using tessera::CompareMode;
using tessera::CompareResult;
using tessera::Image;
using tessera::Threshold;

namespace {

/// An 8-bit image of one colour (codes).
Image flat8(int w, int h, std::vector<uint8_t> colour) {
  std::vector<uint8_t> data;
  for (int i = 0; i < w * h; ++i) data.insert(data.end(), colour.begin(), colour.end());
  return Image::fromUint8(w, h, int(colour.size()), data.data());
}

/// A one-channel float image of one value.
Image flatF(int w, int h, float v) {
  std::vector<float> data(size_t(w) * size_t(h), v);
  return Image::fromFloat(w, h, 1, data.data());
}

/// A one-channel 8-bit image, 0 left of the vertical edge at x = e and 255 right of it, each
/// pixel [x, x + 1] the exact fraction of it right of the edge (a box-filtered edge).
Image antialiasedEdge(int w, int h, double e) {
  std::vector<uint8_t> data(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      data[size_t(y) * size_t(w) + size_t(x)] =
          uint8_t(std::lround(std::clamp(x + 1 - e, 0.0, 1.0) * 255.0));
  return Image::fromUint8(w, h, 1, data.data());
}

/// An RGB 8-bit image: white where the pixel centre lies right of the line x = e + 0.3 y (a
/// slanted edge, sampled at pixel centres as a rasterizer does), black elsewhere.
Image slantedEdge(int w, int h, double e) {
  std::vector<uint8_t> data(size_t(w) * size_t(h) * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool right = x + 0.5 > e + 0.3 * (y + 0.5);
      for (int c = 0; c < 3; ++c)
        data[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = right ? 255 : 0;
    }
  return Image::fromUint8(w, h, 3, data.data());
}

}  // namespace

TEST(imagecompareExact, IdenticalImagesPassWithInfinitePsnr) {
  const Image a = flat8(5, 4, {10, 20, 30, 255});
  const CompareResult r = compareImages(a, a, Threshold::exact());
  EXPECT_TRUE(r.passed);
  EXPECT_TRUE(r.error.empty());
  EXPECT_EQ(r.pixels, 20u);
  EXPECT_EQ(r.identical, 20u);
  EXPECT_EQ(r.withinThreshold, 20u);
  EXPECT_EQ(r.maxDifferenceAll, 0.0);
  EXPECT_EQ(r.psnr, HUGE_VAL);
  EXPECT_TRUE(r.worst.empty());
  EXPECT_TRUE(r.eightBit);
}

TEST(imagecompareExact, OneCodeStepFailsAndIsReportedWhereItIs) {
  const Image a = flat8(4, 2, {10, 20, 30, 255});
  Image b = a;
  b.at(3, 1, 2) = 31.0f / 255.0f;  // the bottom-right pixel's blue
  const CompareResult r = compareImages(a, b, Threshold::exact());
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.identical, 7u);
  EXPECT_EQ(r.withinThreshold, 7u);
  EXPECT_EQ(r.failing(), 1u);
  ASSERT_EQ(r.maxDifference.size(), 4u);
  EXPECT_EQ(r.maxDifference[0], 0.0);
  EXPECT_NEAR(r.maxDifference[2], 1.0 / 255.0, 1e-7);
  EXPECT_EQ(r.maxUlps, 1u);  // one code step
  ASSERT_EQ(r.worst.size(), 1u);
  EXPECT_EQ(r.worst[0].x, 3);
  EXPECT_EQ(r.worst[0].y, 1);
  EXPECT_FALSE(r.worst[0].passes);
  EXPECT_FLOAT_EQ(r.worst[0].actual[2] * 255.0f, 30.0f);
  EXPECT_FLOAT_EQ(r.worst[0].expected[2] * 255.0f, 31.0f);
}

TEST(imagecompareExact, ComparesBitsNotValues) {
  // +0 and -0 are equal numbers with different bits; two NaNs with the same bits are identical.
  Image a = flatF(2, 1, 0.0f), b = flatF(2, 1, -0.0f);
  EXPECT_FALSE(compareImages(a, b, Threshold::exact()).passed);
  EXPECT_TRUE(compareImages(a, b, Threshold::ulp(0)).passed);
  EXPECT_TRUE(compareImages(a, b, Threshold::tolerance(0)).passed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  a = flatF(2, 1, nan);
  EXPECT_TRUE(compareImages(a, a, Threshold::exact()).passed);
  EXPECT_TRUE(compareImages(a, a, Threshold::tolerance(0)).passed);
  // A NaN against a number fails every mode, whatever the tolerance.
  b = flatF(2, 1, 1.0f);
  for (const Threshold& t : {Threshold::exact(), Threshold::tolerance(1e30),
                             Threshold::ulp(1000000), Threshold::fuzzy(1e30)}) {
    const CompareResult r = compareImages(a, b, t);
    EXPECT_FALSE(r.passed) << compareModeName(t.mode);
    EXPECT_EQ(r.maxDifferenceAll, HUGE_VAL);
    EXPECT_EQ(r.psnr, -HUGE_VAL);
  }
}

TEST(imagecompareThreshold, EightBitToleranceCountsCodeSteps) {
  const Image a = flat8(3, 3, {128, 64, 0});
  const Image b = flat8(3, 3, {126, 65, 0});                         // 2 steps in red, 1 in green
  EXPECT_TRUE(compareImages(a, b, Threshold::tolerance(2)).passed);  // exactly at the tolerance
  const CompareResult r = compareImages(a, b, Threshold::tolerance(1));
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.withinThreshold, 0u);
  EXPECT_EQ(r.identical, 0u);
  EXPECT_NEAR(r.maxDifferenceAll, 2.0 / 255.0, 1e-7);
  EXPECT_NEAR(r.maxDifference[1], 1.0 / 255.0, 1e-7);
}

TEST(imagecompareThreshold, FloatToleranceIsAbsolute) {
  const Image a = flatF(2, 2, 0.25f), b = flatF(2, 2, 0.375f);  // 0.125 apart, exactly
  EXPECT_TRUE(compareImages(a, b, Threshold::tolerance(0.125)).passed);
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(0.124)).passed);
  // Were the tolerance read in 1/255 steps for float images, 2 would not pass.
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(2.0 / 255.0)).passed);
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(0.1)).eightBit);
}

TEST(imagecompareThreshold, FloatAgainstEightBitCountsSteps) {
  const Image a = flat8(2, 2, {128});
  const Image b = flatF(2, 2, 128.25f / 255.0f);  // a quarter step above
  EXPECT_TRUE(compareImages(a, b, Threshold::tolerance(0.3)).passed);
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(0.2)).passed);
  EXPECT_TRUE(compareImages(b, a, Threshold::tolerance(0.3)).eightBit);
}

TEST(imagecompareUlp, OneUlpPassesUlpOneAndFailsExact) {
  const float one = 1.0f, next = std::nextafter(1.0f, 2.0f);
  const Image a = flatF(3, 2, one), b = flatF(3, 2, next);
  EXPECT_FALSE(compareImages(a, b, Threshold::exact()).passed);
  EXPECT_FALSE(compareImages(a, b, Threshold::ulp(0)).passed);
  const CompareResult r = compareImages(a, b, Threshold::ulp(1));
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.maxUlps, 1u);
  EXPECT_EQ(r.identical, 0u);
  ASSERT_FALSE(r.worst.empty());
  EXPECT_EQ(r.worst[0].ulps, 1u);
  EXPECT_TRUE(r.worst[0].passes);
  // Two ulps: the smallest positive denormal against the smallest negative one.
  const float tiny = std::numeric_limits<float>::denorm_min();
  EXPECT_EQ(compareImages(flatF(1, 1, tiny), flatF(1, 1, -tiny), Threshold::ulp(1)).maxUlps, 2u);
  EXPECT_TRUE(compareImages(flatF(1, 1, tiny), flatF(1, 1, -tiny), Threshold::ulp(2)).passed);
}

TEST(imagecompareUlp, EightBitImagesCountCodeSteps) {
  const Image a = flat8(2, 2, {10}), b = flat8(2, 2, {13});
  EXPECT_EQ(compareImages(a, b, Threshold::ulp(2)).maxUlps, 3u);
  EXPECT_FALSE(compareImages(a, b, Threshold::ulp(2)).passed);
  EXPECT_TRUE(compareImages(a, b, Threshold::ulp(3)).passed);
}

TEST(imagecompareFuzzy, SlantedEdgeMovedLessThanAPixelPasses) {
  // The edge 0.4 pixels to the right: pixel centres between the two lines change colour.
  const Image a = slantedEdge(32, 24, 8.0), b = slantedEdge(32, 24, 8.4);
  const CompareResult threshold = compareImages(a, b, Threshold::tolerance(254));
  EXPECT_FALSE(threshold.passed);
  EXPECT_GT(threshold.failing(), 5u);  // about 0.4 of a pixel per row
  EXPECT_LT(threshold.failing(), 24u);
  const CompareResult fuzzy = compareImages(a, b, Threshold::fuzzy(0));
  EXPECT_TRUE(fuzzy.passed) << tessera::summary(fuzzy);
  EXPECT_EQ(fuzzy.identical, threshold.withinThreshold);
  // Moved by more than a pixel (and not only where a row happens to skip), it fails.
  EXPECT_FALSE(compareImages(a, slantedEdge(32, 24, 10.5), Threshold::fuzzy(0)).passed);
}

TEST(imagecompareFuzzy, AntialiasedEdgeMovedLessThanAPixelPasses) {
  // Box-filtered edges at x = 5.25 and 5.75: pixel 5 is 0.75 and 0.25 covered (191 and 64),
  // each a blend of two pixels of the other image (64 and 255; 0 and 191), which the 3x3
  // search alone would not find.
  const Image a = antialiasedEdge(12, 6, 5.25), b = antialiasedEdge(12, 6, 5.75);
  ASSERT_EQ(std::lround(a.at(5, 0, 0) * 255.0f), 191);
  ASSERT_EQ(std::lround(b.at(5, 0, 0) * 255.0f), 64);
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(50)).passed);
  const CompareResult r = compareImages(a, b, Threshold::fuzzy(1));
  EXPECT_TRUE(r.passed) << tessera::summary(r);
  EXPECT_EQ(r.withinThreshold, r.pixels);
  EXPECT_EQ(r.identical, r.pixels - 6);  // column 5 differs in every row
}

TEST(imagecompareFuzzy, WrongColourFails) {
  // A 4x4 square of the wrong colour inside a flat image: every pixel of it fails, its
  // neighbours outside pass (their own colour is next to them in the other image).
  const Image a = flat8(16, 16, {0, 200, 0});
  Image b = a;
  for (int y = 6; y < 10; ++y)
    for (int x = 6; x < 10; ++x) b.at(x, y, 0) = 200.0f / 255.0f;  // yellow, not green
  const CompareResult r = compareImages(a, b, Threshold::fuzzy(2));
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failing(), 16u);
  ASSERT_FALSE(r.worst.empty());
  EXPECT_FALSE(r.worst[0].passes);
  EXPECT_EQ(r.worst[0].x, 6);  // worst first, ties in raster order
  EXPECT_EQ(r.worst[0].y, 6);
}

TEST(imagecompareFuzzy, OnePixelHoleFails) {
  // One missing pixel in a flat area: its neighbours in the other image explain the other
  // image's pixel but not the hole, so the test both ways round catches it.
  const Image a = flat8(9, 9, {255, 255, 255});
  Image b = a;
  for (int c = 0; c < 3; ++c) b.at(4, 4, c) = 0.0f;
  const CompareResult r = compareImages(b, a, Threshold::fuzzy(2));
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failing(), 1u);
  EXPECT_EQ(compareImages(a, b, Threshold::fuzzy(2)).failing(), 1u);  // either way round
}

TEST(imagecompareFuzzy, BlendInsideACellPasses) {
  // Four quadrants, (0, 0, 0), (255, 0, 0), (0, 255, 0), (255, 255, 0): the cell between pixels
  // (1, 1) and (2, 2) blends to (255 s, 255 t, 0). A pixel (1, 1) of (64, 191, 0) lies on no
  // pixel and no edge of any cell around it, only inside that one, at (s, t) = (0.251, 0.749);
  // the other image's (0, 0, 0) there is next to it in the first. (64, 191, 100) is no blend.
  std::vector<uint8_t> data;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      data.insert(data.end(), {uint8_t(x >= 2 ? 255 : 0), uint8_t(y >= 2 ? 255 : 0), 0});
  const Image expected = Image::fromUint8(4, 4, 3, data.data());
  Image actual = expected;
  actual.at(1, 1, 0) = 64.0f / 255.0f;
  actual.at(1, 1, 1) = 191.0f / 255.0f;
  EXPECT_FALSE(compareImages(actual, expected, Threshold::tolerance(2)).passed);
  const CompareResult r = compareImages(actual, expected, Threshold::fuzzy(2));
  EXPECT_TRUE(r.passed) << tessera::summary(r);
  EXPECT_EQ(r.identical, 15u);
  actual.at(1, 1, 2) = 100.0f / 255.0f;
  EXPECT_EQ(compareImages(actual, expected, Threshold::fuzzy(2)).failing(), 1u);
}

TEST(imagecompareFuzzy, FloatImagesUseAbsoluteTolerance) {
  std::vector<float> a = {0.0f, 0.0f, 0.5f, 1.0f, 1.0f}, b = {0.0f, 0.0f, 0.0f, 0.5f, 1.0f};
  const Image ia = Image::fromFloat(5, 1, 1, a.data()), ib = Image::fromFloat(5, 1, 1, b.data());
  EXPECT_TRUE(compareImages(ia, ib, Threshold::fuzzy(0)).passed);  // shifted by one pixel
  EXPECT_FALSE(compareImages(ia, ib, Threshold::tolerance(0.49)).passed);
}

TEST(imagecomparePsnr, MatchesTheFormula) {
  // Every channel of every pixel 4 steps off: MSE (4/255)^2, PSNR 20 log10(255 / 4).
  const CompareResult r =
      compareImages(flat8(7, 5, {100, 50, 25}), flat8(7, 5, {104, 46, 29}), Threshold::exact());
  EXPECT_NEAR(r.psnr, 20.0 * std::log10(255.0 / 4.0), 1e-9);
  EXPECT_NEAR(r.psnr, 36.0896038, 1e-6);
  // One pixel of four, 0.5 off: MSE 0.25 / 4, PSNR 10 log10(16).
  std::vector<float> a = {0.5f, 0.5f, 0.5f, 0.5f}, b = {0.5f, 0.5f, 0.5f, 1.0f};
  const CompareResult f = compareImages(Image::fromFloat(2, 2, 1, a.data()),
                                        Image::fromFloat(2, 2, 1, b.data()), Threshold::exact());
  EXPECT_NEAR(f.psnr, 10.0 * std::log10(16.0), 1e-12);
}

TEST(imagecompareThreshold, MinMatchAndMinPsnr) {
  // 64 pixels, 4 of them 10 steps off: 60 / 64 = 0.9375 pass a tolerance of 2.
  const Image a = flat8(8, 8, {50});
  Image b = a;
  for (int x = 0; x < 4; ++x) b.at(x, 7, 0) = 60.0f / 255.0f;
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(2)).passed);
  EXPECT_TRUE(compareImages(a, b, Threshold::tolerance(2).withMinMatch(0.9375)).passed);
  EXPECT_FALSE(compareImages(a, b, Threshold::tolerance(2).withMinMatch(0.94)).passed);
  // PSNR: MSE = 4 (10/255)^2 / 64, 10 log10(16 * 255^2 / 100) = 40.17 dB.
  const double psnr = 10.0 * std::log10(16.0 * 255.0 * 255.0 / 100.0);
  const CompareResult r = compareImages(a, b, Threshold::tolerance(2).withMinMatch(0.9));
  EXPECT_NEAR(r.psnr, psnr, 1e-9);
  EXPECT_NEAR(r.psnr, 40.1720, 1e-4);
  EXPECT_TRUE(compareImages(a, b, r.threshold.withMinPsnr(40.1)).passed);
  EXPECT_FALSE(compareImages(a, b, r.threshold.withMinPsnr(40.2)).passed);
  // Designated initializers read the same.
  EXPECT_TRUE(compareImages(a, b, Threshold{.mode = CompareMode::threshold, .tol = 10}).passed);
}

TEST(imagecompareMismatch, SizesAndChannelsFailWithAMessage) {
  CompareResult r = compareImages(flat8(4, 3, {1}), flat8(4, 2, {1}), Threshold::exact());
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.error, "the images differ in size: actual 4x3, expected 4x2");
  EXPECT_EQ(r.pixels, 0u);
  r = compareImages(flat8(4, 3, {1, 2, 3}), flat8(4, 3, {1, 2, 3, 4}), Threshold::fuzzy(3));
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.error, "the images differ in channel count: actual 3, expected 4");
  EXPECT_NE(tessera::summary(r).find("FAIL: the images differ in channel count"),
            std::string::npos);
  EXPECT_THROW(tessera::heatMap(flat8(4, 3, {1}), flat8(3, 3, {1}), Threshold::exact()),
               std::invalid_argument);
}

TEST(imagecompareMismatch, BadThresholdsAndImagesThrow) {
  const Image a = flat8(2, 2, {1});
  EXPECT_THROW(compareImages(a, a, Threshold::tolerance(-1)), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, Threshold::tolerance(NAN)), std::invalid_argument);
  EXPECT_THROW(compareImages(a, a, Threshold::exact().withMinMatch(1.5)), std::invalid_argument);
  Image broken = a;
  broken.pixels.pop_back();
  EXPECT_THROW(compareImages(broken, a, Threshold::exact()), std::invalid_argument);
  EXPECT_THROW(compareImages(Image{}, a, Threshold::exact()), std::invalid_argument);
  EXPECT_THROW(Image::fromUint8(0, 2, 1, nullptr), std::invalid_argument);
}

TEST(imagecompareWorst, FailingFirstThenByDifferenceThenRasterOrder) {
  // An edge (0 left of column 4, 200 from it) that moved by one column passes fuzzy although its
  // pixels differ by 200; three specks in flat areas fail with smaller differences.
  std::vector<uint8_t> data;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) data.push_back(x >= 4 ? 200 : 0);
  const Image a = Image::fromUint8(8, 4, 1, data.data());
  Image b = a;
  auto set = [&](int x, int y, int code) { b.at(x, y, 0) = float(code) / 255.0f; };
  for (int y = 0; y < 4; ++y) set(4, y, 0);  // the edge at column 5
  set(1, 3, 10);
  set(7, 1, 220);
  set(1, 0, 20);
  const CompareResult r = compareImages(a, b, Threshold::fuzzy(2), 3);
  EXPECT_EQ(r.failing(), 3u);
  ASSERT_EQ(r.worst.size(), 3u);
  EXPECT_EQ(r.worst[0].x, 1);  // 20 steps, before (7, 1) in raster order
  EXPECT_EQ(r.worst[0].y, 0);
  EXPECT_EQ(r.worst[1].x, 7);
  EXPECT_EQ(r.worst[1].y, 1);
  EXPECT_EQ(r.worst[2].x, 1);  // 10 steps
  EXPECT_EQ(r.worst[2].y, 3);
  for (const auto& p : r.worst) EXPECT_FALSE(p.passes);
  const CompareResult all = compareImages(a, b, Threshold::fuzzy(2), 10);
  ASSERT_EQ(all.worst.size(), 7u);
  for (int i = 3; i < 7; ++i) {
    EXPECT_TRUE(all.worst[size_t(i)].passes);
    EXPECT_EQ(all.worst[size_t(i)].x, 4);
    EXPECT_EQ(all.worst[size_t(i)].y, i - 3);
    EXPECT_NEAR(all.worst[size_t(i)].difference, 200.0 / 255.0, 1e-7);
  }
}

TEST(imagecompareWorst, KeepsTheWorstOfManyPixels) {
  // More differing pixels than the candidate list holds before it is trimmed.
  const int w = 64, h = 64;
  Image a = flat8(w, h, {0});
  Image b = a;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) b.at(x, y, 0) = float((x * 7 + y * 13) % 200 + 1) / 255.0f;
  b.at(40, 50, 0) = 1.0f;  // the only 255
  b.at(10, 60, 0) = 254.0f / 255.0f;
  const CompareResult r = compareImages(a, b, Threshold::exact(), 2);
  ASSERT_EQ(r.worst.size(), 2u);
  EXPECT_EQ(r.worst[0].x, 40);
  EXPECT_EQ(r.worst[0].y, 50);
  EXPECT_EQ(r.worst[1].x, 10);
  EXPECT_EQ(r.worst[1].y, 60);
}

TEST(imagecompareHeatMap, BlackWhereIdenticalBrightWhereFailingDimWherePassing) {
  const Image a = flat8(4, 1, {100, 100, 100});
  Image b = a;
  b.at(1, 0, 0) = 101.0f / 255.0f;  // one step
  b.at(2, 0, 1) = 228.0f / 255.0f;  // 128 steps
  b.at(3, 0, 2) = 101.0f / 255.0f;
  const Image map = tessera::heatMap(a, b, Threshold::tolerance(0));
  ASSERT_EQ(map.width, 4);
  ASSERT_EQ(map.channels, 3);
  EXPECT_TRUE(map.eightBit);
  for (int c = 0; c < 3; ++c) EXPECT_EQ(map.at(0, 0, c), 0.0f);
  // One step is plainly visible: some channel at least half bright.
  float brightest = 0.0f;
  for (int c = 0; c < 3; ++c) brightest = std::max(brightest, map.at(1, 0, c));
  EXPECT_GE(brightest, 0.5f);
  // The ramp: 128 steps is far along it (red), one step at its start (blue).
  EXPECT_GT(map.at(2, 0, 0), 0.9f);
  EXPECT_LT(map.at(2, 0, 2), 0.2f);
  EXPECT_GT(map.at(1, 0, 2), map.at(1, 0, 0));
  // Passing pixels (a tolerance of 1) at half the brightness of failing ones.
  const Image dim = tessera::heatMap(a, b, Threshold::tolerance(1));
  EXPECT_NEAR(dim.at(1, 0, 2), map.at(1, 0, 2) / 2.0f, 1.0f / 255.0f);
  EXPECT_EQ(dim.at(2, 0, 0), map.at(2, 0, 0));  // still failing
  // An identical image pair: all black.
  for (float v : tessera::heatMap(a, a, Threshold::exact()).pixels) EXPECT_EQ(v, 0.0f);
}

TEST(imagecompareReport, SummaryAndJsonSayTheSameThing) {
  const Image a = flat8(4, 2, {10, 20, 30});
  Image b = a;
  b.at(3, 1, 0) = 16.0f / 255.0f;
  const CompareResult r = compareImages(a, b, Threshold::tolerance(2));
  const std::string text = tessera::summary(r);
  EXPECT_NE(text.find("4x2, 3 channels, 8-bit"), std::string::npos) << text;
  EXPECT_NE(text.find("threshold, tolerance 2/255"), std::string::npos) << text;
  EXPECT_NE(text.find("identical        7 of 8 pixels (87.500%)"), std::string::npos) << text;
  EXPECT_NE(text.find("max difference   6/255"), std::string::npos) << text;
  EXPECT_NE(text.find("(3, 1) difference 6/255, fails: actual (10, 20, 30) expected (16, 20, 30)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("\nFAIL: 1 pixel fails (12.500%), 0 allowed by min-match 1\n"),
            std::string::npos)
      << text;
  const nlohmann::json j = nlohmann::json::parse(tessera::jsonReport(r));
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["mode"], "threshold");
  EXPECT_EQ(j["pixels"], 8);
  EXPECT_EQ(j["identical"], 7);
  EXPECT_EQ(j["within_threshold"], 7);
  EXPECT_NEAR(j["max_difference_all"].get<double>(), 6.0 / 255.0, 1e-7);
  ASSERT_EQ(j["worst"].size(), 1u);
  EXPECT_EQ(j["worst"][0]["x"], 3);
  EXPECT_EQ(j["worst"][0]["y"], 1);
  EXPECT_EQ(j["worst"][0]["passes"], false);
  EXPECT_EQ(nlohmann::json::parse(tessera::jsonReport(compareImages(a, a, Threshold{})))["psnr"],
            "inf");
  const std::string pass = tessera::summary(compareImages(a, b, Threshold::tolerance(6)));
  EXPECT_NE(pass.find("\nPASS: 8 pixels pass (100.000%), 8 needed\n"), std::string::npos) << pass;
}
