// The pixel history of whole scene renders: for every view and a technique of each kind (lit with
// and without an environment, toon, normalmap, emnm, a surface-detail one), a traced frame writes
// the same colour and depth bytes as an untraced one, and the history agrees with the image: the
// last fragment written holds the pixel's final value. Then the text and JSON forms.
#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tessera/raster/target.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/pixel_history.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"

using namespace tessera;
using namespace tessera::scene;

namespace {

const std::string kSource = TESSERA_SOURCE_DIR;
const std::string kModels = kSource + "/scenes/assets/models";

struct Case {
  std::string model;
  View view;
  std::string technique;
  std::map<std::string, std::string> params;
  std::string env;
};

std::string caseName(const Case& c) {
  return c.view == View::shaded ? "technique " + c.technique
                                : "view " + std::string(viewName(c.view));
}

}  // namespace

TEST(PixelHistoryScenes, TracedFramesWriteTheSameBytes) {
  const std::string box = kModels + "/BoxTextured/BoxTextured.gltf";
  const std::string mirror = kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb";
  const std::string env = kSource + "/scenes/assets/envmaps/venice_sunset_1k/venice_sunset_1k.hdr";
  const std::string sphere = kSource + "/scenes/generated/UvSphere.gltf";
  const std::string height = kSource + "/scenes/generated/cobblestones.png";
  std::vector<Case> cases;
  for (View v : {View::basecolor, View::uv, View::normal, View::depth, View::primitive, View::lod,
                 View::overdraw, View::wireframe})
    cases.push_back({box, v, "lit", {}, ""});
  cases.push_back({box, View::shaded, "lit", {}, ""});
  cases.push_back({box, View::shaded, "lit", {}, env});
  cases.push_back({box, View::shaded, "toon", {}, ""});
  cases.push_back({mirror, View::shaded, "normalmap", {}, ""});
  cases.push_back({mirror, View::shaded, "emnm", {}, env});
  cases.push_back({sphere, View::shaded, "relief", {{"height", height}, {"depth", "0.04"}}, ""});
  cases.push_back(
      {sphere, View::shaded, "sphere-trace", {{"height", height}, {"depth", "0.04"}}, ""});
  for (const Case& c : cases) {
    SCOPED_TRACE(caseName(c) + " on " + c.model);
    const Scene scene = loadGltf(c.model);
    RenderSettings settings;
    settings.width = 96;
    settings.height = 72;
    settings.view = c.view;
    settings.technique = c.technique;
    settings.params = c.params;
    if (!c.env.empty())
      settings.environment = std::make_shared<const Environment>(loadEnvironment(c.env, false));
    const SceneRenderer renderer(scene, settings);
    ColorTarget a(96, 72, renderer.targetFormat()), b(96, 72, renderer.targetFormat());
    DepthTarget da(96, 72), db(96, 72);
    renderer.render(a, da);
    // The traced pixel: the covered one nearest the centre (the depth buffer tells which are; the
    // overdraw view, without depth, counts in red).
    int px = -1, py = -1, best = 1 << 30;
    for (int y = 0; y < 72; ++y)
      for (int x = 0; x < 96; ++x) {
        const int d = (x - 48) * (x - 48) + (y - 36) * (y - 36);
        const bool covered =
            c.view == View::overdraw ? a.read(x, y).x > 0.0f : da.read(x, y) < 1.0f;
        if (covered && d < best) px = x, py = y, best = d;
      }
    ASSERT_GE(px, 0) << "nothing drawn";
    PixelTrace trace;
    trace.x = px;
    trace.y = py;
    renderer.render(b, db, {}, &trace);
    EXPECT_TRUE(std::equal(a.data(), a.data() + a.sizeBytes(), b.data()));
    EXPECT_TRUE(std::equal(da.data(), da.data() + 96 * 72, db.data()));
    // Everything is traced but the wireframe's edge overlay, which the history names.
    EXPECT_EQ(trace.untracedDraws.size(), c.view == View::wireframe ? 1u : 0u);
    // The last fragment written at the pixel made its final value.
    const FragmentRecord* last = nullptr;
    for (const FragmentRecord& f : trace.fragments)
      if (f.written) last = &f;
    ASSERT_NE(last, nullptr);
    if (c.view != View::wireframe) {
      EXPECT_EQ(last->colorAfter, b.read(px, py));
    }
    EXPECT_FALSE(last->varyings.empty());
    EXPECT_EQ(last->ddx.size(), last->varyings.size());
    if (c.view == View::shaded || c.view == View::basecolor) {
      EXPECT_FALSE(last->lookups.empty());
    }
    if (c.technique == "sphere-trace") {
      // Its distance volume is read by 3D lookups: their weights are the trilinear filter's.
      size_t volumes = 0;
      for (const TextureLookup& l : last->lookups) {
        if (l.kind != TextureLookup::Kind::texture3D) continue;
        ++volumes;
        float total = 0.0f;
        for (const TexelRead& t : l.texels) total += t.weight;
        EXPECT_NEAR(total, 1.0f, 1e-5f);
        EXPECT_EQ(l.texels.size(), 8u);
      }
      EXPECT_GT(volumes, 0u);
    }
  }
}

TEST(PixelHistoryScenes, TextAndJsonTellTheSameHistory) {
  const Scene scene = loadGltf(kModels + "/BoxTextured/BoxTextured.gltf");
  RenderSettings settings;
  settings.width = 96;
  settings.height = 72;
  const SceneRenderer renderer(scene, settings);
  ColorTarget color(96, 72, renderer.targetFormat());
  DepthTarget depth(96, 72);
  PixelTrace trace;
  trace.x = 48;
  trace.y = 36;
  renderer.render(color, depth, {}, &trace);
  PixelHistoryFrame frame;
  frame.width = 96;
  frame.height = 72;
  frame.format = color.format();
  frame.shading = "technique lit";
  frame.drawLabels = renderer.drawLabels();
  frame.finalColor = color.read(48, 36);
  ASSERT_EQ(frame.drawLabels.size(), 1u);
  EXPECT_NE(frame.drawLabels[0].find("mesh \"Mesh\""), std::string::npos) << frame.drawLabels[0];

  const std::string text = pixelHistoryText(trace, frame);
  EXPECT_NE(text.find("pixel (48, 36) of 96x72"), std::string::npos) << text;
  EXPECT_NE(text.find("written: primitive"), std::string::npos) << text;
  EXPECT_NE(text.find("texture lookup 1: 2D"), std::string::npos) << text;
  // The box's back faces behind the pixel are culled there (default back-face culling).
  EXPECT_NE(text.find("culled (back-facing)"), std::string::npos) << text;

  const nlohmann::json j = nlohmann::json::parse(pixelHistoryJson(trace, frame));
  EXPECT_EQ(j["pixel"], nlohmann::json({48, 36}));
  const nlohmann::json& h = j["history"];
  ASSERT_EQ(h.size(), trace.fragments.size() + trace.helpers.size() + trace.missed.size());
  size_t written = 0;
  for (const nlohmann::json& e : h) {
    if (e["outcome"] != "written") continue;
    ++written;
    const nlohmann::json after = e["color_after"];
    EXPECT_EQ(after[0].get<float>(), frame.finalColor.x);
    ASSERT_FALSE(e["texture_lookups"].empty());
    float total = 0.0f;
    for (const nlohmann::json& t : e["texture_lookups"][0]["texels"])
      total += t["weight"].get<float>();
    EXPECT_NEAR(total, 1.0f, 1e-6f);
  }
  EXPECT_EQ(written, 1u);
}
