// Hidden-surface removal, pass 1, eight pixels at a time: the AVX2 form of rasterizeTriangle +
// QuadShader::resolve for one triangle in one tile (pipeline.h runs it when the CPU has AVX2 and
// no pixel trace is recorded).
//
// It computes, per pixel, exactly what the quad path computes: coverage from the same edge
// functions (64-bit block classification, exact 32-bit stepping inside crossed blocks), the
// window depth z = clamp((z0 + l1 dz1) + l2 dz2) from l = (lr + lx dx) + ly dy with the same
// float operations in the same order, the same compare (NaN behaves as in the SSE2 lanes), the
// same depth write and the same winner. A test renders with and without it and compares bytes.
//
// This header holds plain data only: resolve_avx2.cpp is compiled with -mavx2 and must not share
// inline functions with code that runs on CPUs without AVX2.
#pragma once

#include <cstdint>

namespace tessera::detail {

struct ResolveJob {
  // The triangle (TriangleSetup's fields).
  int64_t edgeC[3];
  int32_t edgeA[3], edgeB[3];
  int32_t refX, refY;
  float l1r, l1x, l1y, l2r, l2x, l2y;
  float z0, dz1, dz2;
  // The pixels to visit: the triangle's bounding box inside the tile's area (inclusive).
  int32_t x0, y0, x1, y1;
  float minDepth, maxDepth;
  // The depth target in window rows (null: no depth buffer).
  float* depth;
  int64_t depthPitch;  // floats
  int32_t width, height;
  bool flipY;
  int32_t originX, originY;  // the pixel `depth` points at (TargetView::originX/Y)
  bool depthTest, depthWrite;  // depthTest: enabled and a depth buffer is bound
  int compareOp;               // CompareOp
  // The tile's winner buffer (kTileSize x kTileSize, origin (ox, oy)) and this triangle's index.
  uint32_t* winner;
  int32_t ox, oy;
  uint32_t k;
};

/// Pass 1 for one triangle; returns the covered pixels that failed the depth test.
uint64_t resolveTriangleAvx2(const ResolveJob& job);

}  // namespace tessera::detail
