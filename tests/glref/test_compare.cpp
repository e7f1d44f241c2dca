// GPU parity (glref/compare_scene.h, `tessera compare`): tessera against OpenGL on Mesa llvmpipe,
// the same scene in the GL convention. Coverage is identical; every debug view with a GL
// counterpart and every technique with a GLSL twin agrees within the tolerance stated here
// (measured on this machine's llvmpipe, LLVM 15; docs/debugging.md lists the figures); and a
// functor ported with a half-texel slip is caught. The reference is independent of tessera: the
// GLSL sources beside each technique, run by Mesa.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "gl_or_skip.h"
#include "tessera/glref/compare_scene.h"
#include "tessera/glref/glref.h"
#include "tessera/imagecompare/report.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/scene.h"
#include "unlit.h"  // docs/examples/compare_my_shader: a user's technique and its GLSL

using namespace tessera;
using namespace tessera::scene;

namespace {

const std::string kSource = TESSERA_SOURCE_DIR;
const std::string kBox = kSource + "/scenes/assets/models/BoxTextured/BoxTextured.gltf";
const std::string kMirror =
    kSource + "/scenes/assets/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb";
const std::string kSphere = kSource + "/scenes/generated/UvSphere.gltf";
const std::string kPlane = kSource + "/scenes/generated/Plane.gltf";
const std::string kVenice =
    kSource + "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";
const std::string kCobbles = kSource + "/scenes/generated/cobblestones.png";
const std::string kSpheres = kSource + "/scenes/generated/floating_spheres.png";

class Compare : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!glref::Context::create(&why)) TESSERA_NO_GL_REFERENCE(why);
  }
};

RenderSettings settingsFor(View view, const std::string& technique = "lit",
                           std::map<std::string, std::string> params = {}) {
  RenderSettings s;
  s.width = 160;
  s.height = 120;
  s.convention = Convention::gl;
  s.view = view;
  s.technique = technique;
  s.params = std::move(params);
  return s;
}

}  // namespace

TEST_F(Compare, CoverageIsIdenticalInTheGlConvention) {
  for (const std::string& model : {kBox, kMirror, kSphere}) {
    const Scene scene = loadGltf(model);
    const glref::SceneComparison c =
        glref::compareScene(scene, settingsFor(View::primitive), -1, Threshold::exact(), 5);
    EXPECT_EQ(c.result.identical, c.result.pixels) << model << "\n" << summary(c.result);
    EXPECT_TRUE(c.result.passed);
  }
}

TEST_F(Compare, EveryViewAgreesWithinItsTolerance) {
  // tol in 1/255 steps (8-bit views), then the fraction of pixels that must lie within it.
  struct Case {
    View view;
    double tol, minMatch;
  };
  const Case cases[] = {
      {View::basecolor, 1, 0.97},  // up to 11/255 where llvmpipe's LOD (0..0.04 levels lower)
                                   // mixes mips of a high-contrast texture otherwise
      {View::uv, 1, 1.0},
      {View::normal, 0, 1.0},
      {View::depth, 1, 1.0},
      {View::primitive, 0, 1.0},
      {View::lod, 2, 1.0},  // llvmpipe's LOD, / 8
  };
  const Scene scene = loadGltf(kBox);
  for (const Case& k : cases) {
    const glref::SceneComparison c = glref::compareScene(
        scene, settingsFor(k.view), -1, Threshold::tolerance(k.tol).withMinMatch(k.minMatch), 3);
    std::printf("view %-9s within %g/255: %.5f (identical %.5f)\n", viewName(k.view), k.tol,
                c.result.matchFraction(), double(c.result.identical) / double(c.result.pixels));
    EXPECT_TRUE(c.result.passed) << viewName(k.view) << "\n" << summary(c.result);
  }
}

TEST_F(Compare, EveryTechniqueAgreesWithItsGlsl) {
  // Float targets: tol is absolute. Most agree within 0.02 on 99.5% of the pixels or more; the
  // environment-lit ones read HDR radiance of up to ~12 through cube LOD that llvmpipe takes
  // 0..0.04 levels lower, so their differences scale with the radiance.
  struct Case {
    std::string model, technique;
    std::map<std::string, std::string> params;
    bool env;
    double minMatch;
  };
  const std::map<std::string, std::string> cobbles = {{"height", kCobbles}, {"depth", "0.04"}};
  const Case cases[] = {
      {kBox, "lit", {}, false, 0.995},
      {kBox, "toon", {}, false, 0.995},
      {kMirror, "normalmap", {}, false, 0.995},
      {kMirror, "lit", {}, true, 0.96},
      {kMirror, "emnm", {}, true, 0.95},
      {kSphere, "parallax", cobbles, false, 0.995},
      {kSphere, "offset-limited", cobbles, false, 0.995},
      {kSphere, "pom", cobbles, false, 0.995},
      {kSphere, "relief", cobbles, false, 0.995},
      {kSphere, "cone", cobbles, false, 0.995},
      {kSphere, "relaxed-cone", cobbles, false, 0.995},
      {kSphere, "sphere-trace", cobbles, false, 0.995},
      {kSphere, "horizon", cobbles, false, 0.995},
      {kSphere, "dual-depth-relief", {{"height", kSpheres}, {"depth", "0.05"}}, false, 0.99},
      {kPlane, "relief-prewarp", cobbles, false, 0.99},
  };
  std::shared_ptr<const Environment> venice;
  for (const Case& k : cases) {
    const Scene scene = loadGltf(k.model);
    RenderSettings s = settingsFor(View::shaded, k.technique, k.params);
    if (k.model == kPlane) {  // plane-relief-prewarp.json's view, 34 degrees above the plane
      s.camera.eye = glm::vec3(0.0f, 0.9f, 1.6f);
      s.camera.centre = glm::vec3(0.0f);
      s.camera.up = glm::vec3(0.0f, 1.0f, 0.0f);
      s.camera.fovDegrees = 45.0f;
    }
    if (k.env) {
      if (!venice) venice = std::make_shared<const Environment>(loadEnvironment(kVenice, false));
      s.environment = venice;
    }
    const glref::SceneComparison c =
        glref::compareScene(scene, s, -1, Threshold::tolerance(0.02).withMinMatch(k.minMatch), 3);
    std::printf("%-17s within 0.02: %.5f (identical %.5f, PSNR %.1f dB)\n", k.technique.c_str(),
                c.result.matchFraction(), double(c.result.identical) / double(c.result.pixels),
                c.result.psnr);
    EXPECT_TRUE(c.result.passed) << k.technique << "\n" << summary(c.result);
  }
}

TEST_F(Compare, AHalfTexelSlipInAPortIsCaught) {
  // docs/examples/compare_my_shader: the faithful functor agrees with its GLSL within 2/255 on
  // 99% of the pixels; the same functor reading half a texel off does not.
  static const bool registered = [] {
    techniques::registerTechnique(unlit::technique("test-unlit"));
    techniques::registerTechnique(unlit::technique("test-unlit-misported", true));
    return true;
  }();
  (void)registered;
  const Scene scene = loadGltf(kBox);
  const Threshold agree = Threshold::tolerance(2.0 / 255.0).withMinMatch(0.99);
  RenderSettings s = settingsFor(View::shaded, "test-unlit", {{"brightness", "0.8"}});
  s.width = 320;
  s.height = 240;
  const glref::SceneComparison good = glref::compareScene(scene, s, -1, agree, 3);
  EXPECT_TRUE(good.result.passed) << summary(good.result);
  s.technique = "test-unlit-misported";
  const glref::SceneComparison bad = glref::compareScene(scene, s, -1, agree, 3);
  EXPECT_FALSE(bad.result.passed) << summary(bad.result);
  std::printf("faithful: %.5f within 2/255; mis-ported: %.5f\n", good.result.matchFraction(),
              bad.result.matchFraction());
}

TEST_F(Compare, ViewsAndConventionsItCannotCompareAreRefused) {
  const Scene scene = loadGltf(kBox);
  EXPECT_THROW(glref::compareScene(scene, settingsFor(View::overdraw), -1, {}, 1),
               glref::NotComparable);
  RenderSettings vk = settingsFor(View::uv);
  vk.convention = Convention::vulkan;
  EXPECT_THROW(glref::compareScene(scene, vk, -1, {}, 1), glref::NotComparable);
  EXPECT_THROW(glref::compareScene(scene, settingsFor(View::uv), 999, {}, 1), glref::NotComparable);
}
