// The fragment stage's contract: what a fragment functor receives and what it may write.
//
// A fragment functor is a C++ object with a templated call operator,
//
//     struct MyShader {
//       template <class T>  // T: a quad lane type (simd::qfloat or scalar::qfloat)
//       void operator()(const MyVaryings<T>& in, Fragment<T>& frag) const {
//         frag.color = glm::vec<4, T>(in.uv.x, in.uv.y, T(0.0f), T(1.0f));
//       }
//       // Optional declarations, as a shader compiler would derive them:
//       static constexpr bool discards = false;     // calls frag.discard(...)
//       static constexpr bool writesDepth = false;  // writes frag.gl_FragDepth
//       static constexpr bool sideEffects = false;  // writes memory other than frag (see below)
//       static constexpr bool readsHelperInvocation = false;  // reads frag.gl_HelperInvocation
//     };
//
// It runs once per 2x2 quad, on all four lanes at once: lanes whose pixel the triangle does not
// cover are helper invocations (gl_HelperInvocation), computed only so that derivatives and
// texture LOD work; their outputs are thrown away. The varyings struct is a template on the lane
// type whose instance for float is what the vertex functor returns (see pipeline.h).
//
// Early depth testing happens when the functor neither discards nor writes depth, as on a GPU;
// otherwise the depth test runs after it. A functor that is also free of side effects (the
// default assumption: it only writes `frag`) and draws without blending lets a tile remove hidden
// surfaces first and shade only the fragments that end up visible, as tile-based GPUs do: the
// image is bit-identical, the functor runs less. Declare `sideEffects = true` for a functor whose
// invocations themselves matter (one that records into a buffer, say), and
// `readsHelperInvocation = true` for one whose results depend on which lanes are helpers (a loop
// that runs until the quad's real lanes are done, say): hidden-surface removal shades a quad with
// only its visible lanes live, so such a functor would see another helper mask than in submission
// order. Both declarations turn the shortcut off. A functor that reads gl_HelperInvocation
// without declaring it is stopped at the read with std::logic_error while surfaces are being
// removed (never a silently different image), as one that discards without declaring it is.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "tessera/shading/lanes.h"

namespace tessera {

/// gl_HelperInvocation: reads as the lane mask (a qbool). During hidden-surface removal, which
/// only a functor that does not declare readsHelperInvocation gets, a read throws. The guarded
/// value is a bit pattern no lane mask can have (lanes are all zeros or all ones), so the type is
/// the mask alone, and a functor that never reads it pays nothing.
template <class B>
class HelperInvocation {
 public:
  HelperInvocation() = default;
  HelperInvocation(B lanes) : lanes_(lanes) {}
  /// For the pipeline: the value under hidden-surface removal, where reading it would not match
  /// the submission-order render.
  static HelperInvocation guarded() {
    static_assert(sizeof(B) == 4 * sizeof(uint32_t));
    const uint32_t pattern[4] = {kGuard, kGuard, kGuard, kGuard};
    HelperInvocation h;
    std::memcpy(static_cast<void*>(&h.lanes_), pattern, sizeof pattern);
    return h;
  }
  operator B() const {
    uint32_t lane0;
    std::memcpy(&lane0, &lanes_, sizeof lane0);
    if (lane0 == kGuard) throwUndeclaredRead();
    return lanes_;
  }
  bool operator[](int lane) const { return B(*this)[lane]; }
  unsigned bits() const { return B(*this).bits(); }

 private:
  static constexpr uint32_t kGuard = 0x5a5a5a5au;
  [[noreturn]] static void throwUndeclaredRead() {
    throw std::logic_error(
        "fragment functor read gl_HelperInvocation without declaring `static constexpr bool "
        "readsHelperInvocation = true` (needed to disable hidden-surface removal, which changes "
        "the helper lanes)");
  }
  B lanes_ = false;
};

template <class T>
struct Fragment {
  using qbool = qbool_for<T>;
  // --- inputs (GLSL built-ins) ---
  /// Window coordinates of the pixel centre (x + 0.5, y + 0.5) in the convention's window space,
  /// window depth, and 1 / w_clip.
  glm::vec<4, T> gl_FragCoord;
  bool gl_FrontFacing = true;
  /// Index of the triangle within its draw (after strip/fan assembly); clipping keeps it.
  int32_t gl_PrimitiveID = 0;
  /// True in lanes whose pixel is not covered (or that early depth rejected).
  HelperInvocation<qbool> gl_HelperInvocation;

  // --- outputs ---
  /// layout(location = 0) out vec4: the colour sent to the output merger.
  glm::vec<4, T> color{T(0.0f)};
  /// Replaces the interpolated depth; read only if the functor declares writesDepth.
  T gl_FragDepth = T(0.0f);

  /// Discards the lanes in `lanes` (GLSL's discard inside a divergent branch); discard() discards
  /// the whole quad's invocations.
  void discard(qbool lanes) { killed = killed | lanes; }
  void discard() { killed = qbool(true); }
  /// Lanes discarded so far.
  qbool killed = false;
};

/// Runs a fragment functor on one pixel, as a unit test would: `in` are the varyings at the pixel,
/// `ddx`/`ddy` their screen-space derivatives. The functor sees a quad whose lane 0 is the pixel
/// and whose other lanes are the linear extrapolations in + ddx, in + ddy, in + ddx + ddy (helper
/// lanes), so every derivative it takes, of any expression, works as it would on a GPU.
/// Returns the fragment (lane 0 is the pixel's result). Uses the scalar reference lanes.
template <template <class> class V, class FS>
Fragment<scalar::qfloat> shadePixel(const FS& fs, const V<float>& in, const V<float>& ddx,
                                    const V<float>& ddy, glm::vec2 fragCoord = {0.5f, 0.5f},
                                    float depth = 0.5f) {
  using T = scalar::qfloat;
  static_assert(sizeof(V<T>) == 4 * sizeof(V<float>), "varyings must hold floats only");
  constexpr size_t n = sizeof(V<float>) / sizeof(float);
  float a[n], dx[n], dy[n];
  std::memcpy(a, &in, sizeof a);
  std::memcpy(dx, &ddx, sizeof dx);
  std::memcpy(dy, &ddy, sizeof dy);
  T lanes[n];
  for (size_t k = 0; k < n; ++k)
    lanes[k] = T(a[k], a[k] + dx[k], a[k] + dy[k], a[k] + dx[k] + dy[k]);
  V<T> quad;
  std::memcpy(static_cast<void*>(&quad), lanes, sizeof quad);
  Fragment<T> frag;
  frag.gl_FragCoord = glm::vec<4, T>(T(fragCoord.x, fragCoord.x + 1, fragCoord.x, fragCoord.x + 1),
                                     T(fragCoord.y, fragCoord.y, fragCoord.y + 1, fragCoord.y + 1),
                                     T(depth), T(1.0f));
  frag.gl_HelperInvocation = qbool_for<T>::fromBits(0xE);
  fs(quad, frag);
  return frag;
}

namespace detail {
template <class FS>
constexpr bool fsDiscards() {
  if constexpr (requires { FS::discards; }) return FS::discards;
  return false;
}
template <class FS>
constexpr bool fsHasSideEffects() {
  if constexpr (requires { FS::sideEffects; }) return FS::sideEffects;
  return false;
}
template <class FS>
constexpr bool fsWritesDepth() {
  if constexpr (requires { FS::writesDepth; }) return FS::writesDepth;
  return false;
}
template <class FS>
constexpr bool fsReadsHelperInvocation() {
  if constexpr (requires { FS::readsHelperInvocation; }) return FS::readsHelperInvocation;
  return false;
}
}  // namespace detail

}  // namespace tessera
