// Rendering a loaded glTF scene: its draws, debug views and the technique that shades them.
//
// SceneRenderer turns a scene::Scene into tessera draws once (textures decoded and mipmapped,
// samplers translated, cameras resolved, missing normals and tangents computed) and then renders
// frames: clear, one draw per glTF primitive in depth-first node order, done. Views replace
// shading with a debug output (docs/scenes.md has the exact definitions):
//   uv         (fract(u), fract(v), 0, 1) of TEXCOORD_0, perspective-correct, RGBA8 UNORM
//   normal     normalize(world normal) * 0.5 + 0.5, RGBA8 UNORM; a primitive without NORMAL gets
//              flat normals (glTF's rule)
//   depth      window depth as grey, RGBA8 UNORM
//   primitive  RGB = gl_PrimitiveID + 1 as a 24-bit integer (R the low byte), background 0
//   lod        textureQueryLod(baseColorTexture, uv).x / 8 as grey, RGBA8 UNORM
//   basecolor  baseColorFactor x base colour texture x COLOR_0, opaque, RGBA8 sRGB
//   overdraw   covered fragments per pixel before the depth test (render() leaves the counts in
//              R of an RGBA32F target; overdrawColor() maps them to the documented ramp)
//   wireframe  the normal view with the rasterized triangles' edges over it: one pixel wide,
//              white, where the edge is not behind the surface (drawWireframe)
// Tessellation (RenderSettings::subdivision, the CLI's --subdivide) replaces each draw's
// triangles by generated ones before any view or technique sees them, displaced by a height map
// when RenderSettings::displacement is set (techniques/displacement.h, docs/tessellation.md).
// Without a view, the technique RenderSettings::technique names shades into an RGBA32F target
// (linear light): one of the registry's (techniques/technique.h; `tessera techniques` lists them,
// docs/techniques.md), with RenderSettings::params checked against its parameters. The default,
// "lit", is Lambert under one directional light plus ambient with glTF normal mapping, or with
// an environment (RenderSettings::environment, the CLI's --env; environment.h) image-based
// light with the environment as the background (techniques/lit.h, docs/scenes.md).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/state.h"
#include "tessera/raster/target.h"
#include "tessera/raster/tessellator_gpu.h"
#include "tessera/scenes/camera.h"
#include "tessera/scenes/scene.h"
#include "tessera/shading/sampler.h"
#include "tessera/shading/texture.h"
#include "tessera/techniques/surface.h"
#include "tessera/techniques/technique.h"

namespace tessera::scene {

struct Environment;

enum class View { shaded, uv, normal, depth, primitive, lod, basecolor, overdraw, wireframe };
/// "uv", "normal", ...; nullopt for an unknown name.
std::optional<View> parseView(const std::string& name);
const char* viewName(View v);

/// How draws are tessellated (the CLI's --subdivide and --subdivide-max-depth).
struct Subdivision {
  enum class Mode { off, adaptive, uniform, gpu };
  Mode mode = Mode::off;
  float pixels = 4.0f;               ///< adaptive: the longest edge on screen, in pixels
  int levels = 1;                    ///< uniform: rounds of splitting every edge
  float outer = 1.0f, inner = 1.0f;  ///< gpu: the levels
  TessSpacing spacing = TessSpacing::equal;
  int maxDepth = 8;                       ///< adaptive: the most rounds
  size_t maxTriangles = size_t(1) << 22;  ///< per draw (the stage's cap)
};
/// Parses off, adaptive:PX, uniform:N, gpu:OUTER,INNER[,equal|odd|even]; throws SettingsError
/// naming what is wrong.
Subdivision parseSubdivision(const std::string& text);
/// The text parseSubdivision reads back.
std::string subdivisionName(const Subdivision& s);

/// A height map for displacement: R in 0..1, linear; p' = p + (h * scale + bias) * n.
struct Displacement {
  std::shared_ptr<const Texture2D> height;
  float scale = 0.1f;
  float bias = 0.0f;
  bool keepNormals = false;  ///< keep the interpolated normals instead of the displaced surface's
};
/// Loads a height map (grey or colour, 8/16-bit PNG, EXR, ...; R is used, as linear data) with
/// its mip chain. Throws std::runtime_error naming the file and the problem.
std::shared_ptr<const Texture2D> loadHeightMap(const std::string& path);

struct RenderSettings {
  int32_t width = 1280, height = 720;
  Convention convention = Convention::vulkan;
  std::optional<CullMode> cull;  ///< default: back-face culling unless the material is doubleSided
  /// No sRGB anywhere: 8-bit textures are plain UNORM data and 8-bit views write RGBA8 UNORM.
  bool linear = false;
  View view = View::shaded;
  std::string technique = "lit";
  std::map<std::string, std::string> params;
  /// Progress of the technique's pre-computations while the renderer is made (FrameInputs::
  /// progress): a map baked from a height map, say. May be empty.
  std::function<void(const std::string& what, double fraction)> preparationProgress;
  CameraChoice camera;
  /// The lit technique's environment (environment.h): background and image-based light. Null:
  /// the directional light and constant ambient term. Views do not use it.
  std::shared_ptr<const Environment> environment;
  Subdivision subdivision;
  /// Applied to every primitive with NORMAL and TEXCOORD_0 when subdivision is on.
  std::optional<Displacement> displacement;
  /// A draw (an index into Scene::draws) left out of every frame: a dynamic cube map's own surface.
  std::optional<size_t> hiddenDraw;
  /// Draws the frame as one render pass (raster/render_pass.h: binned per frame, tile-local
  /// buffers). false: each draw straight into the targets, one after another. Same bytes; the
  /// switch exists to prove it and to measure what the pass buys.
  bool renderPass = true;
};

/// The sampler a glTF sampler describes (undefined filters: linear, trilinear).
tessera::Sampler toSampler(const scene::Sampler& s);

/// A texture for a glTF image: 1 and 2 channel images are expanded to RGBA as luminance
/// (and alpha); `srgb` decodes 8-bit colour data as sRGB.
Texture2D toTexture(const Image& image, bool srgb);

/// KHR_texture_transform of a texture reference as a matrix on (u, v, 1) (identity without one).
glm::mat3 textureTransformMatrix(const TextureRef& t);
/// The TEXCOORD set a texture reference reads (0 or 1; the transform's texCoord wins).
int textureCoordSet(const TextureRef& t);

/// The colour ramp of the overdraw view: 0 black, 1 blue, 2 cyan, 3 green, 4 yellow, 5 orange,
/// 6 red, 7 magenta, 8 or more white.
glm::vec4 overdrawColor(float count);

class SceneRenderer {
 public:
  /// Prepares the scene for rendering; `scene` must outlive the renderer. Throws
  /// SettingsError (camera.h) for bad settings (unknown technique or parameter, a camera the scene
  /// does not have) and std::runtime_error for a texture that cannot be used.
  SceneRenderer(const Scene& scene, const RenderSettings& settings);
  ~SceneRenderer();

  /// The colour format frames are rendered into.
  Format targetFormat() const;
  const ResolvedCamera& camera() const;
  uint64_t triangleCount() const;

  /// Called after each draw of a frame with (draws done, draws in the frame).
  using Progress = std::function<void(size_t done, size_t total)>;

  /// One draw as the renderer prepared it, for a second renderer of the same frame (the GL
  /// reference): the surface (computed normals and tangents included, textures decoded), its
  /// pipeline state and its triangle list.
  struct PreparedDraw {
    const techniques::Surface* surface;
    const PipelineState* state;
    std::span<const uint32_t> indices;
  };
  /// Every draw in the order render() issues them (opaque and mask, then blend).
  std::vector<PreparedDraw> preparedDraws() const;
  /// What the technique's GLSL twin needs bound to draw `draw` as render() does (technique.h's
  /// GlslBindings: the program's own textures, tangent vectors, uniforms); none for views.
  techniques::GlslBindings glslBindings(const PreparedDraw& draw) const;
  /// The lod view's stand-in for a draw without a base colour texture: 256x256 grey, full chain,
  /// read with the default (trilinear, repeat) sampler.
  const Texture2D& lodFallback() const;
  /// The frame's clear colour (linear).
  glm::vec4 clearColor() const;

  /// What the tessellation stage did in the last frame render() drew.
  struct TessellationTotals {
    uint64_t inputTriangles = 0;  ///< the scene's triangles
    uint64_t triangles = 0;       ///< rasterized: after tessellation
    double milliseconds = 0;      ///< the stage's wall time (vertex stage on attributes included)
    size_t cappedDraws = 0;       ///< draws that reached Subdivision::maxTriangles
  };
  const TessellationTotals& lastTessellation() const;

  /// Renders one frame into targets of the settings' size: clear, then every draw. `trace`, when
  /// given, records the history of one pixel (raster/trace.h) with the same functors and pipeline;
  /// its drawIndex numbers the draws as drawLabels() lists them.
  DrawStats render(ColorTarget& color, DepthTarget& depth, const Progress& progress = {},
                   PixelTrace* trace = nullptr) const;
  /// What each draw of render() is, in its order ("mesh \"Helmet\" primitive 0, ...", and
  /// "background" where the technique draws one): the pixel history's names for its draws.
  std::vector<std::string> drawLabels() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::scene
