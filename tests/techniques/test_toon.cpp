// toon, the worked example of docs/techniques.md: its functor on one pixel against the formula in
// toon.h, worked out by hand.
#include <gtest/gtest.h>

#include "tessera/raster/fragment.h"
#include "tessera/techniques/technique.h"
#include "tessera/techniques/toon.h"

using namespace tessera;
using namespace tessera::techniques;

TEST(ToonFunctors, TheLightComesInBands) {
  Material m;
  m.baseColorFactor = {1.0f, 0.5f, 0.25f, 1.0f};
  lit::Varyings<float> in{}, zero{};
  in.normal = {0, 0, 1};
  in.color = {1, 1, 1, 1};
  // n.l = 0.8 with 3 bands: floor(2.4) / 3 = 2/3; the colour is base * (0.2 + 0.8 * 2/3).
  const toon::FS fs{&m, glm::normalize(glm::vec3(0.0f, 0.6f, 0.8f)), 0.2f, 3.0f};
  const Fragment<scalar::qfloat> f = shadePixel<lit::Varyings>(fs, in, zero, zero);
  const float k = 0.2f + 0.8f * (2.0f / 3.0f);
  EXPECT_NEAR(f.color.x[0], 1.0f * k, 1e-6f);
  EXPECT_NEAR(f.color.y[0], 0.5f * k, 1e-6f);
  EXPECT_NEAR(f.color.z[0], 0.25f * k, 1e-6f);
  // One band: everything below full light is the ambient floor.
  const toon::FS one{&m, fs.light, 0.2f, 1.0f};
  EXPECT_NEAR(shadePixel<lit::Varyings>(one, in, zero, zero).color.x[0], 0.2f, 1e-6f);
}

TEST(ToonFunctors, IsRegisteredWithItsParameters) {
  const Technique* t = findTechnique("toon");
  ASSERT_NE(t, nullptr);
  const ParameterValues v = parseParameters(*t, {{"bands", "5"}}, false);
  EXPECT_EQ(v.integer("bands"), 5);
  EXPECT_THROW(parseParameters(*t, {{"bands", "2.5"}}, false), ParameterError);
  EXPECT_THROW(parseParameters(*t, {{"bands", "0"}}, false), ParameterError);
}
