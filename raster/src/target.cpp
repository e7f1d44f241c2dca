#include "tessera/raster/target.h"

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>

#include "tessera/raster/output_merger.h"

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
}  // namespace

const char* formatName(Format f) {
  switch (f) {
    case Format::rgba8Unorm: return "rgba8Unorm";
    case Format::rgba8Srgb: return "rgba8Srgb";
    case Format::rgba16Float: return "rgba16Float";
    case Format::rgba32Float: return "rgba32Float";
  }
  return "?";
}

ColorTarget::ColorTarget(int32_t width, int32_t height, Format format)
    : width_(width), height_(height), format_(format) {
  checkSize(width, height, "colour target");
  data_.assign(size_t(width) * size_t(height) * bytesPerPixel(format) + kPaddingBytes, 0);
}

void ColorTarget::clear(glm::vec4 value) {
  uint8_t px[16];
  encodePixel(format_, value, RGBA, px);
  const size_t bpp = bytesPerPixel(format_);
  const size_t n = size_t(width_) * size_t(height_);
  uint8_t* d = data_.data();
  for (size_t i = 0; i < n; ++i) std::memcpy(d + i * bpp, px, bpp);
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

void DepthTarget::clear(float depth) { std::fill(data_.begin(), data_.end(), depth); }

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
  // The file gets the target's own precision where the format allows it.
  OIIO::ImageSpec spec(target.width(), target.height(), 4, stored);
  spec.attribute("oiio:ColorSpace", target.format() == Format::rgba8Srgb ? "sRGB" : "Linear");
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": " + why);
  };
  if (!output->open(tmp.string(), spec)) fail(output->geterror());
  if (!output->write_image(stored, target.data(), OIIO::AutoStride, OIIO::stride_t(target.rowPitch())))
    fail(output->geterror());
  if (!output->close()) fail(output->geterror());
  output.reset();
  std::error_code ec;
  fs::rename(tmp, out, ec);
  if (ec) fail("cannot rename the finished file into place: " + ec.message());
}

}  // namespace tessera
