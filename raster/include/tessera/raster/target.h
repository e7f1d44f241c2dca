// Render targets: the images the output merger writes.
//
// Storage is row-major with row 0 the top row of the picture, in both conventions (the pipeline
// maps GL's bottom-up window rows onto it), each pixel tightly packed (bytesPerPixel). The colour
// formats are the renderable ones of format.h (isRenderable), Vulkan's:
//   rgba8Unorm   8 bits per channel, c / 255
//   rgba8Srgb    8 bits per channel, sRGB-encoded RGB (encoded on write, decoded for blending),
//                linear alpha
//   rgba16Float  IEEE half floats
//   rgba32Float  IEEE floats
// Depth is D32F.
//
// A ColorTarget either owns its pixels or views memory it does not own (ColorTarget::view; a
// texture level is viewed through render_to_texture.h). The pipeline, clear(), read() and
// writeImage() reach the pixels through data(), row() and rowPitch() only, so both behave alike.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/gtc/type_precision.hpp>
#include <glm/vec4.hpp>

#include "tessera/shading/format.h"

namespace tessera {

/// Largest width or height of a target (Vulkan's maxFramebufferWidth on most desktop GPUs).
inline constexpr int32_t kMaxTargetSize = 16384;

class ColorTarget {
 public:
  ColorTarget() = default;
  /// A target that owns its pixels, all bytes zero. Throws std::invalid_argument for sizes outside
  /// 1..kMaxTargetSize or a format that is not renderable, and std::bad_alloc when memory runs out.
  ColorTarget(int32_t width, int32_t height, Format format);
  /// A target that views `pixels` instead of owning memory: `height` rows of `width` pixels of
  /// `format`, tightly packed (row pitch width * bytesPerPixel), row 0 the top of the picture,
  /// aligned to 4 bytes. Nothing is copied: draws and clear() write `pixels` directly, which must
  /// stay valid and unmoved while the view is used (copies of a view view the same pixels).
  /// Throws std::invalid_argument as the owning constructor does, and for null or misaligned
  /// `pixels`.
  static ColorTarget view(void* pixels, int32_t width, int32_t height, Format format);

  // An owning target's copy owns a copy of the pixels; a view's copy views the same pixels.
  ColorTarget(const ColorTarget& other);
  ColorTarget(ColorTarget&& other) noexcept;
  ColorTarget& operator=(const ColorTarget& other);
  ColorTarget& operator=(ColorTarget&& other) noexcept;
  ~ColorTarget() = default;

  int32_t width() const { return width_; }
  int32_t height() const { return height_; }
  Format format() const { return format_; }
  /// False for a view.
  bool ownsPixels() const { return !storage_.empty(); }
  size_t rowPitch() const { return size_t(width_) * bytesPerPixel(format_); }
  uint8_t* data() { return data_; }
  const uint8_t* data() const { return data_; }
  /// The bytes data() points at: height * rowPitch for a view; an owning target has a little
  /// padding after its last row.
  size_t sizeBytes() const { return size_; }
  uint8_t* row(int32_t y) { return data_ + size_t(y) * rowPitch(); }
  const uint8_t* row(int32_t y) const { return data_ + size_t(y) * rowPitch(); }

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
  uint8_t* data_ = nullptr;  // storage_.data(), or the viewed pixels
  size_t size_ = 0;
  std::vector<uint8_t> storage_;  // empty for a view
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

class RenderPass;

/// The attachments a draw writes. Either may be null (no colour: depth-only pass).
struct Framebuffer {
  ColorTarget* color = nullptr;
  DepthTarget* depth = nullptr;
  /// When set, draws on this framebuffer are recorded into the pass (render_pass.h) and done, for
  /// all of them at once, when it ends; null: each draw is done before draw() returns.
  RenderPass* pass = nullptr;
};

/// Writes a colour target through OpenImageIO; the format follows the extension (.png, .exr, .hdr,
/// .tif, ...). 8-bit targets are written as 8-bit data to 8-bit formats (PNG) and as floats c / 255
/// to float formats (EXR, HDR); float targets as float (half for rgba16Float); writing a float
/// target to an 8-bit file clamps and rounds (no sRGB encoding: use the rgba8Srgb format for
/// that). HDR files hold RGB only: alpha is dropped. Writes to a temporary file and renames it, so
/// a failure never leaves a partial file. Throws std::runtime_error naming the path on failure.
void writeImage(const ColorTarget& target, const std::string& path);

}  // namespace tessera
