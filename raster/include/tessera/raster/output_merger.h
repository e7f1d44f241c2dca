// The output merger: depth test, blending, colour write mask and format conversion.
//
// Everything here works on a quad's four lanes (templates on the lane type), so the functions are
// the same for the SIMD and scalar paths and can be called directly in tests.
//
// Blending follows Vulkan's "Blend Operations": for UNORM targets (rgba8Unorm, rgba8Srgb) the
// source colour, the constant and the destination are clamped to [0, 1] before blending, and for
// rgba8Srgb the destination is decoded to linear first and the result encoded again. For float
// targets nothing is clamped.
#pragma once

#include <cstdint>
#include <cstring>

#include <glm/vec4.hpp>

#include "tessera/raster/state.h"
#include "tessera/raster/target.h"
#include "tessera/shading/color.h"
#include "tessera/shading/glsl.h"

namespace tessera {

/// Depth comparison: true in lanes where the fragment passes.
template <class T>
inline qbool_for<T> depthCompare(CompareOp op, T fragment, T stored) {
  using B = qbool_for<T>;
  switch (op) {
    case CompareOp::never:
      return B(false);
    case CompareOp::less:
      return fragment < stored;
    case CompareOp::equal:
      return fragment == stored;
    case CompareOp::lessOrEqual:
      return fragment <= stored;
    case CompareOp::greater:
      return fragment > stored;
    case CompareOp::notEqual:
      return fragment != stored;
    case CompareOp::greaterOrEqual:
      return fragment >= stored;
    case CompareOp::always:
      return B(true);
  }
  return B(false);
}

namespace detail {

template <class T>
inline glm::vec<4, T> blendFactor(BlendFactor f, const glm::vec<4, T>& s, const glm::vec<4, T>& d,
                                  const glm::vec<4, T>& c) {
  using V = glm::vec<4, T>;
  const T one(1.0f);
  switch (f) {
    case BlendFactor::zero:
      return V(T(0.0f));
    case BlendFactor::one:
      return V(one);
    case BlendFactor::srcColor:
      return s;
    case BlendFactor::oneMinusSrcColor:
      return V(one - s.x, one - s.y, one - s.z, one - s.w);
    case BlendFactor::dstColor:
      return d;
    case BlendFactor::oneMinusDstColor:
      return V(one - d.x, one - d.y, one - d.z, one - d.w);
    case BlendFactor::srcAlpha:
      return V(s.w);
    case BlendFactor::oneMinusSrcAlpha:
      return V(one - s.w);
    case BlendFactor::dstAlpha:
      return V(d.w);
    case BlendFactor::oneMinusDstAlpha:
      return V(one - d.w);
    case BlendFactor::constantColor:
      return c;
    case BlendFactor::oneMinusConstantColor:
      return V(one - c.x, one - c.y, one - c.z, one - c.w);
    case BlendFactor::constantAlpha:
      return V(c.w);
    case BlendFactor::oneMinusConstantAlpha:
      return V(one - c.w);
    case BlendFactor::srcAlphaSaturate: {
      T f3 = min(s.w, one - d.w);
      return V(f3, f3, f3, one);
    }
  }
  return V(T(0.0f));
}

template <class T>
inline T blendOp(BlendOp op, T s, T sf, T d, T df) {
  switch (op) {
    case BlendOp::add:
      return s * sf + d * df;
    case BlendOp::subtract:
      return s * sf - d * df;
    case BlendOp::reverseSubtract:
      return d * df - s * sf;
    case BlendOp::min:
      return min(s, d);
    case BlendOp::max:
      return max(s, d);
  }
  return s;
}

}  // namespace detail

/// Blends source colour `s` over destination `d` (both linear) as the blend state says.
/// `unorm` clamps inputs to [0, 1] as fixed-point targets require.
template <class T>
inline glm::vec<4, T> blend(const BlendState& b, glm::vec<4, T> s, glm::vec<4, T> d, bool unorm) {
  glm::vec<4, T> c(T(b.constant.x), T(b.constant.y), T(b.constant.z), T(b.constant.w));
  if (unorm) {
    s = clamp(s, T(0.0f), T(1.0f));
    d = clamp(d, T(0.0f), T(1.0f));
    c = clamp(c, T(0.0f), T(1.0f));
  }
  glm::vec<4, T> sfc = detail::blendFactor(b.srcColorFactor, s, d, c);
  glm::vec<4, T> dfc = detail::blendFactor(b.dstColorFactor, s, d, c);
  glm::vec<4, T> sfa = detail::blendFactor(b.srcAlphaFactor, s, d, c);
  glm::vec<4, T> dfa = detail::blendFactor(b.dstAlphaFactor, s, d, c);
  glm::vec<4, T> r;
  r.x = detail::blendOp(b.colorOp, s.x, sfc.x, d.x, dfc.x);
  r.y = detail::blendOp(b.colorOp, s.y, sfc.y, d.y, dfc.y);
  r.z = detail::blendOp(b.colorOp, s.z, sfc.z, d.z, dfc.z);
  r.w = detail::blendOp(b.alphaOp, s.w, sfa.w, d.w, dfa.w);
  return r;
}

/// Decodes one stored pixel to linear float.
inline glm::vec4 decodePixel(Format f, const uint8_t* p) {
  switch (f) {
    case Format::rgba8Unorm:
      return {unorm8ToFloat(p[0]), unorm8ToFloat(p[1]), unorm8ToFloat(p[2]), unorm8ToFloat(p[3])};
    case Format::rgba8Srgb:
      return {srgb8ToLinear(p[0]), srgb8ToLinear(p[1]), srgb8ToLinear(p[2]), unorm8ToFloat(p[3])};
    case Format::rgba16Float: {
      uint16_t h[4];
      std::memcpy(h, p, 8);
      return {halfToFloat(h[0]), halfToFloat(h[1]), halfToFloat(h[2]), halfToFloat(h[3])};
    }
    case Format::rgba32Float: {
      glm::vec4 v;
      std::memcpy(&v, p, 16);
      return v;
    }
    default:  // not renderable: no ColorTarget has these formats
      break;
  }
  return glm::vec4(0.0f);
}

/// Encodes one linear float pixel into the format, writing only the channels in `writeMask`.
inline void encodePixel(Format f, const glm::vec4& c, uint8_t writeMask, uint8_t* p) {
  switch (f) {
    case Format::rgba8Unorm:
    case Format::rgba8Srgb: {
      bool srgb = f == Format::rgba8Srgb;
      for (int i = 0; i < 4; ++i) {
        if (!(writeMask & (1u << i))) continue;
        p[i] = (srgb && i < 3) ? linearToSrgb8(c[i]) : floatToUnorm8(c[i]);
      }
      break;
    }
    case Format::rgba16Float:
      for (int i = 0; i < 4; ++i) {
        if (!(writeMask & (1u << i))) continue;
        uint16_t h = floatToHalf(c[i]);
        std::memcpy(p + 2 * i, &h, 2);
      }
      break;
    case Format::rgba32Float:
      for (int i = 0; i < 4; ++i) {
        if (!(writeMask & (1u << i))) continue;
        std::memcpy(p + 4 * i, &c[i], 4);
      }
      break;
    default:  // not renderable: no ColorTarget has these formats
      break;
  }
}

/// Writes the covered lanes (bit i of `mask` = lane i) of a quad's colours. `px[i]` points at lane
/// i's pixel. Blends with what is stored when blending is enabled.
template <class T>
inline void mergeColor(Format f, const BlendState& b, const glm::vec<4, T>& color, unsigned mask,
                       uint8_t* const px[4]) {
  const bool unorm = f == Format::rgba8Unorm || f == Format::rgba8Srgb;
  glm::vec<4, T> out = color;
  if (b.enable) {
    alignas(16) float d[4][4];  // [channel][lane]
    for (int lane = 0; lane < 4; ++lane) {
      glm::vec4 v = (mask >> lane) & 1u ? decodePixel(f, px[lane]) : glm::vec4(0.0f);
      for (int ch = 0; ch < 4; ++ch) d[ch][lane] = v[ch];
    }
    glm::vec<4, T> dst(T::load(d[0]), T::load(d[1]), T::load(d[2]), T::load(d[3]));
    out = blend(b, color, dst, unorm);
  }
  alignas(16) float o[4][4];
  out.x.store(o[0]);
  out.y.store(o[1]);
  out.z.store(o[2]);
  out.w.store(o[3]);
  for (int lane = 0; lane < 4; ++lane) {
    if (!((mask >> lane) & 1u)) continue;
    encodePixel(f, glm::vec4(o[0][lane], o[1][lane], o[2][lane], o[3][lane]), b.writeMask,
                px[lane]);
  }
}

}  // namespace tessera
