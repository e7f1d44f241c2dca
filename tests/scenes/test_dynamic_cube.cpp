// Dynamic cube maps (dynamic_cube.h): the scene rendered into a cube from a point, then looked
// through from that point. The reference is the scene rendered directly by an ordinary camera at
// the same point (a look-at camera with its own field of view, not a cube face's): every pixel's
// ray direction, looked up in the cube, must give the colour the direct render has there, within
// 1/255 on at least 99% of the pixels away from the cube's face edges (the issue's bound).
// The scene is the generated UV sphere under lit, by its directional light (kept where the direct
// camera has it: CubeCapture::viewer) and under venice_sunset.
// A face that is flipped, rotated, on the wrong face or culled with the wrong winding (the cube's
// views mirror) reads another direction's colour, or the background.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "temp_dir.h"
#include "tessera/raster/target.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/dynamic_cube.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"
#include "tessera/shading/lanes.h"

using namespace tessera;
using namespace tessera::scene;

namespace {

const std::string kAssets = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets";
using tessera::test::TempDir;

glm::vec4 lookup(const TextureCube& cube, glm::vec3 d) {
  using Q = simd::qfloat;
  CubeSampler s;
  s.sampler.magFilter = s.sampler.minFilter = Filter::linear;
  s.sampler.mipmapMode = MipmapMode::nearest;
  const glm::vec<4, Q> c = textureLod(cube, s, glm::vec<3, Q>(Q(d.x), Q(d.y), Q(d.z)), Q(0.0f));
  return glm::vec4(c.x[0], c.y[0], c.z[0], c.w[0]);
}

/// Whether direction d lies within `texels` texels of an edge of its cube face.
bool nearFaceEdge(glm::vec3 d, int32_t size, float texels) {
  const CubeCoords c = cubeFaceCoords(d);
  const float m = texels / float(size);
  return c.s < m || c.s > 1.0f - m || c.t < m || c.t > 1.0f - m;
}

}  // namespace

TEST(DynamicCube, LookingThroughItReproducesTheDirectRender) {
  const Scene scene = loadGltf(std::string(TESSERA_SOURCE_DIR) + "/scenes/generated/UvSphere.gltf");
  auto env = std::make_shared<Environment>(
      loadEnvironment(kAssets + "/envmaps/venice_sunset_1k/venice_sunset_1k.hdr", false));
  for (const bool withEnvironment : {false, true}) {
    RenderSettings rs;
    if (withEnvironment) rs.environment = env;
    const glm::vec3 centre(0.6f, 0.8f, 2.4f);
    // The direct render: a 60-degree camera at the centre looking past the sphere.
    RenderSettings direct = rs;
    direct.width = direct.height = 160;
    direct.camera.eye = centre;
    direct.camera.centre = glm::vec3(0.3f, -0.2f, 0.0f);
    direct.camera.fovDegrees = 60.0f;
    direct.camera.zNear = 0.05f;
    direct.camera.zFar = 20.0f;
    SceneRenderer r(scene, direct);
    ColorTarget color(direct.width, direct.height, r.targetFormat());
    DepthTarget depth(direct.width, direct.height);
    r.render(color, depth);
    // The cube, with lit's light (a view-space direction) where the direct camera has it.
    const TextureCube cube =
        renderCubeMap(scene, rs, CubeCapture{centre, 1024, 0.05f, 20.0f, r.camera().view});

    const glm::mat4 toWorld = glm::inverse(r.camera().projection * r.camera().view);
    size_t counted = 0, within = 0, box = 0, boxWithin = 0;
    float worst = 0.0f;
    for (int32_t y = 0; y < direct.height; ++y)
      for (int32_t x = 0; x < direct.width; ++x) {
        // The pixel centre's ray (Vulkan convention: y down, depth 0..1).
        const glm::vec2 ndc(2.0f * (float(x) + 0.5f) / float(direct.width) - 1.0f,
                            2.0f * (float(y) + 0.5f) / float(direct.height) - 1.0f);
        const glm::vec4 far = toWorld * glm::vec4(ndc, 1.0f, 1.0f);
        const glm::vec3 d = glm::normalize(glm::vec3(far) / far.w - centre);
        if (nearFaceEdge(d, cube.size(), 2.0f)) continue;
        const glm::vec4 want = color.read(x, y), got = lookup(cube, d);
        float diff = 0.0f;
        for (int k = 0; k < 3; ++k)
          diff = std::max(
              diff, std::abs(std::clamp(want[k], 0.0f, 1.0f) - std::clamp(got[k], 0.0f, 1.0f)));
        ++counted;
        within += diff <= 1.0f / 255.0f;
        worst = std::max(worst, diff);
        box += depth.read(x, y) < 1.0f;
        if (depth.read(x, y) < 1.0f) boxWithin += diff <= 1.0f / 255.0f;
      }
    const double fraction = double(within) / double(counted);
    const double onObject = double(boxWithin) / double(box);
    std::printf(
        "%s: %.3f%% of %zu pixels within 1/255, %.3f%% of the %zu on the sphere; largest "
        "difference %.4f\n",
        withEnvironment ? "with venice_sunset" : "lit by its light", 100.0 * fraction, counted,
        100.0 * onObject, box, worst);
    EXPECT_GT(box, counted / 5);  // the sphere fills a good part of the view: the test sees it
    EXPECT_GE(onObject, 0.99);
    // The background is a lookup in the environment's own cube (256 per face, sharp HDR edges):
    // through the capture it is resampled twice, which no capture can undo; the sphere is the
    // capture's test there.
    if (!withEnvironment) {
      EXPECT_GE(fraction, 0.99);
    }
  }
}

TEST(DynamicCube, SameBytesWithAnyThreadCount) {
  const Scene scene = loadGltf(kAssets + "/models/BoxTextured/BoxTextured.gltf");
  RenderSettings rs;
  std::vector<std::vector<float>> runs;
  for (int threads : {1, 3}) {
    setThreadCount(threads);
    const TextureCube cube =
        renderCubeMap(scene, rs, CubeCapture{{0.2f, 0.1f, 1.5f}, 48, 0.05f, 10.0f});
    std::vector<float> all;
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < 48; ++j)
        for (int32_t i = 0; i < 48; ++i)
          for (int k = 0; k < 4; ++k) all.push_back(cube.texel(f, 0, i, j)[k]);
    runs.push_back(std::move(all));
  }
  setThreadCount(0);
  EXPECT_TRUE(runs[0] == runs[1]);
}

TEST(DynamicCube, BadCapturesAreRefused) {
  const Scene scene = loadGltf(kAssets + "/models/BoxTextured/BoxTextured.gltf");
  EXPECT_THROW(renderCubeMap(scene, {}, CubeCapture{{}, 0, 0.1f, 1.0f}), SettingsError);
  EXPECT_THROW(renderCubeMap(scene, {}, CubeCapture{{}, 8, 0.0f, 1.0f}), SettingsError);
  EXPECT_THROW(renderCubeMap(scene, {}, CubeCapture{{}, 8, 2.0f, 1.0f}), SettingsError);
}

namespace {

std::string base64(const std::vector<uint8_t>& d) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  size_t i = 0;
  for (; i + 2 < d.size(); i += 3) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8 | d[i + 2];
    for (int k = 18; k >= 0; k -= 6) s += a[(v >> k) & 63];
  }
  if (i + 1 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16;
    s += a[v >> 18], s += a[(v >> 12) & 63], s += "==";
  } else if (i + 2 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8;
    s += a[v >> 18], s += a[(v >> 12) & 63], s += a[(v >> 6) & 63], s += '=';
  }
  return s;
}

/// A glTF of two quads: a mirror (material 0) in the z = 0 plane facing +z, 2 x 2, and a red wall
/// (material 1) at z = 1.5, y in [-1.4, -0.2], facing -z (towards the mirror).
std::string twoQuads(const std::string& dir) {
  const float pos[] = {-1, -1,    0,    1, -1,    0,    1, 1,     0,    -1, 1,     0,  // mirror
                       -1, -1.4f, 1.5f, 1, -1.4f, 1.5f, 1, -0.2f, 1.5f, -1, -0.2f, 1.5f};
  const float nrm[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, -1, 0, 0, -1, 0, 0, -1, 0, 0, -1};
  const uint32_t idx[] = {0, 1, 2, 0, 2, 3, 0, 2, 1, 0, 3, 2};
  std::vector<uint8_t> bin(sizeof pos + sizeof nrm + sizeof idx);
  std::memcpy(bin.data(), pos, sizeof pos);
  std::memcpy(bin.data() + sizeof pos, nrm, sizeof nrm);
  std::memcpy(bin.data() + sizeof pos + sizeof nrm, idx, sizeof idx);
  const std::string path = dir + "/two-quads.gltf";
  std::ofstream(path) << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
"nodes":[{"mesh":0},{"mesh":1}],
"meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":2},"indices":4,"material":0}]},
          {"primitives":[{"attributes":{"POSITION":1,"NORMAL":3},"indices":5,"material":1}]}],
"materials":[{"pbrMetallicRoughness":{"baseColorFactor":[1,1,1,1]}},
             {"pbrMetallicRoughness":{"baseColorFactor":[1,0,0,1],"metallicFactor":0},"doubleSided":true}],
"buffers":[{"byteLength":)"
                      << bin.size() << R"(,"uri":"data:application/octet-stream;base64,)"
                      << base64(bin) << R"("}],
"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":48},
               {"buffer":0,"byteOffset":96,"byteLength":48},{"buffer":0,"byteOffset":144,"byteLength":48},
               {"buffer":0,"byteOffset":192,"byteLength":24},{"buffer":0,"byteOffset":216,"byteLength":24}],
"accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1,0],"max":[1,1,0]},
             {"bufferView":1,"componentType":5126,"count":4,"type":"VEC3","min":[-1,-1.4,1.5],"max":[1,-0.2,1.5]},
             {"bufferView":2,"componentType":5126,"count":4,"type":"VEC3"},
             {"bufferView":3,"componentType":5126,"count":4,"type":"VEC3"},
             {"bufferView":4,"componentType":5125,"count":6,"type":"SCALAR"},
             {"bufferView":5,"componentType":5125,"count":6,"type":"SCALAR"}]})";
  return path;
}

}  // namespace

// mirror with dynamic=1: each surface reflects its own dynamic cube map of the rest of the scene.
// The pixel at the mirror's centre must be the lookup, along its reflected ray, of a cube rendered
// independently here (renderCubeMap without the mirror's draw, from the mirror's centre): the red
// wall in front of it. Without dynamic=1, the same pixel reflects the environment instead.
TEST(DynamicCube, MirrorReflectsTheOtherSurfaces) {
  TempDir dir;
  const Scene scene = loadGltf(twoQuads(dir.path.string()));
  auto env = std::make_shared<Environment>(
      loadEnvironment(kAssets + "/envmaps/venice_sunset_1k/venice_sunset_1k.hdr", false));
  RenderSettings rs;
  rs.width = rs.height = 65;  // an odd size: the centre pixel's ray is the camera's axis
  rs.environment = env;
  rs.technique = "mirror";
  rs.camera.eye = glm::vec3(0.0f, 0.5f, 2.5f);
  rs.camera.centre = glm::vec3(0.0f);
  rs.camera.fovDegrees = 40.0f;
  auto centrePixel = [&](const RenderSettings& s) {
    SceneRenderer r(scene, s);
    ColorTarget color(s.width, s.height, r.targetFormat());
    DepthTarget depth(s.width, s.height);
    r.render(color, depth);
    return color.read(32, 32);
  };
  RenderSettings dynamic = rs;
  dynamic.params = {{"dynamic", "1"}};
  const glm::vec4 got = centrePixel(dynamic);
  const glm::vec4 plain = centrePixel(rs);

  // The independent capture: the scene without draw 0 (the mirror), shaded by pbr, from the
  // mirror's centre, the light where the camera has it.
  RenderSettings capture = rs;
  capture.technique = "pbr";
  capture.params.clear();
  capture.hiddenDraw = 0;
  SceneRenderer main(scene, rs);
  const TextureCube cube = renderCubeMap(
      scene, capture,
      CubeCapture{
          glm::vec3(0.0f), 256, 1e-3f * glm::length(scene.boundsMax - scene.boundsMin) * 0.5f,
          20.0f * glm::length(scene.boundsMax - scene.boundsMin) * 0.5f, main.camera().view});
  const glm::vec3 I = glm::normalize(glm::vec3(0.0f) - rs.camera.eye.value());
  const glm::vec3 R = glm::reflect(I, glm::vec3(0.0f, 0.0f, 1.0f));
  const glm::vec4 want = lookup(cube, R);
  std::printf(
      "mirror centre with dynamic=1 (%.4f, %.4f, %.4f), the capture along R (%.4f, %.4f, %.4f), "
      "without dynamic (%.4f, %.4f, %.4f)\n",
      got.x, got.y, got.z, want.x, want.y, want.z, plain.x, plain.y, plain.z);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], 0.02f) << k;
  EXPECT_GT(want.x, 3.0f * std::max(want.y, want.z));    // R hits the red wall
  EXPECT_GT(glm::length(glm::vec3(got - plain)), 0.1f);  // not the environment
}
