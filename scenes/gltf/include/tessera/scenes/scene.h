// A plain, renderer-independent description of a glTF 2.0 scene, and the loader that makes one.
//
// The loader validates everything before it reads data: every index, every byte range, every
// component type, the node hierarchy. Whatever is wrong with a file (truncated, corrupt JSON,
// out-of-range data, hostile sizes, missing files) becomes a LoadError whose message names the
// file and the element, e.g. "scene.gltf: accessor 3: count 5000 runs past bufferView 1". It never
// crashes, hangs or allocates without bound on hostile input.
//
// Conventions:
// - Geometry is always an indexed triangle list with the file's winding (counter-clockwise front
//   faces); strips and fans are converted with OpenGL's vertex order rules.
// - Images keep their precision (8-bit u8, 16-bit u16, HDR/EXR f32), row 0 is the top row of the
//   image as stored in the file (glTF's UV origin is the top-left corner of the image), channels
//   interleaved, exactly as the file has them (1 to 4). Colour images are NOT linearised: the
//   renderer decodes sRGB for baseColor and emissive textures (tessera/shading/color.h).
// - Sampler and other enums are the glTF/OpenGL values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera::scene {

/// Everything that can go wrong loading a file. what() is "<file>: <element>: <problem>".
class LoadError : public std::runtime_error {
 public:
  LoadError(const std::string& file, const std::string& element, const std::string& problem);
  const std::string& file() const { return file_; }
  /// e.g. "accessor 3", "node 4", "image 0", "GLB header"; empty when the whole file is meant.
  const std::string& element() const { return element_; }

 private:
  std::string file_, element_;
};

struct Image {
  std::string name;
  std::string uri;  ///< as written in the file ("" for bufferView images; data: URIs are shortened)
  int width = 0, height = 0, channels = 0;  ///< 0 when LoadOptions::loadImages is false
  enum class Type { u8, u16, f32 } type = Type::u8;
  /// Tightly packed, row 0 = TOP row of the image as stored in the file, channels interleaved,
  /// native-endian for u16/f32. Alpha is straight (not premultiplied), as glTF defines it.
  std::vector<uint8_t> data;
};

/// glTF/GL enum values: NEAREST 9728, LINEAR 9729, NEAREST_MIPMAP_NEAREST 9984,
/// LINEAR_MIPMAP_NEAREST 9985, NEAREST_MIPMAP_LINEAR 9986, LINEAR_MIPMAP_LINEAR 9987;
/// CLAMP_TO_EDGE 33071, MIRRORED_REPEAT 33648, REPEAT 10497.
struct Sampler {
  int magFilter = -1, minFilter = -1;  ///< -1 = undefined (glTF leaves it to the implementation)
  int wrapS = 10497, wrapT = 10497;
};

/// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, with the matrices and
/// the rotation sign exactly as that extension's specification writes them.
struct TextureTransform {
  glm::vec2 offset{0}, scale{1};
  float rotation = 0;
  int texCoord = -1;  ///< -1: keep the texture's texCoord
};

struct TextureRef {
  int image = -1;  ///< index into Scene::images; -1: no texture
  Sampler sampler;
  int texCoord = 0;  ///< TEXCOORD_n set (only 0 and 1 are loaded; see Scene::warnings)
  float scale = 1;   ///< normalTexture.scale or occlusionTexture.strength; 1 otherwise
  std::optional<TextureTransform> transform;
  bool valid() const { return image >= 0; }
};

enum class AlphaMode { opaque, mask, blend };

struct Material {
  std::string name;
  glm::vec4 baseColorFactor{1};
  TextureRef baseColorTexture;  ///< sRGB
  float metallicFactor = 1, roughnessFactor = 1;
  TextureRef metallicRoughnessTexture;  ///< linear; B = metal, G = roughness
  TextureRef normalTexture;             ///< linear; scale in TextureRef::scale
  TextureRef occlusionTexture;          ///< linear; R; strength in TextureRef::scale
  TextureRef emissiveTexture;           ///< sRGB
  glm::vec3 emissiveFactor{0};
  float emissiveStrength = 1;  ///< KHR_materials_emissive_strength
  AlphaMode alphaMode = AlphaMode::opaque;
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
};

/// Always converted to an indexed triangle list, original winding kept.
struct Primitive {
  // Empty when absent. COLOR_0 vec3 gets alpha 1. Normalized integer attributes are converted to
  // float per the glTF spec (KHR_mesh_quantization types too). NaN/Inf positions are kept (with a
  // warning): the renderer drops those triangles.
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec4> tangents;  ///< w = handedness (+1 or -1)
  std::vector<glm::vec2> texcoords[2];
  std::vector<glm::vec4> colors;
  /// 3 per triangle; for non-indexed primitives 0..n-1; strips and fans converted to lists with
  /// GL's vertex order rules. Every index is < positions.size().
  std::vector<uint32_t> indices;
  int material = -1;     ///< -1: the glTF default material
  int originalMode = 4;  ///< glTF mode before conversion (4 list, 5 strip, 6 fan)
};

/// Point and line primitives are not kept (a warning says so), so every Primitive is triangles.
struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

struct Camera {
  std::string name;
  enum class Type { perspective, orthographic } type = Type::perspective;
  float yfov = 0.8f;
  float aspectRatio = 0;  ///< 0: not given (use the viewport's)
  float znear = 0.1f;
  float zfar = 0;  ///< 0: infinite (perspective only)
  float xmag = 1, ymag = 1;
};

struct Node {
  std::string name;
  glm::mat4 local{1};  ///< matrix, or T * R * S
  glm::mat4 world{1};  ///< parent.world * local (for every node, whichever scene it is in)
  int mesh = -1, camera = -1;
  std::vector<int> children;
};

struct DrawItem {
  int node;
  int mesh;
  int primitive;
  glm::mat4 world;
  bool mirrored;  ///< det(world 3x3) < 0: winding flips (front faces become clockwise)
};

struct CameraInstance {
  int node;
  int camera;
  glm::mat4 world;
};

struct Scene {
  std::string path;
  std::vector<Image> images;  ///< same indices as the file's images
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Camera> cameras;
  std::vector<Node> nodes;
  /// Every (node, primitive) of the chosen scene in depth-first node order (a node before its
  /// children, children in listed order).
  std::vector<DrawItem> draws;
  std::vector<CameraInstance> cameraInstances;  ///< depth-first order
  glm::vec3 boundsMin{0}, boundsMax{0};  ///< world-space bounds of all drawn (finite) positions
  std::vector<std::string> warnings;     ///< e.g. ignored unsupported (non-required) extensions
};

struct LoadOptions {
  bool loadImages = true;
  /// Largest width * height of one image; checked from the image header before pixels are read.
  size_t maxImagePixels = size_t(16384) * 16384;
  /// Largest sum of width * height over all images of the file (hostile files can reference one
  /// small, highly compressed image many times).
  size_t maxTotalImagePixels = size_t(1) << 31;
};

/// Loads a .gltf (external buffers and images, data: URIs) or .glb file. Throws LoadError.
/// The scene drawn is `scene` if the file gives it, else scene 0, else all root nodes.
Scene loadGltf(const std::string& path, const LoadOptions& options = {});

}  // namespace tessera::scene
