// Image files through OpenImageIO.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/shading/texture.h"

namespace tessera {

Texture2D Texture2D::load(const std::string& path, bool srgb, bool mipmaps) {
  // Straight (unassociated) alpha, as glTF and GL texture data mean it: by default OpenImageIO
  // would premultiply colour by alpha on read.
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error(path + ": cannot read image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.width > 16384 || spec.height > 16384) {
    throw std::runtime_error(path + ": image size " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + " is outside 1x1 .. 16384x16384");
  }
  const int channels = std::min(spec.nchannels, 4);
  // Keep the file's precision: 8-bit stays 8-bit, 16-bit integer becomes 16-bit UNORM, anything
  // else (half, float, 32-bit) becomes float.
  OIIO::TypeDesc type = OIIO::TypeDesc::FLOAT;
  int bytes = 4;
  if (spec.format == OIIO::TypeDesc::UINT8) {
    type = OIIO::TypeDesc::UINT8;
    bytes = 1;
  } else if (spec.format == OIIO::TypeDesc::UINT16) {
    type = OIIO::TypeDesc::UINT16;
    bytes = 2;
  }
  std::vector<uint8_t> pixels(size_t(spec.width) * size_t(spec.height) * size_t(channels) *
                              size_t(bytes));
  if (!in->read_image(0, 0, 0, channels, type, pixels.data())) {
    throw std::runtime_error(path + ": cannot decode image (" + in->geterror() + ")");
  }
  in->close();
  return fromImage(spec.width, spec.height, channels, bytes, pixels.data(), srgb, mipmaps);
}

}  // namespace tessera
