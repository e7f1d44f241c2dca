#include "tessera/raster/target.h"

#include <OpenImageIO/imageio.h>

#include <unistd.h>
#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

#include "tessera/raster/output_merger.h"
#include "tessera/raster/threading.h"

namespace tessera {

namespace {
// Quad loads may read one pixel past a row's end (odd widths); the padding keeps the last row's
// read inside the allocation.
constexpr size_t kPaddingBytes = 64;

void checkSize(int32_t w, int32_t h, const char* what) {
  if (w < 1 || h < 1 || w > kMaxTargetSize || h > kMaxTargetSize) {
    throw std::invalid_argument(std::string(what) + " size " + std::to_string(w) + "x" +
                                std::to_string(h) + " is outside 1x1 .. " +
                                std::to_string(kMaxTargetSize) + "x" +
                                std::to_string(kMaxTargetSize));
  }
}

void checkFormat(Format f, const char* what) {
  if (!isRenderable(f)) {
    throw std::invalid_argument(std::string(what) + ": format " + formatName(f) +
                                " is not renderable (rgba8Unorm, rgba8Srgb, rgba16Float and "
                                "rgba32Float are)");
  }
}
}  // namespace

ColorTarget::ColorTarget(int32_t width, int32_t height, Format format)
    : width_(width), height_(height), format_(format) {
  checkSize(width, height, "colour target");
  checkFormat(format, "colour target");
  storage_.assign(size_t(width) * size_t(height) * bytesPerPixel(format) + kPaddingBytes, 0);
  data_ = storage_.data();
  size_ = storage_.size();
}

ColorTarget ColorTarget::view(void* pixels, int32_t width, int32_t height, Format format) {
  checkSize(width, height, "colour target view");
  checkFormat(format, "colour target view");
  // The output merger stores RGBA8 pixels as 32-bit words.
  if (!pixels || reinterpret_cast<uintptr_t>(pixels) % 4 != 0)
    throw std::invalid_argument("colour target view: pixels are null or not 4-byte aligned");
  ColorTarget t;
  t.width_ = width;
  t.height_ = height;
  t.format_ = format;
  t.data_ = static_cast<uint8_t*>(pixels);
  t.size_ = size_t(width) * size_t(height) * bytesPerPixel(format);
  return t;
}

ColorTarget::ColorTarget(const ColorTarget& o)
    : width_(o.width_),
      height_(o.height_),
      format_(o.format_),
      data_(o.data_),
      size_(o.size_),
      storage_(o.storage_) {
  if (ownsPixels()) data_ = storage_.data();
}

ColorTarget::ColorTarget(ColorTarget&& o) noexcept
    : width_(o.width_),
      height_(o.height_),
      format_(o.format_),
      data_(o.data_),
      size_(o.size_),
      storage_(std::move(o.storage_)) {
  // A moved vector keeps its buffer, so data_ still points into storage_.
  o.width_ = o.height_ = 0;
  o.data_ = nullptr;
  o.size_ = 0;
}

ColorTarget& ColorTarget::operator=(const ColorTarget& o) {
  if (this != &o) *this = ColorTarget(o);
  return *this;
}

ColorTarget& ColorTarget::operator=(ColorTarget&& o) noexcept {
  if (this == &o) return *this;
  width_ = o.width_;
  height_ = o.height_;
  format_ = o.format_;
  data_ = o.data_;
  size_ = o.size_;
  storage_ = std::move(o.storage_);
  o.width_ = o.height_ = 0;
  o.data_ = nullptr;
  o.size_ = 0;
  o.storage_.clear();
  return *this;
}

namespace {
// Fills rows in parallel bands: a 1080p clear is 8 MB of stores, too much for one core to do
// while the others wait.
template <class Word>
void fillParallel(Word* d, size_t n, const Word* pattern, size_t patternWords) {
  constexpr size_t kBand = size_t(1) << 16;  // words per task
  const size_t bands = (n + kBand - 1) / kBand;
  parallelFor(bands, [&](size_t b) {
    size_t begin = b * kBand, end = std::min(n, begin + kBand);
    if (patternWords == 1) {
      std::fill(d + begin, d + end, pattern[0]);
    } else {
      for (size_t i = begin; i < end; ++i) d[i] = pattern[i % patternWords];
    }
  });
}
}  // namespace

void ColorTarget::clear(glm::vec4 value) {
  uint8_t px[16];
  encodePixel(format_, value, RGBA, px);
  const size_t bpp = bytesPerPixel(format_);
  const size_t bytes = size_t(width_) * size_t(height_) * bpp;
  // Every renderable format's pixel size is 4, 8 or 16 bytes, so the pixels are a whole number of
  // 4-byte words and the pattern repeats every 1, 2 or 4 of them. 8-byte words where they fit
  // (an owning target's storage, an even number of 4-byte pixels); a view of a texture level is
  // only aligned to its 4-byte texels.
  if (reinterpret_cast<uintptr_t>(data_) % 8 == 0 && bytes % 8 == 0) {
    uint64_t pattern[2];
    if (bpp == 4) {
      std::memcpy(&pattern[0], px, 4);
      std::memcpy(reinterpret_cast<uint8_t*>(&pattern[0]) + 4, px, 4);
    } else {
      std::memcpy(pattern, px, bpp);
      if (bpp == 8) pattern[1] = pattern[0];
    }
    fillParallel(reinterpret_cast<uint64_t*>(data_), bytes / 8, pattern, bpp == 16 ? 2 : 1);
  } else {
    uint32_t pattern[4];
    std::memcpy(pattern, px, bpp);
    fillParallel(reinterpret_cast<uint32_t*>(data_), bytes / 4, pattern, bpp / 4);
  }
}

glm::vec4 ColorTarget::read(int32_t x, int32_t y) const {
  return decodePixel(format_, row(y) + size_t(x) * bytesPerPixel(format_));
}

glm::u8vec4 ColorTarget::read8(int32_t x, int32_t y) const {
  const uint8_t* p = row(y) + size_t(x) * bytesPerPixel(format_);
  return {p[0], p[1], p[2], p[3]};
}

DepthTarget::DepthTarget(int32_t width, int32_t height) : width_(width), height_(height) {
  checkSize(width, height, "depth target");
  data_.assign(size_t(width) * size_t(height) + kPaddingBytes / sizeof(float), 1.0f);
}

void DepthTarget::clear(float depth) { fillParallel(data_.data(), data_.size(), &depth, 1); }

void writeImage(const ColorTarget& target, const std::string& path) {
  namespace fs = std::filesystem;
  using OIIO::TypeDesc;
  fs::path out(path);
  // The temporary keeps the extension: OpenImageIO picks the file format by it.
  std::string tmpName = ".";
  tmpName += out.stem().string();
  tmpName += ".tmp";
  tmpName += std::to_string(::getpid());
  tmpName += out.extension().string();
  fs::path tmp = out.parent_path() / tmpName;
  auto output = OIIO::ImageOutput::create(tmp.string());
  if (!output) {
    throw std::runtime_error(path + ": cannot write this image format (" + OIIO::geterror() + ")");
  }
  TypeDesc stored = TypeDesc::UINT8;
  if (target.format() == Format::rgba16Float) stored = TypeDesc::HALF;
  if (target.format() == Format::rgba32Float) stored = TypeDesc::FLOAT;
  // The file gets the target's own precision where the format allows it. Radiance HDR holds RGB
  // only: alpha is dropped there.
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  const int channels = ext == ".hdr" ? 3 : 4;
  // 8-bit data in a float file format becomes floats (c / 255), not 8-bit EXR channels.
  const bool floatFile = ext == ".exr" || ext == ".hdr";
  OIIO::ImageSpec spec(target.width(), target.height(), channels,
                       floatFile && stored == TypeDesc::UINT8 ? TypeDesc::FLOAT : stored);
  spec.attribute("oiio:ColorSpace", target.format() == Format::rgba8Srgb ? "sRGB" : "Linear");
  // No time stamp: the same image gives the same file (OpenEXR's writer would otherwise record
  // the current date).
  spec.attribute("DateTime", "");
  // The pixels are straight colour, as PNG stores it: without this, OpenImageIO takes them for
  // premultiplied and divides by alpha on the way into a PNG.
  spec.attribute("oiio:UnassociatedAlpha", 1);
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": " + why);
  };
  if (!output->open(tmp.string(), spec)) fail(output->geterror());
  if (!output->write_image(stored, target.data(), OIIO::stride_t(bytesPerPixel(target.format())),
                           OIIO::stride_t(target.rowPitch())))
    fail(output->geterror());
  if (!output->close()) fail(output->geterror());
  output.reset();
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) fail("cannot rename the finished file into place: " + ec.message());
}

}  // namespace tessera
