// The texture lookups of one traced lane: what the pixel history (raster/trace.h) shows of each
// lookup a fragment functor made.
//
// The renderer installs a LookupTrace for the lane of the traced pixel around the one functor call
// that shades it (LookupTraceScope, per thread). While one is installed, the lookup functions take
// their per-lane reference kernel, which records each texel it reads with its weight while it
// filters: the record is the filter's own arithmetic, not a second account of it. The SIMD
// kernels return the same bits as the reference (tests/shading/test_sampler.cpp), so a traced
// render writes the same image. With no trace installed a lookup pays one thread-local read.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace tessera {

/// One texel a lookup read.
struct TexelRead {
  int level = 0;
  int face = -1;  ///< cube face (0..5, +X -X +Y -Y +Z -Z), -1 for 2D and 3D
  int32_t x = 0, y = 0, z = 0;
  /// Its weight in the result: the bilinear (or trilinear) weight times the level's weight.
  float weight = 0.0f;
  glm::vec4 value{0.0f};  ///< the texel as the filter used it (decoded: sRGB to linear)
  bool border = false;    ///< outside the level: the border colour was read
  /// A seamless cube corner: the texel that does not exist, the average of the other three.
  bool cornerAverage = false;
};

/// One texture lookup of the traced lane.
struct TextureLookup {
  enum class Kind { texture2D, cube, texture3D } kind = Kind::texture2D;
  glm::vec3 coord{0.0f};      ///< (s, t) or (s, t, r) normalized; the direction for a cube lookup
  glm::vec2 faceCoord{0.0f};  ///< cube: (s_face, t_face) on the selected face
  int face = -1;              ///< cube: the selected face
  float lambda = 0.0f;        ///< after bias and clamps: what selects the levels and the filter
  bool magnified = false;     ///< lambda <= 0: the magnification filter
  bool linear = true;         ///< the filter within a level (false: nearest)
  int levelHi = 0, levelLo = 0;  ///< the levels read (equal when one is read)
  float levelDelta = 0.0f;       ///< the weight of levelLo
  std::vector<TexelRead> texels;
  glm::vec4 result{0.0f};
};

/// The lookups of one lane of one functor call.
struct LookupTrace {
  int lane = 0;  ///< the lane (0..3, lanes.h) whose lookups are recorded
  std::vector<TextureLookup> lookups;
};

namespace detail {
/// The calling thread's installed trace, or null.
LookupTrace* activeLookupTrace();
void setActiveLookupTrace(LookupTrace* trace);
}  // namespace detail

/// Installs `trace` on this thread for the scope's lifetime (nesting restores the outer one).
class LookupTraceScope {
 public:
  explicit LookupTraceScope(LookupTrace* trace) : previous_(detail::activeLookupTrace()) {
    detail::setActiveLookupTrace(trace);
  }
  ~LookupTraceScope() { detail::setActiveLookupTrace(previous_); }
  LookupTraceScope(const LookupTraceScope&) = delete;
  LookupTraceScope& operator=(const LookupTraceScope&) = delete;

 private:
  LookupTrace* previous_;
};

}  // namespace tessera
