// EXPECT_IMAGE_MATCHES from the installed package, in a test of the consumer's own: writes a
// golden (the first argument) through TESSERA_UPDATE_GOLDENS, matches it, and catches a wrong
// image with the three failure images written.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <tessera/imagecompare/gtest.h>

namespace {
std::string golden;

tessera::Image grey(uint8_t code) {
  const std::vector<uint8_t> pixels(4 * 3 * 3, code);
  return tessera::Image::fromUint8(4, 3, 3, pixels.data());
}
}  // namespace

TEST(consumer, ImageMatches) {
  ::setenv("TESSERA_UPDATE_GOLDENS", "1", 1);
  EXPECT_IMAGE_MATCHES(grey(100), golden, tessera::Threshold::exact());
  ::unsetenv("TESSERA_UPDATE_GOLDENS");
  EXPECT_IMAGE_MATCHES(grey(101), golden, tessera::Threshold::tolerance(1));
  EXPECT_NONFATAL_FAILURE(EXPECT_IMAGE_MATCHES(grey(110), golden, tessera::Threshold::fuzzy(2)),
                          "does not match the golden");
  const char* dir = std::getenv("TESSERA_IMAGE_OUTPUT_DIR");
  ASSERT_NE(dir, nullptr);
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) /
                                      "consumer.ImageMatches.golden.diff.png"));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc != 2) return 2;
  golden = argv[1];
  return RUN_ALL_TESTS();
}
