// Tests of the glTF loader (tessera/scenes/scene.h).
//
// - Real models copied into scenes/assets (and DamagedHelmet / Duck from ../shared when present):
//   the expected numbers come from reading the files' JSON and .bin with other tools (Python,
//   oiiotool), not from the loader.
// - A handmade glTF that exercises every conversion: strips, fans, u8 indices, normalized
//   texcoords and colours, sparse accessors, TRS and matrix nodes, a mirrored node, cameras,
//   KHR_texture_transform, KHR_materials_emissive_strength, image precision.
// - Hostile inputs: each must give a LoadError naming the file and the element, fast.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "tessera/scenes/image_io.h"
#include "tessera/scenes/scene.h"

// LeakSanitizer (the CI's ASan build runs with detect_leaks=1): OpenImageIO 2.4's PNG reader leaks
// one std::string (~31 bytes) each time libpng longjmps out of a corrupt PNG, and the hostile-image
// tests feed it such PNGs. Reproduced without tessera (ImageInput::open of a truncated PNG). This
// hook is what LSan reads at start-up; without a sanitizer it is never called.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOpenImageIO.so\n"; }

using namespace tessera::scene;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kModels = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets/models";
const std::string kShared = std::string(TESSERA_SHARED_DIR) + "/assets/models";

// 2x2 RGBA8 PNG: top row red (255,0,0,255), green (0,255,0,128); bottom row blue (0,0,255,255),
// white with alpha 0 (255,255,255,0). Made with Python's zlib.
const char* kRgbaPngBase64 =
    "iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAYAAABytg0kAAAAFUlEQVR4nGP4z8DwHwgbGIA0CDAAAEPTCHnJFRwPAAAAAE"
    "lFTkSuQmCC";
// 2x1 16-bit grey PNG with the values 1 and 65534.
const char* kGray16PngBase64 =
    "iVBORw0KGgoAAAANSUhEUgAAAAIAAAABEAAAAACB2fwVAAAADUlEQVR4nGNgYPz/DwADBAH/"
    "ZWZ7fQAAAABJRU5ErkJggg==";

std::string base64(const std::vector<uint8_t>& d) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  size_t i = 0;
  for (; i + 2 < d.size(); i += 3) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8 | d[i + 2];
    s += a[v >> 18];
    s += a[(v >> 12) & 63];
    s += a[(v >> 6) & 63];
    s += a[v & 63];
  }
  if (i + 1 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16;
    s += a[v >> 18];
    s += a[(v >> 12) & 63];
    s += "==";
  } else if (i + 2 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8;
    s += a[v >> 18];
    s += a[(v >> 12) & 63];
    s += a[(v >> 6) & 63];
    s += '=';
  }
  return s;
}

std::vector<uint8_t> unbase64(const std::string& s) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    int v;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else
      break;
    acc = acc << 6 | uint32_t(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(uint8_t(acc >> bits));
    }
  }
  return out;
}

/// Little-endian binary buffer builder.
struct Bin {
  std::vector<uint8_t> b;
  void u8(uint8_t v) { b.push_back(v); }
  void u16(uint16_t v) {
    b.push_back(uint8_t(v));
    b.push_back(uint8_t(v >> 8));
  }
  void u32(uint32_t v) {
    for (int k = 0; k < 4; ++k) b.push_back(uint8_t(v >> (8 * k)));
  }
  void f32(float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    u32(v);
  }
  void vec3(float x, float y, float z) {
    f32(x);
    f32(y);
    f32(z);
  }
  void align4() {
    while (b.size() % 4) b.push_back(0);
  }
  std::string uri() const { return "data:application/octet-stream;base64," + base64(b); }
};

/// A fresh directory, removed afterwards.
using tessera::test::TempDir;

std::vector<uint8_t> readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)),
                              std::istreambuf_iterator<char>());
}

json readJson(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

/// The LoadError message loading `path` gives; a test failure if it loads or throws anything else.
/// (That it fails fast is CTest's 60 s timeout on the gltfHostile tests, not a clock in here.)
std::string loadError(const std::string& path, const LoadOptions& opt = {}) {
  std::string msg;
  try {
    loadGltf(path, opt);
    ADD_FAILURE() << path << " loaded without an error";
  } catch (const LoadError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << " threw something else than LoadError: " << e.what();
  }
  return msg;
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

bool hasWarning(const Scene& s, const std::string& needle) {
  for (const auto& w : s.warnings)
    if (w.find(needle) != std::string::npos) return true;
  return false;
}

void expectMat(const glm::mat4& a, const glm::mat4& b, float eps = 1e-5f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], eps) << "column " << c << " row " << r;
}

void expectVec(const glm::vec3& a, const glm::vec3& b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

// ------------------------------------------------------------------------------------------
// Real models

TEST(gltfModels, BoxTextured) {
  const Scene s = loadGltf(kModels + "/BoxTextured/BoxTextured.gltf");
  ASSERT_EQ(s.meshes.size(), 1u);
  ASSERT_EQ(s.meshes[0].primitives.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 24u);
  EXPECT_EQ(p.normals.size(), 24u);
  EXPECT_EQ(p.texcoords[0].size(), 24u);
  EXPECT_TRUE(p.texcoords[1].empty());
  EXPECT_TRUE(p.tangents.empty());
  EXPECT_TRUE(p.colors.empty());
  ASSERT_EQ(p.indices.size(), 36u);
  // From BoxTextured0.bin (Python struct): indices 0..11, the first positions, normal, UVs.
  const uint32_t first[12] = {0, 1, 2, 3, 2, 1, 4, 5, 6, 7, 6, 5};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(p.indices[size_t(i)], first[i]) << i;
  expectVec(p.positions[0], {-0.5f, -0.5f, 0.5f});
  expectVec(p.positions[2], {-0.5f, 0.5f, 0.5f});
  expectVec(p.normals[0], {0, 0, 1});
  EXPECT_FLOAT_EQ(p.texcoords[0][0].x, 6.0f);  // the accessor's max u is 6: REPEAT matters
  EXPECT_FLOAT_EQ(p.texcoords[0][1].x, 5.0f);
  EXPECT_EQ(p.material, 0);
  EXPECT_EQ(p.originalMode, 4);

  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.name, "Texture");
  EXPECT_FLOAT_EQ(m.metallicFactor, 0.0f);
  EXPECT_FLOAT_EQ(m.roughnessFactor, 1.0f);
  EXPECT_EQ(m.alphaMode, AlphaMode::opaque);
  EXPECT_FALSE(m.doubleSided);
  ASSERT_TRUE(m.baseColorTexture.valid());
  EXPECT_FALSE(m.normalTexture.valid());
  EXPECT_EQ(m.baseColorTexture.sampler.magFilter, 9729);
  EXPECT_EQ(m.baseColorTexture.sampler.minFilter, 9986);
  EXPECT_EQ(m.baseColorTexture.sampler.wrapS, 33648);
  EXPECT_EQ(m.baseColorTexture.sampler.wrapT, 33071);

  // oiiotool --info: CesiumLogoFlat.png is 211 x 211, 3 channel uint8 (a palette PNG).
  const Image& img = s.images[size_t(m.baseColorTexture.image)];
  EXPECT_EQ(img.uri, "CesiumLogoFlat.png");
  EXPECT_EQ(img.width, 211);
  EXPECT_EQ(img.height, 211);
  EXPECT_EQ(img.channels, 3);
  EXPECT_EQ(img.type, Image::Type::u8);
  ASSERT_EQ(img.data.size(), 211u * 211u * 3u);
  // oiiotool -> PPM: pixel (77, 14) is blue (108,173,223), its mirror row (77, 196) green.
  auto px = [&](int x, int y, int c) {
    return int(img.data[(size_t(y) * 211 + size_t(x)) * 3 + size_t(c)]);
  };
  EXPECT_EQ(px(77, 14, 0), 108);
  EXPECT_EQ(px(77, 14, 1), 173);
  EXPECT_EQ(px(77, 14, 2), 223);
  EXPECT_EQ(px(77, 196, 0), 92);
  EXPECT_EQ(px(77, 196, 1), 135);
  EXPECT_EQ(px(77, 196, 2), 39);

  // Node 0's matrix from the JSON (column-major): a -90 degree rotation about X.
  ASSERT_EQ(s.nodes.size(), 2u);
  const json j = readJson(kModels + "/BoxTextured/BoxTextured.gltf");
  glm::mat4 expected;
  for (int k = 0; k < 16; ++k)
    expected[k / 4][k % 4] = j["nodes"][0]["matrix"][size_t(k)].get<float>();
  expectMat(s.nodes[0].local, expected);
  EXPECT_FLOAT_EQ(s.nodes[0].local[1][2], -1.0f);
  expectMat(s.nodes[1].world, expected);
  ASSERT_EQ(s.draws.size(), 1u);
  EXPECT_EQ(s.draws[0].node, 1);
  EXPECT_EQ(s.draws[0].mesh, 0);
  EXPECT_FALSE(s.draws[0].mirrored);
  expectMat(s.draws[0].world, expected);
  expectVec(s.boundsMin, glm::vec3(-0.5f));
  expectVec(s.boundsMax, glm::vec3(0.5f));
  EXPECT_TRUE(s.cameraInstances.empty());
  EXPECT_TRUE(s.warnings.empty()) << s.warnings.front();
}

TEST(gltfModels, FlightHelmet) {
  const std::string path = kModels + "/FlightHelmet/FlightHelmet.gltf";
  const Scene s = loadGltf(path);
  const json j = readJson(path);
  ASSERT_EQ(s.meshes.size(), 6u);
  ASSERT_EQ(s.materials.size(), 6u);
  ASSERT_EQ(s.images.size(), 15u);
  ASSERT_EQ(s.draws.size(), 6u);
  for (size_t mi = 0; mi < 6; ++mi) {
    ASSERT_EQ(s.meshes[mi].primitives.size(), 1u);
    const Primitive& p = s.meshes[mi].primitives[0];
    const json& jp = j["meshes"][mi]["primitives"][0];
    const size_t vertices = j["accessors"][jp["attributes"]["POSITION"].get<size_t>()]["count"];
    const size_t indices = j["accessors"][jp["indices"].get<size_t>()]["count"];
    EXPECT_EQ(p.positions.size(), vertices) << "mesh " << mi;
    EXPECT_EQ(p.indices.size(), indices) << "mesh " << mi;
    ASSERT_EQ(p.tangents.size(), vertices) << "mesh " << mi << ": TANGENT is supplied";
    for (const glm::vec4& t : p.tangents) ASSERT_EQ(std::abs(t.w), 1.0f);
    EXPECT_EQ(p.normals.size(), vertices);
    EXPECT_EQ(p.material, jp["material"].get<int>());
    EXPECT_EQ(s.meshes[mi].name, j["meshes"][mi]["name"].get<std::string>());
    EXPECT_EQ(s.draws[mi].node, int(mi));
  }
  EXPECT_EQ(s.meshes[0].primitives[0].positions.size(), 10472u);
  EXPECT_EQ(s.meshes[0].primitives[0].indices.size(), 59040u);

  EXPECT_EQ(s.materials[0].name, "HoseMat");
  EXPECT_TRUE(s.materials[0].doubleSided);
  EXPECT_EQ(s.materials[5].name, "LensesMat");
  EXPECT_EQ(s.materials[5].alphaMode, AlphaMode::blend);
  for (int i = 1; i < 6; ++i) EXPECT_FALSE(s.materials[size_t(i)].doubleSided) << i;
  for (int i = 0; i < 5; ++i) EXPECT_EQ(s.materials[size_t(i)].alphaMode, AlphaMode::opaque) << i;
  // HoseMat: baseColor texture 2 -> image 2, normal texture 0 -> image 0, ORM texture 1 -> image 1.
  EXPECT_EQ(s.materials[0].baseColorTexture.image, 2);
  EXPECT_EQ(s.materials[0].normalTexture.image, 0);
  EXPECT_EQ(s.materials[0].metallicRoughnessTexture.image, 1);
  EXPECT_EQ(s.materials[0].occlusionTexture.image, 1);
  const Sampler& sm = s.materials[0].baseColorTexture.sampler;
  EXPECT_EQ(sm.magFilter, 9729);
  EXPECT_EQ(sm.minFilter, 9987);
  EXPECT_EQ(sm.wrapS, 10497);
  EXPECT_EQ(sm.wrapT, 10497);
  // oiiotool --info: all 512x512 (Bevy's downscale) but LensesMat_Normal, 32x32;
  // LensesMat_BaseColor has 4 channels.
  for (size_t i = 0; i < 15; ++i) {
    const Image& img = s.images[i];
    EXPECT_EQ(img.uri, j["images"][i]["uri"].get<std::string>());
    const bool lensNormal = img.uri == "FlightHelmet_Materials_LensesMat_Normal.png";
    EXPECT_EQ(img.width, lensNormal ? 32 : 512) << img.uri;
    EXPECT_EQ(img.height, lensNormal ? 32 : 512) << img.uri;
    EXPECT_EQ(img.channels, img.uri == "FlightHelmet_Materials_LensesMat_BaseColor.png" ? 4 : 3);
    EXPECT_EQ(img.type, Image::Type::u8);
    EXPECT_EQ(img.data.size(), size_t(img.width) * size_t(img.height) * size_t(img.channels));
  }
  // Bounds: union of the POSITION accessors' min/max (the nodes have no transforms).
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& mesh : j["meshes"]) {
    const json& a = j["accessors"][mesh["primitives"][0]["attributes"]["POSITION"].get<size_t>()];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], a["min"][size_t(c)].get<float>());
      hi[c] = std::max(hi[c], a["max"][size_t(c)].get<float>());
    }
  }
  expectVec(s.boundsMin, lo, 1e-6f);
  expectVec(s.boundsMax, hi, 1e-6f);
}

TEST(gltfModels, NormalTangentMirrorTest) {
  const Scene s = loadGltf(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  ASSERT_EQ(s.meshes.size(), 1u);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 2770u);
  EXPECT_EQ(p.indices.size(), 15720u);
  ASSERT_EQ(p.tangents.size(), 2770u);
  size_t plus = 0, minus = 0;
  for (const glm::vec4& t : p.tangents) {
    if (t.w == 1.0f)
      ++plus;
    else if (t.w == -1.0f)
      ++minus;
    else
      ADD_FAILURE() << "tangent w " << t.w;
  }
  EXPECT_GT(plus, 0u);
  EXPECT_GT(minus, 0u) << "mirrored UVs need w = -1";
  const Material& m = s.materials[0];
  EXPECT_TRUE(m.doubleSided);
  EXPECT_EQ(m.occlusionTexture.image, 0);
  EXPECT_EQ(m.metallicRoughnessTexture.image, 0);
  EXPECT_EQ(m.normalTexture.image, 1);
  EXPECT_EQ(m.baseColorTexture.image, 2);
  EXPECT_EQ(m.baseColorTexture.sampler.magFilter, -1);  // samplers: [{}]
  EXPECT_EQ(m.baseColorTexture.sampler.minFilter, -1);
  EXPECT_EQ(m.baseColorTexture.sampler.wrapS, 10497);
  // The three embedded PNGs (IHDR read with Python): 2048x2048, colour types 6, 2, 6.
  ASSERT_EQ(s.images.size(), 3u);
  const int channels[3] = {4, 3, 4};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(s.images[i].width, 2048);
    EXPECT_EQ(s.images[i].height, 2048);
    EXPECT_EQ(s.images[i].channels, channels[i]);
    EXPECT_TRUE(s.images[i].uri.empty());
  }
  // The accessor's min/max.
  expectVec(s.boundsMin, {-1.4246257543563843f, -1.2000000476837158f, -0.009999947622418404f});
  expectVec(s.boundsMax, {1.4138822555541992f, 1.0467524528503418f, 0.08050008118152618f});
}

TEST(gltfModels, NormalTangentTest) {
  const Scene s = loadGltf(kModels + "/NormalTangentTest/NormalTangentTest.glb");
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 3983u);
  EXPECT_EQ(p.indices.size(), 23322u);
  EXPECT_TRUE(p.tangents.empty()) << "no TANGENT in this file: the renderer must generate them";
  ASSERT_EQ(s.nodes.size(), 2u);
  EXPECT_EQ(s.nodes[0].children, std::vector<int>{1});
  ASSERT_EQ(s.draws.size(), 1u);
  EXPECT_EQ(s.draws[0].node, 1);
  EXPECT_EQ(s.materials[0].normalTexture.image, 2);
  EXPECT_EQ(s.materials[0].baseColorTexture.sampler.minFilter, 9986);
  for (const Image& img : s.images) EXPECT_EQ(img.width, 2048);
}

TEST(gltfModels, TextureSamplerAll14) {
  // From each Texture_Sampler_NN.gltf's "samplers" (and README.md's table).
  struct Expect {
    int mag, min, s, t;
  };
  const Expect e[14] = {
      {-1, -1, 10497, 10497},   {-1, -1, 10497, 33071},    {-1, -1, 10497, 33648},
      {-1, -1, 33071, 10497},   {-1, -1, 33648, 10497},    {9728, -1, 10497, 10497},
      {9729, -1, 10497, 10497}, {-1, 9728, 10497, 10497},  {-1, 9729, 10497, 10497},
      {-1, 9984, 10497, 10497}, {-1, 9985, 10497, 10497},  {-1, 9986, 10497, 10497},
      {-1, 9987, 10497, 10497}, {9728, 9728, 33071, 33071}};
  for (int i = 0; i < 14; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "/TextureSampler/Texture_Sampler_%02d.gltf", i);
    const Scene s = loadGltf(kModels + name, LoadOptions{.loadImages = i == 0});
    ASSERT_EQ(s.draws.size(), 1u) << name;
    const Primitive& p = s.meshes[0].primitives[0];
    EXPECT_EQ(p.positions.size(), 4u);
    EXPECT_EQ(p.indices.size(), 6u);
    const Sampler& sm = s.materials[0].baseColorTexture.sampler;
    EXPECT_EQ(sm.magFilter, e[i].mag) << name;
    EXPECT_EQ(sm.minFilter, e[i].min) << name;
    EXPECT_EQ(sm.wrapS, e[i].s) << name;
    EXPECT_EQ(sm.wrapT, e[i].t) << name;
    if (i == 0) {  // oiiotool: BaseColor_Plane.png is 1024 x 1024, 4 channel uint8
      EXPECT_EQ(s.images[0].width, 1024);
      EXPECT_EQ(s.images[0].channels, 4);
    } else {
      EXPECT_EQ(s.images[0].width, 0) << "loadImages = false decodes nothing";
      EXPECT_TRUE(s.images[0].data.empty());
      EXPECT_EQ(s.images[0].uri, "Textures/BaseColor_Plane.png");
    }
  }
}

TEST(gltfModels, DuckFromShared) {
  const std::string path = kShared + "/Duck/Duck.gltf";
  if (!fs::exists(path))
    GTEST_SKIP() << "SKIPPED: " << path
                 << " is absent (Duck is not copied into the project: SCEA licence)";
  const Scene s = loadGltf(path);
  // Duck.gltf: node 0 matrix = 0.01 scale, children [2, 1]; node 1 camera; node 2 mesh.
  ASSERT_EQ(s.draws.size(), 1u);
  EXPECT_EQ(s.draws[0].node, 2);
  expectMat(s.draws[0].world, glm::scale(glm::mat4(1), glm::vec3(0.01f)));
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 2399u);
  EXPECT_EQ(p.indices.size(), 12636u);
  ASSERT_EQ(s.cameraInstances.size(), 1u);
  EXPECT_EQ(s.cameraInstances[0].node, 1);
  const Camera& c = s.cameras[0];
  EXPECT_EQ(c.type, Camera::Type::perspective);
  EXPECT_FLOAT_EQ(c.yfov, 0.6605925559997559f);
  EXPECT_FLOAT_EQ(c.aspectRatio, 1.5f);
  EXPECT_FLOAT_EQ(c.znear, 1.0f);
  EXPECT_FLOAT_EQ(c.zfar, 10000.0f);
  const json j = readJson(path);
  glm::mat4 m1;
  for (int k = 0; k < 16; ++k) m1[k / 4][k % 4] = j["nodes"][1]["matrix"][size_t(k)].get<float>();
  expectMat(s.cameraInstances[0].world, glm::scale(glm::mat4(1), glm::vec3(0.01f)) * m1, 1e-4f);
  // `file`: DuckCM.png: PNG image data, 512 x 512, 8-bit colormap (a palette PNG).
  EXPECT_EQ(s.images[0].width, 512);
  EXPECT_EQ(s.images[0].height, 512);
  EXPECT_EQ(s.images[0].channels, 3);
}

TEST(gltfModels, DamagedHelmetFromShared) {
  const std::string path = kShared + "/DamagedHelmet/DamagedHelmet.glb";
  if (!fs::exists(path))
    GTEST_SKIP() << "SKIPPED: " << path
                 << " is absent (DamagedHelmet is not copied into the project: CC BY-NC)";
  const Scene s = loadGltf(path);
  const Primitive& p = s.meshes[0].primitives[0];
  EXPECT_EQ(p.positions.size(), 14556u);
  EXPECT_EQ(p.indices.size(), 46356u);
  EXPECT_TRUE(p.tangents.empty());
  ASSERT_EQ(s.images.size(), 5u);
  for (const Image& img : s.images) {  // 5 JPEGs, SOF: 2048x2048, 3 components
    EXPECT_EQ(img.width, 2048);
    EXPECT_EQ(img.height, 2048);
    EXPECT_EQ(img.channels, 3);
  }
  EXPECT_TRUE(s.materials[0].emissiveTexture.valid());
  expectVec(s.materials[0].emissiveFactor, glm::vec3(1.0f));
  // rotation [0.7071068, 0, 0, 0.7071068] (x, y, z, w): +90 degrees about X, so y -> z.
  const glm::vec4 y = s.draws[0].world * glm::vec4(0, 1, 0, 0);
  expectVec(glm::vec3(y), {0, 0, 1}, 1e-6f);
}

// ------------------------------------------------------------------------------------------
// The handmade file

// A data: URI buffer built below, a PNG data URI image; everything the loader converts.
const char* kHandmade = R"json({
  "asset": {"version": "2.0", "generator": "tessera test_gltf (handmade)"},
  "extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_lights_punctual"],
  "scene": 0,
  "scenes": [{"nodes": [0]}, {"nodes": [4]}],
  "nodes": [
    {"name": "root", "translation": [1, 2, 3], "rotation": [0, 0, 0.70710678, 0.70710678],
     "scale": [2, 2, 2], "mesh": 0, "children": [1, 2]},
    {"name": "mirror", "scale": [-1, 1, 1], "mesh": 0},
    {"name": "matrixcam", "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 10,0,0,1], "camera": 0, "children": [3]},
    {"name": "ortho", "translation": [0, 0, 5], "camera": 1},
    {"name": "other", "mesh": 1}
  ],
  "cameras": [
    {"name": "persp", "type": "perspective", "perspective": {"yfov": 0.7, "znear": 0.05, "aspectRatio": 1.5}},
    {"name": "orth", "type": "orthographic", "orthographic": {"xmag": 2, "ymag": 1.5, "znear": 0.01, "zfar": 100}}
  ],
  "meshes": [
    {"name": "strips and fans", "primitives": [
      {"attributes": {"POSITION": 0, "TEXCOORD_0": 2, "COLOR_0": 3, "TEXCOORD_1": 4}, "indices": 1, "mode": 5, "material": 0},
      {"attributes": {"POSITION": 5, "NORMAL": 6}, "mode": 6},
      {"attributes": {"POSITION": 0}, "mode": 0}
    ]},
    {"name": "list", "primitives": [{"attributes": {"POSITION": 0}}]}
  ],
  "materials": [{
    "name": "handmade",
    "pbrMetallicRoughness": {
      "baseColorFactor": [0.5, 0.25, 1, 0.75],
      "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform":
          {"offset": [0.5, 0.25], "rotation": 1.5, "scale": [2, 3], "texCoord": 1}}},
      "metallicFactor": 0.25, "roughnessFactor": 0.75,
      "metallicRoughnessTexture": {"index": 0}
    },
    "normalTexture": {"index": 0, "scale": 0.5},
    "occlusionTexture": {"index": 0, "strength": 0.25, "texCoord": 1},
    "emissiveTexture": {"index": 0},
    "emissiveFactor": [1, 0.5, 0],
    "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}},
    "alphaMode": "MASK", "alphaCutoff": 0.3, "doubleSided": true
  }],
  "textures": [{"sampler": 0, "source": 0}],
  "samplers": [{"magFilter": 9728, "minFilter": 9986, "wrapS": 33071, "wrapT": 33648}],
  "images": [{"name": "rgba", "uri": "@IMAGE@"}],
  "buffers": [{"byteLength": @BYTES@, "uri": "@BUFFER@"}],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 72},
    {"buffer": 0, "byteOffset": 72, "byteLength": 6},
    {"buffer": 0, "byteOffset": 80, "byteLength": 24},
    {"buffer": 0, "byteOffset": 104, "byteLength": 24},
    {"buffer": 0, "byteOffset": 128, "byteLength": 24, "byteStride": 4},
    {"buffer": 0, "byteOffset": 152, "byteLength": 4},
    {"buffer": 0, "byteOffset": 156, "byteLength": 24},
    {"buffer": 0, "byteOffset": 180, "byteLength": 1},
    {"buffer": 0, "byteOffset": 184, "byteLength": 12}
  ],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3", "min": [0, 0, 0], "max": [1, 2, 0]},
    {"bufferView": 1, "componentType": 5121, "count": 6, "type": "SCALAR"},
    {"bufferView": 2, "componentType": 5123, "normalized": true, "count": 6, "type": "VEC2"},
    {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 6, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5121, "normalized": true, "count": 6, "type": "VEC2"},
    {"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3",
     "sparse": {"count": 2, "indices": {"bufferView": 5, "componentType": 5123}, "values": {"bufferView": 6}}},
    {"componentType": 5126, "count": 6, "type": "VEC3",
     "sparse": {"count": 1, "indices": {"bufferView": 7, "componentType": 5121}, "values": {"bufferView": 8}}}
  ]
})json";

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

std::string handmadeJson() {
  Bin b;
  const float pos[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}, {1, 2, 0}};
  for (const auto& p : pos) b.vec3(p[0], p[1], p[2]);
  EXPECT_EQ(b.b.size(), 72u);
  for (uint8_t i : {5, 4, 3, 2, 1, 0}) b.u8(i);  // strip indices, u8
  b.align4();
  EXPECT_EQ(b.b.size(), 80u);
  const uint16_t uv0[6][2] = {{0, 0},         {65535, 0},     {0, 65535},
                              {65535, 65535}, {32768, 16384}, {1, 2}};
  for (const auto& t : uv0) {
    b.u16(t[0]);
    b.u16(t[1]);
  }
  EXPECT_EQ(b.b.size(), 104u);
  const uint8_t col[6][4] = {{255, 0, 0, 255}, {0, 255, 0, 128},     {51, 102, 153, 204},
                             {0, 0, 0, 0},     {255, 255, 255, 255}, {1, 2, 3, 4}};
  for (const auto& c : col)
    for (uint8_t v : c) b.u8(v);
  EXPECT_EQ(b.b.size(), 128u);
  const uint8_t uv1[6][2] = {{255, 0}, {0, 255}, {128, 64}, {1, 2}, {3, 4}, {5, 6}};
  for (const auto& t : uv1) {  // byteStride 4
    b.u8(t[0]);
    b.u8(t[1]);
    b.u8(0xEE);
    b.u8(0xEE);
  }
  EXPECT_EQ(b.b.size(), 152u);
  b.u16(1);  // sparse POSITION indices
  b.u16(4);
  b.vec3(10, 0, 0);
  b.vec3(0, 20, 0);
  EXPECT_EQ(b.b.size(), 180u);
  b.u8(3);  // sparse NORMAL (zeros) index
  b.align4();
  b.vec3(0, 0, 1);
  EXPECT_EQ(b.b.size(), 196u);
  std::string s = kHandmade;
  s = replaceAll(s, "@BUFFER@", b.uri());
  s = replaceAll(s, "@BYTES@", std::to_string(b.b.size()));
  s = replaceAll(s, "@IMAGE@", std::string("data:image/png;base64,") + kRgbaPngBase64);
  return s;
}

TEST(gltfHandmade, Everything) {
  TempDir dir;
  const std::string path = dir.write("handmade.gltf", handmadeJson());
  const Scene s = loadGltf(path);
  EXPECT_EQ(s.path, path);
  ASSERT_EQ(s.meshes.size(), 2u);
  ASSERT_EQ(s.meshes[0].primitives.size(), 2u) << "the points primitive is skipped";
  EXPECT_TRUE(hasWarning(s, "points"));
  EXPECT_TRUE(hasWarning(s, "KHR_lights_punctual"));

  // Strip, u8 indices [5,4,3,2,1,0]: GL order, odd triangles (i+1, i, i+2).
  const Primitive& strip = s.meshes[0].primitives[0];
  EXPECT_EQ(strip.originalMode, 5);
  EXPECT_EQ(strip.indices, (std::vector<uint32_t>{5, 4, 3, 3, 4, 2, 3, 2, 1, 1, 2, 0}));
  // Every strip triangle keeps the first triangle's winding: all counter-clockwise or all not.
  auto signedArea = [&](const Primitive& p, size_t t) {
    const glm::vec3 a = p.positions[p.indices[3 * t]], b = p.positions[p.indices[3 * t + 1]],
                    c = p.positions[p.indices[3 * t + 2]];
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  };
  for (size_t t = 1; t < 4; ++t) EXPECT_GT(signedArea(strip, t) * signedArea(strip, 0), 0.0f) << t;
  ASSERT_EQ(strip.texcoords[0].size(), 6u);
  EXPECT_FLOAT_EQ(strip.texcoords[0][1].x, 1.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[0][2].y, 1.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[0][4].x, 32768.0f / 65535.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[0][4].y, 16384.0f / 65535.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[0][5].y, 2.0f / 65535.0f);
  ASSERT_EQ(strip.texcoords[1].size(), 6u);  // u8 normalized with byteStride 4
  EXPECT_FLOAT_EQ(strip.texcoords[1][0].x, 1.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[1][1].y, 1.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[1][2].x, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(strip.texcoords[1][5].y, 6.0f / 255.0f);
  ASSERT_EQ(strip.colors.size(), 6u);
  EXPECT_FLOAT_EQ(strip.colors[1].y, 1.0f);
  EXPECT_FLOAT_EQ(strip.colors[1].w, 128.0f / 255.0f);
  EXPECT_FLOAT_EQ(strip.colors[2].x, 0.2f);
  EXPECT_FLOAT_EQ(strip.colors[2].z, 0.6f);
  EXPECT_FLOAT_EQ(strip.colors[5].w, 4.0f / 255.0f);
  EXPECT_TRUE(strip.normals.empty());
  EXPECT_EQ(strip.material, 0);

  // Fan, non-indexed: (0, i+1, i+2); sparse positions 1 and 4, sparse normals over zeros.
  const Primitive& fan = s.meshes[0].primitives[1];
  EXPECT_EQ(fan.originalMode, 6);
  EXPECT_EQ(fan.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4, 0, 4, 5}));
  ASSERT_EQ(fan.positions.size(), 6u);
  expectVec(fan.positions[0], {0, 0, 0});
  expectVec(fan.positions[1], {10, 0, 0});
  expectVec(fan.positions[2], {0, 1, 0});
  expectVec(fan.positions[4], {0, 20, 0});
  expectVec(fan.positions[5], {1, 2, 0});
  ASSERT_EQ(fan.normals.size(), 6u);
  for (size_t i = 0; i < 6; ++i)
    expectVec(fan.normals[i], i == 3 ? glm::vec3(0, 0, 1) : glm::vec3(0));
  EXPECT_EQ(fan.material, -1);

  // Non-indexed triangle list (mesh 1): 0..n-1.
  EXPECT_EQ(s.meshes[1].primitives[0].indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));

  // Nodes: TRS, a mirrored child, a matrix node.
  ASSERT_EQ(s.nodes.size(), 5u);
  const glm::mat4 root = glm::translate(glm::mat4(1), glm::vec3(1, 2, 3)) *
                         glm::rotate(glm::mat4(1), glm::radians(90.0f), glm::vec3(0, 0, 1)) *
                         glm::scale(glm::mat4(1), glm::vec3(2));
  expectMat(s.nodes[0].local, root);
  expectMat(s.nodes[0].world, root);
  expectVec(glm::vec3(s.nodes[0].world * glm::vec4(1, 0, 0, 1)), {1, 4, 3});
  expectMat(s.nodes[1].world, root * glm::scale(glm::mat4(1), glm::vec3(-1, 1, 1)));
  expectMat(s.nodes[2].local, glm::translate(glm::mat4(1), glm::vec3(10, 0, 0)));
  expectVec(glm::vec3(s.nodes[2].world[3]), {1, 22, 3});
  expectVec(glm::vec3(s.nodes[3].world[3]), {1, 22, 13});
  EXPECT_EQ(s.nodes[0].name, "root");
  EXPECT_EQ(s.nodes[0].children, (std::vector<int>{1, 2}));

  // Draws: scene 0 only (node 4 is in scene 1), depth-first, both primitives of each node.
  ASSERT_EQ(s.draws.size(), 4u);
  const int expectNode[4] = {0, 0, 1, 1}, expectPrim[4] = {0, 1, 0, 1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(s.draws[size_t(i)].node, expectNode[i]);
    EXPECT_EQ(s.draws[size_t(i)].mesh, 0);
    EXPECT_EQ(s.draws[size_t(i)].primitive, expectPrim[i]);
    EXPECT_EQ(s.draws[size_t(i)].mirrored, expectNode[i] == 1) << i;
  }
  expectMat(s.draws[2].world, s.nodes[1].world);
  // World bounds: node 0 maps (x, y, 0) to (1 - 2y, 2 + 2x, 3), node 1 to (1 - 2y, 2 - 2x, 3);
  // drawn x in 0..10, y in 0..20 (the fan's sparse positions).
  expectVec(s.boundsMin, {-39, -18, 3}, 1e-4f);
  expectVec(s.boundsMax, {1, 22, 3}, 1e-4f);

  // Cameras, depth-first.
  ASSERT_EQ(s.cameraInstances.size(), 2u);
  EXPECT_EQ(s.cameraInstances[0].node, 2);
  EXPECT_EQ(s.cameraInstances[0].camera, 0);
  EXPECT_EQ(s.cameraInstances[1].node, 3);
  expectMat(s.cameraInstances[1].world, s.nodes[3].world);
  ASSERT_EQ(s.cameras.size(), 2u);
  EXPECT_EQ(s.cameras[0].type, Camera::Type::perspective);
  EXPECT_FLOAT_EQ(s.cameras[0].yfov, 0.7f);
  EXPECT_FLOAT_EQ(s.cameras[0].znear, 0.05f);
  EXPECT_FLOAT_EQ(s.cameras[0].zfar, 0.0f) << "no zfar: infinite";
  EXPECT_FLOAT_EQ(s.cameras[0].aspectRatio, 1.5f);
  EXPECT_EQ(s.cameras[1].type, Camera::Type::orthographic);
  EXPECT_FLOAT_EQ(s.cameras[1].xmag, 2.0f);
  EXPECT_FLOAT_EQ(s.cameras[1].ymag, 1.5f);
  EXPECT_FLOAT_EQ(s.cameras[1].znear, 0.01f);
  EXPECT_FLOAT_EQ(s.cameras[1].zfar, 100.0f);
  EXPECT_EQ(s.cameras[1].name, "orth");

  // Material, texture transform, emissive strength.
  ASSERT_EQ(s.materials.size(), 1u);
  const Material& m = s.materials[0];
  EXPECT_EQ(m.name, "handmade");
  EXPECT_FLOAT_EQ(m.baseColorFactor.y, 0.25f);
  EXPECT_FLOAT_EQ(m.baseColorFactor.w, 0.75f);
  EXPECT_FLOAT_EQ(m.metallicFactor, 0.25f);
  EXPECT_FLOAT_EQ(m.roughnessFactor, 0.75f);
  EXPECT_FLOAT_EQ(m.emissiveFactor.y, 0.5f);
  EXPECT_FLOAT_EQ(m.emissiveStrength, 4.0f);
  EXPECT_EQ(m.alphaMode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
  EXPECT_TRUE(m.doubleSided);
  ASSERT_TRUE(m.baseColorTexture.transform.has_value());
  const TextureTransform& tt = *m.baseColorTexture.transform;
  EXPECT_FLOAT_EQ(tt.offset.x, 0.5f);
  EXPECT_FLOAT_EQ(tt.offset.y, 0.25f);
  EXPECT_FLOAT_EQ(tt.scale.x, 2.0f);
  EXPECT_FLOAT_EQ(tt.scale.y, 3.0f);
  EXPECT_FLOAT_EQ(tt.rotation, 1.5f);
  EXPECT_EQ(tt.texCoord, 1);
  EXPECT_EQ(m.baseColorTexture.texCoord, 0);
  EXPECT_FALSE(m.metallicRoughnessTexture.transform.has_value());
  EXPECT_FLOAT_EQ(m.normalTexture.scale, 0.5f);
  EXPECT_FLOAT_EQ(m.occlusionTexture.scale, 0.25f);
  EXPECT_EQ(m.occlusionTexture.texCoord, 1);
  EXPECT_FLOAT_EQ(m.emissiveTexture.scale, 1.0f);
  EXPECT_EQ(m.baseColorTexture.sampler.magFilter, 9728);
  EXPECT_EQ(m.baseColorTexture.sampler.minFilter, 9986);
  EXPECT_EQ(m.baseColorTexture.sampler.wrapS, 33071);
  EXPECT_EQ(m.baseColorTexture.sampler.wrapT, 33648);

  // The image: row 0 = top, straight alpha (the alpha-0 white pixel keeps its colour).
  ASSERT_EQ(s.images.size(), 1u);
  const Image& img = s.images[0];
  EXPECT_EQ(img.name, "rgba");
  EXPECT_EQ(img.width, 2);
  EXPECT_EQ(img.height, 2);
  EXPECT_EQ(img.channels, 4);
  EXPECT_EQ(img.type, Image::Type::u8);
  EXPECT_EQ(img.data, (std::vector<uint8_t>{255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 255, 255,
                                            255, 255, 0}));
  EXPECT_EQ(img.uri.rfind("data:image/png;base64,", 0), 0u);
}

TEST(gltfHandmade, DefaultSceneRules) {
  TempDir dir;
  json j = json::parse(handmadeJson());
  j["scene"] = 1;  // node 4 only
  Scene s = loadGltf(dir.write("scene1.gltf", j.dump()));
  ASSERT_EQ(s.draws.size(), 1u);
  EXPECT_EQ(s.draws[0].node, 4);
  EXPECT_TRUE(s.cameraInstances.empty());
  j.erase("scene");  // scene 0
  s = loadGltf(dir.write("scene0.gltf", j.dump()));
  EXPECT_EQ(s.draws.size(), 4u);
  j.erase("scenes");  // all root nodes: 0 and 4, in index order
  s = loadGltf(dir.write("noscenes.gltf", j.dump()));
  ASSERT_EQ(s.draws.size(), 5u);
  EXPECT_EQ(s.draws[4].node, 4);
}

TEST(gltfHandmade, ImagePrecisionAndFiles) {
  TempDir dir;
  // Radiance HDR, 2x1, flat (width < 8: no RLE): RGBE (128,64,32,129) and (128,128,128,128).
  std::string hdr = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n";
  for (int v : {128, 64, 32, 129, 128, 128, 128, 128}) hdr += char(v);
  dir.write("tiny.hdr", hdr);
  dir.write("sub dir/rgba.png", unbase64(kRgbaPngBase64));
  json j = json::object();
  j["asset"] = json{{"version", "2.0"}};
  j["images"] =
      json::array({json{{"uri", std::string("data:image/png;base64,") + kGray16PngBase64}},
                   json{{"uri", "tiny.hdr"}}, json{{"uri", "sub%20dir/rgba.png"}}});
  const Scene s = loadGltf(dir.write("images.gltf", j.dump()));
  ASSERT_EQ(s.images.size(), 3u);
  const Image& g = s.images[0];
  EXPECT_EQ(g.type, Image::Type::u16) << "16-bit PNG keeps 16 bits";
  EXPECT_EQ(g.channels, 1);
  ASSERT_EQ(g.data.size(), 4u);
  uint16_t v[2];
  std::memcpy(v, g.data.data(), 4);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], 65534);
  const Image& h = s.images[1];
  EXPECT_EQ(h.type, Image::Type::f32);
  EXPECT_EQ(h.width, 2);
  EXPECT_EQ(h.channels, 3);
  ASSERT_EQ(h.data.size(), 2u * 3u * 4u);
  float f[6];
  std::memcpy(f, h.data.data(), sizeof f);
  // RGBE: m * 2^(e - 136) (+ half a unit, depending on the decoder): 1, 0.5, 0.25 and 0.5 x 3.
  EXPECT_NEAR(f[0], 1.0f, 0.01f);
  EXPECT_NEAR(f[1], 0.5f, 0.01f);
  EXPECT_NEAR(f[2], 0.25f, 0.01f);
  EXPECT_NEAR(f[3], 0.5f, 0.01f);
  EXPECT_EQ(s.images[2].width, 2) << "percent-encoded URI";
  EXPECT_EQ(s.images[2].uri, "sub%20dir/rgba.png");
}

TEST(gltfHandmade, MaxImagePixels) {
  LoadOptions opt;
  opt.maxImagePixels = 200 * 200;
  const std::string msg = loadError(kModels + "/BoxTextured/BoxTextured.gltf", opt);
  EXPECT_CONTAINS(msg, "BoxTextured.gltf");
  EXPECT_CONTAINS(msg, "image 0");
  EXPECT_CONTAINS(msg, "211x211");
  opt = LoadOptions{};
  opt.maxTotalImagePixels = 100000;  // FlightHelmet: 14 x 512^2 + 32^2
  EXPECT_CONTAINS(loadError(kModels + "/FlightHelmet/FlightHelmet.gltf", opt),
                  "maxTotalImagePixels");
}

// ------------------------------------------------------------------------------------------
// Hostile input

/// A valid one-triangle glTF: POSITION float VEC3 x3 (36 bytes) + u16 indices (6 bytes + 2 pad).
json triangle(const std::vector<float>& pos = {0, 0, 0, 1, 0, 0, 0, 1, 0},
              const std::vector<uint16_t>& idx = {0, 1, 2}) {
  Bin b;
  for (float f : pos) b.f32(f);
  for (uint16_t i : idx) b.u16(i);
  b.align4();
  json j = json::parse(R"({
    "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                  {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]})");
  j["buffers"] = json::array({json{{"byteLength", b.b.size()}, {"uri", b.uri()}}});
  return j;
}

struct gltfHostile : ::testing::Test {
  TempDir dir;
  /// Writes `j` as `name` and returns the loader's error message.
  std::string errorOf(const std::string& name, const json& j) {
    return loadError(dir.write(name, j.dump()));
  }
};

TEST_F(gltfHostile, ValidBaseLoads) {
  const Scene s = loadGltf(dir.write("ok.gltf", triangle().dump()));
  EXPECT_EQ(s.draws.size(), 1u);
  EXPECT_TRUE(s.warnings.empty());
}

/// A GLB of `j` (buffer 0 without uri) and `bin`, the JSON chunk padded with `pad`.
/// `padded` receives the number of padding bytes; `setBuffers` false keeps j's "buffers".
std::vector<uint8_t> makeGlb(json j, std::vector<uint8_t> bin, char pad, size_t* padded = nullptr,
                             bool setBuffers = true) {
  if (setBuffers) j["buffers"] = json::array({json{{"byteLength", (bin.size() + 3) / 4 * 4}}});
  std::string text = j.dump();
  if (padded) *padded = (4 - text.size() % 4) % 4;
  while (text.size() % 4) text += pad;
  while (bin.size() % 4) bin.push_back(0);
  Bin out;
  out.u32(0x46546C67);
  out.u32(2);
  out.u32(uint32_t(12 + 8 + text.size() + 8 + bin.size()));
  out.u32(uint32_t(text.size()));
  out.u32(0x4E4F534A);
  out.b.insert(out.b.end(), text.begin(), text.end());
  out.u32(uint32_t(bin.size()));
  out.u32(0x004E4942);
  out.b.insert(out.b.end(), bin.begin(), bin.end());
  return out.b;
}

TEST_F(gltfHostile, GlbBuiltHere) {
  Bin b;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b.f32(f);
  for (uint16_t i : {0, 1, 2}) b.u16(i);
  json j = triangle();
  j["nodes"][0]["translation"] = {0, 0, 7};
  Scene s = loadGltf(dir.write("built.glb", makeGlb(j, b.b, ' ')));
  ASSERT_EQ(s.draws.size(), 1u);
  expectVec(s.boundsMax, {1, 1, 7});
  EXPECT_TRUE(s.warnings.empty());
  // NUL padding of the JSON chunk (a known exporter bug) is tolerated with a warning.
  size_t nulTests = 0;
  for (int extra = 0; extra < 4; ++extra) {
    j["asset"]["generator"] = std::string(size_t(extra) + 1, 'x');
    size_t padded = 0;
    s = loadGltf(dir.write("nul.glb", makeGlb(j, b.b, '\0', &padded)));
    EXPECT_EQ(s.draws.size(), 1u);
    EXPECT_EQ(hasWarning(s, "NUL"), padded > 0) << extra;
    nulTests += padded > 0;
  }
  EXPECT_EQ(nulTests, 3u);
  // Only buffer 0 may use the BIN chunk.
  json two = j;
  two["buffers"] = json::array({json{{"byteLength", 44}}, json{{"byteLength", 4}}});
  EXPECT_CONTAINS(loadError(dir.write("twobuf.glb", makeGlb(two, b.b, ' ', nullptr, false))),
                  "twobuf.glb: buffer 1: has no uri (only buffer 0 may use the GLB's BIN chunk)");
  two["buffers"] = json::array({json{{"byteLength", 48}}});
  EXPECT_CONTAINS(loadError(dir.write("binshort.glb", makeGlb(two, b.b, ' ', nullptr, false))),
                  "buffer 0: byteLength 48 is larger than the GLB's BIN chunk (44 bytes)");
}

TEST_F(gltfHostile, InstancingDoesNotHangBounds) {
  // 1000 nodes instancing one 69999-vertex primitive (zeros, no bufferView): 7e7 vertex
  // transforms for exact bounds, so the loader transforms the primitive's box instead.
  json j = triangle();
  j["accessors"][0] = json::parse(R"({"componentType": 5126, "count": 69999, "type": "VEC3"})");
  j["meshes"][0]["primitives"][0].erase("indices");
  j["nodes"] = json::array();
  j["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 1000; ++i) {
    j["nodes"].push_back(json{{"mesh", 0}, {"translation", {i, 0, 0}}});
    j["scenes"][0]["nodes"].push_back(i);
  }
  const Scene s = loadGltf(dir.write("instances.gltf", j.dump()));
  EXPECT_EQ(s.draws.size(), 1000u);
  EXPECT_TRUE(hasWarning(s, "conservative"));
  expectVec(s.boundsMin, {0, 0, 0});
  expectVec(s.boundsMax, {999, 0, 0});
}

TEST_F(gltfHostile, TruncatedGlb) {
  std::vector<uint8_t> glb =
      readFile(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  ASSERT_GT(glb.size(), 100000u);
  for (size_t cut : {size_t(5), size_t(16), size_t(1000), size_t(100000), glb.size() - 1}) {
    const std::string msg =
        loadError(dir.write("cut.glb", std::vector<uint8_t>(glb.begin(), glb.begin() + long(cut))));
    EXPECT_CONTAINS(msg, "cut.glb");
    EXPECT_CONTAINS(msg, "GLB");
  }
}

TEST_F(gltfHostile, GlbBinChunkLengthOverstated) {
  // tinygltf 2.7 checks the BIN chunk against the file size without its 8-byte header: this
  // chunk would read 8 bytes past the file if the loader did not check it first.
  std::vector<uint8_t> glb =
      readFile(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  uint32_t jsonLen;
  std::memcpy(&jsonLen, glb.data() + 12, 4);
  const size_t at = 20 + jsonLen;
  uint32_t binLen;
  std::memcpy(&binLen, glb.data() + at, 4);
  binLen += 8;
  std::memcpy(glb.data() + at, &binLen, 4);
  const std::string msg = loadError(dir.write("overstated.glb", glb));
  EXPECT_CONTAINS(msg, "overstated.glb");
  EXPECT_CONTAINS(msg, "GLB BIN chunk");
}

TEST_F(gltfHostile, GlbBadVersionAndMagic) {
  std::vector<uint8_t> glb =
      readFile(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  glb[4] = 1;
  EXPECT_CONTAINS(loadError(dir.write("v1.glb", glb)), "version 1");
  glb[0] = 'x';
  EXPECT_CONTAINS(loadError(dir.write("magic.glb", glb)), "magic");
}

TEST_F(gltfHostile, CorruptJson) {
  std::string msg = loadError(
      dir.write("corrupt.gltf", std::string(R"({"asset": {"version": "2.0"}, "nodes": [)")));
  EXPECT_CONTAINS(msg, "corrupt.gltf");
  EXPECT_CONTAINS(msg, "JSON");
  msg = loadError(dir.write("empty.gltf", std::string()));
  EXPECT_CONTAINS(msg, "empty.gltf: JSON");
  EXPECT_CONTAINS(loadError(dir.write("array.gltf", std::string("[1, 2, 3]"))), "not an object");
  EXPECT_CONTAINS(loadError(dir.write("nover.gltf", std::string(R"({"asset": {}})"))), "asset");
  EXPECT_CONTAINS(loadError(dir.write("v1.gltf", std::string(R"({"asset": {"version": "1.0"}})"))),
                  "1.0");
}

TEST_F(gltfHostile, DeepNesting) {
  json j = triangle();
  std::string text = j.dump();
  text.pop_back();
  text += ",\"extras\":" + std::string(100000, '[') + std::string(100000, ']') + "}";
  const std::string msg = loadError(dir.write("deep.gltf", text));
  EXPECT_CONTAINS(msg, "deep.gltf: JSON");
  EXPECT_CONTAINS(msg, "nesting");
}

TEST_F(gltfHostile, WrongTypes) {
  json j = triangle();
  j["accessors"][0]["count"] = -3;
  EXPECT_CONTAINS(errorOf("negcount.gltf", j), "accessor 0");
  j = triangle();
  j["accessors"][0]["count"] = "three";
  EXPECT_CONTAINS(errorOf("strcount.gltf", j), "accessor 0: 'count'");
  j = triangle();
  j["nodes"] = json::object();
  EXPECT_CONTAINS(errorOf("nodesobj.gltf", j), "'nodes' is not an array");
  j = triangle();
  j["nodes"][0]["matrix"] = {1, 2, 3};
  EXPECT_CONTAINS(errorOf("matrix3.gltf", j), "node 0: 'matrix'");
  j = triangle();
  j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 1.5;
  EXPECT_CONTAINS(errorOf("floatindex.gltf", j), "mesh 0 primitive 0 attributes");
}

TEST_F(gltfHostile, AccessorPastBufferView) {
  json j = triangle();
  j["accessors"][0]["count"] = 5000;
  const std::string msg = errorOf("scene.gltf", j);
  EXPECT_CONTAINS(msg, "scene.gltf: accessor 0: count 5000 runs past bufferView 0");
  j = triangle();
  j["accessors"][0]["byteOffset"] = 4;  // 4 + 36 > 36
  EXPECT_CONTAINS(errorOf("offset.gltf", j), "accessor 0");
  j = triangle();
  j["bufferViews"][0]["byteStride"] = 8;  // smaller than a VEC3 float
  EXPECT_CONTAINS(errorOf("stride.gltf", j), "byteStride 8 is smaller");
}

TEST_F(gltfHostile, BufferViewPastBuffer) {
  json j = triangle();
  j["bufferViews"][1]["byteLength"] = 100;
  const std::string msg = errorOf("view.gltf", j);
  EXPECT_CONTAINS(msg, "view.gltf: bufferView 1");
  EXPECT_CONTAINS(msg, "runs past buffer 0");
  j = triangle();
  j["bufferViews"][1]["buffer"] = 3;
  EXPECT_CONTAINS(errorOf("viewbuf.gltf", j), "bufferView 1: buffer 3 does not exist");
}

TEST_F(gltfHostile, IndexPastVertexCount) {
  const std::string msg = errorOf("index.gltf", triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 7}));
  EXPECT_CONTAINS(msg, "index.gltf: mesh 0 primitive 0 indices");
  EXPECT_CONTAINS(msg, "index 7");
  EXPECT_CONTAINS(msg, "vertex count 3");
}

TEST_F(gltfHostile, NodeCycleAndTwoParents) {
  json j = triangle();
  j["nodes"] = json::parse(R"([{"mesh": 0}, {"children": [2]}, {"children": [1]}])");
  std::string msg = errorOf("cycle.gltf", j);
  EXPECT_CONTAINS(msg, "cycle.gltf: node 1: node hierarchy has a cycle (1 -> 2 -> 1)");
  j["nodes"] = json::parse(R"([{"mesh": 0, "children": [0]}])");
  EXPECT_CONTAINS(errorOf("self.gltf", j), "node 0: node hierarchy has a cycle");
  j["nodes"] = json::parse(R"([{"mesh": 0, "children": [2]}, {"children": [2]}, {}])");
  j["scenes"][0]["nodes"] = {0, 1};
  msg = errorOf("parents.gltf", j);
  EXPECT_CONTAINS(msg, "parents.gltf: node 2: has two parents (nodes 0 and 1)");
  j["nodes"] = json::parse(R"([{"mesh": 0, "children": [1]}, {}])");
  j["scenes"][0]["nodes"] = {0, 1};
  EXPECT_CONTAINS(errorOf("notroot.gltf", j), "scene 0: node 1 is not a root node");
}

TEST_F(gltfHostile, IndicesOutOfRange) {
  json j = triangle();
  j["nodes"][0]["mesh"] = 5;
  EXPECT_CONTAINS(errorOf("mesh.gltf", j), "node 0: mesh 5 does not exist");
  j = triangle();
  j["nodes"][0]["camera"] = 0;
  EXPECT_CONTAINS(errorOf("camera.gltf", j), "node 0: camera 0 does not exist");
  j = triangle();
  j["nodes"][0]["children"] = {9};
  EXPECT_CONTAINS(errorOf("child.gltf", j), "node 0: child 9 does not exist");
  j = triangle();
  j["scene"] = 4;
  EXPECT_CONTAINS(errorOf("sceneidx.gltf", j), "scene: scene 4 does not exist");
  j = triangle();
  j["scenes"][0]["nodes"] = {7};
  EXPECT_CONTAINS(errorOf("scenenode.gltf", j), "scene 0: node 7 does not exist");
  j = triangle();
  j["meshes"][0]["primitives"][0]["material"] = 3;
  EXPECT_CONTAINS(errorOf("material.gltf", j), "mesh 0 primitive 0: material 3 does not exist");
  j = triangle();
  j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 9;
  EXPECT_CONTAINS(errorOf("attr.gltf", j), "accessor 9 does not exist");
  j = triangle();
  j["meshes"][0]["primitives"][0]["indices"] = 5;
  EXPECT_CONTAINS(errorOf("indicesidx.gltf", j),
                  "mesh 0 primitive 0 indices: accessor 5 does not exist");
  j = triangle();
  j["accessors"][1].erase("bufferView");
  EXPECT_CONTAINS(errorOf("indicesview.gltf", j),
                  "mesh 0 primitive 0 indices (accessor 1): has no bufferView");
  j = triangle();
  j["accessors"][0]["bufferView"] = 12;
  EXPECT_CONTAINS(errorOf("accview.gltf", j), "accessor 0: bufferView 12 does not exist");
  j = triangle();
  j["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 2}}}])");
  EXPECT_CONTAINS(errorOf("texture.gltf", j),
                  "material 0 baseColorTexture: texture 2 does not exist");
  j["textures"] = json::parse(R"([{"source": 4}, {}, {}])");
  EXPECT_CONTAINS(errorOf("source.gltf", j), "texture 0: source image 4 does not exist");
  j["textures"] = json::parse(R"([{"sampler": 1}, {}, {}])");
  EXPECT_CONTAINS(errorOf("sampleridx.gltf", j), "texture 0: sampler 1 does not exist");
  j["samplers"] = json::parse(R"([{"magFilter": 9987}, {}])");
  EXPECT_CONTAINS(errorOf("samplerenum.gltf", j), "sampler 0: magFilter 9987");
}

TEST_F(gltfHostile, PrimitiveRestartIndicesWarnNamingTheAccessor) {
  // UNSIGNED_BYTE indices [255, 0, 0, 1, 2, 3] over 256 vertices: 255 is a valid vertex index but
  // also the primitive-restart value, which glTF forbids (validator:
  // ACCESSOR_INDEX_PRIMITIVE_RESTART). The bytes are written as three little-endian u16 values.
  std::vector<float> pos(256 * 3, 0.0f);
  pos[255 * 3 + 1] = 1.0f;
  pos[1 * 3] = 1.0f;
  json j = triangle(pos, {0x00FF, 0x0100, 0x0302});
  j["bufferViews"][0]["byteLength"] = 256 * 12;
  j["bufferViews"][1]["byteOffset"] = 256 * 12;
  j["accessors"][0]["count"] = 256;
  j["accessors"][1]["componentType"] = 5121;
  j["accessors"][1]["count"] = 6;
  const Scene s = loadGltf(dir.write("restart8.gltf", j.dump()));
  EXPECT_TRUE(hasWarning(s,
                         "mesh 0 primitive 0 indices (accessor 1): 1 index value(s) equal the "
                         "primitive-restart value 255 (first at position 0)"));
  // The same file with index 254 instead: no warning.
  json ok = triangle(pos, {0x00FE, 0x0100, 0x0302});
  ok["bufferViews"] = j["bufferViews"];
  ok["accessors"] = j["accessors"];
  EXPECT_FALSE(hasWarning(loadGltf(dir.write("norestart8.gltf", ok.dump())), "primitive-restart"));
  // UNSIGNED_INT 2^32 - 1 is never a valid vertex index: the error says what the value is.
  json j32 = triangle({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0xFFFF, 0xFFFF, 1, 0, 2, 0});
  j32["bufferViews"][1]["byteLength"] = 12;
  j32["accessors"][1]["componentType"] = 5125;
  EXPECT_CONTAINS(errorOf("restart32.gltf", j32),
                  "index 4294967295 at position 0 is past the "
                  "vertex count 3 (it is also the "
                  "primitive-restart value");
}

TEST_F(gltfHostile, IllegalComponentTypes) {
  json j = triangle();
  j["accessors"][0]["componentType"] = 5123;  // POSITION as UNSIGNED_SHORT without quantization
  std::string msg = errorOf("postype.gltf", j);
  EXPECT_CONTAINS(msg, "mesh 0 primitive 0 POSITION (accessor 0)");
  EXPECT_CONTAINS(msg, "UNSIGNED_SHORT");
  j["extensionsUsed"] = {"KHR_mesh_quantization"};  // ... which allows it
  const Scene s = loadGltf(dir.write("quantized.gltf", j.dump()));
  EXPECT_EQ(s.meshes[0].primitives[0].positions.size(), 3u);
  j = triangle();
  j["accessors"][1]["componentType"] = 5122;  // SHORT indices
  EXPECT_CONTAINS(errorOf("idxshort.gltf", j),
                  "mesh 0 primitive 0 indices (accessor 1): componentType SHORT");
  j = triangle();
  j["accessors"][1]["componentType"] = 5124;  // INT is not a glTF 2.0 component type
  EXPECT_CONTAINS(errorOf("int.gltf", j), "accessor 1: componentType 5124");
  j = triangle();
  j["accessors"][0]["normalized"] = true;
  EXPECT_CONTAINS(errorOf("normfloat.gltf", j), "accessor 0: normalized");
  j = triangle();
  j["meshes"][0]["primitives"][0]["mode"] = 9;
  EXPECT_CONTAINS(errorOf("mode.gltf", j), "mesh 0 primitive 0: mode 9");
  j = triangle();
  j["accessors"].push_back(
      json::parse(R"({"bufferView": 0, "componentType": 5126, "count": 2, "type": "VEC3"})"));
  j["meshes"][0]["primitives"][0]["attributes"]["NORMAL"] = 2;
  EXPECT_CONTAINS(errorOf("count.gltf", j), "has 2 elements but POSITION has 3");
}

TEST_F(gltfHostile, SparseOutOfRange) {
  json j = triangle();
  // Sparse indices into the index buffer view (u16 values 0, 1, 2): count 3 of a 3-vertex accessor.
  j["accessors"][0]["sparse"] = json::parse(
      R"({"count": 1, "indices": {"bufferView": 1, "componentType": 5123, "byteOffset": 4}, "values": {"bufferView": 0}})");
  EXPECT_NO_THROW(loadGltf(dir.write("sparseok.gltf", j.dump())));
  j["accessors"][0]["count"] = 2;
  j["accessors"][0]["sparse"]["indices"]["byteOffset"] = 4;  // index 2 >= count 2
  std::string msg = errorOf("sparseidx.gltf", j);
  EXPECT_CONTAINS(msg, "accessor 0 sparse: index 2");
  j = triangle();
  j["accessors"][0]["sparse"] = json::parse(
      R"({"count": 3, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 1}})");
  EXPECT_CONTAINS(errorOf("sparseval.gltf", j), "accessor 0 sparse: values");
  j["accessors"][0]["sparse"] = json::parse(
      R"({"count": 9, "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}})");
  EXPECT_CONTAINS(errorOf("sparsecount.gltf", j), "accessor 0 sparse: count 9");
  j["accessors"][0]["sparse"] = json::parse(
      R"({"count": 1, "indices": {"bufferView": 1, "componentType": 5126}, "values": {"bufferView": 0}})");
  EXPECT_CONTAINS(errorOf("sparsetype.gltf", j), "accessor 0 sparse: indices componentType 5126");
}

TEST_F(gltfHostile, MissingExternalBin) {
  json j = triangle();
  j["buffers"][0]["uri"] = "missing.bin";
  const std::string msg = errorOf("extbin.gltf", j);
  EXPECT_CONTAINS(msg, "extbin.gltf: buffer 0");
  EXPECT_CONTAINS(msg, "missing.bin");
  EXPECT_CONTAINS(msg, "No such file");
  // A .bin that is too short, one that is a FIFO (must not block), a URL, an absolute path.
  dir.write("short.bin", std::string(10, '\0'));
  j["buffers"][0]["uri"] = "short.bin";
  EXPECT_CONTAINS(errorOf("short.gltf", j),
                  "buffer 0: 'short.bin' has 10 bytes but byteLength is 44");
  ASSERT_EQ(mkfifo((dir.path / "fifo.bin").c_str(), 0600), 0);
  j["buffers"][0]["uri"] = "fifo.bin";
  EXPECT_CONTAINS(errorOf("fifo.gltf", j), "not a regular file");
  j["buffers"][0]["uri"] = "https://example.com/x.bin";
  EXPECT_CONTAINS(errorOf("url.gltf", j),
                  "buffer 0: URI 'https://example.com/x.bin' has the scheme 'https'");
  j["buffers"][0]["uri"] = "/etc/passwd";
  EXPECT_CONTAINS(errorOf("abs.gltf", j), "absolute path");
  // A longer .bin is fine (glTF only needs byteLength bytes).
  Bin b;
  for (float f : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) b.f32(f);
  for (uint16_t i : {0, 1, 2, 0}) b.u16(i);
  b.b.resize(100, 0xAB);
  dir.write("long.bin", b.b);
  j["buffers"][0]["uri"] = "long.bin";
  EXPECT_EQ(loadGltf(dir.write("long.gltf", j.dump())).draws.size(), 1u);
}

TEST_F(gltfHostile, DataUriBuffers) {
  json j = triangle();
  j["buffers"][0]["byteLength"] = 48;
  EXPECT_CONTAINS(errorOf("datalen.gltf", j),
                  "buffer 0: data: URI holds 44 bytes but byteLength is 48");
  j = triangle();
  j["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@";
  EXPECT_CONTAINS(errorOf("datachar.gltf", j), "buffer 0: invalid base64");
  j["buffers"][0]["uri"] = "data:application/x-whatever;base64,AAAA";
  EXPECT_CONTAINS(errorOf("datamime.gltf", j), "buffer 0: data: URI");
  j = triangle();
  j["buffers"][0].erase("uri");
  EXPECT_CONTAINS(errorOf("nouri.gltf", j), "buffer 0: has no uri");
}

TEST_F(gltfHostile, MissingImageFile) {
  json j = triangle();
  j["images"] = json::parse(R"([{"uri": "nothere.png"}])");
  const std::string msg = errorOf("noimage.gltf", j);
  EXPECT_CONTAINS(msg, "noimage.gltf: image 0");
  EXPECT_CONTAINS(msg, "nothere.png");
  LoadOptions opt;
  opt.loadImages = false;  // then images are not opened at all
  EXPECT_EQ(loadGltf(dir.path / "noimage.gltf", opt).images[0].uri, "nothere.png");
  dir.write("garbage.png", std::string("\x89PNG\r\n\x1a\n garbage garbage garbage"));
  j["images"][0]["uri"] = "garbage.png";
  EXPECT_CONTAINS(errorOf("garbage.gltf", j), "image 0: 'garbage.png'");
  j["images"][0] = json::parse(R"({"bufferView": 7, "mimeType": "image/png"})");
  EXPECT_CONTAINS(errorOf("imageview.gltf", j), "image 0: bufferView 7 does not exist");
  j["images"][0] = json::parse(R"({"bufferView": 0, "mimeType": "image/png"})");  // float data
  EXPECT_CONTAINS(errorOf("imagebytes.gltf", j), "image 0: bufferView 0");
}

uint32_t crc32(const uint8_t* p, size_t n, uint32_t crc = 0xFFFFFFFFu) {
  for (size_t i = 0; i < n; ++i) {
    crc ^= p[i];
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc;
}

/// A PNG signature + IHDR (valid CRC) claiming w x h RGBA8, + an empty IDAT + IEND.
std::vector<uint8_t> pngHeaderOnly(uint32_t w, uint32_t h) {
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  auto be32 = [&](uint32_t v) {
    for (int k = 3; k >= 0; --k) png.push_back(uint8_t(v >> (8 * k)));
  };
  auto chunk = [&](const char* type, const std::vector<uint8_t>& data) {
    be32(uint32_t(data.size()));
    const size_t start = png.size();
    png.insert(png.end(), type, type + 4);
    png.insert(png.end(), data.begin(), data.end());
    be32(crc32(png.data() + start, png.size() - start) ^ 0xFFFFFFFFu);
  };
  std::vector<uint8_t> ihdr;
  for (uint32_t v : {w, h})
    for (int k = 3; k >= 0; --k) ihdr.push_back(uint8_t(v >> (8 * k)));
  ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});
  chunk("IHDR", ihdr);
  chunk("IDAT", {0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01});
  chunk("IEND", {});
  return png;
}

TEST_F(gltfHostile, HugeImageHeaderFailsFast) {
  json j = triangle();
  dir.write("huge.png", pngHeaderOnly(100000, 100000));
  dir.write("huge.hdr", std::string("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 100000 +X 100000\n") +
                            std::string(16, '\x01'));
  for (const char* name : {"huge.png", "huge.hdr"}) {
    j["images"] = json::array({json{{"uri", name}}});
    const std::string msg = errorOf("huge.gltf", j);
    EXPECT_CONTAINS(msg, "huge.gltf: image 0");
    EXPECT_CONTAINS(msg, "100000x100000");
    EXPECT_CONTAINS(msg, "maxImagePixels");
  }
  // The same PNG embedded as a data: URI.
  j["images"] = json::array(
      {json{{"uri", "data:image/png;base64," + base64(pngHeaderOnly(100000, 100000))}}});
  EXPECT_CONTAINS(errorOf("hugedata.gltf", j), "100000x100000");
}

TEST_F(gltfHostile, UnsupportedRequiredExtension) {
  json j = triangle();
  j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  const std::string msg = errorOf("draco.gltf", j);
  EXPECT_CONTAINS(msg,
                  "draco.gltf: extensionsRequired: unsupported required extension "
                  "'KHR_draco_mesh_compression'");
  j.erase("extensionsRequired");  // used only: a warning
  const Scene s = loadGltf(dir.write("dracoused.gltf", j.dump()));
  EXPECT_TRUE(hasWarning(s, "KHR_draco_mesh_compression"));
}

TEST_F(gltfHostile, NanPositionLoadsWithWarning) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Scene s = loadGltf(dir.write("nan.gltf", triangle({0, 0, 0, nan, 0, 0, 0, inf, 2}).dump()));
  ASSERT_EQ(s.meshes[0].primitives[0].positions.size(), 3u);
  EXPECT_TRUE(std::isnan(s.meshes[0].primitives[0].positions[1].x)) << "kept";
  EXPECT_TRUE(hasWarning(s, "NaN")) << (s.warnings.empty() ? "" : s.warnings[0]);
  expectVec(s.boundsMin, glm::vec3(0));  // only the finite vertex counts
  expectVec(s.boundsMax, glm::vec3(0));
}

TEST_F(gltfHostile, HugeCountWithoutBufferViewDoesNotAllocate) {
  json j = triangle();
  // 50 million zero normals (600 MB) from a few bytes of JSON: over the decode budget.
  j["accessors"].push_back(
      json::parse(R"({"componentType": 5126, "count": 50000000, "type": "VEC3"})"));
  j["accessors"][0]["count"] = 3;
  j["meshes"][0]["primitives"][0]["attributes"] = {{"POSITION", 2}};
  const std::string msg = errorOf("zeros.gltf", j);
  EXPECT_CONTAINS(msg, "zeros.gltf: mesh 0 primitive 0");
  EXPECT_CONTAINS(msg, "budget");
  j["accessors"][2]["count"] = uint64_t(1) << 50;
  EXPECT_CONTAINS(errorOf("absurd.gltf", j), "accessor 2: count");
}

TEST_F(gltfHostile, BadCamerasAndMaterials) {
  json j = triangle();
  j["cameras"] =
      json::parse(R"([{"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}}])");
  EXPECT_CONTAINS(errorOf("yfov.gltf", j), "camera 0: yfov");
  j["cameras"] = json::parse(R"([{"type": "fisheye"}])");
  EXPECT_CONTAINS(errorOf("fisheye.gltf", j), "camera 0: type \"fisheye\"");
  j["cameras"] = json::parse(
      R"([{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 1, "zfar": 0.5}}])");
  EXPECT_CONTAINS(errorOf("ortho.gltf", j), "camera 0: zfar");
  j = triangle();
  j["materials"] = json::parse(R"([{"alphaMode": "CUTOUT"}])");
  EXPECT_CONTAINS(errorOf("alpha.gltf", j), "material 0: alphaMode \"CUTOUT\"");
  j["materials"] = json::parse(R"([{"pbrMetallicRoughness": {"baseColorFactor": [1, 1]}}])");
  EXPECT_CONTAINS(errorOf("factor.gltf", j), "material 0: 'baseColorFactor'");
  j["nodes"][0]["rotation"] = {0, 0, 0, 0};
  j.erase("materials");
  EXPECT_CONTAINS(errorOf("quat.gltf", j), "node 0: rotation is not a unit quaternion");
}

TEST(gltfImageIo, Sniff) {
  const std::vector<uint8_t> png = unbase64(kRgbaPngBase64);
  EXPECT_EQ(sniffImageFormat(png.data(), png.size()), "png");
  const uint8_t jpg[] = {0xFF, 0xD8, 0xFF, 0xE0};
  EXPECT_EQ(sniffImageFormat(jpg, 4), "jpg");
  EXPECT_EQ(sniffImageFormat(png.data(), 3), "");
  EXPECT_THROW(decodeImage(png.data(), 0, "", 100), ImageDecodeError);
  const uint8_t junk[] = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_THROW(decodeImage(junk, 8, "", 100), ImageDecodeError);
}

TEST(gltfLoadError, FieldsAndMessage) {
  const LoadError e("a/b.gltf", "node 4", "node hierarchy has a cycle");
  EXPECT_STREQ(e.what(), "a/b.gltf: node 4: node hierarchy has a cycle");
  EXPECT_EQ(e.file(), "a/b.gltf");
  EXPECT_EQ(e.element(), "node 4");
  const std::runtime_error& base = e;
  EXPECT_NE(std::string(base.what()).find("cycle"), std::string::npos);
}

}  // namespace
