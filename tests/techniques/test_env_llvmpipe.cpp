// The environment-mapping techniques (mirror, glass, diffuse, glossy) against their GLSL twins
// (mirror.frag, glass.frag, diffuse.frag, glossy.frag with lit.vert) on Mesa llvmpipe, under the
// venice_sunset HDRI: the same surfaces (tessera::glref::SceneGL draws what SceneRenderer
// prepared), the same cube texels level by level, GL convention, RGBA32F targets, pixel by pixel,
// values clamped to 0..1 as a display would show them. Two implementations of one definition:
// what differs is llvmpipe's (see each test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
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

const std::string kSource = TESSERA_SOURCE_DIR;
const std::string kAssets = kSource + "/scenes/assets";

std::shared_ptr<const Environment> venice() {
  static const std::shared_ptr<const Environment> e = std::make_shared<Environment>(
      loadEnvironment(kAssets + "/envmaps/venice_sunset_1k/venice_sunset_1k.hdr", false));
  return e;
}

RenderSettings settings(const char* technique) {
  RenderSettings rs;
  rs.width = 320;
  rs.height = 240;
  rs.technique = technique;
  rs.environment = venice();
  return rs;
}

}  // namespace

// Measured (320x240): UvSphere 99.63% within 1/255, 99.99% within 4/255, mean 7.2e-5, largest
// 8.3/255; FlightHelmet 97.94%, 99.92%, mean 2.5e-4, largest 10.1/255. The differences are the
// implicit level of detail alone: with textureLod(R, 0) on both sides (an experiment, not the
// definition) the sphere agrees on 100% within 1/255 (largest 0.05/255) and the helmet on 99.995%
// (largest 2.1/255). llvmpipe's cube LOD comes out up to 0.04 levels below the exact one
// (docs/sampling.md), and the helmet's small curved parts reflect with steep LOD gradients, where
// that moves the trilinear blend between the sunset's box-filtered levels.
TEST(MirrorLlvmpipe, SphereAndHelmetReflectTheSunset) {
  GL_OR_SKIP(gl);
  const Scene sphere = loadGltf(kSource + "/scenes/generated/UvSphere.gltf");
  const Agreement a = compareWithGlsl(*gl, sphere, settings("mirror"), "UvSphere");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  EXPECT_LT(a.meanDiff, 2e-4);
  const Scene helmet = loadGltf(kAssets + "/models/FlightHelmet/FlightHelmet.gltf");
  const Agreement b = compareWithGlsl(*gl, helmet, settings("mirror"), "FlightHelmet");
  EXPECT_GE(b.fraction1(), 0.975);
  EXPECT_GE(b.fraction4(), 0.998);
  EXPECT_LT(b.meanDiff, 5e-4);
}

// Measured: Schlick, ior 1.5: 99.88% within 1/255, 99.996% within 4/255, mean 3.5e-5, largest
// 8.3/255; exact Fresnel, ior 1.33, dispersion 0.02: 99.87%, 99.996%, 4.6e-5, 8.6/255. As for
// the mirror, the implicit LOD of four lookups (the reflection and one refraction per channel).
TEST(GlassLlvmpipe, SphereRefractsTheSunset) {
  GL_OR_SKIP(gl);
  const Scene sphere = loadGltf(kSource + "/scenes/generated/UvSphere.gltf");
  RenderSettings rs = settings("glass");
  const Agreement a = compareWithGlsl(*gl, sphere, rs, "UvSphere, Schlick, ior 1.5");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  rs.params = {{"fresnel", "exact"}, {"ior", "1.33"}, {"dispersion", "0.02"}};
  const Agreement b =
      compareWithGlsl(*gl, sphere, rs, "UvSphere, exact, ior 1.33, dispersion 0.02");
  EXPECT_GE(b.fraction1(), 0.99);
  EXPECT_GE(b.fraction4(), 0.999);
}

// map=: the environment converted into each 2D mapping (env::convert) and looked up there, on
// both sides through envmap.glsl's twin of env::textureEnv. Measured: latlong 99.45% within 1/255,
// 99.99% within 4/255 (largest 5.8/255); sphere 99.90%, 100% (3.9/255); paraboloid 99.50%,
// 99.96% (11.9/255, at the seam of its two halves, where the LOD jumps). With textureLod 0 all
// three agree on 100% within 1/255: the implicit LOD again.
TEST(MirrorLlvmpipe, EveryMapping) {
  GL_OR_SKIP(gl);
  const Scene sphere = loadGltf(kSource + "/scenes/generated/UvSphere.gltf");
  for (const char* map : {"latlong", "sphere", "paraboloid"}) {
    RenderSettings rs = settings("mirror");
    rs.params = {{"map", map}};
    const Agreement a =
        compareWithGlsl(*gl, sphere, rs, (std::string("UvSphere, map=") + map).c_str());
    EXPECT_GE(a.fraction1(), 0.99) << map;
    EXPECT_GE(a.fraction4(), 0.999) << map;
  }
}

// Measured: FlightHelmet 99.96% within 1/255, 100% within 4/255, mean 7.7e-5, largest 1.8/255;
// NormalTangentMirrorTest 99.52%, 100%, 1.9e-4, 3.4/255; FlightHelmet with map=sphere 99.96%,
// 100%, 1.8/255. The irradiance is read at level 0 (float texels, no LOD): what is left is lit's,
// the 8-bit base colour and normal maps filtered with llvmpipe's reduced-precision weights and
// its approximate inversesqrt on the normal.
TEST(DiffuseLlvmpipe, HelmetAndNormalMapsUnderTheIrradiance) {
  GL_OR_SKIP(gl);
  const Scene helmet = loadGltf(kAssets + "/models/FlightHelmet/FlightHelmet.gltf");
  const Agreement a = compareWithGlsl(*gl, helmet, settings("diffuse"), "FlightHelmet");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  const Scene mirror =
      loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const Agreement b = compareWithGlsl(*gl, mirror, settings("diffuse"), "NormalTangentMirrorTest");
  EXPECT_GE(b.fraction1(), 0.99);
  EXPECT_GE(b.fraction4(), 0.999);
  RenderSettings rs = settings("diffuse");
  rs.params = {{"map", "sphere"}};
  const Agreement c = compareWithGlsl(*gl, helmet, rs, "FlightHelmet, map=sphere");
  EXPECT_GE(c.fraction1(), 0.99);
  EXPECT_GE(c.fraction4(), 0.999);
}

// The Phong pre-filter (env::filterPhong, 256 texels, 8 levels) is made once and kept with the
// environment: the tessera renderer and SceneGL's own renderer share it, and both upload the same
// texels. textureLod at a uniform level: no LOD to differ on, and float texels filtered at full
// precision. Measured: UvSphere exponent 64 and map=latlong exponent 20: 100% within 1/255
// (largest 0.0/255, mean 3e-7); FlightHelmet exponent 500: 100% (largest 0.2/255, mean 5e-7).
TEST(GlossyLlvmpipe, PhongLobesOfTheSunset) {
  GL_OR_SKIP(gl);
  const Scene sphere = loadGltf(kSource + "/scenes/generated/UvSphere.gltf");
  const Agreement a = compareWithGlsl(*gl, sphere, settings("glossy"), "UvSphere, exponent 64");
  EXPECT_GE(a.fraction1(), 0.9999);
  EXPECT_GE(a.fraction4(), 0.9999);
  EXPECT_LT(a.meanDiff, 1e-5);
  const Scene helmet = loadGltf(kAssets + "/models/FlightHelmet/FlightHelmet.gltf");
  RenderSettings rs = settings("glossy");
  rs.params = {{"exponent", "500"}};
  const Agreement b = compareWithGlsl(*gl, helmet, rs, "FlightHelmet, exponent 500");
  EXPECT_GE(b.fraction1(), 0.9999);
  EXPECT_GE(b.fraction4(), 0.9999);
  rs.params = {{"exponent", "20"}, {"map", "latlong"}};
  const Agreement c = compareWithGlsl(*gl, sphere, rs, "UvSphere, exponent 20, map=latlong");
  EXPECT_GE(c.fraction1(), 0.9999);
  EXPECT_GE(c.fraction4(), 0.9999);
}

// pbr: the split sum's three maps (env::filterGgx 128 x 8, env::filterIrradiance 32,
// env::brdfLut 64) are made once and kept with the environment, so both renderers read the same
// texels; the rest is lit's material code. FlightHelmet (metallic-roughness and occlusion
// textures, normal maps) and NormalTangentMirrorTest (normal maps on both sides of a mirror
// transform), and the chain converted into a lat-long map. Measured (320x240): FlightHelmet
// 99.81% within 1/255, 99.99% within 4/255, largest 7.8/255; map=latlong the same. The test
// model's gold spheres are smooth metal with normal maps: they reflect the sun (radiance up to 9)
// almost sharply, and where a bump's normal differs by llvmpipe's 8-bit normal-map filtering and
// implicit LOD, a pixel falls on or off the sun: 97.04% within 1/255, 98.83% within 4/255
// (largest 120/255, on the column where the model's mirrored halves meet).
TEST(PbrLlvmpipe, HelmetAndNormalMapsUnderTheSplitSum) {
  GL_OR_SKIP(gl);
  const Scene helmet = loadGltf(kAssets + "/models/FlightHelmet/FlightHelmet.gltf");
  const Agreement a = compareWithGlsl(*gl, helmet, settings("pbr"), "FlightHelmet");
  EXPECT_GE(a.fraction1(), 0.99);
  EXPECT_GE(a.fraction4(), 0.999);
  const Scene mirror =
      loadGltf(kAssets + "/models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const Agreement b = compareWithGlsl(*gl, mirror, settings("pbr"), "NormalTangentMirrorTest");
  EXPECT_GE(b.fraction1(), 0.96);
  EXPECT_GE(b.fraction4(), 0.98);
  RenderSettings rs = settings("pbr");
  rs.params = {{"map", "latlong"}};
  const Agreement c = compareWithGlsl(*gl, helmet, rs, "FlightHelmet, map=latlong");
  EXPECT_GE(c.fraction1(), 0.99);
  EXPECT_GE(c.fraction4(), 0.999);
}
