#include "tessera/techniques/env_convert.h"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace tessera::techniques::env {

namespace {

/// An RGBA32F copy of level 0 with NaN and Inf texels replaced by 0 (counted), mips rebuilt.
Texture2D finiteFloatCopy(const Texture2D& t, size_t& nonFinite) {
  Texture2D out = Texture2D::create(Format::rgba32Float, t.width(), t.height(), true);
  auto* px = static_cast<glm::vec4*>(out.levelData(0));
  for (int32_t y = 0; y < t.height(); ++y)
    for (int32_t x = 0; x < t.width(); ++x) {
      glm::vec4 c = t.texel(0, x, y);
      for (int k = 0; k < 4; ++k)
        if (!std::isfinite(c[k])) c[k] = 0.0f, ++nonFinite;
      px[size_t(y) * size_t(t.width()) + size_t(x)] = c;
    }
  out.generateMipmaps();
  return out;
}

Texture2D loadImage(const std::string& path, bool linear) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw std::runtime_error(path + ": no such file");
  try {
    return Texture2D::load(path, !linear, false);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw std::runtime_error(what.rfind(path, 0) == 0 ? what : path + ": " + what);
  }
}

std::vector<std::string> splitComma(const std::string& s) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

LoadedEnvMap loadEnvMap(const std::string& spec, std::optional<Mapping> from, bool linear) {
  LoadedEnvMap r;
  const std::vector<std::string> files = splitComma(spec);
  if (files.size() != 1 && files.size() != 6)
    throw std::invalid_argument("IN is one image or six faces px,nx,py,ny,pz,nz, not " +
                                std::to_string(files.size()) + " names");
  for (const std::string& f : files)
    if (f.empty()) throw std::invalid_argument("IN '" + spec + "' has an empty file name");
  if (files.size() == 6) {
    if (from && *from != Mapping::cube)
      throw std::invalid_argument("six faces are a cube, not --from " +
                                  std::string(mappingName(*from)));
    std::array<Texture2D, 6> faces;
    for (size_t k = 0; k < 6; ++k) {
      const Texture2D t = loadImage(files[k], linear);
      if (t.width() != t.height())
        throw std::runtime_error(files[k] + ": a cube face must be square, not " +
                                 std::to_string(t.width()) + "x" + std::to_string(t.height()));
      if (k > 0 && t.width() != faces[0].width())
        throw std::runtime_error(files[k] + ": " + std::to_string(t.width()) + "x" +
                                 std::to_string(t.height()) + ", but " + files[0] + " is " +
                                 std::to_string(faces[0].width()) + "x" +
                                 std::to_string(faces[0].height()));
      if (k == 0) r.format = formatName(t.format());
      faces[k] = finiteFloatCopy(t, r.nonFinite);
    }
    r.width = r.height = faces[0].width();
    r.map.mapping = Mapping::cube;
    r.map.cube = TextureCube::fromFaces(std::move(faces));
    r.layout = "six faces";
    return r;
  }
  const Texture2D t = loadImage(files[0], linear);
  r.width = t.width(), r.height = t.height();
  r.format = formatName(t.format());
  const std::string shape = std::to_string(t.width()) + "x" + std::to_string(t.height());
  const auto cubeLayout = layoutFromSize(t.width(), t.height());
  Mapping m;
  if (from) {
    m = *from;
  } else if (t.width() == 2 * t.height()) {
    m = Mapping::latLong;
  } else if (t.width() == t.height()) {
    m = Mapping::sphere;
  } else if (cubeLayout) {
    m = Mapping::cube;
  } else {
    throw std::runtime_error(
        files[0] + ": " + shape +
        " fits no layout (2:1 lat-long or paraboloid pair, 1:1 sphere map, 4:3 or 3:4 "
        "cross, 6:1 or 1:6 strip)");
  }
  const Texture2D image = finiteFloatCopy(t, r.nonFinite);
  r.map.mapping = m;
  if (m == Mapping::cube) {
    if (!cubeLayout)
      throw std::runtime_error(files[0] + ": " + shape +
                               " is no cube layout (4:3 or 3:4 cross, 6:1 or 1:6 strip)");
    r.map.cube = cubeFromLayout(image, *cubeLayout);
    r.layout = layoutName(*cubeLayout);
  } else {
    const bool fits = m == Mapping::sphere ? t.width() == t.height() : t.width() == 2 * t.height();
    if (!fits)
      throw std::runtime_error(files[0] + ": " + shape + " is not a " + mappingName(m) + " map (" +
                               (m == Mapping::sphere ? "square" : "2:1") + ")");
    r.map.image = image;
    r.layout = mappingName(m);
  }
  return r;
}

}  // namespace tessera::techniques::env
