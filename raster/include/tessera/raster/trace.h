// Pixel history: every fragment of a draw that reached one chosen pixel, recorded by the same code
// that renders it.
//
// The trace is a policy parameter of draw(). The rasterizer calls its hooks from inside the one
// shading loop there is; with NoTrace (the default) `enabled` is false and every hook compiles
// away, so a traced and an untraced render execute the same arithmetic and write the same bytes
// (a test asserts it). The trace cannot disagree with the image because it is not a second
// implementation.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

namespace tessera {

struct NoTrace {
  static constexpr bool enabled = false;
};

/// What happened to one fragment at the traced pixel.
struct FragmentRecord {
  uint32_t drawIndex = 0;    // PixelTrace::drawIndex when the fragment was recorded
  uint32_t primitiveId = 0;  // gl_PrimitiveID
  bool frontFacing = true;
  // The 2x2 quad the fragment was shaded in, in window coordinates of the convention.
  int32_t quadX = 0, quadY = 0;
  int lane = 0;               // 0..3, see lanes.h
  unsigned coverageMask = 0;  // covered lanes of the quad (the others were helper lanes)
  float depth = 0.0f;         // the fragment's depth (after gl_FragDepth, if written)
  float storedDepth = 0.0f;   // the depth buffer's value it was tested against
  bool depthTested = false;
  bool earlyDepth = false;  // tested before the fragment functor ran
  bool depthPassed = true;  // true when there was no depth test
  bool shaded = false;      // the fragment functor ran (false: rejected by early depth)
  bool discarded = false;
  bool written = false;         // reached the colour target
  std::vector<float> varyings;  // the interpolated inputs of this lane, as floats
  glm::vec4 color{0.0f};        // the functor's output for this lane
  /// Internal: during hidden-surface removal, the fragment that currently owns the pixel.
  bool pendingWinner = false;
};

/// Records the fragments of one pixel, given in output-image coordinates ((0, 0) = top-left of
/// the written picture, in both conventions). When a draw removes hidden surfaces before shading
/// (see docs/architecture.md), fragments that passed the depth test but were covered later by
/// another in the same tile have shaded == false: their functor never ran.
struct PixelTrace {
  static constexpr bool enabled = true;
  int32_t x = 0, y = 0;
  uint32_t drawIndex = 0;  // set by the caller before each draw to tell draws apart
  std::vector<FragmentRecord> fragments;
};

}  // namespace tessera
