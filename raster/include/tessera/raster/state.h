// Pipeline state: everything fixed-function that a draw call configures.
//
// The names follow Vulkan's VkPipeline*StateCreateInfo structures; where GL and Vulkan differ, the
// `Convention` decides (see docs/architecture.md, "The two conventions").
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/vec4.hpp>

namespace tessera {

/// Window-coordinate and clip-space conventions.
///  - vulkan: clip-space depth 0..1, window origin upper-left (y down), the top-left fill rule owns
///    the picture's top and left edges.
///  - gl: clip-space depth -1..1, window origin lower-left (y up), the same rule applied in GL
///  window
///    coordinates owns the picture's left and bottom edges (as Mesa llvmpipe does).
/// Either way, row 0 of a RenderTarget is the top row of the picture.
enum class Convention { vulkan, gl };

enum class Topology { triangleList, triangleStrip, triangleFan };
enum class IndexType { none, u8, u16, u32 };

enum class CullMode { none, front, back };
/// Front faces as seen in the picture (glTF's rule is counterClockwise).
enum class FrontFace { counterClockwise, clockwise };
/// Which vertex of a triangle supplies `flat` varyings (Vulkan's default is first, GL's is last).
enum class ProvokingVertex { first, last };

/// Per-component interpolation qualifiers, as GLSL's `smooth`, `flat` and `noperspective`.
enum class Interpolation : uint8_t { smooth, flat, noperspective };

enum class CompareOp { never, less, equal, lessOrEqual, greater, notEqual, greaterOrEqual, always };

enum class BlendOp { add, subtract, reverseSubtract, min, max };
enum class BlendFactor {
  zero,
  one,
  srcColor,
  oneMinusSrcColor,
  dstColor,
  oneMinusDstColor,
  srcAlpha,
  oneMinusSrcAlpha,
  dstAlpha,
  oneMinusDstAlpha,
  constantColor,
  oneMinusConstantColor,
  constantAlpha,
  oneMinusConstantAlpha,
  srcAlphaSaturate,
};

/// Colour write mask bits.
enum ColorComponent : uint8_t { R = 1, G = 2, B = 4, A = 8, RGBA = 15 };

/// The viewport transform (Vulkan's VkViewport). x, y, width and height are in the window
/// coordinates of the convention: for `gl`, y is measured from the bottom of the target.
struct Viewport {
  float x = 0, y = 0, width = 0, height = 0;
  float minDepth = 0, maxDepth = 1;
};

/// A pixel rectangle in window coordinates of the convention.
struct Rect {
  int32_t x = 0, y = 0, width = 0, height = 0;
};

struct RasterizationState {
  CullMode cullMode = CullMode::none;
  FrontFace frontFace = FrontFace::counterClockwise;
  ProvokingVertex provokingVertex = ProvokingVertex::first;
  /// Sub-pixel precision of vertex snapping, 1..8 bits (8 is what llvmpipe and the CTS reference
  /// renderer use; Vulkan requires at least 4).
  int subPixelBits = 8;
};

struct DepthState {
  bool testEnable = false;
  bool writeEnable = false;
  CompareOp compareOp = CompareOp::less;
};

struct BlendState {
  bool enable = false;
  BlendFactor srcColorFactor = BlendFactor::one;
  BlendFactor dstColorFactor = BlendFactor::zero;
  BlendOp colorOp = BlendOp::add;
  BlendFactor srcAlphaFactor = BlendFactor::one;
  BlendFactor dstAlphaFactor = BlendFactor::zero;
  BlendOp alphaOp = BlendOp::add;
  glm::vec4 constant{0.0f};
  uint8_t writeMask = RGBA;
};

struct PipelineState {
  Convention convention = Convention::vulkan;
  Topology topology = Topology::triangleList;
  RasterizationState raster;
  DepthState depth;
  BlendState blend;
  /// Defaults to the whole target.
  std::optional<Viewport> viewport;
  /// Defaults to the whole target; always intersected with the viewport and the target.
  std::optional<Rect> scissor;
  /// Interpolation of each float of the varyings struct; components beyond the end of this list
  /// use `defaultInterpolation`.
  Interpolation defaultInterpolation = Interpolation::smooth;
  std::vector<Interpolation> interpolation;
};

}  // namespace tessera
