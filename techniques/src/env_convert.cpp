#include "tessera/techniques/env_convert.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/raster/threading.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/lanes.h"
#include "tessera/shading/sampler.h"

namespace tessera::techniques::env {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int32_t kMaxSize = 16384;

/// The width and height of a 2D mapping's image of `size` (env_convert.h's meaning of size).
glm::ivec2 imageSize(Mapping m, int32_t size) {
  return m == Mapping::sphere ? glm::ivec2(size, size) : glm::ivec2(2 * size, size);
}

/// The solid angle per texel of the source at direction d (unit): what one texel of level 0
/// covers there. Lat-long takes the texel's height, pi / H: its rows shrink towards the poles in u
/// only, and a level picked by their area would blur v there too.
double sourceTexelSolidAngle(const EnvMap& src, glm::dvec3 d) {
  if (src.mapping == Mapping::cube) {
    const double n = double(src.cube.size());
    const double rc = std::max({d.x < 0 ? -d.x : d.x, d.y < 0 ? -d.y : d.y, d.z < 0 ? -d.z : d.z});
    return 4.0 / (n * n) * rc * rc * rc;  // (2 / n)^2 / (1 + a^2 + b^2)^(3/2), a, b = sc, tc / rc
  }
  const double w = double(src.image.width()), h = double(src.image.height());
  switch (src.mapping) {
    case Mapping::latLong:
      return (kPi / h) * (kPi / h);
    case Mapping::sphere:
      return 16.0 / (w * h);
    default: {
      const glm::dvec2 uv = mapUvD(Mapping::paraboloid, d);
      const double a = uv.x < 0.5 ? 4.0 * uv.x - 1.0 : 4.0 * uv.x - 3.0, b = 1.0 - 2.0 * uv.y;
      const double r2 = a * a + b * b;
      return 32.0 / ((1.0 + r2) * (1.0 + r2)) / (w * h);
    }
  }
}

/// The solid angle of output texel (x, y) of a 2D mapping of w x h texels (the Jacobian at its
/// centre; beyond the paraboloid's circle, the same formula's continuation).
double outputTexelSolidAngle(Mapping m, glm::dvec2 uv, int32_t w, int32_t h) {
  const double area = 1.0 / (double(w) * double(h));
  switch (m) {
    case Mapping::latLong:
      return 2.0 * kPi * kPi * exact::sin(kPi * uv.y) * area;
    case Mapping::sphere:
      return 16.0 * area;
    default: {
      const double a = uv.x < 0.5 ? 4.0 * uv.x - 1.0 : 4.0 * uv.x - 3.0, b = 1.0 - 2.0 * uv.y;
      const double r2 = a * a + b * b;
      return 32.0 / ((1.0 + r2) * (1.0 + r2)) * area;
    }
  }
}

/// The mean of trilinear lookups of the source at the unit directions d[0..count) at level lod.
glm::vec4 meanOfLookups(const EnvMap& src, const CubeSampler& cs, const Sampler& s2,
                        const glm::dvec3* d, int count, float lod) {
  glm::dvec4 sum(0.0);
  if (src.mapping == Mapping::cube) {
    for (int k = 0; k < count; ++k)
      sum += glm::dvec4(tessera::detail::sampleCubeLane(src.cube, cs, glm::vec3(d[k]), lod));
  } else {
    for (int k0 = 0; k0 < count; k0 += 4) {
      alignas(16) float u[4], v[4], l[4];
      for (int k = 0; k < 4; ++k) {
        const glm::dvec2 uv = mapUvD(src.mapping, d[k0 + k < count ? k0 + k : k0]);
        u[k] = float(uv.x), v[k] = float(uv.y), l[k] = lod;
      }
      const glm::vec<4, simd::qfloat> c = tessera::detail::sample2D(
          src.image, s2, simd::qfloat::load(u), simd::qfloat::load(v), simd::qfloat::load(l));
      alignas(16) float ch[4][4];
      for (int k = 0; k < 4; ++k) c[k].store(ch[k]);
      for (int k = 0; k < 4 && k0 + k < count; ++k)
        sum += glm::dvec4(ch[0][k], ch[1][k], ch[2][k], ch[3][k]);
    }
  }
  return glm::vec4(sum / double(count));
}

/// Catmull-Rom's weights for the four taps around a sample at fraction t.
std::array<double, 4> catmullRom(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return {0.5 * (-t3 + 2.0 * t2 - t), 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
          0.5 * (-3.0 * t3 + 4.0 * t2 + t), 0.5 * (t3 - t2)};
}

/// The level-0 texel of a cube that holds direction d.
glm::vec4 cubeTexelAt(const TextureCube& c, glm::dvec3 d) {
  const CubeCoords cc = cubeFaceCoords(glm::vec3(d));
  const int32_t n = c.size();
  const int32_t i = std::clamp(int32_t(__builtin_floor(double(cc.s) * n)), 0, n - 1);
  const int32_t j = std::clamp(int32_t(__builtin_floor(double(cc.t) * n)), 0, n - 1);
  return c.texel(cc.face, 0, i, j);
}

/// Bicubic (Catmull-Rom) reconstruction of level 0 at direction d: sharper than bilinear where
/// source and output texels are of one size, so a round trip keeps its detail. Cube taps beyond
/// a face's edge continue its plane and read the texel of the face they land on. Clamped at 0
/// (the lobes' ringing must not make radiance negative).
glm::vec4 bicubic(const EnvMap& src, glm::dvec3 d) {
  glm::dvec4 sum(0.0);
  if (src.mapping == Mapping::cube) {
    const CubeCoords cc = cubeFaceCoords(glm::vec3(d));
    const int32_t n = src.cube.size();
    const double px = double(cc.s) * n - 0.5, py = double(cc.t) * n - 0.5;
    const double x0 = __builtin_floor(px), y0 = __builtin_floor(py);
    const std::array<double, 4> wx = catmullRom(px - x0), wy = catmullRom(py - y0);
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) {
        const double s = (x0 + double(a - 1) + 0.5) / n, t = (y0 + double(b - 1) + 0.5) / n;
        sum += wx[size_t(a)] * wy[size_t(b)] *
               glm::dvec4(cubeTexelAt(src.cube, cubeFaceDirection(cc.face, s, t)));
      }
  } else {
    const Texture2D& img = src.image;
    const int32_t w = img.width(), h = img.height();
    const glm::dvec2 uv = mapUvD(src.mapping, d);
    const double px = uv.x * w - 0.5, py = uv.y * h - 0.5;
    const double x0 = __builtin_floor(px), y0 = __builtin_floor(py);
    const std::array<double, 4> wx = catmullRom(px - x0), wy = catmullRom(py - y0);
    const bool wrap = src.mapping == Mapping::latLong;
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) {
        int64_t x = int64_t(x0) + a - 1, y = int64_t(y0) + b - 1;
        x = wrap ? ((x % w) + w) % w : std::clamp<int64_t>(x, 0, w - 1);
        y = std::clamp<int64_t>(y, 0, h - 1);
        sum += wx[size_t(a)] * wy[size_t(b)] * glm::dvec4(img.texel(0, int32_t(x), int32_t(y)));
      }
  }
  return glm::max(glm::vec4(sum), glm::vec4(0.0f));
}

/// One output texel of solid angle `omega`; dir(dx, dy) is the unit direction at offset (dx, dy)
/// texels from its corner. The box filter over the texel, sampled by K x K bicubic lookups of level
/// 0 on an even grid, each covering at most two source texels (K = ceil(sqrt(ratio / 2)), ratio
/// the source texels the output texel covers): one lookup at the centre when magnifying, where
/// any spread of lookups would blur. Beyond K = 8, 8 x 8 trilinear lookups at the mip level where
/// they suffice.
template <class Dir>
glm::vec4 filteredTexel(const EnvMap& src, const CubeSampler& cs, const Sampler& s2, double omega,
                        const Dir& dir) {
  const glm::dvec3 centre = dir(0.5, 0.5);
  const double ratio = omega / sourceTexelSolidAngle(src, centre);
  if (!(ratio > 2.0)) return bicubic(src, centre);
  constexpr int kMaxK = 8;
  const double root = __builtin_sqrt(0.5 * ratio);
  const int k = root >= double(kMaxK) ? kMaxK : int(__builtin_ceil(root));
  std::array<glm::dvec3, kMaxK * kMaxK> d;
  for (int b = 0; b < k; ++b)
    for (int a = 0; a < k; ++a)
      d[size_t(b * k + a)] = dir((double(a) + 0.5) / double(k), (double(b) + 0.5) / double(k));
  if (root < double(kMaxK)) {
    glm::dvec4 sum(0.0);
    for (int n = 0; n < k * k; ++n) sum += glm::dvec4(bicubic(src, d[size_t(n)]));
    return glm::vec4(sum / double(k * k));
  }
  double lod = 0.5 * exact::log2(ratio / double(k * k));
  const double last = double(src.levels() - 1);
  lod = lod < 0.0 ? 0.0 : (lod < last ? lod : last);
  return meanOfLookups(src, cs, s2, d.data(), k * k, float(lod));
}

CubeSampler trilinearCube() {
  CubeSampler cs;
  cs.sampler.magFilter = Filter::linear;
  cs.sampler.minFilter = Filter::linear;
  cs.sampler.mipmapMode = MipmapMode::linear;
  cs.seamless = true;
  return cs;
}

void checkSize(int32_t size, const char* what) {
  if (size < 1 || size > kMaxSize)
    throw std::invalid_argument(std::string(what) + ": size " + std::to_string(size) +
                                " is outside 1.." + std::to_string(kMaxSize));
}

}  // namespace

int32_t defaultSize(const EnvMap& from, Mapping to) {
  // Keep the angle a texel spans at each mapping's least distorted point: 2 / size radians at a
  // cube face's centre, pi / size on a lat-long's equator, 4 / size at a sphere map's centre and
  // at a paraboloid square's centre (each of those maps magnifies by 2 there).
  auto radiansPerTexel = [](Mapping m, int32_t size) {
    return (m == Mapping::cube ? 2.0 : (m == Mapping::latLong ? kPi : 4.0)) / double(size);
  };
  auto sizeFor = [](Mapping m, double radians) {
    return (m == Mapping::cube ? 2.0 : (m == Mapping::latLong ? kPi : 4.0)) / radians;
  };
  const int32_t size = from.mapping == Mapping::cube ? from.cube.size() : from.image.height();
  const double s = __builtin_ceil(sizeFor(to, radiansPerTexel(from.mapping, size)) - 1e-9);
  return int32_t(s < 1.0 ? 1.0 : (s > double(kMaxSize) ? double(kMaxSize) : s));
}

EnvMap convert(const EnvMap& from, Mapping to, int32_t size) {
  if (from.empty()) throw std::invalid_argument("convert: the source environment is empty");
  checkSize(size, "convert");
  const int32_t fromSize = from.mapping == Mapping::cube ? from.cube.size() : from.image.height();
  if (from.mapping == to && fromSize == size) {
    // Same mapping and size: the texels as they are (in RGBA32F), no resampling.
    EnvMap out = from;
    if (to == Mapping::cube && from.cube.format() != Format::rgba32Float) {
      out.cube = TextureCube::create(Format::rgba32Float, size, true);
      for (int f = 0; f < 6; ++f) {
        auto* px = static_cast<glm::vec4*>(out.cube.levelData(CubeFace(f), 0));
        for (int32_t j = 0; j < size; ++j)
          for (int32_t i = 0; i < size; ++i)
            px[size_t(j) * size_t(size) + size_t(i)] = from.cube.texel(f, 0, i, j);
      }
      out.cube.generateMipmaps();
    } else if (to != Mapping::cube && from.image.format() != Format::rgba32Float) {
      out.image = Texture2D::create(Format::rgba32Float, from.image.width(), size, true);
      auto* px = static_cast<glm::vec4*>(out.image.levelData(0));
      for (int32_t y = 0; y < size; ++y)
        for (int32_t x = 0; x < from.image.width(); ++x)
          px[size_t(y) * size_t(from.image.width()) + size_t(x)] = from.image.texel(0, x, y);
      out.image.generateMipmaps();
    }
    return out;
  }
  const CubeSampler cs = trilinearCube();
  const Sampler s2 = from.mapping == Mapping::cube ? Sampler{} : envSampler2D(from.mapping);
  EnvMap out;
  out.mapping = to;
  if (to == Mapping::cube) {
    out.cube = TextureCube::create(Format::rgba32Float, size, true);
    std::array<glm::vec4*, 6> faces{};
    for (int f = 0; f < 6; ++f)
      faces[size_t(f)] = static_cast<glm::vec4*>(out.cube.levelData(CubeFace(f), 0));
    parallelFor(size_t(6) * size_t(size), [&](size_t row) {
      const int f = int(row / size_t(size));
      const int32_t j = int32_t(row % size_t(size));
      for (int32_t i = 0; i < size; ++i) {
        const double omega = cubeTexelSolidAngle(i, j, size);
        auto dir = [&](double di, double dj) {
          return glm::normalize(cubeFaceDirection(f, (double(i) + di) / double(size),
                                                  (double(j) + dj) / double(size)));
        };
        faces[size_t(f)][size_t(j) * size_t(size) + size_t(i)] =
            filteredTexel(from, cs, s2, omega, dir);
      }
    });
    out.cube.generateMipmaps();
    return out;
  }
  const glm::ivec2 wh = imageSize(to, size);
  out.image = Texture2D::create(Format::rgba32Float, wh.x, wh.y, true);
  glm::vec4* px = static_cast<glm::vec4*>(out.image.levelData(0));
  parallelFor(size_t(wh.y), [&](size_t row) {
    const int32_t y = int32_t(row);
    for (int32_t x = 0; x < wh.x; ++x) {
      const glm::dvec2 centre((double(x) + 0.5) / double(wh.x), (double(y) + 0.5) / double(wh.y));
      const double omega = outputTexelSolidAngle(to, centre, wh.x, wh.y);
      auto dir = [&](double dx, double dy) {
        glm::dvec2 uv((double(x) + dx) / double(wh.x), (double(y) + dy) / double(wh.y));
        // A paraboloid's sub-samples stay in their own square.
        if (to == Mapping::paraboloid)
          uv.x = x < wh.x / 2 ? std::min(uv.x, 0.4999999) : std::max(uv.x, 0.5);
        return mapDirection(to, uv);
      };
      px[size_t(y) * size_t(wh.x) + size_t(x)] = filteredTexel(from, cs, s2, omega, dir);
    }
  });
  out.image.generateMipmaps();
  return out;
}

// --- Layouts
// ---------------------------------------------------------------------------------------

namespace {

struct Cell {
  int col, row;
  bool rotated;  // by 180 degrees
};
/// Where each face sits in a layout, in face units.
std::array<Cell, 6> cells(CubeLayout l) {
  switch (l) {
    case CubeLayout::hcross:
      return {{{2, 1, false},
               {0, 1, false},
               {1, 0, false},
               {1, 2, false},
               {1, 1, false},
               {3, 1, false}}};
    case CubeLayout::vcross:
      return {{{2, 1, false},
               {0, 1, false},
               {1, 0, false},
               {1, 2, false},
               {1, 1, false},
               {1, 3, true}}};
    case CubeLayout::hstrip:
      return {{{0, 0, false},
               {1, 0, false},
               {2, 0, false},
               {3, 0, false},
               {4, 0, false},
               {5, 0, false}}};
    default:  // vstrip (faces has no image)
      return {{{0, 0, false},
               {0, 1, false},
               {0, 2, false},
               {0, 3, false},
               {0, 4, false},
               {0, 5, false}}};
  }
}
glm::ivec2 cellsAcross(CubeLayout l) {
  switch (l) {
    case CubeLayout::hcross:
      return {4, 3};
    case CubeLayout::vcross:
      return {3, 4};
    case CubeLayout::hstrip:
      return {6, 1};
    default:
      return {1, 6};
  }
}

}  // namespace

const char* layoutName(CubeLayout l) {
  switch (l) {
    case CubeLayout::faces:
      return "faces";
    case CubeLayout::hcross:
      return "hcross";
    case CubeLayout::vcross:
      return "vcross";
    case CubeLayout::hstrip:
      return "hstrip";
    case CubeLayout::vstrip:
      return "vstrip";
  }
  return "?";
}

std::optional<CubeLayout> parseLayout(std::string_view name) {
  for (CubeLayout l : {CubeLayout::faces, CubeLayout::hcross, CubeLayout::vcross,
                       CubeLayout::hstrip, CubeLayout::vstrip})
    if (name == layoutName(l)) return l;
  return std::nullopt;
}

std::optional<CubeLayout> layoutFromSize(int32_t w, int32_t h) {
  for (CubeLayout l :
       {CubeLayout::hcross, CubeLayout::vcross, CubeLayout::hstrip, CubeLayout::vstrip})
    if (layoutFaceSize(l, w, h) > 0) return l;
  return std::nullopt;
}

int32_t layoutFaceSize(CubeLayout l, int32_t w, int32_t h) {
  if (l == CubeLayout::faces || w < 1 || h < 1) return 0;
  const glm::ivec2 n = cellsAcross(l);
  if (w % n.x != 0 || h % n.y != 0 || w / n.x != h / n.y) return 0;
  return w / n.x;
}

glm::ivec2 layoutTexel(CubeLayout l, int face, int32_t i, int32_t j, int32_t size) {
  const Cell c = cells(l)[size_t(face)];
  if (c.rotated) i = size - 1 - i, j = size - 1 - j;
  return {c.col * size + i, c.row * size + j};
}

TextureCube cubeFromLayout(const Texture2D& image, CubeLayout l) {
  const int32_t size = layoutFaceSize(l, image.width(), image.height());
  if (size == 0)
    throw std::invalid_argument(std::string("a ") + layoutName(l) + " layout cannot be " +
                                std::to_string(image.width()) + "x" +
                                std::to_string(image.height()) + " texels");
  TextureCube cube = TextureCube::create(Format::rgba32Float, size, true);
  for (int f = 0; f < 6; ++f) {
    glm::vec4* px = static_cast<glm::vec4*>(cube.levelData(CubeFace(f), 0));
    for (int32_t j = 0; j < size; ++j)
      for (int32_t i = 0; i < size; ++i) {
        const glm::ivec2 p = layoutTexel(l, f, i, j, size);
        px[size_t(j) * size_t(size) + size_t(i)] = image.texel(0, p.x, p.y);
      }
  }
  cube.generateMipmaps();
  return cube;
}

Texture2D layoutImage(const TextureCube& cube, CubeLayout l, int level) {
  if (l == CubeLayout::faces) throw std::invalid_argument("layoutImage: faces is not one image");
  const int32_t size = cube.size(level);
  const glm::ivec2 n = cellsAcross(l);
  Texture2D image = Texture2D::create(Format::rgba32Float, n.x * size, n.y * size, false);
  glm::vec4* px = static_cast<glm::vec4*>(image.levelData(0));
  for (int f = 0; f < 6; ++f)
    for (int32_t j = 0; j < size; ++j)
      for (int32_t i = 0; i < size; ++i) {
        const glm::ivec2 p = layoutTexel(l, f, i, j, size);
        px[size_t(p.y) * size_t(n.x * size) + size_t(p.x)] = cube.texel(f, level, i, j);
      }
  return image;
}

}  // namespace tessera::techniques::env
