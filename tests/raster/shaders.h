// Small functors shared by the raster tests.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "tessera/raster/pipeline.h"
#include "tessera/shading/glsl.h"

namespace tessera::test {

template <class T>
struct ColorVaryings {
  glm::vec<4, T> color;
};

struct TestVertex {
  glm::vec4 position;  // clip space
  glm::vec4 color;
};

/// Passes clip positions and colours through.
struct PassVS {
  const TestVertex* vertices;
  ColorVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = vertices[i].position;
    return {vertices[i].color};
  }
};

/// Writes the interpolated colour.
struct ColorFS {
  template <class T>
  void operator()(const ColorVaryings<T>& in, Fragment<T>& frag) const {
    frag.color = in.color;
  }
};

/// Writes a constant colour.
struct ConstFS {
  glm::vec4 c{1.0f};
  template <class T>
  void operator()(const ColorVaryings<T>&, Fragment<T>& frag) const {
    frag.color = glm::vec<4, T>(T(c.x), T(c.y), T(c.z), T(c.w));
  }
};

/// Clip-space position of window pixel coordinate (x, y) for a w x h target with w_clip = 1,
/// Vulkan convention (y down) or GL (y up).
inline glm::vec4 windowToClip(float x, float y, int w, int h, float z = 0.5f, float wc = 1.0f) {
  return glm::vec4((x / float(w) * 2.0f - 1.0f) * wc, (y / float(h) * 2.0f - 1.0f) * wc, z * wc,
                   wc);
}

/// Additive blending: the target accumulates source colours (for counting coverage).
inline BlendState additive() {
  BlendState b;
  b.enable = true;
  b.srcColorFactor = b.dstColorFactor = BlendFactor::one;
  b.srcAlphaFactor = b.dstAlphaFactor = BlendFactor::one;
  return b;
}

/// Draws a triangle list of TestVertex with the given state and fragment functor.
template <class FS = ColorFS>
DrawStats drawList(const std::vector<TestVertex>& v, const PipelineState& st, const Framebuffer& fb,
                   const FS& fs = {}, const std::vector<uint32_t>* indices = nullptr) {
  DrawCall call;
  call.state = st;
  call.vertexCount = uint32_t(v.size());
  if (indices) {
    call.indexType = IndexType::u32;
    call.indices = indices->data();
    call.indexCount = uint32_t(indices->size());
  }
  return draw(call, fb, PassVS{v.data()}, fs);
}

}  // namespace tessera::test
