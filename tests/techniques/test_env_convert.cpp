// The environment mappings and conversions (envmap.h, env_convert.h) against their definitions:
// - each mapping's direction -> (u, v) -> direction round trip, the stated axes (where +X, +Y, +Z
//   land), the lane functions against the double ones, and solid angles that sum to 4 pi;
// - orientation: a cube whose faces are labelled (one colour each) converted into every mapping
//   puts each axis on its colour where the conventions say;
// - round trips for every pair of mappings on a real HDR map (venice_sunset), there and back at
//   the same resolution: mean absolute error at most 2% of the mean (the bound) away from
//   the documented singularities;
// - layouts: every shared edge of each cross and strip is the same cube edge (against the
//   shading library's cubeAdjacentTexel), the horizontal cross as TextureCube::fromHorizontalCross
//   cuts it, and round trips through every layout are exact.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <string>

#include "tessera/raster/threading.h"
#include "tessera/shading/lanes.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/env_convert.h"
#include "tessera/techniques/envmap.h"

using namespace tessera;
using namespace tessera::techniques::env;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Mapping kAll[] = {Mapping::cube, Mapping::latLong, Mapping::sphere, Mapping::paraboloid};

glm::dvec3 unit(glm::dvec3 d) { return d / std::sqrt(glm::dot(d, d)); }

/// A cube of `size` texels per face (RGBA32F, mips) whose texel holds f(direction of its centre).
TextureCube cubeOf(int32_t size, const std::function<glm::vec4(int face, glm::dvec3)>& f) {
  TextureCube c = TextureCube::create(Format::rgba32Float, size, true);
  for (int face = 0; face < 6; ++face) {
    auto* px = static_cast<glm::vec4*>(c.levelData(CubeFace(face), 0));
    for (int32_t j = 0; j < size; ++j)
      for (int32_t i = 0; i < size; ++i)
        px[size_t(j) * size_t(size) + size_t(i)] =
            f(face, unit(cubeTexelDirection(face, i, j, size)));
  }
  c.generateMipmaps();
  return c;
}

const glm::vec4 kFaceColour[6] = {{1, 0, 0, 1}, {0, 1, 0, 1}, {0, 0, 1, 1},
                                  {1, 1, 0, 1}, {0, 1, 1, 1}, {1, 0, 1, 1}};
int majorFace(glm::dvec3 d) {
  const glm::dvec3 a = glm::abs(d);
  if (a.x >= a.y && a.x >= a.z) return d.x > 0 ? 0 : 1;
  if (a.y >= a.z) return d.y > 0 ? 2 : 3;
  return d.z > 0 ? 4 : 5;
}

/// The texel of a 2D map's level 0 nearest to (u, v).
glm::vec4 texelAt(const Texture2D& t, glm::dvec2 uv) {
  const int32_t x = std::clamp(int32_t(uv.x * t.width()), 0, t.width() - 1);
  const int32_t y = std::clamp(int32_t(uv.y * t.height()), 0, t.height() - 1);
  return t.texel(0, x, y);
}

}  // namespace

TEST(EnvMapping, DirectionsRoundTripAndAxesLandWhereStated) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Mapping m : {Mapping::latLong, Mapping::sphere, Mapping::paraboloid}) {
    double worst = 0.0;
    for (int k = 0; k < 20000; ++k) {
      const glm::dvec3 d = unit({U(rng), U(rng), U(rng)});
      if (m == Mapping::sphere && d.z < -0.999) continue;  // the rim: one direction
      const glm::dvec3 back = mapDirection(m, mapUvD(m, d));
      worst = std::max(worst, glm::length(back - d));
    }
    EXPECT_LT(worst, 1e-9) << mappingName(m);
  }
  // Lat-long: -X at the edges, -Z at u = 0.25, +X in the middle, +Z at 0.75, +Y on top.
  EXPECT_NEAR(mapUvD(Mapping::latLong, {0, 0, -1}).x, 0.25, 1e-12);
  EXPECT_NEAR(mapUvD(Mapping::latLong, {1, 0, 0}).x, 0.5, 1e-12);
  EXPECT_NEAR(mapUvD(Mapping::latLong, {0, 0, 1}).x, 0.75, 1e-12);
  EXPECT_NEAR(mapUvD(Mapping::latLong, {0, 1, 0}).y, 0.0, 1e-12);
  // Sphere: the centre reflects +Z, +X to the right, +Y up, and the rim is -Z.
  EXPECT_NEAR(glm::length(mapUvD(Mapping::sphere, {0, 0, 1}) - glm::dvec2(0.5, 0.5)), 0, 1e-12);
  EXPECT_GT(mapUvD(Mapping::sphere, {1, 0, 0}).x, 0.8);
  EXPECT_LT(mapUvD(Mapping::sphere, {0, 1, 0}).y, 0.2);
  EXPECT_NEAR(glm::length(mapDirection(Mapping::sphere, {1.0, 0.5}) - glm::dvec3(0, 0, -1)), 0,
              1e-12);
  // Paraboloid: +Z at the left square's centre, -Z at the right one's; +X to the right on the
  // left, to the left on the right; the two meet on the circle.
  EXPECT_NEAR(glm::length(mapUvD(Mapping::paraboloid, {0, 0, 1}) - glm::dvec2(0.25, 0.5)), 0,
              1e-12);
  EXPECT_NEAR(glm::length(mapUvD(Mapping::paraboloid, {0, 0, -1}) - glm::dvec2(0.75, 0.5)), 0,
              1e-12);
  EXPECT_NEAR(mapUvD(Mapping::paraboloid, {1, 0, 1e-9}).x, 0.5, 1e-6);
  EXPECT_NEAR(mapUvD(Mapping::paraboloid, {1, 0, -1e-9}).x, 0.5, 1e-6);
  EXPECT_NEAR(mapUvD(Mapping::paraboloid, {0, 1, 1e-9}).y, 0.0, 1e-6);
}

TEST(EnvMapping, LaneFunctionsAgreeWithTheDoubleOnes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (Mapping m : {Mapping::latLong, Mapping::sphere, Mapping::paraboloid}) {
    float worst = 0.0f;
    for (int k = 0; k < 4000; ++k) {
      alignas(16) float x[4], y[4], z[4];
      glm::dvec3 d[4];
      for (int l = 0; l < 4; ++l) {
        d[l] = unit({U(rng), U(rng), U(rng)});
        if (m == Mapping::sphere && d[l].z < -0.99) d[l].z = 0.0, d[l] = unit(d[l]);
        x[l] = float(d[l].x), y[l] = float(d[l].y), z[l] = float(d[l].z);
      }
      const glm::vec<3, simd::qfloat> dl(simd::qfloat::load(x), simd::qfloat::load(y),
                                         simd::qfloat::load(z));
      const glm::vec<2, simd::qfloat> uv = mapUv(m, dl);
      for (int l = 0; l < 4; ++l) {
        const glm::dvec2 ref = mapUvD(m, glm::dvec3(x[l], y[l], z[l]));
        if (m == Mapping::latLong && std::abs(ref.x - 0.0) < 1e-3) continue;  // the u seam
        worst =
            std::max({worst, std::abs(uv.x[l] - float(ref.x)), std::abs(uv.y[l] - float(ref.y))});
      }
    }
    EXPECT_LT(worst, 4e-7f) << mappingName(m);  // a few float ulp of 0.5..1
  }
}

TEST(EnvMapping, SolidAnglesSumToTheSphere) {
  double cube = 0.0;
  for (int32_t j = 0; j < 64; ++j)
    for (int32_t i = 0; i < 64; ++i) cube += 6.0 * cubeTexelSolidAngle(i, j, 64);
  EXPECT_NEAR(cube, 4.0 * kPi, 1e-12);
  // The densities' midpoint sums (the sphere and paraboloid discs' rims cut texels: 1e-2).
  for (Mapping m : {Mapping::latLong, Mapping::sphere, Mapping::paraboloid}) {
    const int n = 1024;
    double sum = 0.0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        sum += solidAngleDensity(m, {(x + 0.5) / n, (y + 0.5) / n}) / (double(n) * n);
    EXPECT_NEAR(sum, 4.0 * kPi, m == Mapping::latLong ? 1e-5 : 1e-2) << mappingName(m);
  }
}

TEST(EnvConvert, LabelledFacesLandOnTheirAxesInEveryMapping) {
  const TextureCube labelled = cubeOf(32, [](int face, glm::dvec3) { return kFaceColour[face]; });
  EnvMap cube{Mapping::cube, labelled, {}};
  // Six axes and 14 other directions, each well inside its face's region.
  std::vector<glm::dvec3> dirs = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                  {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (int s = 0; s < 8; ++s)
    dirs.push_back(unit({s & 1 ? 1.0 : -1.0, s & 2 ? 0.3 : -0.3, s & 4 ? 0.2 : -0.2}));
  for (Mapping m : {Mapping::latLong, Mapping::sphere, Mapping::paraboloid}) {
    const EnvMap out = convert(cube, m, 64);
    for (const glm::dvec3& d : dirs) {
      if (m == Mapping::sphere && d.z < -0.9) continue;  // -Z is the rim
      const glm::vec4 c = texelAt(out.image, mapUvD(m, d));
      const glm::vec4 want = kFaceColour[majorFace(d)];
      EXPECT_LT(glm::length(c - want), 1e-5f)
          << mappingName(m) << " at (" << d.x << ", " << d.y << ", " << d.z << ")";
    }
    // And back into a cube: every face's centre has its own colour again.
    const EnvMap back = convert(out, Mapping::cube, 32);
    for (int f = 0; f < 6; ++f) {
      if (m == Mapping::sphere && f == 5) continue;
      EXPECT_LT(glm::length(back.cube.texel(f, 0, 16, 16) - kFaceColour[f]), 1e-5f)
          << mappingName(m) << " face " << f;
    }
  }
}

namespace {

/// Whether a direction is near a documented singularity of mapping m: the sphere map's rim (-Z,
/// within 30 degrees), the lat-long's poles (within 5 degrees), the paraboloid's equator (within
/// 3 degrees), where texels are spread over a line or filtered across the seam.
bool nearSingularity(Mapping m, glm::dvec3 d) {
  switch (m) {
    case Mapping::sphere:
      return d.z < -0.866;
    case Mapping::latLong:
      return std::abs(d.y) > 0.9962;
    case Mapping::paraboloid:
      return std::abs(d.z) < 0.0523;
    default:
      return false;
  }
}

/// Mean absolute difference of two maps of one mapping and size over texels (level 0) whose
/// direction is away from the singularities of `a` and `b`, relative to the mean of `ref`.
double relativeMae(const EnvMap& ref, const EnvMap& got, Mapping other) {
  double diff = 0.0, sum = 0.0;
  auto add = [&](glm::dvec3 d, glm::vec4 r, glm::vec4 g) {
    if (nearSingularity(ref.mapping, d) || nearSingularity(other, d)) return;
    for (int c = 0; c < 3; ++c) diff += std::abs(double(r[c]) - double(g[c])), sum += r[c];
  };
  if (ref.mapping == Mapping::cube) {
    const int32_t n = ref.cube.size();
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < n; ++j)
        for (int32_t i = 0; i < n; ++i)
          add(unit(cubeTexelDirection(f, i, j, n)), ref.cube.texel(f, 0, i, j),
              got.cube.texel(f, 0, i, j));
  } else {
    const int32_t w = ref.image.width(), h = ref.image.height();
    for (int32_t y = 0; y < h; ++y)
      for (int32_t x = 0; x < w; ++x) {
        const glm::dvec2 uv((x + 0.5) / w, (y + 0.5) / h);
        if (solidAngleDensity(ref.mapping, uv) == 0.0) continue;  // outside a disc
        add(mapDirection(ref.mapping, uv), ref.image.texel(0, x, y), got.image.texel(0, x, y));
      }
  }
  return diff / sum;
}

}  // namespace

TEST(EnvConvert, EveryPairRoundTripsWithinTwoPercentOnARealMap) {
  // venice_sunset with its sun clipped at 8 (about 20 times the map's mean): a sun of a few texels
  // is spread by any resampling and would make the mean error a measure of the sun alone (the
  // unclipped sun's energy is checked by MeanRadianceIsKept).
  Texture2D venice =
      Texture2D::load(std::string(TESSERA_SOURCE_DIR) +
                          "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr",
                      false, false);
  auto* px = static_cast<glm::vec4*>(venice.levelData(0));
  for (size_t k = 0; k < size_t(venice.width()) * size_t(venice.height()); ++k)
    px[k] = glm::min(px[k], glm::vec4(8.0f));
  venice.generateMipmaps();
  const EnvMap source{Mapping::latLong, {}, venice};
  for (Mapping a : kAll) {
    // The starting map in a, at a quarter of venice's resolution.
    const EnvMap start = convert(source, a, defaultSize(source, a) / 4);
    const int32_t startSize = a == Mapping::cube ? start.cube.size() : start.image.height();
    for (Mapping b : kAll) {
      if (a == b) continue;
      const EnvMap there = convert(start, b, defaultSize(start, b));
      const EnvMap back = convert(there, a, startSize);
      const double mae = relativeMae(start, back, b);
      std::printf("round trip %s -> %s -> %s: mean absolute error %.3f%% of the mean\n",
                  mappingName(a), mappingName(b), mappingName(a), 100.0 * mae);
      EXPECT_LE(mae, 0.02) << mappingName(a) << " -> " << mappingName(b);
    }
  }
}

namespace {

/// The mean radiance over the sphere, sum L dOmega / sum dOmega (red, green, blue summed).
double meanRadiance(const EnvMap& m) {
  double l = 0.0, omega = 0.0;
  if (m.mapping == Mapping::cube) {
    const int32_t n = m.cube.size();
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < n; ++j)
        for (int32_t i = 0; i < n; ++i) {
          const glm::vec4 c = m.cube.texel(f, 0, i, j);
          const double w = cubeTexelSolidAngle(i, j, n);
          l += w * (double(c.x) + c.y + c.z), omega += w;
        }
  } else {
    const int32_t w = m.image.width(), h = m.image.height();
    for (int32_t y = 0; y < h; ++y)
      for (int32_t x = 0; x < w; ++x) {
        const glm::vec4 c = m.image.texel(0, x, y);
        const double d = solidAngleDensity(m.mapping, {(x + 0.5) / w, (y + 0.5) / h});
        l += d * (double(c.x) + c.y + c.z), omega += d;
      }
  }
  return l / omega;
}

}  // namespace

TEST(EnvConvert, MeanRadianceIsKeptWithTheSun) {
  // venice_sunset as it is, sun and all: every conversion keeps the mean radiance (the energy of
  // the environment) within 1%.
  const EnvMap source{
      Mapping::latLong,
      {},
      Texture2D::load(std::string(TESSERA_SOURCE_DIR) +
                          "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr",
                      false, true)};
  const double want = meanRadiance(source);
  for (Mapping m : kAll) {
    const EnvMap e = convert(source, m, defaultSize(source, m) / 2);
    const double got = meanRadiance(e);
    std::printf("mean radiance in %s: %.4f (source %.4f)\n", mappingName(m), got, want);
    EXPECT_NEAR(got / want, 1.0, 0.01) << mappingName(m);
  }
}

TEST(EnvConvert, MinifyingDoesNotAlias) {
  // A lat-long checkerboard of 1-texel squares, converted into a small cube: every cube texel
  // covers many squares, so it must be their mean (0.5), not whichever square it hits.
  const int32_t w = 1024, h = 512;
  std::vector<float> px(size_t(w) * h * 4);
  for (int32_t y = 0; y < h; ++y)
    for (int32_t x = 0; x < w; ++x)
      for (int c = 0; c < 4; ++c)
        px[(size_t(y) * w + size_t(x)) * 4 + size_t(c)] = float((x + y) & 1);
  const EnvMap checker{
      Mapping::latLong, {}, Texture2D::fromPixels(w, h, 4, 4, px.data(), false, true)};
  const EnvMap small = convert(checker, Mapping::cube, 16);
  double worst = 0.0;
  for (int f = 0; f < 6; ++f)
    for (int32_t j = 0; j < 16; ++j)
      for (int32_t i = 0; i < 16; ++i)
        worst = std::max(worst, std::abs(small.cube.texel(f, 0, i, j).x - 0.5));
  EXPECT_LT(worst, 0.02);
}

TEST(EnvConvert, SameBytesWithAnyThreadCount) {
  const TextureCube c = cubeOf(24, [](int, glm::dvec3 d) {
    return glm::vec4(float(d.x * d.x), float(0.5 + 0.5 * d.y), float(d.z > 0.3), 1.0f);
  });
  const EnvMap cube{Mapping::cube, c, {}};
  std::vector<std::vector<float>> runs;
  for (int threads : {1, 2, 7}) {
    setThreadCount(threads);
    std::vector<float> all;
    for (Mapping m : {Mapping::latLong, Mapping::sphere, Mapping::paraboloid}) {
      const EnvMap e = convert(cube, m, 40);
      const EnvMap back = convert(e, Mapping::cube, 24);
      for (int32_t y = 0; y < e.image.height(); ++y)
        for (int32_t x = 0; x < e.image.width(); ++x)
          for (int k = 0; k < 4; ++k) all.push_back(e.image.texel(0, x, y)[k]);
      for (int f = 0; f < 6; ++f)
        for (int32_t j = 0; j < 24; ++j)
          for (int32_t i = 0; i < 24; ++i)
            for (int k = 0; k < 4; ++k) all.push_back(back.cube.texel(f, 0, i, j)[k]);
    }
    runs.push_back(std::move(all));
  }
  setThreadCount(0);
  EXPECT_TRUE(runs[0] == runs[1]);
  EXPECT_TRUE(runs[0] == runs[2]);
}

TEST(EnvConvert, BadArgumentsAreRefused) {
  EXPECT_THROW(convert(EnvMap{}, Mapping::latLong, 16), std::invalid_argument);
  const EnvMap cube{Mapping::cube, cubeOf(4, [](int, glm::dvec3) { return glm::vec4(1); }), {}};
  EXPECT_THROW(convert(cube, Mapping::latLong, 0), std::invalid_argument);
  EXPECT_THROW(convert(cube, Mapping::latLong, 16385), std::invalid_argument);
  EXPECT_THROW(
      cubeFromLayout(Texture2D::create(Format::rgba32Float, 40, 30, false), CubeLayout::vcross),
      std::invalid_argument);
}

// --- Layouts
// ---------------------------------------------------------------------------------------

TEST(EnvLayout, EveryEdgeTheLayoutSharesIsTheSameCubeEdge) {
  // Wherever two neighbouring texels of the layout image belong to different faces, they must be
  // neighbours on the cube too (cubeAdjacentTexel, the sampling library's seam rule): otherwise a
  // face is flipped or rotated.
  const int32_t n = 8;
  for (CubeLayout l : {CubeLayout::hcross, CubeLayout::vcross}) {
    std::map<std::pair<int, int>, std::array<int32_t, 3>> owner;  // image texel -> face, i, j
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < n; ++j)
        for (int32_t i = 0; i < n; ++i) {
          const glm::ivec2 p = layoutTexel(l, f, i, j, n);
          owner[{p.x, p.y}] = {f, i, j};
        }
    int shared = 0;
    for (const auto& [p, t] : owner)
      for (const glm::ivec2 step : {glm::ivec2(1, 0), glm::ivec2(0, 1)}) {
        auto it = owner.find({p.first + step.x, p.second + step.y});
        if (it == owner.end() || it->second[0] == t[0]) continue;
        const int32_t i = t[1], j = t[2];
        // Which side of face t[0] the neighbour is on, in the face's own (i, j).
        int nf = -1;
        for (glm::ivec2 off :
             {glm::ivec2(1, 0), glm::ivec2(-1, 0), glm::ivec2(0, 1), glm::ivec2(0, -1)}) {
          int f2;
          int32_t i2, j2;
          if (cubeAdjacentTexel(t[0], i + off.x, j + off.y, n, f2, i2, j2) && f2 == it->second[0] &&
              i2 == it->second[1] && j2 == it->second[2])
            nf = f2;
        }
        EXPECT_EQ(nf, it->second[0])
            << layoutName(l) << ": face " << t[0] << " (" << i << ", " << j << ") next to face "
            << it->second[0] << " (" << it->second[1] << ", " << it->second[2] << ")";
        ++shared;
      }
    EXPECT_EQ(shared, 5 * n) << layoutName(l);
  }
}

TEST(EnvLayout, HorizontalCrossAsTheSamplingLibraryCutsItAndEveryLayoutRoundTrips) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> U(0.0f, 4.0f);
  const TextureCube c =
      cubeOf(8, [&](int, glm::dvec3) { return glm::vec4(U(rng), U(rng), U(rng), 1); });
  const Texture2D cross = layoutImage(c, CubeLayout::hcross);
  const TextureCube lib = TextureCube::fromHorizontalCross(cross, false);
  for (CubeLayout l :
       {CubeLayout::hcross, CubeLayout::vcross, CubeLayout::hstrip, CubeLayout::vstrip}) {
    const Texture2D img = layoutImage(c, l);
    EXPECT_EQ(layoutFromSize(img.width(), img.height()), l);
    const TextureCube back = cubeFromLayout(img, l);
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < 8; ++j)
        for (int32_t i = 0; i < 8; ++i) {
          ASSERT_EQ(back.texel(f, 0, i, j), c.texel(f, 0, i, j)) << layoutName(l);
          if (l == CubeLayout::hcross) {
            ASSERT_EQ(lib.texel(f, 0, i, j), c.texel(f, 0, i, j));
          }
        }
  }
}
