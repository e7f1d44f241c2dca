// tessera: the command-line renderer.
//
//   tessera render SCENE [options]      render a .gltf/.glb or a scene file (.json) to an image
//   tessera defaults [--out DIR]        render the default scene set into DIR
//   tessera bake KIND HEIGHT -o OUT     pre-compute a surface-detail map from a height map
//   tessera diff A B [options]          compare two images (diff.h)
//
// Exit status: 0 success; 1 failure: a file that cannot be read or written, a bad scene or scene
// file (the message names the file and the element); 2 bad arguments (an unknown option, a
// malformed value, a camera or technique the scene cannot give). A failed run never leaves a
// partial output file: images are written to a temporary file and renamed into place.
// stdout carries results only (--repeat's JSON line, `defaults`' list); progress goes to stderr,
// as a bar, only when stderr is a terminal and the work takes more than about a second.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tessera/raster/target.h"
#include "tessera/raster/tessellator_adaptive.h"
#include "tessera/raster/threading.h"
#include "tessera/scenes/environment.h"
#include "tessera/scenes/pixel_history.h"
#include "tessera/scenes/render.h"
#include "tessera/scenes/scene.h"
#include "tessera/shading/color.h"
#include "tessera/shading/exactmath.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/bake.h"
#include "tessera/techniques/envmap.h"
#include "tessera/techniques/technique.h"
#if TESSERA_HAVE_GLREF
#include "tessera/glref/compare_scene.h"
#include "tessera/imagecompare/heat_map.h"
#include "tessera/imagecompare/report.h"
#endif

#include "cli_util.h"
#include "diff.h"
#include "env.h"

using namespace tessera;
namespace fs = std::filesystem;

namespace {

/// A bad argument: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// A scene file that cannot be used (names the file and the key): exit status 1.
struct SceneFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage = R"(usage: tessera render SCENE [options]
       tessera compare SCENE [options] [--tol N] [--min-match F] [--gl-device N] [-o DIFF.png]
                       [--save-tessera PATH] [--save-gl PATH] [--worst N] [--json]
       tessera defaults [--out DIR] [--scenes DIR] [--threads N] [--quiet]
       tessera techniques [NAME] [--glsl]
       tessera bake normal|horizon|cone|relaxed-cone|distance HEIGHT -o OUT [options]
       tessera diff A B [--mode exact|threshold|ulp|fuzzy] [--tol N] [--ulp N] [--min-match F]
                    [-o DIFF.png] [--json]
       tessera env convert|filter|sh|info IN [options] [-o OUT]

SCENE is a .gltf or .glb file, or a scene file (.json) that names a glTF file and any of the
options below (see docs/scenes.md); options on the command line override the scene file's.
`compare` renders SCENE with tessera and with OpenGL (Mesa llvmpipe through EGL; --gl-device N
an EGL device instead) in the GL convention, with the same geometry, camera and texels, and
reports how many pixels are identical and within --tol (1/255 steps for 8-bit views, absolute
for float ones), the largest difference and the --worst N pixels (default 10; (0, 0) top-left);
-o writes a
heat map, --save-tessera and --save-gl the two frames, --json the report as JSON. Exit 0 when
at least --min-match (0..1, default 1) of the pixels lie within --tol (default 0), else 3.
`defaults` renders every scene file of the built-in default set into DIR (default: out).
`techniques` lists the shading techniques with their parameters (one, with NAME); --glsl prints
NAME's GLSL counterpart (vertex and fragment shader) instead.
`bake` pre-computes a map for the surface-detail techniques from the height map HEIGHT (its first
channel, 1 on the polygon, 0 deepest; docs/bake.md): OUT is a .png (normal), an .exr (horizon,
cone, relaxed-cone) or a .tsdf volume (distance). Its options: --size WxH (resamples the height
map first; default its own size) or, for distance, WxHxD (default 256x256x32); --depth D, the
normal map's depth in uv units (default 0.05); --relief linear|nearest, the surface a relaxed
cone is made for (the height map read with GL_LINEAR, the default, or GL_NEAREST); --time prints
the bake's time on stdout; --threads N; --quiet.
`diff` compares two image files like OpenImageIO's idiff: exit 0 when they agree, 3 when they
do not (tessera diff --help lists its options; docs/image-compare.md).
`env` converts environment maps between cube (six faces, crosses, strips), lat-long, sphere and
paraboloid maps, pre-filters them (phong, ggx, irradiance), projects them on spherical harmonics
and reports what a file holds (tessera env --help; docs/environment-maps.md).

options:
  --size WxH            output size (default 1280x720)
  -o, --out PATH        output image (.png, .exr, .hdr; format by extension; default SCENE.png)
  --camera N            the Nth camera node (depth-first, from 0); default the first, else an
                        automatic framing of the scene's bounds
  --look-at ex,ey,ez,cx,cy,cz,ux,uy,uz   eye, centre, up (right-handed, like glm::lookAt)
  --fov DEG             vertical field of view in degrees
  --near N, --far F     clip planes
  --convention vulkan|gl   window origin, fill rule and clip-space depth (default vulkan)
  --cull none|back|front   face culling (default: from each material's doubleSided)
  --linear              no sRGB anywhere: 8-bit textures are UNORM data, views write UNORM
  --view NAME           uv, normal, depth, primitive, lod, basecolor, overdraw, wireframe
  --technique NAME      shading when no view is given (default lit; pbr with --env)
  --param key=value     technique parameter, repeatable (tessera techniques lists them)
  --exposure EV         exposure for PNG output of float images (default 0)
  --env PATH            environment map: background and light. A lat-long image (2:1, HDR/EXR/
                        LDR), a sphere map (1:1), a cross (4:3 or 3:4), a strip (1:6 or 6:1), or
                        six faces px,nx,py,ny,pz,nz (+X,-X,+Y,-Y,+Z,-Z) comma-separated
  --env-from MAPPING    what a single --env image is when its shape is ambiguous: latlong,
                        paraboloid (a 2:1 pair), sphere or cube (docs/environment-maps.md)
  --displace PATH       height map (R, 0..1 linear; PNG 8/16-bit, EXR, ...) at TEXCOORD_0: moves
                        every primitive with NORMAL and TEXCOORD_0 along its normal
  --displace-scale S    object-space units per unit of height (default 0.1)
  --displace-bias B     added to every displacement (default 0)
  --displace-keep-normals  shade with the interpolated normals, not the displaced surface's
  --subdivide MODE      off | adaptive:PX (edges at most PX pixels on screen) | uniform:N (every
                        edge split N times) | gpu:OUTER,INNER[,equal|odd|even] (the GPU
                        tessellator); default off, adaptive:4 with --displace
  --subdivide-max-depth D      adaptive: the most rounds of splitting (default 8, at most 16)
  --subdivide-max-triangles N  per draw; reached, a draw keeps its last whole round and a
                        warning says so (default 4194304)
  --threads N           worker threads (default: all cores)
  --repeat N            time N frames after one warm-up; prints one JSON line on stdout
  --scalar              use the scalar reference lanes instead of SIMD (same bytes)
  --per-draw            each draw straight into the targets, not the frame's one render pass
                        (same bytes; for measuring what the pass buys)
  --quiet               no progress or notes on stderr
  --pixel X,Y           print the pixel's history on stdout (output-image coordinates, (0, 0)
                        top-left): every fragment, what happened to it, its inputs, texture
                        lookups and output, and the primitives culled or clipped there
  --json                with --pixel: the history as JSON

exit status: 0 success, 1 failure (file, scene), 2 bad arguments
)";

struct Options {
  std::string input;  // SCENE as given: a glTF file or a scene file
  std::string scene;  // the glTF file
  std::string out;
  std::string sceneFileOutput;  // a scene file's "output"
  scene::RenderSettings settings;
  float exposure = 0.0f;
  int threads = 0;
  int repeat = 0;
  bool quiet = false;
  bool scalar = false;
  bool help = false;
  std::string env;
  std::optional<techniques::env::Mapping> envFrom;  // --env-from
  bool techniqueGiven = false;
  std::string displace;
  bool subdivideGiven = false;
  std::optional<std::array<int, 2>> pixel;  // --pixel: trace this pixel's history
  bool json = false;
};

scene::Displacement& displacement(Options& o) {
  if (!o.settings.displacement) o.settings.displacement.emplace();
  return *o.settings.displacement;
}

std::vector<float> parseFloats(const std::string& flag, const std::string& v, size_t n) {
  std::vector<float> r;
  size_t pos = 0;
  while (pos <= v.size()) {
    size_t comma = v.find(',', pos);
    if (comma == std::string::npos) comma = v.size();
    const std::string item = v.substr(pos, comma - pos);
    char* end = nullptr;
    const float f = std::strtof(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(f))
      throw UsageError(flag + ": '" + item + "' is not a number");
    r.push_back(f);
    pos = comma + 1;
  }
  if (r.size() != n)
    throw UsageError(flag + " takes " + std::to_string(n) + " comma-separated numbers, got '" + v +
                     "'");
  return r;
}

float parseFloat(const std::string& flag, const std::string& v) {
  return parseFloats(flag, v, 1)[0];
}

int parseInt(const std::string& flag, const std::string& v, int lo, int hi) {
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end || errno || n < lo || n > hi)
    throw UsageError(flag + ": '" + v + "' is not an integer in " + std::to_string(lo) + ".." +
                     std::to_string(hi));
  return int(n);
}

/// Applies the option at args[i] (and its value, advancing i) to `o`.
void applyOption(Options& o, const std::vector<std::string>& args, size_t& i) {
  const std::string& a = args[i];
  auto value = [&]() -> std::string {
    if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
    return args[++i];
  };
  if (a == "--size") {
    const std::string v = value();
    const size_t x = v.find('x');
    if (x == std::string::npos) throw UsageError("--size: expected WxH, got '" + v + "'");
    o.settings.width = parseInt("--size", v.substr(0, x), 1, kMaxTargetSize);
    o.settings.height = parseInt("--size", v.substr(x + 1), 1, kMaxTargetSize);
  } else if (a == "-o" || a == "--out") {
    o.out = value();
    if (o.out.empty()) throw UsageError(a + ": empty path");
  } else if (a == "--camera") {
    o.settings.camera.index = parseInt(a, value(), 0, 1 << 30);
  } else if (a == "--look-at") {
    const std::vector<float> f = parseFloats(a, value(), 9);
    o.settings.camera.eye = glm::vec3(f[0], f[1], f[2]);
    o.settings.camera.centre = glm::vec3(f[3], f[4], f[5]);
    o.settings.camera.up = glm::vec3(f[6], f[7], f[8]);
    const glm::vec3 forward = *o.settings.camera.centre - *o.settings.camera.eye;
    if (forward == glm::vec3(0.0f)) throw UsageError("--look-at: eye and centre coincide");
    if (glm::cross(forward, *o.settings.camera.up) == glm::vec3(0.0f))
      throw UsageError("--look-at: up is parallel to the view direction (or zero)");
  } else if (a == "--fov") {
    const float f = parseFloat(a, value());
    if (!(f > 0.0f && f < 180.0f)) throw UsageError("--fov: must be between 0 and 180 degrees");
    o.settings.camera.fovDegrees = f;
  } else if (a == "--near") {
    const float f = parseFloat(a, value());
    if (!(f > 0.0f)) throw UsageError("--near: must be positive");
    o.settings.camera.zNear = f;
  } else if (a == "--far") {
    const float f = parseFloat(a, value());
    if (!(f > 0.0f)) throw UsageError("--far: must be positive");
    o.settings.camera.zFar = f;
  } else if (a == "--convention") {
    const std::string v = value();
    if (v == "vulkan") {
      o.settings.convention = Convention::vulkan;
    } else if (v == "gl") {
      o.settings.convention = Convention::gl;
    } else {
      throw UsageError("--convention: expected vulkan or gl, got '" + v + "'");
    }
  } else if (a == "--cull") {
    const std::string v = value();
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
    const std::string v = value();
    const auto view = scene::parseView(v);
    if (!view)
      throw UsageError("--view: unknown view '" + v +
                       "' (uv, normal, depth, primitive, lod, basecolor, overdraw, wireframe)");
    o.settings.view = *view;
  } else if (a == "--technique") {
    o.settings.technique = value();
    o.techniqueGiven = true;
  } else if (a == "--param") {
    const std::string v = value();
    const size_t eq = v.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--param: expected key=value, got '" + v + "'");
    o.settings.params[v.substr(0, eq)] = v.substr(eq + 1);
  } else if (a == "--exposure") {
    o.exposure = parseFloat(a, value());
  } else if (a == "--threads") {
    o.threads = parseInt(a, value(), 1, 1024);
  } else if (a == "--repeat") {
    o.repeat = parseInt(a, value(), 1, 100000);
  } else if (a == "--quiet") {
    o.quiet = true;
  } else if (a == "--pixel") {
    const std::vector<float> xy = parseFloats("--pixel", value(), 2);
    if (xy[0] != std::floor(xy[0]) || xy[1] != std::floor(xy[1]) || xy[0] < 0 || xy[1] < 0 ||
        xy[0] > float(kMaxTargetSize) || xy[1] > float(kMaxTargetSize))
      throw UsageError("--pixel takes X,Y: two integers from 0, got '" + args[i] + "'");
    o.pixel = std::array<int, 2>{int(xy[0]), int(xy[1])};
  } else if (a == "--json") {
    o.json = true;
  } else if (a == "--scalar") {
    o.scalar = true;
  } else if (a == "--per-draw") {
    o.settings.renderPass = false;
  } else if (a == "--env-from") {
    const std::string v = value();
    o.envFrom = techniques::env::parseMapping(v);
    if (!o.envFrom)
      throw UsageError("--env-from: unknown mapping '" + v +
                       "' (cube, latlong, sphere, paraboloid)");
  } else if (a == "--env") {
    o.env = value();
    try {
      scene::splitEnvironmentArgument(o.env);
    } catch (const scene::SettingsError& e) {
      throw UsageError(e.what());
    }
  } else if (a == "--displace") {
    o.displace = value();
    if (o.displace.empty()) throw UsageError("--displace: expected a file name");
  } else if (a == "--displace-scale") {
    displacement(o).scale = parseFloat(a, value());
  } else if (a == "--displace-bias") {
    displacement(o).bias = parseFloat(a, value());
  } else if (a == "--displace-keep-normals") {
    displacement(o).keepNormals = true;
  } else if (a == "--subdivide") {
    const scene::Subdivision given = [&] {
      try {
        return scene::parseSubdivision(value());
      } catch (const scene::SettingsError& e) {
        throw UsageError(e.what());
      }
    }();
    scene::Subdivision& sub = o.settings.subdivision;
    sub.mode = given.mode, sub.pixels = given.pixels, sub.levels = given.levels;
    sub.outer = given.outer, sub.inner = given.inner, sub.spacing = given.spacing;
    o.subdivideGiven = true;
  } else if (a == "--subdivide-max-depth") {
    o.settings.subdivision.maxDepth = parseInt(a, value(), 0, kMaxAdaptiveDepth);
  } else if (a == "--subdivide-max-triangles") {
    o.settings.subdivision.maxTriangles = size_t(parseInt(a, value(), 1, 1 << 30));
  } else if (a == "-h" || a == "--help") {
    o.help = true;
  } else if (!a.empty() && a[0] == '-') {
    throw UsageError("unknown option '" + a + "'");
  } else if (o.input.empty()) {
    o.input = a;
  } else {
    throw UsageError("more than one SCENE given ('" + o.input + "', '" + a + "')");
  }
}

void applyOptions(Options& o, const std::vector<std::string>& args) {
  for (size_t i = 0; i < args.size(); ++i) applyOption(o, args, i);
}

/// A height map whose texels are not grey is read by its first (red) channel: say so, once.
void noteIfNotGrey(const Texture2D& texture, const std::string& path) {
  bool grey = true;
  for (int32_t y = 0; y < texture.height() && grey; ++y)
    for (int32_t x = 0; x < texture.width() && grey; ++x) {
      const glm::vec4 t = texture.texel(0, x, y);
      grey = t.x == t.y && t.x == t.z;
    }
  if (!grey)
    std::fprintf(stderr, "tessera: note: %s is not grey; its first (red) channel is the height\n",
                 path.c_str());
}

/// Whether some technique has an image or file parameter of this name (a path, resolved like
/// the scene file's other paths).
bool isImageParameter(const std::string& name) {
  for (const techniques::Technique* t : techniques::registry())
    for (const techniques::Parameter& p : t->parameters)
      if (p.name == name &&
          (p.type == techniques::ParameterType::image || p.type == techniques::ParameterType::file))
        return true;
  return false;
}

/// Applies a scene file's settings to `o`. Each key goes through the command-line parser (the
/// same rules); an error names the file and the key. Paths in the file are relative to it.
void applySceneFile(Options& o, const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw SceneFileError(path + ": cannot open the scene file (" + std::strerror(errno) + ")");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw SceneFileError(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw SceneFileError(path + ": the scene file must be a JSON object");
  const fs::path dir = fs::path(path).parent_path();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    auto fail = [&](const std::string& why) {
      throw SceneFileError(path + ": \"" + k + "\": " + why);
    };
    auto text = [&]() -> std::string {
      if (it->is_string()) return it->get<std::string>();
      if (it->is_number()) return it->dump();
      fail("must be a string or a number");
      return {};
    };
    std::vector<std::string> args;
    if (k == "gltf") {
      if (!it->is_string()) fail("must be a file name");
      o.scene = (dir / it->get<std::string>()).lexically_normal().string();
      continue;
    } else if (k == "output") {
      if (!it->is_string()) fail("must be a file name");
      o.sceneFileOutput = it->get<std::string>();
      continue;
    } else if (k == "description") {
      continue;
    } else if (k == "size" || k == "view" || k == "technique" || k == "convention" || k == "cull" ||
               k == "env-from" || k == "exposure" || k == "fov" || k == "near" || k == "far" ||
               k == "camera" || k == "displace-scale" || k == "displace-bias" || k == "subdivide" ||
               k == "subdivide-max-depth" || k == "subdivide-max-triangles") {
      args = {"--" + k, text()};
    } else if (k == "displace") {
      if (!it->is_string()) fail("must be a file name");
      args = {"--displace", (dir / it->get<std::string>()).lexically_normal().string()};
    } else if (k == "displace-keep-normals") {
      if (!it->is_boolean()) fail("must be true or false");
      if (it->get<bool>()) args = {"--displace-keep-normals"};
    } else if (k == "env") {
      // One file or six (a comma-separated string or an array), each relative to the scene file.
      std::vector<std::string> names;
      if (it->is_array()) {
        for (const auto& n : *it) {
          if (!n.is_string()) fail("must be a file name or an array of six file names");
          names.push_back(n.get<std::string>());
        }
      } else {
        if (!it->is_string()) fail("must be a file name or an array of six file names");
        try {
          names = scene::splitEnvironmentArgument(it->get<std::string>());
        } catch (const scene::SettingsError& e) {
          fail(e.what());
        }
      }
      std::string v;
      for (const std::string& n : names) {
        if (!v.empty()) v += ',';
        v += n.empty() ? n : (dir / n).string();
      }
      args = {"--env", v};
    } else if (k == "look-at") {
      if (!it->is_array()) fail("must be an array of 9 numbers");
      std::string v;
      for (const auto& n : *it) {
        if (!v.empty()) v += ',';
        v += n.dump();
      }
      args = {"--look-at", v};
    } else if (k == "linear") {
      if (!it->is_boolean()) fail("must be true or false");
      if (it->get<bool>()) args = {"--linear"};
    } else if (k == "params") {
      if (!it->is_object()) fail("must be an object");
      for (auto p = it->begin(); p != it->end(); ++p) {
        std::string value = p->is_string() ? p->get<std::string>() : p->dump();
        // Image parameters (a height map) name files, relative to the scene file like the rest.
        if (p->is_string() && isImageParameter(p.key()))
          value = (dir / value).lexically_normal().string();
        args.push_back("--param");
        args.push_back(p.key() + "=" + value);
      }
    } else {
      fail("unknown key");
    }
    try {
      applyOptions(o, args);
    } catch (const UsageError& e) {
      fail(e.what());
    }
  }
  if (o.scene.empty()) throw SceneFileError(path + ": no \"gltf\" file named");
}

bool isSceneFile(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".json";
}

/// An image path to be written: a known extension (else a UsageError), in a folder that exists
/// and not a folder itself (else a failure to write, not a malformed argument). Checked before
/// the (possibly long) load and render.
void checkImageOutput(const std::string& flag, const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext != ".png" && ext != ".exr" && ext != ".hdr")
    throw UsageError(flag + " " + path + ": unsupported extension '" + ext +
                     "' (use .png, .exr or .hdr)");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw std::runtime_error(path + ": cannot write: the folder " + parent.string() +
                             " does not exist");
  if (fs::is_directory(path)) throw std::runtime_error(path + ": cannot write: it is a folder");
}

/// `tessera render` arguments. A scene file (.json) contributes its settings first, so that the
/// options on the command line override them.
Options parseRender(const std::vector<std::string>& args) {
  Options cli;
  applyOptions(cli, args);
  if (cli.help) return cli;
  if (cli.input.empty()) throw UsageError("no SCENE given");
  Options o;
  if (isSceneFile(cli.input)) {
    applySceneFile(o, cli.input);
    const std::string gltf = o.scene;
    applyOptions(o, args);  // the command line wins
    o.scene = gltf;
  } else {
    o = cli;
    o.scene = cli.input;
  }
  if (o.settings.camera.zNear && o.settings.camera.zFar &&
      !(*o.settings.camera.zNear < *o.settings.camera.zFar))
    throw UsageError("--near must be less than --far");
  if (o.envFrom && o.env.empty()) throw UsageError("--env-from needs --env");
  // With an environment, pbr is the default (lit's image-based light is the short version).
  if (!o.techniqueGiven && !o.env.empty()) o.settings.technique = "pbr";
  if (o.settings.view == scene::View::shaded) {
    const techniques::Technique* t = techniques::findTechnique(o.settings.technique);
    if (!t)
      throw UsageError("--technique: unknown technique '" + o.settings.technique +
                       "' (available: " + techniques::techniqueNameList() +
                       "; tessera techniques describes them)");
    // Checked here, before the scene loads; SceneRenderer checks again for library users.
    try {
      techniques::parseParameters(*t, o.settings.params, !o.env.empty());
    } catch (const techniques::ParameterError& e) {
      throw UsageError(std::string("--param ") + e.what());
    }
  }
  if (o.pixel) {
    if ((*o.pixel)[0] >= o.settings.width || (*o.pixel)[1] >= o.settings.height)
      throw UsageError("--pixel " + std::to_string((*o.pixel)[0]) + "," +
                       std::to_string((*o.pixel)[1]) + " lies outside the " +
                       std::to_string(o.settings.width) + "x" + std::to_string(o.settings.height) +
                       " image");
    if (o.repeat) throw UsageError("--pixel traces one frame: it cannot be combined with --repeat");
  } else if (o.json) {
    throw UsageError("--json needs --pixel (the history it formats)");
  }
  if (o.out.empty()) {
    o.out =
        !o.sceneFileOutput.empty() ? o.sceneFileOutput : fs::path(o.input).stem().string() + ".png";
  }
  checkImageOutput("--out", o.out);
  return o;
}

/// The image written for the rendered target: float shading becomes sRGB-encoded 8-bit for PNG
/// (after exposure); overdraw counts become the colour ramp; 8-bit views written to EXR/HDR become
/// floats (UNORM: c / 255; sRGB: decoded to linear); everything else is written as is.
ColorTarget outputImage(const ColorTarget& target, const Options& o) {
  const bool png = lowerExtension(o.out) == ".png";
  if (o.settings.view == scene::View::overdraw) {
    ColorTarget ramp(target.width(), target.height(),
                     png ? Format::rgba8Unorm : Format::rgba32Float);
    for (int32_t y = 0; y < target.height(); ++y)
      for (int32_t x = 0; x < target.width(); ++x) {
        const glm::vec4 c = scene::overdrawColor(target.read(x, y).x);
        if (png) {
          uint8_t* p = ramp.row(y) + size_t(x) * 4;
          for (int k = 0; k < 4; ++k) p[k] = floatToUnorm8(c[k]);
        } else {
          std::memcpy(ramp.row(y) + size_t(x) * 16, &c, 16);
        }
      }
    return ramp;
  }
  if (target.format() == Format::rgba32Float && png) {
    const float scale = float(exact::exp2(double(o.exposure)));
    ColorTarget out(target.width(), target.height(), Format::rgba8Srgb);
    for (int32_t y = 0; y < target.height(); ++y)
      for (int32_t x = 0; x < target.width(); ++x) {
        const glm::vec4 c = target.read(x, y);
        uint8_t* p = out.row(y) + size_t(x) * 4;
        for (int k = 0; k < 3; ++k) p[k] = linearToSrgb8(c[k] * scale);
        p[3] = floatToUnorm8(c[3]);
      }
    return out;
  }
  if ((target.format() == Format::rgba8Srgb || target.format() == Format::rgba8Unorm) && !png) {
    ColorTarget out(target.width(), target.height(), Format::rgba32Float);
    for (int32_t y = 0; y < target.height(); ++y)
      for (int32_t x = 0; x < target.width(); ++x) {
        const glm::vec4 c = target.read(x, y);  // c / 255, sRGB decoded
        std::memcpy(out.row(y) + size_t(x) * 16, &c, 16);
      }
    return out;
  }
  return target;
}

void writeOutput(const ColorTarget& image, const std::string& path) { writeImage(image, path); }

/// The glTF file of `o`, loaded (its warnings on stderr unless --quiet).
scene::Scene loadScene(const Options& o) {
  scene::Scene sc = scene::loadGltf(o.scene);
  if (!o.quiet)
    for (const std::string& w : sc.warnings)
      std::fprintf(stderr, "tessera: warning: %s\n", w.c_str());
  return sc;
}

/// The settings a render of `o` uses: its displacement map and environment read.
scene::RenderSettings loadSettings(const Options& o) {
  scene::RenderSettings settings = o.settings;
  if (!o.displace.empty()) {
    if (!settings.displacement) settings.displacement.emplace();
    settings.displacement->height = scene::loadHeightMap(o.displace);
    if (!o.quiet) noteIfNotGrey(*settings.displacement->height, o.displace);
    if (!o.subdivideGiven) settings.subdivision.mode = scene::Subdivision::Mode::adaptive;
  } else {
    settings.displacement.reset();  // --displace-scale alone changes nothing
  }
  // The environment lights the lit technique; views do not use it (and it is not loaded).
  if (!o.env.empty() && settings.view == scene::View::shaded)
    settings.environment = std::make_shared<const scene::Environment>(
        scene::loadEnvironment(o.env, settings.linear, o.envFrom));
  return settings;
}

/// The technique's grey images (read by the renderer) get the same note as --displace's.
void noteColourImages(const Options& o) {
  if (o.quiet || o.settings.view != scene::View::shaded) return;
  if (const techniques::Technique* t = techniques::findTechnique(o.settings.technique))
    for (const techniques::Parameter& p : t->parameters) {
      auto it = o.settings.params.find(p.name);
      if (!p.firstChannel || it == o.settings.params.end()) continue;
      try {
        noteIfNotGrey(Texture2D::load(it->second, false, false), it->second);
      } catch (const std::exception&) {  // the renderer has read it: it cannot fail here
      }
    }
}

/// Renders and writes the image.
void run(const Options& o) {
  const bool showProgress = !o.quiet && isatty(2);
  if (o.threads) setThreadCount(o.threads);
  if (o.scalar) setSimdEnabled(false);
  const scene::Scene sc = loadScene(o);
  scene::RenderSettings settings = loadSettings(o);
  // A technique's bakes (a cone map, say) while the renderer is made: a bar per bake, shown
  // when it takes longer than half a second.
  std::unique_ptr<ProgressBar> bakeBar;
  std::string bakeLabel;
  settings.preparationProgress = [&](const std::string& what, double fraction) {
    if (what != bakeLabel || !bakeBar) {
      bakeBar = std::make_unique<ProgressBar>(showProgress, what, std::chrono::milliseconds(500));
      bakeLabel = what;
    }
    bakeBar->update(fraction);
  };
  const scene::SceneRenderer renderer(sc, settings);
  bakeBar.reset();
  noteColourImages(o);
  ColorTarget color(o.settings.width, o.settings.height, renderer.targetFormat());
  DepthTarget depth(o.settings.width, o.settings.height);

  std::vector<double> times;
  DrawStats stats;
  // --pixel: the frame is rendered once, traced; the same functors and pipeline as an untraced
  // frame, so the image written is the one an untraced render writes (a test checks it).
  PixelTrace trace;
  if (o.pixel) trace.x = (*o.pixel)[0], trace.y = (*o.pixel)[1];
  const int frames = o.repeat ? o.repeat + 1 : 1;  // the first of a timed run is the warm-up
  {
    ProgressBar bar(showProgress,
                    o.repeat ? "rendering " + std::to_string(frames) + " frames" : "rendering");
    for (int f = 0; f < frames; ++f) {
      const auto a = std::chrono::steady_clock::now();
      stats = renderer.render(
          color, depth,
          [&](size_t done, size_t total) {
            bar.update((double(f) + double(done) / double(total)) / double(frames));
          },
          o.pixel ? &trace : nullptr);
      const auto b = std::chrono::steady_clock::now();
      if (o.repeat && f > 0)
        times.push_back(std::chrono::duration<double, std::milli>(b - a).count());
    }
  }
  if (o.pixel) {
    scene::PixelHistoryFrame frame;
    frame.width = o.settings.width;
    frame.height = o.settings.height;
    frame.convention = o.settings.convention;
    frame.format = color.format();
    frame.shading = o.settings.view == scene::View::shaded
                        ? "technique " + o.settings.technique
                        : "view " + std::string(scene::viewName(o.settings.view));
    frame.drawLabels = renderer.drawLabels();
    frame.finalColor = color.read(trace.x, trace.y);
    const std::string history =
        o.json ? scene::pixelHistoryJson(trace, frame) : scene::pixelHistoryText(trace, frame);
    std::fputs(history.c_str(), stdout);
    std::fflush(stdout);
  }
  writeOutput(outputImage(color, o), o.out);
  const scene::SceneRenderer::TessellationTotals& tess = renderer.lastTessellation();
  if (tess.cappedDraws && !o.quiet)
    std::fprintf(stderr,
                 "tessera: warning: %zu draw(s) reached the tessellation cap of %zu triangles "
                 "(--subdivide-max-triangles); each kept its last whole round of splitting\n",
                 tess.cappedDraws, settings.subdivision.maxTriangles);
  if (o.repeat) {
    std::vector<double> sorted = times;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double t : times) mean += t;
    mean /= double(times.size());
    const size_t n = sorted.size();
    const double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    auto ms = [](double v) { return std::round(v * 1000.0) / 1000.0; };
    nlohmann::ordered_json j;
    j["scene"] = o.input;
    j["ms_per_frame"] = ms(mean);
    j["ms_median"] = ms(median);
    j["ms_min"] = ms(sorted.front());
    j["frames"] = o.repeat;
    j["input_triangles"] = tess.inputTriangles;
    j["triangles"] = tess.triangles;  // rasterized: after tessellation
    j["subdivide"] = scene::subdivisionName(settings.subdivision);
    j["tessellation_ms"] = ms(tess.milliseconds);
    j["tessellation_share"] = std::round(tess.milliseconds / times.back() * 1000.0) / 1000.0;
    j["w"] = o.settings.width;
    j["h"] = o.settings.height;
    j["threads"] = threadCount();
    j["simd"] = simdEnabled();
    j["render_pass"] = o.settings.renderPass;
    j["avx2"] = detail::avx2Enabled();  // the AVX2 kernels (on CPUs that have AVX2)
    j["view"] = scene::viewName(o.settings.view);
    j["technique"] = o.settings.view == scene::View::shaded ? o.settings.technique : "";
    j["quads"] = stats.quads;
    j["fragments"] = stats.fragments;
    j["helper_lanes"] = stats.helperLanes;
    j["early_z_rejected"] = stats.earlyRejected;
    std::printf("%s\n", j.dump().c_str());
    std::fflush(stdout);
  }
  if (!o.quiet) std::fprintf(stderr, "wrote %s\n", o.out.c_str());
}

/// The built-in default set: scenes/defaults/*.json next to the sources, or in the installed
/// share folder.
fs::path defaultScenesDir(const char* argv0) {
  for (fs::path p : {fs::path(TESSERA_SOURCE_DIR) / "scenes" / "defaults",
                     fs::path(argv0).parent_path() / ".." / "share" / "tessera" / "defaults"}) {
    if (fs::is_directory(p)) return p;
  }
  throw std::runtime_error("cannot find the default scene set (scenes/defaults)");
}

int runDefaults(const std::vector<std::string>& args, const char* argv0) {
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
      parseInt("--threads", passOn.back(), 1, 1024);
    } else if (args[i] == "--quiet") {
      quiet = true;
    } else if (args[i] == "-h" || args[i] == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      throw UsageError("defaults: unknown option '" + args[i] + "'");
    }
  }
  const fs::path dir = scenesDir.empty() ? defaultScenesDir(argv0) : fs::path(scenesDir);
  if (!fs::is_directory(dir)) throw std::runtime_error(dir.string() + ": no such folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (isSceneFile(e.path().string())) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir.string() + ": no scene files (*.json)");
  fs::create_directories(outDir);
  std::printf("rendering %zu default scenes from %s into %s\n", files.size(), dir.string().c_str(),
              fs::absolute(outDir).string().c_str());
  std::fflush(stdout);
  // Each image's name: the scene file's "output", else its stem.
  std::vector<std::string> names;
  size_t width = 0;
  for (const fs::path& f : files) {
    std::ifstream in(f);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    std::string name = f.stem().string() + ".png";
    if (j.is_object() && j.contains("output") && j["output"].is_string())
      name = fs::path(j["output"].get<std::string>()).filename().string();
    names.push_back(name);
    width = std::max(width, (fs::path(outDir) / name).string().size());
  }
  const auto total0 = std::chrono::steady_clock::now();
  for (size_t k = 0; k < files.size(); ++k) {
    const fs::path& f = files[k];
    const std::string& name = names[k];
    std::vector<std::string> a = {f.string(), "-o", (fs::path(outDir) / name).string(), "--quiet"};
    a.insert(a.end(), passOn.begin(), passOn.end());
    const auto t0 = std::chrono::steady_clock::now();
    run(parseRender(a));
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %-*s %8.0f ms  (%s)\n", int(width), (fs::path(outDir) / name).string().c_str(),
                ms, f.filename().string().c_str());
    std::fflush(stdout);
  }
  const double all =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - total0).count();
  if (!quiet)
    std::printf("done: %zu images in %s (%.1f s)\n", files.size(),
                fs::absolute(outDir).string().c_str(), all);
  return 0;
}

/// `tessera compare SCENE [render options] [compare options]`.
int runCompare(const std::vector<std::string>& args) {
#if TESSERA_HAVE_GLREF
  std::vector<std::string> renderArgs;
  double tol = 0.0, minMatch = 1.0;
  int device = -1;
  size_t worst = 10;
  bool json = false, conventionGiven = false;
  std::string diffOut, tesseraOut, glOut;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "--tol") {
      tol = parseFloat(a, value());
      if (!(tol >= 0.0)) throw UsageError("--tol must be 0 or more");
    } else if (a == "--min-match") {
      minMatch = parseFloat(a, value());
      if (!(minMatch >= 0.0 && minMatch <= 1.0))
        throw UsageError("--min-match is a fraction of the pixels, 0..1");
    } else if (a == "--gl-device") {
      device = parseInt(a, value(), 0, 1024);
    } else if (a == "--worst") {
      worst = size_t(parseInt(a, value(), 0, 1000));
    } else if (a == "--json") {
      json = true;
    } else if (a == "-o" || a == "--out") {
      diffOut = value();
    } else if (a == "--save-tessera") {
      tesseraOut = value();
    } else if (a == "--save-gl") {
      glOut = value();
    } else if (a == "--pixel" || a == "--repeat") {
      throw UsageError(a + " is an option of tessera render, not of compare");
    } else {
      if (a == "--convention") conventionGiven = true;
      renderArgs.push_back(a);
    }
  }
  if (!diffOut.empty()) checkImageOutput("-o", diffOut);
  if (!glOut.empty()) checkImageOutput("--save-gl", glOut);  // --save-tessera: by parseRender
  if (!conventionGiven) {
    renderArgs.push_back("--convention");
    renderArgs.push_back("gl");
  }
  if (!tesseraOut.empty()) {
    renderArgs.push_back("-o");
    renderArgs.push_back(tesseraOut);
  }
  Options o = parseRender(renderArgs);
  if (o.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (o.settings.convention != Convention::gl)
    throw UsageError(
        "--convention vulkan: compare renders in the GL convention (OpenGL's window origin, fill "
        "rule and depth range), so that coverage can match pixel for pixel");
  if (o.threads) setThreadCount(o.threads);
  if (o.scalar) setSimdEnabled(false);
  const scene::Scene sc = loadScene(o);
  const scene::RenderSettings settings = loadSettings(o);
  noteColourImages(o);
  Threshold threshold = Threshold::tolerance(tol).withMinMatch(minMatch);
  glref::SceneComparison c;
  try {
    c = glref::compareScene(sc, settings, device, threshold, worst);
  } catch (const glref::NotComparable& e) {
    throw UsageError(e.what());
  }
  // The files first: a report that names them says they exist.
  if (!diffOut.empty()) saveImage(heatMap(c.tessera, c.gl, threshold), diffOut);
  if (!tesseraOut.empty()) writeOutput(outputImage(c.target, o), tesseraOut);  // o.out is it
  if (!glOut.empty()) {
    if (c.gl.eightBit || lowerExtension(glOut) != ".png") {
      saveImage(c.gl, glOut);
    } else {
      // A float frame as PNG: as tessera writes its own (sRGB-encoded, after exposure).
      ColorTarget t(c.gl.width, c.gl.height, Format::rgba32Float);
      std::memcpy(t.data(), c.gl.pixels.data(), c.gl.pixels.size() * sizeof(float));
      Options asGl = o;
      asGl.out = glOut;
      writeOutput(outputImage(t, asGl), glOut);
    }
  }
  const std::string what = o.settings.view == scene::View::shaded
                               ? "technique " + o.settings.technique
                               : "view " + std::string(scene::viewName(o.settings.view));
  if (json) {
    nlohmann::ordered_json j;
    j["scene"] = o.input;
    j["shading"] = what;
    j["size"] = {o.settings.width, o.settings.height};
    j["reference"] = c.reference;
    j["report"] = nlohmann::ordered_json::parse(jsonReport(c.result));
    if (!diffOut.empty()) j["heat_map"] = diffOut;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("tessera compare %s: %s, %dx%d, GL convention\n", o.input.c_str(), what.c_str(),
                o.settings.width, o.settings.height);
    std::printf("reference: %s\n", c.reference.c_str());
    std::fputs(summary(c.result).c_str(), stdout);
    if (!diffOut.empty()) std::printf("heat map: %s\n", diffOut.c_str());
  }
  std::fflush(stdout);
  return c.result.passed ? 0 : 3;
#else
  (void)args;
  throw std::runtime_error(
      "compare needs the OpenGL reference, and this tessera was built with -DTESSERA_GLREF=OFF");
#endif
}

int runTechniques(const std::vector<std::string>& args) {
  std::string name;
  bool glsl = false;
  for (const std::string& a : args) {
    if (a == "--glsl") {
      glsl = true;
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("techniques: unknown option '" + a + "'");
    } else if (!name.empty()) {
      throw UsageError("techniques: more than one NAME given");
    } else {
      name = a;
    }
  }
  if (glsl && name.empty()) throw UsageError("techniques --glsl: which technique? (a NAME)");
  std::vector<const techniques::Technique*> list = techniques::registry();
  if (!name.empty()) {
    const techniques::Technique* t = techniques::findTechnique(name);
    if (!t)
      throw UsageError("techniques: unknown technique '" + name +
                       "' (available: " + techniques::techniqueNameList() + ")");
    list = {t};
  }
  if (glsl) {
    const techniques::Technique& t = *list[0];
    if (t.glsl.empty()) throw UsageError("techniques: " + t.name + " has no GLSL counterpart");
    std::printf("// --- %s: vertex shader ---\n%.*s\n// --- %s: fragment shader ---\n%.*s",
                t.name.c_str(), int(t.glsl.vertex.size()), t.glsl.vertex.data(), t.name.c_str(),
                int(t.glsl.fragment.size()), t.glsl.fragment.data());
    return 0;
  }
  for (size_t i = 0; i < list.size(); ++i)
    std::printf("%s%s", i ? "\n" : "", techniques::describe(*list[i]).c_str());
  return 0;
}

/// `tessera bake KIND HEIGHT -o OUT [--size ...] [--depth D] [--relief R] [--time] [--threads N]
/// [--quiet]`.
int runBake(const std::vector<std::string>& args) {
  namespace bake = techniques::bake;
  std::string kind, height, out;
  int width = 0, heightPx = 0, depth = 0;
  std::optional<float> normalDepth;
  std::optional<techniques::bake::Relief> relief;
  bool time = false, quiet = false;
  int threads = 0;
  std::string size;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
      return args[++i];
    };
    if (a == "-o" || a == "--out") {
      out = value();
      if (out.empty()) throw UsageError(a + ": empty path");
    } else if (a == "--size") {
      size = value();
    } else if (a == "--depth") {
      const float d = parseFloat(a, value());
      if (!(d > 0.0f)) throw UsageError("--depth: must be positive, got " + args[i]);
      normalDepth = d;
    } else if (a == "--relief") {
      const std::string v = value();
      if (v == "linear") {
        relief = bake::Relief::linear;
      } else if (v == "nearest") {
        relief = bake::Relief::nearest;
      } else {
        throw UsageError("--relief: expected linear or nearest, got '" + v + "'");
      }
    } else if (a == "--time") {
      time = true;
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--threads") {
      threads = parseInt(a, value(), 1, 1024);
    } else if (a == "-h" || a == "--help") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("bake: unknown option '" + a + "'");
    } else if (kind.empty()) {
      kind = a;
    } else if (height.empty()) {
      height = a;
    } else {
      throw UsageError("bake: more than one HEIGHT given ('" + height + "', '" + a + "')");
    }
  }
  const char* kinds = "normal, horizon, cone, relaxed-cone, distance";
  if (kind.empty()) throw UsageError(std::string("bake: which map? (") + kinds + ")");
  const bool volume = kind == "distance";
  bake::MapKind mapKind = bake::MapKind::cone;
  std::string ext = ".exr";
  if (kind == "normal") {
    mapKind = bake::MapKind::normal, ext = ".png";
  } else if (kind == "horizon") {
    mapKind = bake::MapKind::horizon;
  } else if (kind == "relaxed-cone") {
    mapKind = bake::MapKind::relaxedCone;
  } else if (volume) {
    ext = ".tsdf";
  } else if (kind != "cone") {
    throw UsageError("bake: unknown map '" + kind + "' (" + kinds + ")");
  }
  if (height.empty()) throw UsageError("bake " + kind + ": no HEIGHT map given");
  if (out.empty()) throw UsageError("bake " + kind + ": no output given (-o OUT" + ext + ")");
  if (lowerExtension(out) != ext)
    throw UsageError("bake " + kind + ": -o " + out + ": a " + kind + " map is written as " + ext);
  if (normalDepth && kind != "normal")
    throw UsageError("bake " + kind + ": --depth is the normal map's (the " + kind +
                     " map is unit-free)");
  if (relief && kind != "relaxed-cone")
    throw UsageError("bake " + kind + ": --relief is the relaxed cone map's");
  if (!size.empty()) {
    // WxH, or WxHxD for the volume.
    std::vector<std::string> parts;
    for (size_t pos = 0;;) {
      const size_t x = size.find('x', pos);
      parts.push_back(size.substr(pos, x == std::string::npos ? std::string::npos : x - pos));
      if (x == std::string::npos) break;
      pos = x + 1;
    }
    if (parts.size() != (volume ? 3u : 2u))
      throw UsageError("--size: expected " + std::string(volume ? "WxHxD" : "WxH") + ", got '" +
                       size + "'");
    width = parseInt("--size", parts[0], 1, 16384);
    heightPx = parseInt("--size", parts[1], 1, 16384);
    if (volume) depth = parseInt("--size", parts[2], 1, 16384);
  } else if (volume) {
    width = 256, heightPx = 256, depth = 32;
  }
  if (volume && size_t(width) * size_t(heightPx) * size_t(depth) > bake::kMaxVoxels)
    throw UsageError("--size " + size + ": more than 2^28 voxels");
  const fs::path parent = fs::path(out).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw std::runtime_error(out + ": cannot write: the folder " + parent.string() +
                             " does not exist");
  if (fs::is_directory(out)) throw std::runtime_error(out + ": cannot write: it is a folder");
  if (threads) setThreadCount(threads);

  const Texture2D texture = Texture2D::load(height, false, false);
  if (!quiet) noteIfNotGrey(texture, height);
  bake::HeightField field = bake::heightField(texture);
  if (width) field = bake::resample(field, width, heightPx);

  // The bake's own time: not the height map's loading, nor the writing.
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double seconds = 0.0;
  std::string dims = std::to_string(field.width) + "x" + std::to_string(field.height);
  {
    ProgressBar bar(!quiet && isatty(2), "baking " + kind, std::chrono::milliseconds(500));
    const auto progress = [&](double f) { bar.update(f); };
    if (volume) {
      const bake::Volume v = bake::distanceMap(field, depth, progress);
      bar.finish();
      seconds = elapsed();
      dims += "x" + std::to_string(depth);
      bake::writeVolume(v, out);
    } else {
      bake::Map m;
      switch (mapKind) {
        case bake::MapKind::normal:
          m = bake::normalMap(field, normalDepth.value_or(0.05f), progress);
          break;
        case bake::MapKind::horizon:
          m = bake::horizonMap(field, progress);
          break;
        case bake::MapKind::cone:
          m = bake::coneMap(field, progress);
          break;
        case bake::MapKind::relaxedCone:
          m = bake::relaxedConeMap(field, relief.value_or(bake::Relief::linear), progress);
          break;
      }
      bar.finish();
      seconds = elapsed();
      bake::writeMap(m, mapKind, out);
    }
  }
  if (time)
    std::printf("bake %s %s: %.3f s (%d %s)\n", kind.c_str(), dims.c_str(), seconds, threadCount(),
                threadCount() == 1 ? "thread" : "threads");
  if (!quiet) std::fprintf(stderr, "wrote %s\n", out.c_str());
  return 0;
}

int usageError(const std::string& what) {
  std::fprintf(stderr, "tessera: %s\n(tessera --help lists the commands and options)\n",
               what.c_str());
  return 2;
}

int failure(const std::string& what) {
  std::fprintf(stderr, "tessera: %s\n", what.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + std::min(argc, 2), argv + argc);
  const std::string cmd = argc >= 2 ? argv[1] : "";
  try {
    if (cmd == "-h" || cmd == "--help" || cmd == "help") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (cmd == "defaults") return runDefaults(args, argv[0]);
    if (cmd == "techniques") return runTechniques(args);
    if (cmd == "bake") return runBake(args);
    if (cmd == "compare") return runCompare(args);
    if (cmd == "diff") return runDiff(args);
    if (cmd == "env") return runEnv(args);
    if (cmd != "render")
      throw UsageError(cmd.empty()
                           ? "no command (render, compare, diff, env, defaults, techniques, bake)"
                           : "unknown command '" + cmd +
                                 "' (render, compare, diff, env, defaults, techniques, bake)");
    const Options o = parseRender(args);
    if (o.help) {
      std::fputs(kUsage, stdout);
      return 0;
    }
    run(o);
    return 0;
  } catch (const UsageError& e) {
    return usageError(e.what());
  } catch (const scene::SettingsError& e) {
    return usageError(e.what());
  } catch (const std::bad_alloc&) {
    return failure("out of memory");
  } catch (const std::exception& e) {
    return failure(e.what());
  }
}
