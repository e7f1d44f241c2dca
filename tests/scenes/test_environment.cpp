// Environment maps (tessera/scenes/environment.h) and their use by the lit technique, against
// expectations computed here from the definitions:
// - the lat-long mapping: closed forms for the axes and a few other directions, a round trip,
//   atan2 against libm's; the cube texel directions against the shading library's face table;
// - conversion: a lat-long image with one colour per region puts each region on its cube face
//   (an HDR value of 5 survives), and a smooth image whose texels hold their own direction gives
//   cube texels that hold theirs;
// - layouts: strip, cross, lat-long and six faces detected and loaded from files (HDR and PNG,
//   sRGB decoded or not), and the errors for bad arguments and files;
// - irradiance: a constant environment, and a sky hemisphere against (1 + n.y) / 2;
// - rendering: the background shows the environment in each pixel's view direction (computed
//   from the camera's definition, both conventions, perspective and orthographic); a mirror
//   reflects the analytic reflection direction; white surfaces under a constant environment come
//   out as that constant (the furnace test).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/camera.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;
using namespace tessera::scene;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

using tessera::test::TempDir;
/// A float texture (one level) of w x h texels from f(x, y).
Texture2D floatTexture(int w, int h, const std::function<glm::vec4(int, int)>& f) {
  std::vector<float> px(size_t(w) * size_t(h) * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::vec4 c = f(x, y);
      std::memcpy(&px[(size_t(y) * size_t(w) + size_t(x)) * 4], &c, 16);
    }
  return Texture2D::fromPixels(w, h, 4, 4, px.data(), false, false);
}

/// A float cube map of `size` texels per face whose texel holds f(unit direction of its centre).
TextureCube cubeOf(int size, const std::function<glm::vec4(glm::dvec3)>& f) {
  std::array<std::vector<float>, 6> faces;
  std::array<const void*, 6> ptr{};
  for (int face = 0; face < 6; ++face) {
    faces[size_t(face)].resize(size_t(size) * size_t(size) * 4);
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        const glm::dvec3 d = glm::normalize(cubeTexelDirection(face, i, j, size));
        const glm::vec4 c = f(d);
        std::memcpy(&faces[size_t(face)][(size_t(j) * size_t(size) + size_t(i)) * 4], &c, 16);
      }
    ptr[size_t(face)] = faces[size_t(face)].data();
  }
  return TextureCube::fromPixels(size, 4, 4, ptr, false, true);
}

/// The colour that encodes a direction: d * 0.5 + 0.5.
glm::vec4 directionColor(glm::dvec3 d) {
  d = glm::normalize(d);
  return glm::vec4(glm::vec3(d * 0.5 + 0.5), 1.0f);
}

double maxDiff(glm::vec3 a, glm::vec3 b) {
  const glm::vec3 d = glm::abs(a - b);
  return std::max({double(d.x), double(d.y), double(d.z)});
}

// The region colours of the synthetic lat-long image: its four quarters around the equator
// (u in [0, 1/8) and [7/8, 1) is -X, [1/8, 3/8) -Z, [3/8, 5/8) +X, [5/8, 7/8) +Z), the top
// quarter +Y and the bottom quarter -Y. +X carries an HDR value.
const glm::vec4 kRegion[6] = {
    {5.0f, 0.0f, 0.0f, 1.0f},  // +X
    {0.0f, 1.0f, 0.0f, 1.0f},  // -X
    {0.0f, 0.0f, 1.0f, 1.0f},  // +Y
    {1.0f, 1.0f, 0.0f, 1.0f},  // -Y
    {0.0f, 1.0f, 1.0f, 1.0f},  // +Z
    {1.0f, 0.0f, 1.0f, 1.0f},  // -Z
};
glm::vec4 regionAt(double u, double v) {
  if (v < 0.25) return kRegion[2];
  if (v >= 0.75) return kRegion[3];
  if (u < 0.125 || u >= 0.875) return kRegion[1];
  if (u < 0.375) return kRegion[5];
  if (u < 0.625) return kRegion[0];
  return kRegion[4];
}
Texture2D regionLatLong(int w, int h) {
  return floatTexture(
      w, h, [&](int x, int y) { return regionAt((x + 0.5) / double(w), (y + 0.5) / double(h)); });
}

// --- A scene built in memory
// ----------------------------------------------------------------------

/// A quad in the z = 0 plane, x and y in [-s, s], facing +Z, with material `material`.
Scene quadScene(float s, int material = -1) {
  Scene sc;
  sc.path = "quad";
  Primitive p;
  p.positions = {{-s, -s, 0}, {s, -s, 0}, {s, s, 0}, {-s, s, 0}};
  p.normals.assign(4, glm::vec3(0, 0, 1));
  p.indices = {0, 1, 2, 0, 2, 3};
  p.material = material;
  sc.meshes.push_back(Mesh{"quad", {p}});
  Node n;
  n.mesh = 0;
  sc.nodes.push_back(n);
  sc.draws.push_back(DrawItem{0, 0, 0, glm::mat4(1.0f), false});
  sc.boundsMin = glm::vec3(-s, -s, 0);
  sc.boundsMax = glm::vec3(s, s, 0);
  return sc;
}

struct Frame {
  ColorTarget color;
  DepthTarget depth;
};
Frame render(const Scene& s, const RenderSettings& rs) {
  SceneRenderer r(s, rs);
  Frame f{ColorTarget(rs.width, rs.height, r.targetFormat()), DepthTarget(rs.width, rs.height)};
  r.render(f.color, f.depth);
  return f;
}

/// The world-space direction of the view ray through the centre of output pixel (x, y) (row 0
/// on top) of a look-at camera, from its definition (glm::lookAt, vertical field of view).
glm::dvec3 viewRay(glm::dvec3 eye, glm::dvec3 centre, glm::dvec3 up, double fovDeg, int w, int h,
                   int x, int y) {
  const glm::dvec3 f = glm::normalize(centre - eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, up));
  const glm::dvec3 u = glm::cross(r, f);
  const double t = std::tan(fovDeg * kPi / 360.0);
  const double nx = 2.0 * (x + 0.5) / w - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / h;
  return f + r * (nx * t * double(w) / double(h)) + u * (ny * t);
}

}  // namespace

// --- The lat-long mapping
// -------------------------------------------------------------------------

TEST(environmentMapping, LatLongClosedForms) {
  struct Case {
    glm::dvec3 dir;
    double u, v;
  } cases[] = {
      {{1, 0, 0}, 0.5, 0.5},    // +X: the middle of the image
      {{0, 0, 1}, 0.75, 0.5},   // +Z: three quarters across
      {{0, 0, -1}, 0.25, 0.5},  // -Z: one quarter across
      {{0, 1, 0}, -1, 0.0},     // +Y: the top row (u undefined)
      {{0, -1, 0}, -1, 1.0},    // -Y: the bottom row
      {{1, 1, 0}, 0.5, 0.25},   // 45 degrees up from +X
      {{1, -1, 0}, 0.5, 0.75},  // 45 degrees down
      {{std::cos(kPi / 6), 0, std::sin(kPi / 6)}, 0.5 + 1.0 / 12.0, 0.5},  // 30 degrees to +Z
      {{0, 0.5, -2}, 0.25, std::acos(0.5 / std::sqrt(4.25)) / kPi},        // not unit
  };
  for (const Case& c : cases) {
    const glm::dvec2 uv = latLongUv(c.dir);
    if (c.u >= 0) {
      EXPECT_NEAR(uv.x, c.u, 1e-14) << c.dir.x << "," << c.dir.y << "," << c.dir.z;
    }
    EXPECT_NEAR(uv.y, c.v, 1e-14) << c.dir.x << "," << c.dir.y << "," << c.dir.z;
  }
  // -X is the seam: u = 0 or 1.
  const double u = latLongUv({-1, 0, 0}).x;
  EXPECT_TRUE(std::abs(u) < 1e-14 || std::abs(u - 1.0) < 1e-14) << u;
  // Not mirrored: turning right from -Z (towards +X, seen with +Y up) increases u.
  EXPECT_GT(latLongUv({0.1, 0, -1}).x, latLongUv({0, 0, -1}).x);
}

TEST(environmentMapping, RoundTripAndAtan2) {
  for (int k = 0; k < 500; ++k) {
    const double u = (k % 25 + 0.5) / 25.0, v = (k / 25 + 0.5) / 20.0;
    const glm::dvec3 d = latLongDirection({u, v});
    EXPECT_NEAR(glm::length(d), 1.0, 1e-14);
    const glm::dvec2 back = latLongUv(d);
    EXPECT_NEAR(back.x, u, 1e-13);
    EXPECT_NEAR(back.y, v, 1e-13);
  }
  for (int k = 0; k < 2000; ++k) {
    const double a = -kPi + 2.0 * kPi * (k + 0.37) / 2000.0;
    for (double r : {1e-3, 1.0, 7e3}) {
      const double y = r * std::sin(a), x = r * std::cos(a);
      EXPECT_NEAR(exact::atan2(y, x), std::atan2(y, x), 2e-15) << y << "," << x;
    }
  }
  EXPECT_EQ(exact::atan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(exact::atan2(0.0, -1.0), kPi, 1e-15);
  EXPECT_NEAR(exact::atan2(1.0, 0.0), kPi / 2, 1e-15);
  EXPECT_NEAR(exact::atan2(-1.0, 0.0), -kPi / 2, 1e-15);
}

TEST(environmentMapping, CubeTexelDirectionsInvertTheFaceTable) {
  const int n = 8;
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::dvec3 d = cubeTexelDirection(face, i, j, n);
        const CubeCoords c = cubeFaceCoords(glm::vec3(d));
        EXPECT_EQ(c.face, face) << i << "," << j;
        EXPECT_NEAR(c.s, (i + 0.5) / n, 1e-6);
        EXPECT_NEAR(c.t, (j + 0.5) / n, 1e-6);
      }
}

// --- Conversion
// -----------------------------------------------------------------------------------

TEST(environmentConversion, RegionsLandOnTheirFacesAndHdrSurvives) {
  const TextureCube cube = cubeFromLatLong(regionLatLong(64, 32), 16);
  EXPECT_EQ(cube.size(), 16);
  EXPECT_EQ(cube.format(), Format::rgba32Float);
  EXPECT_EQ(cube.levels(), 5);
  // Each face's centre (and most of the face: the regions are the faces' central cones) holds its
  // region's colour; +X keeps its value 5.
  for (int face = 0; face < 6; ++face)
    for (int j = 5; j <= 10; ++j)
      for (int i = 5; i <= 10; ++i) {
        const glm::vec4 c = cube.texel(face, 0, i, j);
        EXPECT_NEAR(maxDiff(glm::vec3(c), glm::vec3(kRegion[face])), 0.0, 1e-6)
            << "face " << face << " texel " << i << "," << j;
      }
  // Sampled through texture() at the six axis directions, by face: the same.
  const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    const glm::vec4 c = detail::sampleCubeLane(cube, CubeSampler{}, axes[f], 0.0f);
    EXPECT_NEAR(maxDiff(glm::vec3(c), glm::vec3(kRegion[f])), 0.0, 1e-6) << "axis " << f;
  }
}

TEST(environmentConversion, SmoothImageGivesEachTexelItsDirection) {
  // Each lat-long texel holds the colour of its own centre's direction (computed here with libm),
  // so a right conversion gives every cube texel the colour of its direction; a rotated, mirrored
  // or flipped mapping is off by up to 1.
  const int w = 256, h = 128;
  const Texture2D ll = floatTexture(w, h, [&](int x, int y) {
    const double phi = 2.0 * kPi * ((x + 0.5) / w - 0.5), theta = kPi * (y + 0.5) / h;
    return directionColor(
        {std::sin(theta) * std::cos(phi), std::cos(theta), std::sin(theta) * std::sin(phi)});
  });
  const int n = 32;
  const TextureCube cube = cubeFromLatLong(ll, n);
  double worst = 0.0;
  for (int face = 0; face < 6; ++face)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const glm::vec4 want = directionColor(cubeTexelDirection(face, i, j, n));
        worst = std::max(worst, maxDiff(glm::vec3(cube.texel(face, 0, i, j)), glm::vec3(want)));
      }
  std::printf("lat-long -> cube, smooth image: largest texel error %.5f\n", worst);
  EXPECT_LT(worst, 0.001) << "largest difference of a cube texel from its direction's colour";
}

// --- Layouts and files
// ----------------------------------------------------------------------------

TEST(environmentLayout, DetectedFromProportions) {
  EXPECT_EQ(layoutFromSize(256, 1536), EnvironmentLayout::verticalStrip);
  EXPECT_EQ(layoutFromSize(1, 6), EnvironmentLayout::verticalStrip);
  EXPECT_EQ(layoutFromSize(1024, 768), EnvironmentLayout::horizontalCross);
  EXPECT_EQ(layoutFromSize(1024, 512), EnvironmentLayout::latLong);
  EXPECT_EQ(layoutFromSize(2, 1), EnvironmentLayout::latLong);
  EXPECT_EQ(layoutFromSize(100, 100), std::nullopt);
  EXPECT_EQ(layoutFromSize(1536, 256), std::nullopt);  // a horizontal strip: not supported
  EXPECT_EQ(layoutFromSize(6, 4), std::nullopt);       // 3:2
  EXPECT_EQ(layoutFromSize(10, 7), std::nullopt);
}

namespace {

/// Writes an RGBA8 PNG, w x h, texel colour codes from f(x, y).
void writePng(const std::string& path, int w, int h,
              const std::function<glm::u8vec4(int, int)>& f) {
  ColorTarget img(w, h, Format::rgba8Unorm);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const glm::u8vec4 c = f(x, y);
      std::memcpy(img.row(y) + size_t(x) * 4, &c, 4);
    }
  writeImage(img, path);
}

// Six face colours as 8-bit codes (distinct in every channel combination).
const glm::u8vec4 kFaceCode[6] = {{255, 0, 0, 255},   {0, 255, 0, 255},   {0, 0, 255, 255},
                                  {255, 255, 0, 255}, {0, 255, 255, 255}, {128, 0, 255, 255}};

double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

void expectFaces(const Environment& env, bool linear, const char* what) {
  for (int f = 0; f < 6; ++f) {
    const int s = env.radiance.size();
    const glm::vec4 c = env.radiance.texel(f, 0, s / 2, s / 2);
    for (int k = 0; k < 3; ++k) {
      const double code = kFaceCode[f][k] / 255.0;
      EXPECT_NEAR(c[k], linear ? code : srgbDecode(code), 1e-6) << what << " face " << f;
    }
  }
}

}  // namespace

TEST(environmentLayout, StripCrossFacesAndLatLongFilesLoad) {
  TempDir dir;
  const int s = 8;
  // Vertical strip: +X, -X, +Y, -Y, +Z, -Z from the top.
  writePng(dir / "strip.png", s, 6 * s, [&](int, int y) { return kFaceCode[y / s]; });
  // Horizontal cross: (column, row) of each face.
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  writePng(dir / "cross.png", 4 * s, 3 * s, [&](int x, int y) {
    for (int f = 0; f < 6; ++f)
      if (x / s == cell[f][0] && y / s == cell[f][1]) return kFaceCode[f];
    return glm::u8vec4(9, 9, 9, 255);
  });
  std::string six;
  for (int f = 0; f < 6; ++f) {
    const std::string name = dir / ("face" + std::to_string(f) + ".png");
    writePng(name, s, s, [&](int, int) { return kFaceCode[f]; });
    if (f) six += ',';
    six += name;
  }
  for (bool linear : {false, true}) {
    const Environment strip = loadEnvironment(dir / "strip.png", linear);
    EXPECT_EQ(strip.layout, EnvironmentLayout::verticalStrip);
    EXPECT_EQ(strip.radiance.size(), s);
    expectFaces(strip, linear, "strip");
    const Environment cross = loadEnvironment(dir / "cross.png", linear);
    EXPECT_EQ(cross.layout, EnvironmentLayout::horizontalCross);
    expectFaces(cross, linear, "cross");
    const Environment faces = loadEnvironment(six, linear);
    EXPECT_EQ(faces.layout, EnvironmentLayout::faces);
    expectFaces(faces, linear, "six faces");
  }

  // An HDR lat-long file (Radiance RGBE): values above 1 survive, and faces are W / 4.
  ColorTarget hdr(64, 32, Format::rgba32Float);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 64; ++x) {
      const glm::vec4 c = regionAt((x + 0.5) / 64.0, (y + 0.5) / 32.0);
      std::memcpy(hdr.row(y) + size_t(x) * 16, &c, 16);
    }
  writeImage(hdr, dir / "sky.hdr");
  const Environment ll = loadEnvironment(dir / "sky.hdr", false);
  EXPECT_EQ(ll.layout, EnvironmentLayout::latLong);
  EXPECT_EQ(ll.radiance.size(), 16);
  for (int f = 0; f < 6; ++f)
    EXPECT_NEAR(maxDiff(glm::vec3(ll.radiance.texel(f, 0, 8, 8)), glm::vec3(kRegion[f])), 0.0, 1e-6)
        << "face " << f;
  EXPECT_EQ(ll.radiance.texel(0, 0, 8, 8).x, 5.0f);
  // An LDR lat-long: sRGB-decoded (and its faces W / 4 too).
  writePng(dir / "ll.png", 32, 16, [](int, int) { return glm::u8vec4(128, 64, 255, 255); });
  const Environment ldr = loadEnvironment(dir / "ll.png", false);
  EXPECT_EQ(ldr.layout, EnvironmentLayout::latLong);
  EXPECT_EQ(ldr.radiance.size(), 8);
  EXPECT_NEAR(ldr.radiance.texel(4, 0, 3, 3).x, srgbDecode(128 / 255.0), 1e-6);
}

TEST(environmentLayout, BadArgumentsAndFiles) {
  // Malformed arguments: SettingsError (the CLI's exit status 2).
  for (const char* bad : {"", "a,b,c,d,e", "a,b", "a,b,c,d,e,f,g", "a,,b,c,d,e", "a,b,c,d,e,"})
    EXPECT_THROW(splitEnvironmentArgument(bad), SettingsError) << "'" << bad << "'";
  EXPECT_EQ(splitEnvironmentArgument("a.hdr").size(), 1u);
  EXPECT_EQ(splitEnvironmentArgument("a,b,c,d,e,f").size(), 6u);
  EXPECT_THROW(loadEnvironment("a,b,c,d,e", false), SettingsError);

  // Files: std::runtime_error naming the file.
  TempDir dir;
  auto expectError = [](const std::string& spec, const std::string& needle, const char* what) {
    try {
      loadEnvironment(spec, false);
      ADD_FAILURE() << what << ": no error";
    } catch (const SettingsError& e) {
      ADD_FAILURE() << what << ": a SettingsError: " << e.what();
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << what << ": " << e.what();
    }
  };
  expectError(dir / "missing.hdr", dir / "missing.hdr", "missing file");
  // 5:3 (a square image is a sphere map, docs/environment-maps.md).
  writePng(dir / "oblong.png", 50, 30, [](int, int) { return glm::u8vec4(1, 2, 3, 255); });
  expectError(dir / "oblong.png", dir / "oblong.png", "oblong image");
  expectError(dir / "oblong.png", "fits no layout", "oblong image");
  std::string six;
  for (int f = 0; f < 6; ++f) {
    const std::string name = dir / ("f" + std::to_string(f) + ".png");
    writePng(name, f == 3 ? 16 : 8, f == 3 ? 16 : 8, [](int, int) { return glm::u8vec4(255); });
    if (f) six += ',';
    six += name;
  }
  expectError(six, dir / "f3.png", "mismatched face");
  expectError(six, "-Y", "mismatched face");
  writePng(dir / "wide.png", 8, 4, [](int, int) { return glm::u8vec4(255); });
  std::string notSquare = six;
  notSquare.replace(notSquare.find(dir / "f0.png"), (dir / "f0.png").size(), dir / "wide.png");
  expectError(notSquare, "not square", "a face that is not square");
}

// --- Irradiance
// -------------------------------------------------------------------------------------

TEST(environmentIrradiance, ConstantAndSkyHemisphere) {
  const glm::vec4 c(0.25f, 1.5f, 7.0f, 1.0f);
  const Environment flat = makeEnvironment(cubeOf(32, [&](glm::dvec3) { return c; }));
  EXPECT_EQ(flat.irradiance.size(), 16);
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < 16; j += 5)
      for (int i = 0; i < 16; i += 5)
        EXPECT_NEAR(maxDiff(glm::vec3(flat.irradiance.texel(f, 0, i, j)), glm::vec3(c)), 0.0, 1e-5);
  // Radiance 1 above the horizon, 0 below: (1/pi) integral of max(0, n.w) over the upper
  // hemisphere is (1 + n.y) / 2.
  const Environment sky = makeEnvironment(cubeOf(64, [](glm::dvec3 d) {
    return d.y > 0 ? glm::vec4(1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  }));
  double worst = 0.0;
  for (int f = 0; f < 6; ++f)
    for (int j = 0; j < 16; ++j)
      for (int i = 0; i < 16; ++i) {
        const glm::dvec3 n = glm::normalize(cubeTexelDirection(f, i, j, 16));
        worst = std::max(worst,
                         std::abs(double(sky.irradiance.texel(f, 0, i, j).x) - (1.0 + n.y) * 0.5));
      }
  std::printf("irradiance of a sky hemisphere: largest error against (1 + n.y) / 2: %.5f\n", worst);
  EXPECT_LT(worst, 0.005);
}

// --- Rendering
// --------------------------------------------------------------------------------------

TEST(environmentRender, BackgroundShowsTheViewDirection) {
  // A quad covers the middle of the picture; every other pixel must show the environment in its
  // own view direction. The environment's colour encodes the direction, so a wrong ray (flipped,
  // rotated, the wrong convention) shows up as a large difference.
  const Scene sc = quadScene(0.5f);
  const auto env = std::make_shared<const Environment>(makeEnvironment(cubeOf(64, directionColor)));
  const glm::dvec3 eye(0.8, 0.6, 2.5), centre(0.1, 0.0, 0.0), up(0.0, 1.0, 0.2);
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    RenderSettings rs;
    rs.width = 120;
    rs.height = 80;
    rs.convention = conv;
    rs.environment = env;
    rs.camera.eye = glm::vec3(eye);
    rs.camera.centre = glm::vec3(centre);
    rs.camera.up = glm::vec3(up);
    rs.camera.fovDegrees = 60.0f;
    const Frame fr = render(sc, rs);
    size_t background = 0, covered = 0;
    double worst = 0.0;
    for (int y = 0; y < rs.height; ++y)
      for (int x = 0; x < rs.width; ++x) {
        if (fr.depth.read(x, y) < 1.0f) {
          ++covered;
          continue;
        }
        ++background;
        const glm::dvec3 d = viewRay(eye, centre, up, 60.0, rs.width, rs.height, x, y);
        const double diff = maxDiff(glm::vec3(fr.color.read(x, y)), glm::vec3(directionColor(d)));
        worst = std::max(worst, diff);
      }
    EXPECT_GT(covered, 500u);
    EXPECT_GT(background, 5000u);
    std::printf("background (%s): %zu pixels, largest error %.5f\n",
                conv == Convention::vulkan ? "vulkan" : "gl", background, worst);
    EXPECT_LT(worst, 0.005) << (conv == Convention::vulkan ? "vulkan" : "gl");
  }
}

TEST(environmentRender, OrthographicBackgroundIsTheViewDirection) {
  Scene sc = quadScene(0.2f);
  Camera cam;
  cam.type = Camera::Type::orthographic;
  cam.xmag = cam.ymag = 1.0f;
  cam.znear = 0.1f;
  cam.zfar = 10.0f;
  sc.cameras.push_back(cam);
  // The camera node at (0, 0, 4), turned 90 degrees about Y: it looks down world -X.
  glm::mat4 world(1.0f);
  world[0] = glm::vec4(0, 0, -1, 0);
  world[2] = glm::vec4(1, 0, 0, 0);
  world[3] = glm::vec4(4, 0, 0, 1);
  sc.cameraInstances.push_back(CameraInstance{0, 0, world});
  RenderSettings rs;
  rs.width = rs.height = 40;
  rs.environment = std::make_shared<const Environment>(makeEnvironment(cubeOf(32, directionColor)));
  const Frame fr = render(sc, rs);
  const glm::vec3 want(directionColor({-1, 0, 0}));
  size_t background = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x)
      if (fr.depth.read(x, y) == 1.0f) {
        ++background;
        EXPECT_LT(maxDiff(glm::vec3(fr.color.read(x, y)), want), 1e-3) << x << "," << y;
      }
  EXPECT_GT(background, 100u);
}

TEST(environmentRender, MirrorReflectsTheAnalyticDirection) {
  // A smooth metal (metallic 1, roughness 0, white): F0 = 1, so the colour is the environment in
  // the reflected view direction, at mip level 0.
  Scene sc = quadScene(1.0f, 0);
  Material mirror;
  mirror.metallicFactor = 1.0f;
  mirror.roughnessFactor = 0.0f;
  sc.materials.push_back(mirror);
  RenderSettings rs;
  rs.width = rs.height = 64;
  rs.environment = std::make_shared<const Environment>(makeEnvironment(cubeOf(64, directionColor)));
  const glm::dvec3 eye(0.3, -0.2, 2.0), centre(0.0), up(0, 1, 0);
  rs.camera.eye = glm::vec3(eye);
  rs.camera.centre = glm::vec3(centre);
  rs.camera.up = glm::vec3(up);
  rs.camera.fovDegrees = 50.0f;
  const Frame fr = render(sc, rs);
  double worst = 0.0;
  size_t covered = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (fr.depth.read(x, y) == 1.0f) continue;
      // The point on z = 0 the pixel's ray hits, the view vector there, and its reflection.
      const glm::dvec3 ray = viewRay(eye, centre, up, 50.0, 64, 64, x, y);
      const glm::dvec3 p = eye + ray * (-eye.z / ray.z);
      if (std::abs(p.x) > 0.98 || std::abs(p.y) > 0.98) continue;  // edge pixels
      ++covered;
      const glm::dvec3 v = glm::normalize(eye - p);
      const glm::dvec3 r(-v.x, -v.y, v.z);
      worst =
          std::max(worst, maxDiff(glm::vec3(fr.color.read(x, y)), glm::vec3(directionColor(r))));
    }
  std::printf("mirror: %zu pixels, largest error %.5f\n", covered, worst);
  EXPECT_GT(covered, 1500u);
  EXPECT_LT(worst, 0.002);
}

TEST(environmentRender, WhiteSurfacesUnderAConstantEnvironment) {
  // The furnace test: white (base colour 1) under a constant environment c gives c, for a
  // dielectric (diffuse and specular add up to 1) and a metal (F0 = 1), rough or smooth.
  const glm::vec3 c(0.3f, 0.6f, 1.2f);
  const auto env = std::make_shared<const Environment>(
      makeEnvironment(cubeOf(32, [&](glm::dvec3) { return glm::vec4(c, 1.0f); })));
  for (float metallic : {0.0f, 1.0f})
    for (float roughness : {0.0f, 0.5f, 1.0f}) {
      Scene sc = quadScene(1.0f, 0);
      Material m;
      m.metallicFactor = metallic;
      m.roughnessFactor = roughness;
      sc.materials.push_back(m);
      RenderSettings rs;
      rs.width = rs.height = 32;
      rs.environment = env;
      rs.camera.eye = glm::vec3(0.5f, 0.4f, 2.0f);
      rs.camera.centre = glm::vec3(0.0f);
      const Frame fr = render(sc, rs);
      size_t covered = 0;
      for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
          covered += fr.depth.read(x, y) < 1.0f;
          EXPECT_LT(maxDiff(glm::vec3(fr.color.read(x, y)), c), 1e-5)
              << "metallic " << metallic << " roughness " << roughness << " at " << x << "," << y;
        }
      EXPECT_GT(covered, 100u);
    }
}

TEST(environmentRender, LightAndAmbientDoNotApplyWithAnEnvironment) {
  const Scene sc = quadScene(1.0f);
  RenderSettings rs;
  rs.environment = std::make_shared<const Environment>(
      makeEnvironment(cubeOf(4, [](glm::dvec3) { return glm::vec4(1.0f); })));
  rs.params["ambient"] = "0.3";
  EXPECT_THROW(SceneRenderer(sc, rs), SettingsError);
  rs.params = {{"light", "0,1,0"}};
  EXPECT_THROW(SceneRenderer(sc, rs), SettingsError);
  // Views ignore the environment (their backgrounds are defined).
  rs.params.clear();
  rs.view = View::uv;
  rs.width = rs.height = 16;
  const Frame fr = render(sc, rs);
  EXPECT_EQ(fr.color.read8(0, 0), glm::u8vec4(0, 0, 0, 255));
}
