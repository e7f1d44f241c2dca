// The pixel history of a traced frame (raster/trace.h) as people and tools read it: text, in the
// order things happened, or JSON. `tessera render --pixel X,Y [--json]` prints these.
//
// Every fragment a draw produced at the pixel is listed with what happened to it, in the
// categories graphics debuggers use: written, blended, depth test failed, discarded, occluded
// (passed the depth test, then hidden by a later fragment of the same draw before it was shaded:
// hidden-surface removal did not run its functor), depth only (no colour target). Primitives whose
// footprint holds the pixel but which gave it no fragment are listed too: culled (back- or
// front-facing), clipped (near or far plane), outside the viewport, scissored. Helper lanes (the
// functor running at the pixel for a neighbour's derivatives) are marked as such.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tessera/raster/state.h"
#include "tessera/raster/trace.h"
#include "tessera/shading/format.h"

namespace tessera::scene {

/// What the history's reader needs to know about the frame besides the trace.
struct PixelHistoryFrame {
  int32_t width = 0, height = 0;
  Convention convention = Convention::vulkan;
  Format format = Format::rgba8Unorm;   ///< the colour target's
  std::string shading;                  ///< "technique lit", "view uv", ...
  std::vector<std::string> drawLabels;  ///< by drawIndex (SceneRenderer::drawLabels)
  glm::vec4 finalColor{0.0f};           ///< the target's pixel after the frame
};

/// The "category" word of a fragment's outcome: "written", "blended", "depth test failed", ...
const char* outcomeName(FragmentRecord::Outcome o);
/// "culled (back-facing)", "clipped (near or far plane)", "outside the viewport", "scissored".
const char* reasonName(PrimitiveRecord::Reason r);

/// The history as text, one block per draw, entries in the order they happened.
std::string pixelHistoryText(const PixelTrace& trace, const PixelHistoryFrame& frame);
/// The same as one JSON document (pixelHistoryText's content, field by field).
std::string pixelHistoryJson(const PixelTrace& trace, const PixelHistoryFrame& frame);

}  // namespace tessera::scene
