// GoogleTest assertions for images against golden files:
//
//   EXPECT_IMAGE_MATCHES(actual, "golden.png", tessera::Threshold::fuzzy(2));
//   ASSERT_IMAGE_MATCHES(actual, goldenPath, tessera::Threshold{});  // exact
//
// `actual` is a tessera::Image or the path of an image file; the golden is a path, read with
// loadImage. The assertion passes when compareImages(actual, golden, threshold) passes.
// On failure the message holds the report (report.h's summary) and the paths of three files
// written for the person who reads it:
//   DIR/SUITE.TEST.GOLDEN.actual.EXT, DIR/SUITE.TEST.GOLDEN.expected.EXT,
//   DIR/SUITE.TEST.GOLDEN.diff.png
// where GOLDEN is the golden's file name without its extension, EXT the golden's extension (so
// float goldens keep their precision), SUITE.TEST the running test's name (characters other
// than letters, digits, '-', '_' and '.' replaced by '_'), and DIR the environment variable
// TESSERA_IMAGE_OUTPUT_DIR (created if missing), else the current directory. The diff is
// heat_map.h's heat map; it is left out when the sizes differ.
//
// TESSERA_UPDATE_GOLDENS=1 in the environment: the actual image is written as the golden
// instead of being compared (folders created), and the test output says so loudly; the
// assertion passes. Use it when the change in the picture is meant, and only after looking at
// the failure's diff (docs/image-compare.md). A missing golden fails, telling the user about the
// variable; the actual image is still written to DIR.
//
// Header-only on purpose: GoogleTest asks to be built with the project that uses it (its ABI
// follows the compiler flags), so a compiled helper library linked against one GoogleTest
// could break a user's test built against another. Link tessera::imagecompare and your own
// GTest::gtest; this header adds no library and no dependency to the installed package.
#pragma once

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <system_error>

#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/heat_map.h"
#include "tessera/imagecompare/image.h"
#include "tessera/imagecompare/report.h"

namespace tessera::gtest {

/// The folder failure images go to: TESSERA_IMAGE_OUTPUT_DIR, else the current directory.
inline std::filesystem::path imageOutputDir() {
  const char* dir = std::getenv("TESSERA_IMAGE_OUTPUT_DIR");
  return dir && *dir ? std::filesystem::path(dir) : std::filesystem::current_path();
}

/// Whether TESSERA_UPDATE_GOLDENS asks for goldens to be written ("1", "true", "yes", "on").
inline bool updatingGoldens() {
  const char* v = std::getenv("TESSERA_UPDATE_GOLDENS");
  if (!v) return false;
  const std::string s = v;
  return s == "1" || s == "true" || s == "yes" || s == "on" || s == "TRUE" || s == "YES" ||
         s == "ON";
}

namespace detail {

/// SUITE.TEST of the running test, made safe for a file name; "no_test" outside a test.
inline std::string testFileStem() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "no_test";
  for (char& c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) c = '_';
  return name;
}

inline Image loadActual(const Image& image) { return image; }
inline Image loadActual(const std::string& path) { return loadImage(path); }
inline Image loadActual(const char* path) { return loadImage(path); }
inline Image loadActual(const std::filesystem::path& path) { return loadImage(path.string()); }

/// Saves `image` to `path`, or says in the returned text why it could not.
inline std::string saveFor(const Image& image, const std::filesystem::path& path) {
  try {
    saveImage(image, path.string());
    return "  " + path.string() + "\n";
  } catch (const std::exception& e) {
    return "  (not written: " + std::string(e.what()) + ")\n";
  }
}

}  // namespace detail

/// The predicate-formatter behind EXPECT_IMAGE_MATCHES and ASSERT_IMAGE_MATCHES (usable with
/// EXPECT_PRED_FORMAT3 directly). `Actual`: Image, or a path (std::string, const char*,
/// std::filesystem::path).
template <class Actual, class Golden>
::testing::AssertionResult imageMatches(const char* actualExpr, const char* goldenExpr,
                                        const char* /*thresholdExpr*/, const Actual& actual,
                                        const Golden& goldenPath, const Threshold& threshold) {
  namespace fs = std::filesystem;
  const std::string golden = fs::path(goldenPath).string();
  Image image;
  try {
    image = detail::loadActual(actual);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << actualExpr << ": " << e.what();
  }
  const fs::path goldenFile(golden);
  const std::string stem = detail::testFileStem() + "." + goldenFile.stem().string();
  const std::string ext = goldenFile.extension().string().empty() ? std::string(".png")
                                                                  : goldenFile.extension().string();

  if (updatingGoldens()) {
    try {
      if (goldenFile.has_parent_path()) fs::create_directories(goldenFile.parent_path());
      saveImage(image, golden);
    } catch (const std::exception& e) {
      return ::testing::AssertionFailure() << "TESSERA_UPDATE_GOLDENS is set, but the golden "
                                           << golden << " could not be written: " << e.what();
    }
    std::fprintf(stderr,
                 "\n*** TESSERA_UPDATE_GOLDENS: wrote the golden %s from %s: NOT COMPARED ***\n"
                 "*** look at it before committing it: it is what this test now demands ***\n\n",
                 golden.c_str(), actualExpr);
    std::fflush(stderr);
    ::testing::Test::RecordProperty("tessera_updated_golden", golden);
    return ::testing::AssertionSuccess();
  }

  std::string files;
  fs::path dir;
  try {
    dir = imageOutputDir();
    fs::create_directories(dir);
  } catch (const std::exception& e) {
    files = "  (no images written: " + std::string(e.what()) + ")\n";
  }
  std::error_code ec;
  if (!fs::exists(goldenFile, ec)) {
    if (files.empty()) files = detail::saveFor(image, dir / (stem + ".actual" + ext));
    return ::testing::AssertionFailure()
           << "the golden image " << golden
           << (goldenExpr[0] == '"' ? std::string() : " (" + std::string(goldenExpr) + ")")
           << " does not exist.\n"
           << "Run the test with TESSERA_UPDATE_GOLDENS=1 to write it from " << actualExpr
           << ", then look at it before committing it. The actual image:\n"
           << files;
  }
  Image expected;
  CompareResult result;
  try {
    expected = loadImage(golden);
    result = compareImages(image, expected, threshold);
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure()
           << "comparing " << actualExpr << " with " << golden << ": " << e.what();
  }
  if (result.passed) return ::testing::AssertionSuccess();
  if (files.empty()) {
    files += detail::saveFor(image, dir / (stem + ".actual" + ext));
    files += detail::saveFor(expected, dir / (stem + ".expected" + ext));
    if (result.error.empty())
      files += detail::saveFor(heatMap(image, expected, threshold), dir / (stem + ".diff.png"));
  }
  return ::testing::AssertionFailure()
         << actualExpr << " does not match the golden " << golden << ":\n"
         << summary(result) << "images written:\n"
         << files;
}

}  // namespace tessera::gtest

/// Expects `actual` (an Image or a path) to match the golden image file `golden` as the
/// threshold (a tessera::Threshold) says; see the top of this header. The threshold is the
/// macro's last argument and may contain commas: Threshold{.mode = ..., .tol = 2}.
#define EXPECT_IMAGE_MATCHES(actual, golden, ...) \
  EXPECT_PRED_FORMAT3(::tessera::gtest::imageMatches, actual, golden, (__VA_ARGS__))
/// The same, ending the test on failure.
#define ASSERT_IMAGE_MATCHES(actual, golden, ...) \
  ASSERT_PRED_FORMAT3(::tessera::gtest::imageMatches, actual, golden, (__VA_ARGS__))
