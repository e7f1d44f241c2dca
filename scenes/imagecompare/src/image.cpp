// Image: construction from memory, and files through OpenImageIO.
#include "tessera/imagecompare/image.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace tessera {
namespace {

namespace fs = std::filesystem;

void checkShape(int width, int height, int channels, const void* data, const char* what) {
  if (width < 1 || height < 1 || channels < 1)
    throw std::invalid_argument(std::string(what) + ": size " + std::to_string(width) + "x" +
                                std::to_string(height) + " with " + std::to_string(channels) +
                                " channels (each must be 1 or more)");
  if (data == nullptr) throw std::invalid_argument(std::string(what) + ": no pixel data");
}

Image blank(int width, int height, int channels, bool eightBit) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  image.eightBit = eightBit;
  image.pixels.resize(size_t(width) * size_t(height) * size_t(channels));
  return image;
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

/// A temporary name beside `path`, keeping its extension (OpenImageIO picks the format by it).
fs::path temporaryFor(const std::string& path) {
  const fs::path out(path);
  std::string name = ".";  // appended piecewise: GCC 12 misreports "literal" + string (-Wrestrict)
  name += out.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += out.extension().string();
  return out.parent_path() / name;
}

}  // namespace

Image Image::fromFloat(int width, int height, int channels, const float* data, size_t rowStride) {
  checkShape(width, height, channels, data, "Image::fromFloat");
  Image image = blank(width, height, channels, false);
  const size_t row = size_t(width) * size_t(channels);
  const size_t stride = rowStride ? rowStride : row;
  for (int y = 0; y < height; ++y)
    std::copy(data + size_t(y) * stride, data + size_t(y) * stride + row,
              image.pixels.begin() + ptrdiff_t(size_t(y) * row));
  return image;
}

Image Image::fromUint8(int width, int height, int channels, const uint8_t* data, size_t rowStride) {
  checkShape(width, height, channels, data, "Image::fromUint8");
  Image image = blank(width, height, channels, true);
  const size_t row = size_t(width) * size_t(channels);
  const size_t stride = rowStride ? rowStride : row;
  for (int y = 0; y < height; ++y)
    for (size_t i = 0; i < row; ++i)
      image.pixels[size_t(y) * row + i] = float(data[size_t(y) * stride + i]) / 255.0f;
  return image;
}

Image flipVertical(const Image& image) {
  Image flipped = image;
  const size_t row = size_t(image.width) * size_t(image.channels);
  for (int y = 0; y < image.height; ++y)
    std::copy_n(image.pixels.begin() + ptrdiff_t(size_t(image.height - 1 - y) * row), row,
                flipped.pixels.begin() + ptrdiff_t(size_t(y) * row));
  return flipped;
}

Image loadImage(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) throw std::runtime_error(path + ": cannot read: no such file");
  if (fs::is_directory(status)) throw std::runtime_error(path + ": cannot read: a directory");
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // compare alpha as stored, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) {
    const std::string e = OIIO::geterror();
    throw std::runtime_error(path + ": not an image OpenImageIO can read" +
                             (e.empty() ? "" : " (" + e + ")"));
  }
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.deep) throw std::runtime_error(path + ": deep images are not supported");
  if (spec.width < 1 || spec.height < 1 || spec.depth != 1 || spec.nchannels < 1)
    throw std::runtime_error(path + ": unusable image size " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + "x" + std::to_string(spec.depth) +
                             " with " + std::to_string(spec.nchannels) + " channels");
  const uint64_t values = uint64_t(spec.width) * uint64_t(spec.height) * uint64_t(spec.nchannels);
  if (values > uint64_t(std::numeric_limits<int32_t>::max()))
    throw std::runtime_error(path + ": image too large (" + std::to_string(values) + " values)");
  const bool eightBit = spec.format == OIIO::TypeDesc::UINT8;
  Image image = blank(spec.width, spec.height, spec.nchannels, eightBit);
  bool ok;
  if (eightBit) {
    std::vector<uint8_t> codes(image.pixels.size());
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, codes.data());
    for (size_t i = 0; i < codes.size(); ++i) image.pixels[i] = float(codes[i]) / 255.0f;
  } else {
    // OpenImageIO converts other integer formats to float as c / (2^bits - 1), halves exactly.
    ok = in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, image.pixels.data());
  }
  if (!ok) {
    const std::string e = in->geterror();
    throw std::runtime_error(path + ": cannot read the pixels" + (e.empty() ? "" : ": " + e));
  }
  in->close();
  return image;
}

void saveImage(const Image& image, const std::string& path) {
  checkShape(image.width, image.height, image.channels, image.pixels.data(), path.c_str());
  if (image.pixels.size() != size_t(image.width) * size_t(image.height) * size_t(image.channels))
    throw std::invalid_argument(path + ": the image's pixels do not match its size");
  const std::string ext = lowerExtension(path);
  const fs::path tmp = temporaryFor(path);
  auto fail = [&](const std::string& why) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write: " + why);
  };
  auto out = OIIO::ImageOutput::create(tmp.string());
  if (!out) {
    const std::string e = OIIO::geterror();
    throw std::runtime_error(path + ": cannot write this image format" +
                             (e.empty() ? "" : " (" + e + ")"));
  }
  // What the file holds: channel count and type, by format.
  int channels = image.channels;
  OIIO::TypeDesc type = image.eightBit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT;
  if (ext == ".png") type = OIIO::TypeDesc::UINT8;
  if (ext == ".exr") type = OIIO::TypeDesc::FLOAT;
  if (ext == ".hdr") {
    if (channels == 2) fail("Radiance HDR holds RGB; a two-channel image has no RGB");
    channels = 3;
    type = OIIO::TypeDesc::FLOAT;
  }
  const size_t pixelCount = size_t(image.width) * size_t(image.height);
  std::vector<float> values(pixelCount * size_t(channels));
  for (size_t p = 0; p < pixelCount; ++p)
    for (int c = 0; c < channels; ++c)
      values[p * size_t(channels) + size_t(c)] =
          image.pixels[p * size_t(image.channels) + size_t(image.channels == 1 ? 0 : c)];
  std::vector<uint8_t> codes;
  if (type == OIIO::TypeDesc::UINT8) {
    codes.resize(values.size());
    for (size_t i = 0; i < values.size(); ++i) {
      // NaN becomes 0; everything else is clamped to 0..1 and rounded to the nearest code.
      const float v = std::isnan(values[i]) ? 0.0f : std::clamp(values[i], 0.0f, 1.0f);
      codes[i] = uint8_t(std::nearbyint(v * 255.0f));
    }
  }
  OIIO::ImageSpec spec(image.width, image.height, channels, type);
  // The values as they are: no transfer function, no time stamp (the same image gives the same
  // file), and straight alpha (OpenImageIO would otherwise divide the colour by alpha on its way
  // into a PNG).
  spec.attribute("oiio:ColorSpace", "Linear");
  spec.attribute("DateTime", "");
  spec.attribute("oiio:UnassociatedAlpha", 1);
  if (!out->open(tmp.string(), spec)) fail(out->geterror());
  const bool ok = codes.empty() ? out->write_image(OIIO::TypeDesc::FLOAT, values.data())
                                : out->write_image(OIIO::TypeDesc::UINT8, codes.data());
  if (!ok) fail(out->geterror());
  if (!out->close()) fail(out->geterror());
  out.reset();
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) fail("cannot rename the finished file into place: " + ec.message());
}

}  // namespace tessera
