// libFuzzer target: triangle setup and clipping through tessera::draw (docs/fuzzing.md).
//
// Each input is decoded (FuzzedDataProvider) into one draw: a target of 1..70 x 1..70 pixels in
// any colour format, with or without depth, any convention, topology, index type, cull mode, front
// face, provoking vertex, subPixelBits (also invalid ones), depth and blend state, viewport and
// scissor (any floats / ints), and clip-space positions that are mostly small but often NaN, Inf,
// denormal, huge (|w| ~ 1e34, FLT_MAX) or raw bits. The draw runs twice, once with the SIMD lanes
// and hidden-surface removal and once with the scalar lanes and in-order shading (or the other
// way round), and aborts (a libFuzzer crash) when:
//   - the draw throws anything but std::invalid_argument, or throws it for a valid call, or does
//     not throw it for an invalid one (no attachment, sizes that differ, subPixelBits outside 1..8,
//     a non-finite or empty viewport, an index past the vertex count);
//   - a throwing draw wrote anything;
//   - a pixel (colour or depth) outside the viewport & scissor & target rectangle changed;
//   - without blending, two written colour pixels differ (the fragment colour is constant);
//   - the two runs differ in any byte (tessera promises the same bytes either way).
// The input's last bytes may add a tessellation stage (tessellation.h): adaptive, uniform or gpu
// with fuzzed targets and levels (NaN and infinities too), small depths and caps; the same
// invariants hold, and the stage must neither throw for a valid call nor read out of bounds.
// ASan and UBSan (the build's -fsanitize=address,undefined) catch the rest.
#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tessera/raster/pipeline.h"
#include "tessera/raster/threading.h"

using namespace tessera;

namespace {

template <class T>
struct Varyings {
  glm::vec<2, T> uv;
};

struct VertexShader {
  const glm::vec4* positions;
  Varyings<float> operator()(uint32_t i, glm::vec4& pos) const {
    pos = positions[i];
    return {glm::vec2(float(i) * 0.5f, 1.0f - float(i))};
  }
};

// The same constant colour; the second declares side effects, which turns off hidden-surface
// removal, so the two runs go through both tile paths.
struct ConstantColor {
  template <class T>
  void operator()(const Varyings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(0.25f), T(0.5f), T(0.75f), T(1.0f));
  }
};
struct ConstantColorInOrder : ConstantColor {
  static constexpr bool sideEffects = true;
};

[[noreturn]] void violation(const std::string& what) {
  std::fprintf(stderr, "fuzz_raster: INVARIANT VIOLATED: %s\n", what.c_str());
  std::fflush(stderr);
  __builtin_trap();
}

// Values that matter to clipping and setup; the rest of the byte range gives small multiples
// of `step` around 0 (viewports and positions near the target) and raw bits.
float fuzzFloat(FuzzedDataProvider& in, float step, int offset) {
  static const float kSpecial[] = {
      std::numeric_limits<float>::quiet_NaN(),
      -std::numeric_limits<float>::quiet_NaN(),
      std::numeric_limits<float>::infinity(),
      -std::numeric_limits<float>::infinity(),
      0.0f,
      -0.0f,
      std::numeric_limits<float>::min(),
      std::numeric_limits<float>::denorm_min(),
      -std::numeric_limits<float>::denorm_min(),
      std::numeric_limits<float>::max(),
      -std::numeric_limits<float>::max(),
      1e34f,
      -1e34f,
      1e30f,
      1e20f,
      1e10f,
      1e5f,
      16384.0f,
      16384.5f,
      16385.0f,
      -16384.0f,
      31744.0f,  // the guard band for 8 sub-pixel bits
      32768.0f,
      1e-5f,  // kMinW
      9.99e-6f,
      1e-10f,
      1e-30f,
      0.5f,
      -0.5f,
      0.49999997f,
      1.0f,
      -1.0f,
      1.00000012f,
      0.99999994f,
      2.0f,
      70.0f,
      3.4e38f,
      1e-38f,
      8388608.0f,  // 2^23: float spacing 1 from here
      -8388609.0f,
      4194304.5f,
  };
  constexpr unsigned kCount = sizeof(kSpecial) / sizeof(kSpecial[0]);
  const uint8_t tag = in.ConsumeIntegral<uint8_t>();
  if (tag < 0xC0) return float(int(tag) - offset) * step;
  if (tag < 0xC0 + kCount) return kSpecial[tag - 0xC0];
  return std::bit_cast<float>(in.ConsumeIntegral<uint32_t>());
}

int32_t fuzzInt(FuzzedDataProvider& in) {
  const uint8_t tag = in.ConsumeIntegral<uint8_t>();
  if (tag < 0xF0) return int32_t(tag) - 40;  // -40..199: around a 70-pixel target
  switch (tag) {
    case 0xF0:
      return std::numeric_limits<int32_t>::max();
    case 0xF1:
      return std::numeric_limits<int32_t>::min();
    case 0xF2:
      return std::numeric_limits<int32_t>::max() - 1;
    case 0xF3:
      return 1 << 30;
    default:
      return in.ConsumeIntegral<int32_t>();
  }
}

// The rectangle a draw may write, in window coordinates of the convention, computed per pixel
// rather than as planDraw does it: pixel centres (x + 1/2) inside the viewport's [x, x + width),
// whose far edge is the float sum x + width; inside the scissor's [x, x + width) in 64-bit
// arithmetic; inside the target.
struct Allowed {
  Viewport vp;
  std::optional<Rect> scissor;
  bool inside(int32_t x, int32_t y) const {
    const double cx = double(x) + 0.5, cy = double(y) + 0.5;
    const float xEnd = vp.x + vp.width, yEnd = vp.y + vp.height;
    if (!(cx >= double(vp.x) && cx < double(xEnd) && cy >= double(vp.y) && cy < double(yEnd)))
      return false;
    if (scissor) {
      const int64_t sx = scissor->x, sy = scissor->y;
      if (!(x >= sx && x < sx + int64_t(scissor->width) && y >= sy &&
            y < sy + int64_t(scissor->height)))
        return false;
    }
    return true;
  }
};

struct Targets {
  std::optional<ColorTarget> color;
  std::optional<DepthTarget> depth;
  Framebuffer fb() { return {color ? &*color : nullptr, depth ? &*depth : nullptr}; }
};

constexpr uint8_t kColorSentinel = 0xA5;

struct Outcome {
  bool threw = false;
  std::string message;
  DrawStats stats;
};

// The tessellation stage a draw runs with (none: mode 0).
struct FuzzTessellation {
  int mode = 0;  // 0 none, 1 adaptive, 2 uniform, 3 gpu
  Tessellation<ScreenSpaceEdgeFactor> screen;
  Tessellation<ConstantEdgeFactor> constant;
};

template <class FS>
Outcome runDraw(const DrawCall& call, Targets& t, const VertexShader& vs, bool simd,
                const FuzzTessellation& tess) {
  setSimdEnabled(simd);
  Outcome o;
  try {
    if (tess.mode == 0)
      o.stats = draw(call, t.fb(), vs, FS{});
    else if (tess.mode == 3)
      o.stats = draw(call, t.fb(), vs, FS{}, tess.constant);
    else
      o.stats = draw(call, t.fb(), vs, FS{}, tess.screen);
  } catch (const std::invalid_argument& e) {
    o.threw = true;
    o.message = e.what();
  } catch (const std::exception& e) {
    violation(std::string("draw threw an exception other than std::invalid_argument: ") + e.what());
  } catch (...) {
    violation("draw threw a non-std exception");
  }
  return o;
}

// TESSERA_FUZZ_VERBOSE=1: what an input decodes to, for reading a reproducer.
const bool gVerbose = std::getenv("TESSERA_FUZZ_VERBOSE") != nullptr;

void describe(int32_t w, int32_t h, Format format, bool hasColor, bool hasDepth,
              bool depthSizeDiffers, float depthClear, const DrawCall& call,
              const std::vector<glm::vec4>& positions, const std::vector<uint32_t>& indices) {
  const PipelineState& st = call.state;
  std::fprintf(stderr,
               "target %dx%d %s colour %d depth %d%s (clear %g); %s topology %d cull %d "
               "frontFace %d provoking %d subPixelBits %d depth test %d write %d op %d blend %d\n",
               w, h, formatName(format), hasColor, hasDepth,
               depthSizeDiffers ? " (size differs)" : "", double(depthClear),
               st.convention == Convention::gl ? "gl" : "vulkan", int(st.topology),
               int(st.raster.cullMode), int(st.raster.frontFace), int(st.raster.provokingVertex),
               st.raster.subPixelBits, st.depth.testEnable, st.depth.writeEnable,
               int(st.depth.compareOp), st.blend.enable);
  if (st.viewport) {
    const Viewport& v = *st.viewport;
    std::fprintf(stderr, "viewport %.9g %.9g %.9g %.9g depth %.9g..%.9g\n", double(v.x),
                 double(v.y), double(v.width), double(v.height), double(v.minDepth),
                 double(v.maxDepth));
  }
  if (st.scissor)
    std::fprintf(stderr, "scissor %d %d %d %d\n", st.scissor->x, st.scissor->y, st.scissor->width,
                 st.scissor->height);
  for (size_t i = 0; i < positions.size(); ++i)
    std::fprintf(stderr, "v%zu (%.9g, %.9g, %.9g, %.9g)\n", i, double(positions[i].x),
                 double(positions[i].y), double(positions[i].z), double(positions[i].w));
  std::fprintf(stderr, "index type %d:", int(call.indexType));
  for (uint32_t v : indices) std::fprintf(stderr, " %u", v);
  std::fprintf(stderr, "\n");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  setThreadCount(1);  // speed, and one stack to read in a report
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);

  // --- targets
  const int32_t w = in.ConsumeIntegralInRange<int32_t>(1, 70);
  const int32_t h = in.ConsumeIntegralInRange<int32_t>(1, 70);
  // The renderable formats, in the order the corpus was made with.
  static const Format kTargetFormats[] = {Format::rgba8Unorm, Format::rgba8Srgb,
                                          Format::rgba16Float, Format::rgba32Float};
  const Format format = kTargetFormats[in.ConsumeIntegralInRange<int>(0, 3)];
  const uint8_t attach = in.ConsumeIntegral<uint8_t>();
  const bool hasColor = (attach & 3) != 0;                   // 3 in 4
  const bool hasDepth = (attach & 12) != 0;                  // 3 in 4
  const bool depthSizeDiffers = hasColor && attach >= 0xF8;  // rare: must throw
  float depthClear;
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      depthClear = 1.0f;
      break;
    case 1:
      depthClear = 0.0f;
      break;
    case 2:
      depthClear = 0.5f;
      break;
    default:
      depthClear = fuzzFloat(in, 1.0f / 64, 32);
      break;
  }

  // --- state
  DrawCall call;
  PipelineState& st = call.state;
  st.convention = in.ConsumeBool() ? Convention::gl : Convention::vulkan;
  st.topology = Topology(in.ConsumeIntegralInRange<int>(0, 2));
  st.raster.cullMode = CullMode(in.ConsumeIntegralInRange<int>(0, 2));
  st.raster.frontFace = in.ConsumeBool() ? FrontFace::clockwise : FrontFace::counterClockwise;
  st.raster.provokingVertex = in.ConsumeBool() ? ProvokingVertex::last : ProvokingVertex::first;
  {
    // Mostly 1..8, sometimes just outside.
    const uint8_t s = in.ConsumeIntegral<uint8_t>();
    st.raster.subPixelBits = s < 0xF0 ? 1 + s % 8 : int(s & 0xF) - 4;
  }
  st.depth.testEnable = in.ConsumeBool();
  st.depth.writeEnable = in.ConsumeBool();
  st.depth.compareOp = CompareOp(in.ConsumeIntegralInRange<int>(0, 7));
  if (in.ConsumeIntegralInRange<int>(0, 3) == 0) {
    BlendState& b = st.blend;
    b.enable = true;
    b.srcColorFactor = BlendFactor(in.ConsumeIntegralInRange<int>(0, 14));
    b.dstColorFactor = BlendFactor(in.ConsumeIntegralInRange<int>(0, 14));
    b.colorOp = BlendOp(in.ConsumeIntegralInRange<int>(0, 4));
    b.srcAlphaFactor = BlendFactor(in.ConsumeIntegralInRange<int>(0, 14));
    b.dstAlphaFactor = BlendFactor(in.ConsumeIntegralInRange<int>(0, 14));
    b.alphaOp = BlendOp(in.ConsumeIntegralInRange<int>(0, 4));
    b.constant = glm::vec4(fuzzFloat(in, 1.0f / 64, 32));
    b.writeMask = in.ConsumeIntegralInRange<uint8_t>(0, 15);
  }
  st.defaultInterpolation = Interpolation(in.ConsumeIntegralInRange<int>(0, 2));
  if (in.ConsumeBool()) {
    st.interpolation = {Interpolation(in.ConsumeIntegralInRange<int>(0, 2)),
                        Interpolation(in.ConsumeIntegralInRange<int>(0, 2))};
  }
  if (in.ConsumeBool()) {
    Viewport vp;
    vp.x = fuzzFloat(in, 0.5f, 48);  // -24..71.5
    vp.y = fuzzFloat(in, 0.5f, 48);
    vp.width = fuzzFloat(in, 0.5f, 16);  // -8..87.5
    vp.height = fuzzFloat(in, 0.5f, 16);
    vp.minDepth = fuzzFloat(in, 1.0f / 64, 32);
    vp.maxDepth = fuzzFloat(in, 1.0f / 64, 32);
    st.viewport = vp;
  }
  if (in.ConsumeBool()) {
    Rect r;
    r.x = fuzzInt(in);
    r.y = fuzzInt(in);
    r.width = fuzzInt(in);
    r.height = fuzzInt(in);
    st.scissor = r;
  }

  // --- geometry
  const uint32_t vertexCount = in.ConsumeIntegralInRange<uint32_t>(0, 48);
  std::vector<glm::vec4> positions(vertexCount);
  for (glm::vec4& p : positions) {
    // Clip coordinates in -6..6 by 1/16 (w too: behind the eye, zero), or special.
    for (int k = 0; k < 4; ++k) p[k] = fuzzFloat(in, 1.0f / 16, 96);
  }
  call.vertexCount = vertexCount;
  call.indexType = IndexType(in.ConsumeIntegralInRange<int>(0, 3));
  std::vector<uint32_t> indices;  // as values; stored below in the index type's width
  if (call.indexType != IndexType::none) {
    const uint32_t n = in.ConsumeIntegralInRange<uint32_t>(0, 96);
    for (uint32_t i = 0; i < n; ++i) {
      // Mostly valid; sometimes any value of the type's width.
      const uint8_t t = in.ConsumeIntegral<uint8_t>();
      uint32_t v = t < 0xFC && vertexCount ? t % vertexCount : in.ConsumeIntegral<uint32_t>();
      if (call.indexType == IndexType::u8) v &= 0xFF;
      if (call.indexType == IndexType::u16) v &= 0xFFFF;
      indices.push_back(v);
    }
  }
  std::vector<uint8_t> index8(indices.begin(), indices.end());
  std::vector<uint16_t> index16(indices.begin(), indices.end());
  switch (call.indexType) {
    case IndexType::u8:
      call.indices = index8.data();
      break;
    case IndexType::u16:
      call.indices = index16.data();
      break;
    case IndexType::u32:
      call.indices = indices.data();
      break;
    default:
      break;
  }
  call.indexCount = uint32_t(indices.size());
  const bool simdFirst = in.ConsumeBool();
  // Last, so that inputs made before the stage existed still decode as they did (no stage).
  FuzzTessellation tess;
  tess.mode = in.ConsumeIntegralInRange<int>(0, 3);
  if (tess.mode) {
    TessellationState ts;
    ts.tessellator = tess.mode == 1   ? Tessellator::adaptive
                     : tess.mode == 2 ? Tessellator::uniform
                                      : Tessellator::gpu;
    ts.maxDepth = in.ConsumeIntegralInRange<int>(0, 5);
    ts.uniformDepth = in.ConsumeIntegralInRange<int>(0, 4);
    ts.maxTriangles = in.ConsumeIntegralInRange<size_t>(0, 20000);
    ts.spacing = TessSpacing(in.ConsumeIntegralInRange<int>(0, 2));
    ts.innerLevel = fuzzFloat(in, 0.25f, 8);
    tess.screen.state = tess.constant.state = ts;
    tess.screen.edgeFactor.targetPixels = fuzzFloat(in, 0.5f, 0);
    tess.constant.edgeFactor.level = fuzzFloat(in, 0.25f, 8);
    if (gVerbose)
      std::fprintf(stderr, "tessellation mode %d depth %d/%d cap %zu target %g level %g inner %g\n",
                   tess.mode, ts.maxDepth, ts.uniformDepth, ts.maxTriangles,
                   double(tess.screen.edgeFactor.targetPixels),
                   double(tess.constant.edgeFactor.level), double(ts.innerLevel));
  }
  if (gVerbose)
    describe(w, h, format, hasColor, hasDepth, depthSizeDiffers, depthClear, call, positions,
             indices);

  // --- what the call must do
  bool mustThrow = !hasColor && !hasDepth;
  bool mayThrow = false;
  if (depthSizeDiffers && hasDepth) mustThrow = true;
  if (st.raster.subPixelBits < 1 || st.raster.subPixelBits > 8) mustThrow = true;
  const Viewport vp = st.viewport.value_or(Viewport{0, 0, float(w), float(h), 0, 1});
  if (!(std::isfinite(vp.x) && std::isfinite(vp.y) && std::isfinite(vp.width) &&
        std::isfinite(vp.height) && vp.width > 0 && vp.height > 0 && std::isfinite(vp.minDepth) &&
        std::isfinite(vp.maxDepth)))
    mustThrow = true;
  // Beyond Vulkan's limits (16384): refusing is allowed, and accepting too.
  if (std::fabs(vp.x) > 16384 || std::fabs(vp.y) > 16384 || vp.width > 16384 || vp.height > 16384)
    mayThrow = true;
  if (st.scissor) {
    // Vulkan forbids negative offsets and an offset + extent that overflows int32: refusing such
    // a scissor is allowed; accepting it means clipping to it as the 64-bit sum says.
    const Rect& r = *st.scissor;
    if (r.x < 0 || r.y < 0 || r.width < 0 || r.height < 0 ||
        int64_t(r.x) + r.width > std::numeric_limits<int32_t>::max() ||
        int64_t(r.y) + r.height > std::numeric_limits<int32_t>::max())
      mayThrow = true;
  }
  {
    // Only indices that triangles use are checked (the tail of a list is not drawn).
    const uint32_t count = call.indexType == IndexType::none ? vertexCount : call.indexCount;
    uint32_t used = 0;
    if (st.topology == Topology::triangleList)
      used = count / 3 * 3;
    else if (count >= 3)
      used = count;
    for (uint32_t i = 0; i < used && call.indexType != IndexType::none; ++i)
      if (indices[i] >= vertexCount) mustThrow = true;
  }

  // --- the two runs
  auto makeTargets = [&] {
    Targets t;
    if (hasColor) {
      t.color.emplace(w, h, format);
      std::memset(t.color->data(), kColorSentinel, t.color->sizeBytes());
    }
    if (hasDepth) {
      t.depth.emplace(depthSizeDiffers ? w + 1 : w, h);
      std::fill(t.depth->data(), t.depth->data() + size_t(t.depth->width()) * size_t(h),
                depthClear);
    }
    return t;
  };
  const VertexShader vs{positions.data()};
  Targets a = makeTargets(), b = makeTargets();
  const Outcome oa = simdFirst ? runDraw<ConstantColor>(call, a, vs, true, tess)
                               : runDraw<ConstantColorInOrder>(call, a, vs, false, tess);
  const Outcome ob = simdFirst ? runDraw<ConstantColorInOrder>(call, b, vs, false, tess)
                               : runDraw<ConstantColor>(call, b, vs, true, tess);
  setSimdEnabled(true);
  if (gVerbose) {
    const DrawStats& d = oa.stats;
    std::fprintf(
        stderr, "%s: %llu triangles, %llu clipped, %llu dropped, %llu set up, %llu written\n",
        oa.threw ? ("threw: " + oa.message).c_str() : "drawn", (unsigned long long)d.triangles,
        (unsigned long long)d.clipped, (unsigned long long)d.dropped,
        (unsigned long long)d.setupTriangles, (unsigned long long)d.written);
  }

  if (oa.threw != ob.threw)
    violation("one run threw and the other did not: " + oa.message + ob.message);
  if (mustThrow && !oa.threw) violation("an invalid draw did not throw std::invalid_argument");
  if (oa.threw && !mustThrow && !mayThrow)
    violation("a valid draw threw std::invalid_argument: " + oa.message);

  const Allowed allowed{vp, st.scissor};
  const bool gl = st.convention == Convention::gl;
  const size_t bpp = bytesPerPixel(format);
  const uint8_t* firstWritten = nullptr;
  uint32_t depthClearBits = std::bit_cast<uint32_t>(depthClear);
  for (int32_t y = 0; y < h; ++y) {
    const int32_t wy = gl ? h - 1 - y : y;  // row 0 is the top of the picture in both
    for (int32_t x = 0; x < w; ++x) {
      const bool may = !oa.threw && allowed.inside(x, wy);
      auto where = [&] {
        char s[96];
        std::snprintf(s, sizeof s, "pixel (%d, %d) of %dx%d (window y %d)", x, y, w, h, wy);
        return std::string(s);
      };
      if (hasColor) {
        const uint8_t* p = a.color->row(y) + size_t(x) * bpp;
        const bool written = std::any_of(p, p + bpp, [](uint8_t c) { return c != kColorSentinel; });
        if (written && !may)
          violation(std::string("colour written outside the viewport/scissor: ") + where());
        if (written && !st.blend.enable) {
          if (!firstWritten) firstWritten = p;
          if (std::memcmp(p, firstWritten, bpp) != 0)
            violation(std::string("written colour is not the fragment colour: ") + where());
        }
        if (std::memcmp(p, b.color->row(y) + size_t(x) * bpp, bpp) != 0)
          violation(std::string("SIMD/HSR and scalar/in-order runs differ in colour: ") + where());
      }
      if (hasDepth && !depthSizeDiffers) {
        const uint32_t da = std::bit_cast<uint32_t>(a.depth->read(x, y));
        if (da != depthClearBits && !may)
          violation(std::string("depth written outside the viewport/scissor: ") + where());
        if (da != std::bit_cast<uint32_t>(b.depth->read(x, y)))
          violation(std::string("SIMD/HSR and scalar/in-order runs differ in depth: ") + where());
      }
    }
  }
  return 0;
}
