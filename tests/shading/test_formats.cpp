// Image formats through Texture2D::load: every file is written by the test itself with
// OpenImageIO into a temporary folder, with values chosen to be exact in the file format, and
// read back to the bit: 16-bit PNG as rgba16Unorm (c / 65535), 8-bit PNG as rgba8Unorm, Radiance
// HDR and OpenEXR (half and float) as rgba32Float keeping values above 1 and below 0.
//
// PNG alpha is straight (unassociated). OpenImageIO premultiplies PNG colour by alpha on read
// unless told not to ("oiio:UnassociatedAlpha"); PngAlphaStaysStraight checks that
// Texture2D::load tells it.
#include <gtest/gtest.h>
#include <xmmintrin.h>
#include <cstring>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

#include "tessera/shading/color.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture3d.h"

using namespace tessera;
namespace fs = std::filesystem;

namespace {

class formats : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("tessera_formats_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes w x h pixels of `channels` channels of `type` (data in that type) to dir/name.
  std::string write(const std::string& name, int w, int h, int channels, OIIO::TypeDesc type,
                    const void* data) {
    const std::string path = (dir_ / name).string();
    auto out = OIIO::ImageOutput::create(path);
    EXPECT_TRUE(out) << OIIO::geterror();
    if (!out) return path;
    OIIO::ImageSpec spec(w, h, channels, type);
    spec.attribute("oiio:UnassociatedAlpha", 1);  // write the given values, not un-premultiplied
    EXPECT_TRUE(out->open(path, spec)) << out->geterror();
    EXPECT_TRUE(out->write_image(type, data)) << out->geterror();
    out->close();
    return path;
  }
  fs::path dir_;
};

// The value a nearest lookup at texel (x, y)'s centre returns (level 0).
glm::vec4 sampleNearest(const Texture2D& t, int x, int y) {
  Sampler s;
  s.magFilter = s.minFilter = Filter::nearest;
  s.mipmapMode = MipmapMode::none;
  using Q = simd::qfloat;
  const glm::vec<2, Q> uv(Q((float(x) + 0.5f) / float(t.width())),
                          Q((float(y) + 0.5f) / float(t.height())));
  const glm::vec<4, Q> r = textureLod(t, s, uv, Q(0.0f));
  return glm::vec4(r.x[0], r.y[0], r.z[0], r.w[0]);
}

}  // namespace

TEST_F(formats, Png16BitIsRgba16Unorm) {
  const uint16_t codes[] = {0, 1, 2, 255, 256, 12345, 32767, 32768, 40000, 65534, 65535, 7};
  std::vector<uint16_t> px;
  for (int i = 0; i < 3 * 2 * 4; ++i)
    px.push_back(i % 4 == 3 ? 65535 : uint16_t(codes[i % 12] ^ uint16_t(i > 11 ? 0x5a5a : 0)));
  const std::string path = write("rgba16.png", 3, 2, 4, OIIO::TypeDesc::UINT16, px.data());
  const Texture2D t = Texture2D::load(path, false);
  EXPECT_EQ(t.format(), Format::rgba16Unorm);
  EXPECT_EQ(t.levels(), 2);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const uint16_t* p = &px[size_t(y * 3 + x) * 4];
      const glm::vec4 want(float(p[0]) / 65535.0f, float(p[1]) / 65535.0f, float(p[2]) / 65535.0f,
                           float(p[3]) / 65535.0f);
      EXPECT_EQ(t.texel(0, x, y), want) << x << "," << y;
      EXPECT_EQ(sampleNearest(t, x, y), want) << x << "," << y;
    }
  // RGB without alpha: rgba16Unorm with A = 1.
  std::vector<uint16_t> rgb = {65535, 0, 1, 2, 3, 40000};
  const Texture2D t3 =
      Texture2D::load(write("rgb16.png", 2, 1, 3, OIIO::TypeDesc::UINT16, rgb.data()), false);
  EXPECT_EQ(t3.format(), Format::rgba16Unorm);
  EXPECT_EQ(t3.texel(0, 1, 0),
            glm::vec4(2.0f / 65535.0f, 3.0f / 65535.0f, 40000.0f / 65535.0f, 1.0f));
}

TEST_F(formats, Png8BitIsRgba8) {
  std::vector<uint8_t> px = {0, 1, 128, 255, 254, 3, 77, 255};
  const Texture2D t =
      Texture2D::load(write("rgba8.png", 2, 1, 4, OIIO::TypeDesc::UINT8, px.data()), false);
  EXPECT_EQ(t.format(), Format::rgba8Unorm);
  EXPECT_EQ(t.texel(0, 0, 0), glm::vec4(0.0f, unorm8ToFloat(1), unorm8ToFloat(128), 1.0f));
  EXPECT_EQ(sampleNearest(t, 1, 0),
            glm::vec4(unorm8ToFloat(254), unorm8ToFloat(3), unorm8ToFloat(77), 1.0f));
  const Texture2D s = Texture2D::load((dir_ / "rgba8.png").string(), true);
  EXPECT_EQ(s.format(), Format::rgba8Srgb);
  EXPECT_EQ(s.texel(0, 1, 0),
            glm::vec4(srgb8ToLinear(254), srgb8ToLinear(3), srgb8ToLinear(77), 1.0f));
}

// One rule for image files (Texture2D::fromImage): grey is (g, g, g, 1) and grey + alpha is
// (g, g, g, a), in every precision, colour or data; texel data given as a GPU format (fromPixels)
// follows Vulkan's substitution instead, R8 r reading (r, 0, 0, 1).
TEST_F(formats, GreyFilesAreGreyAndR8TexelsAreRed) {
  const std::vector<uint8_t> g8 = {0, 77, 200, 255};
  for (bool srgb : {false, true}) {
    const Texture2D t =
        Texture2D::load(write("grey8.png", 4, 1, 1, OIIO::TypeDesc::UINT8, g8.data()), srgb);
    EXPECT_EQ(t.format(), srgb ? Format::rgba8Srgb : Format::rgba8Unorm);
    for (int x = 0; x < 4; ++x) {
      const float v = srgb ? srgb8ToLinear(g8[size_t(x)]) : unorm8ToFloat(g8[size_t(x)]);
      EXPECT_EQ(t.texel(0, x, 0), glm::vec4(v, v, v, 1.0f)) << x << " srgb " << srgb;
      EXPECT_EQ(sampleNearest(t, x, 0), glm::vec4(v, v, v, 1.0f)) << x;
    }
  }
  const std::vector<uint16_t> g16 = {1, 40000};
  const Texture2D t16 =
      Texture2D::load(write("grey16.png", 2, 1, 1, OIIO::TypeDesc::UINT16, g16.data()), false);
  EXPECT_EQ(t16.format(), Format::rgba16Unorm);
  const float v16 = 40000.0f / 65535.0f;
  EXPECT_EQ(t16.texel(0, 1, 0), glm::vec4(v16, v16, v16, 1.0f));
  const std::vector<uint8_t> ga = {90, 30, 250, 255};
  const Texture2D tga =
      Texture2D::load(write("greyalpha.png", 2, 1, 2, OIIO::TypeDesc::UINT8, ga.data()), false);
  const float g = unorm8ToFloat(90);
  EXPECT_EQ(tga.texel(0, 0, 0), glm::vec4(g, g, g, unorm8ToFloat(30)));
  const std::vector<float> gf = {-0.5f, 7.25f};
  const Texture2D tf =
      Texture2D::load(write("greyf.exr", 2, 1, 1, OIIO::TypeDesc::FLOAT, gf.data()), false);
  EXPECT_EQ(tf.texel(0, 1, 0), glm::vec4(7.25f, 7.25f, 7.25f, 1.0f));
  // The same bytes as GPU texels.
  const Texture2D r8 = Texture2D::fromPixels(4, 1, 1, 1, g8.data(), false);
  EXPECT_EQ(r8.format(), Format::r8Unorm);
  EXPECT_EQ(r8.texel(0, 1, 0), glm::vec4(unorm8ToFloat(77), 0.0f, 0.0f, 1.0f));
  const Texture2D rg8 = Texture2D::fromPixels(2, 1, 2, 1, ga.data(), false);
  EXPECT_EQ(rg8.texel(0, 0, 0), glm::vec4(unorm8ToFloat(90), unorm8ToFloat(30), 0.0f, 1.0f));
}

// Mip chains are built on the caller's thread: the caller's rounding mode and FTZ/DAZ must not
// reach them (tessera::PinnedFloatingPoint). Random floats, denormals among them, box-filtered
// under round-towards-zero with FTZ and DAZ on give other bits unless the generator pins MXCSR.
TEST(MipGeneration, IgnoresTheCallersFloatingPointMode) {
  std::vector<float> px(size_t(37) * 23 * 4);
  uint32_t state = 12345;
  for (size_t i = 0; i < px.size(); ++i) {
    state = state * 1664525u + 1013904223u;
    px[i] = (i % 7 == 0) ? float(state >> 8) * 1e-45f : float(state >> 8) / float(1 << 24);
  }
  std::vector<uint8_t> px8(px.size());
  for (size_t i = 0; i < px.size(); ++i) px8[i] = uint8_t(uint32_t(px[i] * 255.0f) & 255u);
  auto chains = [&] {
    std::vector<glm::vec4> all;
    for (const Texture2D& t : {Texture2D::fromPixels(37, 23, 4, 4, px.data(), false),
                               Texture2D::fromPixels(37, 23, 4, 1, px8.data(), true)})
      for (int l = 0; l < t.levels(); ++l)
        for (int y = 0; y < std::max(1, 23 >> l); ++y)
          for (int x = 0; x < std::max(1, 37 >> l); ++x) all.push_back(t.texel(l, x, y));
    const Texture3D v = Texture3D::fromPixels(9, 7, 5, 4, 4, px.data(), false);
    for (int l = 0; l < v.levels(); ++l) all.push_back(v.texel(l, 0, 0, 0));
    return all;
  };
  const std::vector<glm::vec4> reference = chains();
  const unsigned original = _mm_getcsr();
  const unsigned odd = 0x1f80u | (3u << 13) | (1u << 15) | (1u << 6);
  _mm_setcsr(odd);
  const std::vector<glm::vec4> underOdd = chains();
  const unsigned after = _mm_getcsr() & ~0x3fu;
  _mm_setcsr(original);
  EXPECT_EQ(after, odd);
  ASSERT_EQ(underOdd.size(), reference.size());
  EXPECT_EQ(std::memcmp(underOdd.data(), reference.data(), reference.size() * sizeof(glm::vec4)),
            0);
}

// Straight alpha: a translucent texel's colour is the file's colour, not colour * alpha.
TEST_F(formats, PngAlphaStaysStraight) {
  std::vector<uint8_t> px8 = {200, 100, 50, 128, 254, 3, 77, 0};
  const Texture2D t8 =
      Texture2D::load(write("alpha8.png", 2, 1, 4, OIIO::TypeDesc::UINT8, px8.data()), false);
  EXPECT_EQ(t8.texel(0, 0, 0), glm::vec4(unorm8ToFloat(200), unorm8ToFloat(100), unorm8ToFloat(50),
                                         unorm8ToFloat(128)));
  EXPECT_EQ(t8.texel(0, 1, 0),
            glm::vec4(unorm8ToFloat(254), unorm8ToFloat(3), unorm8ToFloat(77), 0.0f));
  std::vector<uint16_t> px16 = {60000, 30000, 1, 32768};
  const Texture2D t16 =
      Texture2D::load(write("alpha16.png", 1, 1, 4, OIIO::TypeDesc::UINT16, px16.data()), false);
  EXPECT_EQ(t16.texel(0, 0, 0), glm::vec4(60000.0f / 65535.0f, 30000.0f / 65535.0f, 1.0f / 65535.0f,
                                          32768.0f / 65535.0f));
}

// Radiance RGBE stores an 8-bit mantissa per channel with a shared exponent: values whose
// mantissas fit relative to the largest channel survive exactly, including ones far above 1.
TEST_F(formats, HdrIsFloatAndKeepsValuesAboveOne) {
  const std::vector<float> px = {2.0f,    1.0f,   0.5f,    6.0f,   3.0f, 1.5f,
                                 1024.0f, 512.0f, 256.0f,  100.0f, 0.0f, 4.0f,
                                 0.25f,   0.125f, 0.0625f, 0.0f,   0.0f, 0.0f};
  const Texture2D t =
      Texture2D::load(write("values.hdr", 3, 2, 3, OIIO::TypeDesc::FLOAT, px.data()), false);
  EXPECT_EQ(t.format(), Format::rgba32Float);
  for (int i = 0; i < 6; ++i) {
    const glm::vec4 want(px[size_t(i) * 3], px[size_t(i) * 3 + 1], px[size_t(i) * 3 + 2], 1.0f);
    EXPECT_EQ(t.texel(0, i % 3, i / 3), want) << i;
    EXPECT_EQ(sampleNearest(t, i % 3, i / 3), want) << i;
  }
}

// OpenEXR half: the stored halves come back exactly as floats, negative and large values included
// (values not representable in half are compared with their half rounding).
TEST_F(formats, ExrHalfIsFloatAndKeepsNegativesAndLargeValues) {
  const float values[] = {-0.0625f, 3.5f, 1000.0f, 65504.0f, -2.25f, 0.1f,
                          -0.08f,   1.0f, 0.0f,    -0.0f,    12.75f, 0.5f};
  std::vector<uint16_t> half;
  for (float v : values) half.push_back(floatToHalf(v));
  const Texture2D t =
      Texture2D::load(write("half.exr", 3, 1, 4, OIIO::TypeDesc::HALF, half.data()), false);
  EXPECT_EQ(t.format(), Format::rgba32Float);
  for (int x = 0; x < 3; ++x) {
    const glm::vec4 want(halfToFloat(half[size_t(x) * 4]), halfToFloat(half[size_t(x) * 4 + 1]),
                         halfToFloat(half[size_t(x) * 4 + 2]),
                         halfToFloat(half[size_t(x) * 4 + 3]));
    EXPECT_EQ(t.texel(0, x, 0), want) << x;
    EXPECT_EQ(sampleNearest(t, x, 0), want) << x;
  }
  EXPECT_LT(t.texel(0, 1, 0).z, 0.0f);  // -0.08 stays negative
  EXPECT_EQ(t.texel(0, 0, 0).w, 65504.0f);
}

TEST_F(formats, ExrFloatIsExact) {
  const std::vector<float> px = {-0.08f, 1e6f, 3.14159f, -123.5f, 1e-7f, 0.0f};
  const Texture2D t =
      Texture2D::load(write("float.exr", 2, 1, 3, OIIO::TypeDesc::FLOAT, px.data()), false);
  EXPECT_EQ(t.format(), Format::rgba32Float);
  EXPECT_EQ(t.texel(0, 0, 0), glm::vec4(-0.08f, 1e6f, 3.14159f, 1.0f));
  EXPECT_EQ(t.texel(0, 1, 0), glm::vec4(-123.5f, 1e-7f, 0.0f, 1.0f));
}

// The real EXR of the shared assets (DWAB-compressed halves) has small negative texels from its
// codec and highlights above 1; both survive loading.
TEST_F(formats, CityExrKeepsItsNegativeTexels) {
  const std::string path = std::string(TESSERA_SHARED_DIR) + "/assets/envmaps/city_exr/city.exr";
  if (!fs::exists(path)) GTEST_SKIP() << path << " is not here (shared assets only)";
  const Texture2D t = Texture2D::load(path, false, false);
  EXPECT_EQ(t.format(), Format::rgba32Float);
  float lo = 0, hi = 0;
  for (int y = 0; y < t.height(); ++y)
    for (int x = 0; x < t.width(); ++x) {
      const glm::vec4 c = t.texel(0, x, y);
      for (int ch = 0; ch < 3; ++ch) lo = std::min(lo, c[ch]), hi = std::max(hi, c[ch]);
    }
  std::cout << "city.exr " << t.width() << "x" << t.height() << ": min " << lo << ", max " << hi
            << "\n";
  EXPECT_LT(lo, -0.01f);
  EXPECT_GT(hi, 1.0f);
}
