// Image tests of the scene renderer (tessera/scenes/render.h): views against expectations that do
// not come from tessera itself.
//
// - uv: a quad with known texture coordinates seen by a known camera, against the analytic
//   ray/plane intersection at every pixel centre.
// - primitive: gl_PrimitiveID per pixel against Mesa llvmpipe drawing the same glTF
//   (tessera::glref::SceneGL), pixel by pixel, on FlightHelmet and on a handmade scene.
// - Node transforms (a mirrored node keeps its front faces), perspective and orthographic glTF
//   cameras (a known point lands on the pixel the camera's definition gives), sampler settings
//   from the file (NEAREST shows hard texel edges; CLAMP_TO_EDGE and REPEAT beyond 1), sRGB
//   handling (a known texel code comes back; --linear keeps raw codes), flat normals for a
//   primitive without NORMAL, the overdraw count.
// - Normal mapping: on NormalTangentMirrorTest (supplied TANGENTs, mirrored UVs) and on
//   NormalTangentTest (generated tangents) every normal-mapped test cell must shade like the cell
//   of real geometry in its row; with the handedness sign ignored it must not.
#include <gtest/gtest.h>

#include <unistd.h>
#include "glref/gl_or_skip.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "tessera/imagecompare/image.h"
#include "tessera/raster/target.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"
#if TESSERA_HAVE_GLREF
#include "tessera/glref/scene_gl.h"
#endif

using namespace tessera;
using namespace tessera::scene;
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

const std::string kModels = std::string(TESSERA_SOURCE_DIR) + "/scenes/assets/models";

// --- A small glTF writer ------------------------------------------------------------------------

std::string base64(const std::vector<uint8_t>& d) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  size_t i = 0;
  for (; i + 2 < d.size(); i += 3) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8 | d[i + 2];
    for (int k = 18; k >= 0; k -= 6) s += a[(v >> k) & 63];
  }
  if (i + 1 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16;
    s += a[v >> 18];
    s += a[(v >> 12) & 63];
    s += "==";
  } else if (i + 2 == d.size()) {
    const uint32_t v = uint32_t(d[i]) << 16 | uint32_t(d[i + 1]) << 8;
    s += a[v >> 18];
    s += a[(v >> 12) & 63];
    s += a[(v >> 6) & 63];
    s += '=';
  }
  return s;
}

using tessera::test::TempDir;
/// Builds a glTF 2.0 file in memory: one buffer (a data: URI), accessors of floats and u32
/// indices, meshes, nodes, cameras, materials, images written as PNG files beside it.
struct Gltf {
  json j = {{"asset", {{"version", "2.0"}}}};
  std::vector<uint8_t> bin;

  int addView(const void* data, size_t bytes) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t offset = bin.size();
    bin.insert(bin.end(), static_cast<const uint8_t*>(data),
               static_cast<const uint8_t*>(data) + bytes);
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    return int(j["bufferViews"].size() - 1);
  }
  int floats(const std::vector<float>& v, int components) {
    static const char* types[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    json acc = {{"bufferView", addView(v.data(), v.size() * 4)},
                {"componentType", 5126},
                {"count", v.size() / size_t(components)},
                {"type", types[components]}};
    std::vector<float> lo(size_t(components), 1e30f), hi(size_t(components), -1e30f);
    for (size_t i = 0; i < v.size(); ++i) {
      lo[i % size_t(components)] = std::min(lo[i % size_t(components)], v[i]);
      hi[i % size_t(components)] = std::max(hi[i % size_t(components)], v[i]);
    }
    acc["min"] = lo;
    acc["max"] = hi;
    j["accessors"].push_back(acc);
    return int(j["accessors"].size() - 1);
  }
  int indices(const std::vector<uint32_t>& v) {
    j["accessors"].push_back({{"bufferView", addView(v.data(), v.size() * 4)},
                              {"componentType", 5125},
                              {"count", v.size()},
                              {"type", "SCALAR"}});
    return int(j["accessors"].size() - 1);
  }
  /// A mesh of one primitive; normals and uvs may be empty.
  int mesh(const std::vector<float>& positions, const std::vector<uint32_t>& idx,
           const std::vector<float>& uvs = {}, const std::vector<float>& normals = {},
           int material = -1) {
    json attributes = {{"POSITION", floats(positions, 3)}};
    if (!uvs.empty()) attributes["TEXCOORD_0"] = floats(uvs, 2);
    if (!normals.empty()) attributes["NORMAL"] = floats(normals, 3);
    json prim = {{"attributes", attributes}, {"indices", indices(idx)}};
    if (material >= 0) prim["material"] = material;
    j["meshes"].push_back({{"primitives", json::array({prim})}});
    return int(j["meshes"].size() - 1);
  }
  int node(json n) {
    j["nodes"].push_back(std::move(n));
    return int(j["nodes"].size() - 1);
  }
  /// Writes `name` into `dir` with scene 0 = the given root nodes.
  std::string write(const TempDir& dir, const std::string& name, const std::vector<int>& roots) {
    json out = j;
    out["buffers"] =
        json::array({{{"byteLength", bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    out["scenes"] = json::array({{{"nodes", roots}}});
    out["scene"] = 0;
    const fs::path p = dir.path / name;
    std::ofstream(p) << out.dump(1);
    return p.string();
  }
};

/// A quad in the z = 0 plane, x and y in [-s, s], counter-clockwise seen from +z, with uv
/// (u0 + (u1 - u0) (x + s) / 2s, v0 + (v1 - v0) (s - y) / 2s): v grows down the picture, as glTF's
/// image rows do.
int quadMesh(Gltf& g, float s, float u0, float u1, float v0, float v1, int material = -1,
             bool normals = true) {
  const std::vector<float> pos = {-s, -s, 0, s, -s, 0, s, s, 0, -s, s, 0};
  const std::vector<float> uv = {u0, v1, u1, v1, u1, v0, u0, v0};
  const std::vector<float> n = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  return g.mesh(pos, {0, 1, 2, 0, 2, 3}, uv, normals ? n : std::vector<float>{}, material);
}

struct Frame {
  ColorTarget color;
  DepthTarget depth;
};

Frame renderFrame(const Scene& s, const RenderSettings& rs) {
  SceneRenderer r(s, rs);
  Frame f{ColorTarget(rs.width, rs.height, r.targetFormat()), DepthTarget(rs.width, rs.height)};
  r.render(f.color, f.depth);
  return f;
}

uint32_t primitiveId(const ColorTarget& c, int x, int y) {
  const glm::u8vec4 p = c.read8(x, y);
  return uint32_t(p.x) | uint32_t(p.y) << 8 | uint32_t(p.z) << 16;
}

/// The centroid of the pixels whose primitive id is not 0; count returned in `n`.
glm::dvec2 coveredCentroid(const ColorTarget& c, size_t& n) {
  glm::dvec2 sum(0.0);
  n = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x)
      if (primitiveId(c, x, y)) {
        sum += glm::dvec2(x + 0.5, y + 0.5);
        ++n;
      }
  return n ? sum / double(n) : sum;
}

/// The standard sRGB transfer functions (IEC 61966-2-1), in double.
double srgbDecode(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double srgbEncode(double l) {
  return l <= 0.0031308 ? l * 12.92 : 1.055 * std::pow(l, 1.0 / 2.4) - 0.055;
}

/// Writes an RGBA8 PNG of `texels` (w x h, row 0 on top) to dir/name and adds it to `g` as an
/// image and a texture with `sampler`; returns the texture index.
int addTexture(Gltf& g, const TempDir& dir, const std::string& name, int w, int h,
               const std::vector<glm::u8vec4>& texels, const json& sampler) {
  ColorTarget img(w, h, Format::rgba8Unorm);
  for (int y = 0; y < h; ++y) std::memcpy(img.row(y), &texels[size_t(y * w)], size_t(w) * 4);
  writeImage(img, (dir.path / name).string());
  g.j["images"].push_back({{"uri", name}});
  g.j["samplers"].push_back(sampler);
  g.j["textures"].push_back(
      {{"source", g.j["images"].size() - 1}, {"sampler", g.j["samplers"].size() - 1}});
  return int(g.j["textures"].size() - 1);
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// uv against the analytic ray/plane intersection

TEST(renderViews, UvMatchesAnalyticPlane) {
  TempDir dir;
  Gltf g;
  const float u0 = 0.1f, u1 = 0.9f, v0 = 0.05f, v1 = 0.95f;
  const int root = g.node({{"mesh", quadMesh(g, 1.0f, u0, u1, v0, v1)}});
  const Scene s = loadGltf(g.write(dir, "plane.gltf", {root}));

  // A camera off the axis, looking at the plane obliquely: perspective matters.
  const glm::dvec3 eye(0.9, -0.7, 1.6), centre(0.1, 0.05, 0.0), up(0.0, 1.0, 0.0);
  const double fovDeg = 70.0;
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    RenderSettings rs;
    rs.width = 240;
    rs.height = 160;
    rs.view = View::uv;
    rs.convention = conv;
    rs.camera.eye = glm::vec3(eye);
    rs.camera.centre = glm::vec3(centre);
    rs.camera.up = glm::vec3(up);
    rs.camera.fovDegrees = float(fovDeg);
    const Frame f = renderFrame(s, rs);

    // The camera's definition (glm::lookAt, a vertical field of view, the output's aspect ratio,
    // (0, 0) the top-left pixel), ray through each pixel centre, intersected with z = 0.
    const glm::dvec3 fw = glm::normalize(centre - eye), sd = glm::normalize(glm::cross(fw, up)),
                     upv = glm::cross(sd, fw);
    const double ty = std::tan(fovDeg * M_PI / 360.0), tx = ty * double(rs.width) / rs.height;
    double worst = 0.0, sum = 0.0;
    size_t checked = 0, missing = 0;
    for (int y = 0; y < rs.height; ++y)
      for (int x = 0; x < rs.width; ++x) {
        const double nx = 2.0 * (x + 0.5) / rs.width - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / rs.height;
        const glm::dvec3 d = fw + sd * (nx * tx) + upv * (ny * ty);
        const double t = -eye.z / d.z;
        const glm::dvec3 hit = eye + d * t;
        // Pixels whose centre is within 1e-3 of the quad's edge may go either way.
        if (t <= 0 || std::abs(hit.x) > 1.0 - 1e-3 || std::abs(hit.y) > 1.0 - 1e-3) continue;
        const double u = u0 + (u1 - u0) * (hit.x + 1.0) / 2.0;
        const double v = v0 + (v1 - v0) * (1.0 - hit.y) / 2.0;
        const glm::u8vec4 p = f.color.read8(x, y);
        if (f.depth.read(x, y) == 1.0f) {
          ++missing;
          continue;
        }
        const double eu = std::abs(p.x - u * 255.0), ev = std::abs(p.y - v * 255.0);
        worst = std::max({worst, eu, ev});
        sum += eu + ev;
        ++checked;
      }
    std::printf("uv view (%s): %zu pixels; |code - 255 uv| max %.3f, mean %.3f (in 1/255 steps)\n",
                conv == Convention::vulkan ? "vulkan" : "gl", checked, worst,
                sum / double(2 * checked));
    EXPECT_GT(checked, size_t(rs.width * rs.height / 4));
    EXPECT_EQ(missing, 0u) << "pixels inside the quad left uncovered";
    // Rounding to 8 bits alone gives 0.5; interpolation error must stay far below a step.
    EXPECT_LE(worst, 0.51);
  }
}

// ------------------------------------------------------------------------------------------------
// primitive ids against llvmpipe

#if TESSERA_HAVE_GLREF
namespace {

struct Agreement {
  size_t pixels = 0, covered = 0, differing = 0;
  size_t unexplained = 0;  // differing pixels not on a triangle that crosses the viewport's edges
};

/// Whether a triangle with primitive id `id` - 1, in some draw, covers output pixel (px, py)
/// (within 0.01 pixels, computed in double from the glTF and the camera) and crosses the viewport's
/// edges (a vertex outside -w <= x, y <= w, or behind the eye).
///
/// Why it matters: llvmpipe (Mesa's draw module) clips such triangles against the viewport before
/// rasterizing, and the clipped polygon's new vertices, rounded and snapped, move the triangle's
/// edges by up to a sub-pixel step; tessera clips only beyond its guard band (clip.h) and
/// rasterizes the original edges. Both are valid (the specifications allow either), and a pixel
/// centre within a sub-pixel step of such an edge can go to different triangles. Inside the
/// viewport both snap the same vertices the same way and must agree exactly.
bool onTriangleCrossingViewport(const Scene& s, const RenderSettings& rs, uint32_t id, int px,
                                int py) {
  if (id == 0) return false;
  const ResolvedCamera cam =
      resolveCamera(s, rs.camera, float(rs.width) / float(rs.height), Convention::gl);
  const glm::dvec2 p(px + 0.5, rs.height - py - 0.5);  // GL window coordinates
  for (const DrawItem& d : s.draws) {
    const Primitive& prim = s.meshes[size_t(d.mesh)].primitives[size_t(d.primitive)];
    if (3 * size_t(id - 1) + 2 >= prim.indices.size()) continue;
    const glm::dmat4 mvp = glm::dmat4(cam.projection) * glm::dmat4(cam.view) * glm::dmat4(d.world);
    glm::dvec2 w[3];
    bool crosses = false;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec4 c =
          mvp * glm::dvec4(glm::dvec3(prim.positions[prim.indices[3 * (id - 1) + k]]), 1.0);
      crosses = crosses || c.w <= 0 || std::abs(c.x) > c.w || std::abs(c.y) > c.w;
      w[k] = glm::dvec2((c.x / c.w + 1) * 0.5 * rs.width, (c.y / c.w + 1) * 0.5 * rs.height);
    }
    const double area =
        (w[1].x - w[0].x) * (w[2].y - w[0].y) - (w[1].y - w[0].y) * (w[2].x - w[0].x);
    bool inside = area != 0;
    for (int k = 0; k < 3 && inside; ++k) {
      const glm::dvec2 a = w[k], b = w[(k + 1) % 3];
      const double e = ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x)) /
                       std::hypot(b.x - a.x, b.y - a.y);
      inside = (area > 0 ? e : -e) >= -0.01;
    }
    if (inside && crosses) return true;
  }
  return false;
}

Agreement comparePrimitiveIds(const Scene& s, RenderSettings rs, const char* what) {
  std::string why;
  auto gl = glref::Context::create(&why);
  if (!gl) return {};
  rs.view = View::primitive;
  rs.convention = Convention::gl;
  const Frame f = renderFrame(s, rs);
  glref::SceneGL ref(*gl, s, rs);
  ref.render();
  const std::vector<uint8_t> g = ref.read();
  Agreement a;
  for (int y = 0; y < rs.height; ++y)
    for (int x = 0; x < rs.width; ++x) {
      const uint8_t* q = &g[(size_t(y) * size_t(rs.width) + size_t(x)) * 4];
      const uint32_t idGl = uint32_t(q[0]) | uint32_t(q[1]) << 8 | uint32_t(q[2]) << 16;
      const uint32_t id = primitiveId(f.color, x, y);
      ++a.pixels;
      a.covered += id != 0;
      if (id == idGl) continue;
      ++a.differing;
      const bool explained = onTriangleCrossingViewport(s, rs, id, x, y) ||
                             onTriangleCrossingViewport(s, rs, idGl, x, y);
      a.unexplained += !explained;
      if (a.differing <= 10)
        std::printf("  %s: pixel (%d, %d): tessera %u, llvmpipe %u%s\n", what, x, y, id, idGl,
                    explained ? " (a triangle crossing the viewport's edges)" : "");
    }
  std::printf(
      "primitive ids vs llvmpipe, %s (%dx%d): %zu covered pixels, %zu differ, %zu of them "
      "not on a triangle that crosses the viewport's edges\n",
      what, rs.width, rs.height, a.covered, a.differing, a.unexplained);
  return a;
}

#define SKIP_WITHOUT_GL()                                              \
  do {                                                                 \
    std::string why_;                                                  \
    if (!glref::Context::create(&why_)) TESSERA_NO_GL_REFERENCE(why_); \
  } while (0)

}  // namespace

TEST(renderLlvmpipe, PrimitiveIdsFlightHelmet) {
  SKIP_WITHOUT_GL();
  const Scene s = loadGltf(kModels + "/FlightHelmet/FlightHelmet.gltf", LoadOptions{false});
  RenderSettings rs;
  rs.width = 640;
  rs.height = 480;
  const Agreement a = comparePrimitiveIds(s, rs, "FlightHelmet");
  EXPECT_GT(a.covered, size_t(20000));
  EXPECT_EQ(a.differing, 0u);
  // A closer, oblique view: triangles cut by the near plane and the viewport.
  rs.camera.eye = glm::vec3(0.12f, 0.35f, 0.18f);
  rs.camera.centre = glm::vec3(0.0f, 0.3f, 0.0f);
  rs.camera.fovDegrees = 60.0f;
  rs.camera.zNear = 0.05f;
  const Agreement b = comparePrimitiveIds(s, rs, "FlightHelmet close-up");
  EXPECT_GT(b.covered, size_t(100000));
  // Measured: 3 of 172359 covered pixels differ, each within 0.0015 px of an edge shared by two
  // triangles that leave the viewport (see onTriangleCrossingViewport); clipping those triangles
  // to the viewport as llvmpipe does flips exactly these pixels' edge functions.
  EXPECT_EQ(b.unexplained, 0u);
  EXPECT_LE(double(b.differing), 1e-4 * double(b.covered));
}

TEST(renderLlvmpipe, PrimitiveIdsHandmade) {
  SKIP_WITHOUT_GL();
  // A 24x24 grid of quads (1152 triangles, ids past 255 and 1023) with a wavy height, seen
  // obliquely; a fan of thin slivers meeting at one vertex; a mirrored node; edges and vertices
  // on pixel centres (an orthographic camera on a grid of pixel size).
  TempDir dir;
  Gltf g;
  std::vector<float> pos;
  std::vector<uint32_t> idx;
  const int n = 24;
  for (int y = 0; y <= n; ++y)
    for (int x = 0; x <= n; ++x) {
      const float fx = float(x) / n * 2 - 1, fy = float(y) / n * 2 - 1;
      pos.insert(pos.end(), {fx, fy, 0.15f * float(std::sin(3.0 * fx) * std::cos(2.0 * fy))});
    }
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
      if ((x + y) % 3 == 0)
        idx.insert(idx.end(), {a, b, d, a, d, c});
      else
        idx.insert(idx.end(), {a, b, c, b, d, c});
    }
  const int grid = g.mesh(pos, idx);
  std::vector<float> fan = {0, 0, 0.3f};
  std::vector<uint32_t> fanIdx;
  for (int k = 0; k <= 64; ++k) {
    const double a = k * 2.0 * M_PI / 64;
    fan.insert(fan.end(), {float(0.4 * std::cos(a)), float(0.4 * std::sin(a)), 0.3f});
    if (k) fanIdx.insert(fanIdx.end(), {0, uint32_t(k), uint32_t(k + 1)});
  }
  const int fanMesh = g.mesh(fan, fanIdx);
  const int a = g.node({{"mesh", grid}});
  const int b = g.node({{"mesh", fanMesh}, {"translation", {0.3, 0.2, 0.0}}});
  const int c =
      g.node({{"mesh", fanMesh}, {"scale", {-1.0, 1.0, 1.0}}, {"translation", {-0.4, -0.3, 0.1}}});
  const Scene s = loadGltf(g.write(dir, "grid.gltf", {a, b, c}));
  RenderSettings rs;
  rs.width = 400;
  rs.height = 300;
  rs.camera.eye = glm::vec3(0.6f, -1.6f, 1.7f);
  rs.camera.centre = glm::vec3(0.0f);
  rs.camera.up = glm::vec3(0, 0, 1);
  rs.camera.fovDegrees = 50.0f;
  const Agreement r = comparePrimitiveIds(s, rs, "handmade grid and fans");
  EXPECT_GT(r.covered, size_t(40000));
  EXPECT_EQ(r.differing, 0u);
  // Straight on and nearly orthographic (far away, narrow): edges along the pixel grid.
  rs.camera.eye = glm::vec3(0.0f, 0.0f, 400.0f);
  rs.camera.up = glm::vec3(0, 1, 0);
  rs.camera.fovDegrees = 0.3f;
  const Agreement r2 = comparePrimitiveIds(s, rs, "handmade, straight on");
  EXPECT_GT(r2.covered, size_t(10000));
  EXPECT_EQ(r2.differing, 0u);
}
#endif

// ------------------------------------------------------------------------------------------------
// Node transforms, cameras

namespace {
/// A unit triangle (counter-clockwise seen from +z), single-sided.
int triangleMesh(Gltf& g) {
  return g.mesh({-0.5f, -0.4f, 0, 0.5f, -0.4f, 0, 0, 0.5f, 0}, {0, 1, 2});
}
}  // namespace

TEST(renderTransforms, MirroredNodeKeepsFrontFaces) {
  TempDir dir;
  Gltf g;
  const int tri = triangleMesh(g);
  // Left: plain. Middle: mirrored in x (det < 0: the winding flips; the front face still faces
  // +z). Right: turned half around y, so the camera sees its back face (culled).
  const int plain = g.node({{"mesh", tri}, {"translation", {-1.5, 0, 0}}});
  const int mirror = g.node({{"mesh", tri}, {"scale", {-1, 1, 1}}});
  const int turned =
      g.node({{"mesh", tri}, {"translation", {1.5, 0, 0}}, {"rotation", {0, 1, 0, 0}}});
  // The same mirrored triangle under a parent that mirrors again (in y): det > 0, the two
  // mirrors make a half turn about z, and the front face still faces +z.
  const int child = g.node({{"mesh", tri}, {"scale", {-1, 1, 1}}});
  const int parent =
      g.node({{"children", {child}}, {"translation", {0, 1.2, 0}}, {"scale", {1, -1, 1}}});
  const Scene s = loadGltf(g.write(dir, "mirror.gltf", {plain, mirror, turned, parent}));
  ASSERT_EQ(s.draws.size(), 4u);
  EXPECT_FALSE(s.draws[0].mirrored);
  EXPECT_TRUE(s.draws[1].mirrored);
  EXPECT_FALSE(s.draws[3].mirrored);

  RenderSettings rs;
  rs.width = 320;
  rs.height = 240;
  rs.view = View::primitive;
  rs.camera.eye = glm::vec3(0, 0.4f, 6);
  rs.camera.centre = glm::vec3(0, 0.4f, 0);
  rs.camera.fovDegrees = 40;
  // Pixel of a world point for this camera (its definition, not tessera's matrices).
  auto pixel = [&](glm::vec3 p) {
    const double t = std::tan(40.0 * M_PI / 360.0), d = 6.0 - p.z;
    const double nx = (p.x / d) / (t * rs.width / rs.height), ny = ((p.y - 0.4) / d) / t;
    return glm::ivec2(int((nx + 1) * 0.5 * rs.width), int((1 - ny) * 0.5 * rs.height));
  };
  // Centroids: the triangle's centroid is (0, -0.1, 0) in its own space.
  const glm::ivec2 pPlain = pixel({-1.5f, -0.1f, 0}), pMirror = pixel({0, -0.1f, 0}),
                   pTurned = pixel({1.5f, -0.1f, 0}), pChild = pixel({0, 1.2f + 0.1f, 0});
  for (Convention conv : {Convention::vulkan, Convention::gl}) {
    rs.convention = conv;
    rs.cull.reset();
    const Frame f = renderFrame(s, rs);
    EXPECT_EQ(primitiveId(f.color, pPlain.x, pPlain.y), 1u);
    EXPECT_EQ(primitiveId(f.color, pMirror.x, pMirror.y), 1u) << "the mirrored node's front face";
    EXPECT_EQ(primitiveId(f.color, pTurned.x, pTurned.y), 0u) << "a back face, culled";
    EXPECT_EQ(primitiveId(f.color, pChild.x, pChild.y), 1u) << "mirrored twice";
    rs.cull = CullMode::front;
    const Frame b = renderFrame(s, rs);
    EXPECT_EQ(primitiveId(b.color, pPlain.x, pPlain.y), 0u);
    EXPECT_EQ(primitiveId(b.color, pMirror.x, pMirror.y), 0u);
    EXPECT_EQ(primitiveId(b.color, pTurned.x, pTurned.y), 1u);
  }
}

TEST(renderCameras, PerspectiveAndOrthographicProjectKnownPoints) {
  TempDir dir;
  Gltf g;
  // A small square centred on P = (0.7, 0.4, -0.5), facing +z.
  const glm::vec3 P(0.7f, 0.4f, -0.5f);
  const float h = 0.05f;
  const int sq = g.mesh(
      {P.x - h, P.y - h, P.z, P.x + h, P.y - h, P.z, P.x + h, P.y + h, P.z, P.x - h, P.y + h, P.z},
      {0, 1, 2, 0, 2, 3});
  g.j["cameras"] = json::array(
      {{{"type", "perspective"}, {"perspective", {{"yfov", 0.6}, {"znear", 0.1}, {"zfar", 50.0}}}},
       {{"type", "orthographic"},
        {"orthographic", {{"xmag", 3.0}, {"ymag", 1.5}, {"znear", 0.1}, {"zfar", 50.0}}}}});
  // Both cameras at world (0, 0, 5) looking down -z, through a parent's translation.
  const int persp = g.node({{"camera", 0}, {"translation", {0, 0, 3}}});
  const int ortho = g.node({{"camera", 1}, {"translation", {0, 0, 3}}});
  const int rig = g.node({{"children", {persp, ortho}}, {"translation", {0, 0, 2}}});
  const int model = g.node({{"mesh", sq}});
  const Scene s = loadGltf(g.write(dir, "cameras.gltf", {rig, model}));
  ASSERT_EQ(s.cameraInstances.size(), 2u);

  RenderSettings rs;
  rs.width = 300;
  rs.height = 200;
  rs.view = View::primitive;
  const double aspect = double(rs.width) / rs.height, d = 5.0 - P.z;
  struct Case {
    int index;
    glm::dvec2 ndc;
  } cases[] = {
      // Perspective: x_ndc = x / (d tan(yfov/2) aspect), y_ndc = y / (d tan(yfov/2)).
      {-1, {P.x / (d * std::tan(0.3) * aspect), P.y / (d * std::tan(0.3))}},
      {0, {P.x / (d * std::tan(0.3) * aspect), P.y / (d * std::tan(0.3))}},
      // Orthographic: the output's aspect ratio wins over xmag: x_ndc = x / (ymag aspect).
      {1, {P.x / (1.5 * aspect), P.y / 1.5}},
  };
  for (Convention conv : {Convention::vulkan, Convention::gl})
    for (const Case& c : cases) {
      rs.convention = conv;
      rs.camera.index = c.index;
      const Frame f = renderFrame(s, rs);
      size_t n = 0;
      const glm::dvec2 got = coveredCentroid(f.color, n);
      const glm::dvec2 want((c.ndc.x + 1) * 0.5 * rs.width, (1 - c.ndc.y) * 0.5 * rs.height);
      ASSERT_GT(n, 4u) << "camera " << c.index;
      EXPECT_NEAR(got.x, want.x, 0.5) << "camera " << c.index;
      EXPECT_NEAR(got.y, want.y, 0.5) << "camera " << c.index;
    }
  rs.camera.index = 2;
  EXPECT_THROW(SceneRenderer(s, rs), SettingsError);
}

// ------------------------------------------------------------------------------------------------
// Samplers and sRGB

namespace {

/// A quad that exactly fills an orthographic glTF camera's view, uv 0..2 across (v down), with a
/// base colour texture: a 4x4 checker of two colours, with `sampler`.
struct SamplerScene {
  TempDir dir;
  Scene scene;
  static glm::u8vec4 A() { return {200, 40, 40, 255}; }
  static glm::u8vec4 B() { return {30, 90, 220, 255}; }
  static glm::u8vec4 texel(int tx, int ty) { return (tx + ty) % 2 ? B() : A(); }
  explicit SamplerScene(const json& sampler) {
    Gltf g;
    std::vector<glm::u8vec4> t;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) t.push_back(texel(x, y));
    const int tex = addTexture(g, dir, "checker.png", 4, 4, t, sampler);
    g.j["materials"] =
        json::array({{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}}}}});
    const int m = quadMesh(g, 1.0f, 0.0f, 2.0f, 0.0f, 2.0f, 0);
    g.j["cameras"] = json::array(
        {{{"type", "orthographic"},
          {"orthographic", {{"xmag", 1.0}, {"ymag", 1.0}, {"znear", 0.5}, {"zfar", 2.0}}}}});
    const int cam = g.node({{"camera", 0}, {"translation", {0, 0, 1}}});
    const int q = g.node({{"mesh", m}});
    scene = loadGltf(g.write(dir, "sampler.gltf", {cam, q}));
  }
  Frame render() const {
    RenderSettings rs;
    rs.width = rs.height = 128;  // 16 pixels per texel
    rs.view = View::basecolor;
    rs.linear = true;  // raw 8-bit codes in and out
    return renderFrame(scene, rs);
  }
};

}  // namespace

TEST(renderSamplers, NearestShowsHardTexelEdgesAndRepeats) {
  const SamplerScene sc(
      json{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 10497}, {"wrapT", 10497}});
  const Frame f = sc.render();
  size_t wrong = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      // u = 2 (x + 0.5) / 128 in texels of 4: never on a texel edge.
      const int tx = (x / 16) % 4, ty = (y / 16) % 4;
      wrong += f.color.read8(x, y) != SamplerScene::texel(tx, ty);
    }
  EXPECT_EQ(wrong, 0u) << "NEAREST + REPEAT: every pixel is its texel's exact code";
}

TEST(renderSamplers, ClampToEdgeBeyondOne) {
  const SamplerScene sc(
      json{{"magFilter", 9728}, {"minFilter", 9728}, {"wrapS", 33071}, {"wrapT", 10497}});
  const Frame f = sc.render();
  size_t wrong = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const int tx = std::min(x / 16, 3), ty = (y / 16) % 4;  // u > 1 reads the last column
      wrong += f.color.read8(x, y) != SamplerScene::texel(tx, ty);
    }
  EXPECT_EQ(wrong, 0u) << "CLAMP_TO_EDGE in s, REPEAT in t";
}

TEST(renderSamplers, LinearBlendsAcrossTexelEdges) {
  const SamplerScene sc(json{{"magFilter", 9729}, {"minFilter", 9729}});
  const Frame f = sc.render();
  size_t between = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const glm::u8vec4 p = f.color.read8(x, y);
      between += p != SamplerScene::A() && p != SamplerScene::B();
    }
  EXPECT_GT(between, size_t(128 * 128 / 2)) << "LINEAR: most pixels mix two or four texels";
  // A texel's centre (u = 2 (x + 0.5) / 128 = (k + 0.5) / 4 at x = 8 + 16 k - 0.5) is nearly exact.
  EXPECT_NEAR(f.color.read8(40, 40).x, SamplerScene::texel(2, 2).x, 12);
}

TEST(renderColor, SrgbTexelRoundTripsAndLinearKeepsCodes) {
  TempDir dir;
  Gltf g;
  const glm::u8vec4 code{200, 100, 50, 255};
  const int tex = addTexture(g, dir, "texel.png", 2, 2, std::vector<glm::u8vec4>(4, code),
                             json{{"magFilter", 9728}, {"minFilter", 9728}});
  // Material 0: factor 1. Material 1: factor 0.5 in red (multiplies linear values).
  g.j["materials"] = json::array(
      {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", tex}}}}}},
       {{"pbrMetallicRoughness",
         {{"baseColorTexture", {{"index", tex}}}, {"baseColorFactor", {0.5, 1.0, 1.0, 1.0}}}}}});
  const int left =
      g.node({{"mesh", quadMesh(g, 0.4f, 0, 1, 0, 1, 0)}, {"translation", {-0.5, 0, 0}}});
  const int right =
      g.node({{"mesh", quadMesh(g, 0.4f, 0, 1, 0, 1, 1)}, {"translation", {0.5, 0, 0}}});
  const Scene s = loadGltf(g.write(dir, "srgb.gltf", {left, right}));
  RenderSettings rs;
  rs.width = 200;
  rs.height = 100;
  rs.view = View::basecolor;
  rs.camera.eye = glm::vec3(0, 0, 3);
  rs.camera.centre = glm::vec3(0);
  rs.camera.fovDegrees = 40;

  const Frame f = renderFrame(s, rs);
  ASSERT_EQ(f.color.format(), Format::rgba8Srgb);
  // The quads' centres, x = -0.5 and 0.5, are at pixels 77 and 123.
  const glm::u8vec4 a = f.color.read8(77, 50), b = f.color.read8(123, 50);
  EXPECT_EQ(a, code) << "decode to linear, filter, encode: the same code";
  // 0.5 applies to the linear value: encode(0.5 decode(200)), the sRGB standard's formulas.
  const double want = 255.0 * srgbEncode(0.5 * srgbDecode(200.0 / 255.0));
  EXPECT_NEAR(double(b.x), want, 0.51) << "want " << want;
  EXPECT_EQ(b.y, code.y);
  EXPECT_EQ(b.z, code.z);

  rs.linear = true;
  const Frame l = renderFrame(s, rs);
  ASSERT_EQ(l.color.format(), Format::rgba8Unorm);
  EXPECT_EQ(l.color.read8(77, 50), code) << "--linear: raw codes through";
  EXPECT_EQ(l.color.read8(123, 50), glm::u8vec4(100, 100, 50, 255)) << "0.5 x 200 = 100";
}

// ------------------------------------------------------------------------------------------------
// Normals, depth, overdraw

TEST(renderViews, NormalViewUsesFlatNormalsWithoutNormal) {
  TempDir dir;
  Gltf g;
  // A quad without NORMAL under a node turned 30 degrees about y: world face normal
  // (sin 30, 0, cos 30). And one with NORMAL (0, 0, 1) under the same turn.
  const double c = std::cos(M_PI / 12), sn = std::sin(M_PI / 12);  // half-angle quaternion
  const int flat = g.node({{"mesh", quadMesh(g, 0.4f, 0, 1, 0, 1, -1, false)},
                           {"rotation", {0, sn, 0, c}},
                           {"translation", {-0.5, 0, 0}}});
  const int given = g.node({{"mesh", quadMesh(g, 0.4f, 0, 1, 0, 1, -1, true)},
                            {"rotation", {0, sn, 0, c}},
                            {"translation", {0.5, 0, 0}}});
  const Scene s = loadGltf(g.write(dir, "flat.gltf", {flat, given}));
  ASSERT_TRUE(s.meshes[0].primitives[0].normals.empty());
  RenderSettings rs;
  rs.width = 200;
  rs.height = 100;
  rs.view = View::normal;
  rs.camera.eye = glm::vec3(0, 0, 3);
  rs.camera.centre = glm::vec3(0);
  rs.camera.fovDegrees = 40;
  const Frame f = renderFrame(s, rs);
  const glm::dvec3 n(0.5, 0.0, std::sqrt(3.0) / 2);
  for (int x : {77, 123}) {
    const glm::u8vec4 p = f.color.read8(x, 50);
    EXPECT_NEAR(p.x, (n.x * 0.5 + 0.5) * 255, 0.6) << x;
    EXPECT_NEAR(p.y, (n.y * 0.5 + 0.5) * 255, 0.6) << x;
    EXPECT_NEAR(p.z, (n.z * 0.5 + 0.5) * 255, 0.6) << x;
  }
}

TEST(renderViews, DepthAndOverdraw) {
  TempDir dir;
  Gltf g;
  // Two overlapping quads facing the camera at z = 0 and z = -1.
  const int front =
      g.node({{"mesh", quadMesh(g, 0.5f, 0, 1, 0, 1)}, {"translation", {-0.3, 0, 0}}});
  const int back = g.node({{"mesh", quadMesh(g, 0.5f, 0, 1, 0, 1)}, {"translation", {0.3, 0, -1}}});
  const Scene s = loadGltf(g.write(dir, "overdraw.gltf", {front, back}));
  RenderSettings rs;
  rs.width = 200;
  rs.height = 100;
  rs.camera.eye = glm::vec3(0, 0, 4);
  rs.camera.centre = glm::vec3(0);
  rs.camera.fovDegrees = 30;
  rs.camera.zNear = 1;
  rs.camera.zFar = 10;
  rs.view = View::overdraw;
  const Frame o = renderFrame(s, rs);
  EXPECT_EQ(o.color.read(100, 50).x, 2.0f) << "both quads, before the depth test";
  EXPECT_EQ(o.color.read(75, 50).x, 1.0f);
  EXPECT_EQ(o.color.read(2, 2).x, 0.0f);
  EXPECT_EQ(overdrawColor(2.0f), glm::vec4(0, 1, 1, 1)) << "the documented ramp: 2 is cyan";

  rs.view = View::depth;
  const Frame d = renderFrame(s, rs);
  // Vulkan depth of eye distance z: far (z - near) / ((far - near) z).
  auto depthAt = [](double z) { return 10.0 * (z - 1.0) / (9.0 * z); };
  EXPECT_NEAR(d.color.read8(100, 50).x, depthAt(4.0) * 255, 0.6) << "the front quad wins";
  EXPECT_NEAR(d.color.read8(125, 50).x, depthAt(5.0) * 255, 0.6) << "only the back quad";
}

// ------------------------------------------------------------------------------------------------
// Normal mapping and tangent handedness

namespace {

struct Cell {
  int x0, y0, x1, y1;  // inclusive pixel bounds
  double cx() const { return 0.5 * (x0 + x1); }
  double cy() const { return 0.5 * (y0 + y1); }
};

/// The test cells of a NormalTangent model in a depth image: the connected covered regions that
/// are square and of the largest size (the labels are smaller and wide).
std::vector<Cell> findCells(const DepthTarget& depth) {
  const int w = depth.width(), h = depth.height();
  std::vector<int> label(size_t(w) * h, 0);
  std::vector<Cell> cells;
  std::vector<std::pair<int, int>> stack;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (depth.read(x, y) == 1.0f || label[size_t(y) * w + x]) continue;
      Cell c{x, y, x, y};
      stack = {{x, y}};
      label[size_t(y) * w + x] = 1;
      while (!stack.empty()) {
        auto [px, py] = stack.back();
        stack.pop_back();
        c.x0 = std::min(c.x0, px);
        c.x1 = std::max(c.x1, px);
        c.y0 = std::min(c.y0, py);
        c.y1 = std::max(c.y1, py);
        const int nx[4] = {px + 1, px - 1, px, px}, ny[4] = {py, py, py + 1, py - 1};
        for (int k = 0; k < 4; ++k) {
          if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
          int& l = label[size_t(ny[k]) * w + nx[k]];
          if (l || depth.read(nx[k], ny[k]) == 1.0f) continue;
          l = 1;
          stack.push_back({nx[k], ny[k]});
        }
      }
      cells.push_back(c);
    }
  auto square = [](const Cell& c) { return std::abs((c.x1 - c.x0) - (c.y1 - c.y0)) <= 2; };
  int biggest = 0;
  for (const Cell& c : cells)
    if (square(c)) biggest = std::max(biggest, c.x1 - c.x0);
  std::vector<Cell> out;
  for (const Cell& c : cells)
    if (square(c) && c.x1 - c.x0 > biggest * 9 / 10) out.push_back(c);
  // Rows top to bottom, then left to right. (The labels are wide, "Front" wider than a cell.)
  std::sort(out.begin(), out.end(), [&](const Cell& a, const Cell& b) {
    if (std::abs(a.cy() - b.cy()) > biggest / 2) return a.cy() < b.cy();
    return a.cx() < b.cx();
  });
  return out;
}

/// Mean |difference| of the lit images of two cells (grey = mean of RGB, linear), compared at the
/// same offset from each cell's top-left corner; `flipY` compares `b` upside down (what a
/// bitangent of the wrong sign would show).
double cellDifference(const ColorTarget& img, const Cell& a, const Cell& b, bool flipY = false) {
  const int w = std::min(a.x1 - a.x0, b.x1 - b.x0) + 1, h = std::min(a.y1 - a.y0, b.y1 - b.y0) + 1;
  double sum = 0;
  // A 3-pixel margin: the cells' edges fall on different sub-pixel positions.
  for (int y = 3; y < h - 3; ++y)
    for (int x = 3; x < w - 3; ++x) {
      const glm::vec4 p = img.read(a.x0 + x, a.y0 + y);
      const glm::vec4 q = img.read(b.x0 + x, flipY ? b.y0 + (h - 1 - y) : b.y0 + y);
      sum += std::abs(double(p.x + p.y + p.z) - double(q.x + q.y + q.z)) / 3.0;
    }
  return sum / double((w - 6) * (h - 6));
}

struct CellCheck {
  double worst = 0;        // largest difference of a normal-mapped cell to its geometry cell
  double bestFlipped = 1;  // smallest difference to the flipped geometry cell
};

/// Renders the model lit by a light from the upper left, finds its cells and compares every
/// normal-mapped cell with the real-geometry cell at the start of its block's row.
CellCheck checkCells(const Scene& s, int columnsPerBlock, int blocks, const char* what) {
  RenderSettings rs;
  rs.width = rs.height = 900;
  // Far away with a narrow field of view: nearly orthographic, so every cell is seen alike.
  const glm::vec3 c = (s.boundsMin + s.boundsMax) * 0.5f;
  rs.camera.eye = c + glm::vec3(0, 0, 200);
  rs.camera.centre = c;
  rs.camera.fovDegrees = 0.85f;
  rs.params["light"] = "-0.6,0.6,0.5";
  rs.params["ambient"] = "0.1";
  const Frame f = renderFrame(s, rs);
  const std::vector<Cell> cells = findCells(f.depth);
  const int rows = 5;
  EXPECT_EQ(cells.size(), size_t(rows * columnsPerBlock * blocks)) << what;
  CellCheck r;
  if (cells.size() != size_t(rows * columnsPerBlock * blocks)) return r;
  for (int row = 0; row < rows; ++row)
    for (int b = 0; b < blocks; ++b) {
      const Cell& geometry = cells[size_t(row * columnsPerBlock * blocks + b * columnsPerBlock)];
      for (int col = 1; col < columnsPerBlock; ++col) {
        const Cell& mapped =
            cells[size_t(row * columnsPerBlock * blocks + b * columnsPerBlock + col)];
        const double d = cellDifference(f.color, mapped, geometry);
        const double flipped = cellDifference(f.color, mapped, geometry, true);
        r.worst = std::max(r.worst, d);
        r.bestFlipped = std::min(r.bestFlipped, flipped);
      }
    }
  std::printf(
      "%s: normal-mapped cells vs their geometry cell: mean |diff| worst %.4f; vs the "
      "geometry cell upside down: at least %.4f\n",
      what, r.worst, r.bestFlipped);
  return r;
}

}  // namespace

TEST(renderNormalMap, SuppliedTangentsHandednessOnMirroredUvs) {
  Scene s = loadGltf(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  const CellCheck good = checkCells(s, 4, 2, "NormalTangentMirrorTest, supplied TANGENT");
  EXPECT_LT(good.worst, 0.02) << "every normal-mapped cell shades like the geometry cell";
  EXPECT_GT(good.bestFlipped, 3 * good.worst) << "the comparison can tell up from down";
  // What an engine that ignores the handedness sign shows: the mirrored cells light from below.
  for (glm::vec4& t : s.meshes[0].primitives[0].tangents) t.w = 1.0f;
  const CellCheck bad = checkCells(s, 4, 2, "NormalTangentMirrorTest, w forced to +1");
  EXPECT_GT(bad.worst, 5 * good.worst) << "ignoring w must be visible";
}

TEST(renderNormalMap, GeneratedTangentsOnMirroredUvs) {
  // The same model with its TANGENTs dropped: the generator must find the mirrored handedness.
  Scene s = loadGltf(kModels + "/NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
  s.meshes[0].primitives[0].tangents.clear();
  const CellCheck good = checkCells(s, 4, 2, "NormalTangentMirrorTest, generated tangents");
  EXPECT_LT(good.worst, 0.02);
  EXPECT_GT(good.bestFlipped, 3 * good.worst);
}

TEST(renderNormalMap, GeneratedTangentsOnNormalTangentTest) {
  const Scene s = loadGltf(kModels + "/NormalTangentTest/NormalTangentTest.glb");
  ASSERT_TRUE(s.meshes[0].primitives[0].tangents.empty());
  const CellCheck good = checkCells(s, 2, 3, "NormalTangentTest, generated tangents");
  EXPECT_LT(good.worst, 0.02);
  EXPECT_GT(good.bestFlipped, 3 * good.worst);
}

TEST(renderOutput, PngKeepsStraightColourUnderPartialAlpha) {
  // PNG stores straight (unassociated) colour: a pixel (200, 100, 50, 128) must come back as
  // written, not divided by its alpha (found by the image-compare kit's own PNG test).
  TempDir dir;
  ColorTarget t(2, 1, Format::rgba8Unorm);
  const uint8_t px[8] = {200, 100, 50, 128, 10, 20, 30, 255};
  std::memcpy(t.data(), px, 8);
  const std::string path = (dir.path / "alpha.png").string();
  writeImage(t, path);
  const tessera::Image back = tessera::loadImage(path);
  ASSERT_EQ(back.width, 2);
  ASSERT_EQ(back.channels, 4);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(int(std::lround(back.at(0, 0, c) * 255.0f)), int(px[c])) << c;
    EXPECT_EQ(int(std::lround(back.at(1, 0, c) * 255.0f)), int(px[4 + c])) << c;
  }
}
