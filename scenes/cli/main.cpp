// tessera: the command-line renderer.
//
//   tessera render SCENE [options]      render a .gltf/.glb to an image
//
// Exit status: 0 success, 1 failure (a file that cannot be read or written, a bad scene),
// 2 bad arguments. A failed run never leaves a partial output file.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "tessera/raster/target.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"
#include "tessera/shading/color.h"
#include "tessera/shading/exactmath.h"

using namespace tessera;

namespace {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage = R"(usage: tessera render SCENE [options]

SCENE is a .gltf or .glb file.

options:
  --size WxH            output size (default 1280x720)
  -o, --out PATH        output image (.png, .exr, .hdr; format by extension)
  --camera N            the Nth camera node (depth-first); default the first, else automatic
  --look-at ex,ey,ez,cx,cy,cz,ux,uy,uz   eye, centre, up (right-handed, like glm::lookAt)
  --fov DEG             vertical field of view in degrees
  --near N, --far F     clip planes
  --convention vulkan|gl   window origin, fill rule and clip-space depth (default vulkan)
  --cull none|back|front   face culling (default: from each material's doubleSided)
  --linear              no sRGB anywhere: 8-bit textures are UNORM data, views write UNORM
  --view NAME           uv, normal, depth, primitive, lod, basecolor, overdraw
  --technique NAME      shading when no view is given (default lit)
  --param key=value     technique parameter (repeatable)
  --exposure EV         exposure for PNG output of float images (default 0)
  --threads N           worker threads (default: all cores)
  --repeat N            time N frames after one warm-up; prints one JSON line on stdout
  --scalar              use the scalar reference lanes instead of SIMD (same bytes)
  --quiet               no progress or notes on stderr
)";

struct Options {
  std::string scene;
  std::string out;
  scene::RenderSettings settings;
  float exposure = 0.0f;
  int threads = 0;
  int repeat = 0;
  bool quiet = false;
  bool scalar = false;
};

std::vector<float> parseFloats(const std::string& flag, const std::string& v, size_t n) {
  std::vector<float> r;
  std::stringstream ss(v);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    float f = std::strtof(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(f))
      throw UsageError(flag + ": '" + item + "' is not a number");
    r.push_back(f);
  }
  if (r.size() != n) throw UsageError(flag + " takes " + std::to_string(n) + " comma-separated numbers");
  return r;
}

float parseFloat(const std::string& flag, const std::string& v) { return parseFloats(flag, v, 1)[0]; }

int parseInt(const std::string& flag, const std::string& v, int lo, int hi) {
  char* end = nullptr;
  long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || n < lo || n > hi)
    throw UsageError(flag + ": '" + v + "' is not an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  return int(n);
}

Options parse(int argc, char** argv) {
  if (argc < 2) throw UsageError("no command");
  std::string cmd = argv[1];
  if (cmd == "-h" || cmd == "--help" || cmd == "help") {
    std::fputs(kUsage, stdout);
    std::exit(0);
  }
  if (cmd != "render") throw UsageError("unknown command '" + cmd + "'");
  Options o;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "--size") {
      std::string v = value();
      size_t x = v.find('x');
      if (x == std::string::npos) throw UsageError("--size: expected WxH, got '" + v + "'");
      o.settings.width = parseInt("--size", v.substr(0, x), 1, kMaxTargetSize);
      o.settings.height = parseInt("--size", v.substr(x + 1), 1, kMaxTargetSize);
    } else if (a == "-o" || a == "--out") {
      o.out = value();
    } else if (a == "--camera") {
      o.settings.camera.index = parseInt(a, value(), 0, 1 << 30);
    } else if (a == "--look-at") {
      std::vector<float> f = parseFloats(a, value(), 9);
      o.settings.camera.eye = glm::vec3(f[0], f[1], f[2]);
      o.settings.camera.centre = glm::vec3(f[3], f[4], f[5]);
      o.settings.camera.up = glm::vec3(f[6], f[7], f[8]);
      if (*o.settings.camera.eye == *o.settings.camera.centre)
        throw UsageError("--look-at: eye and centre coincide");
    } else if (a == "--fov") {
      float f = parseFloat(a, value());
      if (!(f > 0.0f && f < 180.0f)) throw UsageError("--fov: must be between 0 and 180 degrees");
      o.settings.camera.fovDegrees = f;
    } else if (a == "--near") {
      float f = parseFloat(a, value());
      if (!(f > 0.0f)) throw UsageError("--near: must be positive");
      o.settings.camera.zNear = f;
    } else if (a == "--far") {
      float f = parseFloat(a, value());
      if (!(f > 0.0f)) throw UsageError("--far: must be positive");
      o.settings.camera.zFar = f;
    } else if (a == "--convention") {
      std::string v = value();
      if (v == "vulkan") {
        o.settings.convention = Convention::vulkan;
      } else if (v == "gl") {
        o.settings.convention = Convention::gl;
      } else {
        throw UsageError("--convention: expected vulkan or gl, got '" + v + "'");
      }
    } else if (a == "--cull") {
      std::string v = value();
      if (v == "none") {
        o.settings.cull = CullMode::none;
      } else if (v == "back") {
        o.settings.cull = CullMode::back;
      } else if (v == "front") {
        o.settings.cull = CullMode::front;
      } else {
        throw UsageError("--cull: expected none, back or front, got '" + v + "'");
      }
    } else if (a == "--linear") {
      o.settings.linear = true;
    } else if (a == "--view") {
      std::string v = value();
      auto view = scene::parseView(v);
      if (!view)
        throw UsageError("--view: unknown view '" + v +
                         "' (uv, normal, depth, primitive, lod, basecolor, overdraw)");
      o.settings.view = *view;
    } else if (a == "--technique") {
      o.settings.technique = value();
    } else if (a == "--param") {
      std::string v = value();
      size_t eq = v.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--param: expected key=value");
      o.settings.params[v.substr(0, eq)] = v.substr(eq + 1);
    } else if (a == "--exposure") {
      o.exposure = parseFloat(a, value());
    } else if (a == "--threads") {
      o.threads = parseInt(a, value(), 1, 1024);
    } else if (a == "--repeat") {
      o.repeat = parseInt(a, value(), 1, 100000);
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--scalar") {
      o.scalar = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw UsageError("more than one SCENE given ('" + o.scene + "', '" + a + "')");
    }
  }
  if (o.scene.empty()) throw UsageError("no SCENE given");
  if (o.settings.camera.zNear && o.settings.camera.zFar &&
      !(*o.settings.camera.zNear < *o.settings.camera.zFar))
    throw UsageError("--near must be less than --far");
  if (o.out.empty()) o.out = std::filesystem::path(o.scene).stem().string() + ".png";
  std::string ext = std::filesystem::path(o.out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".png" && ext != ".exr" && ext != ".hdr")
    throw UsageError("--out: unsupported extension '" + ext + "' (use .png, .exr or .hdr)");
  return o;
}

/// The image written for the rendered target: float shading becomes sRGB-encoded 8-bit for PNG
/// (after exposure), overdraw counts become the colour ramp, everything else is written as is.
ColorTarget outputImage(const ColorTarget& target, const Options& o) {
  const bool png = std::filesystem::path(o.out).extension() == ".png" ||
                   std::filesystem::path(o.out).extension() == ".PNG";
  if (o.settings.view == scene::View::overdraw) {
    ColorTarget ramp(target.width(), target.height(), Format::rgba8Unorm);
    for (int32_t y = 0; y < target.height(); ++y)
      for (int32_t x = 0; x < target.width(); ++x) {
        glm::vec4 c = scene::overdrawColor(target.read(x, y).x);
        uint8_t* p = ramp.row(y) + size_t(x) * 4;
        for (int k = 0; k < 4; ++k) p[k] = floatToUnorm8(c[k]);
      }
    return ramp;
  }
  if (target.format() == Format::rgba32Float && png) {
    const float scale = float(exact::exp2(double(o.exposure)));
    ColorTarget out(target.width(), target.height(), Format::rgba8Srgb);
    for (int32_t y = 0; y < target.height(); ++y)
      for (int32_t x = 0; x < target.width(); ++x) {
        glm::vec4 c = target.read(x, y);
        uint8_t* p = out.row(y) + size_t(x) * 4;
        for (int k = 0; k < 3; ++k) p[k] = linearToSrgb8(c[k] * scale);
        p[3] = floatToUnorm8(c[3]);
      }
    return out;
  }
  return target;
}

int run(const Options& o) {
  const bool tty = isatty(2) && !o.quiet;
  if (o.threads) setThreadCount(o.threads);
  if (o.scalar) setSimdEnabled(false);
  auto t0 = std::chrono::steady_clock::now();
  scene::Scene sc = scene::loadGltf(o.scene);
  if (!o.quiet)
    for (const std::string& w : sc.warnings) std::fprintf(stderr, "tessera: warning: %s\n", w.c_str());
  scene::SceneRenderer renderer(sc, o.settings);
  ColorTarget color(o.settings.width, o.settings.height, renderer.targetFormat());
  DepthTarget depth(o.settings.width, o.settings.height);
  auto t1 = std::chrono::steady_clock::now();
  if (tty) std::fprintf(stderr, "loaded %s in %.0f ms\n", o.scene.c_str(),
                        std::chrono::duration<double, std::milli>(t1 - t0).count());

  std::vector<double> times;
  DrawStats stats;
  const int frames = o.repeat ? o.repeat + 1 : 1;  // the first of a timed run is the warm-up
  for (int f = 0; f < frames; ++f) {
    auto a = std::chrono::steady_clock::now();
    stats = renderer.render(color, depth);
    auto b = std::chrono::steady_clock::now();
    if (o.repeat && f > 0) times.push_back(std::chrono::duration<double, std::milli>(b - a).count());
    if (tty && o.repeat) std::fprintf(stderr, "\rframe %d/%d", f, o.repeat);
  }
  if (tty && o.repeat) std::fprintf(stderr, "\n");

  writeImage(outputImage(color, o), o.out);
  if (o.repeat) {
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double t : times) mean += t;
    mean /= double(times.size());
    size_t n = sorted.size();
    double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    std::printf(
        "{\"scene\": \"%s\", \"ms_per_frame\": %.3f, \"ms_median\": %.3f, \"ms_min\": %.3f, "
        "\"frames\": %d, \"triangles\": %llu, \"w\": %d, \"h\": %d, \"threads\": %d, "
        "\"simd\": %s, \"view\": \"%s\", \"quads\": %llu, \"fragments\": %llu, "
        "\"helper_lanes\": %llu, \"early_z_rejected\": %llu}\n",
        o.scene.c_str(), mean, median, sorted.front(), o.repeat,
        (unsigned long long)renderer.triangleCount(), o.settings.width, o.settings.height,
        threadCount(), simdEnabled() ? "true" : "false", scene::viewName(o.settings.view),
        (unsigned long long)stats.quads, (unsigned long long)stats.fragments,
        (unsigned long long)stats.helperLanes, (unsigned long long)stats.earlyRejected);
  }
  if (!o.quiet) std::fprintf(stderr, "wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  try {
    o = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    return run(o);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  }
}
