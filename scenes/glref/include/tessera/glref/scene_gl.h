// A glTF scene drawn with GLSL on the reference OpenGL (Mesa llvmpipe): the counterpart of
// tessera::scene::SceneRenderer for the views that have an exact GL equivalent.
//
// Textures are uploaded level by level from tessera's own mip chains (Texture2D), so both
// renderers sample the same texels; matrices come from the same ResolvedCamera in the GL
// convention. Read-backs are top row first, like tessera's targets.
#pragma once

#include <memory>
#include <vector>

#include "tessera/glref/glref.h"
#include "tessera/scenes/render.h"

namespace tessera::glref {

/// A 3D texture through raw GL (Context wraps 2D and cube ones): level 0 of `t` as RGBA32F,
/// trilinear, repeat in s and t, clamp in r. Returns the GL name; the caller deletes it.
unsigned uploadVolume(Context& gl, const Texture3D& t);
/// Binds the 3D texture `name` to texture unit `unit` (unit 0 stays active).
void bindVolume(Context& gl, unsigned unit, unsigned name);

class SceneGL {
 public:
  /// Supported views: basecolor, uv, primitive, depth, normal, lod, and the shaded view with any
  /// technique
  /// that has a GLSL twin (lit, toon; with or without an environment; RGBA32F). The shaded
  /// view draws the surfaces a tessera SceneRenderer prepares (computed normals and tangents,
  /// decoded textures uploaded level by level). `settings.convention` is ignored (always GL); the
  /// camera is resolved as tessera resolves it. Throws std::invalid_argument for other views and
  /// techniques.
  SceneGL(Context& gl, const scene::Scene& scene, const scene::RenderSettings& settings);
  ~SceneGL();
  /// Clears and draws the whole scene (no read-back, no glFinish).
  void render();
  /// The frame's colour, RGBA8 (basecolor: sRGB-encoded unless settings.linear), top row first.
  std::vector<uint8_t> read();
  /// The shaded view's colour, RGBA32F (linear), top row first.
  std::vector<float> readFloat();
  uint64_t triangleCount() const;

 private:
  struct Impl;
  struct Shaded;
  struct Prepared;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<Shaded> shaded_;
  std::unique_ptr<Prepared> prepared_;
  void initShaded(Context& gl, const scene::Scene& scene);
  void initPrepared(Context& gl, const scene::Scene& scene);
  void renderPrepared();
  void renderShaded();
};

}  // namespace tessera::glref
