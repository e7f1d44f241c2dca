// The render pass: the frame-level back end.
//
//   RenderPass pass(fb, clearColor, clearDepth);   // what the attachments start from
//   Framebuffer f = pass.framebuffer();             // draws on f are recorded, not done
//   draw(call, f, vs, fs); draw(call2, f, vs2, fs2); ...
//   DrawStats s = pass.end();                       // all draws, tile by tile
//
// Recording a draw runs its front end at once: input assembly, the vertex (and tessellation)
// stage, clipping, setup and binning into the 64x64 tiles. end() then visits each tile once for
// the whole pass (the tiles in parallel): it starts the tile's own colour and depth buffers from
// the attachments (or from the clear values), runs every draw that binned something there, in
// submission order, and writes the tile back. Per draw and tile this is the very function a draw
// outside a pass runs on the framebuffer (pipeline.h, detail::runTile), so the bytes are the same;
// what changes is that a frame of many draws crosses one set of tile barriers instead of one per
// draw, that the tile's pixels stay in cache for all of its draws, and that a cleared attachment
// is never written twice (llvmpipe's scene model; docs/architecture.md).
//
// Rules of a pass:
//   - every draw on pass.framebuffer() is recorded, from one thread at a time;
//   - whatever a recorded draw's fragment functor reads (textures, uniforms, the surface it points
//     at) must stay valid until end(): the functor itself is copied (keep() holds an object for
//     the pass);
//   - all draws use one convention (the tiles are in its window coordinates);
//   - a traced draw (trace.h) is not recorded: trace a frame with draws outside a pass;
//   - the attachments hold their final values only after end(); destroying a pass that was not
//     ended drops its draws and leaves the attachments as they were.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/vec4.hpp>

#include "tessera/raster/bin.h"
#include "tessera/raster/quad.h"
#include "tessera/raster/state.h"
#include "tessera/raster/target.h"

namespace tessera {

namespace detail {
struct RecordedDraw;
}

class RenderPass {
 public:
  /// A pass on `fb`'s attachments (fb.pass is ignored). A clear value replaces what the
  /// attachment holds (as ColorTarget::clear and DepthTarget::clear would); nullopt keeps it.
  /// Throws std::invalid_argument as draw() does for a framebuffer it cannot draw to.
  explicit RenderPass(const Framebuffer& fb, std::optional<glm::vec4> clearColor = std::nullopt,
                      std::optional<float> clearDepth = std::nullopt);
  ~RenderPass();
  RenderPass(const RenderPass&) = delete;
  RenderPass& operator=(const RenderPass&) = delete;

  /// The framebuffer whose draws this pass records.
  const Framebuffer& framebuffer() const { return fb_; }
  /// Draws recorded and not yet done.
  size_t recordedDraws() const { return draws_.size(); }

  /// Does the recorded draws and writes the tiles back: the fragment-stage counts of all draws
  /// (each draw() returned its front end's). The pass can then record a new set of draws, in any
  /// convention, which start from what the attachments hold (the clear values apply to the first
  /// end() only). A functor's exception is rethrown here, with the draws dropped; the tiles that
  /// finished are written back, and the others are left as the attachments held them.
  DrawStats end();

  /// Keeps `object` alive until the pass ends: something a recorded draw's functor reads that
  /// its recorder would otherwise free when it returns (a texture made for that one draw, say).
  void keep(std::shared_ptr<const void> object) { kept_.push_back(std::move(object)); }

  /// Used by draw() (pipeline.h): takes a recorded draw. Throws std::invalid_argument for a draw
  /// on other attachments or in another convention than the pass's, before taking it.
  void record(std::unique_ptr<detail::RecordedDraw> draw);

 private:
  Framebuffer fb_;
  int32_t width_ = 0, height_ = 0;
  TileGrid grid_;
  std::optional<glm::vec4> clearColor_;
  std::optional<float> clearDepth_;
  std::vector<uint8_t> clearColorRow_;  // a tile row of clearColor_ in the format's bytes
  std::vector<float> clearDepthRow_;    // a tile row of clearDepth_
  bool stream_ = false;                 // write tiles back with non-temporal stores
  std::optional<Convention> convention_;
  std::vector<std::unique_ptr<detail::RecordedDraw>> draws_;
  std::vector<std::shared_ptr<const void>> kept_;
  std::vector<std::vector<uint32_t>> tileDraws_;  // per tile: the draws binned there, in order
};

}  // namespace tessera
