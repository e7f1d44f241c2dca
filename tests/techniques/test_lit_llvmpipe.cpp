// lit against its GLSL twin (techniques/include/tessera/techniques/lit.frag) on Mesa llvmpipe:
// the same surfaces (tessera::glref::SceneGL draws what SceneRenderer prepared: computed
// normals and tangents, decoded textures uploaded level by level), GL convention, RGBA32F
// targets, pixel by pixel. Two implementations of one definition: the remaining differences are
// llvmpipe's reduced-precision texture filtering and its approximate inversesqrt.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "llvmpipe_agreement.h"
#include "tessera/glref/scene_gl.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/render.h"

using namespace tessera;
using namespace tessera::scene;
using tessera::test::Agreement;
using tessera::test::compareWithGlsl;

namespace {

const std::string kAssets = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets";

}  // namespace

TEST(LitLlvmpipe, DirectionalLightAndNormalMaps) {
  GL_OR_SKIP(gl);
  RenderSettings rs;
  rs.width = 480;
  rs.height = 360;
  // Supplied tangents and mirrored UVs; generated tangents; a plain textured box.
  const Scene mirror =
      loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const Agreement a = compareWithGlsl(*gl, mirror, rs, "NormalTangentMirrorTest");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  const Scene tangents = loadGltf(kAssets + "/models/NormalTangentTest/NormalTangentTest.glb");
  const Agreement b = compareWithGlsl(*gl, tangents, rs, "NormalTangentTest");
  EXPECT_GE(b.fraction1(), 0.99);
  EXPECT_GE(b.fraction4(), 0.999);
  const Scene box = loadGltf(kAssets + "/models/BoxTextured/BoxTextured.gltf");
  rs.params = {{"light", "0.3,0.8,0.5"}, {"ambient", "0.3"}};
  const Agreement c = compareWithGlsl(*gl, box, rs, "BoxTextured, light=0.3,0.8,0.5 ambient=0.3");
  EXPECT_GE(c.fraction1(), 0.99);
  EXPECT_GE(c.fraction4(), 0.999);
}

TEST(LitLlvmpipe, FlightHelmetWithAlphaBlendingAndTheImageBasedLight) {
  GL_OR_SKIP(gl);
  RenderSettings rs;
  rs.width = 480;
  rs.height = 360;
  const Scene helmet = loadGltf(kAssets + "/models/FlightHelmet/FlightHelmet.gltf");
  const Agreement a = compareWithGlsl(*gl, helmet, rs, "FlightHelmet");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  rs.environment = std::make_shared<Environment>(
      loadEnvironment(kAssets + "/envmaps/venice_sunset_1k/venice_sunset_1k.hdr", false));
  const Agreement b = compareWithGlsl(*gl, helmet, rs, "FlightHelmet, venice_sunset environment");
  EXPECT_GE(b.fraction1(), 0.99);
  EXPECT_GE(b.fraction4(), 0.999);
}

// The worked example of docs/techniques.md: its GLSL (toon.frag with lit.vert) driven by the same
// generic protocol (parameters as uniforms of their names).
TEST(ToonLlvmpipe, BandsMatchTheGlsl) {
  GL_OR_SKIP(gl);
  RenderSettings rs;
  rs.width = 480;
  rs.height = 360;
  rs.technique = "toon";
  rs.params = {{"bands", "4"}};
  const Scene s = loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const Agreement a = compareWithGlsl(*gl, s, rs, "NormalTangentMirrorTest, bands=4");
  // Where n.l lies within rounding of a band's edge the two land in neighbouring bands: those
  // pixels differ by a whole band, so the bound is on how many there are.
  EXPECT_GE(a.fraction1(), 0.99);
}

// normalmap (normalmap.vert and normalmap.frag) through the same protocol, with its highlight:
// supplied tangents and mirrored uvs, where the tangent-space vectors flip with the frame.
TEST(NormalMapLlvmpipe, TangentSpaceLightingMatchesTheGlsl) {
  GL_OR_SKIP(gl);
  RenderSettings rs;
  rs.width = 480;
  rs.height = 360;
  rs.technique = "normalmap";
  const Scene s = loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const Agreement a = compareWithGlsl(*gl, s, rs, "NormalTangentMirrorTest");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  // The highlight magnifies llvmpipe's approximate pow (exp2 and log2 in reduced precision) in
  // its steep flanks: fewer pixels within 1/255, as many within 4/255.
  rs.params = {{"specular", "0.5"}, {"shininess", "24"}};
  const Agreement b = compareWithGlsl(*gl, s, rs, "NormalTangentMirrorTest, specular=0.5");
  EXPECT_GE(b.fraction1(), 0.98);
  EXPECT_GE(b.fraction4(), 0.999);
}

// emnm (emnm.frag with lit.vert): the normal-mapped reflection vector into the environment, the
// cube's level of detail from its quad derivatives on both sides, and the half-diffuse variant.
TEST(EmnmLlvmpipe, NormalMappedReflectionsMatchTheGlsl) {
  GL_OR_SKIP(gl);
  RenderSettings rs;
  rs.width = 480;
  rs.height = 360;
  rs.technique = "emnm";
  rs.environment = std::make_shared<Environment>(
      loadEnvironment(kAssets + "/envmaps/venice_sunset_1k/venice_sunset_1k.hdr", false));
  const Scene s = loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  // A mirror magnifies the normal's last bits (llvmpipe's approximate inversesqrt and its
  // reduced-precision filtering of the 8-bit normal map) into the HDR environment's sharp edges:
  // the stated agreement is lower than a diffuse technique's (measured: 94.6% within 1/255,
  // 97.9% within 4/255; with textureLod(r, 0) on both sides 94.2% and 97.2%, so it is not the
  // cube's level of detail).
  const Agreement a = compareWithGlsl(*gl, s, rs, "NormalTangentMirrorTest, venice_sunset");
  EXPECT_GE(a.fraction1(), 0.94);
  EXPECT_GE(a.fraction4(), 0.975);
  EXPECT_LT(a.meanDiff, 2e-3);
  rs.params = {{"reflectance", "0.5"}};
  const Agreement b =
      compareWithGlsl(*gl, s, rs, "NormalTangentMirrorTest, venice_sunset, reflectance=0.5");
  EXPECT_GE(b.fraction1(), 0.94);
  EXPECT_GE(b.fraction4(), 0.975);
}
