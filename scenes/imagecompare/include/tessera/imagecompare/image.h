// The images the comparison kit compares: plain float pixels, whatever file or buffer they came
// from, and their files (PNG, Radiance HDR, OpenEXR and whatever else OpenImageIO reads).
//
// Pixels are floats, row-major, row 0 the top row of the picture, channels interleaved. An 8-bit
// source (an 8-bit file, or uint8 data) keeps its code values as c / 255 and says so (eightBit),
// so that a comparison can count its tolerance in 1/255 steps and recover the codes exactly
// (round(v * 255) == c for every c). Nothing is converted: no sRGB decoding, no premultiplication
// of alpha; a pixel is compared as it is stored.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace tessera {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  /// width * height * channels values; pixel (x, y) channel c at (y * width + x) * channels + c.
  std::vector<float> pixels;
  /// The values are 8-bit code values / 255 (an 8-bit file, or fromUint8).
  bool eightBit = false;

  float at(int x, int y, int c) const {
    return pixels[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)];
  }
  float& at(int x, int y, int c) {
    return pixels[(size_t(y) * size_t(width) + size_t(x)) * size_t(channels) + size_t(c)];
  }

  /// An image of `height` rows of `width` pixels of `channels` floats each, copied from `data`,
  /// row 0 the top row. `rowStride` is the distance between rows in floats (0: width * channels).
  /// Throws std::invalid_argument for a size or channel count below 1, or null data.
  static Image fromFloat(int width, int height, int channels, const float* data,
                         size_t rowStride = 0);
  /// The same from 8-bit code values: each becomes c / 255 and the image is eightBit.
  /// `rowStride` is in bytes (0: width * channels).
  static Image fromUint8(int width, int height, int channels, const uint8_t* data,
                         size_t rowStride = 0);
};

/// The image with its rows in the opposite order: glReadPixels and OpenGL textures give the
/// bottom row first, and the kit's coordinates count from the top-left.
Image flipVertical(const Image& image);

/// Reads the image file `path` (its first subimage). 8-bit files give eightBit images; 16-bit
/// files give c / 65535 and float files their floats, unchanged. Every channel is kept.
/// Throws std::runtime_error naming the file and the problem: no such file, a directory, not an
/// image OpenImageIO can read, a read error.
Image loadImage(const std::string& path);

/// Writes `image` to `path`, the format chosen by the extension: .png as 8 bits per channel
/// (float values clamped to 0..1 and rounded to the nearest code), .exr as 32-bit float, .hdr as
/// RGB float (alpha dropped; a one-channel image is written as grey, a two-channel one refused),
/// other extensions as OpenImageIO writes them (8-bit images as 8-bit, float images as float
/// where the format holds it). Alpha is written straight, as stored. The file is written under a
/// temporary name beside `path` and renamed into place, so a failure leaves no partial file.
/// Throws std::runtime_error naming the file and the problem.
void saveImage(const Image& image, const std::string& path);

}  // namespace tessera
