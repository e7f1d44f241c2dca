// `tessera env` driven as a user drives it (a process, files in and out), checked against the
// library it wraps and against the definitions: the output files and their names for every layout
// and mapping, the layout detection, --from, NaN/Inf reporting, the exit statuses of bad
// arguments (2) and bad files (1), and that a failure leaves no file behind.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir.h"
#include "tessera/raster/target.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/env_convert.h"
#include "tessera/techniques/envmap.h"

using namespace tessera;
using namespace tessera::techniques;
using tessera::test::runTessera;
using tessera::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kVenice = std::string(TESSERA_SOURCE_DIR) +
                            "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";

/// Writes a float image of w x h texels from f(x, y) (EXR or HDR by extension).
template <class F>
void writeFloat(const std::string& p, int w, int h, const F& f) {
  ColorTarget t(w, h, Format::rgba32Float);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec4 c = f(x, y);
      std::memcpy(t.row(y) + size_t(x) * 16, &c, 16);
    }
  writeImage(t, p);
}

/// A small lat-long map (64 x 32, smooth, HDR values up to 3) for the tests that need any map.
std::string smallLatLong(const TempDir& dir) {
  const std::string p = dir / "small-latlong.exr";
  writeFloat(p, 64, 32, [](int x, int y) {
    return glm::vec4(0.5f + 2.5f * float(x) / 63.0f, 1.0f - float(y) / 31.0f, 0.25f, 1.0f);
  });
  return p;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST(EnvTool, ConvertWritesWhatTheLibraryComputes) {
  TempDir dir;
  const auto r = runTessera(
      {"env", "convert", kVenice, "-o", (dir / "cross.exr"), "--to", "cube", "--size", "32"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The library's conversion of the same file, laid out as a horizontal cross.
  const env::EnvMap src{env::Mapping::latLong, {}, Texture2D::load(kVenice, false, true)};
  const env::EnvMap want = env::convert(src, env::Mapping::cube, 32);
  const Texture2D got = Texture2D::load((dir / "cross.exr"), false, false);
  ASSERT_EQ(got.width(), 128);
  ASSERT_EQ(got.height(), 96);
  const TextureCube back = env::cubeFromLayout(got, env::CubeLayout::hcross);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < 32; ++j)
      for (int i = 0; i < 32; ++i) {
        const glm::vec4 a = back.texel(f, 0, i, j), b = want.cube.texel(f, 0, i, j);
        for (int k = 0; k < 3; ++k)
          ASSERT_EQ(a[k], b[k]) << "face " << f << " (" << i << ", " << j << ")";
      }
}

TEST(EnvTool, LayoutsAndMappingsAreNamedAndShapedAsDocumented) {
  TempDir dir;
  const std::string small = dir / "small.hdr";
  ASSERT_EQ(runTessera({"env", "convert", kVenice, "-o", small, "--to", "latlong", "--size", "32"})
                .status,
            0);
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> files;
    int w, h;
  };
  const std::vector<Case> cases = {
      {{"--to", "cube", "--layout", "faces", "-o", "f.exr"},
       {"f_nx.exr", "f_ny.exr", "f_nz.exr", "f_px.exr", "f_py.exr", "f_pz.exr"},
       16,
       16},
      {{"--to", "cube", "--layout", "vcross", "-o", "v.exr"}, {"v.exr"}, 48, 64},
      {{"--to", "cube", "--layout", "hstrip", "-o", "h.exr"}, {"h.exr"}, 96, 16},
      {{"--to", "cube", "--layout", "vstrip", "-o", "s.exr"}, {"s.exr"}, 16, 96},
      {{"--to", "sphere", "-o", "sp.exr"}, {"sp.exr"}, 32, 32},
      {{"--to", "paraboloid", "-o", "pa.exr"}, {"pa.exr"}, 64, 32},
  };
  for (const Case& c : cases) {
    TempDir out;
    std::vector<std::string> args = {"env", "convert", small, "--size",
                                     c.w == 64 || c.w == 32 ? "32" : "16"};
    for (const std::string& a : c.args) args.push_back(a == c.args.back() ? (out / a) : a);
    const auto r = runTessera(args);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(filesIn(out.path), c.files);
    const Texture2D t = Texture2D::load((out / c.files[0]), false, false);
    EXPECT_EQ(t.width(), c.w) << c.files[0];
    EXPECT_EQ(t.height(), c.h) << c.files[0];
  }
  // Every layout read back (detected from its shape) gives the same cube.
  TempDir out;
  ASSERT_EQ(
      runTessera({"env", "convert", small, "--to", "cube", "--size", "16", "-o", (out / "a.exr")})
          .status,
      0);
  ASSERT_EQ(runTessera({"env", "convert", (out / "a.exr"), "--to", "cube", "--layout", "vcross",
                        "-o", (out / "b.exr")})
                .status,
            0);
  ASSERT_EQ(runTessera({"env", "convert", (out / "b.exr"), "--to", "cube", "--layout", "faces",
                        "-o", (out / "c.exr")})
                .status,
            0);
  const std::string six = (out / "c_px.exr") + "," + (out / "c_nx.exr") + "," + (out / "c_py.exr") +
                          "," + (out / "c_ny.exr") + "," + (out / "c_pz.exr") + "," +
                          (out / "c_nz.exr");
  ASSERT_EQ(runTessera({"env", "convert", six, "--to", "cube", "-o", (out / "d.exr")}).status, 0);
  const Texture2D a = Texture2D::load((out / "a.exr"), false, false);
  const Texture2D d = Texture2D::load((out / "d.exr"), false, false);
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) ASSERT_EQ(a.texel(0, x, y), d.texel(0, x, y));
}

TEST(EnvTool, InfoDetectsLayoutsAndFromOverrides) {
  TempDir dir;
  const auto r = runTessera({"env", "info", kVenice});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("latlong"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1024x512"), std::string::npos) << r.out;
  const auto p = runTessera({"env", "info", kVenice, "--from", "paraboloid", "--json"});
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.out.find("\"mapping\":\"paraboloid\""), std::string::npos) << p.out;
  // A 2:1 image is no sphere map.
  EXPECT_EQ(runTessera({"env", "info", kVenice, "--from", "sphere"}).status, 1);
}

TEST(EnvTool, NonFiniteTexelsAreCountedAndReplaced) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN(),
              inf = std::numeric_limits<float>::infinity();
  writeFloat(dir / "bad.exr", 64, 32, [&](int x, int y) {
    if (x == 3 && y == 5) return glm::vec4(nan, 1, 1, 1);
    if (x == 40 && y == 20) return glm::vec4(inf, inf, 1, 1);
    return glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  });
  const auto info = runTessera({"env", "info", (dir / "bad.exr")});
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_NE(info.out.find("non-finite channel values: 3"), std::string::npos) << info.out;
  const auto r = runTessera({"env", "filter", (dir / "bad.exr"), "--filter", "irradiance", "--size",
                             "8", "-o", (dir / "irr.exr")});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("3 NaN or Inf"), std::string::npos) << r.err;
  const Texture2D t = Texture2D::load((dir / "irr.exr"), false, false);
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) {
      const glm::vec4 c = t.texel(0, x, y);
      for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(c[k]));
    }
}

TEST(EnvTool, BadInputIsRefusedWithTheRightStatusAndNoOutput) {
  TempDir dir;
  const std::string kVenice = smallLatLong(dir);  // any map will do
  writeFloat(dir / "odd.exr", 30, 20, [](int, int) { return glm::vec4(1); });
  writeFloat(dir / "sq8.exr", 8, 8, [](int, int) { return glm::vec4(1); });
  writeFloat(dir / "sq4.exr", 4, 4, [](int, int) { return glm::vec4(1); });
  writeFloat(dir / "rect.exr", 8, 4, [](int, int) { return glm::vec4(1); });
  const std::string out = (dir / "out.exr");
  const std::string faces = (dir / "sq8.exr") + "," + (dir / "sq8.exr") + "," + (dir / "sq8.exr") +
                            "," + (dir / "sq8.exr") + "," + (dir / "sq8.exr") + ",";
  struct Case {
    std::vector<std::string> args;
    int status;
    const char* says;
  };
  const std::vector<Case> cases = {
      {{"env"}, 2, "no command"},
      {{"env", "twist", kVenice}, 2, "unknown command"},
      {{"env", "convert", kVenice, "-o", out}, 2, "no --to"},
      {{"env", "convert", kVenice, "--to", "cube"}, 2, "no -o"},
      {{"env", "convert", kVenice, "--to", "cube", "-o", out, "--size", "0"}, 2, "outside"},
      {{"env", "convert", kVenice, "--to", "cube", "-o", out, "--size", "16385"}, 2, "outside"},
      {{"env", "convert", kVenice, "--to", "torus", "-o", out}, 2, "torus"},
      {{"env", "convert", kVenice, "--to", "cube", "-o", (dir / "out.jpg")}, 2, "extension"},
      {{"env", "filter", kVenice, "--filter", "blur", "-o", out}, 2, "blur"},
      {{"env", "convert", kVenice, "--to", "latlong", "--size", "9000", "-o", out},
       2,
       "16384 a side"},
      {{"env", "convert", kVenice, "--to", "cube", "--size", "5000", "-o", out},
       2,
       "--layout faces"},
      {{"env", "filter", kVenice, "--filter", "irradiance", "--levels", "2", "-o", out},
       2,
       "one level"},
      {{"env", "filter", kVenice, "--filter", "phong", "--size", "4", "--levels", "5", "-o", out},
       2,
       "levels"},
      {{"env", "convert", faces + "x", "--to", "latlong", "-o", out}, 1, "no such file"},
      {{"env", "convert", faces, "--to", "latlong", "-o", out}, 2, "empty file name"},
      {{"env", "convert", (dir / "missing.hdr"), "--to", "cube", "-o", out}, 1, "no such file"},
      {{"env", "convert", (dir / "odd.exr"), "--to", "cube", "-o", out}, 1, "fits no layout"},
      {{"env", "convert",
        (dir / "rect.exr") + "," + (dir / "sq8.exr") + "," + (dir / "sq8.exr") + "," +
            (dir / "sq8.exr") + "," + (dir / "sq8.exr") + "," + (dir / "sq8.exr"),
        "--to", "latlong", "-o", out},
       1,
       "square"},
      {{"env", "convert",
        (dir / "sq8.exr") + "," + (dir / "sq4.exr") + "," + (dir / "sq8.exr") + "," +
            (dir / "sq8.exr") + "," + (dir / "sq8.exr") + "," + (dir / "sq8.exr"),
        "--to", "latlong", "-o", out},
       1,
       "4x4"},
      {{"env", "convert", kVenice, "--to", "cube", "--layout", "faces", "-o",
        (dir / "nodir/x.exr")},
       1,
       "no such directory"},
  };
  for (const Case& c : cases) {
    const auto r = runTessera(c.args);
    std::string line;
    for (const auto& a : c.args) line += a + " ";
    EXPECT_EQ(r.status, c.status) << line << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << line << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << line;
  }
  // Nothing else was written: only the inputs are in the folder.
  EXPECT_EQ(filesIn(dir.path), (std::vector<std::string>{"odd.exr", "rect.exr", "small-latlong.exr",
                                                         "sq4.exr", "sq8.exr"}));
}

TEST(EnvTool, RenderReadsEveryMappingWithEnvFrom) {
  // The same environment as a lat-long image and as a paraboloid pair (2:1 too, so --env-from
  // must say which): the two renders' backgrounds agree; read as lat-long, the pair does not.
  TempDir dir;
  const std::string latlong = dir / "v-latlong.exr", pair = dir / "v-paraboloid.exr";
  const std::string sphere = dir / "v-sphere.exr";
  ASSERT_EQ(
      runTessera({"env", "convert", kVenice, "--to", "latlong", "--size", "128", "-o", latlong})
          .status,
      0);
  ASSERT_EQ(
      runTessera({"env", "convert", kVenice, "--to", "paraboloid", "--size", "128", "-o", pair})
          .status,
      0);
  ASSERT_EQ(runTessera({"env", "convert", kVenice, "--to", "sphere", "--size", "256", "-o", sphere})
                .status,
            0);
  const std::string scene = std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/UvSphere.gltf";
  auto render = [&](const std::string& env, std::vector<std::string> extra,
                    const std::string& out) {
    std::vector<std::string> args = {
        "render", scene,       "--technique",        "lit",     "--size", "96x64", "--env",
        env,      "--look-at", "0,0,-4,0,0,0,0,1,0", "--quiet", "-o",     out};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = runTessera(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return Texture2D::load(out, false, false);
  };
  auto meanDifference = [](const Texture2D& a, const Texture2D& b) {
    double sum = 0.0;
    for (int y = 0; y < a.height(); ++y)
      for (int x = 0; x < a.width(); ++x)
        for (int k = 0; k < 3; ++k) sum += std::abs(a.texel(0, x, y)[k] - b.texel(0, x, y)[k]);
    return sum / (3.0 * a.width() * a.height());
  };
  const Texture2D ref = render(latlong, {}, dir / "ref.png");
  const Texture2D asPair = render(pair, {"--env-from", "paraboloid"}, dir / "pair.png");
  const Texture2D asSphere = render(sphere, {}, dir / "sphere.png");  // 1:1 is a sphere map
  const Texture2D wrong = render(pair, {}, dir / "wrong.png");        // read as lat-long
  const double dPair = meanDifference(ref, asPair), dSphere = meanDifference(ref, asSphere);
  const double dWrong = meanDifference(ref, wrong);
  std::printf(
      "mean difference from the lat-long render: paraboloid %.4f, sphere %.4f, the pair read as "
      "lat-long %.4f\n",
      dPair, dSphere, dWrong);
  EXPECT_LT(dPair, 0.01);
  // The sphere map's rim (-Z, behind the camera) still reaches the image in the reflections of the
  // sphere's silhouette.
  EXPECT_LT(dSphere, 0.02);
  EXPECT_GT(dWrong, 0.05);
  const auto bad =
      runTessera({"render", scene, "--env", pair, "--env-from", "torus", "-o", dir / "x.png"});
  EXPECT_EQ(bad.status, 2);
}
