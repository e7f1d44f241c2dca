// The GoogleTest assertions of tessera/imagecompare/gtest.h, their failures caught with
// gtest-spi.h: a wrong image fails and leaves the actual, expected and diff images (their
// contents checked) with their paths in the message; ASSERT_ ends the test; a missing golden
// names TESSERA_UPDATE_GOLDENS; that variable writes the golden and says so; different sizes
// leave no diff; the output folder is TESSERA_IMAGE_OUTPUT_DIR, else the current directory.
#include "tessera/imagecompare/gtest.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scenes/temp_dir.h"

using tessera::Image;
using tessera::Threshold;
using tessera::test::TempDir;
namespace fs = std::filesystem;

namespace {

/// Sets (or, with nullptr, unsets) an environment variable for one scope.
class EnvVar {
 public:
  EnvVar(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    set(value);
  }
  ~EnvVar() { set(old_ ? old_->c_str() : nullptr); }
  void set(const char* value) {
    if (value)
      ::setenv(name_, value, 1);
    else
      ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

/// The failures `f` reports, caught instead of failing this test.
template <class F>
std::vector<::testing::TestPartResult> failuresOf(F f) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    f();
  }
  std::vector<::testing::TestPartResult> v;
  for (int i = 0; i < results.size(); ++i) v.push_back(results.GetTestPartResult(i));
  return v;
}

Image checker(int w, int h, uint8_t dark) {
  std::vector<uint8_t> data;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) data.push_back(((x + y) & 1) ? 250 : dark);
  return Image::fromUint8(w, h, 3, data.data());
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

class imagecompareGtest : public ::testing::Test {
 protected:
  TempDir goldens, out;
  EnvVar outputDir{"TESSERA_IMAGE_OUTPUT_DIR", out.path.c_str()};
  EnvVar update{"TESSERA_UPDATE_GOLDENS", nullptr};  // whatever the caller's shell says
  const Image golden = checker(8, 6, 20);
  const Image wrong = [] {
    Image w = checker(8, 6, 20);
    w.at(4, 2, 1) = 30.0f / 255.0f;  // pixel (4, 2) is dark: 10 steps off in green
    return w;
  }();
  std::string goldenPath = goldens / "golden.png";
  void SetUp() override { tessera::saveImage(golden, goldenPath); }
  /// DIR/SUITE.TEST.golden.KIND of the running test.
  std::string outFile(const std::string& kind) const {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return (out.path /
            (std::string(info->test_suite_name()) + "." + info->name() + ".golden." + kind))
        .string();
  }
};

}  // namespace

TEST_F(imagecompareGtest, MatchingImagesPass) {
  EXPECT_IMAGE_MATCHES(golden, goldenPath, Threshold::exact());
  EXPECT_IMAGE_MATCHES(goldenPath, goldenPath.c_str(), Threshold::exact());  // a path as actual
  EXPECT_IMAGE_MATCHES(fs::path(goldenPath), fs::path(goldenPath), Threshold::exact());
  // The threshold may hold commas (the macros take it as their last, variadic argument).
  EXPECT_IMAGE_MATCHES(wrong, goldenPath,
                       tessera::Threshold{.mode = tessera::CompareMode::threshold, .tol = 10});
  ASSERT_IMAGE_MATCHES(wrong, goldenPath, Threshold::tolerance(10).withMinMatch(1.0));
  EXPECT_TRUE(out.files().empty());  // nothing written for a pass
}

TEST_F(imagecompareGtest, WrongImageFailsAndWritesThreeFiles) {
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(wrong, goldenPath, Threshold::tolerance(9)),
                          "does not match the golden");
  const auto failures =
      failuresOf([&] { EXPECT_IMAGE_MATCHES(wrong, goldenPath, Threshold::tolerance(9)); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_TRUE(failures[0].nonfatally_failed());
  const std::string message = failures[0].message();
  EXPECT_CONTAINS(message, "wrong does not match the golden " + goldenPath);
  EXPECT_CONTAINS(message, "(4, 2) difference 10/255, fails");
  EXPECT_CONTAINS(message, "FAIL: 1 pixel fails");
  const std::string actual = outFile("actual.png"), expected = outFile("expected.png"),
                    diff = outFile("diff.png");
  EXPECT_CONTAINS(message, "images written:\n  " + actual + "\n  " + expected + "\n  " + diff);
  // The files hold what they say.
  EXPECT_EQ(tessera::loadImage(actual).pixels, wrong.pixels);
  EXPECT_EQ(tessera::loadImage(expected).pixels, golden.pixels);
  const Image heat = tessera::loadImage(diff);
  EXPECT_EQ(heat.pixels, tessera::heatMap(wrong, golden, Threshold::tolerance(9)).pixels);
  EXPECT_GT(heat.at(4, 2, 2), 0.0f);
  EXPECT_EQ(heat.at(5, 2, 2), 0.0f);
  EXPECT_EQ(out.files().size(), 3u);  // and nothing else (no temporaries)
}

TEST_F(imagecompareGtest, AssertEndsTheTest) {
  bool reached = false;
  const auto failures = failuresOf([&] {
    ASSERT_IMAGE_MATCHES(wrong, goldenPath, Threshold::exact());
    reached = true;
  });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_TRUE(failures[0].fatally_failed());
  EXPECT_FALSE(reached);
}

TEST_F(imagecompareGtest, MissingGoldenFailsAndNamesTheUpdateVariable) {
  const std::string missing = goldens / "missing.png";
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(wrong, missing, Threshold::exact()),
                          "TESSERA_UPDATE_GOLDENS=1");
  const auto failures =
      failuresOf([&] { EXPECT_IMAGE_MATCHES(wrong, missing, Threshold::exact()); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_CONTAINS(failures[0].message(),
                  "the golden image " + missing + " (missing) does not exist");
  const std::string actual =
      (out.path / (std::string("imagecompareGtest.") +
                   "MissingGoldenFailsAndNamesTheUpdateVariable.missing.actual.png"))
          .string();
  EXPECT_CONTAINS(failures[0].message(), actual);
  EXPECT_EQ(tessera::loadImage(actual).pixels, wrong.pixels);
  EXPECT_FALSE(fs::exists(missing));
}

TEST_F(imagecompareGtest, UpdateVariableWritesTheGoldenAndSaysSo) {
  update.set("1");
  const std::string fresh = goldens / "new/folder/fresh.png";
  ::testing::internal::CaptureStderr();
  const auto failures = failuresOf([&] {
    EXPECT_IMAGE_MATCHES(wrong, goldenPath, Threshold::exact());
    EXPECT_IMAGE_MATCHES(wrong, fresh, Threshold::exact());
  });
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_TRUE(failures.empty());
  EXPECT_CONTAINS(err, "*** TESSERA_UPDATE_GOLDENS: wrote the golden " + goldenPath +
                           " from wrong: NOT COMPARED ***");
  EXPECT_CONTAINS(err, fresh);
  EXPECT_EQ(tessera::loadImage(goldenPath).pixels, wrong.pixels);
  EXPECT_EQ(tessera::loadImage(fresh).pixels, wrong.pixels);
  EXPECT_TRUE(out.files().empty());
  // Without the variable the new golden is compared again: the old image fails against it.
  update.set(nullptr);
  EXPECT_IMAGE_MATCHES(wrong, goldenPath, Threshold::exact());
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(golden, goldenPath, Threshold::exact()),
                          "does not match");
  // Other values than 1, true, yes, on leave it off.
  update.set("0");
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(golden, goldenPath, Threshold::exact()),
                          "does not match");
}

TEST_F(imagecompareGtest, DifferentSizesWriteNoDiff) {
  const auto failures =
      failuresOf([&] { EXPECT_IMAGE_MATCHES(checker(8, 5, 20), goldenPath, Threshold::fuzzy(5)); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_CONTAINS(failures[0].message(),
                  "FAIL: the images differ in size: actual 8x5, expected 8x6");
  EXPECT_TRUE(fs::exists(outFile("actual.png")));
  EXPECT_TRUE(fs::exists(outFile("expected.png")));
  EXPECT_FALSE(fs::exists(outFile("diff.png")));
}

TEST_F(imagecompareGtest, UnreadableActualFails) {
  const std::string nothing = goldens / "nothing.png";
  const auto failures =
      failuresOf([&] { EXPECT_IMAGE_MATCHES(nothing, goldenPath, Threshold::exact()); });
  ASSERT_EQ(failures.size(), 1u);
  EXPECT_CONTAINS(failures[0].message(), nothing + ": cannot read: no such file");
}

TEST_F(imagecompareGtest, FloatGoldensKeepTheirFormat) {
  const float a[] = {0.1f, 0.2f, 0.3f, 1e-8f}, b[] = {0.1f, 0.2f, 0.3f, 2e-8f};
  const std::string exr = goldens / "golden.exr";
  tessera::saveImage(Image::fromFloat(2, 2, 1, b), exr);
  EXPECT_IMAGE_MATCHES(Image::fromFloat(2, 2, 1, a), exr, Threshold::tolerance(1e-7));
  EXPECT_NONFATAL_FAILURE(
      EXPECT_IMAGE_MATCHES(Image::fromFloat(2, 2, 1, a), exr, Threshold::ulp(4)), "max ulps");
  const Image written = tessera::loadImage(outFile("actual.exr"));
  EXPECT_FALSE(written.eightBit);
  EXPECT_EQ(written.at(1, 1, 0), 1e-8f);  // not rounded to 8 bits
}

TEST_F(imagecompareGtest, OutputGoesToTheCurrentDirectoryWithoutTheVariable) {
  EnvVar noDir("TESSERA_IMAGE_OUTPUT_DIR", nullptr);
  TempDir cwd;
  const fs::path before = fs::current_path();
  fs::current_path(cwd.path);
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(wrong, goldenPath, Threshold::exact()),
                          "does not match");
  fs::current_path(before);
  EXPECT_EQ(cwd.files().size(), 3u);
  EXPECT_TRUE(fs::exists(
      cwd.path /
      "imagecompareGtest.OutputGoesToTheCurrentDirectoryWithoutTheVariable.golden.diff.png"));
}
