// 3D textures: storage, mip chain and the per-lane lookup kernel (see texture3d.h).
#include "tessera/shading/texture3d.h"

#include "tessera/shading/fpenv.h"
#include "texel_storage.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "sampling_common.h"
#include "tessera/shading/color.h"

namespace tessera {

int fullMipCount3D(int32_t width, int32_t height, int32_t depth) {
  int n = 1;
  while (width > 1 || height > 1 || depth > 1) {
    width = std::max(1, width / 2);
    height = std::max(1, height / 2);
    depth = std::max(1, depth / 2);
    ++n;
  }
  return n;
}

void Texture3D::layout(int32_t w, int32_t h, int32_t d, bool mipmaps) {
  if (w < 1 || h < 1 || d < 1 || w > 2048 || h > 2048 || d > 2048) {
    throw std::invalid_argument("3D texture size " + std::to_string(w) + "x" + std::to_string(h) +
                                "x" + std::to_string(d) + " is outside 1..2048 per axis");
  }
  levels_.clear();
  size_t offset = 0;
  const int n = mipmaps ? fullMipCount3D(w, h, d) : 1;
  for (int i = 0; i < n; ++i) {
    levels_.push_back({w, h, d, offset});
    offset += size_t(w) * size_t(h) * size_t(d);
    w = std::max(1, w / 2);
    h = std::max(1, h / 2);
    d = std::max(1, d / 2);
  }
  if (isByteFormat(format_)) {
    bytes_.assign(offset, 0);
    floats_.clear();
  } else {
    floats_.assign(offset, glm::vec4(0.0f));
    bytes_.clear();
  }
}

void Texture3D::store(size_t index, const glm::vec4& c) {
  if (isByteFormat(format_)) {
    const bool srgb = format_ == Format::rgba8Srgb;
    uint8_t ch[4];
    for (int k = 0; k < 4; ++k) ch[k] = (srgb && k < 3) ? linearToSrgb8(c[k]) : floatToUnorm8(c[k]);
    bytes_[index] =
        uint32_t(ch[0]) | uint32_t(ch[1]) << 8 | uint32_t(ch[2]) << 16 | uint32_t(ch[3]) << 24;
  } else {
    floats_[index] = c;
  }
}

Texture3D Texture3D::fromPixels(int32_t width, int32_t height, int32_t depth, int channels,
                                int componentBytes, const void* data, bool srgb, bool mipmaps) {
  Texture3D t;
  t.format_ = detail::storageFormatFor("3D texture", channels, componentBytes, srgb);
  t.layout(width, height, depth, mipmaps);
  detail::convertPixels(data, size_t(width) * size_t(height) * size_t(depth), channels,
                        componentBytes, t.bytes_.data(), t.floats_.data());
  if (mipmaps) t.generateMipmaps();
  return t;
}

Texture3D Texture3D::fromLevels(Format format, const std::vector<std::vector<glm::vec4>>& levels,
                                int32_t width, int32_t height, int32_t depth) {
  Texture3D t;
  t.format_ = format;
  t.layout(width, height, depth, levels.size() > 1);
  if (levels.empty() || levels.size() > t.levels_.size())
    throw std::invalid_argument("3D texture: " + std::to_string(levels.size()) +
                                " levels given, the chain has " + std::to_string(t.levels_.size()));
  t.levels_.resize(levels.size());
  for (size_t l = 0; l < levels.size(); ++l) {
    const MipLevel3D& m = t.levels_[l];
    if (levels[l].size() != size_t(m.width) * size_t(m.height) * size_t(m.depth))
      throw std::invalid_argument("3D texture: level " + std::to_string(l) + " should be " +
                                  std::to_string(m.width) + "x" + std::to_string(m.height) + "x" +
                                  std::to_string(m.depth));
    for (size_t i = 0; i < levels[l].size(); ++i) t.store(m.offset + i, levels[l][i]);
  }
  return t;
}

glm::vec4 Texture3D::texel(int level, int32_t x, int32_t y, int32_t z) const {
  const MipLevel3D& m = levels_[size_t(level)];
  const size_t i =
      m.offset + (size_t(z) * size_t(m.height) + size_t(y)) * size_t(m.width) + size_t(x);
  if (!isByteFormat(format_)) return floats_[i];
  const uint32_t p = bytes_[i];
  const uint8_t c[4] = {uint8_t(p), uint8_t(p >> 8), uint8_t(p >> 16), uint8_t(p >> 24)};
  if (format_ == Format::rgba8Srgb)
    return {srgb8ToLinear(c[0]), srgb8ToLinear(c[1]), srgb8ToLinear(c[2]), unorm8ToFloat(c[3])};
  return {unorm8ToFloat(c[0]), unorm8ToFloat(c[1]), unorm8ToFloat(c[2]), unorm8ToFloat(c[3])};
}

void Texture3D::generateMipmaps() {
  const PinnedFloatingPoint pinned;  // the caller's FTZ/DAZ or rounding mode change nothing
  const MipLevel3D base = levels_[0];
  const size_t n0 = size_t(base.width) * size_t(base.height) * size_t(base.depth);
  std::vector<uint32_t> base8;
  std::vector<glm::vec4> baseF;
  if (isByteFormat(format_))
    base8.assign(bytes_.begin(), bytes_.begin() + ptrdiff_t(n0));
  else
    baseF.assign(floats_.begin(), floats_.begin() + ptrdiff_t(n0));
  layout(base.width, base.height, base.depth, true);
  if (isByteFormat(format_))
    std::copy(base8.begin(), base8.end(), bytes_.begin());
  else
    std::copy(baseF.begin(), baseF.end(), floats_.begin());
  for (size_t l = 1; l < levels_.size(); ++l) {
    const MipLevel3D& src = levels_[l - 1];
    const MipLevel3D& dst = levels_[l];
    const int sl = int(l) - 1;
    for (int32_t z = 0; z < dst.depth; ++z)
      for (int32_t y = 0; y < dst.height; ++y)
        for (int32_t x = 0; x < dst.width; ++x) {
          const int32_t x0 = std::min(2 * x, src.width - 1),
                        x1 = std::min(2 * x + 1, src.width - 1);
          const int32_t y0 = std::min(2 * y, src.height - 1),
                        y1 = std::min(2 * y + 1, src.height - 1);
          const int32_t z0 = std::min(2 * z, src.depth - 1),
                        z1 = std::min(2 * z + 1, src.depth - 1);
          glm::vec4 s = ((texel(sl, x0, y0, z0) + texel(sl, x1, y0, z0)) +
                         (texel(sl, x0, y1, z0) + texel(sl, x1, y1, z0))) +
                        ((texel(sl, x0, y0, z1) + texel(sl, x1, y0, z1)) +
                         (texel(sl, x0, y1, z1) + texel(sl, x1, y1, z1)));
          s *= 0.125f;
          store(dst.offset + (size_t(z) * size_t(dst.height) + size_t(y)) * size_t(dst.width) +
                    size_t(x),
                s);
        }
  }
}

namespace detail {

float lambdaBase3D(const Sampler& s, glm::vec3 dPdx, glm::vec3 dPdy, glm::vec3 size) {
  const float dudx = dPdx.x * size.x, dvdx = dPdx.y * size.y, dwdx = dPdx.z * size.z;
  const float dudy = dPdy.x * size.x, dvdy = dPdy.y * size.y, dwdy = dPdy.z * size.z;
  float rho;
  if (s.lodApproximation == LodApproximation::exact) {
    rho = max(sqrt((dudx * dudx + dvdx * dvdx) + dwdx * dwdx),
              sqrt((dudy * dudy + dvdy * dvdy) + dwdy * dwdy));
  } else {
    rho = max(max(max(abs(dudx), abs(dvdx)), abs(dwdx)), max(max(abs(dudy), abs(dvdy)), abs(dwdy)));
  }
  return log2(rho);
}

namespace {

LevelView view3D(const Texture3D& tex, int level) {
  const MipLevel3D& m = tex.level(level);
  LevelView v;
  v.bytes = isByteFormat(tex.format()) ? tex.bytes() + m.offset : nullptr;
  v.floats = isByteFormat(tex.format()) ? nullptr : tex.floats() + m.offset;
  v.width = m.width;
  v.height = m.height;
  v.depth = m.depth;
  v.srgb = tex.srgb();
  return v;
}

template <class Log = NoTexelLog>
glm::vec4 sampleLevel3D(const LevelView& lv, const Sampler3D& s3, const glm::vec4& border,
                        Filter filter, glm::vec3 p, glm::ivec3 off, Log log = {}) {
  const Sampler& s = s3.sampler;
  const float u = p.x * float(lv.width), v = p.y * float(lv.height), w = p.z * float(lv.depth);
  if (filter == Filter::nearest) {
    const int32_t i = wrap(s.addressModeU, toTexelInt(floor(u)) + off.x, lv.width);
    const int32_t j = wrap(s.addressModeV, toTexelInt(floor(v)) + off.y, lv.height);
    const int32_t k = wrap(s3.addressModeW, toTexelInt(floor(w)) + off.z, lv.depth);
    if constexpr (logs<Log>)
      log.read(-1, i, j, k, 1.0f, (i < 0 || j < 0 || k < 0) ? border : decode(lv, i, j, k),
               i < 0 || j < 0 || k < 0);
    if (i < 0 || j < 0 || k < 0) return border;
    return decode(lv, i, j, k);
  }
  // u - 0.5 etc., snapped to subTexelPrecisionBits when that is on.
  const float up = linearCoord(s, u), vp = linearCoord(s, v), wp = linearCoord(s, w);
  const float fu = floor(up), fv = floor(vp), fw = floor(wp);
  const float a = up - fu, b = vp - fv, g = wp - fw;
  const int32_t i0 = toTexelInt(fu) + off.x, j0 = toTexelInt(fv) + off.y,
                k0 = toTexelInt(fw) + off.z;
  const int32_t is[2] = {wrap(s.addressModeU, i0, lv.width),
                         wrap(s.addressModeU, i0 + 1, lv.width)};
  const int32_t js[2] = {wrap(s.addressModeV, j0, lv.height),
                         wrap(s.addressModeV, j0 + 1, lv.height)};
  const int32_t ks[2] = {wrap(s3.addressModeW, k0, lv.depth),
                         wrap(s3.addressModeW, k0 + 1, lv.depth)};
  const float wa[2] = {1.0f - a, a}, wb[2] = {1.0f - b, b}, wg[2] = {1.0f - g, g};
  glm::vec4 c[8];
  float wt[8];
  for (int n = 0; n < 8; ++n) {
    const int di = n & 1, dj = (n >> 1) & 1, dk = n >> 2;
    const int32_t i = is[di], j = js[dj], k = ks[dk];
    c[n] = (i < 0 || j < 0 || k < 0) ? border : decode(lv, i, j, k);
    wt[n] = (wa[di] * wb[dj]) * wg[dk];
    if constexpr (logs<Log>) {
      log.read(-1, i, j, k, wt[n], c[n], i < 0 || j < 0 || k < 0);
    }
  }
  glm::vec4 r;
  for (int ch = 0; ch < 4; ++ch) {
    r[ch] = ((wt[0] * c[0][ch] + wt[1] * c[1][ch]) + (wt[2] * c[2][ch] + wt[3] * c[3][ch])) +
            ((wt[4] * c[4][ch] + wt[5] * c[5][ch]) + (wt[6] * c[6][ch] + wt[7] * c[7][ch]));
  }
  return r;
}

template <class Record = NoRecord>
glm::vec4 sample3DRef(const Texture3D& tex, const Sampler3D& s, glm::vec3 p, float lambda,
                      glm::ivec3 offset, Record rec = {}) {
  const LevelChoice lc = chooseLevels(tex.levels(), s.sampler, lambda);
  rec.choice(lc, lambda);
  const glm::vec4 div = divisorOf(tex.format());
  const glm::vec4 border = s.sampler.borderColor * div;
  glm::vec4 r = sampleLevel3D(view3D(tex, lc.hi), s, border, lc.filter, p, offset,
                              rec.level(lc.hi, lc.lo != lc.hi ? 1.0f - lc.delta : 1.0f, div));
  if (lc.lo != lc.hi) {
    const glm::vec4 lo = sampleLevel3D(view3D(tex, lc.lo), s, border, lc.filter, p, offset,
                                       rec.level(lc.lo, lc.delta, div));
    for (int ch = 0; ch < 4; ++ch) r[ch] = (1.0f - lc.delta) * r[ch] + lc.delta * lo[ch];
  }
  for (int ch = 0; ch < 4; ++ch) r[ch] = r[ch] / div[ch];
  rec.result(r);
  return r;
}

}  // namespace

glm::vec4 sample3DLane(const Texture3D& tex, const Sampler3D& s, glm::vec3 p, float lambda,
                       glm::ivec3 offset) {
  return sample3DRef(tex, s, p, lambda, offset);
}

glm::vec4 sample3DLaneTraced(const Texture3D& tex, const Sampler3D& s, glm::vec3 p, float lambda,
                             glm::ivec3 offset, LookupTrace& trace) {
  TextureLookup l;
  l.kind = TextureLookup::Kind::texture3D;
  l.coord = p;
  const glm::vec4 r = sample3DRef(tex, s, p, lambda, offset, LookupRecord{&l});
  trace.lookups.push_back(std::move(l));
  return r;
}

}  // namespace detail
}  // namespace tessera
