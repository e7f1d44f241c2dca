// tessera: the command-line renderer.
//
//   tessera render SCENE [options]      render a .gltf/.glb or a scene file (.json) to an image
//   tessera defaults [--out DIR]        render the default scene set into DIR
//
// Exit status: 0 success; 1 failure: a file that cannot be read or written, a bad scene or scene
// file (the message names the file and the element); 2 bad arguments (an unknown option, a
// malformed value, a camera or technique the scene cannot give). A failed run never leaves a
// partial output file: images are written to a temporary file and renamed into place.
// stdout carries results only (--repeat's JSON line, `defaults`' list); progress goes to stderr,
// as a bar, only when stderr is a terminal and the work takes more than about a second.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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
       tessera defaults [--out DIR] [--scenes DIR] [--threads N] [--quiet]

SCENE is a .gltf or .glb file, or a scene file (.json) that names a glTF file and any of the
options below (see docs/scenes.md); options on the command line override the scene file's.
`defaults` renders every scene file of the built-in default set into DIR (default: out).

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
  std::string env;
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

/// A scene file's settings as command-line arguments, so that both go through one parser (and
/// give the same errors). Throws SceneFileError naming the file and the key.
struct SceneFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<std::string> sceneFileArgs(const std::string& path, std::string& gltf) {
  std::ifstream in(path);
  if (!in) throw SceneFileError(path + ": cannot open the scene file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw SceneFileError(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw SceneFileError(path + ": the scene file must be a JSON object");
  auto str = [&](const char* key) -> std::string {
    const auto& v = j.at(key);
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number()) return v.dump();
    throw SceneFileError(path + ": \"" + key + "\" must be a string or a number");
  };
  std::vector<std::string> args;
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    if (k == "gltf") {
      gltf = (std::filesystem::path(path).parent_path() / str("gltf")).lexically_normal().string();
    } else if (k == "size" || k == "view" || k == "technique" || k == "convention" ||
               k == "cull" || k == "exposure" || k == "fov" || k == "near" || k == "far" ||
               k == "camera" || k == "env") {
      args.push_back("--" + k);
      args.push_back(k == "env" ? (std::filesystem::path(path).parent_path() / str("env")).string()
                                : str(k.c_str()));
    } else if (k == "look-at") {
      if (!it->is_array()) throw SceneFileError(path + ": \"look-at\" must be an array of 9 numbers");
      std::string v;
      for (const auto& n : *it) v += (v.empty() ? "" : ",") + n.dump();
      args.push_back("--look-at");
      args.push_back(v);
    } else if (k == "linear") {
      if (!it->is_boolean()) throw SceneFileError(path + ": \"linear\" must be true or false");
      if (it->get<bool>()) args.push_back("--linear");
    } else if (k == "params") {
      if (!it->is_object()) throw SceneFileError(path + ": \"params\" must be an object");
      for (auto p = it->begin(); p != it->end(); ++p) {
        args.push_back("--param");
        args.push_back(p.key() + "=" + (p->is_string() ? p->get<std::string>() : p->dump()));
      }
    } else if (k == "output" || k == "description") {
      // used by `tessera defaults` / documentation only
    } else {
      throw SceneFileError(path + ": unknown key \"" + k + "\"");
    }
  }
  if (gltf.empty()) throw SceneFileError(path + ": no \"gltf\" file named");
  return args;
}

Options parseOptions(const std::vector<std::string>& args) {
  Options o;
  const int argc = int(args.size());
  for (int i = 0; i < argc; ++i) {
    std::string a = args[size_t(i)];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return args[size_t(++i)];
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
    } else if (a == "--env") {
      o.env = value();
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option '" + a + "'");
    } else if (o.scene.empty()) {
      o.scene = a;
    } else {
      throw UsageError("more than one SCENE given ('" + o.scene + "', '" + a + "')");
    }
  }
  if (o.scene.empty()) throw UsageError("no SCENE given");
  if (!o.env.empty()) throw UsageError("--env: environment maps arrive with the techniques; not supported yet");
  if (o.settings.camera.zNear && o.settings.camera.zFar &&
      !(*o.settings.camera.zNear < *o.settings.camera.zFar))
    throw UsageError("--near must be less than --far");
  if (o.out.empty()) o.out = std::filesystem::path(o.scene).stem().string() + ".png";
  if (!std::filesystem::path(o.out).parent_path().empty() &&
      !std::filesystem::is_directory(std::filesystem::path(o.out).parent_path()))
    throw UsageError("--out: the folder '" + std::filesystem::path(o.out).parent_path().string() +
                     "' does not exist");
  std::string ext = std::filesystem::path(o.out).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext != ".png" && ext != ".exr" && ext != ".hdr")
    throw UsageError("--out: unsupported extension '" + ext + "' (use .png, .exr or .hdr)");
  return o;
}

/// `tessera render` arguments. A scene file (.json) contributes its settings first, so that the
/// options on the command line override them.
Options parseRender(const std::vector<std::string>& args) {
  Options o = parseOptions(args);
  if (std::filesystem::path(o.scene).extension() != ".json") return o;
  std::string gltf;
  std::vector<std::string> all = sceneFileArgs(o.scene, gltf);
  bool explicitOut = false;
  for (const std::string& a : args) {
    explicitOut = explicitOut || a == "-o" || a == "--out";
    all.push_back(a == o.scene ? gltf : a);
  }
  Options r = parseOptions(all);
  if (!explicitOut) r.out = std::filesystem::path(o.scene).stem().string() + ".png";
  return r;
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

/// Renders; returns the milliseconds of the (last) frame.
double run(const Options& o) {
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

  const double lastMs = std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - t1).count() / double(frames);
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
  return lastMs;
}

/// The built-in default set: scenes/defaults/*.json next to the sources, or in the installed
/// share folder.
std::filesystem::path defaultScenesDir(const char* argv0) {
  namespace fs = std::filesystem;
  for (fs::path p : {fs::path(TESSERA_SOURCE_DIR) / "scenes" / "defaults",
                     fs::path(argv0).parent_path() / ".." / "share" / "tessera" / "defaults"}) {
    if (fs::is_directory(p)) return p;
  }
  throw std::runtime_error("cannot find the default scene set (scenes/defaults)");
}

int runDefaults(const std::vector<std::string>& args, const char* argv0) {
  namespace fs = std::filesystem;
  std::string outDir = "out", scenesDir;
  std::vector<std::string> passOn;
  bool quiet = false;
  for (size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(args[i] + " needs a value");
      return args[++i];
    };
    if (args[i] == "--out" || args[i] == "-o") {
      outDir = value();
    } else if (args[i] == "--scenes") {
      scenesDir = value();
    } else if (args[i] == "--threads") {
      passOn.push_back("--threads");
      passOn.push_back(value());
    } else if (args[i] == "--quiet") {
      quiet = true;
    } else {
      throw UsageError("defaults: unknown option '" + args[i] + "'");
    }
  }
  fs::path dir = scenesDir.empty() ? defaultScenesDir(argv0) : fs::path(scenesDir);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir.string() + ": no scene files (*.json)");
  fs::create_directories(outDir);
  std::printf("rendering %zu default scenes from %s into %s\n", files.size(), dir.string().c_str(),
              fs::absolute(outDir).string().c_str());
  auto total0 = std::chrono::steady_clock::now();
  for (const fs::path& f : files) {
    std::ifstream in(f);
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    std::string name = f.stem().string() + ".png";
    if (j.is_object() && j.contains("output") && j["output"].is_string()) name = j["output"];
    std::vector<std::string> a = {f.string(), "-o", (fs::path(outDir) / name).string(), "--quiet"};
    a.insert(a.end(), passOn.begin(), passOn.end());
    auto t0 = std::chrono::steady_clock::now();
    run(parseRender(a));
    double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %-40s %8.0f ms  (%s)\n", name.c_str(), ms, f.filename().string().c_str());
    std::fflush(stdout);
  }
  double all = std::chrono::duration<double>(std::chrono::steady_clock::now() - total0).count();
  if (!quiet) std::printf("done: %zu images in %s (%.1f s)\n", files.size(),
                          fs::absolute(outDir).string().c_str(), all);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  std::vector<std::string> args(argv + std::min(argc, 2), argv + argc);
  std::string cmd = argc >= 2 ? argv[1] : "";
  try {
    if (cmd == "-h" || cmd == "--help" || cmd == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (cmd == "defaults") return runDefaults(args, argv[0]);
    if (cmd != "render") throw UsageError(cmd.empty() ? "no command" : "unknown command '" + cmd + "'");
    o = parseRender(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n\n%s", e.what(), kUsage);
    return 2;
  } catch (const SceneFileError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  }
  try {
    run(o);
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  }
}
