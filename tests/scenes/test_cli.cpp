// Tests of the `tessera` command-line tool, run as a process (its path comes from CMake): exit
// status 2 for bad arguments and 1 for failures, each with a message that names the file and the
// element; never a partial output file; --repeat's JSON line; scene files; `tessera defaults`;
// `tessera bake`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/image_io.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/bake.h"

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kModels = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets/models";
const std::string kBox = kModels + "/BoxTextured/BoxTextured.gltf";
const std::string kVenice = std::string(TESSERA_SOURCE_DIR) +
                            "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";

using tessera::test::quote;
using tessera::test::readText;
using tessera::test::Result;
using tessera::test::runAll;
using tessera::test::runTessera;
using tessera::test::TempDir;
#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

/// The image at `path` decoded (width, height, channels), through the loader's decoder.
tessera::scene::Image readImage(const std::string& path) {
  const std::string bytes = readText(path);
  return tessera::scene::decodeImage(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(),
                                     path, size_t(1) << 26);
}

}  // namespace

TEST(cli, BadArgumentsExit2WithAMessageAndNoFile) {
  // One of each kind (every process start costs ~0.4 s of loading OpenImageIO's libraries).
  TempDir dir;
  const std::string out = dir / "out.png";
  struct Case {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{"render"}, "no SCENE"},
      {{"frobnicate"}, "unknown command"},
      {{"render", kBox, "-o", out, "--bogus"}, "--bogus"},
      {{"render", kBox, "-o", out, "--size", "0x5"}, "--size"},
      {{"render", kBox, "-o", out, "--size"}, "--size needs a value"},
      {{"render", kBox, "-o", out, "--view", "albedo"}, "--view"},
      {{"render", kBox, "-o", out, "--convention", "d3d"}, "--convention"},
      {{"render", kBox, "-o", out, "--look-at", "1,2,3"}, "--look-at"},
      {{"render", kBox, "-o", out, "--near", "2", "--far", "1"}, "--near"},
      {{"render", kBox, "-o", dir / "out.jpg"}, "unsupported extension"},
      {{"render", kBox, "-o", out, "--technique", "raytrace"}, "raytrace"},
      {{"render", kBox, "-o", out, "--param", "roughness=1"}, "lit's parameters: light"},
      {{"render", kBox, "-o", out, "--param", "ambient=1.5"}, "ambient: must be between 0 and 1"},
      {{"render", kBox, "-o", out, "--param", "light=0,0,0"}, "must not be zero"},
      {{"techniques", "raytrace"}, "unknown technique 'raytrace' (available: lit"},
      {{"techniques", "--glsl"}, "which technique"},
      {{"render", kBox, "-o", out, "--camera", "3"}, "--camera 3"},  // BoxTextured has none
      // --env: a malformed argument (not one name or six), and parameters that do not apply.
      {{"render", kBox, "-o", out, "--env", "a.hdr,b.hdr,c.hdr,d.hdr,e.hdr"}, "got 5 names"},
      {{"render", kBox, "-o", out, "--env", "px,nx,,ny,pz,nz"}, "is empty"},
      {{"render", kBox, "-o", out, "--env", ""}, "--env"},
      {{"render", kBox, "-o", out, "--env", kVenice, "--technique", "lit", "--param",
        "ambient=0.2"},
       "not used with an environment"},
  };
  std::vector<std::vector<std::string>> all;
  for (const Case& c : cases) all.push_back(c.args);
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < all.size(); ++i) {
    const Case& c = cases[i];
    const Result& r = results[i];
    std::string line;
    for (const std::string& a : c.args) line += " " + a;
    EXPECT_EQ(r.status, 2) << line << "\n" << r.err;
    EXPECT_CONTAINS(r.err, c.message);
    EXPECT_TRUE(r.out.empty()) << line;
    EXPECT_TRUE(dir.files().empty()) << line << ": left a file behind";
  }
}

// `tessera techniques`: every registered technique with its parameters, and the GLSL twin.
TEST(cli, TechniquesListsTechniquesAndPrintsTheirGlsl) {
  const Result list = runTessera({"techniques"});
  EXPECT_EQ(list.status, 0) << list.err;
  EXPECT_CONTAINS(list.out, "lit\n");
  EXPECT_CONTAINS(list.out, "light=x,y,z");
  EXPECT_CONTAINS(list.out, "default -0.4,0.6,0.7");
  EXPECT_CONTAINS(list.out, "ambient=v");
  EXPECT_CONTAINS(list.out, "number 0..1, default 0.15");
  const Result glsl = runTessera({"techniques", "lit", "--glsl"});
  EXPECT_EQ(glsl.status, 0) << glsl.err;
  EXPECT_CONTAINS(glsl.out, "#version 330 core");
  EXPECT_CONTAINS(glsl.out, "vec3 perturbNormal(");  // shaderlib.glsl, included
  EXPECT_CONTAINS(glsl.out, "fragColor = vec4(c + e, alpha);");
}

TEST(cli, MissingAndCorruptFilesExit1NamingTheFile) {
  TempDir dir;
  const std::string out = dir / "out.png";
  const std::string glb =
      readText(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  // An accessor running past its buffer view: the message names the accessor.
  const json past = {
      {"asset", {{"version", "2.0"}}},
      {"buffers",
       {{{"byteLength", 36},
         {"uri", "data:application/octet-stream;base64," + std::string(48, 'A')}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5126}, {"count", 5000}, {"type", "VEC3"}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"scenes", {{{"nodes", {0}}}}}};
  struct Case {
    std::string file;
    const char* element;
  } cases[] = {
      {dir / "nowhere.gltf", ""},                       // missing
      {dir.write("cut.glb", glb.substr(0, 5000)), ""},  // truncated GLB
      {dir.write("junk.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": ["),
       ""},  // corrupt JSON
      {dir.write("past.gltf", past.dump()), "accessor 0"},
      {dir.write("cycle.gltf", R"({"asset": {"version": "2.0"},
          "nodes": [{"children": [1]}, {"children": [0]}], "scenes": [{"nodes": [0]}]})"),
       "node"},
  };
  std::vector<std::vector<std::string>> all;
  for (const Case& c : cases) all.push_back({"render", c.file, "-o", out});
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(results[i].status, 1) << cases[i].file << ": " << results[i].err;
    EXPECT_CONTAINS(results[i].err, cases[i].file);
    EXPECT_CONTAINS(results[i].err, cases[i].element);
  }
  std::vector<std::string> left = dir.files();
  std::erase_if(left, [](const std::string& f) { return f.find("out") == std::string::npos; });
  EXPECT_TRUE(left.empty()) << "an output (or temporary) file was left: " << left.front();
}

TEST(cli, OutputIntoAMissingFolderFailsWithoutWriting) {
  TempDir dir;
  const Result r = runTessera({"render", kBox, "-o", dir / "no/such/folder/out.png"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_CONTAINS(r.err, "no/such/folder");
  EXPECT_TRUE(dir.files().empty());
  // A folder where the file should go.
  fs::create_directory(dir.path / "taken.png");
  const Result t = runTessera({"render", kBox, "-o", dir / "taken.png"});
  EXPECT_EQ(t.status, 1) << t.err;
  EXPECT_CONTAINS(t.err, "taken.png");
  EXPECT_EQ(dir.files().size(), 1u);
}

TEST(cli, RepeatPrintsOneJsonLine) {
  TempDir dir;
  const Result r = runTessera({"render", kBox, "--size", "64x48", "--repeat", "3", "--threads", "2",
                               "-o", dir / "box.png", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << "--quiet: " << r.err;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.back(), '\n');
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "exactly one line: " << r.out;
  const json j = json::parse(r.out);
  for (const char* key : {"ms_per_frame", "ms_median", "triangles", "w", "h", "threads"})
    EXPECT_TRUE(j.contains(key) && j[key].is_number()) << key;
  EXPECT_EQ(j["w"], 64);
  EXPECT_EQ(j["h"], 48);
  EXPECT_EQ(j["threads"], 2);
  EXPECT_EQ(j["triangles"], 12) << "BoxTextured: 12 triangles";
  EXPECT_EQ(j["frames"], 3);
  EXPECT_GT(j["ms_per_frame"].get<double>(), 0.0);
  EXPECT_TRUE(fs::exists(dir / "box.png"));
}

TEST(cli, TheFramesRenderPassGivesTheBytesOfDrawingEachDrawInTurn) {
  // Default scenes that take the pass through its paths: glTF materials with a blended one and a
  // doubleSided one, an environment's background and pre-filtered maps, the tessellation stage
  // with displacement, a ray-marching technique, GL's window rows, float output. `--per-draw`
  // draws each draw straight into the targets (the render before the pass). (Dynamic cubes: the
  // DynamicCube tests, whose frames are passes.)
  TempDir dir;
  const std::string defaults = std::string(TESSERA_SOURCE_DIR) + "/scenes/defaults/";
  struct Case {
    std::string scene;
    std::vector<std::string> extra;
  };
  const std::vector<Case> cases = {
      {"flighthelmet.json", {}},
      {"flighthelmet.json", {"--convention", "gl", "--linear"}},
      {"flighthelmet-venice.json", {}},
      {"uvsphere-cobblestones.json", {}},
      {"uvsphere-relief.json", {}},
      {"normaltangentmirror-emnm.json", {"--view", "depth"}},
      {"plane-relief-prewarp.json", {}},  // a texture made per draw (RenderPass::keep)
      {"flighthelmet-overdraw.json", {}},  // additive blending, no depth test
      {"boxtextured.json", {"--view", "lod"}},
      {"flighthelmet.json", {"--view", "primitive", "--convention", "gl"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.scene);
    std::vector<std::string> args = {"render", defaults + c.scene, "--size", "97x61", "--quiet"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    std::vector<std::string> pass = args, perDraw = args;
    pass.insert(pass.end(), {"-o", dir / "pass.exr"});
    perDraw.insert(perDraw.end(), {"--per-draw", "-o", dir / "draws.exr"});
    const Result a = runTessera(pass), b = runTessera(perDraw);
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    const tessera::scene::Image ia = readImage(dir / "pass.exr"), ib = readImage(dir / "draws.exr");
    ASSERT_EQ(ia.data.size(), ib.data.size());
    EXPECT_TRUE(ia.data == ib.data) << "the images differ";
    EXPECT_TRUE(std::any_of(ia.data.begin(), ia.data.end(), [](uint8_t v) { return v != 0; }));
  }
}

TEST(cli, ProgressAndNotesOnlyOnStderr) {
  TempDir dir;
  const Result r = runTessera({"render", kBox, "--size", "32x32", "-o", dir / "a.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "stdout carries results only";
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << "no progress bar when stderr is not a terminal";
  EXPECT_CONTAINS(r.err, "wrote");
  const Result q = runTessera({"render", kBox, "--size", "32x32", "-o", dir / "b.png", "--quiet"});
  ASSERT_EQ(q.status, 0);
  EXPECT_TRUE(q.err.empty()) << q.err;
}

TEST(cli, OutputFormatsByExtension) {
  TempDir dir;
  const std::vector<std::string> names = {"v.png", "v.exr", "v.hdr", "lit.exr", "lit.hdr"};
  std::vector<std::vector<std::string>> all;
  for (const std::string& name : names) {
    all.push_back({"render", kBox, "--size", "40x30", "-o", dir / name, "--quiet"});
    if (name[0] == 'v') all.back().insert(all.back().end(), {"--view", "uv"});
  }
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    ASSERT_EQ(results[i].status, 0) << name << ": " << results[i].err;
    const tessera::scene::Image im = readImage(dir / name);
    EXPECT_EQ(im.width, 40) << name;
    EXPECT_EQ(im.height, 30) << name;
    const bool isFloat = name.find(".png") == std::string::npos;
    EXPECT_EQ(im.type == tessera::scene::Image::Type::f32, isFloat) << name;
  }
}

TEST(cli, SceneFileRendersAndTheCommandLineWins) {
  TempDir dir;
  const std::string scene =
      dir.write("box.json", json{{"description", "a test"},
                                 {"gltf", kBox},  // absolute: used as is
                                 {"size", "80x60"},
                                 {"view", "basecolor"},
                                 {"look-at", {1.6, 1.3, 2.2, 0, 0, 0, 0, 1, 0}},
                                 {"fov", 40},
                                 {"params", {{"ambient", 0.3}}}}
                                .dump());
  Result r = runTessera({"render", scene, "-o", dir / "a.png", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  tessera::scene::Image im = readImage(dir / "a.png");
  EXPECT_EQ(im.width, 80);
  EXPECT_EQ(im.height, 60);
  r = runTessera({"render", scene, "-o", dir / "b.png", "--size", "40x20", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  im = readImage(dir / "b.png");
  EXPECT_EQ(im.width, 40);
  EXPECT_EQ(im.height, 20);
  // Relative glTF paths are relative to the scene file.
  const std::string rel = fs::relative(kBox, dir.path).string();
  const std::string relScene = dir.write("rel.json", json{{"gltf", rel}, {"size", "16x16"}}.dump());
  r = runTessera({"render", relScene, "-o", dir / "c.png", "--quiet"});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(cli, BadSceneFilesExit1NamingFileAndKey) {
  TempDir dir;
  const std::string out = dir / "out.png";
  struct Case {
    std::string text;
    const char* message;
  } cases[] = {
      {json{{"gltf", kBox}, {"colour", "red"}}.dump(), "\"colour\": unknown key"},
      {json{{"gltf", kBox}, {"size", "huge"}}.dump(), "\"size\""},
      {json{{"gltf", kBox}, {"look-at", 3}}.dump(), "\"look-at\""},
      {json{{"gltf", kBox}, {"linear", "yes"}}.dump(), "\"linear\""},
      {json{{"size", "10x10"}}.dump(), "no \"gltf\""},
      {"{ not json", "not valid JSON"},
      {"[1, 2]", "JSON object"},
  };
  std::vector<std::vector<std::string>> all;
  std::vector<std::string> files;
  for (const Case& c : cases) {
    files.push_back(dir.write("scene" + std::to_string(files.size()) + ".json", c.text));
    all.push_back({"render", files.back(), "-o", out});
  }
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < all.size(); ++i) {
    const Result& r = results[i];
    EXPECT_EQ(r.status, 1) << cases[i].text << "\n" << r.err;
    EXPECT_CONTAINS(r.err, files[i]);
    EXPECT_CONTAINS(r.err, cases[i].message);
  }
  EXPECT_FALSE(fs::exists(out));
  const Result missing = runTessera({"render", dir / "absent.json", "-o", out});
  EXPECT_EQ(missing.status, 1);
  EXPECT_CONTAINS(missing.err, dir / "absent.json");
}

TEST(cli, DefaultsWritesOneImagePerSceneFile) {
  // A small set of our own (fast), then the real default set.
  TempDir scenes, out;
  scenes.write("a.json", json{{"gltf", kBox}, {"size", "32x24"}}.dump());
  scenes.write(
      "b.json",
      json{{"gltf", kBox}, {"size", "24x24"}, {"view", "uv"}, {"output", "bee.png"}}.dump());
  Result r = runTessera({"defaults", "--scenes", scenes.path.string(), "--out", out.path.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "a.png"));
  EXPECT_TRUE(fs::exists(out / "bee.png"));
  EXPECT_EQ(out.files().size(), 2u);
  EXPECT_CONTAINS(r.out, "a.png");
  EXPECT_CONTAINS(r.out, " ms");

  TempDir all;
  r = runTessera({"defaults", "--out", all.path.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  size_t sceneFiles = 0;
  for (const auto& e : fs::directory_iterator(std::string(TESSERA_SOURCE_DIR) + "/scenes/defaults"))
    sceneFiles += e.path().extension() == ".json";
  EXPECT_EQ(all.files().size(), sceneFiles) << r.out;
  EXPECT_CONTAINS(r.out, all.path.string());
}

namespace {

/// Writes a w x h RGBA8 PNG of one colour.
void writeFlatPng(const std::string& path, int w, int h, glm::u8vec4 c) {
  tessera::ColorTarget img(w, h, tessera::Format::rgba8Unorm);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) std::memcpy(img.row(y) + size_t(x) * 4, &c, 4);
  tessera::writeImage(img, path);
}

}  // namespace

TEST(cli, EnvironmentFilesThatCannotBeUsedExit1NamingTheFile) {
  TempDir dir;
  const std::string out = dir / "out.png";
  writeFlatPng(dir / "oblong.png", 50, 30, {10, 20, 30, 255});  // 5:3: no layout has it
  std::string faces;
  for (int f = 0; f < 6; ++f) {
    std::string leaf = "f";  // built piecewise: GCC 12 misreports "f" + string (-Wrestrict)
    leaf += std::to_string(f);
    leaf += ".png";
    const std::string name = dir / leaf;
    if (f != 4) writeFlatPng(name, 8, 8, {255, 255, 255, 255});  // f4.png is missing
    if (f) faces += ',';
    faces += name;
  }
  const std::string badScene =
      dir.write("bad.json", json{{"gltf", kBox}, {"env", "a.hdr,b.hdr,c.hdr"}}.dump());
  struct Case {
    std::vector<std::string> args;
    std::string file, message;
  } cases[] = {
      {{"render", kBox, "-o", out, "--env", dir / "missing.hdr"}, dir / "missing.hdr", "cannot"},
      {{"render", kBox, "-o", out, "--env", dir / "oblong.png"},
       dir / "oblong.png",
       "fits no layout"},
      {{"render", kBox, "-o", out, "--env", faces}, dir / "f4.png", "cannot"},
      {{"render", badScene, "-o", out}, badScene, "\"env\""},
  };
  std::vector<std::vector<std::string>> all;
  for (const Case& c : cases) all.push_back(c.args);
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(results[i].status, 1) << cases[i].file << ": " << results[i].err;
    EXPECT_CONTAINS(results[i].err, cases[i].file);
    EXPECT_CONTAINS(results[i].err, cases[i].message);
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(cli, EnvironmentIsTheBackgroundAndSceneFilesNameItRelatively) {
  // Six faces of one colour (code 200, 100, 50): the background shows it (sRGB-decoded, then
  // encoded again for the PNG), in a scene file naming the faces relative to itself both as a
  // comma-separated string and as an array; and the shipped HDR through --env.
  TempDir dir;
  fs::create_directory(dir.path / "sky");
  std::vector<std::string> names;
  for (const char* n : {"px", "nx", "py", "ny", "pz", "nz"}) {
    writeFlatPng(dir / ("sky/" + std::string(n) + ".png"), 8, 8, {200, 100, 50, 255});
    names.push_back(std::string("sky/") + n + ".png");
  }
  std::string joined;
  for (const std::string& n : names) {
    if (!joined.empty()) joined += ',';
    joined += n;
  }
  const std::string a =
      dir.write("a.json", json{{"gltf", kBox}, {"size", "40x30"}, {"env", joined}}.dump());
  const std::string b =
      dir.write("b.json", json{{"gltf", kBox}, {"size", "40x30"}, {"env", names}}.dump());
  const std::vector<Result> results = runAll(
      {{"render", a, "-o", dir / "a.png", "--quiet"},
       {"render", b, "-o", dir / "b.png", "--quiet"},
       {"render", kBox, "--size", "48x32", "--env", kVenice, "-o", dir / "c.exr", "--quiet"}});
  for (const Result& r : results) EXPECT_EQ(r.status, 0) << r.err;
  for (const char* name : {"a.png", "b.png"}) {
    const tessera::scene::Image im = readImage(dir / name);
    ASSERT_EQ(im.width, 40) << name;
    ASSERT_EQ(im.type, tessera::scene::Image::Type::u8);
    const uint8_t* corner = im.data.data();  // pixel (0, 0): background
    EXPECT_EQ(int(corner[0]), 200) << name;
    EXPECT_EQ(int(corner[1]), 100) << name;
    EXPECT_EQ(int(corner[2]), 50) << name;
  }
  // The HDR environment's sky above the box: bright blue-ish, linear floats (EXR).
  const tessera::scene::Image hdr = readImage(dir / "c.exr");
  ASSERT_EQ(hdr.type, tessera::scene::Image::Type::f32);
  float top[4];
  std::memcpy(top, hdr.data.data() + size_t(24) * size_t(hdr.channels) * 4, sizeof top);
  EXPECT_GT(top[2], 0.2f) << "blue of the sky at the top centre";
  EXPECT_GT(top[2], top[0]) << "the sky is blue";
}

// Tessellation and displacement from the command line (docs/tessellation.md). The triangle
// counts are hand-worked: uniform:N makes 4^N triangles of each; the GPU tessellator with every
// level 4 (equal spacing) makes 24 (an outer ring of 12 segments against an inner ring of 6, 18
// triangles, then 6 around the centre point); BoxTextured has 12 triangles.
TEST(cli, SubdivisionAndDisplacement) {
  TempDir dir;
  const std::string heights =
      std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/cobblestones.png";
  const std::string out = dir / "out.png";
  // Bad arguments: exit 2, nothing written.
  struct Case {
    std::vector<std::string> args;
    const char* message;
  } bad[] = {
      {{"--subdivide", "adaptive:0"}, "--subdivide adaptive:0"},
      {{"--subdivide", "gpu:3"}, "gpu:OUTER,INNER"},
      {{"--subdivide", "gpu:3,2,weird"}, "spacing 'weird'"},
      {{"--subdivide", "gpu:65,2"}, "'65' is not a number in [1.0, 64.0]"},
      {{"--subdivide", "uniform:1.5"}, "N must be an integer"},
      {{"--subdivide", "loop"}, "expected off, adaptive:PX, uniform:N"},
      {{"--subdivide-max-depth", "17"}, "--subdivide-max-depth"},
      {{"--displace-scale", "x"}, "--displace-scale"},
  };
  std::vector<std::vector<std::string>> all;
  for (const Case& c : bad) {
    std::vector<std::string> args = {"render", kBox, "-o", out};
    args.insert(args.end(), c.args.begin(), c.args.end());
    all.push_back(args);
  }
  // Height maps that cannot be read: exit 1, naming the file.
  const std::string junk = dir.write("junk.png", "not a png at all");
  all.push_back({"render", kBox, "-o", out, "--displace", dir / "nowhere.png"});
  all.push_back({"render", kBox, "-o", out, "--displace", junk});
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < std::size(bad); ++i) {
    EXPECT_EQ(results[i].status, 2) << bad[i].message << ": " << results[i].err;
    EXPECT_CONTAINS(results[i].err, bad[i].message);
  }
  for (size_t i = std::size(bad); i < all.size(); ++i) {
    EXPECT_EQ(results[i].status, 1) << results[i].err;
    EXPECT_CONTAINS(results[i].err, all[i].back());
  }
  EXPECT_FALSE(fs::exists(out));

  // The counts, the cap and its warning, the default with --displace.
  auto repeat = [&](std::vector<std::string> extra, const std::string& name) {
    std::vector<std::string> args = {"render", kBox,     "--size", "96x64", "--repeat",
                                     "1",      "--view", "normal", "-o",    dir / name};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const std::vector<Result> runs = runAll({
      repeat({"--subdivide", "uniform:2"}, "u2.png"),
      repeat({"--subdivide", "gpu:4,4,equal"}, "gpu.png"),
      repeat({"--subdivide", "uniform:4", "--subdivide-max-triangles", "100"}, "cap.png"),
      repeat({"--displace", heights}, "displaced.png"),
      repeat({}, "plain.png"),
  });
  for (const Result& r : runs) ASSERT_EQ(r.status, 0) << r.err;
  const json u2 = json::parse(runs[0].out), gpu = json::parse(runs[1].out),
             cap = json::parse(runs[2].out), disp = json::parse(runs[3].out),
             plain = json::parse(runs[4].out);
  EXPECT_EQ(u2["input_triangles"], 12);
  EXPECT_EQ(u2["triangles"], 12 * 16);
  EXPECT_EQ(u2["subdivide"], "uniform:2");
  EXPECT_EQ(gpu["triangles"], 12 * 24);
  EXPECT_EQ(cap["triangles"], 12 * 4) << "the last whole round under the cap: one split";
  EXPECT_CONTAINS(runs[2].err, "reached the tessellation cap of 100 triangles");
  EXPECT_TRUE(runs[0].err.find("cap") == std::string::npos) << runs[0].err;
  EXPECT_EQ(disp["subdivide"], "adaptive:4");
  EXPECT_GT(disp["triangles"].get<int>(), 1000);
  EXPECT_EQ(plain["triangles"], 12);
  EXPECT_EQ(plain["subdivide"], "off");
  EXPECT_GE(plain["tessellation_ms"].get<double>(), 0.0);
  EXPECT_NE(readText(dir / "displaced.png"), readText(dir / "plain.png"));
}

// --view wireframe is the normal view with white one-pixel edges over it: every pixel is either
// the normal view's or white (the normal view cannot be white: unit normals), and the subdivided
// box shows more edge pixels than the plain one.
TEST(cli, WireframeIsTheNormalViewWithWhiteEdges) {
  TempDir dir;
  auto args = [&](const std::string& view, const std::string& sub, const std::string& name) {
    return std::vector<std::string>{"render", kBox,          "--size", "128x96", "--view",
                                    view,     "--subdivide", sub,      "-o",     dir / name};
  };
  const std::vector<Result> r =
      runAll({args("normal", "uniform:2", "n.png"), args("wireframe", "uniform:2", "w.png"),
              args("wireframe", "off", "w0.png")});
  for (const Result& x : r) ASSERT_EQ(x.status, 0) << x.err;
  const tessera::scene::Image n = readImage(dir / "n.png"), w = readImage(dir / "w.png"),
                              w0 = readImage(dir / "w0.png");
  ASSERT_EQ(n.data.size(), w.data.size());
  const int c = n.channels;
  auto white = [&](const tessera::scene::Image& im, size_t p) {
    return im.data[p * size_t(c)] == 255 && im.data[p * size_t(c) + 1] == 255 &&
           im.data[p * size_t(c) + 2] == 255;
  };
  size_t edges = 0, edges0 = 0, others = 0;
  for (size_t p = 0; p < size_t(n.width) * size_t(n.height); ++p) {
    EXPECT_FALSE(white(n, p));
    if (white(w, p)) {
      ++edges;
    } else {
      others += std::memcmp(&n.data[p * size_t(c)], &w.data[p * size_t(c)], size_t(c)) != 0;
    }
    edges0 += white(w0, p);
  }
  EXPECT_EQ(others, 0u) << "pixels off the edges must be the normal view's";
  EXPECT_GT(edges0, 50u);
  EXPECT_GT(edges, 2 * edges0);
}

// The surface-detail techniques from the command line: their parameters checked (exit 2), their
// height map read (exit 1 naming the file), a surface that cannot carry a height field refused
// by name, and their own --view uv and --view depth (the point shaded, not the one rasterized).
TEST(cli, SurfaceDetailTechniques) {
  TempDir dir;
  const std::string sphere = std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/UvSphere.gltf";
  const std::string heights =
      std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/cobblestones.png";
  const std::string out = dir / "out.png";
  // A triangle with positions and normals and no TEXCOORD_0.
  const std::string noUv = dir.write(
      "no_uv.gltf",
      R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
      R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1}}]}],)"
      R"("buffers":[{"byteLength":72,"uri":"data:application/octet-stream;base64,)"
      R"(AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAAAAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/AAAAAAAAAAAAAIA/"}],)"
      R"("bufferViews":[{"buffer":0,"byteLength":72}],)"
      R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",)"
      R"("min":[-1,-1,0],"max":[1,1,0]},{"bufferView":0,"byteOffset":36,"componentType":5126,)"
      R"("count":3,"type":"VEC3"}]})");
  auto relief = [&](std::vector<std::string> extra) {
    std::vector<std::string> args = {"render",      sphere,   "--size", "64x48",
                                     "--technique", "relief", "-o",     out};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  const std::string h = "height=" + heights;
  const std::vector<Result> bad = runAll({
      relief({}),
      relief({"--param", h, "--param", "steps=0"}),
      relief({"--param", h, "--param", "steps=-3"}),
      relief({"--param", h, "--param", "depth=-1"}),
      relief({"--param", h, "--param", "refine=1000"}),
      relief({"--param", "height=" + (dir / "nowhere.png")}),
      {"render", noUv, "--technique", "pom", "--param", h, "-o", out},
      relief({"--param", h, "--technique", "relief-prewarp"}),
  });
  const char* messages[] = {"needs --param height=PATH",
                            "steps: must be an integer in 1..1024",
                            "steps: must be an integer",
                            "depth: must be between 0 and",
                            "refine: must be an integer",
                            "nowhere.png",
                            "TEXCOORD_0",
                            "needs a planar surface"};
  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_EQ(bad[i].status, i < 5 ? 2 : 1) << messages[i] << ": " << bad[i].err;
    EXPECT_CONTAINS(bad[i].err, messages[i]);
  }
  EXPECT_FALSE(fs::exists(out));

  // Depth 0 is flat: the technique's uv view is the plain one, byte for byte; with depth the
  // point shaded moves, in the uv view and the depth view (relief corrects the depth).
  auto view = [&](const std::string& technique, const std::string& v, const std::string& depth,
                  const std::string& name) {
    std::vector<std::string> a = {"render", sphere, "--size", "96x64", "-o", dir / name, "--quiet"};
    if (v != "shaded") a.insert(a.end(), {"--view", v});
    if (!technique.empty()) {
      for (const std::string& x : {std::string("--technique"), technique, std::string("--param"), h,
                                   std::string("--param"), "depth=" + depth})
        a.push_back(x);
    }
    return a;
  };
  const std::vector<Result> runs = runAll({
      view("", "uv", "", "plain_uv.png"),
      view("relief", "uv", "0", "flat_uv.png"),
      view("relief", "uv", "0.05", "relief_uv.png"),
      view("", "depth", "", "plain_depth.png"),
      view("relief", "depth", "0.05", "relief_depth.png"),
      view("relief", "shaded", "0.05", "relief.png"),
      view("parallax", "shaded", "0.05", "parallax.png"),
  });
  for (const Result& r : runs) ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(readText(dir / "flat_uv.png") == readText(dir / "plain_uv.png"));
  EXPECT_TRUE(readText(dir / "relief_uv.png") != readText(dir / "plain_uv.png"));
  EXPECT_TRUE(readText(dir / "relief_depth.png") != readText(dir / "plain_depth.png"));
  EXPECT_TRUE(readText(dir / "relief.png") != readText(dir / "parallax.png"));
}

// `tessera bake`: each kind of map written in its format and equal to the library's bake, the
// time on stdout, a note for a height map that is not grey, and bad arguments (exit 2) or files
// (exit 1) leaving nothing behind.
TEST(cli, BakeWritesMapsAndRefusesBadInput) {
  namespace bake = tessera::techniques::bake;
  TempDir dir, bad;
  const std::string cobbles =
      std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/cobblestones.png";
  const std::string logo = kModels + "/BoxTextured/CesiumLogoFlat.png";
  const std::vector<Result> ok = runAll({
      {"bake", "cone", cobbles, "-o", dir / "c.exr", "--size", "64x64", "--time", "--threads", "2"},
      {"bake", "distance", cobbles, "-o", dir / "d.tsdf", "--size", "32x24x8"},
      {"bake", "normal", logo, "-o", dir / "n.png", "--size", "16x16", "--depth", "0.1"},
      {"bake", "relaxed-cone", cobbles, "-o", dir / "r.exr", "--size", "32x32", "--relief",
       "nearest"},
  });
  for (const Result& r : ok) EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_CONTAINS(ok[0].out, "bake cone 64x64: ");
  EXPECT_CONTAINS(ok[0].out, " s (2 threads)\n");
  EXPECT_TRUE(ok[1].out.empty()) << "no --time: nothing on stdout";
  EXPECT_CONTAINS(ok[2].err, "is not grey; its first (red) channel is the height");
  const bake::HeightField f = bake::heightField(tessera::Texture2D::load(cobbles, false, false));
  const bake::Map c = bake::loadMap(bake::MapKind::cone, dir / "c.exr");
  EXPECT_TRUE(c.data == bake::coneMap(bake::resample(f, 64, 64)).data);
  const bake::Volume d = bake::loadVolume(dir / "d.tsdf");
  EXPECT_TRUE(d.data == bake::distanceMap(bake::resample(f, 32, 24), 8).data);
  EXPECT_EQ(bake::loadMap(bake::MapKind::normal, dir / "n.png").width, 16);
  EXPECT_TRUE(bake::loadMap(bake::MapKind::relaxedCone, dir / "r.exr").data ==
              bake::relaxedConeMap(bake::resample(f, 32, 32), bake::Relief::nearest).data);
  EXPECT_EQ(dir.files().size(), 4u) << "no temporary files left";

  struct Case {
    std::vector<std::string> args;
    int status;
    const char* message;
  } cases[] = {
      {{"bake", "bumps", cobbles, "-o", bad / "x.exr"}, 2, "unknown map 'bumps'"},
      {{"bake", "cone", cobbles}, 2, "no output given"},
      {{"bake", "cone", cobbles, "-o", bad / "x.png"}, 2, "written as .exr"},
      {{"bake", "normal", cobbles, "-o", bad / "x.png", "--depth", "0"}, 2, "--depth"},
      {{"bake", "cone", cobbles, "-o", bad / "x.exr", "--depth", "1"}, 2, "unit-free"},
      {{"bake", "relaxed-cone", cobbles, "-o", bad / "x.exr", "--relief", "cubic"}, 2, "--relief"},
      {{"bake", "cone", cobbles, "-o", bad / "x.exr", "--relief", "linear"}, 2, "--relief"},
      {{"bake", "horizon", cobbles, "-o", bad / "x.exr", "--size", "0x8"}, 2, "--size"},
      {{"bake", "cone", cobbles, "-o", bad / "x.exr", "--size", "16385x8"}, 2, "--size"},
      {{"bake", "distance", cobbles, "-o", bad / "x.tsdf", "--size", "8192x8192x8"}, 2, "2^28"},
      {{"bake", "cone", bad / "none.png", "-o", bad / "x.exr"}, 1, "none.png"},
      {{"bake", "cone", cobbles, "-o", bad / "no/x.exr"}, 1, "does not exist"},
  };
  std::vector<std::vector<std::string>> all;
  for (const Case& k : cases) all.push_back(k.args);
  const std::vector<Result> results = runAll(all);
  for (size_t i = 0; i < all.size(); ++i) {
    std::string line;
    for (const std::string& a : cases[i].args) line += " " + a;
    EXPECT_EQ(results[i].status, cases[i].status) << line << "\n" << results[i].err;
    EXPECT_CONTAINS(results[i].err, cases[i].message);
  }
  EXPECT_TRUE(bad.files().empty()) << "a failed bake leaves no file";
}

// A baked map given to its technique (--param cone=PATH) draws what the technique bakes for itself
// from the same height map, byte for byte; a map of another size is refused naming both.
TEST(cli, BakedMapsFeedTheirTechniques) {
  TempDir dir;
  const std::string sphere = std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/UvSphere.gltf";
  const std::string heights =
      std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/cobblestones.png";
  const std::vector<Result> baked = runAll({
      {"bake", "cone", heights, "-o", dir / "cone.exr", "--quiet"},
      {"bake", "horizon", heights, "-o", dir / "horizon.exr", "--quiet"},
      {"bake", "distance", heights, "--size", "256x256x32", "-o", dir / "d.tsdf", "--quiet"},
      {"bake", "cone", heights, "--size", "64x64", "-o", dir / "small.exr", "--quiet"},
  });
  for (const Result& r : baked) ASSERT_EQ(r.status, 0) << r.err;
  auto render = [&](const std::string& technique, const std::string& name,
                    std::vector<std::string> extra) {
    std::vector<std::string> a = {"render",      sphere,     "--size",  "96x64",
                                  "--technique", technique,  "--param", "height=" + heights,
                                  "-o",          dir / name, "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const std::vector<Result> runs = runAll({
      render("cone", "cone_own.png", {}),
      render("cone", "cone_file.png", {"--param", "cone=" + (dir / "cone.exr")}),
      render("horizon", "horizon_own.png", {}),
      render("horizon", "horizon_file.png", {"--param", "horizon=" + (dir / "horizon.exr")}),
      render("sphere-trace", "st_own.png", {}),
      render("sphere-trace", "st_file.png", {"--param", "distance=" + (dir / "d.tsdf")}),
      render("cone", "bad.png", {"--param", "cone=" + (dir / "small.exr")}),
  });
  for (size_t i = 0; i + 1 < runs.size(); ++i) ASSERT_EQ(runs[i].status, 0) << runs[i].err;
  EXPECT_TRUE(readText(dir / "cone_own.png") == readText(dir / "cone_file.png"));
  EXPECT_TRUE(readText(dir / "horizon_own.png") == readText(dir / "horizon_file.png"));
  EXPECT_TRUE(readText(dir / "st_own.png") == readText(dir / "st_file.png"));
  EXPECT_EQ(runs.back().status, 2) << runs.back().err;
  EXPECT_CONTAINS(runs.back().err, "64x64");
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
}

TEST(cli, PixelPrintsTheHistoryAndWritesTheSameImage) {
  // --pixel writes the image an untraced render writes (the same bytes in the PNG), prints the
  // history on stdout (text, or JSON with --json), and refuses pixels outside the image.
  TempDir dir;
  const std::string plain = (dir / "plain.png"), traced = (dir / "traced.png"),
                    json1 = (dir / "json.png");
  const std::vector<std::string> common = {"render", kBox, "--size", "96x72", "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = common;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const std::vector<Result> r =
      runAll({with({"-o", plain}), with({"-o", traced, "--pixel", "48,36"}),
              with({"-o", json1, "--pixel", "48,36", "--json"})});
  ASSERT_EQ(r[0].status, 0) << r[0].err;
  ASSERT_EQ(r[1].status, 0) << r[1].err;
  ASSERT_EQ(r[2].status, 0) << r[2].err;
  EXPECT_TRUE(r[0].out.empty());
  EXPECT_EQ(readText(plain), readText(traced));
  EXPECT_EQ(readText(plain), readText(json1));
  EXPECT_NE(r[1].out.find("pixel (48, 36) of 96x72"), std::string::npos) << r[1].out;
  EXPECT_NE(r[1].out.find("written: primitive"), std::string::npos) << r[1].out;
  const json j = json::parse(r[2].out);
  EXPECT_EQ(j["pixel"], json({48, 36}));
  EXPECT_EQ(j["shading"], "technique lit");
  bool written = false;
  for (const json& e : j["history"]) written = written || e["outcome"] == "written";
  EXPECT_TRUE(written);

  for (const std::vector<std::string>& bad :
       {with({"--pixel", "96,0", "-o", (dir / "x.png")}),
        with({"--pixel", "1.5,2", "-o", (dir / "x.png")}),
        with({"--pixel", "3", "-o", (dir / "x.png")}), with({"--json", "-o", (dir / "x.png")}),
        with({"--pixel", "1,1", "--repeat", "2", "-o", (dir / "x.png")})}) {
    const Result b = runTessera(bad);
    EXPECT_EQ(b.status, 2) << bad[5] << " " << b.err;
    EXPECT_NE(b.err.find("--"), std::string::npos) << b.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}

TEST(cli, CompareReportsAgreementWithOpenGlAndExits0Or3) {
#if !TESSERA_HAVE_GLREF
  GTEST_SKIP() << "built with -DTESSERA_GLREF=OFF: tessera compare is not available";
#else
  TempDir dir;
  const std::vector<std::string> box = {"compare", kBox, "--size", "160x120", "--quiet"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = box;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const std::string heat = (dir / "heat.png");
  const std::vector<Result> r = runAll({
      with({"--view", "primitive"}),                 // 0: identical coverage
      with({"--view", "basecolor", "-o", heat}),     // 1: differs, tol 0
      with({"--view", "basecolor", "--tol", "12"}),  // 2: within 12/255
      with({"--view", "basecolor", "--tol", "1", "--min-match", "0.9", "--json"}),  // 3
      with({"--view", "overdraw"}),                      // 4: no GL counterpart
      with({"--view", "uv", "--convention", "vulkan"}),  // 5
      with({"--view", "uv", "--gl-device", "999"}),      // 6
      with({"--view", "uv", "--tol", "-1"}),             // 7
  });
  if (r[0].err.find("no OpenGL context") != std::string::npos)
    GTEST_SKIP() << "no OpenGL context through EGL: " << r[0].err;
  EXPECT_EQ(r[0].status, 0) << r[0].out << r[0].err;
  EXPECT_NE(r[0].out.find("identical        19200 of 19200 pixels (100.000%)"), std::string::npos)
      << r[0].out;
  EXPECT_NE(r[0].out.find("reference: llvmpipe"), std::string::npos) << r[0].out;
  EXPECT_EQ(r[1].status, 3) << r[1].out << r[1].err;
  EXPECT_NE(r[1].out.find("FAIL"), std::string::npos) << r[1].out;
  EXPECT_NE(r[1].out.find("worst pixels"), std::string::npos) << r[1].out;
  EXPECT_NE(r[1].out.find("heat map: " + heat), std::string::npos) << r[1].out;
  EXPECT_TRUE(fs::exists(heat));
  EXPECT_EQ(r[2].status, 0) << r[2].out << r[2].err;
  EXPECT_EQ(r[3].status, 0) << r[3].out << r[3].err;
  const json j = json::parse(r[3].out);
  EXPECT_EQ(j["shading"], "view basecolor");
  EXPECT_EQ(j["report"]["pixels"], 19200);
  EXPECT_GT(j["report"]["identical"].get<int>(), 15000);
  EXPECT_EQ(r[4].status, 2);
  EXPECT_NE(r[4].err.find("no GL counterpart for view overdraw"), std::string::npos) << r[4].err;
  EXPECT_EQ(r[5].status, 2);
  EXPECT_NE(r[5].err.find("GL convention"), std::string::npos) << r[5].err;
  EXPECT_EQ(r[6].status, 2);
  EXPECT_NE(r[6].err.find("--gl-device 999"), std::string::npos) << r[6].err;
  EXPECT_EQ(r[7].status, 2);
#endif
}
