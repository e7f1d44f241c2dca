#include "tessera/raster/bin.h"

#include "tessera/raster/threading.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tessera {

namespace {

// Element i of the index buffer (without one: i itself).
uint32_t fetchIndex(IndexType type, const void* indices, uint32_t i) {
  switch (type) {
    case IndexType::u8:
      return static_cast<const uint8_t*>(indices)[i];
    case IndexType::u16:
      return static_cast<const uint16_t*>(indices)[i];
    case IndexType::u32:
      return static_cast<const uint32_t*>(indices)[i];
    default:
      return i;
  }
}

size_t triangleCount(Topology topology, uint32_t count) {
  return topology == Topology::triangleList ? count / 3 : (count >= 3 ? count - 2 : 0);
}

// The index-buffer positions triangle i reads, in order.
void trianglePositions(Topology topology, bool provokingFirst, uint32_t i, uint32_t p[3]) {
  switch (topology) {
    case Topology::triangleList:
      p[0] = 3 * i, p[1] = 3 * i + 1, p[2] = 3 * i + 2;
      break;
    case Topology::triangleStrip: {
      // Vulkan's order (i, i+1+i%2, i+2-i%2) keeps vertex i first; with the last vertex
      // provoking, GL's order (i+1, i, i+2) for odd i keeps i+2 last. Same winding either way.
      const bool odd = i & 1;
      if (provokingFirst || !odd) {
        p[0] = i, p[1] = i + (odd ? 2 : 1), p[2] = i + (odd ? 1 : 2);
      } else {
        p[0] = i + 1, p[1] = i, p[2] = i + 2;
      }
      break;
    }
    case Topology::triangleFan:
      // Vulkan: (i+1, i+2, 0); with the last vertex provoking: (0, i+1, i+2), a rotation.
      if (provokingFirst) {
        p[0] = i + 1, p[1] = i + 2, p[2] = 0;
      } else {
        p[0] = 0, p[1] = i + 1, p[2] = i + 2;
      }
      break;
  }
}

void checkIndexBuffer(IndexType indexType, const void* indices, uint32_t count) {
  if (indexType != IndexType::none && !indices && count > 0)
    throw std::invalid_argument("indexed draw without an index buffer");
}

}  // namespace

void assembleTrianglesInOrder(Topology topology, ProvokingVertex provoking, IndexType indexType,
                              const void* indices, uint32_t count, uint32_t vertexCount,
                              std::vector<uint32_t>& out) {
  checkIndexBuffer(indexType, indices, count);
  const size_t triangles = triangleCount(topology, count);
  out.clear();
  out.reserve(triangles * 3);
  const bool first = provoking == ProvokingVertex::first;
  for (uint32_t t = 0; t < triangles; ++t) {
    uint32_t p[3] = {0, 0, 0};
    trianglePositions(topology, first, t, p);
    for (uint32_t position : p) {
      const uint32_t v = fetchIndex(indexType, indices, position);
      if (v >= vertexCount) {
        throw std::invalid_argument("index " + std::to_string(position) + " is " +
                                    std::to_string(v) + ", not below the vertex count " +
                                    std::to_string(vertexCount));
      }
      out.push_back(v);
    }
  }
}

void assembleTriangles(Topology topology, ProvokingVertex provoking, IndexType indexType,
                       const void* indices, uint32_t count, uint32_t vertexCount,
                       std::vector<uint32_t>& out) {
  checkIndexBuffer(indexType, indices, count);
  const size_t triangles = triangleCount(topology, count);
  constexpr size_t kBlock = 16384;  // triangles per parallel item
  if (triangles < kBlock) {         // one item: no reason to leave the calling thread
    assembleTrianglesInOrder(topology, provoking, indexType, indices, count, vertexCount, out);
    return;
  }
  out.resize(triangles * 3);
  const bool first = provoking == ProvokingVertex::first;
  const size_t blocks = (triangles + kBlock - 1) / kBlock;
  std::vector<uint8_t> bad(blocks, 0);  // a block saw an index past the vertices
  parallelFor(blocks, [&](size_t b) {
    const size_t end = std::min(triangles, (b + 1) * kBlock);
    uint32_t largest = 0;
    for (size_t t = b * kBlock; t < end; ++t) {
      uint32_t p[3] = {0, 0, 0};
      trianglePositions(topology, first, uint32_t(t), p);
      for (int k = 0; k < 3; ++k) {
        const uint32_t v = fetchIndex(indexType, indices, p[k]);
        largest = std::max(largest, v);
        out[t * 3 + size_t(k)] = v;
      }
    }
    bad[b] = largest >= vertexCount;
  });
  // An index past the vertices: the in-order pass names the first, as it always has.
  if (std::find(bad.begin(), bad.end(), 1) != bad.end())
    assembleTrianglesInOrder(topology, provoking, indexType, indices, count, vertexCount, out);
}

namespace {

bool finite(const glm::vec4& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.w);
}

struct ChunkBuilder {
  const AssemblyParams& params;
  const VertexStageOutput& vertices;
  const TileGrid& grid;
  SetupChunk& out;
  uint32_t stride;
  bool anyFlat;

  // Sets up one post-clip triangle; `provoking` supplies flat components. `w` are the window
  // positions when the caller has them (unclipped triangles), else null.
  void emit(const ClipVertex c[3], const float* provoking, uint32_t primitiveId,
            const WindowVertex* known = nullptr) {
    WindowVertex w[3];
    for (int k = 0; k < 3; ++k) {
      if (known) {
        w[k] = known[k];
        continue;
      }
      const glm::vec4& p = c[k].position;
      w[k] = toWindow(p.x, p.y, p.z, p.w, params.convention, params.viewport);
    }
    TriangleSetup t;
    if (!setupTriangle(params.setup, w, t)) return;
    t.primitiveId = primitiveId;
    t.varyings = uint32_t(out.varyings.size());
    out.varyings.resize(out.varyings.size() + 3 * size_t(stride));
    float* v = out.varyings.data() + t.varyings;
    for (uint32_t k = 0; k < stride; ++k) {
      if (anyFlat && params.interpolation[k] == Interpolation::flat) {
        v[k] = provoking[k];
        v[stride + k] = 0.0f;
        v[2 * stride + k] = 0.0f;
      } else {
        v[k] = c[0].varyings[k];
        v[stride + k] = c[1].varyings[k] - c[0].varyings[k];
        v[2 * stride + k] = c[2].varyings[k] - c[0].varyings[k];
      }
    }
    out.triangles.push_back(t);
  }
};

}  // namespace

void classifyVertices(const AssemblyParams& params, const VertexStageOutput& vertices,
                      const std::vector<uint8_t>& referenced, VertexClipData& out) {
  const size_t n = vertices.position.size();
  out.outcode.resize(n);
  out.window.resize(n);
  constexpr size_t kBlock = 2048;
  parallelFor((n + kBlock - 1) / kBlock, [&](size_t b) {
    const size_t end = std::min(n, (b + 1) * kBlock);
    for (size_t v = b * kBlock; v < end; ++v) {
      if (!referenced[v]) continue;
      const glm::vec4& p = vertices.position[v];
      if (!finite(p)) {
        out.outcode[v] = kNonFinite;
        continue;
      }
      uint8_t code = uint8_t(params.planes.outcode(p));
      out.outcode[v] = code;
      if (!code) out.window[v] = toWindow(p.x, p.y, p.z, p.w, params.convention, params.viewport);
    }
  });
}

void assembleChunk(const AssemblyParams& params, const VertexStageOutput& vertices,
                   const VertexClipData& clip, uint32_t first, uint32_t count, const TileGrid& grid,
                   SetupChunk& out) {
  const uint32_t stride = vertices.stride;
  ChunkBuilder b{params,
                 vertices,
                 grid,
                 out,
                 stride,
                 std::find(params.interpolation.begin(), params.interpolation.end(),
                           Interpolation::flat) != params.interpolation.end()};
  out.triangles.clear();
  out.varyings.clear();
  out.clipped = out.dropped = 0;
  out.triangles.reserve(count);
  out.varyings.reserve(size_t(count) * 3 * stride);
  std::vector<float> scratch(size_t(kClipScratchVertices) * std::max<uint32_t>(stride, 1));
  const int provokingSlot = params.provoking == ProvokingVertex::first ? 0 : 2;

  for (uint32_t tri = first; tri < first + count; ++tri) {
    const uint32_t* idx = &vertices.triangles[size_t(tri) * 3];
    const uint32_t c0 = clip.outcode[idx[0]], c1 = clip.outcode[idx[1]], c2 = clip.outcode[idx[2]];
    const uint32_t orCode = c0 | c1 | c2;
    if (orCode & kNonFinite) {  // NaN or Inf position: the triangle is dropped (a defined result)
      ++out.dropped;
      continue;
    }
    if (c0 & c1 & c2) continue;  // all three outside one plane
    ClipVertex c[3];
    for (int k = 0; k < 3; ++k) {
      c[k].position = vertices.position[idx[k]];
      c[k].varyings = vertices.varyings.data() + size_t(idx[k]) * stride;
    }
    uint32_t primitiveId = vertices.primitiveId.empty() ? tri : vertices.primitiveId[tri];
    const float* provoking = c[provokingSlot].varyings;
    if (!orCode) {
      const WindowVertex w[3] = {clip.window[idx[0]], clip.window[idx[1]], clip.window[idx[2]]};
      b.emit(c, provoking, primitiveId, w);
      continue;
    }
    ++out.clipped;
    ClipVertex poly[kMaxClippedVertices];
    int n = clipTriangle(c, params.planes, orCode, stride, poly, scratch.data());
    for (int k = 1; k + 1 < n; ++k) {
      ClipVertex fan[3] = {poly[0], poly[k], poly[k + 1]};
      b.emit(fan, provoking, primitiveId);
    }
  }

  // Bin: count per tile, prefix sum, fill (stable, so submission order is kept).
  const int32_t tiles = grid.count();
  out.binOffset.assign(size_t(tiles) + 1, 0);
  auto tileRange = [&](const TriangleSetup& t, int32_t& tx0, int32_t& ty0, int32_t& tx1,
                       int32_t& ty1) {
    tx0 = (t.bbox.x0 - grid.originX) / kTileSize;
    ty0 = (t.bbox.y0 - grid.originY) / kTileSize;
    tx1 = (t.bbox.x1 - grid.originX) / kTileSize;
    ty1 = (t.bbox.y1 - grid.originY) / kTileSize;
  };
  for (const TriangleSetup& t : out.triangles) {
    int32_t tx0, ty0, tx1, ty1;
    tileRange(t, tx0, ty0, tx1, ty1);
    for (int32_t ty = ty0; ty <= ty1; ++ty)
      for (int32_t tx = tx0; tx <= tx1; ++tx) ++out.binOffset[size_t(ty * grid.tilesX + tx) + 1];
  }
  for (int32_t i = 0; i < tiles; ++i) out.binOffset[size_t(i) + 1] += out.binOffset[size_t(i)];
  out.binItems.resize(out.binOffset[size_t(tiles)]);
  std::vector<uint32_t> fill(out.binOffset.begin(), out.binOffset.end() - 1);
  for (uint32_t i = 0; i < out.triangles.size(); ++i) {
    int32_t tx0, ty0, tx1, ty1;
    tileRange(out.triangles[i], tx0, ty0, tx1, ty1);
    for (int32_t ty = ty0; ty <= ty1; ++ty)
      for (int32_t tx = tx0; tx <= tx1; ++tx)
        out.binItems[fill[size_t(ty * grid.tilesX + tx)]++] = i;
  }
}

}  // namespace tessera
