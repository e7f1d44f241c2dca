// What the technique tests against llvmpipe share: a frame rendered by tessera and by the
// technique's GLSL twin on llvmpipe (tessera::glref::SceneGL draws what SceneRenderer prepared),
// compared pixel by pixel, and the skip for a machine without the GL reference.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "glref/gl_or_skip.h"
#include "tessera/glref/scene_gl.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/render.h"

namespace tessera::test {

using namespace tessera::scene;

struct Agreement {
  size_t pixels = 0;
  size_t within1 = 0, within4 = 0;  // largest channel difference <= 1/255, <= 4/255
  float maxDiff = 0.0f;
  double meanDiff = 0.0;
  double fraction1() const { return double(within1) / double(pixels); }
  double fraction4() const { return double(within4) / double(pixels); }
};

/// Renders `rs` with tessera and with the technique's GLSL on llvmpipe and compares the linear
/// RGBA32F results, every pixel (clamped to 0..1 first, as an 8-bit display would see them; the
/// environment's HDR values above 1 compare as 1).
Agreement compareWithGlsl(glref::Context& gl, const Scene& s, RenderSettings rs, const char* what) {
  rs.convention = Convention::gl;
  SceneRenderer r(s, rs);
  ColorTarget color(rs.width, rs.height, r.targetFormat());
  DepthTarget depth(rs.width, rs.height);
  r.render(color, depth);
  glref::SceneGL ref(gl, s, rs);
  ref.render();
  const std::vector<float> g = ref.readFloat();
  Agreement a;
  int worstX = 0, worstY = 0;
  for (int y = 0; y < rs.height; ++y)
    for (int x = 0; x < rs.width; ++x) {
      const glm::vec4 t = color.read(x, y);
      const float* q = &g[(size_t(y) * size_t(rs.width) + size_t(x)) * 4];
      float d = 0.0f;
      for (int c = 0; c < 4; ++c)
        d = std::max(d, std::abs(std::clamp(t[c], 0.0f, 1.0f) - std::clamp(q[c], 0.0f, 1.0f)));
      ++a.pixels;
      a.within1 += d <= 1.0f / 255.0f;
      a.within4 += d <= 4.0f / 255.0f;
      a.meanDiff += d;
      if (d > a.maxDiff) a.maxDiff = d, worstX = x, worstY = y;
    }
  a.meanDiff /= double(a.pixels);
  std::printf(
      "%s vs its GLSL on llvmpipe, %s (%dx%d): %.4f%% of pixels within 1/255, %.4f%% within "
      "4/255, mean difference %.2e, largest %.4f (%.1f/255) at (%d, %d)\n",
      rs.technique.c_str(), what, rs.width, rs.height, 100.0 * a.fraction1(), 100.0 * a.fraction4(),
      a.meanDiff, a.maxDiff, a.maxDiff * 255.0f, worstX, worstY);
  return a;
}

}  // namespace tessera::test

#define GL_OR_SKIP(gl)                     \
  std::string why_;                        \
  auto gl = glref::Context::create(&why_); \
  if (!gl) TESSERA_NO_GL_REFERENCE(why_);
