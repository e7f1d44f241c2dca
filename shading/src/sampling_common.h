// Shared pieces of the cube and 3D kernels (private to the library): wrap modes, texel decoding
// and level selection, with the same rules (and the same float operations) as the 2D reference
// kernel in sampler.cpp, which docs/sampling.md describes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <glm/glm.hpp>

#include "tessera/shading/color.h"
#include "tessera/shading/glsl.h"
#include "tessera/shading/lookup_trace.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"

namespace tessera::detail {
inline namespace sampling {

inline int32_t mirrorIndex(int32_t a) { return a >= 0 ? a : -(1 + a); }
inline int32_t positiveMod(int32_t a, int32_t n) {
  int32_t r = a % n;
  return r < 0 ? r + n : r;
}
/// The wrapped integer texel coordinate (Vulkan's wrapping table), or -1 for "outside: use the
/// border colour".
inline int32_t wrap(AddressMode m, int32_t i, int32_t size) {
  switch (m) {
    case AddressMode::repeat:
      return positiveMod(i, size);
    case AddressMode::mirroredRepeat:
      return (size - 1) - mirrorIndex(positiveMod(i, 2 * size) - size);
    case AddressMode::clampToEdge:
      return i < 0 ? 0 : (i >= size ? size - 1 : i);
    case AddressMode::clampToBorder:
      return (i < 0 || i >= size) ? -1 : i;
    case AddressMode::mirrorClampToEdge: {
      int32_t r = mirrorIndex(i);
      return r >= size ? size - 1 : r;
    }
  }
  return 0;
}

/// float -> int32 for texel coordinates: clamped so that absurd coordinates cannot overflow, NaN
/// to 0.
inline int32_t toTexelInt(float f) {
  if (!(f == f)) return 0;
  f = f < -1073741824.0f ? -1073741824.0f : (f > 1073741824.0f ? 1073741824.0f : f);
  return int32_t(f);
}

/// One level of a texture's storage (2D, or one 3D level with `depth` slices).
struct LevelView {
  const uint32_t* bytes;
  const glm::vec4* floats;
  int32_t width, height, depth;
  bool srgb;
};

inline LevelView view(const Texture2D& tex, int level) {
  const MipLevel& m = tex.level(level);
  LevelView v;
  v.bytes = isByteFormat(tex.format()) ? tex.bytes() + m.offset : nullptr;
  v.floats = isByteFormat(tex.format()) ? nullptr : tex.floats() + m.offset;
  v.width = m.width;
  v.height = m.height;
  v.depth = 1;
  v.srgb = tex.srgb();
  return v;
}

/// A texel in "stored units": UNORM8 channels as their codes 0..255 (divided by 255 once, after
/// filtering), sRGB colour channels decoded to linear through the table (alpha a code), floats
/// as stored.
inline glm::vec4 decodeAt(const LevelView& lv, size_t i) {
  if (lv.floats) return lv.floats[i];
  const uint32_t p = lv.bytes[i];
  if (lv.srgb) {
    return {srgb8ToLinear(uint8_t(p)), srgb8ToLinear(uint8_t(p >> 8)),
            srgb8ToLinear(uint8_t(p >> 16)), float(p >> 24)};
  }
  return {float(p & 0xff), float((p >> 8) & 0xff), float((p >> 16) & 0xff), float(p >> 24)};
}
inline glm::vec4 decode(const LevelView& lv, int32_t x, int32_t y) {
  return decodeAt(lv, size_t(y) * size_t(lv.width) + size_t(x));
}
inline glm::vec4 decode(const LevelView& lv, int32_t x, int32_t y, int32_t z) {
  return decodeAt(lv, (size_t(z) * size_t(lv.height) + size_t(y)) * size_t(lv.width) + size_t(x));
}

/// The divisor that turns a filtered value in stored units into the result, per channel.
inline glm::vec4 divisorOf(Format f) {
  if (!isByteFormat(f)) return glm::vec4(1.0f);
  if (f == Format::rgba8Srgb) return glm::vec4(1.0f, 1.0f, 1.0f, 255.0f);
  return glm::vec4(255.0f);
}
inline glm::vec4 divisorOf(const Texture2D& t) { return divisorOf(t.format()); }

/// Level selection for one lambda (bias and clamps applied): the filter, the levels to read and
/// the weight of the second.
struct LevelChoice {
  Filter filter;
  int hi, lo;   // level floor(d) and the next one (equal when only one is read)
  float delta;  // weight of `lo`
};

/// mipmapPrecisionBits: d snapped to a multiple of 2^-bits (still in [0, q]), so delta is one.
/// snapToBits with truncation for floor (exact: d * 2^bits + 0.5 is positive and below 2^31),
/// which keeps this free of a libm call.
inline float snapMipCoordinate(const Sampler& s, float d) {
  if (const int bits = precisionBits(s.mipmapPrecisionBits); bits != 0) [[unlikely]] {
    const float scale = float(1 << bits);
    d = float(int32_t(d * scale + 0.5f)) * (1.0f / scale);
  }
  return d;
}

/// linear mipmapping's d for lambda: clamp(lambda, 0, q) (NaN -> 0), snapped. chooseLevels reads
/// levels floor(d) and floor(d) + 1 (at most q) and mixes them by d - floor(d).
inline float linearMipCoordinate(int q, const Sampler& s, float lambda) {
  float d = lambda > 0.0f ? lambda : 0.0f;  // NaN -> 0
  d = d < float(q) ? d : float(q);
  return snapMipCoordinate(s, d);
}

inline LevelChoice chooseLevels(int levels, const Sampler& s, float lambda) {
  LevelChoice c;
  c.filter = lambda <= 0.0f ? s.magFilter : s.minFilter;
  const int q = levels - 1;
  c.hi = c.lo = 0;
  c.delta = 0.0f;
  if (s.mipmapMode == MipmapMode::none || q == 0) return c;
  float d = lambda > 0.0f ? lambda : 0.0f;  // NaN -> 0
  d = d < float(q) ? d : float(q);
  if (s.mipmapMode == MipmapMode::nearest) {
    // ceil(d + 0.5) - 1: level fl unless fract(d) > 0.5.
    const int fl = int(d);  // d is in [0, q]: truncation is floor
    c.hi = c.lo = (d - float(fl) > 0.5f) ? fl + 1 : fl;
  } else {
    d = snapMipCoordinate(s, d);
    const int fl = int(d);
    c.hi = fl;
    c.lo = fl + 1 > q ? q : fl + 1;
    c.delta = d - float(fl);
  }
  return c;
}

/// The linear filter's coordinate along one axis: the unnormalized coordinate minus 0.5 (u - 0.5),
/// snapped to the sampler's subTexelPrecisionBits; i0 = floor of it, the fraction is what is left.
inline float linearCoord(const Sampler& s, float u) {
  return snapToBits(u - 0.5f, precisionBits(s.subTexelPrecisionBits));
}

// --- Recording the texels a lookup reads (lookup_trace.h)
// ------------------------------------------ The reference kernels take a recorder: NoRecord
// compiles to nothing; LookupRecord fills a TextureLookup from inside the filter, with the weights
// the filter multiplies by.

/// A level's texel log: read() is called for each texel with its weight within the level. The
/// kernels call it under `if constexpr (logs<Log>)`, so that the plain kernel's code is exactly
/// what it was without a log (not merely equivalent after optimisation).
struct NoTexelLog {
  void read(int, int32_t, int32_t, int32_t, float, const glm::vec4&, bool, bool = false) const {}
};
struct TexelLog {
  TextureLookup* lookup;
  int level;
  float levelWeight;  // the level's weight in the result
  glm::vec4 divisor;  // stored units -> values
  void read(int face, int32_t x, int32_t y, int32_t z, float w, const glm::vec4& stored,
            bool border, bool corner = false) const {
    TexelRead t;
    t.level = level;
    t.face = face;
    t.x = x, t.y = y, t.z = z;
    t.weight = levelWeight * w;
    t.value = stored / divisor;
    t.border = border;
    t.cornerAverage = corner;
    lookup->texels.push_back(t);
  }
};

template <class Log>
inline constexpr bool logs = !std::is_same_v<Log, NoTexelLog>;

struct NoRecord {
  void choice(const LevelChoice&, float) const {}
  NoTexelLog level(int, float, const glm::vec4&) const { return {}; }
  void result(const glm::vec4&) const {}
};
struct LookupRecord {
  TextureLookup* lookup;
  void choice(const LevelChoice& c, float lambda) const {
    lookup->lambda = lambda;
    lookup->magnified = lambda <= 0.0f;
    lookup->linear = c.filter == Filter::linear;
    lookup->levelHi = c.hi;
    lookup->levelLo = c.lo;
    lookup->levelDelta = c.delta;
  }
  TexelLog level(int l, float weight, const glm::vec4& divisor) const {
    return {lookup, l, weight, divisor};
  }
  void result(const glm::vec4& r) const { lookup->result = r; }
};

}  // namespace sampling
}  // namespace tessera::detail
