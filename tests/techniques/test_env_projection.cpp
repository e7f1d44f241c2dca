// Sphere and paraboloid maps rendered straight through the pipeline with a non-linear projection in
// the vertex stage (env_projection.h), against two independent references:
//   - analytic: the scene is a closed box around the map's centre whose colour is a function of
//     the direction only, c(d) = 0.5 + 0.5 normalize(d), so the exact map holds c(mapDirection(uv))
//     in every texel;
//   - converted: the same box rendered into a cube by the pipeline's ordinary perspective faces
//     (render_to_texture.h), then env::convert into the mapping.
// Large triangles are drawn wrongly (straight edges, linear varyings); subdividing them must
// bring the image towards both references, the error falling with each subdivision.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/render_to_texture.h"
#include "tessera/shading/color.h"
#include "tessera/techniques/env_convert.h"
#include "tessera/techniques/env_projection.h"

using namespace tessera;
using namespace tessera::techniques::env;

namespace {

template <class T>
struct WorldVaryings {
  glm::vec<3, T> world;  // relative to the map's centre
};

struct ProjectedVS {
  const glm::vec3* positions;
  MapProjection m;
  WorldVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = projectToMap(m, positions[i]);
    return {positions[i] - m.centre};
  }
};
struct CubeFaceVS {
  const glm::vec3* positions;
  glm::mat4 viewProj;
  WorldVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = viewProj * glm::vec4(positions[i], 1.0f);
    return {positions[i]};
  }
};

template <class T>
glm::vec<4, T> directionColour(const glm::vec<3, T>& world) {
  const glm::vec<3, T> n = glm::normalize(world);
  const T half(0.5f);
  return glm::vec<4, T>(half + half * n.x, half + half * n.y, half + half * n.z, T(1.0f));
}

struct ProjectedFS {
  MapProjection m;
  static constexpr bool discards = true;
  template <class T>
  void operator()(const WorldVaryings<T>& in, Fragment<T>& frag) const {
    frag.discard(!visibleIn(m, in.world));
    frag.color = directionColour(in.world);
  }
};
struct DirectionFS {
  template <class T>
  void operator()(const WorldVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = directionColour(in.world);
  }
};

/// A box around the origin, not centred on it, each side an n x n grid of quads. `skipRim` drops
/// the quads with a corner within acos(0.6) of -Z (the sphere map's rim).
std::vector<glm::vec3> box(int n, bool skipRim) {
  const glm::vec3 lo(-1.0f, -1.5f, -0.7f), hi(2.0f, 1.0f, 3.0f);
  std::vector<glm::vec3> v;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      auto at = [&](int i, int j) {
        glm::vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[a] = lo[a] + (hi[a] - lo[a]) * float(i) / float(n);
        p[b] = lo[b] + (hi[b] - lo[b]) * float(j) / float(n);
        return p;
      };
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const glm::vec3 q[4] = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
          if (skipRim) {
            bool anyNear = false;
            for (const glm::vec3& p : q) anyNear |= glm::normalize(p).z < -0.6f;
            if (anyNear) continue;
          }
          for (int k : {0, 1, 2, 0, 2, 3}) v.push_back(q[k]);
        }
    }
  return v;
}

ColorTarget renderProjected(const MapProjection& m, int32_t size, int n) {
  const std::vector<glm::vec3> tris = box(n, m.mapping == Mapping::sphere);
  ColorTarget color(size, size, Format::rgba32Float);
  DepthTarget depth(size, size);
  color.clear(glm::vec4(0.0f));
  depth.clear(1.0f);
  DrawCall call;
  call.state.depth = {true, true, CompareOp::less};
  call.vertexCount = uint32_t(tris.size());
  draw(call, Framebuffer{&color, &depth}, ProjectedVS{tris.data(), m}, ProjectedFS{m});
  return color;
}

/// The box drawn into a cube by perspective faces, then converted.
EnvMap convertedReference(Mapping to, int32_t size) {
  const std::vector<glm::vec3> tris = box(1, false);
  TextureCube cube = TextureCube::create(Format::rgba32Float, 256);
  DepthTarget depth(256, 256);
  DrawCall call;
  call.state.depth = {true, true, CompareOp::less};
  call.vertexCount = uint32_t(tris.size());
  for (int f = 0; f < 6; ++f) {
    ColorTarget face = renderTarget(cube, CubeFace(f));
    face.clear(glm::vec4(0.0f));
    depth.clear(1.0f);
    const glm::mat4 viewProj = cubeFaceProjection(0.05f, 20.0f, Convention::vulkan) *
                               cubeFaceView(CubeFace(f), glm::vec3(0.0f));
    draw(call, Framebuffer{&face, &depth}, CubeFaceVS{tris.data(), viewProj}, DirectionFS{});
  }
  cube.generateMipmaps();
  return convert(EnvMap{Mapping::cube, std::move(cube), {}}, to, size);
}

struct Error {
  double analytic = 0.0, converted = 0.0;  // mean of the largest channel difference
};

/// The image's error, over pixels inside the disc (for the sphere map, within 0.8 of its radius:
/// more than 74 degrees from -Z, away from the quads left out around it).
Error errorOf(const MapProjection& m, const ColorTarget& img, const EnvMap& conv) {
  const int32_t n = img.width();
  double ea = 0.0, ec = 0.0;
  size_t count = 0;
  for (int32_t y = 0; y < n; ++y)
    for (int32_t x = 0; x < n; ++x) {
      const double a = 2.0 * (x + 0.5) / n - 1.0, b = 1.0 - 2.0 * (y + 0.5) / n;
      if (a * a + b * b > (m.mapping == Mapping::sphere ? 0.64 : 1.0)) continue;
      // The pixel's (u, v) in the whole map.
      glm::dvec2 uv((x + 0.5) / n, (y + 0.5) / n);
      if (m.mapping == Mapping::paraboloid) uv.x = (m.back ? 0.5 : 0.0) + 0.5 * uv.x;
      const glm::dvec3 d = mapDirection(m.mapping, uv);
      const glm::vec4 exact = directionColour(glm::vec3(d));
      const int32_t cx = m.mapping == Mapping::paraboloid ? (m.back ? n : 0) + x : x;
      const glm::vec4 c = conv.image.texel(0, cx, y);
      const glm::vec4 got = img.read(x, y);
      float da = 0.0f, dc = 0.0f;
      for (int k = 0; k < 3; ++k)
        da = std::max(da, std::abs(got[k] - exact[k])), dc = std::max(dc, std::abs(got[k] - c[k]));
      ea += da, ec += dc, ++count;
    }
  return {ea / double(count), ec / double(count)};
}

void maybeWrite(const ColorTarget& img, const std::string& name) {
  // TESSERA_ENV_FIGURES=DIR writes the images docs/environment-maps.md shows.
  if (const char* dir = std::getenv("TESSERA_ENV_FIGURES")) {
    ColorTarget png(img.width(), img.height(), Format::rgba8Unorm);
    for (int32_t y = 0; y < img.height(); ++y)
      for (int32_t x = 0; x < img.width(); ++x) {
        const glm::vec4 c = img.read(x, y);
        uint8_t* p = png.row(y) + size_t(x) * 4;
        for (int k = 0; k < 3; ++k) p[k] = linearToSrgb8(c[k]);
        p[3] = 255;
      }
    writeImage(png, std::string(dir) + "/" + name + ".png");
  }
}

}  // namespace

TEST(EnvProjection, SubdividingLargeTrianglesApproachesBothReferences) {
  const int32_t size = 128;
  for (const MapProjection m : {MapProjection{Mapping::paraboloid, false, {}, 20.0f},
                                MapProjection{Mapping::paraboloid, true, {}, 20.0f},
                                MapProjection{Mapping::sphere, false, {}, 20.0f}}) {
    const EnvMap conv = convertedReference(m.mapping, size);
    const char* name =
        m.mapping == Mapping::sphere ? "sphere" : (m.back ? "paraboloid-back" : "paraboloid-front");
    std::vector<Error> errors;
    for (int n : {1, 4, 16, 64}) {
      const ColorTarget img = renderProjected(m, size, n);
      const Error e = errorOf(m, img, conv);
      std::printf(
          "%s, each side %dx%d quads: mean error %.5f against the exact map, %.5f against the one "
          "converted from a cube\n",
          name, n, n, e.analytic, e.converted);
      if (n == 1 || n == 16)
        maybeWrite(img, std::string("env-projection-") + name + "-" + std::to_string(n));
      errors.push_back(e);
    }
    for (size_t k = 1; k < errors.size(); ++k) {
      EXPECT_LT(errors[k].analytic, errors[k - 1].analytic) << name;
      EXPECT_LT(errors[k].converted, errors[k - 1].converted) << name;
    }
    // One quad per side is visibly wrong; 64 x 64 is within a step of 8-bit colour on average.
    EXPECT_GT(errors.front().analytic, 0.01) << name;
    EXPECT_LT(errors.back().analytic, 1.0 / 255.0) << name;
    EXPECT_LT(errors.back().converted, 1.0 / 255.0) << name;
  }
}
