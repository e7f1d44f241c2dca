// Tests of tessera::glref, the OpenGL (llvmpipe) reference harness: coverage and row order of the
// read-back, explicit mip upload, integer targets, timing. Each test skips, with the reason, when
// no OpenGL context can be had through EGL (no Mesa, no EGL vendor library).
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <cstdio>
#include <string>
#include <vector>

#include "tessera/glref/glref.h"

// Under AddressSanitizer (TESSERA_SANITIZE=address), LeakSanitizer reports ~56 bytes per EGL
// display initialisation, allocated inside Mesa's driver, which is unloaded by exit so the frames
// are "<unknown module>" and no suppression can name them. Leak checking is off for this binary
// only; ASAN_OPTIONS in the environment still overrides.
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TESSERA_GLREF_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(TESSERA_GLREF_ASAN)
extern "C" const char* __asan_default_options() { return "detect_leaks=0"; }
#endif

namespace tessera::glref {
namespace {

#define TESSERA_GLREF_CONTEXT(ctx)   \
  std::string why_;                  \
  auto ctx = Context::create(&why_); \
  if (!ctx) TESSERA_NO_GL_REFERENCE(why_);

const char* kPositionVS = R"(#version 330 core
layout(location = 0) in vec2 position;
void main() { gl_Position = vec4(position, 0.0, 1.0); }
)";

const char* kWhiteFS = R"(#version 330 core
out vec4 color;
void main() { color = vec4(1.0); }
)";

// Vertices given in window coordinates of a w x h framebuffer (GL: origin lower left, y up).
std::vector<float> toNdc(std::vector<float> window, int w, int h) {
  for (size_t i = 0; i < window.size(); i += 2) {
    window[i] = window[i] / float(w) * 2.0f - 1.0f;
    window[i + 1] = window[i + 1] / float(h) * 2.0f - 1.0f;
  }
  return window;
}

MeshDesc positions2D(const std::vector<float>& xy) {
  MeshDesc d;
  d.vertices = xy.data();
  d.vertexBytes = xy.size() * sizeof(float);
  d.strideBytes = 2 * sizeof(float);
  d.attributes = {Attribute{0, 2, 0}};
  d.vertexCount = uint32_t(xy.size() / 2);
  return d;
}

TEST(glref, RendererIsReported) {
  TESSERA_GLREF_CONTEXT(ctx);
  const std::string renderer = ctx->renderer();
  std::printf("GL_RENDERER = %s\nGL_VERSION = %s (context %d.%d)\n", renderer.c_str(),
              ctx->version().c_str(), ctx->majorVersion(), ctx->minorVersion());
  EXPECT_FALSE(renderer.empty());
  EXPECT_GE(ctx->majorVersion() * 10 + ctx->minorVersion(), 33);
  if (renderer.find("llvmpipe") == std::string::npos)
    std::printf("note: not llvmpipe; the observations in shared/NOTES.md may not apply\n");
}

// A triangle with vertices (1,4), (7,8), (1,8) in window coordinates of an 8x8 target. No pixel
// centre (x + 0.5, y + 0.5) lies on an edge (the diagonal would need 6y - 4x = 19), so coverage is
// the same under every tie rule; the triangle lies in the top half of the picture only, so the
// expected picture also proves that row 0 of the read-back is the top.
TEST(glref, TriangleCoverageAndTopRowFirst) {
  TESSERA_GLREF_CONTEXT(ctx);
  const unsigned fb = ctx->framebuffer(8, 8, ColorFormat::rgba8, false);
  const unsigned prog = ctx->program(kPositionVS, kWhiteFS);
  const std::vector<float> xy = toNdc({1, 4, 7, 8, 1, 8}, 8, 8);
  const unsigned tri = ctx->mesh(positions2D(xy));
  const float black[4] = {0, 0, 0, 0};
  ctx->clear(fb, black);
  ctx->draw(fb, prog, tri, DrawState{});
  const std::vector<uint8_t> px = ctx->readRGBA8(fb);
  ASSERT_EQ(px.size(), 8u * 8u * 4u);
  const char* expected[8] = {
      ".#####..",  // row 0 = top of the picture = GL window row y = 7
      ".####...",  //
      ".##.....",  //
      ".#......",  //
      "........",  //
      "........",  //
      "........",  //
      "........",  // row 7 = bottom = GL y = 0
  };
  std::string got;
  for (int y = 0; y < 8; ++y) {
    for (int x = 0; x < 8; ++x) {
      const uint8_t* p = &px[size_t(y * 8 + x) * 4];
      const bool on = p[0] == 255 && p[1] == 255 && p[2] == 255 && p[3] == 255;
      const bool off = p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 0;
      EXPECT_TRUE(on || off) << "pixel " << x << "," << y << " is neither cleared nor white";
      got += on ? '#' : '.';
    }
    got += '\n';
  }
  std::string want;
  for (const char* row : expected) want += std::string(row) + '\n';
  EXPECT_EQ(got, want);
}

// Two mip levels with different content; textureLod picks the level, so level 1 reads back only
// if the explicit upload of level 1 (and GL_TEXTURE_MAX_LEVEL = 1) worked.
TEST(glref, ExplicitMipLevelsAreSampledWithTextureLod) {
  TESSERA_GLREF_CONTEXT(ctx);
  std::vector<uint8_t> level0(4 * 4 * 4), level1(2 * 2 * 4);
  for (size_t i = 0; i < level0.size(); i += 4) {
    level0[i + 0] = 255, level0[i + 1] = 0, level0[i + 2] = 0, level0[i + 3] = 255;  // red
  }
  for (size_t i = 0; i < level1.size(); i += 4) {
    level1[i + 0] = 0, level1[i + 1] = 255, level1[i + 2] = 0, level1[i + 3] = 255;  // green
  }
  SamplerDesc s;  // GL_LINEAR_MIPMAP_LINEAR
  const unsigned tex = ctx->texture2D({{4, 4, level0.data()}, {2, 2, level1.data()}}, GL_RGBA8, s);
  const unsigned prog = ctx->program(kPositionVS, R"(#version 330 core
uniform sampler2D tex;
uniform float lod;
out vec4 color;
void main() { color = textureLod(tex, gl_FragCoord.xy / 4.0, lod); }
)");
  const unsigned fb = ctx->framebuffer(4, 4, ColorFormat::rgba8, false);
  const std::vector<float> quad = {-1, -1, 1, -1, -1, 1, 1, 1};
  MeshDesc d = positions2D(quad);
  d.mode = GL_TRIANGLE_STRIP;
  const unsigned strip = ctx->mesh(d);
  ctx->bindTexture(0, tex);
  ctx->setUniform(prog, "tex", 0);

  for (float lod : {1.0f, 0.0f}) {
    ctx->setUniform(prog, "lod", lod);
    ctx->draw(fb, prog, strip, DrawState{});
    const std::vector<uint8_t> px = ctx->readRGBA8(fb);
    const uint8_t want[4] = {uint8_t(lod == 1.0f ? 0 : 255), uint8_t(lod == 1.0f ? 255 : 0), 0,
                             255};
    for (size_t i = 0; i < px.size(); i += 4)
      for (int c = 0; c < 4; ++c)
        ASSERT_EQ(px[i + size_t(c)], want[c]) << "lod " << lod << " pixel " << i / 4 << " c" << c;
  }
}

// gl_PrimitiveID + 1 of an indexed two-triangle quad into an r32ui target. Off the diagonal the
// id is known; on it (pixel centres exactly on the shared edge) the tie rule decides, but
// watertightness says each such pixel belongs to exactly one of the two: never 0.
TEST(glref, R32uiPrimitiveIds) {
  TESSERA_GLREF_CONTEXT(ctx);
  // Seen with Mesa 22.3 softpipe (GALLIUM_DRIVER=softpipe): a fragment shader that reads
  // gl_PrimitiveID with no geometry shader writes nothing. A driver bug, not the harness's.
  if (ctx->renderer().find("softpipe") != std::string::npos)
    GTEST_SKIP() << "softpipe drops fragments that read gl_PrimitiveID without a geometry shader";
  const unsigned fb = ctx->framebuffer(8, 8, ColorFormat::r32ui, false);
  const unsigned prog = ctx->program(kPositionVS, R"(#version 330 core
out uint id;
void main() { id = uint(gl_PrimitiveID + 1); }
)");
  const std::vector<float> xy = {-1, -1, 1, -1, 1, 1, -1, 1};
  const uint32_t indices[6] = {0, 1, 2, 0, 2, 3};  // 1: below the diagonal y = x, 2: above
  MeshDesc d = positions2D(xy);
  d.indices = indices;
  d.indexCount = 6;
  const unsigned quad = ctx->mesh(d);
  const float zero[4] = {0, 0, 0, 0};
  ctx->clear(fb, zero);
  ctx->draw(fb, prog, quad, DrawState{});
  const std::vector<uint32_t> ids = ctx->readR32UI(fb);
  ASSERT_EQ(ids.size(), 64u);
  std::string diagonal;
  for (int row = 0; row < 8; ++row) {
    const int y = 7 - row;  // GL window row
    for (int x = 0; x < 8; ++x) {
      const uint32_t id = ids[size_t(row * 8 + x)];
      if (x > y) {
        EXPECT_EQ(id, 1u) << "x " << x << " y " << y;
      } else if (x < y) {
        EXPECT_EQ(id, 2u) << "x " << x << " y " << y;
      } else {
        EXPECT_TRUE(id == 1u || id == 2u) << "diagonal pixel " << x << " has id " << id;
        diagonal += char('0' + id);
      }
    }
  }
  std::printf("ids on the shared edge, GL y = 7..0: %s\n", diagonal.c_str());
}

// A depth-tested draw: the nearer of two overlapping triangles wins whichever comes first, and
// readDepth returns window depth top row first.
TEST(glref, DepthTestAndReadDepth) {
  TESSERA_GLREF_CONTEXT(ctx);
  const unsigned fb = ctx->framebuffer(4, 4, ColorFormat::rgba32f, true);
  const unsigned prog = ctx->program(R"(#version 330 core
layout(location = 0) in vec3 position;
void main() { gl_Position = vec4(position, 1.0); }
)",
                                     R"(#version 330 core
uniform vec4 tint;
out vec4 color;
void main() { color = tint; }
)");
  // Full-screen quads at NDC z = 0.5 (window depth 0.75) then z = -0.5 (window depth 0.25).
  const std::vector<float> farQuad = {-1, -1, 0.5f, 3, -1, 0.5f, -1, 3, 0.5f};
  const std::vector<float> nearQuad = {-1, -1, -0.5f, 3, -1, -0.5f, -1, 3, -0.5f};
  auto mesh3 = [&](const std::vector<float>& v) {
    MeshDesc d;
    d.vertices = v.data();
    d.vertexBytes = v.size() * sizeof(float);
    d.strideBytes = 3 * sizeof(float);
    d.attributes = {Attribute{0, 3, 0}};
    d.vertexCount = 3;
    return ctx->mesh(d);
  };
  const unsigned farMesh = mesh3(farQuad), nearMesh = mesh3(nearQuad);
  const float clearColor[4] = {0, 0, 0, 1};
  ctx->clear(fb, clearColor, 1.0f);
  DrawState s;
  s.depthTest = true;
  const float red[4] = {1, 0, 0, 1}, blue[4] = {0, 0, 1, 1};
  ctx->setUniform(prog, "tint", blue);
  ctx->draw(fb, prog, nearMesh, s);
  ctx->setUniform(prog, "tint", red);
  ctx->draw(fb, prog, farMesh, s);  // fails the depth test everywhere
  const std::vector<float> px = ctx->readRGBA32F(fb);
  for (size_t i = 0; i < px.size(); i += 4) {
    EXPECT_EQ(px[i + 0], 0.0f);
    EXPECT_EQ(px[i + 2], 1.0f);
  }
  for (float z : ctx->readDepth(fb)) EXPECT_NEAR(z, 0.25f, 1e-6f);
}

// An srgb8Alpha8 target stores the encoding of the linear clear colour (GL_FRAMEBUFFER_SRGB is
// on), and readRGBA8 returns the stored codes: linear 0.5 is sRGB code 188.
TEST(glref, SrgbTargetStoresEncodedValues) {
  TESSERA_GLREF_CONTEXT(ctx);
  const unsigned fb = ctx->framebuffer(2, 2, ColorFormat::srgb8Alpha8, false);
  const float half[4] = {0.5f, 0.5f, 0.5f, 0.5f};
  ctx->clear(fb, half);
  const std::vector<uint8_t> px = ctx->readRGBA8(fb);
  EXPECT_NEAR(px[0], 188, 1);
  EXPECT_NEAR(px[3], 128, 1);  // alpha is linear
}

// One texel per face, a different colour each: a direction along each axis reads its face, in the
// order +X, -X, +Y, -Y, +Z, -Z.
TEST(glref, CubeFacesInOrder) {
  TESSERA_GLREF_CONTEXT(ctx);
  std::vector<std::vector<uint8_t>> texels(6);
  std::vector<std::vector<TextureLevel>> faces(6);
  for (int f = 0; f < 6; ++f) {
    texels[size_t(f)] = {uint8_t(40 * (f + 1)), uint8_t(f), 0, 255};
    faces[size_t(f)] = {TextureLevel{1, 1, texels[size_t(f)].data()}};
  }
  SamplerDesc s;
  s.minFilter = GL_NEAREST;
  s.magFilter = GL_NEAREST;
  const unsigned cube = ctx->textureCube(faces, GL_RGBA8, s);
  const unsigned prog = ctx->program(kPositionVS, R"(#version 330 core
uniform samplerCube tex;
uniform vec3 dir;
out vec4 color;
void main() { color = texture(tex, dir); }
)");
  const unsigned fb = ctx->framebuffer(2, 2, ColorFormat::rgba8, false);
  const std::vector<float> xy = {-1, -1, 3, -1, -1, 3};
  const unsigned tri = ctx->mesh(positions2D(xy));
  ctx->bindTexture(0, cube, true);
  ctx->setUniform(prog, "tex", 0);
  const float dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int f = 0; f < 6; ++f) {
    ctx->setUniformVec3(prog, "dir", dirs[f]);
    ctx->draw(fb, prog, tri, DrawState{});
    const std::vector<uint8_t> px = ctx->readRGBA8(fb);
    EXPECT_EQ(px[0], 40 * (f + 1)) << "face " << f;
    EXPECT_EQ(px[1], f) << "face " << f;
  }
}

TEST(glref, CompileErrorsThrowWithTheStage) {
  TESSERA_GLREF_CONTEXT(ctx);
  try {
    ctx->program(kPositionVS, "#version 330 core\nvoid main() { undefined_thing = 1; }\n");
    FAIL() << "expected a compile error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("fragment shader"), std::string::npos) << e.what();
  }
  const unsigned prog = ctx->program(kPositionVS, kWhiteFS);
  EXPECT_THROW(ctx->setUniform(prog, "noSuchUniform", 1.0f), std::invalid_argument);
  EXPECT_FALSE(ctx->hasUniform(prog, "noSuchUniform"));
}

// The surfaceless display is one per process; destroying one Context must leave another working.
TEST(glref, TwoContextsCoexist) {
  TESSERA_GLREF_CONTEXT(a);
  auto b = Context::create();
  ASSERT_TRUE(b);
  const unsigned fbA = a->framebuffer(2, 2, ColorFormat::rgba8, false);
  const unsigned fbB = b->framebuffer(2, 2, ColorFormat::rgba8, false);
  const float one[4] = {1, 1, 1, 1}, zero[4] = {0, 0, 0, 0};
  a->clear(fbA, one);
  b->clear(fbB, zero);
  EXPECT_EQ(a->readRGBA8(fbA)[0], 255);
  b.reset();
  a->clear(fbA, zero);
  EXPECT_EQ(a->readRGBA8(fbA)[0], 0);
}

TEST(glref, TimeFramesReturnsOnePositiveTimePerRepeat) {
  TESSERA_GLREF_CONTEXT(ctx);
  const unsigned fb = ctx->framebuffer(64, 64, ColorFormat::rgba8, false);
  const unsigned prog = ctx->program(kPositionVS, kWhiteFS);
  const std::vector<float> xy = {-1, -1, 3, -1, -1, 3};
  const unsigned tri = ctx->mesh(positions2D(xy));
  const float black[4] = {0, 0, 0, 1};
  int calls = 0;
  const std::vector<double> ms = ctx->timeFrames(3, [&] {
    ++calls;
    ctx->clear(fb, black);
    ctx->draw(fb, prog, tri, DrawState{});
  });
  EXPECT_EQ(calls, 4);  // one warm-up
  ASSERT_EQ(ms.size(), 3u);
  for (double t : ms) EXPECT_GT(t, 0.0);
}

}  // namespace
}  // namespace tessera::glref
