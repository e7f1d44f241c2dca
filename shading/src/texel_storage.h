// How pixel data becomes texture storage (private to the library; shared by the 2D, cube and 3D
// textures): the format a pixel layout maps to, and the conversion into four bytes or four floats
// per texel.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include <glm/vec4.hpp>

#include "tessera/shading/texture.h"

namespace tessera::detail {

/// The storage format of `channels` components of `componentBytes` each (1: UNORM8, 2: UNORM16,
/// 4: float). Throws std::invalid_argument (message prefixed by `what`) for other layouts.
inline TexelFormat texelFormatFor(const char* what, int channels, int componentBytes, bool srgb) {
  if (channels < 1 || channels > 4)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(channels) + " channels");
  if (componentBytes != 1 && componentBytes != 2 && componentBytes != 4)
    throw std::invalid_argument(std::string(what) + ": components of " +
                                std::to_string(componentBytes) + " bytes");
  if (componentBytes == 1) {
    return srgb && channels >= 3 ? TexelFormat::rgba8Srgb
           : channels == 1       ? TexelFormat::r8
           : channels == 2       ? TexelFormat::rg8
                                 : TexelFormat::rgba8;
  }
  if (componentBytes == 2) return channels == 1 ? TexelFormat::r16 : TexelFormat::rgba16;
  return channels == 1 ? TexelFormat::r32f : TexelFormat::rgba32f;
}

/// Converts n tightly packed pixels into `bytes` (componentBytes 1: RGBA8, R lowest) or `floats`
/// (UNORM16 as c / 65535, floats as they are). Missing components follow Vulkan's component
/// substitution: G and B become 0, A becomes 1.
inline void convertPixels(const void* data, size_t n, int channels, int componentBytes,
                          uint32_t* bytes, glm::vec4* floats) {
  const uint8_t* src = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) {
    if (componentBytes == 1) {
      const uint8_t* p = src + i * size_t(channels);
      uint8_t r = p[0], g = channels >= 2 ? p[1] : 0, b = channels >= 3 ? p[2] : 0;
      uint8_t a = channels == 4 ? p[3] : 255;
      bytes[i] = uint32_t(r) | uint32_t(g) << 8 | uint32_t(b) << 16 | uint32_t(a) << 24;
      continue;
    }
    float c[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    for (int ch = 0; ch < channels; ++ch) {
      const uint8_t* p = src + (i * size_t(channels) + size_t(ch)) * size_t(componentBytes);
      if (componentBytes == 2) {
        uint16_t v;
        std::memcpy(&v, p, 2);
        c[ch] = float(v) / 65535.0f;
      } else {
        std::memcpy(&c[ch], p, 4);
      }
    }
    floats[i] = glm::vec4(c[0], c[1], c[2], c[3]);
  }
}

}  // namespace tessera::detail
