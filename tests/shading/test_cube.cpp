// Cube maps against hand-derived expectations: the spec's face table and tie rule, seamless edges
// and corners, the cube LOD (derivative transformation), construction from files, strips and
// crosses, and SIMD against scalar lanes.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <random>

#include <unistd.h>

#include "tessera/shading/color.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;

namespace {

// A float cube map whose texel (x, y) of face f, level l holds (x, y, f, l): every texel, face and
// level distinct, and a nearest lookup says exactly where it read.
TextureCube indexCube(int size) {
  std::array<std::vector<std::vector<glm::vec4>>, 6> levels;
  for (int f = 0; f < 6; ++f) {
    int n = size;
    for (int l = 0; l < fullMipCount(size, size); ++l) {
      std::vector<glm::vec4> px;
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) px.push_back(glm::vec4(float(x), float(y), float(f), float(l)));
      levels[size_t(f)].push_back(px);
      n = std::max(1, n / 2);
    }
  }
  return TextureCube::fromLevels(Format::rgba32Float, levels, size);
}

using Q = simd::qfloat;
using V3 = glm::vec<3, Q>;

glm::vec4 lane0(const glm::vec<4, Q>& v) { return glm::vec4(v.x[0], v.y[0], v.z[0], v.w[0]); }

glm::vec4 lookupLod(const TextureCube& t, const CubeSampler& s, glm::vec3 d, float lod = 0.0f) {
  return lane0(textureLod(t, s, V3(Q(d.x), Q(d.y), Q(d.z)), Q(lod)));
}

CubeSampler nearestSampler() {
  CubeSampler s;
  s.sampler.magFilter = s.sampler.minFilter = Filter::nearest;
  s.sampler.mipmapMode = MipmapMode::nearest;
  return s;
}
CubeSampler linearSampler() {
  CubeSampler s;
  s.sampler.mipmapMode = MipmapMode::nearest;
  return s;
}

// (texel x, texel y, face) as read by a nearest lookup.
glm::ivec3 where(const glm::vec4& c) { return glm::ivec3(int(c.x), int(c.y), int(c.z)); }

}  // namespace

// A direction into the middle of each face reads that face's centre texel; a direction towards
// the face's (s, t) = (0, 0) corner, written out from the spec's table by hand, reads texel (0, 0),
// and towards (1, 0) and (0, 1) texels (4, 0) and (0, 4).
TEST(cube, FacesAndOrientationFollowTheSpecTable) {
  const TextureCube t = indexCube(5);
  const CubeSampler s = nearestSampler();
  const glm::vec3 centre[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  // sc = -0.8 and tc = -0.8 on each face (s = t = 0.1): +X: sc = -rz, tc = -ry; -X: sc = +rz,
  // tc = -ry; +Y: sc = +rx, tc = +rz; -Y: sc = +rx, tc = -rz; +Z: sc = +rx, tc = -ry;
  // -Z: sc = -rx, tc = -ry.
  const glm::vec3 st00[6] = {{1, 0.8f, 0.8f},   {-1, 0.8f, -0.8f}, {-0.8f, 1, -0.8f},
                             {-0.8f, -1, 0.8f}, {-0.8f, 0.8f, 1},  {0.8f, 0.8f, -1}};
  // sc = +0.8, tc = -0.8 (s = 0.9, t = 0.1).
  const glm::vec3 st10[6] = {{1, 0.8f, -0.8f}, {-1, 0.8f, 0.8f}, {0.8f, 1, -0.8f},
                             {0.8f, -1, 0.8f}, {0.8f, 0.8f, 1},  {-0.8f, 0.8f, -1}};
  // sc = -0.8, tc = +0.8 (s = 0.1, t = 0.9).
  const glm::vec3 st01[6] = {{1, -0.8f, 0.8f},   {-1, -0.8f, -0.8f}, {-0.8f, 1, 0.8f},
                             {-0.8f, -1, -0.8f}, {-0.8f, -0.8f, 1},  {0.8f, -0.8f, -1}};
  for (int f = 0; f < 6; ++f) {
    SCOPED_TRACE("face " + std::to_string(f));
    EXPECT_EQ(where(lookupLod(t, s, centre[f])), glm::ivec3(2, 2, f));
    EXPECT_EQ(where(lookupLod(t, s, st00[f])), glm::ivec3(0, 0, f));
    EXPECT_EQ(where(lookupLod(t, s, st10[f])), glm::ivec3(4, 0, f));
    EXPECT_EQ(where(lookupLod(t, s, st01[f])), glm::ivec3(0, 4, f));
    // Scaling the direction changes nothing.
    EXPECT_EQ(where(lookupLod(t, s, st00[f] * 37.5f)), glm::ivec3(0, 0, f));
    const CubeCoords c = cubeFaceCoords(st00[f]);
    EXPECT_EQ(c.face, f);
    EXPECT_FLOAT_EQ(c.s, 0.1f);
    EXPECT_FLOAT_EQ(c.t, 0.1f);
  }
  // Level 1 (2x2) and level 2 (1x1) of the same face.
  EXPECT_EQ(lookupLod(t, s, st00[3], 1.0f), glm::vec4(0, 0, 3, 1));
  EXPECT_EQ(lookupLod(t, s, st10[3], 2.0f), glm::vec4(0, 0, 3, 2));
}

// The spec's recommended tie rule: rz wins over ry and rx, then ry wins over rx. The sign bit of
// the winning component picks the face.
TEST(cube, TiesFollowTheSpecRule) {
  struct Case {
    glm::vec3 d;
    int face;
  };
  const Case cases[] = {
      {{1, 1, 0}, 2},  {{1, -1, 0}, 3},  {{-1, 1, 0}, 2},    {{1, 0, 1}, 4},     {{1, 0, -1}, 5},
      {{0, 1, 1}, 4},  {{0, -1, -1}, 5}, {{1, 1, 1}, 4},     {{-1, -1, -1}, 5},  {{1, 1, -1}, 5},
      {{-2, 2, 2}, 4}, {{3, -3, 1}, 3},  {{0, 0, -0.0f}, 5}, {{-0.0f, 0, 0}, 4},
  };
  const TextureCube t = indexCube(5);
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << c.d.x << "," << c.d.y << "," << c.d.z);
    EXPECT_EQ(cubeFaceCoords(c.d).face, c.face);
    if (c.d != glm::vec3(0.0f)) {
      EXPECT_EQ(int(lookupLod(t, nearestSampler(), c.d).z), c.face);
    }
  }
}

// Leaving a face across any edge and coming back across the same edge is the identity, and the
// neighbour of an edge texel is on the face the edge's direction selects.
TEST(cube, AdjacentTexelsAreConsistent) {
  for (int n : {1, 2, 5, 8}) {
    for (int f = 0; f < 6; ++f) {
      for (int k = 0; k < n; ++k) {
        const int32_t probes[4][2] = {{-1, k}, {n, k}, {k, -1}, {k, n}};
        for (const auto& p : probes) {
          int f2, f3;
          int32_t i2, j2, i3, j3;
          ASSERT_TRUE(cubeAdjacentTexel(f, p[0], p[1], n, f2, i2, j2));
          EXPECT_NE(f2, f) << "face " << f << " texel " << p[0] << "," << p[1];
          EXPECT_NE(f2 / 2, f / 2);
          ASSERT_GE(i2, 0);
          ASSERT_LT(i2, n);
          ASSERT_GE(j2, 0);
          ASSERT_LT(j2, n);
          // The texel of f2 on the edge shared with f: step back out of f2 towards f.
          const bool onLeft = i2 == 0, onRight = i2 == n - 1, onTop = j2 == 0,
                     onBottom = j2 == n - 1;
          bool back = false;
          const int32_t steps[4][2] = {{i2 - 1, j2}, {i2 + 1, j2}, {i2, j2 - 1}, {i2, j2 + 1}};
          const bool valid[4] = {onLeft, onRight, onTop, onBottom};
          for (int s = 0; s < 4; ++s) {
            if (!valid[s]) continue;
            if (cubeAdjacentTexel(f2, steps[s][0], steps[s][1], n, f3, i3, j3) && f3 == f &&
                i3 == std::clamp(p[0], 0, n - 1) && j3 == std::clamp(p[1], 0, n - 1))
              back = true;
          }
          EXPECT_TRUE(back) << "face " << f << " texel " << p[0] << "," << p[1] << " size " << n;
        }
      }
      int f2;
      int32_t i2, j2;
      EXPECT_FALSE(cubeAdjacentTexel(f, -1, -1, n, f2, i2, j2));  // a corner
      EXPECT_FALSE(cubeAdjacentTexel(f, 0, 0, n, f2, i2, j2));    // inside
    }
  }
}

// A lookup exactly on each of the 12 cube edges (two components +-1, the third 0) is a 50/50 blend
// of the edge texels of the two faces that meet there; each is read independently by a nearest
// lookup just inside its face.
TEST(cube, EdgeLookupsBlendBothFacesHalfAndHalf) {
  const TextureCube t = indexCube(5);
  int edges = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (float sa : {-1.0f, 1.0f})
        for (float sb : {-1.0f, 1.0f}) {
          glm::vec3 d(0.0f);
          d[a] = sa;
          d[b] = sb;
          glm::vec3 intoA = d, intoB = d;
          intoA[b] *= 0.9f;  // a is the major axis: the face of axis a
          intoB[a] *= 0.9f;
          const glm::vec4 ca = lookupLod(t, nearestSampler(), intoA);
          const glm::vec4 cb = lookupLod(t, nearestSampler(), intoB);
          ASSERT_NE(ca.z, cb.z);
          const glm::vec4 got = lookupLod(t, linearSampler(), d);
          SCOPED_TRACE(testing::Message() << d.x << "," << d.y << "," << d.z);
          EXPECT_FLOAT_EQ(got.x, 0.5f * (ca.x + cb.x));
          EXPECT_FLOAT_EQ(got.y, 0.5f * (ca.y + cb.y));
          EXPECT_FLOAT_EQ(got.z, 0.5f * (ca.z + cb.z));  // both faces, half each
          ++edges;
        }
  EXPECT_EQ(edges, 12);
}

// A lookup exactly at each of the 8 cube corners: the footprint has three real texels (one per
// face meeting there) and the missing fourth is their average, so the result is the plain average
// of the three corner texels, each read by a nearest lookup just inside its face.
TEST(cube, CornerLookupsAverageTheThreeFaces) {
  const TextureCube t = indexCube(5);
  for (float sx : {-1.0f, 1.0f})
    for (float sy : {-1.0f, 1.0f})
      for (float sz : {-1.0f, 1.0f}) {
        const glm::vec3 d(sx, sy, sz);
        glm::vec4 sum(0.0f);
        float faces = 0;
        for (int a = 0; a < 3; ++a) {
          glm::vec3 in = d * 0.9f;
          in[a] = d[a];
          const glm::vec4 c = lookupLod(t, nearestSampler(), in);
          EXPECT_EQ(int(c.z), 2 * a + (d[a] < 0 ? 1 : 0));
          sum += c;
          faces += c.z;
        }
        const glm::vec4 got = lookupLod(t, linearSampler(), d);
        SCOPED_TRACE(testing::Message() << d.x << "," << d.y << "," << d.z);
        EXPECT_NEAR(got.x, sum.x / 3.0f, 1e-6f);
        EXPECT_NEAR(got.y, sum.y / 3.0f, 1e-6f);
        EXPECT_NEAR(got.z, faces / 3.0f, 1e-6f);
      }
}

// Near (not at) a corner the weights are the bilinear ones with the missing corner texel replaced
// by the average of the other three; computed by hand for +Z's (s, t) = (1, 0) corner of a 4x4
// face: s = 0.96875 gives u - 0.5 = 3.375 (i0 = 3, alpha = 0.375, i0 + 1 = 4 is off the right
// edge), t = 0.0625 gives v - 0.5 = -0.25 (j0 = -1 is off the top edge, beta = 0.75).
TEST(cube, CornerWeightsByHand) {
  const TextureCube t = indexCube(4);
  const float s = 0.96875f, tt = 0.0625f;
  const glm::vec3 d(2.0f * s - 1.0f, -(2.0f * tt - 1.0f), 1.0f);  // +Z: sc = rx, tc = -ry
  ASSERT_EQ(cubeFaceCoords(d).face, 4);
  const glm::vec4 inFace = t.texel(4, 0, 3, 0);  // (i0, j0 + 1): the only texel on +Z
  int f;
  int32_t i, j;
  // (i0, j0) = (3, -1): across +Z's top edge (t = 0 is ry = +1), onto +Y.
  ASSERT_TRUE(cubeAdjacentTexel(4, 3, -1, 4, f, i, j));
  EXPECT_EQ(f, 2);
  EXPECT_EQ(glm::ivec2(i, j), glm::ivec2(3, 3));  // +Y's bottom row (t = 1 is rz = +1), right end
  const glm::vec4 up = t.texel(f, 0, i, j);
  // (i0 + 1, j0 + 1) = (4, 0): across the right edge (s = 1 is rx = +1), onto +X's left column.
  ASSERT_TRUE(cubeAdjacentTexel(4, 4, 0, 4, f, i, j));
  EXPECT_EQ(f, 0);
  EXPECT_EQ(glm::ivec2(i, j), glm::ivec2(0, 0));
  const glm::vec4 right = t.texel(f, 0, i, j);
  const glm::vec4 corner = (up + inFace + right) / 3.0f;  // (i0 + 1, j0): missing
  const float a = 0.375f, b = 0.75f;
  const glm::vec4 want =
      (1 - a) * (1 - b) * up + a * (1 - b) * corner + (1 - a) * b * inFace + a * b * right;
  const glm::vec4 got = lookupLod(t, linearSampler(), d);
  for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(got[ch], want[ch], 1e-5f) << ch;
}

// Without seamless filtering a face is a 2D texture with the sampler's address modes: the edge
// lookup reads only the selected face.
TEST(cube, NonSeamlessClampsToTheFace) {
  const TextureCube t = indexCube(5);
  CubeSampler s = linearSampler();
  s.seamless = false;
  s.sampler.addressModeU = s.sampler.addressModeV = AddressMode::clampToEdge;
  const glm::vec4 got = lookupLod(t, s, glm::vec3(1, 0, 1));  // +Z (tie), s = 1
  EXPECT_EQ(got, glm::vec4(4, 2, 4, 0));
}

namespace {
V3 quadOf(glm::vec3 d, glm::vec3 dx, glm::vec3 dy) {
  auto q = [&](int c) { return Q(d[c], d[c] + dx[c], d[c] + dy[c], d[c] + dx[c] + dy[c]); };
  return V3(q(0), q(1), q(2));
}
}  // namespace

// The LOD of a cube lookup on a known footprint (64x64 faces). At +Z's centre a step of 1/8 along
// x moves s by 1/16: rho = 4, lambda = 2. Off centre, at (0.5, 0, 1), a step of 1/2 along z moves
// s = 0.5 * rx / rz + 0.5 by -0.125 through the quotient rule's sc * drc term alone (rho_x = 8),
// and a step of 1/16 along y moves t by -1/32 (rho_y = 2): lambda = 3.
TEST(cube, LodFromTheDerivativeTransformation) {
  const TextureCube t = indexCube(64);
  ASSERT_EQ(t.levels(), 7);
  Sampler s;
  V3 p = quadOf({0, 0, 1}, {0.125f, 0, 0}, {0, 0.0625f, 0});
  EXPECT_EQ(textureQueryLod(t, s, p).y[0], 2.0f);
  EXPECT_EQ(textureQueryLod(t, s, p).x[0], 2.0f);
  p = quadOf({0.5f, 0, 1}, {0, 0, 0.5f}, {0, 0.0625f, 0});
  EXPECT_EQ(textureQueryLod(t, s, p).y[0], 3.0f);
  // Per pixel (the cube default) each lane has its own LOD; per quad every lane gets lane 0's.
  EXPECT_NE(textureQueryLod(t, s, p).y[1], 3.0f);  // lane 1 sits at z = 1.5
  CubeSampler pq;
  pq.lodDerivatives = LodDerivatives::perQuad;
  for (int lane = 0; lane < 4; ++lane) EXPECT_EQ(textureQueryLod(t, pq, p).y[lane], 3.0f);
  // Sampler::lodDerivatives does not change a cube lookup.
  Sampler sq = s;
  sq.lodDerivatives = LodDerivatives::perQuad;
  EXPECT_NE(textureQueryLod(t, sq, p).y[1], 3.0f);
  // textureGrad with the same derivatives, and the level it reads (A holds the level).
  const V3 dx(Q(0.0f), Q(0.0f), Q(0.5f)), dy(Q(0.0f), Q(0.0625f), Q(0.0f));
  CubeSampler cs;
  cs.sampler.mipmapMode = MipmapMode::nearest;
  EXPECT_EQ(lane0(textureGrad(t, cs, p, dx, dy)).w, 3.0f);
  EXPECT_EQ(lane0(texture(t, cs, p)).w, 3.0f);
  EXPECT_EQ(lane0(texture(t, cs, p, -1.0f)).w, 2.0f);  // shader bias
  // Linear mipmapping halfway between levels 3 and 4.
  cs.sampler.mipmapMode = MipmapMode::linear;
  EXPECT_FLOAT_EQ(lane0(texture(t, cs, p, 0.5f)).w, 3.5f);
  // maxAbs: max(|ds/dx|, |dt/dx|, |ds/dy|, |dt/dy|) * 64 is 8 here as well.
  Sampler ma = s;
  ma.lodApproximation = LodApproximation::maxAbs;
  EXPECT_EQ(textureQueryLod(t, ma, p).y[0], 3.0f);
  EXPECT_EQ(textureQueryLevels(t), 7);
  EXPECT_EQ(textureSize(t, 2), glm::ivec2(16, 16));
}

// 8-bit and sRGB faces: nearest lookups return exactly the stored value (c / 255, or the sRGB
// table's linear value), as the 2D sampler does.
TEST(cube, ByteFormatsDecodeExactly) {
  std::array<std::vector<uint8_t>, 6> px;
  std::array<const void*, 6> ptr;
  for (int f = 0; f < 6; ++f) {
    for (int i = 0; i < 4 * 4; ++i)
      px[size_t(f)].insert(px[size_t(f)].end(),
                           {uint8_t(10 * i + 1), uint8_t(40 * f + 3), uint8_t(200 - i), 128});
    ptr[size_t(f)] = px[size_t(f)].data();
  }
  for (bool srgb : {false, true}) {
    const TextureCube t = TextureCube::fromPixels(4, 4, 1, ptr, srgb);
    EXPECT_EQ(t.format(), srgb ? Format::rgba8Srgb : Format::rgba8Unorm);
    EXPECT_EQ(t.levels(), 3);
    const glm::vec4 c = lookupLod(t, nearestSampler(), glm::vec3(-0.6f, 0.6f, -1.0f));  // -Z (1, 0)
    const uint8_t* p = px[5].data() + (0 * 4 + 3) * 4;
    auto dec = [&](uint8_t v) { return srgb ? srgb8ToLinear(v) : unorm8ToFloat(v); };
    EXPECT_EQ(c, glm::vec4(dec(p[0]), dec(p[1]), dec(p[2]), unorm8ToFloat(p[3])));
  }
}

namespace {

// A w x h float image whose texel (x, y) is (x, y, id, 1).
Texture2D idImage(int w, int h, float id) {
  std::vector<glm::vec4> px;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px.push_back(glm::vec4(float(x), float(y), id, 1.0f));
  return Texture2D::fromLevels(Format::rgba32Float, {px}, w, h);
}

void expectFace(const TextureCube& c, int f, int x0, int y0, const Texture2D& src) {
  for (int y = 0; y < c.size(); ++y)
    for (int x = 0; x < c.size(); ++x)
      ASSERT_EQ(c.texel(f, 0, x, y), src.texel(0, x0 + x, y0 + y)) << "face " << f;
}

}  // namespace

TEST(cube, VerticalStripAndHorizontalCross) {
  const int n = 4;
  const Texture2D strip = idImage(n, 6 * n, 7.0f);
  const TextureCube a = TextureCube::fromVerticalStrip(strip);
  EXPECT_EQ(a.size(), n);
  EXPECT_EQ(a.levels(), 3);
  EXPECT_EQ(a.format(), Format::rgba32Float);
  for (int f = 0; f < 6; ++f) expectFace(a, f, 0, f * n, strip);
  const Texture2D cross = idImage(4 * n, 3 * n, 9.0f);
  const TextureCube b = TextureCube::fromHorizontalCross(cross);
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  for (int f = 0; f < 6; ++f) expectFace(b, f, cell[f][0] * n, cell[f][1] * n, cross);
  EXPECT_THROW(TextureCube::fromVerticalStrip(idImage(4, 20, 0)), std::invalid_argument);
  EXPECT_THROW(TextureCube::fromHorizontalCross(idImage(16, 16, 0)), std::invalid_argument);
  // Byte strips keep their codes.
  std::vector<uint8_t> bytes(size_t(n) * 6 * n * 4);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(i * 7);
  const Texture2D bstrip = Texture2D::fromPixels(n, 6 * n, 4, 1, bytes.data(), true, false);
  const TextureCube c = TextureCube::fromVerticalStrip(bstrip);
  EXPECT_EQ(c.format(), Format::rgba8Srgb);
  for (int f = 0; f < 6; ++f) expectFace(c, f, 0, f * n, bstrip);
}

// In a horizontal cross every shared edge of the unfolding is the same cube edge: the texels on
// both sides of the cross's internal seams are neighbours for the sampler too.
TEST(cube, HorizontalCrossSeamsAreCubeEdges) {
  const int n = 4;
  const TextureCube b = TextureCube::fromHorizontalCross(idImage(4 * n, 3 * n, 0.0f));
  // Texel (x, y) of face f came from cross texel (cell x * n + x, cell y * n + y): seams inside
  // the cross are pairs of cross texels one step apart.
  const int cell[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
  int seams = 0;
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < n; ++k) {
      const int32_t probes[4][2] = {{-1, k}, {n, k}, {k, -1}, {k, n}};
      for (const auto& p : probes) {
        int f2;
        int32_t i2, j2;
        ASSERT_TRUE(cubeAdjacentTexel(f, p[0], p[1], n, f2, i2, j2));
        // Where the cross would have put the out-of-face texel, if that cell holds f2.
        const int cx = cell[f][0] * n + p[0], cy = cell[f][1] * n + p[1];
        if (cx < 0 || cy < 0 || cx >= 4 * n || cy >= 3 * n) continue;
        if (cell[f2][0] != cx / n || cell[f2][1] != cy / n) continue;
        EXPECT_EQ(glm::ivec2(cell[f2][0] * n + i2, cell[f2][1] * n + j2), glm::ivec2(cx, cy));
        ++seams;
      }
    }
  // 5 internal seams of the cross (+Y/+Z, -X/+Z, +Z/+X, +X/-Z, +Z/-Y), n texels each, both ways.
  EXPECT_EQ(seams, 5 * n * 2);
}

TEST(cube, LoadsSixFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tessera_cube_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::array<std::string, 6> paths;
  std::array<std::vector<uint8_t>, 6> px;
  for (int f = 0; f < 6; ++f) {
    paths[size_t(f)] = (dir / ("face" + std::to_string(f) + ".png")).string();
    for (int i = 0; i < 8 * 8; ++i)
      px[size_t(f)].insert(px[size_t(f)].end(),
                           {uint8_t(i * 3), uint8_t(f * 40), uint8_t(255 - i)});
    auto out = OIIO::ImageOutput::create(paths[size_t(f)]);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->open(paths[size_t(f)], OIIO::ImageSpec(8, 8, 3, OIIO::TypeDesc::UINT8)));
    ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px[size_t(f)].data()));
    out->close();
  }
  const TextureCube c = TextureCube::load(paths, false);
  fs::remove_all(dir);
  EXPECT_EQ(c.size(), 8);
  EXPECT_EQ(c.levels(), 4);
  for (int f = 0; f < 6; ++f)
    for (int i = 0; i < 64; ++i) {
      const uint8_t* p = px[size_t(f)].data() + i * 3;
      ASSERT_EQ(c.texel(f, 0, i % 8, i / 8),
                glm::vec4(unorm8ToFloat(p[0]), unorm8ToFloat(p[1]), unorm8ToFloat(p[2]), 1.0f));
    }
  std::array<std::string, 6> bad = paths;
  EXPECT_THROW(TextureCube::load(bad, false), std::runtime_error);  // the files are gone
}

// A real cube map (Humus' Ryfjallet, stacked +X, -X, +Y, -Y, +Z, -Z by Bevy): with the spec's
// orientation the picture continues across every one of the 12 cube edges, so texels facing each
// other across an edge differ about as much as neighbours inside a face; reversing the edge (the
// classic orientation bug) makes them differ much more.
TEST(cube, RealStripIsContinuousAcrossAllEdges) {
  const std::string path =
      std::string(TESSERA_SHARED_DIR) + "/assets/envmaps/Ryfjallet_strip/Ryfjallet_cubemap.png";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not here (shared assets only)";
  const TextureCube c = TextureCube::loadVerticalStrip(path, true, false);
  const int n = c.size();
  ASSERT_EQ(n, 256);
  auto diff = [](glm::vec4 a, glm::vec4 b) {
    const glm::vec4 d = glm::abs(a - b);
    return double(d.x + d.y + d.z);
  };
  double inside = 0, seam = 0, flipped = 0;
  int nInside = 0, nSeam = 0;
  for (int f = 0; f < 6; ++f)
    for (int k = 0; k < n; ++k) {
      inside += diff(c.texel(f, 0, 0, k), c.texel(f, 0, 1, k)) +
                diff(c.texel(f, 0, k, 0), c.texel(f, 0, k, 1));
      nInside += 2;
      const int32_t probes[4][2] = {{-1, k}, {n, k}, {k, -1}, {k, n}};
      const int32_t edge[4][2] = {{0, k}, {n - 1, k}, {k, 0}, {k, n - 1}};
      const int32_t rev[4][2] = {{-1, n - 1 - k}, {n, n - 1 - k}, {n - 1 - k, -1}, {n - 1 - k, n}};
      for (int e = 0; e < 4; ++e) {
        int f2;
        int32_t i2, j2;
        ASSERT_TRUE(cubeAdjacentTexel(f, probes[e][0], probes[e][1], n, f2, i2, j2));
        seam += diff(c.texel(f, 0, edge[e][0], edge[e][1]), c.texel(f2, 0, i2, j2));
        ASSERT_TRUE(cubeAdjacentTexel(f, rev[e][0], rev[e][1], n, f2, i2, j2));
        flipped += diff(c.texel(f, 0, edge[e][0], edge[e][1]), c.texel(f2, 0, i2, j2));
        ++nSeam;
      }
    }
  inside /= nInside, seam /= nSeam, flipped /= nSeam;
  std::cout << "Ryfjallet: mean |difference| of neighbours inside faces " << inside
            << ", across cube edges " << seam << ", across reversed edges " << flipped << "\n";
  EXPECT_LT(seam, 2.0 * inside);
  EXPECT_GT(flipped, 4.0 * seam);
}

// Both lane types give identical bits for every lookup, with random directions and footprints.
TEST(cube, SimdAndScalarLanesAgreeBitForBit) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), du(-0.2f, 0.2f);
  std::array<std::vector<uint8_t>, 6> px;
  std::array<const void*, 6> ptr;
  for (int f = 0; f < 6; ++f) {
    for (int i = 0; i < 16 * 16 * 4; ++i) px[size_t(f)].push_back(uint8_t(rng()));
    ptr[size_t(f)] = px[size_t(f)].data();
  }
  const TextureCube cubes[3] = {TextureCube::fromPixels(16, 4, 1, ptr, false),
                                TextureCube::fromPixels(16, 4, 1, ptr, true), indexCube(16)};
  using S = scalar::qfloat;
  auto bits = [](float f) { return std::bit_cast<uint32_t>(f); };
  int compared = 0;
  for (int iter = 0; iter < 3000; ++iter) {
    const TextureCube& t = cubes[iter % 3];
    CubeSampler cs;
    cs.sampler.magFilter = iter % 5 == 0 ? Filter::nearest : Filter::linear;
    cs.sampler.minFilter = iter % 7 == 0 ? Filter::nearest : Filter::linear;
    cs.sampler.mipmapMode = MipmapMode(iter % 3);
    cs.lodDerivatives = iter % 2 ? LodDerivatives::perPixel : LodDerivatives::perQuad;
    cs.sampler.lodApproximation =
        iter % 4 == 3 ? LodApproximation::maxAbs : LodApproximation::exact;
    cs.seamless = iter % 11 != 0;
    cs.sampler.addressModeU = AddressMode(iter % 5);
    float d[3][4], dx[3][4], dy[3][4], lod[4];
    for (int c = 0; c < 3; ++c) {
      const float base = u(rng), ddx = du(rng), ddy = du(rng);
      for (int l = 0; l < 4; ++l) {
        d[c][l] = base + ((l & 1) ? ddx : 0.0f) + ((l & 2) ? ddy : 0.0f);
        dx[c][l] = du(rng);
        dy[c][l] = du(rng);
      }
    }
    for (int l = 0; l < 4; ++l) lod[l] = u(rng) * 5.0f;
    auto vec = [](float a[3][4], auto tag) {
      using T = decltype(tag);
      return glm::vec<3, T>(T::load(a[0]), T::load(a[1]), T::load(a[2]));
    };
    const V3 dq = vec(d, Q()), dxq = vec(dx, Q()), dyq = vec(dy, Q());
    const glm::vec<3, S> ds = vec(d, S()), dxs = vec(dx, S()), dys = vec(dy, S());
    const glm::vec<4, Q> r[4] = {texture(t, cs, dq, 0.25f), textureLod(t, cs, dq, Q::load(lod)),
                                 textureGrad(t, cs, dq, dxq, dyq),
                                 glm::vec<4, Q>(textureQueryLod(t, cs, dq), Q(0.0f), Q(0.0f))};
    const glm::vec<4, S> q[4] = {texture(t, cs, ds, 0.25f), textureLod(t, cs, ds, S::load(lod)),
                                 textureGrad(t, cs, ds, dxs, dys),
                                 glm::vec<4, S>(textureQueryLod(t, cs, ds), S(0.0f), S(0.0f))};
    for (int k = 0; k < 4; ++k)
      for (int ch = 0; ch < 4; ++ch)
        for (int l = 0; l < 4; ++l) {
          ASSERT_EQ(bits(r[k][ch][l]), bits(q[k][ch][l])) << "iter " << iter << " kind " << k;
          ++compared;
        }
  }
  EXPECT_EQ(compared, 3000 * 64);
}
