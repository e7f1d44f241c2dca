#include "tessera/raster/render_pass.h"

#include <emmintrin.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/threading.h"

namespace tessera {

namespace {

// A tile's own attachments, window rows of kTileSize pixels (one per thread, reused).
struct TileBuffers {
  std::vector<uint8_t> color = std::vector<uint8_t>(size_t(kTileSize) * kTileSize * 16);
  std::vector<float> depth = std::vector<float>(size_t(kTileSize) * kTileSize);
};

// Writes a tile's row back to an attachment. A large attachment is written with non-temporal
// stores: its lines are not in the cache (the whole frame passed through it since they were last
// touched), and ordinary stores would first read each line from memory only to overwrite all of
// it. A small one stays in the cache for whoever reads it next (a texture rendered to, say).
void writeRow(uint8_t* dst, const uint8_t* src, size_t bytes, bool stream) {
  if (stream && (reinterpret_cast<uintptr_t>(dst) & 15u) == 0 && bytes % 16 == 0) {
    for (size_t i = 0; i < bytes; i += 16)
      _mm_stream_si128(reinterpret_cast<__m128i*>(dst + i),
                       _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + i)));
  } else if (stream && (reinterpret_cast<uintptr_t>(dst) & 3u) == 0 && bytes % 4 == 0) {
    for (size_t i = 0; i < bytes; i += 4) {
      int v;
      std::memcpy(&v, src + i, 4);
      _mm_stream_si32(reinterpret_cast<int*>(dst + i), v);
    }
  } else {
    std::memcpy(dst, src, bytes);
  }
}

// Attachments larger than this are written back with non-temporal stores (about a last-level
// cache's worth).
constexpr size_t kStreamBytes = size_t(4) << 20;

}  // namespace

RenderPass::RenderPass(const Framebuffer& fb, std::optional<glm::vec4> clearColor,
                       std::optional<float> clearDepth)
    : fb_{fb.color, fb.depth, this}, clearColor_(clearColor), clearDepth_(clearDepth) {
  detail::framebufferExtent(fb, "render pass", width_, height_);  // as a draw checks it
  grid_.tilesX = (width_ + kTileSize - 1) / kTileSize;
  grid_.tilesY = (height_ + kTileSize - 1) / kTileSize;
  tileDraws_.resize(size_t(grid_.count()));
  if (fb.color && clearColor_) {
    // The bytes ColorTarget::clear writes (the format's conversion, sRGB encoding included).
    ColorTarget one(1, 1, fb.color->format());
    one.clear(*clearColor_);
    const size_t bpp = bytesPerPixel(one.format());
    clearColorRow_.resize(size_t(kTileSize) * bpp);
    for (int32_t x = 0; x < kTileSize; ++x)
      std::memcpy(clearColorRow_.data() + size_t(x) * bpp, one.data(), bpp);
  }
  if (fb.depth && clearDepth_) clearDepthRow_.assign(size_t(kTileSize), *clearDepth_);
  const size_t bytes = (fb.color ? fb.color->rowPitch() : 0) * size_t(height_) +
                       (fb.depth ? size_t(width_) * size_t(height_) * sizeof(float) : 0);
  stream_ = bytes > kStreamBytes;
}

RenderPass::~RenderPass() = default;

void RenderPass::record(std::unique_ptr<detail::RecordedDraw> draw) {
  const detail::TargetView& tv = draw->plan.target;
  const bool sameColor = fb_.color ? tv.color == fb_.color->data() : tv.color == nullptr;
  const bool sameDepth = fb_.depth ? tv.depth == fb_.depth->data() : tv.depth == nullptr;
  if (!sameColor || !sameDepth)
    throw std::invalid_argument("render pass: a draw on other attachments than the pass's");
  const Convention convention = draw->plan.assembly.convention;
  if (convention_ && *convention_ != convention)
    throw std::invalid_argument(
        "render pass: a draw in the other convention (GL and Vulkan window rows differ; one "
        "convention per pass)");
  convention_ = convention;
  // The tiles it binned something to.
  const detail::DrawScratch& scratch = **draw->scratch;
  const uint32_t index = uint32_t(draws_.size());
  for (size_t tile = 0; tile < tileDraws_.size(); ++tile) {
    for (size_t c = 0; c < scratch.chunkCount; ++c) {
      if (scratch.chunks[c].binOffset[tile] != scratch.chunks[c].binOffset[tile + 1]) {
        tileDraws_[tile].push_back(index);
        break;
      }
    }
  }
  draws_.push_back(std::move(draw));
}

DrawStats RenderPass::end() {
  struct Reset {  // the pass is empty afterwards, whether the tiles finished or threw
    RenderPass& p;
    ~Reset() {
      p.draws_.clear();
      p.kept_.clear();
      for (std::vector<uint32_t>& d : p.tileDraws_) d.clear();
      p.clearColor_.reset();
      p.clearDepth_.reset();
      p.convention_.reset();
    }
  } reset{*this};
  const bool flipY = convention_ == Convention::gl;
  const size_t bpp = fb_.color ? bytesPerPixel(fb_.color->format()) : 0;
  std::vector<DrawStats> tileStats(tileDraws_.size());
  parallelFor(tileDraws_.size(), [&](size_t tile) {
    const int32_t ox = int32_t(tile % size_t(grid_.tilesX)) * kTileSize;
    const int32_t oy = int32_t(tile / size_t(grid_.tilesX)) * kTileSize;
    const int32_t w = std::min(kTileSize, width_ - ox), h = std::min(kTileSize, height_ - oy);
    auto pictureRow = [&](int32_t y) { return flipY ? height_ - 1 - y : y; };
    // Writes the tile's rows back, from the tile buffers or (a tile with no draws) the clear rows.
    auto writeBack = [&](const uint8_t* color, size_t colorPitch, const float* depth,
                         size_t depthPitch) {
      for (int32_t y = 0; y < h; ++y) {
        if (color)
          writeRow(fb_.color->row(pictureRow(oy + y)) + size_t(ox) * bpp,
                   color + size_t(y) * colorPitch, size_t(w) * bpp, stream_);
        if (depth)
          writeRow(reinterpret_cast<uint8_t*>(fb_.depth->row(pictureRow(oy + y)) + ox),
                   reinterpret_cast<const uint8_t*>(depth + size_t(y) * depthPitch),
                   size_t(w) * sizeof(float), stream_);
      }
      if (stream_) _mm_sfence();  // the stores are seen before the pass's end is
    };
    const std::vector<uint32_t>& draws = tileDraws_[tile];
    const bool clearsColor = fb_.color && clearColor_, clearsDepth = fb_.depth && clearDepth_;
    if (draws.empty()) {  // nothing drawn here: only the clears
      writeBack(clearsColor ? clearColorRow_.data() : nullptr, 0,
                clearsDepth ? clearDepthRow_.data() : nullptr, 0);
      return;
    }
    thread_local TileBuffers local;
    const size_t colorPitch = size_t(kTileSize) * bpp;
    for (int32_t y = 0; y < h; ++y) {
      if (fb_.color) {
        uint8_t* dst = local.color.data() + size_t(y) * colorPitch;
        const uint8_t* src = clearsColor ? clearColorRow_.data()
                                         : fb_.color->row(pictureRow(oy + y)) + size_t(ox) * bpp;
        std::memcpy(dst, src, size_t(w) * bpp);
      }
      if (fb_.depth) {
        float* dst = local.depth.data() + size_t(y) * kTileSize;
        const float* src =
            clearsDepth ? clearDepthRow_.data() : fb_.depth->row(pictureRow(oy + y)) + ox;
        std::memcpy(dst, src, size_t(w) * sizeof(float));
      }
    }
    for (uint32_t d : draws) {
      const detail::RecordedDraw& draw = *draws_[d];
      detail::TargetView tv = draw.plan.target;
      if (tv.color) {
        tv.color = local.color.data();
        tv.colorPitch = colorPitch;
      }
      if (tv.depth) {
        tv.depth = local.depth.data();
        tv.depthPitch = size_t(kTileSize);
      }
      tv.flipY = false;
      tv.originX = ox;
      tv.originY = oy;
      draw.runTile(tile, tv, tileStats[tile]);
    }
    writeBack(fb_.color ? local.color.data() : nullptr, colorPitch,
              fb_.depth ? local.depth.data() : nullptr, size_t(kTileSize));
  });
  DrawStats total;
  for (const DrawStats& s : tileStats) total += s;  // tile order: deterministic
  return total;
}

}  // namespace tessera
