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

/// What missing components become. `gpu`: texel data in a GPU format (R, RG, RGB, RGBA), with
/// Vulkan's and GL's substitution (G = B = 0, A = 1). `image`: the pixels of an image file, by the
/// file's colour model (one channel is grey, (g, g, g, 1); two are grey and alpha, (g, g, g, a)).
enum class ChannelRule { gpu, image };

/// The storage format of `channels` components of `componentBytes` each (1: UNORM8, 2: UNORM16,
/// 4: float). Throws std::invalid_argument (message prefixed by `what`) for other layouts.
inline Format storageFormatFor(const char* what, int channels, int componentBytes, bool srgb,
                               ChannelRule rule = ChannelRule::gpu) {
  if (channels < 1 || channels > 4)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(channels) + " channels");
  if (componentBytes != 1 && componentBytes != 2 && componentBytes != 4)
    throw std::invalid_argument(std::string(what) + ": components of " +
                                std::to_string(componentBytes) + " bytes");
  if (rule == ChannelRule::image) channels = 4;  // grey (and alpha) is stored as RGBA
  if (componentBytes == 1) {
    return srgb && channels >= 3 ? Format::rgba8Srgb
           : channels == 1       ? Format::r8Unorm
           : channels == 2       ? Format::rg8Unorm
                                 : Format::rgba8Unorm;
  }
  if (componentBytes == 2) return channels == 1 ? Format::r16Unorm : Format::rgba16Unorm;
  return channels == 1 ? Format::r32Float : Format::rgba32Float;
}

/// Converts n tightly packed pixels into `bytes` (componentBytes 1: RGBA8, R lowest) or `floats`
/// (UNORM16 as c / 65535, floats as they are), missing components as `rule` says.
inline void convertPixels(const void* data, size_t n, int channels, int componentBytes,
                          uint32_t* bytes, glm::vec4* floats, ChannelRule rule = ChannelRule::gpu) {
  // Which source channel feeds R, G, B, A (-1: the substituted constant, 0 for RGB, 1 for A).
  int from[4] = {0, channels >= 2 ? 1 : -1, channels >= 3 ? 2 : -1, channels == 4 ? 3 : -1};
  if (rule == ChannelRule::image && channels <= 2) {
    from[1] = from[2] = 0;
    from[3] = channels == 2 ? 1 : -1;
  }
  const uint8_t* src = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < n; ++i) {
    if (componentBytes == 1) {
      const uint8_t* p = src + i * size_t(channels);
      uint32_t v = 0;
      for (int c = 0; c < 4; ++c)
        v |= uint32_t(from[c] >= 0 ? p[from[c]] : (c == 3 ? 255 : 0)) << (8 * c);
      bytes[i] = v;
      continue;
    }
    float c[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    for (int k = 0; k < 4; ++k) {
      if (from[k] < 0) continue;
      const uint8_t* p = src + (i * size_t(channels) + size_t(from[k])) * size_t(componentBytes);
      if (componentBytes == 2) {
        uint16_t v;
        std::memcpy(&v, p, 2);
        c[k] = float(v) / 65535.0f;
      } else {
        std::memcpy(&c[k], p, 4);
      }
    }
    floats[i] = glm::vec4(c[0], c[1], c[2], c[3]);
  }
}

}  // namespace tessera::detail
