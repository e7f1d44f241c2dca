// The scheduler's contract (threading.h): re-entrant, nestable draws with the bytes of serial
// ones, every item run exactly once, and the caller's floating-point state left as it was. Runs
// with oneTBB in the default build and with the std::thread pool under ThreadSanitizer in CI.
#include <gtest/gtest.h>
#include <xmmintrin.h>

#include <atomic>
#include <random>
#include <thread>

#include "shaders.h"

using namespace tessera;
using namespace tessera::test;

namespace {

// Scene `i`: overlapping perspective triangles; odd scenes opaque with a depth test (the
// hidden-surface-removal path), even ones alpha-blended (submission order).
std::vector<TestVertex> sceneVertices(int i) {
  std::mt19937 rng(uint32_t(1000 + i));
  std::uniform_real_distribution<float> u(-1.2f, 1.2f), wv(0.3f, 3.0f), c(0.0f, 1.0f);
  std::vector<TestVertex> v;
  for (int t = 0; t < 600; ++t) {
    glm::vec2 centre(u(rng), u(rng));
    for (int k = 0; k < 3; ++k) {
      float w = wv(rng);
      glm::vec2 p = centre + 0.3f * glm::vec2(u(rng), u(rng));
      v.push_back({glm::vec4(p * w, c(rng) * w, w), glm::vec4(c(rng), c(rng), c(rng), 0.6f)});
    }
  }
  return v;
}

// A cleared colour and depth target of several tiles, partial at the edges; bytes() is both.
struct Targets {
  ColorTarget color{150, 130, Format::rgba8Unorm};
  DepthTarget depth{150, 130};
  Targets() {
    color.clear(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    depth.clear(1.0f);
  }
  std::vector<uint8_t> bytes() const {
    std::vector<uint8_t> b(color.data(), color.data() + color.sizeBytes());
    const uint8_t* d = reinterpret_cast<const uint8_t*>(depth.data());
    b.insert(b.end(), d, d + size_t(depth.width()) * size_t(depth.height()) * sizeof(float));
    return b;
  }
};

std::vector<uint8_t> drawScene(int i, const std::vector<TestVertex>& v) {
  PipelineState st;
  st.depth = {true, true, CompareOp::less};
  if (i % 2 == 0) {
    st.blend.enable = true;
    st.blend.srcColorFactor = BlendFactor::srcAlpha;
    st.blend.dstColorFactor = BlendFactor::oneMinusSrcAlpha;
  }
  Targets t;
  drawList(v, st, Framebuffer{&t.color, &t.depth});
  return t.bytes();
}

std::vector<uint8_t> renderScene(int i) { return drawScene(i, sceneVertices(i)); }

struct Throws {
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>&) const {
    throw std::runtime_error("functor failed");
  }
};

struct ThreadCountGuard {
  ~ThreadCountGuard() { setThreadCount(0); }
};

}  // namespace

TEST(Threading, DrawsNestedInParallelTasksGiveTheBytesOfSerialDraws) {
  ThreadCountGuard guard;
  constexpr int kScenes = 12;  // as the six faces of two cube maps
  setThreadCount(1);
  std::vector<std::vector<uint8_t>> serial(kScenes);
  for (int i = 0; i < kScenes; ++i) serial[size_t(i)] = renderScene(i);
  for (int threads : {2, 3, 8, 8, 8}) {
    setThreadCount(threads);
    std::vector<std::vector<uint8_t>> nested(kScenes);
    parallelFor(kScenes, [&](size_t i) { nested[i] = renderScene(int(i)); });
    for (int i = 0; i < kScenes; ++i)
      EXPECT_TRUE(nested[size_t(i)] == serial[size_t(i)])
          << "scene " << i << ", " << threads << " threads, " << schedulerName();
  }
}

namespace {
// A vertex functor that issues a whole draw of its own while the outer draw's vertex stage is
// under way (a draw inside a parallel task, at its most direct): every draw in flight needs its
// own memory between stages, whatever thread it runs on.
// The inner scene has another size than the outer one.
std::vector<uint8_t> innerScene() {
  std::vector<TestVertex> v = sceneVertices(3);
  v.resize(900);
  return drawScene(3, v);
}

struct NestingVS {
  const TestVertex* vertices;
  std::vector<uint8_t>* inner;
  ColorVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    if (i == 0) *inner = innerScene();
    gl_Position = vertices[i].position;
    return {vertices[i].color};
  }
};
}  // namespace

TEST(Threading, ADrawIssuedFromInsideAnotherDrawGivesBothTheirOwnBytes) {
  ThreadCountGuard guard;
  for (int threads : {1, 2, 8}) {
    setThreadCount(threads);
    const std::vector<TestVertex> v = sceneVertices(5);
    const std::vector<uint8_t> outerAlone = drawScene(5, v), innerAlone = innerScene();
    std::vector<uint8_t> inner;
    Targets t;
    DrawCall call;
    call.state.depth = {true, true, CompareOp::less};
    call.vertexCount = uint32_t(v.size());
    draw(call, Framebuffer{&t.color, &t.depth}, NestingVS{v.data(), &inner}, ColorFS{});
    EXPECT_TRUE(t.bytes() == outerAlone) << threads << " threads";
    EXPECT_TRUE(inner == innerAlone) << threads << " threads";
  }
}

TEST(Threading, DrawsFromSeveralThreadsAtOnceGiveTheBytesOfSerialDraws) {
  ThreadCountGuard guard;
  setThreadCount(2);
  std::vector<std::vector<uint8_t>> serial(4), concurrent(4);
  for (int i = 0; i < 4; ++i) serial[size_t(i)] = renderScene(i);
  std::vector<std::thread> callers;
  for (int i = 0; i < 4; ++i)
    callers.emplace_back([&, i] { concurrent[size_t(i)] = renderScene(i); });
  for (auto& t : callers) t.join();
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(concurrent[size_t(i)] == serial[size_t(i)]) << i;
}

TEST(Threading, NestedLoopsRunEveryItemExactlyOnce) {
  ThreadCountGuard guard;
  for (int threads : {2, 4}) {
    setThreadCount(threads);
    std::vector<std::atomic<int>> runs(7 * 50 * 3);
    parallelFor(7, [&](size_t i) {
      parallelFor(50, [&](size_t j) {
        parallelFor(3, [&](size_t k) { runs[(i * 50 + j) * 3 + k].fetch_add(1); });
      });
    });
    for (size_t n = 0; n < runs.size(); ++n) ASSERT_EQ(runs[n].load(), 1) << n;
  }
}

TEST(Threading, AnExceptionInANestedLoopReachesTheOuterCaller) {
  ThreadCountGuard guard;
  setThreadCount(3);
  EXPECT_THROW(parallelFor(4,
                           [&](size_t i) {
                             parallelFor(8, [&](size_t j) {
                               if (i == 2 && j == 5) throw std::runtime_error("inner");
                             });
                           }),
               std::runtime_error);
  // The pool is usable afterwards.
  std::atomic<int> n{0};
  parallelFor(100, [&](size_t) { n.fetch_add(1); });
  EXPECT_EQ(n.load(), 100);
}

TEST(Threading, ADrawLeavesTheCallersFloatingPointStateAsItFoundIt) {
  ThreadCountGuard guard;
  setThreadCount(1);
  const std::vector<TestVertex> scene = sceneVertices(1);  // the inputs, computed as usual
  const std::vector<uint8_t> reference = drawScene(1, scene);
  const unsigned original = _mm_getcsr();
  // Round towards zero, flush-to-zero and denormals-are-zero, all exceptions masked.
  const unsigned odd = 0x1f80u | (3u << 13) | (1u << 15) | (1u << 6);
  for (int threads : {1, 2, 8}) {
    setThreadCount(threads);
    _mm_setcsr(odd);
    const std::vector<uint8_t> image = drawScene(1, scene);
    const unsigned after = _mm_getcsr() & ~0x3fu;  // without the sticky exception flags
    _mm_setcsr(original);
    EXPECT_EQ(after, odd) << threads << " threads, " << schedulerName();
    // Inside, the draw pinned its own state: the caller's rounding mode changed nothing.
    EXPECT_TRUE(image == reference) << threads << " threads";
    // Also when a functor throws.
    _mm_setcsr(odd);
    std::vector<TestVertex> tri = {{{-1, -1, 0.5f, 1}, glm::vec4(1)},
                                   {{3, -1, 0.5f, 1}, glm::vec4(1)},
                                   {{-1, 3, 0.5f, 1}, glm::vec4(1)}};
    ColorTarget c(130, 70, Format::rgba8Unorm);
    bool threw = false;
    try {
      drawList(tri, PipelineState{}, Framebuffer{&c, nullptr}, Throws{});
    } catch (const std::runtime_error&) {
      threw = true;
    }
    const unsigned afterThrow = _mm_getcsr() & ~0x3fu;
    _mm_setcsr(original);
    EXPECT_TRUE(threw);
    EXPECT_EQ(afterThrow, odd) << threads << " threads, after an exception";
  }
}
