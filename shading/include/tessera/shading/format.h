// Image formats: the one format type of render targets (raster/target.h) and textures
// (texture.h, texture_cube.h, texture3d.h).
//
// Names follow Vulkan's VkFormat without the VK_FORMAT_ prefix and the channel widths spelled
// once (VK_FORMAT_R8G8B8A8_UNORM is rgba8Unorm, VK_FORMAT_R16_SFLOAT is r16Float):
//   r8Unorm, rg8Unorm, rgba8Unorm   8-bit UNORM, c / 255
//   rgba8Srgb                        8-bit, sRGB-encoded RGB, linear alpha
//   r16Unorm, rgba16Unorm            16-bit UNORM, c / 65535
//   r16Float, rgba16Float            IEEE half floats
//   r32Float, rgba32Float            IEEE floats
// A format says what the texels mean. Where they live differs: a ColorTarget stores each format
// tightly packed (bytesPerPixel), a texture stores the byte formats as four bytes per texel and
// every wider one as four floats (isByteFormat). The two layouts coincide for rgba8Unorm,
// rgba8Srgb and rgba32Float, which is what rendering into a texture needs
// (raster/render_to_texture.h).
#pragma once

#include <cstddef>

namespace tessera {

enum class Format {
  r8Unorm,
  rg8Unorm,
  rgba8Unorm,
  rgba8Srgb,
  r16Unorm,
  rgba16Unorm,
  r16Float,
  rgba16Float,
  r32Float,
  rgba32Float,
};

/// The enumerator's name ("rgba8Unorm", ...); "?" for a value outside the enumeration.
const char* formatName(Format f);

/// Bytes of one pixel of the format tightly packed, as a ColorTarget stores it (Vulkan's texel
/// block size): 1 for r8Unorm, 16 for rgba32Float.
constexpr size_t bytesPerPixel(Format f) {
  switch (f) {
    case Format::r8Unorm:
      return 1;
    case Format::rg8Unorm:
    case Format::r16Unorm:
    case Format::r16Float:
      return 2;
    case Format::rgba8Unorm:
    case Format::rgba8Srgb:
    case Format::r32Float:
      return 4;
    case Format::rgba16Unorm:
    case Format::rgba16Float:
      return 8;
    case Format::rgba32Float:
      return 16;
  }
  return 0;
}

/// The formats a texture stores as four bytes per texel (packed RGBA8, R in the lowest byte, the
/// missing channels substituted); every other format is stored as four floats per texel.
constexpr bool isByteFormat(Format f) {
  return f == Format::r8Unorm || f == Format::rg8Unorm || f == Format::rgba8Unorm ||
         f == Format::rgba8Srgb;
}

/// The formats a ColorTarget can have (the output merger's conversions): rgba8Unorm, rgba8Srgb,
/// rgba16Float and rgba32Float.
constexpr bool isRenderable(Format f) {
  return f == Format::rgba8Unorm || f == Format::rgba8Srgb || f == Format::rgba16Float ||
         f == Format::rgba32Float;
}

/// The format has an alpha channel (the others read A = 1, Vulkan's component substitution).
constexpr bool hasAlpha(Format f) {
  return f == Format::rgba8Unorm || f == Format::rgba8Srgb || f == Format::rgba16Unorm ||
         f == Format::rgba16Float || f == Format::rgba32Float;
}

}  // namespace tessera
