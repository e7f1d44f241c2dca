// Image decoding with OpenImageIO from memory (see tessera/scenes/image_io.h).
#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <limits>
#include <new>

#include "tessera/scenes/image_io.h"

namespace tessera::scene {

namespace {

bool startsWith(const uint8_t* b, size_t n, const char* magic, size_t m) {
  return n >= m && std::memcmp(b, magic, m) == 0;
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// The OIIO format name for a MIME type or a file name's extension; "" if unknown.
std::string formatFromHint(const std::string& hint) {
  const std::string h = lower(hint);
  static const std::pair<const char*, const char*> mimes[] = {
      {"image/png", "png"},  {"image/jpeg", "jpg"},         {"image/jpg", "jpg"},
      {"image/bmp", "bmp"},  {"image/gif", "gif"},          {"image/webp", "webp"},
      {"image/tiff", "tif"}, {"image/vnd.radiance", "hdr"}, {"image/x-exr", "exr"},
      {"image/ktx2", "ktx2"}};
  for (const auto& [mime, fmt] : mimes)
    if (h == mime) return fmt;
  const size_t dot = h.rfind('.');
  const std::string ext = dot == std::string::npos ? h : h.substr(dot + 1);
  static const char* known[] = {"png", "jpg",  "jpeg", "hdr", "rgbe", "exr", "bmp", "gif",
                                "tif", "tiff", "webp", "tga", "ppm",  "pgm", "pnm"};
  for (const char* k : known)
    if (ext == k) return ext;
  return "";
}

}  // namespace

std::string sniffImageFormat(const uint8_t* b, size_t n) {
  if (startsWith(b, n, "\x89PNG\r\n\x1a\n", 8)) return "png";
  if (startsWith(b, n, "\xff\xd8\xff", 3)) return "jpg";
  if (startsWith(b, n, "#?RADIANCE", 10) || startsWith(b, n, "#?RGBE", 6)) return "hdr";
  if (startsWith(b, n, "\x76\x2f\x31\x01", 4)) return "exr";
  if (startsWith(b, n, "GIF87a", 6) || startsWith(b, n, "GIF89a", 6)) return "gif";
  if (startsWith(b, n, "BM", 2)) return "bmp";
  if (startsWith(b, n, "II*\0", 4) || startsWith(b, n, "MM\0*", 4)) return "tif";
  if (n >= 12 && std::memcmp(b, "RIFF", 4) == 0 && std::memcmp(b + 8, "WEBP", 4) == 0)
    return "webp";
  if (startsWith(b, n, "\xabKTX 20\xbb\r\n\x1a\n", 12)) return "ktx2";
  if (startsWith(b, n, "DDS ", 4)) return "dds";
  return "";
}

Image decodeImage(const uint8_t* bytes, size_t size, const std::string& formatHint,
                  size_t maxPixels, const std::function<void(size_t)>& onHeader) {
  if (bytes == nullptr || size == 0) throw ImageDecodeError("no image data (0 bytes)");
  std::string fmt = sniffImageFormat(bytes, size);
  if (fmt.empty()) fmt = formatFromHint(formatHint);
  if (fmt.empty())
    throw ImageDecodeError(
        "unrecognised image format (the data is neither PNG, JPEG, HDR nor "
        "EXR, and the MIME type / file name '" +
        formatHint + "' names no known format)");
  if (fmt == "ktx2" || fmt == "dds")
    throw ImageDecodeError("image format " + fmt + " is not supported");

  auto in = OIIO::ImageInput::create(fmt);
  if (!in) {
    const std::string e = OIIO::geterror();
    throw ImageDecodeError("OpenImageIO has no reader for ." + fmt + (e.empty() ? "" : ": " + e));
  }
  if (!in->supports("ioproxy"))
    throw ImageDecodeError("OpenImageIO's " + fmt + " reader cannot read from memory");
  OIIO::Filesystem::IOMemReader mem(bytes, size);
  in->set_ioproxy(&mem);
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // glTF alpha is straight: no premultiplication
  OIIO::ImageSpec spec;
  if (!in->open("memory." + fmt, spec, config)) {
    const std::string e = in->geterror();
    throw ImageDecodeError("cannot decode " + fmt + " data" + (e.empty() ? "" : ": " + e));
  }
  if (spec.deep) throw ImageDecodeError("deep images are not supported");
  if (spec.width <= 0 || spec.height <= 0 || spec.depth != 1 || spec.nchannels <= 0)
    throw ImageDecodeError("invalid image size " + std::to_string(spec.width) + "x" +
                           std::to_string(spec.height) + "x" + std::to_string(spec.depth) + ", " +
                           std::to_string(spec.nchannels) + " channels");
  const uint64_t w = uint64_t(spec.width), h = uint64_t(spec.height);
  const uint64_t pixels = w * h;  // both < 2^31: no overflow
  if (pixels > maxPixels)
    throw ImageDecodeError("image is " + std::to_string(w) + "x" + std::to_string(h) + " = " +
                           std::to_string(pixels) + " pixels, more than the limit of " +
                           std::to_string(maxPixels) + " (LoadOptions::maxImagePixels)");
  if (onHeader) onHeader(size_t(pixels));

  Image img;
  img.width = spec.width;
  img.height = spec.height;
  img.channels = std::min(spec.nchannels, 4);
  OIIO::TypeDesc want = OIIO::TypeDesc::FLOAT;
  size_t bytesPerChannel = 4;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    img.type = Image::Type::u8;
    want = OIIO::TypeDesc::UINT8;
    bytesPerChannel = 1;
  } else if (spec.format == OIIO::TypeDesc::UINT16) {
    img.type = Image::Type::u16;
    want = OIIO::TypeDesc::UINT16;
    bytesPerChannel = 2;
  } else {
    img.type = Image::Type::f32;
  }
  const uint64_t total = pixels * uint64_t(img.channels) * bytesPerChannel;
  if (total > uint64_t(std::numeric_limits<ptrdiff_t>::max()))
    throw ImageDecodeError("image too large");
  try {
    img.data.resize(size_t(total));
  } catch (const std::bad_alloc&) {
    throw ImageDecodeError("out of memory for " + std::to_string(total) + " bytes of pixels");
  }
  if (!in->read_image(0, 0, 0, img.channels, want, img.data.data())) {
    const std::string e = in->geterror();
    throw ImageDecodeError("cannot decode " + fmt + " pixels" + (e.empty() ? "" : ": " + e));
  }
  in->close();
  (void)in->geterror();  // leave no pending error behind
  return img;
}

}  // namespace tessera::scene
