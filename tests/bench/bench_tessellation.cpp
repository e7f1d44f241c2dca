// The tessellation stage's speed (issue 11): generated triangles per second, and what it costs a
// frame.
//
//   build/tests/bench/bench_tessellation [--reps N] [--threads N] [--size WxH] [--height FILE]
//                                        [--scale S] [--only stage|frames] [--quick]
//                                        [--case NAME] [--json FILE] [model.gltf ...]
//
// 1. The stage alone: techniques::tessellateSurface (the vertex stage on the surface's
//    attributes, the tessellation stage with the Displace domain, the copy into a new surface:
//    what a frame's tessellation_ms measures) on a cube sphere made here, 6 faces of 4 x 4 quads
//    (192 triangles), each face its own 0..1 uv square, so the seams are welded and their sides
//    carry their own uv; displaced by a procedural 512 x 512 16-bit height map (or --height),
//    viewed at 1920 x 1080. uniform:N for N = 2..6 and adaptive:E for E = 16 .. 1 pixels
//    (maxDepth 12), on 1 thread and on --threads. Per case: generated triangles, median ms,
//    process CPU ms (all threads), millions of triangles per second, ns per triangle (flat across
//    sizes when the cost is linear in the output), a checksum of every output byte (positions,
//    attributes, indices, primitive ids: the same across thread counts, and across builds that must
//    not change the output), and the process's peak resident set so far (getrusage ru_maxrss; the
//    cases run smallest first within each mode, so the column's last value is the largest case's
//    peak).
// 2. Frames: scene::SceneRenderer at --size (default 1920 x 1080) on --threads, for
//    scenes/assets/models/BoxTextured and ../shared's DamagedHelmet and FlightHelmet (skipped with
//    a message when absent), or the models named on the command line: subdivision off, then
//    adaptive:4 and adaptive:1 displaced by the same height map (--scale, default 0.05). Per case:
//    rasterized triangles, median frame ms, tessellation ms, its share of the frame.
//
// Medians of --reps runs (default 5) after one untimed warm-up; the whole stage (allocation
// included) is timed, as a frame sees it. Benchmarks never fail on time. This VM's timings drift
// by about 15%: compare builds by running them back to back.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "tessera/raster/tessellation.h"
#include "tessera/raster/threading.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/displacement.h"
#include "tessera/techniques/surface.h"
#ifdef TESSERA_BENCH_FRAMES
#include "tessera/scenes/render.h"
#endif

using namespace tessera;
using techniques::Displace;
using techniques::TessellatedSurface;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double peakMiB() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) / 1024.0;
}

// The process's CPU time (all threads): on a shared machine it shows the work done where the
// wall time also shows waiting for a core.
double cpuMilliseconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

template <class F>
double millisecondsOf(F&& f) {
  const auto a = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
}

// FNV-1a over raw bytes.
struct Checksum {
  uint64_t h = 0xcbf29ce484222325ull;
  template <class T>
  void add(const std::vector<T>& v) {
    const auto* p = reinterpret_cast<const unsigned char*>(v.data());
    for (size_t i = 0; i < v.size() * sizeof(T); ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  }
};

// A 512 x 512 16-bit height map: smoothed value noise from an integer hash (no libm, so the same
// texels on every CPU), two octaves, full mip chain (as loadHeightMap builds one).
std::shared_ptr<const Texture2D> proceduralHeight() {
  constexpr int n = 512;
  auto hash = [](uint32_t x, uint32_t y) {
    uint32_t h = x * 0x8da6b343u ^ y * 0xd8163841u;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    return float(h & 0xffffu) / 65535.0f;
  };
  auto noise = [&](int x, int y, int cell) {  // bilinear between lattice values, tiling at n
    const int cx = x / cell, cy = y / cell, m = n / cell;
    const float fx = float(x % cell) / float(cell), fy = float(y % cell) / float(cell);
    const float sx = fx * fx * (3.0f - 2.0f * fx), sy = fy * fy * (3.0f - 2.0f * fy);
    auto at = [&](int i, int j) { return hash(uint32_t(i % m), uint32_t(j % m)); };
    const float a = at(cx, cy) + (at(cx + 1, cy) - at(cx, cy)) * sx;
    const float b = at(cx, cy + 1) + (at(cx + 1, cy + 1) - at(cx, cy + 1)) * sx;
    return a + (b - a) * sy;
  };
  std::vector<uint16_t> texels(size_t(n) * n);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const float h = 0.7f * noise(x, y, 32) + 0.3f * noise(x, y, 8);
      texels[size_t(y) * n + size_t(x)] = uint16_t(std::clamp(h, 0.0f, 1.0f) * 65535.0f + 0.5f);
    }
  return std::make_shared<const Texture2D>(
      Texture2D::fromImage(n, n, 1, 2, texels.data(), false, true));
}

// A cube sphere: each face an n x n grid pushed onto the unit sphere (sqrt only), with its own
// uv square, so vertices along the cube's edges are duplicated (welded seams with different uv).
struct Mesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;
};
Mesh cubeSphere(int n) {
  Mesh m;
  const glm::vec3 axes[6][3] = {
      {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  for (const auto& f : axes) {
    const uint32_t base = uint32_t(m.positions.size());
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const float u = float(i) / float(n), v = float(j) / float(n);
        const glm::vec3 p = f[0] + (2.0f * u - 1.0f) * f[1] + (2.0f * v - 1.0f) * f[2];
        const glm::vec3 s = p / std::sqrt(glm::dot(p, p));
        m.positions.push_back(s);
        m.normals.push_back(s);
        m.uvs.push_back({u, v});
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const uint32_t a = base + uint32_t(j * (n + 1) + i), b = a + 1, c = a + uint32_t(n + 1),
                       d = c + 1;
        m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
      }
  }
  return m;
}

struct StageCase {
  std::string name;
  Tessellator tessellator;
  int depth;     // uniform: rounds
  float pixels;  // adaptive: the edge target
};

struct StageResult {
  uint64_t triangles = 0, points = 0;
  double ms = 0, cpuMs = 0;
  uint64_t checksum = 0;
};

struct StageBench {
  Mesh mesh;
  std::vector<uint32_t> weld;
  techniques::SurfaceDerivatives derivatives;
  techniques::Surface surface;
  std::shared_ptr<const Texture2D> height;
  PipelineState state;
  glm::ivec2 viewport{1920, 1080};
  float scale = 0.05f;

  StageBench(std::shared_ptr<const Texture2D> h, float s) : height(std::move(h)), scale(s) {
    mesh = cubeSphere(4);
    weld = weldPositions(mesh.positions);
    derivatives = techniques::surfaceDerivatives(mesh.positions, mesh.uvs, mesh.indices);
    surface.vertices.positions = mesh.positions;
    surface.vertices.normals = mesh.normals;
    surface.vertices.texcoords[0] = mesh.uvs;
    // A fixed camera (no libm): eye (1.6, 1.2, 2.4) looking at the origin, focal length 2
    // (a vertical field of view of about 53 degrees), Vulkan depth 0..1, near 0.1, far 100.
    const glm::mat4 view =
        glm::lookAt(glm::vec3(1.6f, 1.2f, 2.4f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    const float f = 2.0f, aspect = float(viewport.x) / float(viewport.y), zn = 0.1f, zf = 100.0f;
    glm::mat4 proj(0.0f);
    proj[0][0] = f / aspect;
    proj[1][1] = -f;  // Vulkan: y down
    proj[2][2] = zf / (zn - zf);
    proj[2][3] = -1.0f;
    proj[3][2] = zn * zf / (zn - zf);
    surface.mvp = proj * view;
    state.convention = Convention::vulkan;
  }

  TessellatedSurface run(const StageCase& c) const {
    Displace dom;
    dom.settings.height = {height.get(), Sampler{}};
    dom.settings.scale = scale;
    dom.mvp = surface.mvp;
    dom.viewport = glm::vec2(viewport);
    TessellationState ts;
    ts.tessellator = c.tessellator;
    ts.uniformDepth = c.depth;
    ts.maxDepth = 12;
    ts.weld = weld;
    if (c.tessellator == Tessellator::adaptive) dom.edgePixels = c.pixels;
    return techniques::tessellateSurface(
        surface, mesh.indices, &derivatives,
        Tessellation<ScreenSpaceEdgeFactor, Displace>{ts, {c.pixels}, dom}, state, viewport);
  }

  StageResult measure(const StageCase& c, int reps) const {
    StageResult r;
    {
      const TessellatedSurface t = run(c);  // warm-up, and the output's checksum
      Checksum sum;
      sum.add(t.positions);
      sum.add(t.normals);
      sum.add(t.texcoords[0]);
      sum.add(t.indices);
      sum.add(t.primitiveIds);
      r.checksum = sum.h;
      r.triangles = t.stats.triangles;
      r.points = t.stats.points;
    }
    std::vector<double> ms;
    std::vector<double> cpu;
    for (int i = 0; i < reps; ++i) {
      const double c0 = cpuMilliseconds();
      ms.push_back(millisecondsOf([&] { run(c); }));
      cpu.push_back(cpuMilliseconds() - c0);
    }
    r.ms = median(ms);
    r.cpuMs = median(cpu);
    return r;
  }
};

struct Options {
  int reps = 5, threads = 2, width = 1920, height = 1080;
  float scale = 0.05f;
  std::string heightPath, only, json, onlyCase;  // onlyCase: one stage case (for profiling)
  bool quick = false;
  std::vector<std::string> models;
};

std::string jsonRows;  // the --json array's elements
void jsonRow(const std::string& row) { jsonRows += (jsonRows.empty() ? "\n  " : ",\n  ") + row; }

void stageSection(const Options& o, std::shared_ptr<const Texture2D> height) {
  const StageBench bench(std::move(height), o.scale);
  std::vector<StageCase> cases;
  for (int n = 2; n <= (o.quick ? 4 : 6); ++n)
    cases.push_back({"uniform:" + std::to_string(n), Tessellator::uniform, n, 0.0f});
  for (float e : {16.0f, 8.0f, 4.0f, 2.0f, 1.0f}) {
    if (o.quick && e < 4.0f) break;
    char name[32];
    std::snprintf(name, sizeof name, "adaptive:%g", double(e));
    cases.push_back({name, Tessellator::adaptive, 0, e});
  }
  std::printf(
      "stage: tessellateSurface with Displace, cube sphere of %zu triangles, %dx%d, "
      "median of %d\n",
      bench.mesh.indices.size() / 3, bench.viewport.x, bench.viewport.y, o.reps);
  std::printf("%-12s %7s %10s %9s %10s %10s %9s %8s %18s %9s\n", "case", "threads", "triangles",
              "points", "ms", "cpu ms", "Mtris/s", "ns/tri", "checksum", "peak MiB");
  const int threadCounts[2] = {1, o.threads};
  for (const StageCase& c : cases) {
    if (!o.onlyCase.empty() && c.name != o.onlyCase) continue;
    uint64_t first = 0;
    for (int k = 0; k < (o.threads == 1 ? 1 : 2); ++k) {
      setThreadCount(threadCounts[k]);
      const StageResult r = bench.measure(c, o.reps);
      if (k == 0) first = r.checksum;
      const double mtris = double(r.triangles) / (r.ms * 1e3);
      std::printf("%-12s %7d %10llu %9llu %10.2f %10.2f %9.2f %8.0f   %016llx%s %9.0f\n",
                  c.name.c_str(), threadCounts[k], (unsigned long long)r.triangles,
                  (unsigned long long)r.points, r.ms, r.cpuMs, mtris,
                  r.ms * 1e6 / double(r.triangles), (unsigned long long)r.checksum,
                  r.checksum == first ? " " : "!", peakMiB());
      std::fflush(stdout);
      char row[512];
      std::snprintf(row, sizeof row,
                    "{\"section\":\"stage\",\"case\":\"%s\",\"threads\":%d,\"triangles\":%llu,"
                    "\"points\":%llu,\"ms\":%.3f,\"cpu_ms\":%.3f,\"mtris_per_s\":%.3f,"
                    "\"ns_per_triangle\":%.1f,\"checksum\":\"%016llx\",\"peak_mib\":%.1f}",
                    c.name.c_str(), threadCounts[k], (unsigned long long)r.triangles,
                    (unsigned long long)r.points, r.ms, r.cpuMs, mtris,
                    r.ms * 1e6 / double(r.triangles), (unsigned long long)r.checksum, peakMiB());
      jsonRow(row);
    }
  }
  std::printf("(checksum: '!' where it differs from the 1-thread run's)\n");
}

#ifdef TESSERA_BENCH_FRAMES
void frameSection(const Options& o, std::shared_ptr<const Texture2D> height) {
  std::vector<std::string> models = o.models;
  if (models.empty()) {
    const std::string shared = TESSERA_SHARED_DIR;
    models = {TESSERA_SOURCE_DIR "/scenes/assets/models/BoxTextured/BoxTextured.gltf",
              shared + "/assets/models/DamagedHelmet/DamagedHelmet.glb",
              shared + "/assets/models/FlightHelmet/FlightHelmet.gltf"};
    if (o.quick) models.resize(1);
  }
  setThreadCount(o.threads);
  std::printf(
      "\nframes: SceneRenderer, lit, %dx%d, %d threads, displaced (scale %g), median of %d "
      "frames\n",
      o.width, o.height, o.threads, double(o.scale), o.reps);
  std::printf("%-20s %-12s %10s %10s %10s %8s %9s\n", "model", "subdivide", "triangles", "frame ms",
              "tess ms", "share", "peak MiB");
  for (const std::string& path : models) {
    const std::string name = std::filesystem::path(path).stem().string();
    if (!std::filesystem::exists(path)) {
      std::printf("%-20s skipped: %s is missing\n", name.c_str(), path.c_str());
      continue;
    }
    const scene::Scene sc = scene::loadGltf(path);
    for (const char* sub : {"off", "adaptive:4", "adaptive:1"}) {
      scene::RenderSettings s;
      s.width = o.width;
      s.height = o.height;
      s.subdivision = scene::parseSubdivision(sub);
      scene::Displacement d;
      d.height = height;
      d.scale = o.scale;
      s.displacement = d;
      const scene::SceneRenderer r(sc, s);
      ColorTarget color(o.width, o.height, r.targetFormat());
      DepthTarget depth(o.width, o.height);
      std::vector<double> frame, tess;
      for (int f = 0; f <= o.reps; ++f) {
        const double ms = millisecondsOf([&] { r.render(color, depth); });
        if (f == 0) continue;  // warm-up
        frame.push_back(ms);
        tess.push_back(r.lastTessellation().milliseconds);
      }
      const double mf = median(frame), mt = median(tess);
      const uint64_t triangles = s.subdivision.mode == scene::Subdivision::Mode::off
                                     ? r.triangleCount()
                                     : r.lastTessellation().triangles;
      std::printf("%-20s %-12s %10llu %10.1f %10.1f %8.3f %9.0f\n", name.c_str(), sub,
                  (unsigned long long)triangles, mf, mt, mt / mf, peakMiB());
      std::fflush(stdout);
      char row[512];
      std::snprintf(row, sizeof row,
                    "{\"section\":\"frame\",\"model\":\"%s\",\"subdivide\":\"%s\",\"threads\":%d,"
                    "\"w\":%d,\"h\":%d,\"triangles\":%llu,\"frame_ms\":%.3f,"
                    "\"tessellation_ms\":%.3f,\"tessellation_share\":%.4f,\"peak_mib\":%.1f}",
                    name.c_str(), sub, o.threads, o.width, o.height, (unsigned long long)triangles,
                    mf, mt, mt / mf, peakMiB());
      jsonRow(row);
    }
  }
}
#endif

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "bench_tessellation: %s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--reps") {
      o.reps = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--threads") {
      o.threads = std::max(1, std::atoi(value().c_str()));
    } else if (a == "--size") {
      std::sscanf(value().c_str(), "%dx%d", &o.width, &o.height);
    } else if (a == "--height") {
      o.heightPath = value();
    } else if (a == "--scale") {
      o.scale = std::strtof(value().c_str(), nullptr);
    } else if (a == "--only") {
      o.only = value();
    } else if (a == "--case") {
      o.onlyCase = value();
    } else if (a == "--json") {
      o.json = value();
    } else if (a == "--quick") {
      o.quick = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "bench_tessellation: unknown option %s\n", a.c_str());
      return 2;
    } else {
      o.models.push_back(a);
    }
  }
  std::shared_ptr<const Texture2D> height =
      o.heightPath.empty() ? proceduralHeight()
                           : std::make_shared<const Texture2D>(
                                 Texture2D::load(o.heightPath, false, true));  // as loadHeightMap
  std::printf("bench_tessellation: height map %s, %s lanes, %s scheduler\n",
              o.heightPath.empty() ? "procedural 512x512 u16" : o.heightPath.c_str(),
              simdEnabled() ? "SIMD" : "scalar", schedulerName());
  if (o.only.empty() || o.only == "stage") stageSection(o, height);
#ifdef TESSERA_BENCH_FRAMES
  if (o.only.empty() || o.only == "frames") frameSection(o, height);
#else
  if (o.only.empty() || o.only == "frames")
    std::printf("frames: skipped (built without scenes/, TESSERA_SCENES=OFF)\n");
#endif
  if (!o.json.empty()) {
    FILE* f = std::fopen(o.json.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "bench_tessellation: cannot write %s\n", o.json.c_str());
      return 1;
    }
    std::fprintf(f, "[%s\n]\n", jsonRows.c_str());
    std::fclose(f);
  }
  return 0;
}
