// `tessera diff` run as a process (its path comes from CMake): exit 0 when the images agree, 3
// when they do not, 1 for files that cannot be read or written, 2 for bad arguments, each with
// a message; the report's counts and worst pixel; --json; the heat map of -o against heatMap;
// the modes chosen by --tol and --ulp; no heat map written on failure.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "scenes/cli_runner.h"
#include "scenes/temp_dir.h"
#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/heat_map.h"
#include "tessera/imagecompare/image.h"

using tessera::Image;
using tessera::test::quote;
using tessera::test::readText;
using tessera::test::Result;
using tessera::test::TempDir;

namespace {

/// Runs `tessera diff ARGS` for each argument list, all at once.
std::vector<Result> runDiffs(std::vector<std::vector<std::string>> argsList) {
  for (std::vector<std::string>& a : argsList) a.insert(a.begin(), "diff");
  return tessera::test::runAll(argsList);
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

/// A 16x8 RGB image: black left of the column `edge`, white from it on, with one pixel changed
/// when `spot` is given.
Image edgeImage(int edge, int spotX = -1, int spotY = -1, uint8_t spot = 0) {
  std::vector<uint8_t> data;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 16; ++x)
      for (int c = 0; c < 3; ++c)
        data.push_back(x == spotX && y == spotY ? spot : x >= edge ? 255 : 0);
  return Image::fromUint8(16, 8, 3, data.data());
}

}  // namespace

TEST(cliDiff, ExitStatusesAndReports) {
  TempDir dir;
  const std::string a = dir / "a.png", same = dir / "same.png", shifted = dir / "shifted.png",
                    spotted = dir / "spotted.png", small = dir / "small.png",
                    text = dir.write("text.png", "not an image"), missing = dir / "missing.png";
  tessera::saveImage(edgeImage(8), a);
  tessera::saveImage(edgeImage(8), same);
  tessera::saveImage(edgeImage(9), shifted);           // the edge one column to the right
  tessera::saveImage(edgeImage(8, 3, 5, 6), spotted);  // pixel (3, 5) 6 steps off black
  tessera::saveImage(Image::fromUint8(4, 4, 3, std::vector<uint8_t>(48, 0).data()), small);
  const std::string heat = dir / "heat.png", dim = dir / "dim.png", noHeat = dir / "no-heat.png";
  const auto r = runDiffs({
      {a, same},                        // 0: identical
      {a, shifted},                     // 1: exact fails
      {a, shifted, "--mode", "fuzzy"},  // 2: the edge moved by a pixel
      {a, shifted, "--tol", "254"},     // 3: threshold fails even so
      {spotted, a, "--tol", "6", "-o",
       dim},  // 4: 6 steps pass a tolerance of 6 (dim in the heat map)
      {spotted, a, "--tol", "5", "-o", heat},  // 5: and fail 5, with a heat map
      {spotted, a, "--ulp", "6"},              // 6: ulp mode, code steps
      {spotted, a, "--min-match", "0.99"},     // 7: 1 of 128 pixels may fail
      {spotted, a, "--min-match", "0.999"},    // 8: ... not with 0.999
      {spotted, a, "--json", "--tol", "2"},    // 9: the JSON report
      {a, small, "-o", noHeat},                // 10: different sizes
      {a, missing},                            // 11: file errors
      {text, a},                               // 12
      {spotted, a, "--tol", "5", "-o", dir / "no/such/folder/h.png"},  // 13: -o cannot be written
  });
  EXPECT_EQ(r[0].status, 0) << r[0].err;
  EXPECT_CONTAINS(r[0].out, "Comparing " + a + " and " + same + "\n");
  EXPECT_CONTAINS(r[0].out, "identical        128 of 128 pixels (100.000%)");
  EXPECT_CONTAINS(r[0].out, "PASS: the images are identical");

  EXPECT_EQ(r[1].status, 3);
  EXPECT_CONTAINS(r[1].out, "identical        120 of 128 pixels (93.750%)");
  EXPECT_CONTAINS(r[1].out,
                  "(8, 0) difference 255/255, fails: actual (255, 255, 255) expected (0, 0, 0)");
  EXPECT_CONTAINS(r[1].out, "FAIL: 8 pixels fail (6.250%), 0 allowed by min-match 1");
  EXPECT_EQ(r[2].status, 0) << r[2].out;
  EXPECT_CONTAINS(r[2].out, "mode             fuzzy, tolerance 0/255");
  EXPECT_CONTAINS(r[2].out, "within threshold 128 of 128 pixels");
  EXPECT_EQ(r[3].status, 3);
  EXPECT_CONTAINS(r[3].out, "mode             threshold, tolerance 254/255");

  EXPECT_EQ(r[4].status, 0) << r[4].out;
  const Image dimmed = tessera::loadImage(dim);
  EXPECT_EQ(dimmed.pixels, tessera::heatMap(tessera::loadImage(spotted), tessera::loadImage(a),
                                            tessera::Threshold::tolerance(6))
                               .pixels);
  EXPECT_NE(dimmed.pixels, tessera::loadImage(heat).pixels);  // the same pixel, passing: dimmer
  EXPECT_EQ(r[5].status, 3);
  EXPECT_CONTAINS(r[5].out, "(3, 5) difference 6/255, fails: actual (6, 6, 6) expected (0, 0, 0)");
  EXPECT_CONTAINS(r[5].err, "wrote the heat map " + heat);
  EXPECT_EQ(tessera::loadImage(heat).pixels,
            tessera::heatMap(tessera::loadImage(spotted), tessera::loadImage(a),
                             tessera::Threshold::tolerance(5))
                .pixels);
  EXPECT_EQ(r[6].status, 0) << r[6].out;
  EXPECT_CONTAINS(r[6].out, "max ulps         6 code steps");
  EXPECT_EQ(r[7].status, 0) << r[7].out;
  EXPECT_CONTAINS(r[7].out, "PASS: 127 pixels pass (99.219%), 127 needed");
  EXPECT_EQ(r[8].status, 3);

  EXPECT_EQ(r[9].status, 3);
  const nlohmann::json j = nlohmann::json::parse(r[9].out);
  EXPECT_EQ(j["a"], spotted);
  EXPECT_EQ(j["b"], a);
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["mode"], "threshold");
  EXPECT_EQ(j["tol"], 2.0);
  EXPECT_EQ(j["identical"], 127);
  ASSERT_EQ(j["worst"].size(), 1u);
  EXPECT_EQ(j["worst"][0]["x"], 3);
  EXPECT_EQ(j["worst"][0]["y"], 5);

  EXPECT_EQ(r[10].status, 3);
  EXPECT_CONTAINS(r[10].out, "FAIL: the images differ in size: actual 16x8, expected 4x4");
  EXPECT_CONTAINS(r[10].err, "no heat map written");
  EXPECT_FALSE(std::filesystem::exists(noHeat));

  EXPECT_EQ(r[11].status, 1);
  EXPECT_CONTAINS(r[11].err, "tessera: " + missing + ": cannot read: no such file");
  EXPECT_TRUE(r[11].out.empty());
  EXPECT_EQ(r[12].status, 1);
  EXPECT_CONTAINS(r[12].err, text + ": not an image OpenImageIO can read");
  EXPECT_EQ(r[13].status, 1);
  EXPECT_CONTAINS(r[13].err, "h.png: cannot write");
  // Nothing half-written: only the inputs and the two heat maps are in the folder.
  EXPECT_EQ(dir.files().size(), 8u);
}

TEST(cliDiff, BadArgumentsExit2WithAMessage) {
  TempDir dir;
  const std::string a = dir / "a.png", out = dir / "out.png";
  tessera::saveImage(edgeImage(8), a);
  struct Case {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{}, "diff takes two images, A and B (0 given)"},
      {{a}, "diff takes two images, A and B (1 given)"},
      {{a, a, a}, "diff takes two images, A and B (3 given)"},
      {{a, a, "--frob"}, "diff: unknown option '--frob'"},
      {{a, a, "--tol"}, "diff: --tol needs a value"},
      {{a, a, "--tol", "-1"}, "--tol: must be 0 or more"},
      {{a, a, "--tol", "2x"}, "--tol: '2x' is not a number"},
      {{a, a, "--tol", "nan"}, "--tol: 'nan' is not a number"},
      {{a, a, "--mode", "blurry"}, "--mode: expected exact, threshold, ulp or fuzzy, got 'blurry'"},
      {{a, a, "--min-match", "1.5"}, "--min-match: must lie in 0..1"},
      {{a, a, "--ulp", "-3"}, "--ulp: '-3' is not a whole number"},
      {{a, a, "--ulp", "2", "--mode", "fuzzy"}, "--ulp applies to --mode ulp, not fuzzy"},
      {{a, a, "--tol", "2", "--mode", "exact"}, "--tol applies to --mode threshold and fuzzy"},
      {{a, a, "--worst", "many"}, "--worst: 'many' is not a whole number"},
      {{a, a, "-o", "", "--tol", "1"}, "-o: empty path"},
      {{a, a, "--tol", "x", "-o", out}, "--tol: 'x' is not a number"},
  };
  std::vector<std::vector<std::string>> argsList;
  for (const Case& c : cases) argsList.push_back(c.args);
  argsList.push_back({"--help"});
  const auto results = runDiffs(argsList);
  for (size_t i = 0; i < std::size(cases); ++i) {
    EXPECT_EQ(results[i].status, 2) << cases[i].message;
    EXPECT_CONTAINS(results[i].err, std::string("tessera: ") + cases[i].message);
    EXPECT_CONTAINS(results[i].err, "tessera diff --help");
    EXPECT_TRUE(results[i].out.empty()) << results[i].out;
  }
  EXPECT_FALSE(std::filesystem::exists(out));
  const Result& help = results.back();
  EXPECT_EQ(help.status, 0);
  EXPECT_CONTAINS(help.out, "usage: tessera diff A B [options]");
  EXPECT_CONTAINS(help.out, "exit status: 0 the images agree, 3 they do not");
}

TEST(cliDiff, ListedInTheToolsUsage) {
  TempDir io;
  const std::string cmd = quote(TESSERA_CLI) + " --help >" + quote(io / "out") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_CONTAINS(readText(io / "out"), "tessera diff A B [--mode exact|threshold|ulp|fuzzy]");
  const std::string bad = quote(TESSERA_CLI) + " frobnicate 2>" + quote(io / "err");
  const int raw = std::system(bad.c_str());
  EXPECT_EQ(WEXITSTATUS(raw), 2);
  // The unknown-command message lists the commands, diff among them (in whatever order).
  const std::string err = readText(io / "err");
  const size_t open = err.find("' ("), close = err.find(')', open);
  ASSERT_NE(open, std::string::npos) << err;
  ASSERT_NE(close, std::string::npos) << err;
  const std::string list = ", " + err.substr(open + 3, close - open - 3) + ",";
  EXPECT_CONTAINS(list, ", diff,");
}
