#include "tessera/shading/texture.h"

#include "texel_storage.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/shading/color.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/fpenv.h"

namespace tessera {

int fullMipCount(int32_t width, int32_t height) {
  int n = 1;
  while (width > 1 || height > 1) {
    width = std::max(1, width / 2);
    height = std::max(1, height / 2);
    ++n;
  }
  return n;
}

void Texture2D::layoutLevels(int32_t width, int32_t height, bool mipmaps) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384) {
    throw std::invalid_argument("texture size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1x1 .. 16384x16384");
  }
  levels_.clear();
  size_t offset = 0;
  int n = mipmaps ? fullMipCount(width, height) : 1;
  for (int i = 0; i < n; ++i) {
    levels_.push_back({width, height, offset});
    offset += size_t(width) * size_t(height);
    width = std::max(1, width / 2);
    height = std::max(1, height / 2);
  }
  if (isByteFormat(format_)) {
    bytes_.assign(offset, 0);
    floats_.clear();
  } else {
    floats_.assign(offset, glm::vec4(0.0f));
    bytes_.clear();
  }
}

Texture2D Texture2D::fromPixels(int32_t width, int32_t height, int channels, int componentBytes,
                                const void* data, bool srgb, bool mipmaps, MipFilter mipFilter) {
  return fromChannels(width, height, channels, componentBytes, data, srgb, mipmaps, mipFilter,
                      false);
}

Texture2D Texture2D::fromImage(int32_t width, int32_t height, int channels, int componentBytes,
                               const void* data, bool srgb, bool mipmaps, MipFilter mipFilter) {
  return fromChannels(width, height, channels, componentBytes, data, srgb, mipmaps, mipFilter,
                      true);
}

Texture2D Texture2D::fromChannels(int32_t width, int32_t height, int channels, int componentBytes,
                                  const void* data, bool srgb, bool mipmaps, MipFilter mipFilter,
                                  bool imageFile) {
  const detail::ChannelRule rule =
      imageFile ? detail::ChannelRule::image : detail::ChannelRule::gpu;
  Texture2D t;
  t.format_ = detail::storageFormatFor("texture", channels, componentBytes, srgb, rule);
  t.layoutLevels(width, height, mipmaps);
  detail::convertPixels(data, size_t(width) * size_t(height), channels, componentBytes,
                        t.bytes_.data(), t.floats_.data(), rule);
  if (mipmaps) t.generateMipmaps(mipFilter);
  return t;
}

Texture2D Texture2D::fromLevels(Format format, const std::vector<std::vector<glm::vec4>>& levels,
                                int32_t width, int32_t height) {
  Texture2D t;
  t.format_ = format;
  t.layoutLevels(width, height, levels.size() > 1);
  if (levels.size() > size_t(t.levels()))
    throw std::invalid_argument("texture: more levels given than the chain has");
  t.levels_.resize(levels.size());
  for (size_t l = 0; l < levels.size(); ++l) {
    const MipLevel& m = t.levels_[l];
    if (levels[l].size() != size_t(m.width) * size_t(m.height))
      throw std::invalid_argument("texture: level " + std::to_string(l) + " should be " +
                                  std::to_string(m.width) + "x" + std::to_string(m.height));
    for (size_t i = 0; i < levels[l].size(); ++i) {
      const glm::vec4& c = levels[l][i];
      if (isByteFormat(format)) {
        bool srgb = format == Format::rgba8Srgb;
        uint8_t ch[4];
        for (int k = 0; k < 4; ++k)
          ch[k] = (srgb && k < 3) ? linearToSrgb8(c[k]) : floatToUnorm8(c[k]);
        t.bytes_[m.offset + i] =
            uint32_t(ch[0]) | uint32_t(ch[1]) << 8 | uint32_t(ch[2]) << 16 | uint32_t(ch[3]) << 24;
      } else {
        t.floats_[m.offset + i] = c;
      }
    }
  }
  return t;
}

Texture2D Texture2D::create(Format format, int32_t width, int32_t height, bool mipmaps) {
  Texture2D t;
  t.format_ = format;
  t.layoutLevels(width, height, mipmaps);
  // Zero in every channel the format has; the substituted ones as a lookup would read them.
  if (!hasAlpha(format)) {
    if (isByteFormat(format)) {
      std::fill(t.bytes_.begin(), t.bytes_.end(), uint32_t(255) << 24);
    } else {
      std::fill(t.floats_.begin(), t.floats_.end(), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    }
  }
  return t;
}

void* Texture2D::levelData(int level) {
  if (level < 0 || level >= levels())
    throw std::invalid_argument("texture: level " + std::to_string(level) + " of a texture with " +
                                std::to_string(levels()) + " levels");
  const size_t offset = levels_[size_t(level)].offset;
  if (isByteFormat(format_)) return bytes_.data() + offset;
  return floats_.data() + offset;
}

glm::vec4 Texture2D::texel(int level, int32_t x, int32_t y) const {
  const MipLevel& m = levels_[size_t(level)];
  size_t i = m.offset + size_t(y) * size_t(m.width) + size_t(x);
  if (!isByteFormat(format_)) return floats_[i];
  uint32_t p = bytes_[i];
  uint8_t c[4] = {uint8_t(p), uint8_t(p >> 8), uint8_t(p >> 16), uint8_t(p >> 24)};
  if (format_ == Format::rgba8Srgb)
    return {srgb8ToLinear(c[0]), srgb8ToLinear(c[1]), srgb8ToLinear(c[2]), unorm8ToFloat(c[3])};
  return {unorm8ToFloat(c[0]), unorm8ToFloat(c[1]), unorm8ToFloat(c[2]), unorm8ToFloat(c[3])};
}

void Texture2D::storeLinear(size_t i, const glm::vec4& s) {
  if (isByteFormat(format_)) {
    const bool srgb = format_ == Format::rgba8Srgb;
    uint8_t c[4];
    for (int k = 0; k < 4; ++k) c[k] = (srgb && k < 3) ? linearToSrgb8(s[k]) : floatToUnorm8(s[k]);
    bytes_[i] = uint32_t(c[0]) | uint32_t(c[1]) << 8 | uint32_t(c[2]) << 16 | uint32_t(c[3]) << 24;
  } else {
    floats_[i] = s;
  }
}

namespace {

// One tap of a separable mip filter: an index into the old level's row (or column) and its weight.
struct Tap {
  int32_t index;
  double weight;
};

// Lanczos-3: sinc(t) sinc(t / 3) for |t| < 3 (exact:: sin: the same bits on every CPU).
double lanczos3(double t) {
  if (t == 0.0) return 1.0;
  if (t <= -3.0 || t >= 3.0) return 0.0;
  const double pi = 3.14159265358979323846;
  const double x = pi * t;
  return 3.0 * exact::sin(x) * exact::sin(x / 3.0) / (x * x);
}

// The taps of each new texel along one axis, n old texels -> m new ones.
std::vector<std::vector<Tap>> axisTaps(int32_t n, int32_t m, MipFilter filter) {
  std::vector<std::vector<Tap>> taps(static_cast<size_t>(m));
  if (n == m) {
    for (int32_t x = 0; x < m; ++x) taps[size_t(x)].push_back({x, 1.0});
    return taps;
  }
  const double r = double(n) / double(m);  // old texels per new texel (2 for even n)
  for (int32_t x = 0; x < m; ++x) {
    std::vector<Tap>& t = taps[size_t(x)];
    if (filter == MipFilter::area) {
      // The new texel covers [x r, (x + 1) r) of the old axis.
      const double lo = double(x) * r, hi = double(x + 1) * r;
      for (int32_t i = int32_t(lo); i < n && double(i) < hi; ++i) {
        const double a = std::max(lo, double(i)), b = std::min(hi, double(i + 1));
        if (b > a) t.push_back({i, (b - a) / r});
      }
    } else {
      // Lanczos-3 in new-texel units, centred on the new texel's centre (x + 0.5) r.
      const double c = (double(x) + 0.5) * r, radius = 3.0 * r;
      const int32_t first = int32_t(std::floor(c - radius)), last = int32_t(std::ceil(c + radius));
      double sum = 0.0;
      for (int32_t i = first; i <= last; ++i) {
        const double w = lanczos3((double(i) + 0.5 - c) / r);
        if (w == 0.0) continue;
        const int32_t idx = std::clamp(i, 0, n - 1);  // clamp to edge
        if (!t.empty() && t.back().index == idx) {
          t.back().weight += w;
        } else {
          t.push_back({idx, w});
        }
        sum += w;
      }
      for (Tap& tap : t) tap.weight /= sum;
    }
  }
  return taps;
}

}  // namespace

void Texture2D::separableLevel(int l, MipFilter filter) {
  // Rows first, then columns, in double, in linear space.
  const MipLevel& src = levels_[size_t(l - 1)];
  const MipLevel& dst = levels_[size_t(l)];
  const auto tx = axisTaps(src.width, dst.width, filter);
  const auto ty = axisTaps(src.height, dst.height, filter);
  std::vector<glm::dvec4> old(size_t(src.width) * size_t(src.height));
  for (int32_t y = 0; y < src.height; ++y)
    for (int32_t x = 0; x < src.width; ++x)
      old[size_t(y) * size_t(src.width) + size_t(x)] = glm::dvec4(texel(l - 1, x, y));
  std::vector<glm::dvec4> rows(size_t(dst.width) * size_t(src.height), glm::dvec4(0.0));
  for (int32_t y = 0; y < src.height; ++y)
    for (int32_t x = 0; x < dst.width; ++x) {
      glm::dvec4 a(0.0);
      for (const Tap& t : tx[size_t(x)])
        a += t.weight * old[size_t(y) * size_t(src.width) + size_t(t.index)];
      rows[size_t(y) * size_t(dst.width) + size_t(x)] = a;
    }
  for (int32_t y = 0; y < dst.height; ++y)
    for (int32_t x = 0; x < dst.width; ++x) {
      glm::dvec4 a(0.0);
      for (const Tap& t : ty[size_t(y)])
        a += t.weight * rows[size_t(t.index) * size_t(dst.width) + size_t(x)];
      storeLinear(dst.offset + size_t(y) * size_t(dst.width) + size_t(x), glm::vec4(a));
    }
}

void Texture2D::generateMipmaps(MipFilter filter) {
  const PinnedFloatingPoint pinned;  // the caller's FTZ/DAZ or rounding mode change nothing
  const int32_t w0 = levels_[0].width, h0 = levels_[0].height;
  // A chain that is already full keeps its storage: every texel of levels 1.. is overwritten
  // below, and a colour target viewing one of its levels stays valid (render_to_texture.h).
  if (levels() != fullMipCount(w0, h0)) {
    // Lay the full chain out anew, keeping level 0.
    std::vector<uint32_t> base8;
    std::vector<glm::vec4> baseF;
    if (isByteFormat(format_)) {
      base8.assign(bytes_.begin(), bytes_.begin() + size_t(w0) * size_t(h0));
    } else {
      baseF.assign(floats_.begin(), floats_.begin() + size_t(w0) * size_t(h0));
    }
    layoutLevels(w0, h0, true);
    if (isByteFormat(format_)) {
      std::copy(base8.begin(), base8.end(), bytes_.begin());
    } else {
      std::copy(baseF.begin(), baseF.end(), floats_.begin());
    }
  }
  for (size_t l = 1; l < levels_.size(); ++l) {
    if (filter != MipFilter::box) {
      separableLevel(int(l), filter);
      continue;
    }
    const MipLevel& src = levels_[l - 1];
    const MipLevel& dst = levels_[l];
    for (int32_t y = 0; y < dst.height; ++y) {
      for (int32_t x = 0; x < dst.width; ++x) {
        // The 2x2 box (1x2 or 2x1 once an axis has reached 1), averaged in linear space.
        int32_t x0 = std::min(2 * x, src.width - 1), x1 = std::min(2 * x + 1, src.width - 1);
        int32_t y0 = std::min(2 * y, src.height - 1), y1 = std::min(2 * y + 1, src.height - 1);
        glm::vec4 s = (texel(int(l) - 1, x0, y0) + texel(int(l) - 1, x1, y0)) +
                      (texel(int(l) - 1, x0, y1) + texel(int(l) - 1, x1, y1));
        s *= 0.25f;
        storeLinear(dst.offset + size_t(y) * size_t(dst.width) + size_t(x), s);
      }
    }
  }
}

}  // namespace tessera
