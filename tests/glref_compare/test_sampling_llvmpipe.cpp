// Texture sampling against Mesa llvmpipe: the same geometry, matrices and texels drawn by tessera
// (Convention::gl, GL-style projection) and by GLSL on llvmpipe at the same size, both read back
// top row first, compared pixel by pixel.
//
//   (a) a trilinear, repeating RGBA8 texture on a plane seen at a grazing angle;
//   (b) a mirror sphere reflecting a seamless cube map (reflect(view, normal)).
//
// Mip chains are built on the CPU and uploaded level by level, so both renderers sample identical
// texels; every level has distinct content (its blue or green channel encodes the level), so a
// wrong level shows. Colours must agree within 2/255 on at least 99% of the pixels both cover;
// the LOD is compared separately (tessera's textureQueryLod(...).y against GLSL's
// textureQueryLod(...).y, in float targets) within 0.05 levels. llvmpipe filters 8-bit texels with
// reduced-precision weights and computes its LOD 0 to 0.04 levels low (shared/NOTES.md), which is
// what the tolerances allow for. The statistics are printed for ctest -V.
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "tessera/glref/glref.h"
#include "tessera/raster/pipeline.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture_cube.h"

using namespace tessera;

namespace {

constexpr int kW = 256, kH = 256;

// --- Statistics
// ------------------------------------------------------------------------------------

struct ColorStats {
  int covered = 0, onlyOne = 0;  // pixels both cover; pixels only one of them covers
  std::vector<int> diff;         // per covered pixel: largest channel difference in 1/255 steps
  int within(int tol) const {
    return int(std::count_if(diff.begin(), diff.end(), [&](int d) { return d <= tol; }));
  }
  int percentile(double p) const {
    std::vector<int> d = diff;
    std::sort(d.begin(), d.end());
    return d.empty() ? 0 : d[std::min(d.size() - 1, size_t(p * double(d.size())))];
  }
  void print(const std::string& what) const {
    const int mx = diff.empty() ? 0 : *std::max_element(diff.begin(), diff.end());
    double mean = 0;
    for (int d : diff) mean += d;
    mean /= std::max<size_t>(1, diff.size());
    std::cout << std::fixed << std::setprecision(3) << what << ": " << covered
              << " pixels covered by both (" << onlyOne << " by one only); colour difference in "
              << "1/255: max " << mx << ", mean " << mean << ", median " << percentile(0.5)
              << ", p99 " << percentile(0.99) << ", p99.9 " << percentile(0.999)
              << "; within 1: " << 100.0 * within(1) / std::max(1, covered)
              << "%, within 2: " << 100.0 * within(2) / std::max(1, covered) << "%\n";
  }
};

ColorStats compareRGBA8(const ColorTarget& t, const std::vector<uint8_t>& gl,
                        std::vector<int>* perPixel = nullptr) {
  ColorStats s;
  if (perPixel) perPixel->assign(size_t(kW) * kH, -1);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const glm::u8vec4 a = t.read8(x, y);
      const uint8_t* b = &gl[(size_t(y) * kW + size_t(x)) * 4];
      const bool ca = a.w == 255, cb = b[3] == 255;  // alpha 255: covered (cleared to 0)
      if (ca != cb) ++s.onlyOne;
      if (!ca || !cb) continue;
      int d = 0;
      for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a[c]) - int(b[c])));
      s.diff.push_back(d);
      ++s.covered;
      if (perPixel) (*perPixel)[size_t(y) * kW + size_t(x)] = d;
    }
  return s;
}

struct LodStats {
  int n = 0, over = 0;
  double maxAbs = 0, meanAbs = 0, meanSigned = 0;
  void print(const std::string& what, double tol) const {
    std::cout << std::fixed << std::setprecision(4) << what << ": " << n
              << " pixels, |tessera - llvmpipe| max " << maxAbs << ", mean " << meanAbs
              << ", mean signed " << meanSigned << " levels; " << over << " beyond " << tol << "\n";
  }
};

// Channel 0 of both float targets (lambda'), over the pixels both cover (alpha 1).
LodStats compareLod(const ColorTarget& t, const std::vector<float>& gl, double tol) {
  LodStats s;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const glm::vec4 a = t.read(x, y);
      const float* b = &gl[(size_t(y) * kW + size_t(x)) * 4];
      if (a.w != 1.0f || b[3] != 1.0f) continue;
      const double d = double(a.x) - double(b[0]);
      s.maxAbs = std::max(s.maxAbs, std::abs(d));
      s.meanAbs += std::abs(d);
      s.meanSigned += d;
      s.over += std::abs(d) > tol;
      ++s.n;
    }
  s.meanAbs /= std::max(1, s.n);
  s.meanSigned /= std::max(1, s.n);
  return s;
}

// A triangle wave 0..half..0 of period 2 * half.
int tri(int k, int half) {
  const int t = k % (2 * half);
  return t < half ? t : 2 * half - t;
}

/// A mip chain built on the CPU: level 0 as given, levels 1.. as 2x2 box averages of the level
/// above (kept in float, quantized once when stored), and channel `levelChannel` replaced on
/// every level by levelValue(level) so that every level is distinct. Adjacent levels then differ
/// by about one such step at the same texture coordinate, which bounds what an LOD difference of
/// 0.04 can change.
std::vector<std::vector<glm::vec4>> boxChain(std::vector<glm::vec4> level0, int size,
                                             int levelChannel, float (*levelValue)(int)) {
  std::vector<std::vector<glm::vec4>> levels;
  std::vector<glm::vec4> cur = std::move(level0);
  int n = size;
  for (int l = 0;; ++l) {
    std::vector<glm::vec4> withBlue = cur;
    for (glm::vec4& c : withBlue) c[levelChannel] = levelValue(l);
    levels.push_back(withBlue);
    if (n == 1) break;
    const int m = n / 2;
    std::vector<glm::vec4> next(size_t(m) * size_t(m));
    auto at = [&](int x, int y) { return cur[size_t(y) * size_t(n) + size_t(x)]; };
    for (int y = 0; y < m; ++y)
      for (int x = 0; x < m; ++x)
        next[size_t(y * m + x)] = ((at(2 * x, 2 * y) + at(2 * x + 1, 2 * y)) +
                                   (at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1))) *
                                  0.25f;
    cur = std::move(next);
    n = m;
  }
  return levels;
}

/// The RGBA8 bytes of one level of a byte-format Texture2D, exactly as tessera stores them.
std::vector<uint8_t> levelBytes(const Texture2D& t, int level) {
  const MipLevel& m = t.level(level);
  std::vector<uint8_t> out;
  for (size_t i = 0; i < size_t(m.width) * size_t(m.height); ++i) {
    const uint32_t p = t.bytes()[m.offset + i];
    out.insert(out.end(), {uint8_t(p), uint8_t(p >> 8), uint8_t(p >> 16), uint8_t(p >> 24)});
  }
  return out;
}

class glref_compare : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    gl_ = glref::Context::create(&why);
    if (!gl_) TESSERA_NO_GL_REFERENCE(why);
    if (gl_->majorVersion() * 10 + gl_->minorVersion() < 40)
      GTEST_SKIP() << "textureQueryLod needs GL 4.0; context is " << gl_->version();
    std::cout << "reference: " << gl_->renderer() << ", " << gl_->version() << "\n";
  }
  std::unique_ptr<glref::Context> gl_;
};

// --- (a) A trilinear plane at a grazing angle ---------------------------------------------------

struct PlaneVertex {
  glm::vec3 position;
  glm::vec2 uv;
};
template <class T>
struct PlaneVaryings {
  glm::vec<2, T> uv;
};
struct PlaneVS {
  const PlaneVertex* v;
  glm::mat4 mvp;
  PlaneVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = mvp * glm::vec4(v[i].position, 1.0f);
    return {v[i].uv};
  }
};
struct PlaneFS {
  const Texture2D* tex;
  Sampler s;
  template <class T>
  void operator()(const PlaneVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = texture(*tex, s, in.uv);
  }
};
struct PlaneLodFS {
  const Texture2D* tex;
  Sampler s;
  template <class T>
  void operator()(const PlaneVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<2, T> q = textureQueryLod(*tex, s, in.uv);
    frag.color = glm::vec<4, T>(q.y, q.x, T(0.0f), T(1.0f));
  }
};

const char* kPlaneVS = R"(#version 400 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 uv;
uniform mat4 mvp;
out vec2 vUv;
void main() { gl_Position = mvp * vec4(position, 1.0); vUv = uv; })";
const char* kPlaneFS = R"(#version 400 core
uniform sampler2D tex;
in vec2 vUv;
out vec4 color;
void main() { color = texture(tex, vUv); })";
const char* kPlaneLodFS = R"(#version 400 core
uniform sampler2D tex;
in vec2 vUv;
out vec4 color;
void main() { vec2 q = textureQueryLod(tex, vUv); color = vec4(q.y, q.x, 0.0, 1.0); })";

}  // namespace

TEST_F(glref_compare, TrilinearPlaneAtAGrazingAngle) {
  // 256x256, 9 levels: R and G triangle waves of period 128 texels (2/255 per texel) at level 0,
  // box-filtered below; B = (16 + 20 l) / 255 on level l.
  const int size = 256;
  std::vector<glm::vec4> level0;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      level0.push_back(
          glm::vec4(float(64 + 2 * tri(x, 64)), float(64 + 2 * tri(y + 32, 64)), 0.0f, 255.0f) /
          255.0f);
  const auto levels = boxChain(level0, size, 2, [](int l) { return float(16 + 20 * l) / 255.0f; });
  const Texture2D tex = Texture2D::fromLevels(Format::rgba8Unorm, levels, size, size);
  ASSERT_EQ(tex.levels(), 9);

  // A grid over x in [-40, 40], z in [-160, 1], uv = (x, z) / 4; the eye 1 above it, looking
  // almost along it.
  std::vector<PlaneVertex> verts;
  std::vector<uint32_t> idx;
  const int gx = 16, gz = 64;
  for (int j = 0; j <= gz; ++j)
    for (int i = 0; i <= gx; ++i) {
      const float x = -40.0f + 80.0f * float(i) / gx, z = 1.0f - 161.0f * float(j) / gz;
      verts.push_back({{x, 0.0f, z}, {x * 0.25f, z * 0.25f}});
    }
  for (int j = 0; j < gz; ++j)
    for (int i = 0; i < gx; ++i) {
      const uint32_t a = uint32_t(j * (gx + 1) + i), b = a + 1, c = a + uint32_t(gx + 1), d = c + 1;
      idx.insert(idx.end(), {a, b, d, a, d, c});
    }
  const glm::mat4 proj = glm::perspective(glm::radians(60.0f), 1.0f, 0.1f, 500.0f);
  const glm::mat4 view =
      glm::lookAt(glm::vec3(0.0f, 1.0f, 2.0f), glm::vec3(0.0f, 0.55f, -10.0f), glm::vec3(0, 1, 0));
  const glm::mat4 mvp = proj * view;

  // tessera
  Sampler s;  // linear, linear, linear mipmaps, repeat
  PipelineState st;
  st.convention = Convention::gl;
  DrawCall call;
  call.state = st;
  call.vertexCount = uint32_t(verts.size());
  call.indexType = IndexType::u32;
  call.indices = idx.data();
  call.indexCount = uint32_t(idx.size());
  ColorTarget color(kW, kH, Format::rgba8Unorm), lod(kW, kH, Format::rgba32Float);
  color.clear(glm::vec4(0.0f));
  lod.clear(glm::vec4(0.0f));
  draw(call, Framebuffer{&color, nullptr}, PlaneVS{verts.data(), mvp}, PlaneFS{&tex, s});
  draw(call, Framebuffer{&lod, nullptr}, PlaneVS{verts.data(), mvp}, PlaneLodFS{&tex, s});

  // llvmpipe
  std::vector<std::vector<uint8_t>> bytes;
  std::vector<glref::TextureLevel> up;
  for (int l = 0; l < tex.levels(); ++l) bytes.push_back(levelBytes(tex, l));
  for (int l = 0; l < tex.levels(); ++l)
    up.push_back({tex.width(l), tex.height(l), bytes[size_t(l)].data()});
  glref::SamplerDesc sd;  // GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT
  const unsigned gtex = gl_->texture2D(up, GL_RGBA8, sd);
  gl_->bindTexture(0, gtex);
  glref::MeshDesc md;
  md.vertices = verts.data();
  md.vertexBytes = verts.size() * sizeof(PlaneVertex);
  md.strideBytes = sizeof(PlaneVertex);
  md.attributes = {{0, 3, offsetof(PlaneVertex, position)}, {1, 2, offsetof(PlaneVertex, uv)}};
  md.indices = idx.data();
  md.indexCount = idx.size();
  const unsigned mesh = gl_->mesh(md);
  const unsigned progColor = gl_->program(kPlaneVS, kPlaneFS);
  const unsigned progLod = gl_->program(kPlaneVS, kPlaneLodFS);
  for (unsigned p : {progColor, progLod}) gl_->setUniformMat4(p, "mvp", glm::value_ptr(mvp));
  const unsigned fbColor = gl_->framebuffer(kW, kH, glref::ColorFormat::rgba8, false);
  const unsigned fbLod = gl_->framebuffer(kW, kH, glref::ColorFormat::rgba32f, false);
  const float zero[4] = {0, 0, 0, 0};
  gl_->clear(fbColor, zero);
  gl_->clear(fbLod, zero);
  gl_->draw(fbColor, progColor, mesh, glref::DrawState{});
  gl_->draw(fbLod, progLod, mesh, glref::DrawState{});
  const std::vector<uint8_t> glColor = gl_->readRGBA8(fbColor);
  const std::vector<float> glLod = gl_->readRGBA32F(fbLod);

  const ColorStats cs = compareRGBA8(color, glColor);
  cs.print("plane, trilinear RGBA8");
  const LodStats ls = compareLod(lod, glLod, 0.05);
  ls.print("plane, textureQueryLod().y", 0.05);
  // Sensitivity: half a level of LOD bias must break the colour agreement; and llvmpipe's
  // textureQueryLod, compared with tessera's per-pixel (fine-derivative) LOD, for the record.
  Sampler biased = s;
  biased.mipLodBias = 0.5f;
  ColorTarget colorBiased(kW, kH, Format::rgba8Unorm), lodPixel(kW, kH, Format::rgba32Float);
  colorBiased.clear(glm::vec4(0.0f));
  lodPixel.clear(glm::vec4(0.0f));
  draw(call, Framebuffer{&colorBiased, nullptr}, PlaneVS{verts.data(), mvp}, PlaneFS{&tex, biased});
  Sampler perPixel = s;
  perPixel.lodDerivatives = LodDerivatives::perPixel;
  draw(call, Framebuffer{&lodPixel, nullptr}, PlaneVS{verts.data(), mvp},
       PlaneLodFS{&tex, perPixel});
  const ColorStats cb = compareRGBA8(colorBiased, glColor);
  const LodStats lp = compareLod(lodPixel, glLod, 0.05);
  std::cout << "plane, sensitivity: with LOD bias 0.5, " << 100.0 * cb.within(2) / cb.covered
            << "% within 2/255; tessera per-pixel LOD vs llvmpipe: max " << lp.maxAbs << ", mean "
            << lp.meanAbs << "\n";
  float lmin = 1e9f, lmax = -1e9f;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (lod.read(x, y).w == 1.0f) {
        lmin = std::min(lmin, lod.read(x, y).x);
        lmax = std::max(lmax, lod.read(x, y).x);
      }
  std::cout << "plane: LOD range on screen " << lmin << " .. " << lmax << "\n";
  EXPECT_GT(cs.covered, kW * kH / 3);
  EXPECT_LT(cs.onlyOne, kW);  // coverage is the same rule; a few pixels of slack for clipping
  EXPECT_GE(cs.within(2), int(0.99 * cs.covered));
  EXPECT_EQ(ls.over, 0);
  EXPECT_GT(lmax - lmin, 4.0f);  // the footprint spans many levels
  EXPECT_LT(cb.within(2), int(0.9 * cb.covered));
}

namespace {

// --- (b) A mirror sphere reflecting a cube map
// ----------------------------------------------------

struct SphereVertex {
  glm::vec3 position;  // = the normal (unit sphere at the origin)
};
template <class T>
struct SphereVaryings {
  glm::vec<3, T> position;
  glm::vec<3, T> normal;
};
struct SphereVS {
  const SphereVertex* v;
  glm::mat4 mvp;
  SphereVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = mvp * glm::vec4(v[i].position, 1.0f);
    return {v[i].position, v[i].position};
  }
};
template <class T>
glm::vec<3, T> reflection(const SphereVaryings<T>& in, glm::vec3 eye) {
  const glm::vec<3, T> n = glm::normalize(in.normal);
  const glm::vec<3, T> e(T(eye.x), T(eye.y), T(eye.z));
  const glm::vec<3, T> v = glm::normalize(in.position - e);
  return glm::reflect(v, n);
}
struct SphereFS {
  const TextureCube* cube;
  Sampler s;
  glm::vec3 eye;
  template <class T>
  void operator()(const SphereVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = texture(*cube, s, reflection(in, eye));
  }
};
struct SphereLodFS {
  const TextureCube* cube;
  Sampler s;
  glm::vec3 eye;
  template <class T>
  void operator()(const SphereVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<2, T> q = textureQueryLod(*cube, s, reflection(in, eye));
    frag.color = glm::vec<4, T>(q.y, q.x, T(0.0f), T(1.0f));
  }
};
/// Marks (R = 1) the pixels whose bilinear footprint, on either level the lookup reads, touches a
/// cube corner (both texel axes leave the face: the texel synthesized from three), and (G = 1)
/// those whose footprint crosses a face edge at all.
struct SphereCornerFS {
  const TextureCube* cube;
  Sampler s;
  glm::vec3 eye;
  template <class T>
  void operator()(const SphereVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<3, T> r = reflection(in, eye);
    const glm::vec<2, T> q = textureQueryLod(*cube, s, r);
    alignas(16) float corner[4], edge[4];
    for (int lane = 0; lane < 4; ++lane) {
      const CubeCoords c = cubeFaceCoords(glm::vec3(r.x[lane], r.y[lane], r.z[lane]));
      const float d = q.x[lane];
      const int l0 = int(d), l1 = std::min(l0 + 1, cube->levels() - 1);
      corner[lane] = edge[lane] = 0.0f;
      for (int l : {l0, l1}) {
        const float n = float(cube->size(l));
        const float u = c.s * n - 0.5f, v = c.t * n - 0.5f;
        const bool offU = u < 0.0f || u > n - 1.0f, offV = v < 0.0f || v > n - 1.0f;
        if (offU && offV) corner[lane] = 1.0f;
        if (offU || offV) edge[lane] = 1.0f;
      }
    }
    frag.color = glm::vec<4, T>(T::load(corner), T::load(edge), T(0.0f), T(1.0f));
  }
};

struct SphereNonSeamlessFS {
  const TextureCube* cube;
  CubeSampler s;
  glm::vec3 eye;
  template <class T>
  void operator()(const SphereVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = texture(*cube, s, reflection(in, eye));
  }
};
struct SphereLodQuadFS {
  const TextureCube* cube;
  CubeSampler s;
  glm::vec3 eye;
  template <class T>
  void operator()(const SphereVaryings<T>& in, Fragment<T>& frag) const {
    const glm::vec<2, T> q = textureQueryLod(*cube, s, reflection(in, eye));
    frag.color = glm::vec<4, T>(q.y, q.x, T(0.0f), T(1.0f));
  }
};

const char* kSphereVS = R"(#version 400 core
layout(location = 0) in vec3 position;
uniform mat4 mvp;
out vec3 vPosition;
out vec3 vNormal;
void main() { gl_Position = mvp * vec4(position, 1.0); vPosition = position; vNormal = position; })";
const char* kSphereFS = R"(#version 400 core
uniform samplerCube cube;
uniform vec3 eye;
in vec3 vPosition;
in vec3 vNormal;
out vec4 color;
void main() {
  vec3 r = reflect(normalize(vPosition - eye), normalize(vNormal));
  color = texture(cube, r);
})";
const char* kSphereLodFS = R"(#version 400 core
uniform samplerCube cube;
uniform vec3 eye;
in vec3 vPosition;
in vec3 vNormal;
out vec4 color;
void main() {
  vec3 r = reflect(normalize(vPosition - eye), normalize(vNormal));
  vec2 q = textureQueryLod(cube, r);
  color = vec4(q.y, q.x, 0.0, 1.0);
})";

}  // namespace

TEST_F(glref_compare, MirrorSphereWithASeamlessCubeMap) {
  // 128x128 faces, 8 levels. Level 0 of face f: R = 24 + 36 f (every face distinct), B two
  // triangle waves over the face's texels (2/255 per texel); levels below are box averages, and
  // G = 16 + 20 l on level l (every level distinct).
  const int size = 128;
  std::array<std::vector<std::vector<glm::vec4>>, 6> levels;
  for (int f = 0; f < 6; ++f) {
    std::vector<glm::vec4> level0;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x)
        level0.push_back(glm::vec4(float(24 + 36 * f), 0.0f,
                                   float(64 + 2 * tri(x + 11 * f, 16) + 2 * tri(y + 7 * f, 16)),
                                   255.0f) /
                         255.0f);
    levels[size_t(f)] =
        boxChain(level0, size, 1, [](int l) { return float(16 + 20 * l) / 255.0f; });
  }
  const TextureCube cube = TextureCube::fromLevels(Format::rgba8Unorm, levels, size);
  ASSERT_EQ(cube.levels(), 8);

  // A unit UV sphere, seen from a little above its equator.
  std::vector<SphereVertex> verts;
  std::vector<uint32_t> idx;
  const int stacks = 48, slices = 96;
  for (int i = 0; i <= stacks; ++i)
    for (int j = 0; j <= slices; ++j) {
      const double th = M_PI * double(i) / stacks, ph = 2.0 * M_PI * double(j) / slices;
      verts.push_back({glm::vec3(float(std::sin(th) * std::cos(ph)), float(std::cos(th)),
                                 float(std::sin(th) * std::sin(ph)))});
    }
  for (int i = 0; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const uint32_t a = uint32_t(i * (slices + 1) + j), b = a + 1, c = a + uint32_t(slices + 1),
                     d = c + 1;
      idx.insert(idx.end(), {a, c, b, b, c, d});
    }
  const glm::vec3 eye(0.4f, 0.7f, 2.8f);
  const glm::mat4 mvp = glm::perspective(glm::radians(50.0f), 1.0f, 0.1f, 20.0f) *
                        glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0, 1, 0));

  // tessera: colour, LOD, and the corner/edge classification of each pixel.
  Sampler s;  // linear, linear, linear mipmaps; cube maps ignore the address modes (seamless)
  PipelineState st;
  st.convention = Convention::gl;
  DrawCall call;
  call.state = st;
  call.vertexCount = uint32_t(verts.size());
  call.indexType = IndexType::u32;
  call.indices = idx.data();
  call.indexCount = uint32_t(idx.size());
  ColorTarget color(kW, kH, Format::rgba8Unorm), lod(kW, kH, Format::rgba32Float),
      where(kW, kH, Format::rgba32Float);
  color.clear(glm::vec4(0.0f));
  lod.clear(glm::vec4(0.0f));
  where.clear(glm::vec4(0.0f));
  const SphereVS vs{verts.data(), mvp};
  draw(call, Framebuffer{&color, nullptr}, vs, SphereFS{&cube, s, eye});
  draw(call, Framebuffer{&lod, nullptr}, vs, SphereLodFS{&cube, s, eye});
  draw(call, Framebuffer{&where, nullptr}, vs, SphereCornerFS{&cube, s, eye});

  // llvmpipe, with the same texels, GL_TEXTURE_CUBE_MAP_SEAMLESS on.
  std::vector<std::vector<uint8_t>> bytes;
  std::vector<std::vector<glref::TextureLevel>> up(6);
  for (int f = 0; f < 6; ++f)
    for (int l = 0; l < cube.levels(); ++l) bytes.push_back(levelBytes(cube.face(f), l));
  for (int f = 0; f < 6; ++f)
    for (int l = 0; l < cube.levels(); ++l)
      up[size_t(f)].push_back(
          {cube.size(l), cube.size(l), bytes[size_t(f * cube.levels() + l)].data()});
  glref::SamplerDesc sd;
  sd.wrapS = sd.wrapT = sd.wrapR = GL_CLAMP_TO_EDGE;
  sd.seamlessCube = true;
  const unsigned gtex = gl_->textureCube(up, GL_RGBA8, sd);
  gl_->bindTexture(0, gtex, true);
  glref::MeshDesc md;
  md.vertices = verts.data();
  md.vertexBytes = verts.size() * sizeof(SphereVertex);
  md.strideBytes = sizeof(SphereVertex);
  md.attributes = {{0, 3, 0}};
  md.indices = idx.data();
  md.indexCount = idx.size();
  const unsigned mesh = gl_->mesh(md);
  const unsigned progColor = gl_->program(kSphereVS, kSphereFS);
  const unsigned progLod = gl_->program(kSphereVS, kSphereLodFS);
  for (unsigned p : {progColor, progLod}) {
    gl_->setUniformMat4(p, "mvp", glm::value_ptr(mvp));
    gl_->setUniformVec3(p, "eye", glm::value_ptr(eye));
  }
  const unsigned fbColor = gl_->framebuffer(kW, kH, glref::ColorFormat::rgba8, false);
  const unsigned fbLod = gl_->framebuffer(kW, kH, glref::ColorFormat::rgba32f, false);
  const float zero[4] = {0, 0, 0, 0};
  gl_->clear(fbColor, zero);
  gl_->clear(fbLod, zero);
  gl_->draw(fbColor, progColor, mesh, glref::DrawState{});
  gl_->draw(fbLod, progLod, mesh, glref::DrawState{});
  const std::vector<uint8_t> glColor = gl_->readRGBA8(fbColor);
  const std::vector<float> glLod = gl_->readRGBA32F(fbLod);

  std::vector<int> perPixel;
  const ColorStats cs = compareRGBA8(color, glColor, &perPixel);
  cs.print("sphere, seamless cube RGBA8");
  int cornerPixels = 0, edgePixels = 0, offCorner = 0, offEdge = 0, offInterior = 0;
  int maxCorner = 0, maxEdge = 0, maxInterior = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int d = perPixel[size_t(y) * kW + size_t(x)];
      if (d < 0) continue;
      const glm::vec4 w = where.read(x, y);
      const bool corner = w.x == 1.0f, edge = w.y == 1.0f;
      cornerPixels += corner;
      edgePixels += edge;
      if (d > 2) {
        if (corner)
          ++offCorner;
        else if (edge)
          ++offEdge;
        else
          ++offInterior;
      }
      int& mx = corner ? maxCorner : (edge ? maxEdge : maxInterior);
      mx = std::max(mx, d);
    }
  std::cout << "sphere: " << edgePixels << " pixels whose footprint crosses a face edge, "
            << cornerPixels << " of them touching a cube corner; beyond 2/255: " << offCorner
            << " at corners, " << offEdge << " at other edges, " << offInterior
            << " inside faces; max difference " << maxCorner << " at corners, " << maxEdge
            << " at other edges, " << maxInterior << " inside faces\n";
  const LodStats ls = compareLod(lod, glLod, 0.05);
  ls.print("sphere, textureQueryLod().y", 0.05);
  // Sensitivity: the same picture sampled without seamless filtering (each face clamped to its
  // edge) must disagree along the face edges, and one with per-quad LOD (lane 0's for the whole
  // quad) must disagree in LOD.
  ColorTarget clamped(kW, kH, Format::rgba8Unorm), lodQuad(kW, kH, Format::rgba32Float);
  clamped.clear(glm::vec4(0.0f));
  lodQuad.clear(glm::vec4(0.0f));
  CubeSampler nonSeamless{s, false};
  nonSeamless.sampler.addressModeU = nonSeamless.sampler.addressModeV = AddressMode::clampToEdge;
  draw(call, Framebuffer{&clamped, nullptr}, vs, SphereNonSeamlessFS{&cube, nonSeamless, eye});
  CubeSampler perQuad{s, true, LodDerivatives::perQuad};
  draw(call, Framebuffer{&lodQuad, nullptr}, vs, SphereLodQuadFS{&cube, perQuad, eye});
  const ColorStats cn = compareRGBA8(clamped, glColor);
  const LodStats lq = compareLod(lodQuad, glLod, 0.05);
  std::cout << "sphere, sensitivity: without seamless filtering " << cn.covered - cn.within(2)
            << " pixels beyond 2/255; with per-quad LOD, LOD max difference " << lq.maxAbs
            << " and " << lq.over << " pixels beyond 0.05\n";

  EXPECT_GT(cs.covered, kW * kH / 3);
  EXPECT_LT(cs.onlyOne, kW);
  EXPECT_GE(cs.within(2), int(0.99 * cs.covered));
  EXPECT_GT(edgePixels, 500);   // the test does exercise seamless filtering...
  EXPECT_GT(cornerPixels, 20);  // ...and corners
  EXPECT_LE(offCorner, 40);     // corners: bounded (llvmpipe averages the three texels too)
  EXPECT_LE(offEdge + offInterior, cs.covered / 200);
  EXPECT_EQ(ls.over, 0);
  EXPECT_GT(cn.covered - cn.within(2), edgePixels / 4);
  EXPECT_GT(lq.over, 100);
}
