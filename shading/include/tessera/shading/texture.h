// Textures: images with mip chains, in the formats the pipeline samples.
//
// Storage keeps the source precision. The byte formats (r8Unorm, rg8Unorm, rgba8Unorm, rgba8Srgb;
// format.h's isByteFormat) are stored as four bytes per texel (missing channels filled as Vulkan's
// "component substitution" says: 0 for G and B, 1 for A); every wider format (r16Unorm,
// rgba16Unorm, r16Float, rgba16Float, r32Float, rgba32Float) is stored as four floats per texel,
// which represent all of them exactly. sRGB-encoded texels are decoded to linear before filtering
// (alpha is linear), as the Vulkan spec's "Texel Input Operations" require.
//
// Mip levels follow GL's pyramid: level i is max(1, floor(size / 2^i)) on each axis, down to 1x1.
// A level can be rendered into (raster/render_to_texture.h): levelData() is its writable storage,
// and generateMipmaps() rebuilds the levels below it afterwards (glGenerateMipmap's role).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec4.hpp>

#include "tessera/shading/format.h"

namespace tessera {

/// How missing mip levels are made (only used when a texture is created without them). Every
/// filter works in linear space (sRGB decoded), builds level i + 1 from level i as stored, and
/// keeps GL's level sizes max(1, floor(n / 2)); docs/sampling.md describes them.
enum class MipFilter {
  /// The default: 2x2 average; for odd sizes the last row/column is dropped (GL's pyramid).
  box,
  /// Exact area averaging: each new texel is the mean of the old level over its exact footprint
  /// (n / m old texels per new one, partial texels weighted by their covered fraction), so odd
  /// sizes lose nothing and do not shift. Same weights as `box` on even sizes.
  area,
  /// Separable Lanczos-3 (windowed sinc, radius 3 new texels = 6 old ones for 2:1) centred on
  /// each new texel, clamp-to-edge at the borders, weights normalized to sum 1: sharper than box
  /// with less aliasing. Its negative lobes can ring: byte formats clamp to 0..1, float formats
  /// keep the values.
  lanczos3,
};

/// One mip level's placement in the texture's storage.
struct MipLevel {
  int32_t width = 0, height = 0;
  size_t offset = 0;  // in texels
};

/// A 2D texture with its mip chain.
class Texture2D {
 public:
  Texture2D() = default;

  /// Creates a texture from tightly packed texel rows (row 0 first, which becomes t = 0), read as
  /// the GPU formats R, RG, RGB, RGBA: `channels` 1..4 of `componentBytes` 1 (u8), 2 (u16 UNORM)
  /// or 4 (f32) each, missing components substituted as Vulkan and GL do (G = B = 0, A = 1: an
  /// R8 texel r reads (r, 0, 0, 1)). `srgb` marks 8-bit colour data as sRGB-encoded. Builds the
  /// full mip chain with `mipFilter` when `mipmaps` is true.
  /// Throws std::invalid_argument for sizes outside 1..16384 or a mismatched channel layout.
  static Texture2D fromPixels(int32_t width, int32_t height, int channels, int componentBytes,
                              const void* data, bool srgb, bool mipmaps = true,
                              MipFilter mipFilter = MipFilter::box);
  /// A texture from explicitly given levels (e.g. a pre-filtered chain), linear float RGBA per
  /// texel (byte formats are quantized, sRGB-encoded for rgba8Srgb): level i must be
  /// max(1, floor(w0 / 2^i)) x max(1, floor(h0 / 2^i)).
  static Texture2D fromLevels(Format format, const std::vector<std::vector<glm::vec4>>& levels,
                              int32_t width, int32_t height);
  /// Creates a texture from the decoded pixels of an image file, read by the file's colour model
  /// rather than as GPU formats: one channel is grey, (g, g, g, 1), and two are grey and alpha,
  /// (g, g, g, a), as PNG, TIFF and every other image format define them; three and four are RGB
  /// and RGBA. This is the one rule for every image file tessera reads (load(), glTF images, cube
  /// faces, environment maps): a grey image looks grey as a colour, and a grey height, roughness
  /// or occlusion map has its value in R (and in G and B) for a shader to read. Otherwise as
  /// fromPixels.
  static Texture2D fromImage(int32_t width, int32_t height, int channels, int componentBytes,
                             const void* data, bool srgb, bool mipmaps = true,
                             MipFilter mipFilter = MipFilter::box);
  /// Loads an image file through OpenImageIO (PNG, JPEG, HDR, EXR, TIFF, ...), alpha kept straight,
  /// channels as fromImage reads them. 8-bit files become rgba8Unorm (or rgba8Srgb when
  /// `srgb`), 16-bit files rgba16Unorm, float files rgba32Float. sRGB applies to 8-bit data only
  /// (GPUs have no 16-bit or float sRGB formats): `srgb` is ignored for wider files. Throws
  /// std::runtime_error naming the file. (For another mip filter, call generateMipmaps(filter) on
  /// the result.)
  static Texture2D load(const std::string& path, bool srgb, bool mipmaps = true);

  /// A texture whose texels are all zero, with the components the format lacks substituted (an
  /// r8Unorm or r32Float texel reads (0, 0, 0, 1)), and the full mip chain when `mipmaps`: storage
  /// to render into, as glTexStorage2D or vkCreateImage make. Throws std::invalid_argument for
  /// sizes outside 1..16384.
  static Texture2D create(Format format, int32_t width, int32_t height, bool mipmaps = true);

  /// Replaces levels 1.. by a new chain computed from level 0 with `filter`. A texture that already
  /// has its full chain keeps its storage (pointers from levelData() stay valid); one with fewer
  /// levels is laid out anew with the full chain.
  void generateMipmaps(MipFilter filter = MipFilter::box);

  /// The writable storage of one level, as bytes() and floats() lay it out: width(level) texels
  /// per row, tightly packed, row 0 (t = 0) first; packed RGBA8 (uint32_t, R lowest) for byte
  /// formats, glm::vec4 otherwise. Writing it changes that level only (generateMipmaps() rebuilds
  /// the others from level 0). Valid until the texture is destroyed or assigned to, or
  /// generateMipmaps() lays out a chain that was not full. Throws std::invalid_argument for a
  /// level outside 0..levels() - 1.
  void* levelData(int level);

  Format format() const { return format_; }
  int32_t width(int level = 0) const { return levels_[size_t(level)].width; }
  int32_t height(int level = 0) const { return levels_[size_t(level)].height; }
  int levels() const { return int(levels_.size()); }
  const MipLevel& level(int i) const { return levels_[size_t(i)]; }
  bool empty() const { return levels_.empty(); }
  bool srgb() const { return format_ == Format::rgba8Srgb; }
  /// Level 0 is a power of two on both axes (then every level is).
  bool isPowerOfTwo() const {
    const int32_t w = width(), h = height();
    return (w & (w - 1)) == 0 && (h & (h - 1)) == 0;
  }

  /// Texel (x, y) of a level, decoded to linear float RGBA.
  glm::vec4 texel(int level, int32_t x, int32_t y) const;

  // Raw storage (for the samplers).
  const uint32_t* bytes() const { return bytes_.data(); }  // byte formats: RGBA8 packed, R lowest
  const glm::vec4* floats() const { return floats_.data(); }

 private:
  Format format_ = Format::rgba8Unorm;
  std::vector<MipLevel> levels_;
  std::vector<uint32_t> bytes_;
  std::vector<glm::vec4> floats_;
  // fromPixels (imageFile false) and fromImage (true): texel_storage.h's ChannelRule.
  static Texture2D fromChannels(int32_t width, int32_t height, int channels, int componentBytes,
                                const void* data, bool srgb, bool mipmaps, MipFilter mipFilter,
                                bool imageFile);
  void layoutLevels(int32_t width, int32_t height, bool mipmaps);
  void storeLinear(size_t index, const glm::vec4& linear);
  void separableLevel(int level, MipFilter filter);
};

/// Number of levels in a full mip chain of a w x h image.
int fullMipCount(int32_t width, int32_t height);

}  // namespace tessera
