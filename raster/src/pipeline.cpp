#include "tessera/raster/pipeline.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace tessera::detail {

void framebufferExtent(const Framebuffer& fb, const char* who, int32_t& w, int32_t& h) {
  if (!fb.color && !fb.depth)
    throw std::invalid_argument(std::string(who) + ": the framebuffer has no attachment");
  w = fb.color ? fb.color->width() : fb.depth->width();
  h = fb.color ? fb.color->height() : fb.depth->height();
  if (fb.color && fb.depth && (fb.depth->width() != w || fb.depth->height() != h)) {
    throw std::invalid_argument(std::string(who) + ": colour target " + std::to_string(w) + "x" +
                                std::to_string(h) + " and depth target " +
                                std::to_string(fb.depth->width()) + "x" +
                                std::to_string(fb.depth->height()) + " differ in size");
  }
}

DrawPlan planDraw(const DrawCall& call, const Framebuffer& fb, uint32_t stride) {
  const PipelineState& st = call.state;
  int32_t w = 0, h = 0;
  framebufferExtent(fb, "draw", w, h);
  if (w <= 0 || h <= 0) throw std::invalid_argument("draw: empty target");
  const int s = st.raster.subPixelBits;
  if (s < 1 || s > 8) {
    throw std::invalid_argument("draw: subPixelBits must be 1..8, not " + std::to_string(s));
  }
  Viewport vp = st.viewport.value_or(Viewport{0, 0, float(w), float(h), 0.0f, 1.0f});
  if (!(std::isfinite(vp.x) && std::isfinite(vp.y) && vp.width > 0 && vp.height > 0 &&
        vp.width <= float(kMaxTargetSize) && vp.height <= float(kMaxTargetSize) &&
        std::isfinite(vp.minDepth) && std::isfinite(vp.maxDepth))) {
    throw std::invalid_argument("draw: invalid viewport");
  }
  if (std::fabs(vp.x) > float(kMaxTargetSize) || std::fabs(vp.y) > float(kMaxTargetSize)) {
    throw std::invalid_argument("draw: viewport origin outside +-16384");
  }

  DrawPlan plan;
  plan.scissored = st.scissor.has_value();
  // Pixels whose centres lie inside the viewport, the scissor and the target.
  PixelRect b;
  b.x0 = std::max(0, int32_t(std::ceil(vp.x - 0.5f)));
  b.y0 = std::max(0, int32_t(std::ceil(vp.y - 0.5f)));
  b.x1 = std::min(w - 1, int32_t(std::ceil(vp.x + vp.width - 0.5f)) - 1);
  b.y1 = std::min(h - 1, int32_t(std::ceil(vp.y + vp.height - 0.5f)) - 1);
  plan.viewportBounds = b;
  if (st.scissor) {
    // As glScissor and vkCmdSetScissor, a negative extent is an error; the offset may be any
    // int32 (GL allows negative ones), so the far edge is computed in 64 bits.
    const Rect& sc = *st.scissor;
    if (sc.width < 0 || sc.height < 0) {
      throw std::invalid_argument("draw: scissor " + std::to_string(sc.width) + "x" +
                                  std::to_string(sc.height) + " has a negative extent");
    }
    b.x0 = std::max(b.x0, sc.x);
    b.y0 = std::max(b.y0, sc.y);
    // (-1 at the least: below every x0, and still an int32 when the edge is under INT32_MIN.)
    b.x1 = int32_t(std::max<int64_t>(-1, std::min<int64_t>(b.x1, int64_t(sc.x) + sc.width - 1)));
    b.y1 = int32_t(std::max<int64_t>(-1, std::min<int64_t>(b.y1, int64_t(sc.y) + sc.height - 1)));
  }
  plan.bounds = b;

  plan.grid.originX = 0;
  plan.grid.originY = 0;
  plan.grid.tilesX = (w + kTileSize - 1) / kTileSize;
  plan.grid.tilesY = (h + kTileSize - 1) / kTileSize;

  TargetView& tv = plan.target;
  if (fb.color) {
    tv.color = fb.color->data();
    tv.colorPitch = fb.color->rowPitch();
    tv.colorBpp = bytesPerPixel(fb.color->format());
    tv.format = fb.color->format();
  }
  if (fb.depth) {
    tv.depth = fb.depth->data();
    tv.depthPitch = size_t(fb.depth->width());
  }
  tv.width = w;
  tv.height = h;
  tv.flipY = st.convention == Convention::gl;

  AssemblyParams& a = plan.assembly;
  a.convention = st.convention;
  a.viewport = vp;
  a.planes = makeClipPlanes(st.convention, vp, GuardBand::forSubPixelBits(s));
  a.provoking = st.raster.provokingVertex;
  a.setup.convention = st.convention;
  a.setup.cullMode = st.raster.cullMode;
  a.setup.frontFace = st.raster.frontFace;
  a.setup.subPixelBits = s;
  a.setup.bounds = b;
  a.interpolation.assign(stride, st.defaultInterpolation);
  for (size_t k = 0; k < st.interpolation.size() && k < stride; ++k)
    a.interpolation[k] = st.interpolation[k];

  ShadeState& sh = plan.shade;
  sh.depth = st.depth;
  sh.blend = st.blend;
  sh.minDepth = std::min(vp.minDepth, vp.maxDepth);
  sh.maxDepth = std::max(vp.minDepth, vp.maxDepth);
  sh.stride = stride;
  sh.noPerspective.assign(stride, 0);
  for (uint32_t k = 0; k < stride; ++k) {
    if (a.interpolation[k] == Interpolation::noperspective) {
      sh.noPerspective[k] = 1;
      sh.anyNoPerspective = true;
    }
  }
  return plan;
}

namespace {
struct ScratchPool {
  std::mutex m;
  std::vector<std::unique_ptr<DrawScratch>> free;
};
ScratchPool& scratchPool() {
  static ScratchPool pool;
  return pool;
}
}  // namespace

ScratchLease::ScratchLease() {
  ScratchPool& p = scratchPool();
  {
    std::lock_guard<std::mutex> lock(p.m);
    if (!p.free.empty()) {
      scratch_ = p.free.back().release();
      p.free.pop_back();
      return;
    }
  }
  scratch_ = new DrawScratch;
}

ScratchLease::~ScratchLease() {
  // A render pass of many draws holds a scratch per draw until it ends; the pool keeps enough of
  // them for the next frames' large draws and frees the rest.
  constexpr size_t kKept = 64;
  ScratchPool& p = scratchPool();
  std::unique_lock<std::mutex> lock(p.m);
  if (p.free.size() >= kKept) {
    lock.unlock();
    delete scratch_;
    return;
  }
  p.free.emplace_back(scratch_);
}

void assembleAndBin(const DrawPlan& plan, DrawScratch& scratch) {
  const VertexStageOutput& vertices = scratch.vertices;
  const uint32_t triangles = uint32_t(vertices.triangles.size() / 3);
  const size_t chunkCount = (size_t(triangles) + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
  if (scratch.chunks.size() < chunkCount) scratch.chunks.resize(chunkCount);
  scratch.chunkCount = plan.bounds.empty() ? 0 : chunkCount;
  SetupChunk* chunks = scratch.chunks.data();
  if (scratch.chunkCount == 0) return;
  classifyVertices(plan.assembly, vertices, scratch.referenced, scratch.clip);
  parallelFor(scratch.chunkCount, [&](size_t c) {
    uint32_t first = uint32_t(c) * kTrianglesPerChunk;
    uint32_t count = std::min(kTrianglesPerChunk, triangles - first);
    assembleChunk(plan.assembly, vertices, scratch.clip, first, count, plan.grid, chunks[c]);
  });
}

namespace {
// Whether triangle `tri`, clipped against the planes in `planeMask` and set up with `setup`, covers
// window pixel (x, y): the clipTriangle, toWindow and setupTriangle that assembleChunk runs.
bool coversPixel(const AssemblyParams& a, const VertexStageOutput& v, uint32_t tri,
                 uint32_t planeMask, SetupParams setup, int32_t x, int32_t y, bool& frontFacing) {
  setup.bounds = PixelRect{x, y, x, y};
  ClipVertex c[3];
  for (int k = 0; k < 3; ++k) {
    c[k].position = v.position[v.triangles[size_t(tri) * 3 + size_t(k)]];
    c[k].varyings = nullptr;
  }
  ClipVertex poly[kMaxClippedVertices];
  float scratch[1];
  int n = 3;
  if (planeMask) {
    n = clipTriangle(c, a.planes, planeMask, 0, poly, scratch);
  } else {
    for (int k = 0; k < 3; ++k) poly[k] = c[k];
  }
  for (int k = 1; k + 1 < n; ++k) {
    WindowVertex w[3];
    const ClipVertex* f[3] = {&poly[0], &poly[k], &poly[k + 1]};
    for (int i = 0; i < 3; ++i) {
      const glm::vec4& p = f[i]->position;
      w[i] = toWindow(p.x, p.y, p.z, p.w, a.convention, a.viewport);
    }
    TriangleSetup t;
    if (setupTriangle(setup, w, t) && covers(t, x, y)) {
      frontFacing = t.frontFacing;
      return true;
    }
  }
  return false;
}
}  // namespace

void traceMissedPrimitives(const DrawPlan& plan, const DrawScratch& scratch, int32_t x, int32_t y,
                           uint32_t drawIndex, std::vector<PrimitiveRecord>& out,
                           uint32_t& sequence) {
  const AssemblyParams& a = plan.assembly;
  const VertexStageOutput& v = scratch.vertices;
  if (x < 0 || y < 0 || x >= plan.target.width || y >= plan.target.height) return;
  // The footprint: clipped only where w would reach zero (and at the guard band, far from any
  // pixel), never culled, never scissored.
  const uint32_t footprintPlanes = ((1u << ClipPlanes::kCount) - 1u) & ~0x3u;
  SetupParams open = a.setup;
  open.cullMode = CullMode::none;
  const auto inside = [](const PixelRect& r, int32_t px, int32_t py) {
    return px >= r.x0 && px <= r.x1 && py >= r.y0 && py <= r.y1;
  };
  const uint32_t triangles = uint32_t(v.triangles.size() / 3);
  for (uint32_t tri = 0; tri < triangles; ++tri) {
    const uint32_t* idx = &v.triangles[size_t(tri) * 3];
    uint32_t orCode = 0;
    bool finiteAll = true;
    for (int k = 0; k < 3; ++k) {
      const glm::vec4& p = v.position[idx[k]];
      finiteAll = finiteAll && std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) &&
                  std::isfinite(p.w);
      if (finiteAll) orCode |= a.planes.outcode(p);
    }
    if (!finiteAll) continue;  // no footprint to speak of (counted in DrawStats::dropped)
    bool facing = true;
    if (!coversPixel(a, v, tri, footprintPlanes & orCode, open, x, y, facing)) continue;
    // As the pipeline does it: clipped against the planes it crosses, culled, in the bounds.
    bool drawnFacing = true;
    const bool drawn =
        inside(plan.bounds, x, y) && coversPixel(a, v, tri, orCode, a.setup, x, y, drawnFacing);
    if (drawn) continue;  // its fragment is in the history
    PrimitiveRecord r;
    r.drawIndex = drawIndex;
    r.primitiveId = v.primitiveId.empty() ? tri : v.primitiveId[tri];
    r.frontFacing = facing;
    bool clippedFacing = true;
    if (!coversPixel(a, v, tri, orCode, open, x, y, clippedFacing)) {
      r.reason = PrimitiveRecord::Reason::clipped;
    } else if (!coversPixel(a, v, tri, orCode, a.setup, x, y, clippedFacing)) {
      r.reason = facing ? PrimitiveRecord::Reason::culledFrontFacing
                        : PrimitiveRecord::Reason::culledBackFacing;
    } else if (!inside(plan.viewportBounds, x, y)) {
      r.reason = PrimitiveRecord::Reason::outsideViewport;
    } else {
      r.reason = PrimitiveRecord::Reason::scissored;
    }
    r.sequence = sequence++;
    out.push_back(r);
  }
}

}  // namespace tessera::detail
