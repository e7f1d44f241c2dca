// tessera/imagecompare/image.h: images from memory (strides, flipping) and files. Files written
// by saveImage are read back with OpenImageIO directly (an independent reader), and files
// written with OpenImageIO directly are read with loadImage: PNG keeps codes, row 0 on top and
// straight alpha; EXR keeps floats; 16-bit PNG gives c / 65535; errors name the file and the
// problem and leave no file behind.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/temp_dir.h"
#include "tessera/imagecompare/compare.h"
#include "tessera/imagecompare/image.h"

using tessera::Image;
using tessera::test::TempDir;

namespace {

/// The file's pixels as OpenImageIO reads them, in `type` (UINT8 or FLOAT), row 0 first.
template <class T>
std::vector<T> readRaw(const std::string& path, OIIO::TypeDesc type, int* channels = nullptr) {
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);  // the stored values, not premultiplied
  auto in = OIIO::ImageInput::open(path, &config);
  if (!in) throw std::runtime_error("cannot open " + path);
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<T> v(size_t(spec.width) * size_t(spec.height) * size_t(spec.nchannels));
  in->read_image(0, 0, 0, spec.nchannels, type, v.data());
  if (channels) *channels = spec.nchannels;
  return v;
}

/// The message of the std::runtime_error `f` throws ("" if none).
template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_CONTAINS(haystack, needle) \
  EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << "message: " << (haystack)

}  // namespace

TEST(imagecompareFiles, PngKeepsEveryCodeWithRowZeroOnTop) {
  TempDir dir;
  std::vector<uint8_t> codes(256 * 2 * 4);
  for (int i = 0; i < 256; ++i)
    for (int c = 0; c < 4; ++c) {
      codes[size_t(i) * 4 + size_t(c)] = uint8_t(i);                // row 0: 0..255
      codes[(256 + size_t(i)) * 4 + size_t(c)] = uint8_t(255 - i);  // row 1: 255..0
    }
  // Straight alpha: colours under alpha 0 and 1/255 are kept as stored, not premultiplied.
  codes[0] = 200;  // pixel (0, 0): (200, 100, 0, 0)
  codes[1] = 100;
  codes[4] = 200;  // pixel (1, 0): (200, 1, 1, 1)
  const Image image = Image::fromUint8(256, 2, 4, codes.data());
  const std::string path = dir / "codes.png";
  tessera::saveImage(image, path);
  EXPECT_EQ(readRaw<uint8_t>(path, OIIO::TypeDesc::UINT8), codes);
  const Image back = tessera::loadImage(path);
  EXPECT_TRUE(back.eightBit);
  EXPECT_EQ(back.width, 256);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.pixels, image.pixels);
  EXPECT_EQ(back.at(0, 0, 0), 200.0f / 255.0f);
  EXPECT_EQ(back.at(0, 0, 1), 100.0f / 255.0f);
  EXPECT_EQ(back.at(1, 0, 0), 200.0f / 255.0f);
  EXPECT_EQ(back.at(1, 0, 1), 1.0f / 255.0f);
  for (size_t i = 0; i < codes.size(); ++i)
    ASSERT_EQ(std::nearbyint(back.pixels[i] * 255.0f), float(codes[i])) << i;
  EXPECT_TRUE(tessera::compareImageFiles(path, path, tessera::Threshold::exact()).passed);
}

TEST(imagecompareFiles, ExrKeepsFloatsAndChannels) {
  TempDir dir;
  const std::vector<float> values = {
      0.0f, -0.0f, 1e-30f, -3.5f, 1e6f, 0.1f, std::numeric_limits<float>::denorm_min(), 65504.5f};
  for (int channels : {1, 2, 4}) {
    const Image image = Image::fromFloat(int(values.size()) / channels, 1, channels, values.data());
    const std::string path = dir / ("f" + std::to_string(channels) + ".exr");
    tessera::saveImage(image, path);
    int stored = 0;
    const std::vector<float> raw = readRaw<float>(path, OIIO::TypeDesc::FLOAT, &stored);
    EXPECT_EQ(stored, channels);
    const Image back = tessera::loadImage(path);
    EXPECT_FALSE(back.eightBit);
    EXPECT_EQ(back.channels, channels);
    ASSERT_EQ(back.pixels.size(), values.size());
    for (size_t i = 0; i < values.size(); ++i) {
      EXPECT_EQ(std::bit_cast<uint32_t>(back.pixels[i]), std::bit_cast<uint32_t>(values[i])) << i;
      EXPECT_EQ(std::bit_cast<uint32_t>(raw[i]), std::bit_cast<uint32_t>(values[i])) << i;
    }
  }
}

TEST(imagecompareFiles, HdrHoldsRgb) {
  TempDir dir;
  const float rgba[] = {0.25f, 2.0f, 100.0f, 0.5f, 1.0f, 1.0f, 1.0f, 1.0f};
  const std::string path = dir / "a.hdr";
  tessera::saveImage(Image::fromFloat(2, 1, 4, rgba), path);
  const Image back = tessera::loadImage(path);
  EXPECT_EQ(back.channels, 3);  // alpha dropped
  EXPECT_FALSE(back.eightBit);
  // RGBE keeps 8 bits of mantissa for the largest channel of a pixel.
  EXPECT_NEAR(back.at(0, 0, 2), 100.0f, 100.0f / 128.0f);
  EXPECT_NEAR(back.at(0, 0, 1), 2.0f, 100.0f / 128.0f);
  EXPECT_EQ(back.at(1, 0, 0), 1.0f);
  const float grey[] = {0.5f};
  tessera::saveImage(Image::fromFloat(1, 1, 1, grey), dir / "g.hdr");
  const Image g = tessera::loadImage(dir / "g.hdr");
  ASSERT_EQ(g.channels, 3);
  EXPECT_EQ(g.at(0, 0, 0), 0.5f);
  EXPECT_EQ(g.at(0, 0, 2), 0.5f);
}

TEST(imagecompareFiles, SixteenBitPngGivesFloats) {
  TempDir dir;
  const std::string path = dir / "sixteen.png";
  const uint16_t codes[] = {0, 1, 32768, 65535};
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path, OIIO::ImageSpec(4, 1, 1, OIIO::TypeDesc::UINT16)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT16, codes));
  ASSERT_TRUE(out->close());
  const Image back = tessera::loadImage(path);
  EXPECT_FALSE(back.eightBit);
  for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(back.pixels[size_t(i)], float(codes[i]) / 65535.0f);
}

TEST(imagecompareFiles, FloatImageAsPngIsClampedAndRounded) {
  TempDir dir;
  const float values[] = {-1.0f, 2.0f, 0.2f, 0.5f, NAN, 1.0f / 255.0f};
  const std::string path = dir / "q.png";
  tessera::saveImage(Image::fromFloat(6, 1, 1, values), path);
  const std::vector<uint8_t> expected = {0, 255, 51, 128, 0, 1};
  EXPECT_EQ(readRaw<uint8_t>(path, OIIO::TypeDesc::UINT8), expected);
}

TEST(imagecompareFiles, ErrorsNameTheFileAndTheProblem) {
  TempDir dir;
  const std::string missing = dir / "missing.png";
  EXPECT_EQ(errorOf([&] { tessera::loadImage(missing); }), missing + ": cannot read: no such file");
  EXPECT_EQ(errorOf([&] { tessera::loadImage(dir.path.string()); }),
            dir.path.string() + ": cannot read: a directory");
  const std::string text = dir.write("notes.png", "these are not pixels\n");
  const std::string notImage = errorOf([&] { tessera::loadImage(text); });
  EXPECT_CONTAINS(notImage, text + ": not an image OpenImageIO can read");
  EXPECT_THROW(tessera::compareImageFiles(missing, text, tessera::Threshold::exact()),
               std::runtime_error);

  const float v[] = {0.5f, 0.5f};
  const std::string nowhere = dir / "no/such/folder/out.png";
  EXPECT_CONTAINS(errorOf([&] { tessera::saveImage(Image::fromFloat(1, 1, 1, v), nowhere); }),
                  nowhere + ": cannot write");
  EXPECT_CONTAINS(
      errorOf([&] { tessera::saveImage(Image::fromFloat(1, 1, 2, v), dir / "two.hdr"); }),
      "two.hdr: cannot write: Radiance HDR holds RGB");
  EXPECT_CONTAINS(
      errorOf([&] { tessera::saveImage(Image::fromFloat(1, 1, 1, v), dir / "x.nope"); }),
      "x.nope: cannot write this image format");
  // Nothing was left behind: no partial file, no temporary.
  EXPECT_EQ(dir.files(), std::vector<std::string>{"notes.png"});
}

TEST(imagecompareMemory, StridesAndFlipping) {
  // Two rows of 2 RGB pixels with 2 padding values (floats) or bytes after each row.
  const float f[] = {1, 2, 3, 4, 5, 6, -1, -1, 7, 8, 9, 10, 11, 12, -1, -1};
  const Image a = Image::fromFloat(2, 2, 3, f, 8);
  EXPECT_EQ(a.pixels, (std::vector<float>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12}));
  const uint8_t b[] = {0, 51, 102, 153, 204, 255, 9, 9, 255, 204, 153, 102, 51, 0, 9, 9};
  const Image u = Image::fromUint8(2, 2, 3, b, 8);
  EXPECT_TRUE(u.eightBit);
  EXPECT_EQ(u.at(0, 0, 1), 0.2f);  // 51 / 255
  EXPECT_EQ(u.at(1, 1, 2), 0.0f);
  const Image flipped = tessera::flipVertical(a);
  EXPECT_EQ(flipped.pixels, (std::vector<float>{7, 8, 9, 10, 11, 12, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(tessera::flipVertical(flipped).pixels, a.pixels);
  EXPECT_THROW(Image::fromFloat(2, 0, 3, f), std::invalid_argument);
  EXPECT_THROW(Image::fromUint8(2, 2, 3, nullptr), std::invalid_argument);
}
