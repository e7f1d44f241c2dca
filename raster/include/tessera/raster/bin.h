// Binning: triangles into screen tiles, in submission order, without locks.
//
// The assembled triangles are cut into fixed-size chunks (kTrianglesPerChunk, independent of the
// thread count). Chunks are clipped, set up and binned in parallel; each chunk keeps its own bins,
// so the bins are indexed [chunk][tile] and a tile drains chunk 0's bin, then chunk 1's, and so
// on: every tile sees its triangles in exactly the order they were submitted (Giesen's
// arrangement). One task then owns each tile, and no pixel has two writers.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "tessera/raster/clip.h"
#include "tessera/raster/setup.h"
#include "tessera/raster/state.h"

namespace tessera {

/// Tile edge in pixels (a multiple of the 8x8 rasterizer block).
inline constexpr int32_t kTileSize = 64;
/// Triangles per setup chunk.
inline constexpr uint32_t kTrianglesPerChunk = 4096;

struct TileGrid {
  int32_t originX = 0, originY = 0;  // window coordinates of tile (0, 0)
  int32_t tilesX = 0, tilesY = 0;
  int32_t count() const { return tilesX * tilesY; }
};

/// The outputs of the vertex stage (and of the tessellation slot, when one runs): clip positions
/// and varyings per vertex, and the assembled triangle list (three vertex indices per triangle,
/// provoking vertex first or last as the state says).
struct VertexStageOutput {
  std::vector<glm::vec4> position;
  std::vector<float> varyings;  // stride floats per vertex
  uint32_t stride = 0;
  std::vector<uint32_t> triangles;
  /// gl_PrimitiveID of each triangle (empty: the triangle's index in `triangles`).
  std::vector<uint32_t> primitiveId;
};

/// What one chunk of triangles became.
struct SetupChunk {
  std::vector<TriangleSetup> triangles;
  std::vector<float> varyings;      // 3 * stride floats per set-up triangle
  std::vector<uint32_t> binOffset;  // per tile + 1: range of binItems
  std::vector<uint32_t> binItems;   // indices into `triangles`, submission order
  uint32_t clipped = 0;             // input triangles that needed clipping
  uint32_t dropped = 0;             // input triangles with non-finite positions
};

/// Per-draw parameters of primitive assembly and setup.
struct AssemblyParams {
  SetupParams setup;
  Convention convention = Convention::vulkan;
  Viewport viewport;
  ClipPlanes planes;
  ProvokingVertex provoking = ProvokingVertex::first;
  std::vector<Interpolation> interpolation;  // one per varying float
};

/// What primitive assembly needs of each vertex, computed once per vertex rather than once per
/// triangle that uses it: the clip outcode (bit i: outside plane i; kNonFinite: a NaN or infinite
/// coordinate) and, for vertices inside every plane, the window position.
inline constexpr uint8_t kNonFinite = 0x80;
struct VertexClipData {
  std::vector<uint8_t> outcode;
  std::vector<WindowVertex> window;
};
/// Fills `out` for the vertices flagged in `referenced` (in parallel).
void classifyVertices(const AssemblyParams& params, const VertexStageOutput& vertices,
                      const std::vector<uint8_t>& referenced, VertexClipData& out);

/// Clips, sets up and bins triangles [first, first + count) of `vertices`.
void assembleChunk(const AssemblyParams& params, const VertexStageOutput& vertices,
                   const VertexClipData& clip, uint32_t first, uint32_t count, const TileGrid& grid,
                   SetupChunk& out);

/// Input assembly: expands a topology (and an optional index buffer) into a triangle list in
/// `out` (replacing its contents). Throws std::invalid_argument when an index is not below
/// vertexCount (naming the position). Large draws are assembled in parallel blocks.
void assembleTriangles(Topology topology, ProvokingVertex provoking, IndexType indexType,
                       const void* indices, uint32_t count, uint32_t vertexCount,
                       std::vector<uint32_t>& out);
/// The same, one index after another on the calling thread: the plain twin (and the error path,
/// so that the message names the same first bad index).
void assembleTrianglesInOrder(Topology topology, ProvokingVertex provoking, IndexType indexType,
                              const void* indices, uint32_t count, uint32_t vertexCount,
                              std::vector<uint32_t>& out);

}  // namespace tessera
