// Screen-space derivatives: differences between the lanes of a quad, exactly as a GPU computes
// them.
//
// Lanes 0 1 / 2 3 are the pixels (x, y), (x+1, y), (x, y+1), (x+1, y+1) in window coordinates
// (lanes.h), so
//   dFdxFine:   per row:    lanes 0,1 get v1 - v0, lanes 2,3 get v3 - v2
//   dFdyFine:   per column: lanes 0,2 get v2 - v0, lanes 1,3 get v3 - v1
//   dFdxCoarse: one value for the quad, v1 - v0 (the top row in window order)
//   dFdyCoarse: one value for the quad, v2 - v0 (the left column)
// GLSL lets dFdx/dFdy be either; tessera's are the fine ones (llvmpipe computes them per row and
// column too). Window y is the convention's: in GL it points up the picture, so dFdy changes sign
// between conventions for the same picture, as it does on a GPU.
// Helper lanes take part, which is why the pipeline shades them.
#pragma once

#include <glm/glm.hpp>

#include "tessera/shading/lanes.h"

namespace tessera {

template <class T>
requires is_quad_lane_v<T>
inline T dFdxFine(T v) { return shuffle<1, 1, 3, 3>(v) - shuffle<0, 0, 2, 2>(v); }
template <class T>
requires is_quad_lane_v<T>
inline T dFdyFine(T v) { return shuffle<2, 3, 2, 3>(v) - shuffle<0, 1, 0, 1>(v); }
template <class T>
requires is_quad_lane_v<T>
inline T dFdxCoarse(T v) { return shuffle<1, 1, 1, 1>(v) - shuffle<0, 0, 0, 0>(v); }
template <class T>
requires is_quad_lane_v<T>
inline T dFdyCoarse(T v) { return shuffle<2, 2, 2, 2>(v) - shuffle<0, 0, 0, 0>(v); }
template <class T>
requires is_quad_lane_v<T>
inline T dFdx(T v) { return dFdxFine(v); }
template <class T>
requires is_quad_lane_v<T>
inline T dFdy(T v) { return dFdyFine(v); }
template <class T>
requires is_quad_lane_v<T>
inline T fwidth(T v) { return abs(dFdx(v)) + abs(dFdy(v)); }
template <class T>
requires is_quad_lane_v<T>
inline T fwidthFine(T v) { return abs(dFdxFine(v)) + abs(dFdyFine(v)); }
template <class T>
requires is_quad_lane_v<T>
inline T fwidthCoarse(T v) { return abs(dFdxCoarse(v)) + abs(dFdyCoarse(v)); }

#define TESSERA_DERIV_VEC(name)                               \
  template <glm::length_t L, typename T, glm::qualifier Q>    \
  requires is_quad_lane_v<T>                                  \
  inline glm::vec<L, T, Q> name(glm::vec<L, T, Q> const& v) { \
    glm::vec<L, T, Q> r;                                      \
    for (glm::length_t i = 0; i < L; ++i) r[i] = name(v[i]);  \
    return r;                                                 \
  }
TESSERA_DERIV_VEC(dFdx)
TESSERA_DERIV_VEC(dFdy)
TESSERA_DERIV_VEC(dFdxFine)
TESSERA_DERIV_VEC(dFdyFine)
TESSERA_DERIV_VEC(dFdxCoarse)
TESSERA_DERIV_VEC(dFdyCoarse)
TESSERA_DERIV_VEC(fwidth)
TESSERA_DERIV_VEC(fwidthFine)
TESSERA_DERIV_VEC(fwidthCoarse)
#undef TESSERA_DERIV_VEC

}  // namespace tessera
