// Render to texture: tessera's own pipeline draws into a cube's faces and a 2D texture's level
// through colour-target views (render_to_texture.h), and later lookups read what was drawn.
//
// The cube test draws a closed box around the cube's centre whose colour at every point is an
// analytic function of the direction from the centre, c(d) = 0.5 + 0.5 normalize(d); whatever
// the box's shape, a correct face view makes the cube a map of c, so a lookup in direction d must
// return c(d) up to the texel size. A face drawn flipped, rotated or onto the wrong face reads the
// colour of another direction.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/render_to_texture.h"
#include "tessera/shading/color.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;

namespace {

using Q = simd::qfloat;
using V3 = glm::vec<3, Q>;

template <class T>
struct WorldVaryings {
  glm::vec<3, T> world;  // position relative to the cube's centre
};

struct WorldVS {
  const glm::vec3* positions;
  glm::mat4 viewProj;
  WorldVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = viewProj * glm::vec4(positions[i], 1.0f);
    return {positions[i]};
  }
};

// c(d) = 0.5 + 0.5 normalize(d): every direction its own colour, each component in [0, 1].
struct DirectionFS {
  template <class T>
  void operator()(const WorldVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<3, T> n = glm::normalize(in.world);
    const T half(0.5f);
    frag.color = glm::vec<4, T>(half + half * n.x, half + half * n.y, half + half * n.z, T(1.0f));
  }
};

glm::vec4 directionColor(glm::vec3 d) {
  const glm::vec3 n = glm::normalize(d);
  return glm::vec4(0.5f + 0.5f * n, 1.0f);
}

// An axis-aligned box around the origin that is not a cube and not centred, so that its edges and
// corners fall inside the faces' images and its triangles cross the faces' frusta.
std::vector<glm::vec3> boxTriangles() {
  const glm::vec3 lo(-1.0f, -1.5f, -0.7f), hi(2.0f, 1.0f, 3.0f);
  auto corner = [&](int i) {
    return glm::vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
  };
  // Each side as a quad of corner indices; the winding does not matter (no culling).
  const int sides[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  std::vector<glm::vec3> v;
  for (const auto& s : sides) {
    for (int k : {s[0], s[1], s[2], s[0], s[2], s[3]}) v.push_back(corner(k));
  }
  return v;
}

// Draws the box into every face of `cube`'s level 0 with the face views of render_to_texture.h.
void renderCube(TextureCube& cube, Convention convention) {
  const std::vector<glm::vec3> box = boxTriangles();
  DepthTarget depth(cube.size(), cube.size());
  DrawCall call;
  call.state.convention = convention;
  call.state.depth = {true, true, CompareOp::less};
  call.vertexCount = uint32_t(box.size());
  for (int f = 0; f < 6; ++f) {
    ColorTarget face = renderTarget(cube, CubeFace(f));
    face.clear(glm::vec4(0.0f));  // a texel left undrawn reads black, far from every c(d)
    depth.clear(1.0f);
    const glm::mat4 viewProj =
        cubeFaceProjection(0.05f, 20.0f, convention) * cubeFaceView(CubeFace(f), glm::vec3(0.0f));
    draw(call, Framebuffer{&face, &depth}, WorldVS{box.data(), viewProj}, DirectionFS{});
  }
}

CubeSampler cubeSampler(Filter filter) {
  CubeSampler s;
  s.sampler.magFilter = s.sampler.minFilter = filter;
  s.sampler.mipmapMode = MipmapMode::nearest;
  return s;
}

glm::vec4 lookup(const TextureCube& cube, const CubeSampler& s, glm::vec3 d, float lod = 0.0f) {
  const glm::vec<4, Q> c = textureLod(cube, s, V3(Q(d.x), Q(d.y), Q(d.z)), Q(lod));
  return glm::vec4(c.x[0], c.y[0], c.z[0], c.w[0]);
}

// Directions from a low-discrepancy sequence (Roberts' R3) over [-1, 1]^3, whose face
// coordinates are at least `margin` (in units of the face's half-width) inside the face.
std::vector<glm::vec3> directionsAwayFromEdges(int count, float margin) {
  const double g = 1.2207440846057596;  // the plastic number's 3D analogue: x^4 = x + 1
  const double a[3] = {1.0 / g, 1.0 / (g * g), 1.0 / (g * g * g)};
  std::vector<glm::vec3> out;
  for (int n = 1; int(out.size()) < count; ++n) {
    glm::vec3 d;
    for (int k = 0; k < 3; ++k) {
      const double x = 0.5 + a[k] * n;
      d[k] = float(2.0 * (x - std::floor(x)) - 1.0);
    }
    const CubeCoords c = cubeFaceCoords(d);
    if (c.absRc < 0.05f) continue;
    if (std::abs(c.sc / c.absRc) > 1.0f - margin || std::abs(c.tc / c.absRc) > 1.0f - margin)
      continue;
    out.push_back(d);
  }
  return out;
}

std::string show(glm::vec3 v) {
  std::string s = "(";
  for (int k = 0; k < 3; ++k) {
    s += std::to_string(v[k]);
    s += k < 2 ? ", " : ")";
  }
  return s;
}

float maxAbsDiff(glm::vec4 a, glm::vec4 b) {
  const glm::vec4 d = glm::abs(a - b);
  return std::max(std::max(d.x, d.y), std::max(d.z, d.w));
}

}  // namespace

// A lookup in direction d returns c(d). The tolerances come from the texel size h = 2 / size in
// face coordinates (a, b) = (sc, tc) / |rc|. The unit direction n(a, b) = (a, b, 1) / |(a, b, 1)|
// has |dn| <= |d(a, b)| (its Jacobian is the projection I - n n^T divided by |(a, b, 1)| >= 1), so
// a nearest lookup, which reads the texel centre at most h / 2 away on each axis, is off by at
// most |dn| <= h / sqrt(2) in direction and 0.5 h / sqrt(2) in each colour component. A bilinear
// lookup inside a face is off by at most (h^2 / 8) (max |f_aa| + max |f_bb|); every second
// derivative of every component of n is at most 1 in magnitude over a face (n_z's is
// (2 a^2 - 1 - b^2) / |(a, b, 1)|^5, 1 at the centre), so a colour component is off by at most
// 0.5 (h^2 / 8) 2 = h^2 / 8. Both are far below what a misplaced face costs (~0.1 and more).
TEST(RenderToTexture, CubeFacesHoldTheColourOfTheirDirections) {
  const int size = 32;
  const float h = 2.0f / float(size);
  const float nearestTol = 0.5f * h / std::sqrt(2.0f) + 1e-5f;
  const float linearTol = h * h / 8.0f + 1e-5f;
  for (Convention convention : {Convention::vulkan, Convention::gl}) {
    TextureCube cube = TextureCube::create(Format::rgba32Float, size);
    renderCube(cube, convention);
    const char* conv = convention == Convention::vulkan ? "vulkan" : "gl";
    // Every texel of level 0 is drawn: the box surrounds the centre.
    for (int f = 0; f < 6; ++f)
      for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) ASSERT_EQ(cube.texel(f, 0, x, y).w, 1.0f) << f;
    float worstNearest = 0.0f, worstLinear = 0.0f;
    // Nearest: at least one texel inside the face; linear: one and a half, so that the 2x2
    // footprint stays inside the face too.
    for (glm::vec3 d : directionsAwayFromEdges(3000, h)) {
      const float e = maxAbsDiff(lookup(cube, cubeSampler(Filter::nearest), d), directionColor(d));
      worstNearest = std::max(worstNearest, e);
      ASSERT_LE(e, nearestTol) << conv << " nearest, direction " << show(d);
    }
    for (glm::vec3 d : directionsAwayFromEdges(3000, 1.5f * h)) {
      const float e = maxAbsDiff(lookup(cube, cubeSampler(Filter::linear), d), directionColor(d));
      worstLinear = std::max(worstLinear, e);
      ASSERT_LE(e, linearTol) << conv << " linear, direction " << show(d);
    }
    std::cout << conv << ": worst nearest error " << worstNearest << " (bound " << nearestTol
              << "), worst linear error " << worstLinear << " (bound " << linearTol << ")\n";
  }
}

// The example from the brief, and each face with its two minor components of distinct size and
// sign in all four sign combinations: a face flipped in s or t, transposed or rotated, or drawn
// onto another face, changes which components are above 0.5 or their order.
TEST(RenderToTexture, CubeFacesAreNotFlippedOrRotated) {
  const int size = 32;
  const float tol = 0.5f * (2.0f / float(size)) / std::sqrt(2.0f) + 1e-5f;
  TextureCube cube = TextureCube::create(Format::rgba32Float, size);
  renderCube(cube, Convention::vulkan);
  const CubeSampler s = cubeSampler(Filter::nearest);

  const glm::vec4 c = lookup(cube, s, glm::vec3(1.0f, 0.5f, 0.2f));
  EXPECT_GT(c.r, c.g);
  EXPECT_GT(c.g, c.b);
  EXPECT_GT(c.b, 0.5f);
  EXPECT_LE(maxAbsDiff(c, directionColor(glm::vec3(1.0f, 0.5f, 0.2f))), tol);

  for (int axis = 0; axis < 3; ++axis) {
    for (float major : {1.0f, -1.0f}) {
      for (int signs = 0; signs < 4; ++signs) {
        glm::vec3 d;
        d[axis] = major;
        d[(axis + 1) % 3] = signs & 1 ? -0.5f : 0.5f;
        d[(axis + 2) % 3] = signs & 2 ? -0.2f : 0.2f;
        const glm::vec4 got = lookup(cube, s, d);
        for (int k = 0; k < 3; ++k)
          EXPECT_EQ(got[k] > 0.5f, d[k] > 0.0f) << "direction " << show(d) << " component " << k;
        EXPECT_LE(maxAbsDiff(got, directionColor(d)), tol) << "direction " << show(d);
      }
    }
  }
}

// generateMipmaps after rendering: the 2x2 box chain of a 32 x 32 face averages 4^5 texels, so
// its 1x1 level is the face's mean, to float rounding (five levels of (a + b) + (c + d) times
// 1/4, a few ulp of values below 1).
TEST(RenderToTexture, CubeMipmapsAreRebuiltFromTheRenderedLevel) {
  const int size = 32;
  TextureCube cube = TextureCube::create(Format::rgba32Float, size);
  const uint8_t* before = static_cast<const uint8_t*>(cube.levelData(CubeFace::posX, 0));
  renderCube(cube, Convention::vulkan);
  cube.generateMipmaps();
  ASSERT_EQ(cube.levels(), 6);
  // A full chain keeps its storage: a view taken before is still valid.
  EXPECT_EQ(static_cast<const uint8_t*>(cube.levelData(CubeFace::posX, 0)), before);
  const int last = cube.levels() - 1;
  for (int f = 0; f < 6; ++f) {
    glm::dvec4 mean(0.0);
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) mean += glm::dvec4(cube.texel(f, 0, x, y));
    mean /= double(size * size);
    const glm::vec4 got = cube.texel(f, last, 0, 0);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(got[k], mean[k], 1e-6) << "face " << f << " ch " << k;
    // And the lookup reads it: textureLod at the last level returns that texel.
    const glm::vec3 centre[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                 {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    EXPECT_EQ(lookup(cube, cubeSampler(Filter::nearest), centre[f], float(last)), got) << f;
  }
}

namespace {

template <class T>
struct UvVaryings {
  glm::vec<2, T> uv;
};

struct UvVertex {
  glm::vec2 clip;
  glm::vec2 uv;
};

// Two triangles covering the target, uv = 0 at the top-left corner and 1 at the bottom-right
// (Vulkan convention: clip y = -1 is row 0).
std::vector<UvVertex> fullScreen() {
  std::vector<UvVertex> v;
  for (glm::vec2 p : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(-1, 1), glm::vec2(1, -1),
                      glm::vec2(1, 1), glm::vec2(-1, 1)})
    v.push_back({p, 0.5f * (p + 1.0f)});
  return v;
}

struct UvVS {
  const UvVertex* vertices;
  UvVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = glm::vec4(vertices[i].clip, 0.5f, 1.0f);
    return {vertices[i].uv};
  }
};

// The first pass's picture: linear in u and v, so a box mip level is the function at its texel
// centres.
glm::vec4 gradient(glm::vec2 uv) {
  return glm::vec4(uv.x, uv.y, 1.0f - 0.5f * (uv.x + uv.y), 1.0f);
}

struct GradientFS {
  template <class T>
  void operator()(const UvVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(in.uv.x, in.uv.y, T(1.0f) - T(0.5f) * (in.uv.x + in.uv.y), T(1.0f));
  }
};

// The second pass: reads the rendered texture at an explicit level.
struct SampleFS {
  const Texture2D* tex;
  Sampler sampler;
  float lod;
  template <class T>
  void operator()(const UvVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = textureLod(*tex, sampler, in.uv, T(lod));
  }
};

}  // namespace

// Draw into level 0 of an sRGB texture, rebuild its mips, then sample levels 0 and 1 in a second
// draw into an ordinary rgba32Float target. Level 0's texels are the gradient at their centres,
// sRGB-encoded: at most half a code off in linear terms, where a code is at most 0.0090 (the
// decoding curve is steepest at code 255: 2.4 / 1.055 * 1^1.4 / 255 = 0.00892). Level 1's texels
// average four of them and are encoded again: one code at most.
TEST(RenderToTexture, TextureRenderedInOneDrawIsSampledInTheNext) {
  const int size = 64;
  Texture2D tex = Texture2D::create(Format::rgba8Srgb, size, size);
  const std::vector<UvVertex> quad = fullScreen();
  DrawCall call;
  call.vertexCount = uint32_t(quad.size());
  {
    ColorTarget level0 = renderTarget(tex, 0);
    EXPECT_FALSE(level0.ownsPixels());
    draw(call, Framebuffer{&level0, nullptr}, UvVS{quad.data()}, GradientFS{});
  }
  tex.generateMipmaps();

  Sampler nearest;
  nearest.magFilter = nearest.minFilter = Filter::nearest;
  nearest.mipmapMode = MipmapMode::nearest;
  const float code = 2.4f / 1.055f / 255.0f;
  for (int level : {0, 1}) {
    const int n = size >> level;
    ColorTarget out(n, n, Format::rgba32Float);
    draw(call, Framebuffer{&out, nullptr}, UvVS{quad.data()},
         SampleFS{&tex, nearest, float(level)});
    const float tol = (level == 0 ? 0.5f : 1.0f) * code + 1e-6f;
    float worst = 0.0f;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const glm::vec2 centre((float(x) + 0.5f) / float(n), (float(y) + 0.5f) / float(n));
        const float e = maxAbsDiff(out.read(x, y), gradient(centre));
        worst = std::max(worst, e);
        ASSERT_LE(e, tol) << "level " << level << " pixel " << x << ", " << y;
      }
    std::cout << "level " << level << ": worst error " << worst << " (bound " << tol << ")\n";
  }
}

// A view writes its own level and nothing else: clear() of level 1 leaves levels 0 and 2 as they
// were (an owning target has padding after its last row; a view has none).
TEST(RenderToTexture, ViewsWriteOnlyTheirLevel) {
  for (Format format : {Format::rgba8Unorm, Format::rgba8Srgb, Format::rgba32Float}) {
    for (int32_t w : {7, 8}) {  // 7: an odd number of 4-byte texels, 4-byte aligned only
      Texture2D tex = Texture2D::create(format, w, 5);
      ColorTarget view = renderTarget(tex, 1);
      EXPECT_EQ(view.width(), tex.width(1));
      EXPECT_EQ(view.height(), tex.height(1));
      EXPECT_EQ(view.format(), format);
      EXPECT_EQ(view.sizeBytes(),
                size_t(tex.width(1)) * size_t(tex.height(1)) * bytesPerPixel(format));
      view.clear(glm::vec4(1.0f, 0.0f, 1.0f, 1.0f));
      for (int level = 0; level < tex.levels(); ++level)
        for (int y = 0; y < tex.height(level); ++y)
          for (int x = 0; x < tex.width(level); ++x) {
            const glm::vec4 expected =
                level == 1 ? glm::vec4(1.0f, 0.0f, 1.0f, 1.0f) : glm::vec4(0.0f);
            ASSERT_EQ(tex.texel(level, x, y), expected)
                << formatName(format) << " width " << w << " level " << level << " " << x << ", "
                << y;
          }
    }
  }
}

// clear() fills every pixel when the pixels are not a whole number of 8-byte words (an odd
// number of 4-byte pixels), owned or viewed.
TEST(RenderToTexture, ClearFillsOddPixelCounts) {
  ColorTarget owner(3, 3, Format::rgba8Unorm);
  owner.clear(glm::vec4(1.0f));
  EXPECT_EQ(owner.read(2, 2), glm::vec4(1.0f));
  Texture2D tex = Texture2D::create(Format::rgba8Srgb, 3, 3, false);
  ColorTarget view = renderTarget(tex);
  view.clear(glm::vec4(1.0f));
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) EXPECT_EQ(tex.texel(0, x, y), glm::vec4(1.0f)) << x << ", " << y;
}

// Copies: an owning target's copy owns a copy of its pixels; a view's copy views the same ones.
TEST(RenderToTexture, CopiesOfViewsShareTheirPixels) {
  ColorTarget owner(4, 4, Format::rgba8Unorm);
  ColorTarget copy = owner;
  copy.clear(glm::vec4(1.0f));
  EXPECT_TRUE(copy.ownsPixels());
  EXPECT_NE(copy.data(), owner.data());
  EXPECT_EQ(owner.read(3, 3), glm::vec4(0.0f));
  const uint8_t* pixels = copy.data();
  ColorTarget moved = std::move(copy);
  EXPECT_EQ(moved.data(), pixels);
  EXPECT_EQ(moved.read(3, 3), glm::vec4(1.0f));

  Texture2D tex = Texture2D::create(Format::rgba32Float, 4, 4, false);
  ColorTarget view = renderTarget(tex);
  ColorTarget viewCopy = view;
  EXPECT_EQ(viewCopy.data(), view.data());
  viewCopy.clear(glm::vec4(0.25f));
  EXPECT_EQ(tex.texel(0, 2, 3), glm::vec4(0.25f));
  EXPECT_EQ(view.read(2, 3), glm::vec4(0.25f));
}

// Formats whose texture storage is not a colour target's, levels and faces outside the texture,
// and non-renderable target formats are refused with a message naming the problem.
TEST(RenderToTexture, RefusesWhatItCannotView) {
  auto messageOf = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  for (Format format : {Format::r8Unorm, Format::rg8Unorm, Format::r16Unorm, Format::rgba16Unorm,
                        Format::r16Float, Format::rgba16Float, Format::r32Float}) {
    Texture2D tex = Texture2D::create(format, 8, 8);
    const std::string m = messageOf([&] { renderTarget(tex, 0); });
    EXPECT_NE(m.find(formatName(format)), std::string::npos) << m;
    TextureCube cube = TextureCube::create(format, 8);
    EXPECT_THROW(renderTarget(cube, CubeFace::negY), std::invalid_argument) << formatName(format);
  }
  Texture2D tex = Texture2D::create(Format::rgba8Unorm, 8, 4);
  ASSERT_EQ(tex.levels(), 4);
  EXPECT_NO_THROW(renderTarget(tex, 3));
  const std::string m = messageOf([&] { renderTarget(tex, 4); });
  EXPECT_NE(m.find("level 4"), std::string::npos) << m;
  EXPECT_THROW(renderTarget(tex, -1), std::invalid_argument);
  Texture2D single = Texture2D::create(Format::rgba8Unorm, 8, 4, false);
  EXPECT_THROW(renderTarget(single, 1), std::invalid_argument);
  Texture2D empty;
  EXPECT_THROW(renderTarget(empty, 0), std::invalid_argument);

  TextureCube cube = TextureCube::create(Format::rgba32Float, 8);
  EXPECT_NO_THROW(renderTarget(cube, CubeFace::negZ, 3));
  EXPECT_THROW(renderTarget(cube, CubeFace::posX, 4), std::invalid_argument);
  EXPECT_THROW(renderTarget(cube, CubeFace(6), 0), std::invalid_argument);

  EXPECT_NE(messageOf([] { ColorTarget(4, 4, Format::r32Float); }).find("r32Float"),
            std::string::npos);
  float pixels[16];
  EXPECT_THROW(ColorTarget::view(nullptr, 2, 2, Format::rgba32Float), std::invalid_argument);
  EXPECT_THROW(ColorTarget::view(reinterpret_cast<uint8_t*>(pixels) + 2, 1, 1, Format::rgba8Unorm),
               std::invalid_argument);
  EXPECT_THROW(ColorTarget::view(pixels, 2, 2, Format::rgba16Unorm), std::invalid_argument);
  EXPECT_NO_THROW(ColorTarget::view(pixels, 2, 2, Format::rgba8Unorm));
}

// The format type's tables: names, sizes and the two predicates.
TEST(RenderToTexture, OneFormatTypeForTargetsAndTextures) {
  struct Row {
    Format f;
    const char* name;
    size_t bytes;
    bool byteStorage, renderable;
  };
  const Row rows[] = {
      {Format::r8Unorm, "r8Unorm", 1, true, false},
      {Format::rg8Unorm, "rg8Unorm", 2, true, false},
      {Format::rgba8Unorm, "rgba8Unorm", 4, true, true},
      {Format::rgba8Srgb, "rgba8Srgb", 4, true, true},
      {Format::r16Unorm, "r16Unorm", 2, false, false},
      {Format::rgba16Unorm, "rgba16Unorm", 8, false, false},
      {Format::r16Float, "r16Float", 2, false, false},
      {Format::rgba16Float, "rgba16Float", 8, false, true},
      {Format::r32Float, "r32Float", 4, false, false},
      {Format::rgba32Float, "rgba32Float", 16, false, true},
  };
  for (const Row& r : rows) {
    EXPECT_STREQ(formatName(r.f), r.name);
    EXPECT_EQ(bytesPerPixel(r.f), r.bytes) << r.name;
    EXPECT_EQ(isByteFormat(r.f), r.byteStorage) << r.name;
    EXPECT_EQ(isRenderable(r.f), r.renderable) << r.name;
  }
  // Texture2D::create substitutes the missing components: A = 1 without an alpha channel.
  EXPECT_EQ(Texture2D::create(Format::r8Unorm, 2, 2).texel(0, 1, 1), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(Texture2D::create(Format::r32Float, 2, 2).texel(1, 0, 0), glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(Texture2D::create(Format::rgba16Float, 2, 2).texel(0, 0, 0), glm::vec4(0.0f));
}
