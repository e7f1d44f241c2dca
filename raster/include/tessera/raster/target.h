// Render targets: the images the output merger writes.
//
// Storage is row-major with row 0 the top row of the picture, in both conventions (the pipeline
// maps GL's bottom-up window rows onto it). Colour formats follow Vulkan's:
//   rgba8Unorm   8 bits per channel, c / 255
//   rgba8Srgb    8 bits per channel, sRGB-encoded RGB (encoded on write, decoded for blending),
//                linear alpha
//   rgba16Float  IEEE half floats
//   rgba32Float  IEEE floats
// Depth is D32F.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/type_precision.hpp>
#include <glm/vec4.hpp>

namespace tessera {

enum class Format { rgba8Unorm, rgba8Srgb, rgba16Float, rgba32Float };

/// Bytes per pixel of a colour format.
constexpr size_t bytesPerPixel(Format f) {
  return f == Format::rgba32Float ? 16 : f == Format::rgba16Float ? 8 : 4;
}
const char* formatName(Format f);

/// Largest width or height of a target (Vulkan's maxFramebufferWidth on most desktop GPUs).
inline constexpr int32_t kMaxTargetSize = 16384;

class ColorTarget {
 public:
  ColorTarget() = default;
  /// Throws std::invalid_argument for sizes outside 1..kMaxTargetSize and std::bad_alloc when
  /// memory runs out.
  ColorTarget(int32_t width, int32_t height, Format format);

  int32_t width() const { return width_; }
  int32_t height() const { return height_; }
  Format format() const { return format_; }
  size_t rowPitch() const { return size_t(width_) * bytesPerPixel(format_); }
  uint8_t* data() { return data_.data(); }
  const uint8_t* data() const { return data_.data(); }
  size_t sizeBytes() const { return data_.size(); }
  uint8_t* row(int32_t y) { return data_.data() + size_t(y) * rowPitch(); }
  const uint8_t* row(int32_t y) const { return data_.data() + size_t(y) * rowPitch(); }

  /// Fills every pixel with `value` converted to the format (sRGB-encoded for rgba8Srgb).
  void clear(glm::vec4 value);
  /// The pixel at output-image coordinates (0, 0 = top-left) as stored, converted to float
  /// (rgba8Srgb is returned decoded to linear).
  glm::vec4 read(int32_t x, int32_t y) const;
  /// The raw 8-bit channels of an 8-bit format's pixel.
  glm::u8vec4 read8(int32_t x, int32_t y) const;

 private:
  int32_t width_ = 0, height_ = 0;
  Format format_ = Format::rgba8Unorm;
  std::vector<uint8_t> data_;
};

class DepthTarget {
 public:
  DepthTarget() = default;
  DepthTarget(int32_t width, int32_t height);
  int32_t width() const { return width_; }
  int32_t height() const { return height_; }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  float* row(int32_t y) { return data_.data() + size_t(y) * size_t(width_); }
  float read(int32_t x, int32_t y) const { return data_[size_t(y) * size_t(width_) + size_t(x)]; }
  void clear(float depth);

 private:
  int32_t width_ = 0, height_ = 0;
  std::vector<float> data_;
};

/// The attachments a draw writes. Either may be null (no colour: depth-only pass).
struct Framebuffer {
  ColorTarget* color = nullptr;
  DepthTarget* depth = nullptr;
};

/// Writes a colour target through OpenImageIO; the format follows the extension (.png, .exr, .hdr,
/// .tif, ...). 8-bit targets are written as 8-bit data to 8-bit formats (PNG) and as floats c / 255
/// to float formats (EXR, HDR); float targets as float (half for rgba16Float); writing a float
/// target to an 8-bit file clamps and rounds (no sRGB encoding: use the rgba8Srgb format for
/// that). HDR files hold RGB only: alpha is dropped. Writes to a temporary file and renames it, so
/// a failure never leaves a partial file. Throws std::runtime_error naming the path on failure.
void writeImage(const ColorTarget& target, const std::string& path);

}  // namespace tessera
