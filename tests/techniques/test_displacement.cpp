// Displacement (techniques/displacement.h) through the tessellation stage: hand-worked planes
// (heights, the displaced surface's normal against the analytic one, the tangent vectors), the
// level of detail, and the watertightness of a closed mesh with UV seams seen from inside,
// displaced and adaptively subdivided, from thousands of random cameras.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/projection.h"
#include "tessera/techniques/displacement.h"

namespace tessera::techniques {
namespace {

/// A one-channel float texture from a function of the texel centre (u, v).
template <class F>
Texture2D heightTexture(int w, int h, F f, bool mipmaps = true) {
  std::vector<float> texels(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      texels[size_t(y) * size_t(w) + size_t(x)] =
          f((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h));
  return Texture2D::fromPixels(w, h, 1, 4, texels.data(), false, mipmaps);
}

Sampler clampedLinear() {
  Sampler s;
  s.addressModeU = s.addressModeV = AddressMode::clampToEdge;
  return s;
}

/// The unit square z = 0 as two triangles, uv = (x, y), normal +z.
struct Plane {
  std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<glm::vec3> normals = std::vector<glm::vec3>(4, glm::vec3(0, 0, 1));
  std::vector<glm::vec2> uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};
  Surface surface() const {
    Surface s;
    s.vertices.positions = positions;
    s.vertices.normals = normals;
    s.vertices.texcoords[0] = uvs;
    return s;
  }
};

TessellatedSurface tessellatePlane(const Plane& p, const Texture2D* height, float scale, float bias,
                                   bool keepNormals, int uniformDepth, float edgePixels = 0.0f,
                                   glm::mat4 mvp = glm::mat4(1.0f)) {
  const Surface s = p.surface();
  const SurfaceDerivatives d = surfaceDerivatives(p.positions, p.uvs, p.indices);
  Tessellation<ScreenSpaceEdgeFactor, Displace> tess;
  tess.state.tessellator = Tessellator::uniform;
  tess.state.uniformDepth = uniformDepth;
  const std::vector<uint32_t> weld = weldPositions(p.positions);
  tess.state.weld = weld;
  if (height) tess.domain.settings.height = {height, clampedLinear()};
  tess.domain.settings.scale = scale;
  tess.domain.settings.bias = bias;
  tess.domain.settings.keepNormals = keepNormals;
  tess.domain.mvp = mvp;
  tess.domain.viewport = glm::vec2(256.0f);
  tess.domain.edgePixels = edgePixels;
  PipelineState st;
  return tessellateSurface(s, p.indices, &d, tess, st, glm::ivec2(256));
}

TEST(Displacement, SurfaceDerivativesOfAPlaneAreItsTangentVectors) {
  Plane p;
  for (glm::vec2& uv : p.uvs) uv = glm::vec2(2.0f * uv.x, 4.0f * uv.y);  // u = 2x, v = 4y
  const SurfaceDerivatives d = surfaceDerivatives(p.positions, p.uvs, p.indices);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(d.dpdu[i], glm::vec3(0.5f, 0, 0));
    EXPECT_EQ(d.dpdv[i], glm::vec3(0, 0.25f, 0));
  }
  // No area in uv: zero vectors, never NaN.
  std::vector<glm::vec2> flat(4, glm::vec2(0.5f));
  const SurfaceDerivatives z = surfaceDerivatives(p.positions, flat, p.indices);
  EXPECT_EQ(z.dpdu[0], glm::vec3(0.0f));
}

TEST(Displacement, AConstantHeightMovesEveryVertexAlongTheNormal) {
  const Plane p;
  const Texture2D h = heightTexture(8, 8, [](float, float) { return 0.75f; });
  const TessellatedSurface t = tessellatePlane(p, &h, 0.2f, 0.05f, false, 3);
  ASSERT_EQ(t.indices.size(), 3u * 2u * 64u);
  ASSERT_EQ(t.primitiveIds.size(), 128u);
  for (size_t i = 0; i < t.positions.size(); ++i) {
    ASSERT_FLOAT_EQ(t.positions[i].z, 0.75f * 0.2f + 0.05f);
    ASSERT_EQ(t.normals[i], glm::vec3(0, 0, 1));  // flat height: the normal is unchanged
  }
  // Every generated vertex lies in the square; the patch ids are the two input triangles.
  for (uint32_t id : t.primitiveIds) EXPECT_LT(id, 2u);
}

// z = s * u on the plane: the surface's normal is normalize(-s, 0, 1) everywhere.
TEST(Displacement, NormalsFollowTheHeightsSlope) {
  const Plane p;
  const Texture2D ramp = heightTexture(
      256, 256, [](float u, float) { return u; }, false);
  const float s = 0.5f;
  const TessellatedSurface t = tessellatePlane(p, &ramp, s, 0.0f, false, 4);
  const glm::vec3 want = glm::normalize(glm::vec3(-s, 0.0f, 1.0f));
  size_t checked = 0;
  for (size_t i = 0; i < t.positions.size(); ++i) {
    const glm::vec2 uv = t.texcoords[0][i];
    if (uv.x < 0.05f || uv.x > 0.95f) continue;  // the clamp flattens the ramp at its ends
    ASSERT_NEAR(t.positions[i].z, s * uv.x, 1e-5f);
    ASSERT_NEAR(glm::dot(t.normals[i], want), 1.0f, 1e-5f) << i;
    ++checked;
  }
  EXPECT_GT(checked, 200u);
  // keepNormals: the interpolated normal stays.
  const TessellatedSurface k = tessellatePlane(p, &ramp, s, 0.0f, true, 2);
  for (const glm::vec3& n : k.normals) ASSERT_EQ(n, glm::vec3(0, 0, 1));
}

// A checkerboard of single texels averages to 0.5 in its mip chain: vertices sampled at level 0
// (no target size: lambda 0) read 0s and 1s; with a generated edge of many texels the level of
// detail reads the filtered chain, all near 0.5.
TEST(Displacement, TheLevelOfDetailFollowsTheGeneratedEdgeSize) {
  const Plane p;
  const Texture2D checker = heightTexture(
      64, 64, [](float u, float v) { return float((int(u * 64.0f) + int(v * 64.0f)) % 2); });
  // The square seen head-on filling 256 x 256 pixels: 4 pixels a texel.
  const glm::mat4 mvp = glm::mat4(2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, 0, -1, -1, 0.5f, 1);
  auto spread = [&](float edgePixels) {
    const TessellatedSurface t = tessellatePlane(p, &checker, 1.0f, 0.0f, true, 3, edgePixels, mvp);
    float lo = 1, hi = 0;
    for (const glm::vec3& q : t.positions) lo = std::min(lo, q.z), hi = std::max(hi, q.z);
    return hi - lo;
  };
  EXPECT_GT(spread(0.0f), 0.9f);    // lambda 0: texels (bilinear between them at texel corners)
  EXPECT_LT(spread(64.0f), 0.05f);  // 64 pixels = 16 texels: level 4, the average
}

// --- Watertightness from inside ------------------------------------------------------------------

/// A UV sphere as glTF exporters write one: a seam column duplicated at u = 0 and u = 1, and
/// every pole vertex duplicated per segment (each with its own u).
struct UvSphere {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;
  UvSphere(int segments, int rings) {
    const double pi = 3.14159265358979323846;
    for (int r = 0; r <= rings; ++r)
      for (int s = 0; s <= segments; ++s) {
        const double theta = pi * double(r) / double(rings);
        const double phi = 2.0 * pi * double(s) / double(segments);
        // sin/cos here build test geometry only (not pixel code); the poles are set exactly.
        glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                    float(std::sin(theta) * std::sin(phi)));
        if (r == 0) n = glm::vec3(0, 1, 0);
        if (r == rings) n = glm::vec3(0, -1, 0);
        if (s == segments) n = positions[size_t(r * (segments + 1))];  // the seam: same bits
        positions.push_back(n);
        normals.push_back(n);
        uvs.push_back(glm::vec2(float(s) / float(segments), float(r) / float(rings)));
      }
    auto at = [&](int r, int s) { return uint32_t(r * (segments + 1) + s); };
    for (int r = 0; r < rings; ++r)
      for (int s = 0; s < segments; ++s) {
        if (r != 0) indices.insert(indices.end(), {at(r, s), at(r, s + 1), at(r + 1, s)});
        if (r != rings - 1)
          indices.insert(indices.end(), {at(r, s + 1), at(r + 1, s + 1), at(r + 1, s)});
      }
  }
};

template <class T>
struct NoVaryings {
  T unused;
};
struct PositionVS {
  const Surface* s;
  NoVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = s->mvp * glm::vec4(s->vertices.positions[i], 1.0f);
    return {0.0f};
  }
};
struct WhiteFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(1.0f));
  }
};

/// Pixels the displaced, tessellated sphere leaves uncovered from `eye` looking along `dir`.
size_t holesFrom(const UvSphere& sphere, const SurfaceDerivatives& d, const Texture2D& height,
                 glm::vec3 eye, glm::vec3 dir, bool weld, int size, uint64_t* triangles) {
  Surface s;
  s.vertices.positions = sphere.positions;
  s.vertices.normals = sphere.normals;
  s.vertices.texcoords[0] = sphere.uvs;
  const glm::vec3 up = std::fabs(dir.y) > 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  s.mvp =
      perspective(1.6f, 1.0f, 0.01f, 10.0f, Convention::vulkan) * glm::lookAt(eye, eye + dir, up);
  Tessellation<ScreenSpaceEdgeFactor, Displace> tess;
  tess.edgeFactor.targetPixels = 3.0f;
  tess.state.maxDepth = 6;
  const std::vector<uint32_t> welded = weldPositions(sphere.positions);
  if (weld) tess.state.weld = welded;
  Sampler clamp = clampedLinear();
  tess.domain.settings.height = {&height, clamp};
  tess.domain.settings.scale = 0.25f;
  tess.domain.settings.bias = -0.1f;
  tess.domain.mvp = s.mvp;
  tess.domain.viewport = glm::vec2(float(size));
  tess.domain.edgePixels = 3.0f;
  PipelineState st;
  const TessellatedSurface t = tessellateSurface(s, sphere.indices, &d, tess, st, glm::ivec2(size));
  *triangles += t.indices.size() / 3;
  ColorTarget color(size, size, Format::rgba8Unorm);
  DepthTarget depth(size, size);
  color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  DrawCall call;
  call.state.depth = {true, true, CompareOp::less};
  call.vertexCount = uint32_t(t.positions.size());
  call.indexType = IndexType::u32;
  call.indices = t.indices.data();
  call.indexCount = uint32_t(t.indices.size());
  Framebuffer fb{&color, &depth};
  draw(call, fb, PositionVS{&t.surface}, WhiteFS{});
  size_t holes = 0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) holes += color.row(y)[size_t(x) * 4] != 255;
  return holes;
}

TEST(Displacement, AClosedMeshWithSeamsSeenFromInsideHasNoHoles) {
  const UvSphere sphere(24, 12);
  const SurfaceDerivatives d = surfaceDerivatives(sphere.positions, sphere.uvs, sphere.indices);
  // Not periodic in u (a ramp plus bumps): the two sides of the seam read different heights,
  // and the poles' duplicates read different ones too. Only the weld keeps them together.
  const Texture2D height = heightTexture(128, 64, [](float u, float v) {
    const float bumps = float((int(u * 16.0f) + int(v * 8.0f)) % 2);
    return 0.6f * u + 0.4f * bumps;
  });
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> uni(-1.0f, 1.0f);
  auto randomUnit = [&] {
    for (;;) {
      const glm::vec3 v(uni(rng), uni(rng), uni(rng));
      const float l = glm::length(v);
      if (l > 0.1f && l <= 1.0f) return v / l;
    }
  };
  constexpr int kCameras = 2000, kSize = 32;
  size_t holes = 0, worst = 0;
  uint64_t triangles = 0;
  for (int c = 0; c < kCameras; ++c) {
    const glm::vec3 eye = randomUnit() * (0.45f * std::fabs(uni(rng)));
    // Every third camera looks at a pole or along the seam's meridian, where the duplicates are.
    glm::vec3 dir = randomUnit();
    if (c % 3 == 1)
      dir = glm::normalize(glm::vec3(0.1f * uni(rng), c % 2 ? 1.0f : -1.0f, 0.1f * uni(rng)));
    if (c % 3 == 2) dir = glm::normalize(glm::vec3(1.0f, 0.3f * uni(rng), 0.1f * uni(rng)));
    const size_t h = holesFrom(sphere, d, height, eye, dir, true, kSize, &triangles);
    holes += h;
    worst = std::max(worst, h);
  }
  EXPECT_EQ(holes, 0u) << "worst camera: " << worst << " uncovered pixels";
  EXPECT_GT(triangles, uint64_t(kCameras) * sphere.indices.size() / 3);  // it did subdivide
  // Without the weld, the seam and the poles crack (seen off-centre: from the centre a radial
  // gap is edge-on): the test can fail.
  size_t unwelded = 0;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 dir =
        c % 2 ? glm::vec3(1, 0.05f * float(c), 0) : glm::vec3(0.05f * float(c), 1, 0);
    unwelded += holesFrom(sphere, d, height, glm::vec3(0.0f, 0.0f, 0.4f), glm::normalize(dir),
                          false, 64, &triangles);
  }
  EXPECT_GT(unwelded, 0u);
}

}  // namespace
}  // namespace tessera::techniques
