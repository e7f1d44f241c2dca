// The surface-detail measurement's GL side: a technique's GLSL twin (surface_detail.vert and its
// .frag) drawn on Mesa llvmpipe with the uniforms technique.h's protocol and surface_detail.glsl
// name, the same float height texels and mip chain as tessera's.
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "detail_measure.h"
#include "tessera/glref/glref.h"
#include "tessera/glref/scene_gl.h"
#include "tessera/techniques/cone.h"
#include "tessera/techniques/horizon.h"
#include "tessera/techniques/relief_prewarp.h"

namespace tessera::techniques {

struct VertexGL {
  glm::vec3 position, normal;
  glm::vec2 uv;
  glm::vec3 dpdu, dpdv;
};

/// The baked maps a technique reads besides the height map (cone.h): bound on units 1 and 2.
struct BakedMapsGL {
  const Texture2D* cones = nullptr;                  ///< one float channel, level 0, read nearest
  const Texture3D* distance = nullptr;               ///< one float channel, read trilinearly
  const Texture2D* horizon[2] = {nullptr, nullptr};  ///< s0..s3 and s4..s7, trilinear (units 3, 4)
  const Texture2D* warped = nullptr;                 ///< relief-prewarp's image, nearest (unit 5)
  glm::vec2 uvOrigin{0.0f}, uvExtent{1.0f};          ///< its uv box
};

/// Every level of `t` as RGBA32F (trilinear, repeat).
inline unsigned uploadFloat(glref::Context& gl, const Texture2D& t) {
  std::vector<std::vector<glm::vec4>> texels(size_t(t.levels()));
  std::vector<glref::TextureLevel> levels;
  for (int l = 0; l < t.levels(); ++l) {
    for (int y = 0; y < t.height(l); ++y)
      for (int x = 0; x < t.width(l); ++x) texels[size_t(l)].push_back(t.texel(l, x, y));
    levels.push_back({t.width(l), t.height(l), texels[size_t(l)].data()});
  }
  return gl.texture2D(levels, GL_RGBA32F, glref::SamplerDesc{});
}

/// The maps `technique` makes for itself (the same functions its program calls: cone.h,
/// horizon.h, relief_prewarp.h) from `height`, for `plane` seen from `eye` (object space), and
/// their GL bindings; none for a technique that needs none.
struct OwnedBakedMaps {
  Texture2D cones, warped;
  std::array<Texture2D, 2> horizon;
  Texture3D distance;
  BakedMapsGL gl;
};
inline std::unique_ptr<OwnedBakedMaps> bakedMapsFor(const std::string& technique,
                                                    const Texture2D& height, const Plane& plane,
                                                    glm::vec3 eye, float depth) {
  auto m = std::make_unique<OwnedBakedMaps>();
  if (technique == "cone" || technique == "relaxed-cone") {
    const bake::HeightField h = bake::heightField(height);
    m->cones =
        detail_map::coneTexture(technique == "cone" ? bake::coneMap(h) : bake::relaxedConeMap(h));
    m->gl.cones = &m->cones;
  } else if (technique == "sphere-trace") {
    m->distance = detail_map::distanceTexture(detail_map::defaultDistanceVolume(height, 32));
    m->gl.distance = &m->distance;
  } else if (technique == "horizon") {
    m->horizon = detail_map::horizonTextures(bake::horizonMap(bake::heightField(height)));
    m->gl.horizon[0] = &m->horizon[0];
    m->gl.horizon[1] = &m->horizon[1];
  } else if (technique == "relief-prewarp") {
    const Surface s = plane.surface(glm::mat4(1.0f));
    glm::vec2 uvMin, uvMax;
    const detail_map::PlanarFrame frame = detail_map::planarFrame(s, plane.indices, uvMin, uvMax);
    const detail_map::PrewarpedImage w =
        detail_map::prewarp(height, frame, depth, eye, false, glm::vec3(0.0f), uvMin, uvMax);
    m->warped = detail_map::prewarpTexture(w);
    m->gl.warped = &m->warped;
    m->gl.uvOrigin = w.uvOrigin;
    m->gl.uvExtent = w.uvExtent();
  }
  return m;
}

/// A 3D texture of `t`'s level 0 (RGBA32F, no mips) on unit 2 (scene_gl.h's uploadVolume).
/// Returns the texture name (deleted by the caller).
inline unsigned bindVolume(glref::Context& gl, const Texture3D& t) {
  const unsigned name = glref::uploadVolume(gl, t);
  glref::bindVolume(gl, 2, name);
  return name;
}

/// The plane drawn by the technique's GLSL, RGBA32F, top row first. `frameMs`, when not null,
/// gets the median of 5 timed frames (clear and draw, each followed by glFinish).
inline std::vector<glm::vec4> renderGlsl(glref::Context& gl, const Technique& tech,
                                         const ParameterValues& values, const FrameInputs& frame,
                                         const Texture2D& height, const Plane& plane,
                                         const glm::mat4& mvp, int kSize, float kDepth,
                                         FrameOutput output, double* frameMs = nullptr,
                                         const BakedMapsGL& baked = {}) {
  const Technique* t = &tech;
  const glm::vec4 baseColorFactor(0.8f, 0.7f, 0.6f, 1.0f);
  const unsigned program = gl.program(std::string(t->glsl.vertex), std::string(t->glsl.fragment));
  const unsigned texture = uploadFloat(gl, height);
  unsigned cones = 0, volume = 0;
  std::vector<glm::vec4> coneTexels;
  if (baked.cones) {
    for (int y = 0; y < baked.cones->height(0); ++y)
      for (int x = 0; x < baked.cones->width(0); ++x)
        coneTexels.push_back(baked.cones->texel(0, x, y));
    glref::SamplerDesc nearest;
    nearest.minFilter = nearest.magFilter = GL_NEAREST;
    cones = gl.texture2D({{baked.cones->width(0), baked.cones->height(0), coneTexels.data()}},
                         GL_RGBA32F, nearest);
  }
  unsigned warped = 0;
  std::vector<glm::vec4> warpedTexels;
  if (baked.warped) {
    for (int y = 0; y < baked.warped->height(0); ++y)
      for (int x = 0; x < baked.warped->width(0); ++x)
        warpedTexels.push_back(baked.warped->texel(0, x, y));
    glref::SamplerDesc nearest;
    nearest.minFilter = nearest.magFilter = GL_NEAREST;
    nearest.wrapS = nearest.wrapT = GL_CLAMP_TO_EDGE;
    warped = gl.texture2D({{baked.warped->width(0), baked.warped->height(0), warpedTexels.data()}},
                          GL_RGBA32F, nearest);
  }
  unsigned horizon[2] = {0, 0};
  for (int i = 0; i < 2; ++i)
    if (baked.horizon[i]) horizon[i] = uploadFloat(gl, *baked.horizon[i]);
  // Bound after every texture is made: making one binds it to unit 0.
  gl.bindTexture(0, texture);
  if (cones) gl.bindTexture(1, cones);
  if (warped) gl.bindTexture(5, warped);
  for (int i = 0; i < 2; ++i)
    if (horizon[i]) gl.bindTexture(unsigned(3 + i), horizon[i]);
  if (baked.distance) volume = bindVolume(gl, *baked.distance);
  const SurfaceDerivatives d = surfaceDerivatives(plane.positions, plane.uvs, plane.indices);
  std::vector<VertexGL> vertices;
  for (size_t i = 0; i < plane.positions.size(); ++i)
    vertices.push_back({plane.positions[i], plane.normals[i], plane.uvs[i], d.dpdu[i], d.dpdv[i]});
  glref::MeshDesc md;
  md.vertices = vertices.data();
  md.vertexBytes = vertices.size() * sizeof(VertexGL);
  md.strideBytes = sizeof(VertexGL);
  md.attributes = {{0, 3, offsetof(VertexGL, position)},
                   {1, 3, offsetof(VertexGL, normal)},
                   {3, 2, offsetof(VertexGL, uv)},
                   {6, 3, offsetof(VertexGL, dpdu)},
                   {7, 3, offsetof(VertexGL, dpdv)}};
  md.indices = plane.indices.data();
  md.indexCount = plane.indices.size();
  const unsigned mesh = gl.mesh(md);
  const glm::mat3 identity(1.0f);
  const glm::mat4 world(1.0f);
  if (gl.hasUniform(program, "mvp")) gl.setUniformMat4(program, "mvp", &mvp[0][0]);
  if (gl.hasUniform(program, "world")) gl.setUniformMat4(program, "world", &world[0][0]);
  if (gl.hasUniform(program, "eye")) gl.setUniformVec3(program, "eye", &frame.eye[0]);
  if (gl.hasUniform(program, "orthographic")) gl.setUniform(program, "orthographic", 0);
  if (gl.hasUniform(program, "height")) gl.setUniform(program, "height", 0);
  if (gl.hasUniform(program, "cones")) gl.setUniform(program, "cones", 1);
  if (gl.hasUniform(program, "distance")) gl.setUniform(program, "distance", 2);
  if (gl.hasUniform(program, "horizon0123")) gl.setUniform(program, "horizon0123", 3);
  if (gl.hasUniform(program, "warped")) {
    gl.setUniform(program, "warped", 5);
    gl.setUniformVec2(program, "uvOrigin", &baked.uvOrigin[0]);
    gl.setUniformVec2(program, "uvExtent", &baked.uvExtent[0]);
  }
  if (gl.hasUniform(program, "horizon4567")) gl.setUniform(program, "horizon4567", 4);
  if (baked.distance && gl.hasUniform(program, "volumeSize")) {
    const glm::vec3 size(float(baked.distance->width()), float(baked.distance->height()),
                         float(baked.distance->depth()));
    if (gl.hasUniform(program, "volumeSize")) gl.setUniformVec3(program, "volumeSize", &size[0]);
  }
  if (gl.hasUniform(program, "depth")) gl.setUniform(program, "depth", kDepth);
  if (gl.hasUniform(program, "baseColorFactor"))
    gl.setUniform(program, "baseColorFactor", &baseColorFactor[0]);
  if (gl.hasUniform(program, "hasBaseColorTexture"))
    gl.setUniform(program, "hasBaseColorTexture", 0);
  if (gl.hasUniform(program, "normalMatrix"))
    gl.setUniformMat3(program, "normalMatrix", &identity[0][0]);
  if (gl.hasUniform(program, "model")) gl.setUniformMat3(program, "model", &identity[0][0]);
  const glm::vec3 light = worldDirection(frame, values.vec3("light"));
  if (gl.hasUniform(program, "light")) gl.setUniformVec3(program, "light", &light[0]);
  if (gl.hasUniform(program, "ambient"))
    gl.setUniform(program, "ambient", values.number("ambient"));
  if (gl.hasUniform(program, "outputMode")) gl.setUniform(program, "outputMode", int(output));
  for (const Parameter& p : t->parameters) {
    if (!gl.hasUniform(program, p.name.c_str())) continue;
    if (p.type == ParameterType::number)
      gl.setUniform(program, p.name.c_str(), values.number(p.name));
    if (p.type == ParameterType::integer || p.type == ParameterType::boolean)
      gl.setUniform(program, p.name.c_str(), values.integer(p.name));
  }
  const unsigned fb = gl.framebuffer(kSize, kSize, glref::ColorFormat::rgba32f, true);
  const float clear[4] = {0, 0, 0, 0};
  gl.clear(fb, clear);
  glref::DrawState ds;
  ds.depthTest = true;
  gl.draw(fb, program, mesh, ds);
  const std::vector<float> g = gl.readRGBA32F(fb);
  std::vector<glm::vec4> theirs;
  for (size_t i = 0; i < g.size(); i += 4) theirs.emplace_back(g[i], g[i + 1], g[i + 2], g[i + 3]);
  if (frameMs) {
    std::vector<double> ms = gl.timeFrames(5, [&] {
      gl.clear(fb, clear);
      gl.draw(fb, program, mesh, ds);
    });
    std::sort(ms.begin(), ms.end());
    *frameMs = ms[ms.size() / 2];
  }
  gl.releaseFramebuffer(fb);
  gl.releaseMesh(mesh);
  gl.releaseProgram(program);
  gl.releaseTexture(texture);
  if (cones) gl.releaseTexture(cones);
  if (warped) gl.releaseTexture(warped);
  for (unsigned h : horizon)
    if (h) gl.releaseTexture(h);
  if (volume) {
    auto deleteTextures = reinterpret_cast<PFNGLDELETETEXTURESPROC>(gl.proc("glDeleteTextures"));
    deleteTextures(1, &volume);
  }
  return theirs;
}

}  // namespace tessera::techniques
