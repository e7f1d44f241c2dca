#include "tessera/scenes/environment.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "tessera/scenes/camera.h"
#include "tessera/shading/exactmath.h"
#include "tessera/techniques/env_convert.h"

namespace tessera::scene {

namespace {

constexpr double kPi = 3.14159265358979323846;

double floorD(double x) { return __builtin_floor(x); }

/// Bilinear lookup of level 0 of a lat-long texture at (u, v): u wraps around, v clamps to the
/// first and last rows (the poles).
glm::dvec4 sampleLatLong(const Texture2D& t, double u, double v) {
  const int32_t w = t.width(), h = t.height();
  const double px = u * double(w) - 0.5, py = v * double(h) - 0.5;
  const double fx0 = floorD(px), fy0 = floorD(py);
  const double fx = px - fx0, fy = py - fy0;
  auto wrapX = [w](int64_t x) { return int32_t(((x % w) + w) % w); };
  auto clampY = [h](int64_t y) { return int32_t(y < 0 ? 0 : (y >= h ? h - 1 : y)); };
  const int64_t x0 = int64_t(fx0), y0 = int64_t(fy0);
  const int32_t xa = wrapX(x0), xb = wrapX(x0 + 1), ya = clampY(y0), yb = clampY(y0 + 1);
  const glm::dvec4 c00(t.texel(0, xa, ya)), c10(t.texel(0, xb, ya));
  const glm::dvec4 c01(t.texel(0, xa, yb)), c11(t.texel(0, xb, yb));
  return (c00 * (1.0 - fx) + c10 * fx) * (1.0 - fy) + (c01 * (1.0 - fx) + c11 * fx) * fy;
}

std::string sizeText(int32_t w, int32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

const char* const kFaceNames[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

}  // namespace

glm::dvec2 latLongUv(glm::dvec3 d) {
  const double horizontal = __builtin_sqrt(d.x * d.x + d.z * d.z);
  const double u = 0.5 + exact::atan2(d.z, d.x) / (2.0 * kPi);
  const double v = exact::atan2(horizontal, d.y) / kPi;  // acos(y / |d|), accurate at the poles too
  return {u, v};
}

glm::dvec3 latLongDirection(glm::dvec2 uv) {
  const double phi = 2.0 * kPi * (uv.x - 0.5), theta = kPi * uv.y;
  const double s = exact::sin(theta);
  return {s * exact::cos(phi), exact::cos(theta), s * exact::sin(phi)};
}

glm::dvec3 cubeTexelDirection(int face, int32_t i, int32_t j, int32_t size) {
  return techniques::env::cubeTexelDirection(face, i, j, size);
}

const char* environmentLayoutName(EnvironmentLayout l) {
  switch (l) {
    case EnvironmentLayout::latLong:
      return "lat-long";
    case EnvironmentLayout::verticalStrip:
      return "vertical strip";
    case EnvironmentLayout::horizontalCross:
      return "horizontal cross";
    case EnvironmentLayout::faces:
      return "six faces";
    case EnvironmentLayout::verticalCross:
      return "vertical cross";
    case EnvironmentLayout::horizontalStrip:
      return "horizontal strip";
    case EnvironmentLayout::sphere:
      return "sphere map";
    case EnvironmentLayout::paraboloid:
      return "dual paraboloid";
  }
  return "?";
}

std::optional<EnvironmentLayout> layoutFromSize(int32_t w, int32_t h) {
  if (w < 1 || h < 1) return std::nullopt;
  const int64_t W = w, H = h;
  if (H == 6 * W) return EnvironmentLayout::verticalStrip;
  if (3 * W == 4 * H && W % 4 == 0) return EnvironmentLayout::horizontalCross;
  if (W == 2 * H) return EnvironmentLayout::latLong;
  return std::nullopt;
}

TextureCube cubeFromLatLong(const Texture2D& latLong, int32_t faceSize) {
  if (latLong.empty()) throw std::invalid_argument("cubeFromLatLong: empty texture");
  if (faceSize < 1) throw std::invalid_argument("cubeFromLatLong: face size must be positive");
  std::array<std::vector<float>, 6> faces;
  std::array<const void*, 6> pointers{};
  for (int f = 0; f < 6; ++f) {
    std::vector<float>& px = faces[size_t(f)];
    px.resize(size_t(faceSize) * size_t(faceSize) * 4);
    for (int32_t j = 0; j < faceSize; ++j)
      for (int32_t i = 0; i < faceSize; ++i) {
        const glm::dvec2 uv = latLongUv(cubeTexelDirection(f, i, j, faceSize));
        const glm::dvec4 c = sampleLatLong(latLong, uv.x, uv.y);
        float* p = &px[(size_t(j) * size_t(faceSize) + size_t(i)) * 4];
        for (int k = 0; k < 4; ++k) p[k] = float(c[k]);
      }
    pointers[size_t(f)] = px.data();
  }
  return TextureCube::fromPixels(faceSize, 4, 4, pointers, false, true);
}

TextureCube irradianceCube(const TextureCube& radiance, int32_t size, int32_t sourceSize) {
  if (radiance.empty()) throw std::invalid_argument("irradianceCube: empty cube");
  int level = 0;
  while (level + 1 < radiance.levels() && radiance.size(level) > sourceSize) ++level;
  const int32_t m = radiance.size(level);
  // Every source texel: its unit direction, its solid angle (up to a constant factor: on a face
  // at distance 1, a texel at (sc, tc) subtends dA / (1 + sc^2 + tc^2)^(3/2)) and its radiance.
  struct Texel {
    glm::dvec3 dir;
    double weight;
    glm::dvec3 radiance;
  };
  std::vector<Texel> src;
  src.reserve(size_t(6) * size_t(m) * size_t(m));
  for (int f = 0; f < 6; ++f)
    for (int32_t j = 0; j < m; ++j)
      for (int32_t i = 0; i < m; ++i) {
        const glm::dvec3 d = cubeTexelDirection(f, i, j, m);
        const double len2 = glm::dot(d, d), len = __builtin_sqrt(len2);
        src.push_back({d / len, 1.0 / (len2 * len), glm::dvec3(radiance.texel(f, level, i, j))});
      }
  // Each output texel: sum of L w cos over the hemisphere, divided by the sum of w cos (which is
  // pi in the continuous integral), so a constant environment gives exactly that constant.
  std::array<std::vector<float>, 6> faces;
  std::array<const void*, 6> pointers{};
  for (int f = 0; f < 6; ++f) {
    std::vector<float>& px = faces[size_t(f)];
    px.resize(size_t(size) * size_t(size) * 4);
    for (int32_t j = 0; j < size; ++j)
      for (int32_t i = 0; i < size; ++i) {
        glm::dvec3 n = cubeTexelDirection(f, i, j, size);
        n /= __builtin_sqrt(glm::dot(n, n));
        glm::dvec3 sum(0.0);
        double weights = 0.0;
        for (const Texel& t : src) {
          const double c = glm::dot(n, t.dir);
          if (c <= 0.0) continue;
          sum += t.radiance * (t.weight * c);
          weights += t.weight * c;
        }
        const glm::dvec3 e = weights > 0.0 ? sum / weights : glm::dvec3(0.0);
        float* p = &px[(size_t(j) * size_t(size) + size_t(i)) * 4];
        p[0] = float(e.x), p[1] = float(e.y), p[2] = float(e.z), p[3] = 1.0f;
      }
    pointers[size_t(f)] = px.data();
  }
  return TextureCube::fromPixels(size, 4, 4, pointers, false, false);
}

Environment makeEnvironment(TextureCube radiance, EnvironmentLayout layout, std::string source) {
  Environment e;
  e.irradiance = irradianceCube(radiance);
  e.radiance = std::move(radiance);
  e.layout = layout;
  e.source = std::move(source);
  return e;
}

std::vector<std::string> splitEnvironmentArgument(const std::string& spec) {
  if (spec.empty()) throw SettingsError("--env: empty file name");
  std::vector<std::string> names;
  size_t pos = 0;
  while (true) {
    const size_t comma = spec.find(',', pos);
    names.push_back(spec.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (names.size() != 1 && names.size() != 6)
    throw SettingsError("--env " + spec + ": expected one image or six comma-separated faces " +
                        "px,nx,py,ny,pz,nz (+X,-X,+Y,-Y,+Z,-Z), got " +
                        std::to_string(names.size()) + " names");
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i].empty())
      throw SettingsError("--env " + spec + ": file name " + std::to_string(i + 1) + " of " +
                          std::to_string(names.size()) + " is empty");
  return names;
}

namespace {

/// Replaces NaN and Inf channel values of a float texture's level 0 by 0 (and rebuilds its mips):
/// one Inf texel would otherwise spread over every pre-filtered level and the whole irradiance
/// map. Returns how many it replaced.
size_t replaceNonFinite(Texture2D& t) {
  if (t.format() != Format::rgba32Float && t.format() != Format::rgba16Float) return 0;
  auto* px = static_cast<glm::vec4*>(t.levelData(0));
  size_t n = 0;
  for (size_t k = 0; k < size_t(t.width()) * size_t(t.height()); ++k)
    for (int c = 0; c < 4; ++c)
      if (!std::isfinite(px[k][c])) px[k][c] = 0.0f, ++n;
  if (n > 0 && t.levels() > 1) t.generateMipmaps();
  return n;
}

void noteNonFinite(const std::string& spec, size_t n) {
  if (n > 0)
    std::fprintf(stderr, "tessera: %s: %zu NaN or Inf channel value(s), replaced by 0\n",
                 spec.c_str(), n);
}

/// The shapes the lat-long/strip/cross/faces path below does not read: through env::loadEnvMap.
Environment loadThroughEnvMaps(const std::string& spec, bool linear,
                               std::optional<techniques::env::Mapping> from) {
  namespace env = techniques::env;
  env::LoadedEnvMap in;
  try {
    in = env::loadEnvMap(spec, from, linear);
  } catch (const std::invalid_argument& e) {
    throw SettingsError(std::string("--env ") + e.what());
  }
  EnvironmentLayout layout = EnvironmentLayout::faces;
  TextureCube cube;
  switch (in.map.mapping) {
    case env::Mapping::cube:
      layout = in.layout == "vcross"   ? EnvironmentLayout::verticalCross
               : in.layout == "hstrip" ? EnvironmentLayout::horizontalStrip
               : in.layout == "hcross" ? EnvironmentLayout::horizontalCross
               : in.layout == "vstrip" ? EnvironmentLayout::verticalStrip
                                       : EnvironmentLayout::faces;
      cube = std::move(in.map.cube);
      break;
    default:
      layout = in.map.mapping == env::Mapping::sphere       ? EnvironmentLayout::sphere
               : in.map.mapping == env::Mapping::paraboloid ? EnvironmentLayout::paraboloid
                                                            : EnvironmentLayout::latLong;
      cube = env::convert(in.map, env::Mapping::cube, env::defaultSize(in.map, env::Mapping::cube))
                 .cube;
      break;
  }
  noteNonFinite(spec, in.nonFinite);
  return makeEnvironment(std::move(cube), layout, spec);
}

}  // namespace

Environment loadEnvironment(const std::string& spec, bool linear,
                            std::optional<techniques::env::Mapping> from) {
  const std::vector<std::string> names = splitEnvironmentArgument(spec);
  const bool srgb = !linear;
  if (names.size() == 1 && !(from && *from == techniques::env::Mapping::latLong)) {
    // The shapes read below (lat-long, vertical strip, horizontal cross) stay there, as does a
    // file that cannot be read (for its error); everything else goes through env::loadEnvMap.
    std::error_code ec;
    bool below = !std::filesystem::is_regular_file(names[0], ec);
    if (!below && (!from || *from == techniques::env::Mapping::cube)) {
      const Texture2D probe = Texture2D::load(names[0], srgb, false);
      const auto l = layoutFromSize(probe.width(), probe.height());
      below = l && (!from || *l != EnvironmentLayout::latLong);
    }
    if (!below) return loadThroughEnvMaps(spec, linear, from);
  } else if (names.size() == 6 && from && *from != techniques::env::Mapping::cube) {
    throw SettingsError("--env-from " + std::string(techniques::env::mappingName(*from)) +
                        ": six faces are a cube");
  }
  size_t nonFinite = 0;
  if (names.size() == 6) {
    std::array<Texture2D, 6> faces;
    for (size_t f = 0; f < 6; ++f) {
      faces[f] = Texture2D::load(names[f], srgb, true);  // throws naming the file
      nonFinite += replaceNonFinite(faces[f]);
      const int32_t w = faces[f].width(), h = faces[f].height();
      if (w != h)
        throw std::runtime_error(names[f] + ": the " + kFaceNames[f] + " face is " +
                                 sizeText(w, h) + ", not square");
      if (f > 0 && w != faces[0].width())
        throw std::runtime_error(names[f] + ": the " + kFaceNames[f] + " face is " +
                                 sizeText(w, h) + " but the +X face (" + names[0] + ") is " +
                                 sizeText(faces[0].width(), faces[0].height()));
      if (f > 0 && faces[f].format() != faces[0].format())
        throw std::runtime_error(names[f] + ": the " + kFaceNames[f] + " face is " +
                                 formatName(faces[f].format()) + " but the +X face (" + names[0] +
                                 ") is " + formatName(faces[0].format()));
    }
    noteNonFinite(spec, nonFinite);
    return makeEnvironment(TextureCube::fromFaces(std::move(faces)), EnvironmentLayout::faces,
                           spec);
  }
  const std::string& path = names[0];
  Texture2D image = Texture2D::load(path, srgb, false);  // throws naming the file
  noteNonFinite(spec, replaceNonFinite(image));
  const int32_t w = image.width(), h = image.height();
  const std::optional<EnvironmentLayout> layout = layoutFromSize(w, h);
  if (!layout)
    throw std::runtime_error(path + ": an environment image " + sizeText(w, h) +
                             " is neither lat-long (2:1), a vertical strip (1:6) nor a horizontal "
                             "cross (4:3)");
  if (from && *from == techniques::env::Mapping::latLong && *layout != EnvironmentLayout::latLong)
    throw std::runtime_error(path + ": " + sizeText(w, h) + " is not a lat-long image (2:1)");
  TextureCube cube;
  switch (*layout) {
    case EnvironmentLayout::verticalStrip:
      cube = TextureCube::fromVerticalStrip(image);
      break;
    case EnvironmentLayout::horizontalCross:
      cube = TextureCube::fromHorizontalCross(image);
      break;
    default:
      cube = cubeFromLatLong(image, w / 4 > 0 ? w / 4 : 1);
      break;
  }
  return makeEnvironment(std::move(cube), *layout, spec);
}

}  // namespace tessera::scene
