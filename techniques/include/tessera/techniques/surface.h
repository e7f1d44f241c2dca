// What a technique shades: a surface's vertex attributes, transforms and material (the inputs a
// shader has as vertex buffers and uniforms), and the frame around it (camera, environment).
//
// These are plain, non-owning descriptions: scenes/ fills them from a glTF file, a test fills them
// by hand. The material is glTF 2.0's metallic-roughness material, since that is what scenes
// carry; a technique reads what it needs of it and says so in its Needs (technique.h).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "tessera/raster/state.h"
#include "tessera/shading/glsl_types.h"

namespace tessera::techniques {

/// Vertex attributes, one element per vertex; an empty span is an absent attribute (shaders read
/// its default: normal and tangent 0, texture coordinates 0, colour 1).
struct VertexInputs {
  std::span<const glm::vec3> positions;
  std::span<const glm::vec3> normals;
  std::span<const glm::vec4> tangents;  ///< xyz, and w = the bitangent's sign (glTF)
  std::span<const glm::vec2> texcoords[2];
  std::span<const glm::vec4> colors;
};

/// A texture as a material binds it: the sampler2D, and which coordinates it reads (TEXCOORD set
/// and KHR_texture_transform's matrix on (u, v, 1)).
struct MaterialTexture {
  sampler2D map;
  glm::mat3 uvTransform{1.0f};
  int set = 0;
  explicit operator bool() const { return bool(map); }
};

enum class AlphaMode { opaque, mask, blend };

/// glTF's metallic-roughness material (glTF 2.0, 3.9); factors multiply their textures.
struct Material {
  glm::vec4 baseColorFactor{1.0f};
  MaterialTexture baseColor;
  MaterialTexture normal;  ///< tangent-space normal map, +Y up
  float normalScale = 1.0f;
  MaterialTexture emissive;
  glm::vec3 emissiveFactor{0.0f};  ///< KHR_materials_emissive_strength folded in
  float metallic = 1.0f, roughness = 1.0f;
  MaterialTexture metallicRoughness;  ///< roughness in G, metallic in B
  MaterialTexture occlusion;          ///< in R
  float occlusionStrength = 1.0f;
  /// One lookup serves metallicRoughness and occlusion (an ORM texture: same image, sampler and
  /// coordinates).
  bool occlusionInMetallicRoughness = false;
  AlphaMode alphaMode = AlphaMode::opaque;
  float alphaCutoff = 0.5f;
};

/// One draw's surface: vertices, transforms, material.
struct Surface {
  VertexInputs vertices;
  glm::mat4 mvp{1.0f};
  glm::mat4 world{1.0f};         ///< object to world space (positions)
  glm::mat3 model{1.0f};         ///< moves directions along the surface (tangents)
  glm::mat3 normalMatrix{1.0f};  ///< inverse transpose of `model`: moves normals
  Material material;
  /// The rest of the scene seen from this surface's centre (a dynamic cube map,
  /// scene/dynamic_cube.h), when the technique asked for one (Needs::reflectionParameter).
  const TextureCube* reflection = nullptr;
};

/// An environment as the techniques use it: radiance (with a mip chain) and its irradiance.
struct EnvironmentMaps {
  const TextureCube* radiance = nullptr;
  const TextureCube* irradiance = nullptr;
  /// Where programs keep what they compute from the environment (null: each program its own).
  class DerivedMaps* derived = nullptr;
  explicit operator bool() const { return radiance != nullptr; }
};

/// Maps computed from one environment (a pre-filtered cube, the environment in another mapping),
/// made once and kept with the environment, so that every program of every frame shading with it
/// shares them: a Phong pre-filter takes about a second. A key names the map and how it was made
/// ("phong 256 8", say) and always the same type. Thread-safe: a map is made under the lock.
class DerivedMaps {
 public:
  template <class M, class Make>
  std::shared_ptr<const M> get(const std::string& key, Make&& make) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::shared_ptr<const void>& slot = maps_[key];
    if (!slot) slot = std::make_shared<const M>(make());
    return std::static_pointer_cast<const M>(slot);
  }
  bool has(const std::string& key) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return maps_.count(key) != 0;
  }
  size_t size() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return maps_.size();
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const void>> maps_;
};

/// What a frame's draws write. Techniques that move the point they shade (the surface-detail
/// ones: Technique::detailViews) draw the views of that point themselves; the others only colour.
enum class FrameOutput {
  color,     ///< the shaded colour
  texcoord,  ///< fract(uv) of the point shaded, in red and green (--view uv)
  depth,     ///< the window depth of the point shaded, grey (--view depth)
};

/// The frame every draw of a technique shares: camera and environment.
struct FrameInputs {
  glm::mat4 view{1.0f}, projection{1.0f};
  /// The view that view-space parameters (lit's light, say) are relative to, when it is not
  /// `view`: a dynamic cube map's faces keep the light where the viewer of the cube has it.
  std::optional<glm::mat4> parameterView;
  glm::vec3 eye{0.0f};  ///< world space (perspective cameras)
  bool orthographic = false;
  Convention convention = Convention::vulkan;
  EnvironmentMaps environment;  ///< optional unless the technique requires one
  FrameOutput output = FrameOutput::color;
  /// The images that image parameters name (`--param height=PATH`), by parameter name, loaded
  /// by the renderer; each is the texture's first channel where the technique says so.
  std::map<std::string, const Texture2D*> images;
  /// Where a technique reports a long pre-computation (a map baked when its program is made):
  /// what it does and the fraction done, on the calling thread. May be empty.
  std::function<void(const std::string& what, double fraction)> progress;
};

// Vertex attribute reads with glTF's defaults for absent data.
inline glm::vec3 positionOf(const VertexInputs& v, uint32_t i) { return v.positions[i]; }
inline glm::vec2 texcoordOf(const VertexInputs& v, int set, uint32_t i) {
  return i < v.texcoords[set].size() ? v.texcoords[set][i] : glm::vec2(0.0f);
}
/// The coordinates a material texture reads at vertex i (its set, through its transform).
inline glm::vec2 texcoordOf(const VertexInputs& v, const MaterialTexture& t, uint32_t i) {
  return glm::vec2(t.uvTransform * glm::vec3(texcoordOf(v, t.set, i), 1.0f));
}
inline glm::vec4 colorOf(const VertexInputs& v, uint32_t i) {
  return i < v.colors.size() ? v.colors[i] : glm::vec4(1.0f);
}
/// The world-space normal at vertex i (not unit), 0 without normals.
inline glm::vec3 worldNormalOf(const Surface& s, uint32_t i) {
  return i < s.vertices.normals.size() ? s.normalMatrix * s.vertices.normals[i] : glm::vec3(0.0f);
}

}  // namespace tessera::techniques
