// Decoding of encoded images (PNG, JPEG, Radiance HDR, OpenEXR, and whatever else the system's
// OpenImageIO reads) from memory into tessera::scene::Image. The glTF loader uses it; it is public
// so that tools can decode environment maps and textures the same way.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "tessera/scenes/scene.h"

namespace tessera::scene {

/// What went wrong decoding an image; the message names the problem only (the caller adds the file
/// and the element).
class ImageDecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The format the bytes start with ("png", "jpg", "hdr", "exr", "bmp", "gif", "tif", "webp",
/// "ktx2", "dds"), or "" when their magic is not one of those.
std::string sniffImageFormat(const uint8_t* bytes, size_t size);

/// Decodes `bytes`. The format comes from the bytes' magic; `formatHint` (a MIME type such as
/// "image/png", or a file name / extension) is used only when the magic is unknown.
/// 8-bit images give Type::u8, 16-bit Type::u16, half/float and every other type Type::f32;
/// at most 4 channels are kept (the first four), alpha stays straight (unassociated). Row 0 is the
/// top row. The header's size is checked against `maxPixels` (width * height) before any pixel is
/// read or any pixel memory is allocated; `onHeader`, when given, is then called with
/// width * height and may throw to refuse the image (the loader's budget over all images).
/// Throws ImageDecodeError (or whatever `onHeader` throws).
Image decodeImage(const uint8_t* bytes, size_t size, const std::string& formatHint,
                  size_t maxPixels, const std::function<void(size_t pixels)>& onHeader = {});

}  // namespace tessera::scene
