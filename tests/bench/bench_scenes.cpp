// tessera against Mesa llvmpipe on the same scenes, size and thread count, in one run.
//
//   build/tests/bench/bench_scenes [--threads N] [--frames N] [--size WxH] [--material-cull] [scene
//   ...]
//
// Default scenes: ../shared/bench/grid32, grid512 and the DamagedHelmet and FlightHelmet models.
// Both renderers draw the `basecolor` view with no sRGB (`--linear`): trilinear-textured, depth
// tested, RGBA8 UNORM, the same mip chains. A frame is clear + all draws to a finished image in
// memory (tessera: SceneRenderer::render, as `tessera render --repeat`; GL: draws + glFinish,
// read-back excluded); one untimed warm-up frame each, then the median of N frames. Prints the
// ratio of medians tessera / llvmpipe, how many pixels of the two images agree within 2/255, and
// tessera's median with each draw done straight into the targets instead of the frame's render
// pass (per-draw ms). After the default four scenes come two generated ones for the per-draw
// overhead: 100 draws of 1,000 triangles, and 10,000 draws of one small quad (written to the
// temporary folder).
// No face culling, as ../shared/bench/README.md times the reference (`--material-cull`: each
// material's doubleSided decides, as `tessera render` does by default).
//
// glibc's heap trimming is switched off for the whole process (mallopt below). llvmpipe frees and
// reallocates tens of MiB per frame (vertex and bin storage); with the default thresholds glibc
// hands that memory back to the kernel after every frame and the next frame page-faults it in
// again. That made grid512 run at ~190 ms on llvmpipe instead of the ~115 ms it takes once glibc
// has raised its thresholds by itself (which it does after the first large free: a second GL scene
// in the same process ran fast). Fixed thresholds give llvmpipe its steady state from the first
// frame; tessera keeps its per-thread scratch memory between frames and is unaffected (measured:
// within 2%).
#include <malloc.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tessera/glref/scene_gl.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/render.h"

using namespace tessera;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A glTF file of `draws` meshes of `perDraw` triangles each (one draw apiece), in the z = 0..0.3
// slab over [-1, 1]^2, written to `path` (+ .bin): the per-draw overhead benchmarks. perDraw 2:
// one small quad per draw, scattered; else a patch of quads per draw on a grid of patches that
// overlap their neighbours.
void writeManyDraws(const std::string& path, int draws, int perDraw) {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  nlohmann::json meshes = nlohmann::json::array(), nodes = nlohmann::json::array();
  nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array();
  uint32_t hash = 12345;
  auto next = [&] {  // a fixed sequence in [0, 1)
    hash = hash * 1664525u + 1013904223u;
    return float(hash >> 8) / float(1 << 24);
  };
  const int side = int(std::ceil(std::sqrt(double(draws))));
  for (int d = 0; d < draws; ++d) {
    const size_t v0 = positions.size() / 3, i0 = indices.size();
    int cols = 1, rows = 1;
    float x0, y0, size;
    if (perDraw <= 2) {
      size = 0.012f;
      x0 = -1.0f + 2.0f * next();
      y0 = -1.0f + 2.0f * next();
    } else {
      cols = std::max(1, int(std::sqrt(double(perDraw) / 2.0 * 1.25)));
      rows = std::max(1, perDraw / 2 / cols);
      size = 2.0f / float(side) * 1.25f;
      x0 = -1.0f + 2.0f * float(d % side) / float(side);
      y0 = -1.0f + 2.0f * float(d / side) / float(side);
    }
    const float z = 0.3f * next();
    for (int r = 0; r <= rows; ++r)
      for (int c = 0; c <= cols; ++c)
        positions.insert(positions.end(), {x0 + size * float(c) / float(cols),
                                           y0 + size * float(r) / float(rows), z});
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const uint32_t a = uint32_t(r * (cols + 1) + c), b = a + 1,
                       e = a + uint32_t(cols + 1), f = e + 1;
        indices.insert(indices.end(), {a, b, f, a, f, e});
      }
    const size_t nv = positions.size() / 3 - v0, ni = indices.size() - i0;
    float lo[3] = {1e9f, 1e9f, 1e9f}, hi[3] = {-1e9f, -1e9f, -1e9f};
    for (size_t v = v0; v < v0 + nv; ++v)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], positions[v * 3 + size_t(k)]);
        hi[k] = std::max(hi[k], positions[v * 3 + size_t(k)]);
      }
    views.push_back({{"buffer", 0}, {"byteOffset", v0 * 12}, {"byteLength", nv * 12}});
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5126},
                         {"count", nv},
                         {"type", "VEC3"},
                         {"min", {lo[0], lo[1], lo[2]}},
                         {"max", {hi[0], hi[1], hi[2]}}});
    views.push_back({{"buffer", 1}, {"byteOffset", i0 * 4}, {"byteLength", ni * 4}});
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5125},
                         {"count", ni},
                         {"type", "SCALAR"}});
    meshes.push_back({{"primitives",
                       {{{"attributes", {{"POSITION", accessors.size() - 2}}},
                         {"indices", accessors.size() - 1},
                         {"material", 0}}}}});
    nodes.push_back({{"mesh", d}});
  }
  std::ofstream(path + ".pos.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(positions.data()),
             std::streamsize(positions.size() * 4));
  std::ofstream(path + ".idx.bin", std::ios::binary)
      .write(reinterpret_cast<const char*>(indices.data()), std::streamsize(indices.size() * 4));
  const std::string file = std::filesystem::path(path).filename().string();
  std::vector<int> all(static_cast<size_t>(draws));
  for (int d = 0; d < draws; ++d) all[size_t(d)] = d;
  nlohmann::json j = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", all}}}},
      {"nodes", nodes},
      {"meshes", meshes},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.5, 0.2, 1.0}}}}}}},
      {"accessors", accessors},
      {"bufferViews", views},
      {"buffers",
       {{{"uri", file + ".pos.bin"}, {"byteLength", positions.size() * 4}},
        {{"uri", file + ".idx.bin"}, {"byteLength", indices.size() * 4}}}}};
  std::ofstream(path) << j.dump();
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, frames = 10, w = 1920, h = 1080;
  bool materialCull = false;
  std::vector<std::string> scenes;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--frames" && i + 1 < argc) {
      frames = std::atoi(argv[++i]);
    } else if (a == "--material-cull") {
      materialCull = true;
    } else if (a == "--size" && i + 1 < argc) {
      std::sscanf(argv[++i], "%dx%d", &w, &h);
    } else {
      scenes.push_back(a);
    }
  }
  if (scenes.empty()) {
    std::string shared = TESSERA_SHARED_DIR;
    scenes = {shared + "/bench/grid32/grid32.gltf", shared + "/bench/grid512/grid512.glb",
              shared + "/assets/models/DamagedHelmet/DamagedHelmet.glb",
              shared + "/assets/models/FlightHelmet/FlightHelmet.gltf"};
    if (!std::filesystem::exists(scenes[0])) {
      std::printf("bench_scenes: %s is missing (no ../shared): nothing to measure\n",
                  scenes[0].c_str());
      return 0;
    }
    // The per-draw overhead: 100 draws of 1,000 triangles, and 10,000 draws of one small quad.
    const std::string dir = std::filesystem::temp_directory_path().string();
    writeManyDraws(dir + "/draws100x1000.gltf", 100, 1000);
    writeManyDraws(dir + "/draws10000x2.gltf", 10000, 2);
    scenes.push_back(dir + "/draws100x1000.gltf");
    scenes.push_back(dir + "/draws10000x2.gltf");
  }
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // see the top of this file
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // llvmpipe reads its thread count when the display is created.
  setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  std::string why;
  auto gl = glref::Context::create(&why);
  if (!gl) {
    std::printf("bench_scenes: no OpenGL reference (%s)\n", why.c_str());
    return 0;
  }
  setThreadCount(threads);
  std::printf("tessera vs %s, %dx%d, %d threads, median of %d frames (tessera %s lanes)\n",
              gl->renderer().c_str(), w, h, threads, frames, simdEnabled() ? "SIMD" : "scalar");
  std::printf("%-22s %10s %12s %12s %8s %10s %12s\n", "scene", "triangles", "tessera ms",
              "llvmpipe ms", "ratio", "agree", "per-draw ms");
  for (const std::string& path : scenes) {
    scene::Scene sc = scene::loadGltf(path);
    scene::RenderSettings s;
    s.width = w;
    s.height = h;
    s.view = scene::View::basecolor;
    s.linear = true;
    if (!materialCull) s.cull = CullMode::none;
    scene::SceneRenderer r(sc, s);
    ColorTarget color(w, h, r.targetFormat());
    DepthTarget depth(w, h);
    // The same frames with each draw done straight into the targets (RenderSettings::renderPass
    // false): what the frame's render pass buys. Timed first, so that the pass's image is the one
    // compared below.
    scene::RenderSettings sd = s;
    sd.renderPass = false;
    scene::SceneRenderer rd(sc, sd);
    auto timeFrames = [&](const scene::SceneRenderer& renderer) {
      std::vector<double> t;
      for (int f = 0; f <= frames; ++f) {
        auto a = std::chrono::steady_clock::now();
        renderer.render(color, depth);
        auto b = std::chrono::steady_clock::now();
        if (f > 0) t.push_back(std::chrono::duration<double, std::milli>(b - a).count());
      }
      return t;
    };
    const std::vector<double> td = timeFrames(rd);
    const std::vector<double> t = timeFrames(r);
    glref::SceneGL g(*gl, sc, s);
    std::vector<double> tg = gl->timeFrames(frames, [&] { g.render(); });
    std::vector<uint8_t> ref = g.read();
    size_t agree = 0, n = size_t(w) * size_t(h);
    for (size_t i = 0; i < n; ++i) {
      bool ok = true;
      for (int c = 0; c < 3; ++c)
        ok = ok && std::abs(int(color.data()[i * 4 + c]) - int(ref[i * 4 + c])) <= 2;
      agree += ok;
    }
    double mt = median(t), mg = median(tg);
    std::printf("%-22s %10llu %12.2f %12.2f %8.2f %9.2f%% %12.2f\n",
                std::filesystem::path(path).filename().string().c_str(),
                (unsigned long long)r.triangleCount(), mt, mg, mt / mg,
                100.0 * double(agree) / double(n), median(td));
    std::fflush(stdout);
  }
  return 0;
}
