// The environment-mapping techniques' functors (mirror.h, glass.h, diffuse.h, glossy.h) on single
// pixels: cubes whose faces are each one constant colour say which direction a lookup took, and
// constant environments are the furnace tests (a mirror, a white diffuse surface, a clear glass
// all show the constant).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>

#include "tessera/raster/fragment.h"
#include "tessera/techniques/diffuse.h"
#include "tessera/techniques/env_filter.h"
#include "tessera/techniques/glass.h"
#include "tessera/techniques/glossy.h"
#include "tessera/techniques/mirror.h"
#include "tessera/techniques/pbr.h"
#include "tessera/techniques/technique.h"

using namespace tessera;
using namespace tessera::techniques;

namespace {

// +X red, -X green, +Y blue, -Y yellow, +Z cyan, -Z magenta.
const glm::vec4 kFace[6] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1},
                            {1, 1, 0, 1}, {0, 1, 1, 1}, {1, 0, 1, 1}};

// Faces of 16 x 16 texels: seamless bilinear filtering mixes neighbouring faces only within half a
// texel of an edge, where the minor axis exceeds 15/16 of the major one.
TextureCube labelledCube(const glm::vec4 (&face)[6]) {
  std::array<std::vector<std::vector<glm::vec4>>, 6> levels;
  for (int f = 0; f < 6; ++f) levels[size_t(f)] = {std::vector<glm::vec4>(16 * 16, face[f])};
  return TextureCube::fromLevels(Format::rgba32Float, levels, 16);
}
TextureCube constantCube(glm::vec4 c) {
  const glm::vec4 face[6] = {c, c, c, c, c, c};
  return labelledCube(face);
}
env::samplerEnv bind(const TextureCube& cube) {
  env::samplerEnv e;
  e.cube = {&cube, {}};
  return e;
}

glm::vec4 lane0(const Fragment<scalar::qfloat>& f) {
  return {f.color.x[0], f.color.y[0], f.color.z[0], f.color.w[0]};
}

/// A surface point at the origin with normal n (not necessarily unit).
lit::EnvVaryings<float> at(glm::vec3 n) {
  lit::EnvVaryings<float> in{};
  in.normal = n;
  in.color = {1, 1, 1, 1};
  return in;
}

template <class FS>
glm::vec4 shade(const FS& fs, const lit::EnvVaryings<float>& in) {
  const lit::EnvVaryings<float> zero{};
  return lane0(shadePixel<lit::EnvVaryings>(fs, in, zero, zero));
}

/// shadePixel with the quad's facing given: a back face (seen from inside a mesh).
template <class FS>
glm::vec4 shadeBackFace(const FS& fs, const lit::EnvVaryings<float>& in) {
  using T = scalar::qfloat;
  constexpr size_t n = sizeof(lit::EnvVaryings<float>) / sizeof(float);
  float a[n];
  std::memcpy(a, &in, sizeof a);
  T lanes[n];
  for (size_t k = 0; k < n; ++k) lanes[k] = T(a[k]);
  lit::EnvVaryings<T> quad;
  std::memcpy(static_cast<void*>(&quad), lanes, sizeof quad);
  Fragment<T> frag;
  frag.gl_FrontFacing = false;
  fs(quad, frag);
  return lane0(frag);
}

void expectColor(glm::vec4 got, glm::vec4 want, float tolerance = 1e-5f) {
  EXPECT_NEAR(got.x, want.x, tolerance);
  EXPECT_NEAR(got.y, want.y, tolerance);
  EXPECT_NEAR(got.z, want.z, tolerance);
  EXPECT_EQ(got.w, 1.0f);
}

}  // namespace

// The four are registered with their GLSL (envmap.glsl's lookups resolved into it), need an
// environment, and take map= as a choice by name; glass's fresnel= too.
TEST(EnvironmentTechniques, RegisteredWithChoices) {
  for (const char* name : {"mirror", "glass", "diffuse", "glossy"}) {
    const Technique* t = findTechnique(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(t->needs.environment, Needs::Environment::required) << name;
    EXPECT_NE(std::string(t->glsl.fragment).find("vec4 textureEnv"), std::string::npos) << name;
    const ParameterValues v = parseParameters(*t, {{"map", "paraboloid"}}, true);
    EXPECT_EQ(env::Mapping(v.choice("map")), env::Mapping::paraboloid) << name;
    EXPECT_EQ(env::Mapping(parseParameters(*t, {}, true).choice("map")), env::Mapping::cube);
    EXPECT_NE(describe(*t).find("map=NAME"), std::string::npos) << name;
    try {
      parseParameters(*t, {{"map", "octahedral"}}, true);
      ADD_FAILURE() << name << ": map=octahedral accepted";
    } catch (const ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find("one of cube|latlong|sphere|paraboloid"),
                std::string::npos)
          << e.what();
    }
  }
  const Technique& glass = *findTechnique("glass");
  EXPECT_EQ(glass::Fresnel(parseParameters(glass, {{"fresnel", "exact"}}, true).choice("fresnel")),
            glass::Fresnel::exact);
  EXPECT_THROW(parseParameters(glass, {{"fresnel", "Exact"}}, true), ParameterError);
  // A program needs the environment it shades with.
  const ParameterValues v = parseParameters(glass, {}, true);
  EXPECT_THROW(glass.create(v, FrameInputs{}), ParameterError);
}

// A plane facing the camera reflects the camera's own direction back (+Z); seen from the side
// (eye at (-3, 0, 1)) it reflects I = (3, 0, -1) / sqrt 10 to (3, 0, 1) / sqrt 10, whose major
// axis is +X; an orthographic camera looking down -Z at a normal tilted by 45 degrees about Y
// reflects to +X exactly.
TEST(MirrorFunctor, ReflectsAboutTheNormal) {
  const TextureCube cube = labelledCube(kFace);
  mirror::Uniforms u;
  u.env = bind(cube);
  u.viewer.eye = {0, 0, 5};
  expectColor(shade(mirror::FS{&u}, at({0, 0, 2})), kFace[4]);  // +Z; n need not be unit
  u.viewer.eye = {-3, 0, 1};
  expectColor(shade(mirror::FS{&u}, at({0, 0, 1})), kFace[0]);  // +X
  u.viewer.eye = {0, 3, 1};
  expectColor(shade(mirror::FS{&u}, at({0, 0, 1})), kFace[3]);  // -Y
  u.viewer.orthographic = true;
  u.viewer.towardsViewer = {0, 0, 1};
  expectColor(shade(mirror::FS{&u}, at({1, 0, 1})), kFace[0]);  // +X
}

// No back-face flip: the normal as interpolated, whichever side is seen.
TEST(MirrorFunctor, BackFacesReflectAboutTheMeshNormal) {
  const TextureCube cube = labelledCube(kFace);
  mirror::Uniforms u;
  u.env = bind(cube);
  u.viewer.eye = {-3, 0, 1};
  expectColor(shadeBackFace(mirror::FS{&u}, at({0, 0, 1})), kFace[0]);
}

// Furnace: under a constant environment a mirror shows the constant, at any angle.
TEST(MirrorFunctor, ConstantEnvironment) {
  const glm::vec4 c(0.5f, 0.25f, 2.0f, 1.0f);
  const TextureCube cube = constantCube(c);
  mirror::Uniforms u;
  u.env = bind(cube);
  u.viewer.eye = {0.3f, -2.0f, 1.0f};
  for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(1, 2, 3), glm::vec3(-1, 0.1f, 0)})
    expectColor(shade(mirror::FS{&u}, at(n)), c, 1e-6f);
}

// ior = 1 passes the view ray straight through: from (-3, 0, 1) the ray goes on towards +X,
// and the exact Fresnel term is 0 there (the Schlick one is not, at a slant).
TEST(GlassFunctor, IndexOneGoesStraightThrough) {
  const TextureCube cube = labelledCube(kFace);
  glass::Uniforms u;
  u.env = bind(cube);
  u.ior = 1.0f;
  u.fresnel = glass::Fresnel::exact;
  u.viewer.eye = {-3, 0, 1};
  expectColor(shade(glass::FS{&u}, at({0, 0, 1})), kFace[0]);  // +X, not the mirror's
  u.viewer.eye = {0, 0, 5};
  expectColor(shade(glass::FS{&u}, at({0, 0, 1})), kFace[5]);  // -Z
}

// At 60 degrees from the normal into ior 1.5: R = (sin 60, 0, cos 60) on +X (red), T has
// sin t = sin 60 / 1.5 and lies on -Z (blue here): red = F, blue = 1 - F. The exact unpolarised
// Fresnel reflectance there is 0.0892 (Rs = 0.1766, Rp = 0.0018 for n = 1.5, worked out in double
// below); Schlick's is 0.04 + 0.96 / 32 = 0.07. At normal incidence both are F0 = 0.04.
TEST(GlassFunctor, FresnelMixesReflectionAndRefraction) {
  glm::vec4 face[6] = {{1, 0, 0, 1}, {0, 0, 0, 1}, {0, 0, 0, 1},
                       {0, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1}};
  const TextureCube cube = labelledCube(face);
  glass::Uniforms u;
  u.env = bind(cube);
  const double si = std::sqrt(3.0) / 2.0, ci = 0.5, st = si / 1.5, ct = std::sqrt(1.0 - st * st);
  const double rs = (ci - 1.5 * ct) / (ci + 1.5 * ct), rp = (1.5 * ci - ct) / (1.5 * ci + ct);
  const float exact = float(0.5 * (rs * rs + rp * rp));
  ASSERT_NEAR(exact, 0.0892f, 1e-4f);
  u.viewer.eye = glm::vec3(-si, 0.0, ci) * 4.0f;
  u.fresnel = glass::Fresnel::exact;
  expectColor(shade(glass::FS{&u}, at({0, 0, 1})), {exact, 0.0f, 1.0f - exact, 1.0f});
  u.fresnel = glass::Fresnel::schlick;
  expectColor(shade(glass::FS{&u}, at({0, 0, 1})), {0.07f, 0.0f, 0.93f, 1.0f});
  u.viewer.eye = {0, 0, 5};  // normal incidence: F0 of +Z (green) over -Z (blue)
  expectColor(shade(glass::FS{&u}, at({0, 0, 1})), {0.0f, 0.04f, 0.96f, 1.0f});
}

// Inside the object (a back face) at 71.6 degrees from the normal, beyond the critical angle of
// 41.8 degrees for ior 1.5: total internal reflection, the reflected direction only (+X).
// Head-on from inside the ray leaves through the face (-Z here).
TEST(GlassFunctor, TotalInternalReflectionOnTheWayOut) {
  const TextureCube cube = labelledCube(kFace);
  glass::Uniforms u;
  u.env = bind(cube);
  u.viewer.eye = {-3, 0, 1};
  for (glass::Fresnel f : {glass::Fresnel::schlick, glass::Fresnel::exact}) {
    u.fresnel = f;
    // The mesh's normal points away from the viewer: the face is seen from inside.
    expectColor(shadeBackFace(glass::FS{&u}, at({0, 0, -1})), kFace[0]);
  }
  u.viewer.eye = {0, 0, 5};
  u.fresnel = glass::Fresnel::exact;
  const glm::vec4 out = shadeBackFace(glass::FS{&u}, at({0, 0, -1}));
  // F0 = 0.04 of +Z (cyan) over -Z (magenta).
  expectColor(out, glm::mix(kFace[5], kFace[4], 0.04f));
}

// Dispersion: each channel refracts with its own index, and under a constant environment every
// channel's mix of the constant is the constant (furnace). At 60 degrees with ior 1.5 and
// dispersion 0.4, red (1.1) refracts to sin t = 0.787, cos t = 0.617: major axis +X, red's own
// face, as its reflection is: red = 1. Blue (1.9) refracts to sin t = 0.456 (-Z, magenta, blue 1)
// and reflects to +X (blue 0): blue = 1 - F_blue = 0.85. Green (1.5) lands on -Z and +X, both green
// 0.
TEST(GlassFunctor, DispersionAndTheFurnace) {
  const glm::vec4 c(0.5f, 0.25f, 2.0f, 1.0f);
  const TextureCube constant = constantCube(c);
  glass::Uniforms u;
  u.env = bind(constant);
  u.dispersion = 0.05f;
  u.viewer.eye = {0.3f, -2.0f, 1.0f};
  for (glass::Fresnel f : {glass::Fresnel::schlick, glass::Fresnel::exact}) {
    u.fresnel = f;
    for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(1, 2, 3)})
      expectColor(shade(glass::FS{&u}, at(n)), c, 2e-6f);
  }
  const TextureCube cube = labelledCube(kFace);
  u.env = bind(cube);
  u.dispersion = 0.4f;
  u.fresnel = glass::Fresnel::exact;
  u.viewer.eye = glm::vec3(-std::sqrt(3.0f) / 2.0f, 0.0f, 0.5f) * 4.0f;
  const glm::vec4 r = shade(glass::FS{&u}, at({0, 0, 1}));
  EXPECT_NEAR(r.x, 1.0f, 1e-5f);
  EXPECT_NEAR(r.y, 0.0f, 1e-5f);
  EXPECT_NEAR(r.z, 0.852f, 2e-3f);
}

// Furnace: a white diffuse surface under a constant irradiance c shows c, whichever way it faces.
TEST(DiffuseFunctor, WhiteUnderAConstantEnvironment) {
  const glm::vec4 c(0.5f, 0.25f, 2.0f, 1.0f);
  const TextureCube cube = constantCube(c);
  diffuse::Uniforms u;
  u.irradiance = bind(cube);
  const Material white;
  for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(1, 2, 3), glm::vec3(-1, 0.1f, 0)})
    expectColor(shade(diffuse::FS{&white, &u}, at(n)), c, 1e-6f);
}

// The albedo times the irradiance at the normal: +Y's (blue) for a normal up, and -Y's (yellow)
// for the same mesh normal seen from behind (the shading normal turns towards the viewer).
TEST(DiffuseFunctor, AlbedoTimesTheIrradianceAtTheNormal) {
  const TextureCube cube = labelledCube(kFace);
  diffuse::Uniforms u;
  u.irradiance = bind(cube);
  Material m;
  m.baseColorFactor = {0.5f, 0.25f, 0.75f, 1.0f};
  expectColor(shade(diffuse::FS{&m, &u}, at({0, 3, 0})), {0.0f, 0.0f, 0.75f, 1.0f});
  expectColor(shadeBackFace(diffuse::FS{&m, &u}, at({0, 3, 0})), {0.5f, 0.25f, 0.0f, 1.0f});
}

// glossy reads the level it is given, along the mirror's R: level 0 holds the labelled faces,
// level 1 one grey; a fractional level blends the two (trilinear).
TEST(GlossyFunctor, ReadsTheGivenLevelAlongR) {
  std::array<std::vector<std::vector<glm::vec4>>, 6> levels;
  const glm::vec4 grey(0.5f, 0.5f, 0.5f, 1.0f);
  for (int f = 0; f < 6; ++f)
    levels[size_t(f)] = {std::vector<glm::vec4>(16 * 16, kFace[f]),
                         std::vector<glm::vec4>(8 * 8, grey)};
  const TextureCube cube = TextureCube::fromLevels(Format::rgba32Float, levels, 16);
  glossy::Uniforms u;
  u.phong = bind(cube);
  u.viewer.eye = {-3, 0, 1};
  expectColor(shade(glossy::FS{&u}, at({0, 0, 1})), kFace[0]);  // +X, as the mirror
  u.level = 1.0f;
  expectColor(shade(glossy::FS{&u}, at({0, 0, 1})), grey);
  u.level = 0.25f;
  expectColor(shade(glossy::FS{&u}, at({0, 0, 1})), glm::mix(kFace[0], grey, 0.25f));
}

// Furnace through the whole chain: the Phong pre-filter of a constant environment is that
// constant at every level (its lobes are normalized), so glossy shows it at any exponent.
TEST(GlossyFunctor, ConstantEnvironmentThroughThePreFilter) {
  const glm::vec4 c(0.5f, 0.25f, 2.0f, 1.0f);
  const TextureCube constant = constantCube(c);
  env::PhongOptions o;
  o.size = 16;
  o.levels = 4;
  const TextureCube phong = env::filterPhong(constant, o);
  glossy::Uniforms u;
  u.phong = bind(phong);
  u.viewer.eye = {0.3f, -2.0f, 1.0f};
  for (float exponent : {2.0f, 64.0f, 2048.0f}) {
    u.level = float(env::phongLevel(exponent, o.levels));
    for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(1, 2, 3)})
      expectColor(shade(glossy::FS{&u}, at(n)), c, 1e-3f);
  }
  // The levels: n(l) = 2^(10 (1 - l / 3) + 1) for 4 levels, so 2048 is level 0 and 2 level 3.
  EXPECT_NEAR(env::phongLevel(2048.0, 4), 0.0, 1e-9);
  EXPECT_NEAR(env::phongLevel(2.0, 4), 3.0, 1e-9);
}

// pbr under a constant environment c, on a surface facing the viewer (n.v = 1): a white metal shows
// c (A + B), the split sum's scale and bias at (n.v, roughness) read from the table; a white
// dielectric adds the diffuse part (1 - F) c with F = F0 = 0.04 at normal incidence. And the table
// against an independent midpoint quadrature: at n.v = 1, A + B is GGX's directional albedo with
// Smith-Schlick G (Karis 2013), which the table's 1024 samples must match within about 3e-3.
TEST(PbrFunctor, ConstantEnvironmentThroughTheSplitSum) {
  const glm::vec4 c(0.5f, 0.25f, 2.0f, 1.0f);
  const TextureCube constant = constantCube(c);
  env::GgxOptions o;
  o.size = 16;
  o.levels = 4;
  const TextureCube ggx = env::filterGgx(constant, o);
  const TextureCube irradiance = env::filterIrradiance(constant, 8);
  const Texture2D lut = env::brdfLut(32);
  pbr::Uniforms u;
  u.ggx = bind(ggx);
  u.irradiance = {&irradiance, {}};
  u.brdf.image = &lut;
  u.brdf.sampler.addressModeU = u.brdf.sampler.addressModeV = AddressMode::clampToEdge;
  u.maxLevel = 3.0f;
  u.viewer.eye = {0.0f, 0.0f, 3.0f};
  for (float roughness : {0.25f, 0.75f}) {
    // The table's bilinear value at (1, roughness): nv = 1 clamps to the last column's centre.
    const float t = roughness * 32.0f - 0.5f;
    const int j = int(t);
    const glm::vec4 ab = glm::mix(lut.texel(0, 31, j), lut.texel(0, 31, j + 1), t - float(j));
    Material metal;
    metal.metallic = 1.0f, metal.roughness = roughness;
    expectColor(shade(pbr::FS<false>{&metal, &u}, at({0, 0, 1})),
                glm::vec4(glm::vec3(c) * (ab.x + ab.y), 1.0f), 2e-5f);
    Material dielectric;
    dielectric.metallic = 0.0f, dielectric.roughness = roughness;
    const float f0 = 0.04f;  // fresnelSchlickRoughness at n.v = 1 is F0
    expectColor(shade(pbr::FS<false>{&dielectric, &u}, at({0, 0, 1})),
                glm::vec4(glm::vec3(c) * ((1.0f - f0) + f0 * ab.x + ab.y), 1.0f), 2e-5f);
    // At n.v = 1 the split sum's A + B is the directional albedo of GGX with Smith-Schlick G:
    // a midpoint quadrature over the half-vector hemisphere (theta_h, phi_h), l = reflect(-v, h).
    const double a = double(roughness) * double(roughness), k = a / 2.0;
    double albedo = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double th = (i + 0.5) / n * 1.5707963267948966;
      const double nh = std::cos(th), sh = std::sin(th);
      const double nl = 2.0 * nh * nh - 1.0;  // v = n: l = 2 (v.h) h - v
      if (nl <= 0.0) continue;
      const double d = a * a / (3.141592653589793 * std::pow(nh * nh * (a * a - 1.0) + 1.0, 2.0));
      const double g = nl / (nl * (1.0 - k) + k);  // G1(v) = 1 at n.v = 1
      // f = D G / (4 (n.l)(n.v)); pdf change dl = 4 (v.h) dh; integrand f (n.l) dl.
      albedo += d * g / (4.0 * nl) * nl * 4.0 * nh * 2.0 * 3.141592653589793 * sh *
                (1.5707963267948966 / n);
    }
    EXPECT_NEAR(ab.x + ab.y, albedo, 5e-3) << "roughness " << roughness;
  }
}

// pbr's specular lookup goes along reflect(-v, n) at level roughness x maxLevel: a smooth white
// metal in a cube whose faces are labelled shows the face its mirror direction hits, scaled by the
// table's A + B; at roughness 1 it reads the last level (one grey here).
TEST(PbrFunctor, LooksUpAlongRAtTheRoughnessLevel) {
  std::array<std::vector<std::vector<glm::vec4>>, 6> levels;
  const glm::vec4 grey(0.5f, 0.5f, 0.5f, 1.0f);
  for (int f = 0; f < 6; ++f)
    levels[size_t(f)] = {std::vector<glm::vec4>(16 * 16, kFace[f]),
                         std::vector<glm::vec4>(8 * 8, grey)};
  const TextureCube cube = TextureCube::fromLevels(Format::rgba32Float, levels, 16);
  const TextureCube black = constantCube(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
  const Texture2D lut = env::brdfLut(32);
  pbr::Uniforms u;
  u.ggx = bind(cube);
  u.irradiance = {&black, {}};
  u.brdf.image = &lut;
  u.brdf.sampler.addressModeU = u.brdf.sampler.addressModeV = AddressMode::clampToEdge;
  u.maxLevel = 1.0f;
  u.viewer.eye = {-3, 0, 1};  // as GlossyFunctor's: the mirror direction is +X (red)
  Material metal;
  metal.metallic = 1.0f, metal.roughness = 0.0f;
  const glm::vec4 got = shade(pbr::FS<false>{&metal, &u}, at({0, 0, 1}));
  EXPECT_GT(got.x, 0.5f);
  EXPECT_LT(got.y, 1e-6f);
  EXPECT_LT(got.z, 1e-6f);
  metal.roughness = 1.0f;
  const glm::vec4 rough = shade(pbr::FS<false>{&metal, &u}, at({0, 0, 1}));
  EXPECT_NEAR(rough.x, rough.y, 1e-6f);  // the grey level: no face colour left
  EXPECT_NEAR(rough.y, rough.z, 1e-6f);
}

// What programs derive from an environment is made once and shared: a second program of the same
// environment gets the same pre-filtered map, without making it again.
TEST(EnvironmentTechniques, DerivedMapsAreMadeOnce) {
  DerivedMaps derived;
  int made = 0;
  auto make = [&] {
    ++made;
    return constantCube(glm::vec4(1.0f));
  };
  const std::shared_ptr<const TextureCube> a = derived.get<TextureCube>("phong 16 4", make);
  const std::shared_ptr<const TextureCube> b = derived.get<TextureCube>("phong 16 4", make);
  EXPECT_EQ(a.get(), b.get());
  EXPECT_EQ(made, 1);
  derived.get<TextureCube>("irradiance 64", make);
  EXPECT_EQ(made, 2);
  // Through the programs: two diffuse frames and a mirror one on one environment, map=sphere.
  const TextureCube radiance = constantCube(glm::vec4(0.5f));
  FrameInputs frame;
  DerivedMaps kept;
  frame.environment = {&radiance, &radiance, &kept};
  for (const char* name : {"diffuse", "diffuse", "mirror"}) {
    const Technique& t = *findTechnique(name);
    t.create(parseParameters(t, {{"map", "sphere"}}, true), frame);
  }
  EXPECT_EQ(kept.size(), 3u);
  EXPECT_TRUE(kept.has("irradiance 64"));
  EXPECT_TRUE(kept.has("irradiance 64 as sphere"));
  EXPECT_TRUE(kept.has("radiance as sphere"));
}
