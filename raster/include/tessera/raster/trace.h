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

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "tessera/shading/lookup_trace.h"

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
  /// Barycentrics of the pixel centre in the set-up (possibly clipped) triangle: perspective-
  /// correct (what interpolates the varyings) and in screen space; (b0, b1, b2), sum 1.
  glm::vec3 barycentric{0.0f}, screenBarycentric{0.0f};
  float depth = 0.0f;        // the fragment's depth (after gl_FragDepth, if written)
  float storedDepth = 0.0f;  // the depth buffer's value it was tested against
  bool depthTested = false;
  bool earlyDepth = false;  // tested before the fragment functor ran
  bool depthPassed = true;  // true when there was no depth test
  bool shaded = false;      // the fragment functor ran (false: rejected by early depth)
  bool discarded = false;
  bool written = false;  // reached the colour target
  bool colorTarget = true;  // the draw had one (false: a depth-only draw)
  bool blended = false;  // written through blending (colorBefore was an input)
  /// A helper lane: the functor ran at this pixel, uncovered (or not this fragment's to write),
  /// for its quad's derivatives; the output was not used (PixelTrace::helpers).
  bool helper = false;
  std::vector<float> varyings;  // the interpolated inputs of this lane, as floats
  std::vector<float> ddx, ddy;  // their derivatives dFdx, dFdy (fine: per row and per column)
  glm::vec4 color{0.0f};        // the functor's output for this lane
  /// The colour target's pixel before and after this fragment's write (when written).
  glm::vec4 colorBefore{0.0f}, colorAfter{0.0f};
  /// The texture lookups the functor made on this lane, in order.
  std::vector<TextureLookup> lookups;
  /// Position in the whole history (fragments and helpers share the count).
  uint32_t sequence = 0;
  /// Internal: during hidden-surface removal, the fragment that currently owns the pixel.
  bool pendingWinner = false;

  /// What happened to it, in the categories graphics debuggers use.
  enum class Outcome { written, blended, depthFailed, discarded, occluded, depthOnly, helper };
  Outcome outcome() const {
    if (helper) return Outcome::helper;
    if (discarded) return Outcome::discarded;
    if (depthTested && !depthPassed) return Outcome::depthFailed;
    if (!colorTarget) return Outcome::depthOnly;  // shaded or not, nothing else happens to it
    if (!shaded) return Outcome::occluded;  // passed, then hidden before shading (HSR)
    if (!written) return Outcome::depthOnly;
    return blended ? Outcome::blended : Outcome::written;
  }
};

/// A primitive whose footprint contains the traced pixel but which produced no fragment there.
struct PrimitiveRecord {
  uint32_t drawIndex = 0;
  uint32_t primitiveId = 0;
  enum class Reason {
    culledBackFacing,   // the cull mode removed it
    culledFrontFacing,  //
    clipped,            // its part over the pixel lies outside the near or far plane
    outsideViewport,    // the pixel lies outside the viewport
    scissored,          // the pixel lies outside the scissor rectangle
  } reason = Reason::clipped;
  bool frontFacing = true;
  uint32_t sequence = 0;
};

/// Records the fragments of one pixel, given in output-image coordinates ((0, 0) = top-left of
/// the written picture, in both conventions). When a draw removes hidden surfaces before shading
/// (see docs/architecture.md), fragments that passed the depth test but were covered later by
/// another in the same tile have shaded == false: their functor never ran.
struct PixelTrace {
  static constexpr bool enabled = true;
  int32_t x = 0, y = 0;
  uint32_t drawIndex = 0;  // set by the caller before each draw to tell draws apart
  /// Every fragment a primitive produced at the pixel, in submission order, whether or not it
  /// was shaded: the same list with and without hidden-surface removal.
  std::vector<FragmentRecord> fragments;
  /// The functor's runs at the pixel as a helper lane (these do depend on how quads were shaded).
  std::vector<FragmentRecord> helpers;
  /// Primitives culled or clipped away (or scissored) although their footprint holds the pixel.
  std::vector<PrimitiveRecord> missed;
  /// Draws made without recording (a Program that does not implement tracing), by drawIndex.
  std::vector<uint32_t> untracedDraws;
  uint32_t nextSequence = 0;
};

}  // namespace tessera
