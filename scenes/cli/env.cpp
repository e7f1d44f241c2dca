#include "env.h"

#include "cli_util.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/raster/target.h"
#include "tessera/raster/threading.h"
#include "tessera/shading/color.h"
#include "tessera/shading/texture.h"
#include "tessera/shading/texture_cube.h"
#include "tessera/techniques/env_convert.h"
#include "tessera/techniques/env_filter.h"
#include "tessera/techniques/envmap.h"

namespace fs = std::filesystem;
using namespace tessera;
using namespace tessera::techniques;

namespace {

constexpr int32_t kMaxSize = 16384;

const char* kEnvUsage =
    R"(usage: tessera env convert IN -o OUT --to cube|latlong|sphere|paraboloid [--size N] [--layout L]
       tessera env filter IN -o OUT --filter phong|ggx|irradiance [--size N] [--levels L]
                          [--gloss-scale S] [--gloss-bias B] [--layout L]
       tessera env sh IN [-o OUT] [--size N] [--json]
       tessera env info IN [--json]
common: [--from latlong|cube|sphere|paraboloid] [--linear] [--threads N] [--time] [--quiet]

IN is one image, its layout found from its proportions (2:1 lat-long, 1:1 sphere map, 4:3 and
3:4 crosses, 6:1 and 1:6 strips; --from paraboloid for a 2:1 paraboloid pair, --from says which
when a shape fits several), or six faces px,nx,py,ny,pz,nz (+X,-X,+Y,-Y,+Z,-Z) comma-separated.
8-bit images are sRGB (--linear: UNORM data), HDR and EXR float; the format of OUT follows its
extension (.png 8-bit sRGB, .hdr, .exr float). A cube is written as a horizontal cross unless
--layout faces|hcross|vcross|hstrip|vstrip says otherwise; faces writes OUT_px, OUT_nx, OUT_py,
OUT_ny, OUT_pz, OUT_nz (before the extension). A filtered cube with several levels is written as
OUT_mip0, OUT_mip1, ... (then _px... for faces).
  convert   resamples into --to (default size: the source's texel density; --size N is a cube's
            face, a lat-long's or paraboloid's height (2N x N), a sphere map's side)
  filter    phong: a normalized Phong lobe per level, exponent 2^(S (1 - l/(L-1)) + B), S = 10,
            B = 1 by default (cmft's glossScale/glossBias); ggx: the split-sum's radiance, roughness
            l/(L-1); irradiance: the cosine convolution (one level). --size N per face (default
            256; irradiance 64), --levels L (default 8)
  sh        prints the nine spherical-harmonic coefficients of the radiance and how far their
            irradiance is from the brute-force one; -o writes the SH irradiance cube (--size, 64)
  info      the layout, size, format, value range and non-finite texels, and the conventions
NaN and Inf texels are counted, reported and replaced by 0 before anything else reads them.
--time prints each stage's time on stdout. exit status: 0 success, 1 a file, 2 bad arguments
)";

struct Usage : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Refuses an output image larger than a target can be (16384 a side), before any work: the
/// image a mapping or cube layout makes of `size`.
void checkOutputSize(env::Mapping m, env::CubeLayout layout, int32_t size) {
  int64_t w = size, h = size;
  if (m == env::Mapping::latLong || m == env::Mapping::paraboloid) w = 2 * int64_t(size);
  if (m == env::Mapping::cube) {
    if (layout == env::CubeLayout::hcross) w = 4 * int64_t(size), h = 3 * int64_t(size);
    if (layout == env::CubeLayout::vcross) w = 3 * int64_t(size), h = 4 * int64_t(size);
    if (layout == env::CubeLayout::hstrip) w = 6 * int64_t(size);
    if (layout == env::CubeLayout::vstrip) h = 6 * int64_t(size);
  }
  if (w > kMaxSize || h > kMaxSize)
    throw Usage("the output would be " + std::to_string(w) + "x" + std::to_string(h) +
                " texels, more than " + std::to_string(kMaxSize) + " a side: a smaller --size" +
                (m == env::Mapping::cube ? " or --layout faces" : ""));
}

struct Args {
  std::string command, input, output;
  std::optional<env::Mapping> from, to;
  std::optional<env::CubeLayout> layout;
  std::string filter;
  int32_t size = 0;
  int levels = 8;
  bool levelsGiven = false;
  double glossScale = 10.0, glossBias = 1.0;
  bool linear = false, time = false, quiet = false, json = false;
  int threads = 0;
};

int32_t parseSize(const std::string& flag, const std::string& v, int32_t lo, int32_t hi) {
  size_t used = 0;
  long long n = 0;
  try {
    n = std::stoll(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty()) throw Usage(flag + " wants a whole number, not '" + v + "'");
  if (n < lo || n > hi)
    throw Usage(flag + " " + v + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  return int32_t(n);
}
double parseNumber(const std::string& flag, const std::string& v) {
  size_t used = 0;
  double x = 0.0;
  try {
    x = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != v.size() || v.empty() || !std::isfinite(x))
    throw Usage(flag + " wants a number, not '" + v + "'");
  return x;
}

Args parseArgs(const std::vector<std::string>& a) {
  Args o;
  if (a.empty()) throw Usage("env: no command (convert, filter, sh, info)");
  o.command = a[0];
  if (o.command != "convert" && o.command != "filter" && o.command != "sh" && o.command != "info")
    throw Usage("env: unknown command '" + o.command + "' (convert, filter, sh, info)");
  for (size_t i = 1; i < a.size(); ++i) {
    const std::string& f = a[i];
    auto value = [&]() -> const std::string& {
      if (i + 1 >= a.size()) throw Usage(f + " needs a value");
      return a[++i];
    };
    auto mapping = [&]() {
      const std::string& v = value();
      const auto m = env::parseMapping(v);
      if (!m) throw Usage(f + " '" + v + "': cube, latlong, sphere or paraboloid");
      return *m;
    };
    if (f == "-o" || f == "--out") {
      o.output = value();
    } else if (f == "--to") {
      o.to = mapping();
    } else if (f == "--from") {
      o.from = mapping();
    } else if (f == "--layout") {
      const std::string& v = value();
      o.layout = env::parseLayout(v);
      if (!o.layout) throw Usage("--layout '" + v + "': faces, hcross, vcross, hstrip or vstrip");
    } else if (f == "--filter") {
      o.filter = value();
      if (o.filter != "phong" && o.filter != "ggx" && o.filter != "irradiance")
        throw Usage("--filter '" + o.filter + "': phong, ggx or irradiance");
    } else if (f == "--size") {
      o.size = parseSize(f, value(), 1, kMaxSize);
    } else if (f == "--levels") {
      o.levels = parseSize(f, value(), 1, 15);
      o.levelsGiven = true;
    } else if (f == "--gloss-scale") {
      o.glossScale = parseNumber(f, value());
      if (o.glossScale < 0.0 || o.glossScale > 20.0) throw Usage("--gloss-scale is outside 0..20");
    } else if (f == "--gloss-bias") {
      o.glossBias = parseNumber(f, value());
      if (o.glossBias < -10.0 || o.glossBias > 20.0) throw Usage("--gloss-bias is outside -10..20");
    } else if (f == "--threads") {
      o.threads = parseSize(f, value(), 1, 1024);
    } else if (f == "--linear") {
      o.linear = true;
    } else if (f == "--time") {
      o.time = true;
    } else if (f == "--quiet") {
      o.quiet = true;
    } else if (f == "--json") {
      o.json = true;
    } else if (!f.empty() && f[0] == '-') {
      throw Usage("env " + o.command + ": unknown option " + f);
    } else if (o.input.empty()) {
      o.input = f;
    } else {
      throw Usage("env " + o.command + ": one input, not '" + o.input + "' and '" + f + "'");
    }
  }
  if (o.input.empty()) throw Usage("env " + o.command + ": no input");
  const bool needsOutput = o.command == "convert" || o.command == "filter";
  if (needsOutput && o.output.empty()) throw Usage("env " + o.command + ": no -o OUT");
  if (o.command == "convert" && !o.to) throw Usage("env convert: no --to");
  if (o.command == "filter" && o.filter.empty()) throw Usage("env filter: no --filter");
  if (o.command == "filter" && o.to && *o.to != env::Mapping::cube)
    throw Usage("env filter writes cubes (--to cube or no --to)");
  if (o.command == "filter") {
    const int32_t size = o.size > 0 ? o.size : (o.filter == "irradiance" ? 64 : 256);
    if (o.filter == "irradiance" && o.levelsGiven)
      throw Usage("--levels: an irradiance map has one level");
    int maxLevels = 1;
    for (int32_t s = size; s > 1; s /= 2) ++maxLevels;
    if (o.filter != "irradiance" && o.levels > maxLevels)
      throw Usage("--levels " + std::to_string(o.levels) + ": a " + std::to_string(size) +
                  "-texel face has " + std::to_string(maxLevels) + " levels");
    checkOutputSize(env::Mapping::cube, o.layout.value_or(env::CubeLayout::hcross), size);
  }
  if (o.command == "sh" && !o.output.empty())
    checkOutputSize(env::Mapping::cube, o.layout.value_or(env::CubeLayout::hcross),
                    o.size > 0 ? o.size : 64);
  if (!o.output.empty()) {
    std::string ext = fs::path(o.output).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".png" && ext != ".hdr" && ext != ".exr")
      throw Usage("-o " + o.output + ": the extension must be .png, .hdr or .exr");
  }
  return o;
}

// --- Reading
// ---------------------------------------------------------------------------------------

/// IN, read by the library: its argument errors are usage errors (2), the rest file errors (1).
env::LoadedEnvMap loadArg(const Args& o) {
  try {
    return env::loadEnvMap(o.input, o.from, o.linear);
  } catch (const std::invalid_argument& e) {
    throw Usage(e.what());
  }
}

// --- Writing: every file to a temporary name first, renamed only when all were written ---------

struct PendingFiles {
  std::vector<std::pair<fs::path, fs::path>> files;  // temporary, final
  ~PendingFiles() {
    std::error_code ec;
    for (const auto& f : files) fs::remove(f.first, ec);
  }
  void commit() {
    for (const auto& f : files) {
      std::error_code ec;
      fs::rename(f.first, f.second, ec);
      if (ec) throw FileError(f.second.string() + ": cannot write (" + ec.message() + ")");
    }
    files.clear();
  }
};

/// OUT with `suffix` before the extension.
std::string withSuffix(const std::string& out, const std::string& suffix) {
  const fs::path p(out);
  return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

/// Writes `width` x `height` texels of f(x, y) (linear) to `path` (PNG: sRGB-encoded 8-bit, or
/// UNORM with --linear; HDR/EXR: float) under a temporary name, recorded in `pending`.
template <class F>
void writeTexels(PendingFiles& pending, const std::string& path, int32_t width, int32_t height,
                 bool linear, const F& f) {
  const bool png = lowerExtension(path) == ".png";
  ColorTarget target(width, height, png ? Format::rgba8Unorm : Format::rgba32Float);
  for (int32_t y = 0; y < height; ++y)
    for (int32_t x = 0; x < width; ++x) {
      const glm::vec4 c = f(x, y);
      if (png) {
        uint8_t* p = target.row(y) + size_t(x) * 4;
        for (int k = 0; k < 3; ++k) p[k] = linear ? floatToUnorm8(c[k]) : linearToSrgb8(c[k]);
        p[3] = floatToUnorm8(c[3]);
      } else {
        std::memcpy(target.row(y) + size_t(x) * 16, &c, 16);
      }
    }
  const fs::path final(path);
  // Built piecewise: GCC 12 misreports "." + string (-Wrestrict).
  std::string name = ".";
  name += final.stem().string();
  name += ".tmp-";
  name += std::to_string(getpid());
  name += final.extension().string();
  const fs::path tmp = final.parent_path() / name;
  pending.files.emplace_back(tmp, final);
  try {
    writeImage(target, tmp.string());
  } catch (const std::exception& e) {
    throw FileError(path + ": cannot write (" + e.what() + ")");
  }
}

void writeTexture(PendingFiles& pending, const std::string& path, const Texture2D& t, int level,
                  bool linear) {
  writeTexels(pending, path, t.width(level), t.height(level), linear,
              [&](int32_t x, int32_t y) { return t.texel(level, x, y); });
}

const char* const kFaceSuffix[6] = {"_px", "_nx", "_py", "_ny", "_pz", "_nz"};

/// Writes `levels` levels of a cube in `layout` (OUT_mip<N> when several levels).
void writeCube(PendingFiles& pending, const std::string& out, const TextureCube& cube,
               env::CubeLayout layout, int levels, bool linear) {
  for (int l = 0; l < levels; ++l) {
    const std::string base = levels > 1 ? withSuffix(out, "_mip" + std::to_string(l)) : out;
    if (layout == env::CubeLayout::faces) {
      for (int f = 0; f < 6; ++f)
        writeTexture(pending, withSuffix(base, kFaceSuffix[f]), cube.face(f), l, linear);
    } else {
      writeTexture(pending, base, env::layoutImage(cube, layout, l), 0, linear);
    }
  }
}

void writeMap(PendingFiles& pending, const std::string& out, const env::EnvMap& m,
              env::CubeLayout layout, bool linear) {
  if (m.mapping == env::Mapping::cube)
    writeCube(pending, out, m.cube, layout, 1, linear);
  else
    writeTexture(pending, out, m.image, 0, linear);
}

/// `s` as a JSON string's contents.
std::string jsonEscape(const std::string& s) {
  std::string r;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      r += '\\';
      r += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", unsigned(static_cast<unsigned char>(c)));
      r += buf;
    } else {
      r += c;
    }
  }
  return r;
}

// --- Progress and timing
// ---------------------------------------------------------------------------

class Stages {
 public:
  explicit Stages(const Args& o) : o_(o), progress_(!o.quiet && isatty(2)) {}
  template <class F>
  auto run(const char* name, const F& f) {
    const auto t0 = std::chrono::steady_clock::now();
    bar_ = std::make_unique<ProgressBar>(progress_, std::string("tessera env: ") + name,
                                         std::chrono::milliseconds(500));
    auto r = f();
    bar_.reset();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times_.emplace_back(name, s);
    return r;
  }
  /// The running stage's progress bar as a callback (drawn after half a second, on a terminal).
  env::Progress progress() {
    if (!progress_) return {};
    return [this](double fraction) {
      if (bar_) bar_->update(fraction);
    };
  }
  void report() const {
    if (!o_.time) return;
    double total = 0.0;
    for (const auto& [name, s] : times_) {
      std::printf("%-10s %8.3f s\n", name, s);
      total += s;
    }
    std::printf("%-10s %8.3f s (%d threads)\n", "total", total, threadCount());
  }

 private:
  const Args& o_;
  bool progress_;
  std::unique_ptr<ProgressBar> bar_;
  std::vector<std::pair<const char*, double>> times_;
};

void noteNonFinite(const Args& o, const env::LoadedEnvMap& in) {
  if (in.nonFinite > 0 && !o.quiet)
    std::fprintf(stderr, "tessera env: %s: %zu NaN or Inf channel value(s), replaced by 0\n",
                 o.input.c_str(), in.nonFinite);
}

env::EnvMap asCube(const env::EnvMap& m, int32_t size) {
  if (m.mapping == env::Mapping::cube && (size == 0 || m.cube.size() == size)) return m;
  return env::convert(m, env::Mapping::cube,
                      size > 0 ? size : env::defaultSize(m, env::Mapping::cube));
}

// --- The commands
// -----------------------------------------------------------------------------------

int convertCommand(const Args& o) {
  Stages st(o);
  const env::LoadedEnvMap in = st.run("load", [&] { return loadArg(o); });
  noteNonFinite(o, in);
  const int32_t size = o.size > 0 ? o.size : env::defaultSize(in.map, *o.to);
  checkOutputSize(*o.to, o.layout.value_or(env::CubeLayout::hcross), size);
  const env::EnvMap out = st.run("convert", [&] { return env::convert(in.map, *o.to, size); });
  st.run("write", [&] {
    PendingFiles pending;
    writeMap(pending, o.output, out, o.layout.value_or(env::CubeLayout::hcross), o.linear);
    pending.commit();
    return 0;
  });
  st.report();
  return 0;
}

int filterCommand(const Args& o) {
  Stages st(o);
  const env::LoadedEnvMap in = st.run("load", [&] { return loadArg(o); });
  noteNonFinite(o, in);
  const bool irradiance = o.filter == "irradiance";
  const int32_t size = o.size > 0 ? o.size : (irradiance ? 64 : 256);
  // The source as a cube at the output's size; for irradiance, 128 per face at most (its filter
  // integrates the source's 32-texel level).
  const int32_t sourceSize =
      irradiance ? std::min(128, env::defaultSize(in.map, env::Mapping::cube)) : size;
  const env::EnvMap source = st.run("convert", [&] { return asCube(in.map, sourceSize); });
  const int levels = irradiance ? 1 : o.levels;
  const TextureCube filtered = st.run("filter", [&] {
    if (o.filter == "phong") {
      env::PhongOptions p;
      p.size = size, p.levels = levels, p.glossScale = o.glossScale, p.glossBias = o.glossBias;
      return env::filterPhong(source.cube, p, st.progress());
    }
    if (o.filter == "ggx") {
      env::GgxOptions g;
      g.size = size, g.levels = levels;
      return env::filterGgx(source.cube, g, st.progress());
    }
    return env::filterIrradiance(source.cube, size, st.progress());
  });
  st.run("write", [&] {
    PendingFiles pending;
    writeCube(pending, o.output, filtered, o.layout.value_or(env::CubeLayout::hcross), levels,
              o.linear);
    pending.commit();
    return 0;
  });
  st.report();
  return 0;
}

const char* const kShNames[9] = {"L00", "L1-1", "L10", "L11", "L2-2", "L2-1", "L20", "L21", "L22"};

int shCommand(const Args& o) {
  Stages st(o);
  const env::LoadedEnvMap in = st.run("load", [&] { return loadArg(o); });
  noteNonFinite(o, in);
  // 128 texels per face at most: nine smooth basis functions need no more.
  const env::EnvMap source = st.run("convert", [&] {
    return asCube(in.map, std::min(128, env::defaultSize(in.map, env::Mapping::cube)));
  });
  const env::SphericalHarmonics9 sh = st.run("sh", [&] { return env::projectSH9(source.cube); });
  // How far the nine coefficients' irradiance is from the brute-force convolution.
  const int32_t n = 32;
  const TextureCube brute =
      st.run("irradiance", [&] { return env::filterIrradiance(source.cube, n, {}); });
  double sumAbs = 0.0, sumRef = 0.0, worst = 0.0;
  for (int f = 0; f < 6; ++f)
    for (int32_t j = 0; j < n; ++j)
      for (int32_t i = 0; i < n; ++i) {
        const glm::dvec3 d = glm::normalize(env::cubeTexelDirection(f, i, j, n));
        const glm::dvec3 a = env::irradianceSH9(sh, d);
        const glm::dvec3 b(brute.texel(f, 0, i, j));
        const double w = env::cubeTexelSolidAngle(i, j, n);
        const double ref = (b.x + b.y + b.z) / 3.0;
        const double err = (std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z)) / 3.0;
        sumAbs += w * err, sumRef += w * ref;
        if (ref > 0.0) worst = std::max(worst, err / ref);
      }
  const double meanRel = sumRef > 0.0 ? sumAbs / sumRef : 0.0;
  if (o.json) {
    std::printf("{\"input\":\"%s\",\"coefficients\":[", jsonEscape(o.input).c_str());
    for (int k = 0; k < 9; ++k)
      std::printf("%s[%.9g,%.9g,%.9g]", k ? "," : "", sh.c[size_t(k)].x, sh.c[size_t(k)].y,
                  sh.c[size_t(k)].z);
    std::printf("],\"irradianceError\":{\"mean\":%.6g,\"max\":%.6g}}\n", meanRel, worst);
  } else {
    std::printf("spherical harmonics of %s (radiance; bands 0-2, Ramamoorthi-Hanrahan basis)\n",
                o.input.c_str());
    for (int k = 0; k < 9; ++k)
      std::printf("  %-5s %12.6f %12.6f %12.6f\n", kShNames[k], sh.c[size_t(k)].x,
                  sh.c[size_t(k)].y, sh.c[size_t(k)].z);
    std::printf(
        "irradiance from SH vs the brute-force convolution (%dx%d per face): mean %.2f%%, "
        "largest %.2f%% of the local value\n",
        n, n, 100.0 * meanRel, 100.0 * worst);
  }
  if (!o.output.empty()) {
    const int32_t size = o.size > 0 ? o.size : 64;
    const TextureCube cube = env::irradianceCubeSH9(sh, size);
    PendingFiles pending;
    writeCube(pending, o.output, cube, o.layout.value_or(env::CubeLayout::hcross), 1, o.linear);
    pending.commit();
  }
  st.report();
  return 0;
}

int infoCommand(const Args& o) {
  const env::LoadedEnvMap in = loadArg(o);
  const env::EnvMap& m = in.map;
  glm::dvec3 lo(1e300), hi(-1e300), sum(0.0);
  double omega = 0.0;
  auto add = [&](glm::vec4 c, double w) {
    lo = glm::min(lo, glm::dvec3(c)), hi = glm::max(hi, glm::dvec3(c));
    sum += w * glm::dvec3(c), omega += w;
  };
  if (m.mapping == env::Mapping::cube) {
    const int32_t n = m.cube.size();
    for (int f = 0; f < 6; ++f)
      for (int32_t j = 0; j < n; ++j)
        for (int32_t i = 0; i < n; ++i)
          add(m.cube.texel(f, 0, i, j), env::cubeTexelSolidAngle(i, j, n));
  } else {
    const int32_t w = m.image.width(), h = m.image.height();
    for (int32_t y = 0; y < h; ++y)
      for (int32_t x = 0; x < w; ++x) {
        const double d = env::solidAngleDensity(m.mapping, {(x + 0.5) / w, (y + 0.5) / h});
        if (d > 0.0) add(m.image.texel(0, x, y), d);
      }
  }
  const glm::dvec3 mean = sum / omega;
  const int32_t size = m.mapping == env::Mapping::cube ? m.cube.size() : m.image.height();
  if (o.json) {
    std::printf(
        "{\"input\":\"%s\",\"mapping\":\"%s\",\"layout\":\"%s\",\"width\":%d,\"height\":%d,"
        "\"size\":%d,\"format\":\"%s\",\"min\":[%.9g,%.9g,%.9g],\"max\":[%.9g,%.9g,%.9g],"
        "\"mean\":[%.9g,%.9g,%.9g],\"nonFinite\":%zu}\n",
        jsonEscape(o.input).c_str(), env::mappingName(m.mapping), jsonEscape(in.layout).c_str(),
        in.width, in.height, size, in.format.c_str(), lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, mean.x,
        mean.y, mean.z, in.nonFinite);
    return 0;
  }
  std::printf("%s\n", o.input.c_str());
  std::printf("  mapping   %s (%s), %dx%d texels%s, %s\n", env::mappingName(m.mapping),
              in.layout.c_str(), in.width, in.height,
              m.mapping == env::Mapping::cube ? (", faces of " + std::to_string(size)).c_str() : "",
              in.format.c_str());
  std::printf("  range     min (%.4g, %.4g, %.4g), max (%.4g, %.4g, %.4g)\n", lo.x, lo.y, lo.z,
              hi.x, hi.y, hi.z);
  std::printf("  mean      (%.4g, %.4g, %.4g) over the sphere (each texel by its solid angle)\n",
              mean.x, mean.y, mean.z);
  std::printf("  non-finite channel values: %zu%s\n", in.nonFinite,
              in.nonFinite ? " (replaced by 0 before any conversion or filter)" : "");
  std::printf(
      "conventions (world space, +Y up; image (u, v) from the top-left corner):\n"
      "  cube        Vulkan's face table; faces +X,-X,+Y,-Y,+Z,-Z; hcross .+Y../-X+Z+X-Z/.-Y..,\n"
      "              vcross .+Y./-X+Z+X/.-Y./.-Z. with -Z turned 180 degrees, strips unrotated\n"
      "  latlong     u = 0.5 + atan(z, x) / 2pi (-X at u = 0, -Z at 0.25, +X at 0.5, +Z at 0.75),\n"
      "              v = acos(y) / pi (+Y the top row)\n"
      "  sphere      a mirror ball seen from +Z: centre +Z, rim -Z, +X right, +Y up\n"
      "  paraboloid  left square z >= 0 seen from +Z (+X right), right square z < 0 seen from -Z\n"
      "              (+X left), +Y up in both\n");
  return 0;
}

}  // namespace

int runEnv(const std::vector<std::string>& args) {
  try {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
      std::fputs(kEnvUsage, stdout);
      return 0;
    }
    const Args o = parseArgs(args);
    if (!o.output.empty()) {
      // Checked before any work, so that a long filter does not end in a path that cannot be.
      const fs::path dir = fs::path(o.output).parent_path();
      std::error_code ec;
      if (!dir.empty() && !fs::is_directory(dir, ec))
        throw FileError(o.output + ": no such directory " + dir.string());
    }
    if (o.threads > 0) setThreadCount(o.threads);
    if (o.command == "convert") return convertCommand(o);
    if (o.command == "filter") return filterCommand(o);
    if (o.command == "sh") return shCommand(o);
    return infoCommand(o);
  } catch (const Usage& e) {
    std::fprintf(stderr, "tessera env: %s\n(tessera env --help lists the options)\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tessera env: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera env: %s\n", e.what());
    return 1;
  }
}
