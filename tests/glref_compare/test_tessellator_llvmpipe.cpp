// The GPU tessellator (raster/tessellator_gpu.h) against Mesa llvmpipe's tessellation primitive
// generator, for triangle patches.
//
// llvmpipe draws patches of three vertices whose vertex attribute carries the patch's levels; the
// tessellation control shader copies them into gl_TessLevelOuter[0..2] and gl_TessLevelInner[0];
// the evaluation shader (layout(triangles, <spacing>, <order>)) writes gl_TessCoord and
// gl_PrimitiveID, captured by transform feedback with the rasterizer discarded. The captured
// stream is split per patch by the primitive id and compared with tessellateTriangle() for the
// same levels: the number of triangles must be the same, and every triangle's three coordinates
// bit-identical, in emission order. GL_PRIMITIVES_GENERATED must equal the triangles captured (no
// overflow of the feedback buffer) and the sum of tessera's counts.
//
// The levels: every uniform outer level with every inner level from a list that covers integers,
// odd and even fractions, the extremes and values outside the allowed range; non-uniform outer
// levels; NaN, infinite, zero and negative inner levels; and patches to discard (an outer level
// 0, -0, -1, NaN or -inf at each position). All three spacings, ccw, and the uniform set with cw.
// The agreement is printed (ctest -V).
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "glref_compare/gl_entry_points.h"
#include "tessera/glref/glref.h"
#include "tessera/raster/tessellator_gpu.h"

using namespace tessera;

using tessera::test::GL;

namespace {

struct Patch {
  std::array<float, 3> outer;
  float inner;
};

std::string describe(const Patch& p) {
  std::ostringstream s;
  s << "outer (" << p.outer[0] << ", " << p.outer[1] << ", " << p.outer[2] << ") inner " << p.inner;
  return s.str();
}

const char* spacingName(TessSpacing s) {
  return s == TessSpacing::equal           ? "equal_spacing"
         : s == TessSpacing::fractionalOdd ? "fractional_odd_spacing"
                                           : "fractional_even_spacing";
}

const char* kVS = R"(#version 410 core
layout(location = 0) in vec4 levels;  // outer 0..2, inner
out vec4 vLevels;
void main() { vLevels = levels; gl_Position = vec4(0.0); }
)";

const char* kTCS = R"(#version 410 core
layout(vertices = 3) out;
in vec4 vLevels[];
void main() {
  gl_out[gl_InvocationID].gl_Position = vec4(0.0);
  if (gl_InvocationID == 0) {
    gl_TessLevelOuter[0] = vLevels[0].x;
    gl_TessLevelOuter[1] = vLevels[0].y;
    gl_TessLevelOuter[2] = vLevels[0].z;
    gl_TessLevelInner[0] = vLevels[0].w;
  }
}
)";

std::string tesSource(TessSpacing s, TessVertexOrder o) {
  return std::string("#version 410 core\nlayout(triangles, ") + spacingName(s) + ", " +
         (o == TessVertexOrder::ccw ? "ccw" : "cw") + R"() in;
out vec3 tc;
out float patchId;
void main() {
  tc = gl_TessCoord;
  patchId = float(gl_PrimitiveID);
  gl_Position = vec4(0.0, 0.0, 0.0, 1.0);
}
)";
}

// One captured vertex: gl_TessCoord and the patch it belongs to (within its draw).
struct Captured {
  float u, v, w, patch;
};

class Tessellation {
 public:
  // A surfaceless context has no default framebuffer, and a draw needs a complete one even with
  // the rasterizer discarded: a 1x1 one is bound.
  explicit Tessellation(glref::Context& ctx)
      : gl_(ctx), fbo_(ctx.framebuffer(1, 1, glref::ColorFormat::rgba8, false)) {}

  /// Captured triangles (3 Captured each) per patch, for one program.
  std::vector<std::vector<Captured>> run(TessSpacing s, TessVertexOrder o,
                                         const std::vector<Patch>& patches, uint64_t* generated) {
    const unsigned prog = program(s, o);
    std::vector<std::vector<Captured>> result(patches.size());
    *generated = 0;
    // Draws of at most ~60000 generated points each (llvmpipe indexes a draw's tessellated
    // vertices with 16 bits) and a feedback buffer sized from tessera's count with room to spare,
    // so an overflow shows as a count mismatch, never as lost data unnoticed.
    size_t first = 0;
    while (first < patches.size()) {
      size_t last = first, points = 0, triangles = 0;
      while (last < patches.size()) {
        const TessTriangles t = tessellateTriangle(patches[last].outer, patches[last].inner, s, o);
        if (last > first && points + t.coords.size() > 60000) break;
        points += t.coords.size();
        triangles += t.triangleCount();
        ++last;
      }
      drawGroup(prog, patches, first, last, 2 * triangles + 64, result, generated);
      first = last;
    }
    gl_.DeleteProgram(prog);
    return result;
  }

  int maxTessGenLevel() {
    GLint v = 0;
    gl_.GetIntegerv(GL_MAX_TESS_GEN_LEVEL, &v);
    return v;
  }

 private:
  unsigned shader(GLenum type, const std::string& src) {
    const unsigned sh = gl_.CreateShader(type);
    const char* p = src.c_str();
    gl_.ShaderSource(sh, 1, &p, nullptr);
    gl_.CompileShader(sh);
    GLint ok = 0;
    gl_.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      gl_.GetShaderInfoLog(sh, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("shader compile: ") + log);
    }
    return sh;
  }

  unsigned program(TessSpacing s, TessVertexOrder o) {
    const unsigned prog = gl_.CreateProgram();
    const unsigned shaders[3] = {shader(GL_VERTEX_SHADER, kVS),
                                 shader(GL_TESS_CONTROL_SHADER, kTCS),
                                 shader(GL_TESS_EVALUATION_SHADER, tesSource(s, o))};
    for (unsigned sh : shaders) gl_.AttachShader(prog, sh);
    const char* varyings[2] = {"tc", "patchId"};
    gl_.TransformFeedbackVaryings(prog, 2, varyings, GL_INTERLEAVED_ATTRIBS);
    gl_.LinkProgram(prog);
    for (unsigned sh : shaders) gl_.DeleteShader(sh);
    GLint ok = 0;
    gl_.GetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      gl_.GetProgramInfoLog(prog, sizeof log, nullptr, log);
      throw std::runtime_error(std::string("program link: ") + log);
    }
    return prog;
  }

  void drawGroup(unsigned prog, const std::vector<Patch>& patches, size_t first, size_t last,
                 size_t capacityTriangles, std::vector<std::vector<Captured>>& result,
                 uint64_t* generated) {
    std::vector<float> attrib;
    for (size_t i = first; i < last; ++i)
      for (int k = 0; k < 3; ++k)
        attrib.insert(attrib.end(), {patches[i].outer[0], patches[i].outer[1], patches[i].outer[2],
                                     patches[i].inner});
    GLuint vao = 0, vbo = 0, tfb = 0, q[2] = {0, 0};
    gl_.GenVertexArrays(1, &vao);
    gl_.BindVertexArray(vao);
    gl_.GenBuffers(1, &vbo);
    gl_.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(attrib.size() * sizeof(float)), attrib.data(),
                   GL_STATIC_DRAW);
    gl_.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 16, nullptr);
    gl_.EnableVertexAttribArray(0);
    const size_t bytes = capacityTriangles * 3 * sizeof(Captured);
    gl_.GenBuffers(1, &tfb);
    gl_.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, tfb);
    gl_.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_READ);
    gl_.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, tfb);
    gl_.GenQueries(2, q);

    gl_.BindFramebuffer(GL_FRAMEBUFFER, fbo_);
    gl_.UseProgram(prog);
    gl_.PatchParameteri(GL_PATCH_VERTICES, 3);
    gl_.Enable(GL_RASTERIZER_DISCARD);
    gl_.BeginQuery(GL_PRIMITIVES_GENERATED, q[0]);
    gl_.BeginQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN, q[1]);
    gl_.BeginTransformFeedback(GL_TRIANGLES);
    gl_.DrawArrays(GL_PATCHES, 0, GLsizei(3 * (last - first)));
    gl_.EndTransformFeedback();
    gl_.EndQuery(GL_TRANSFORM_FEEDBACK_PRIMITIVES_WRITTEN);
    gl_.EndQuery(GL_PRIMITIVES_GENERATED);
    gl_.Disable(GL_RASTERIZER_DISCARD);
    GLuint gen = 0, written = 0;
    gl_.GetQueryObjectuiv(q[0], GL_QUERY_RESULT, &gen);
    gl_.GetQueryObjectuiv(q[1], GL_QUERY_RESULT, &written);
    if (const GLenum err = gl_.GetError(); err != GL_NO_ERROR)
      throw std::runtime_error("GL error " + std::to_string(err) + " in the tessellation draw");
    std::vector<Captured> data(size_t(written) * 3);
    gl_.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                         GLsizeiptr(data.size() * sizeof(Captured)), data.data());
    *generated += gen;
    EXPECT_EQ(gen, written) << "transform feedback buffer overflowed";
    for (size_t t = 0; t < written; ++t) {
      const float id = data[3 * t].patch;
      const size_t p = first + size_t(id);
      if (!(id >= 0) || p >= last) {
        ADD_FAILURE() << "captured patch id " << id << " out of range";
        continue;
      }
      result[p].insert(result[p].end(), &data[3 * t], &data[3 * t + 3]);
    }
    gl_.DeleteQueries(2, q);
    gl_.DeleteBuffers(1, &tfb);
    gl_.DeleteBuffers(1, &vbo);
    gl_.DeleteVertexArrays(1, &vao);
  }

  GL gl_;
  unsigned fbo_;
};

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

// The levels of the brief: integers, odd and even fractions, the extremes.
const std::vector<float> kLevels = {1, 1.5f, 2, 2.3f, 3, 4.7f, 5, 7.9f, 8, 13, 31.5f, 64};

std::vector<Patch> uniformPatches() {
  std::vector<Patch> ps;
  for (float o : kLevels)
    for (float i : kLevels) ps.push_back({{o, o, o}, i});
  return ps;
}

std::vector<Patch> allPatches() {
  std::vector<Patch> ps = uniformPatches();
  // Non-uniform outer levels: every ordered triple of the list, with every inner level.
  for (float a : kLevels)
    for (float b : kLevels)
      for (float c : kLevels)
        for (float i : kLevels)
          if (!(a == b && b == c)) ps.push_back({{a, b, c}, i});
  // Levels outside the allowed range, and a NaN or non-positive inner level (clamped, not
  // discarded).
  for (float x : {0.25f, 0.999f, 1.0000001f, 1.0001f, 2.0000002f, 3.0000002f, 63.2f, 63.5f, 64.5f,
                  100.0f, 1e30f, kInf})
    for (float i : {1.0f, x}) {
      ps.push_back({{x, x, x}, i});
      ps.push_back({{x, 2.0f, 5.0f}, x});
    }
  for (float i : {0.0f, -1.0f, kNaN, -kInf, 0.5f})
    for (const std::array<float, 3>& o : std::vector<std::array<float, 3>>{
             {1, 1, 1}, {2, 1, 1}, {1, 1, 4.7f}, {5, 5, 5}, {1.5f, 3, 64}})
      ps.push_back({o, i});
  // Discarded patches: a non-positive or NaN outer level in each position.
  for (float bad : {0.0f, -0.0f, -1.0f, kNaN, -kInf})
    for (int e = 0; e < 3; ++e) {
      Patch p{{4, 4, 4}, 4};
      p.outer[size_t(e)] = bad;
      ps.push_back(p);
    }
  return ps;
}

class TessellatorLlvmpipe : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = glref::Context::create(&why);
    if (!ctx_) TESSERA_NO_GL_REFERENCE(why);
    if (ctx_->majorVersion() < 4)
      TESSERA_NO_GL_REFERENCE("tessellation needs OpenGL 4.0, got " + ctx_->version());
  }

  // Compares one program's output for `patches`; returns the number of identical patches.
  void compare(TessSpacing s, TessVertexOrder o, const std::vector<Patch>& patches) {
    Tessellation tess(*ctx_);
    uint64_t generated = 0;
    const auto gl = tess.run(s, o, patches, &generated);
    size_t identical = 0, triangles = 0, discarded = 0, reported = 0;
    uint64_t expectedTotal = 0;
    for (size_t p = 0; p < patches.size(); ++p) {
      const TessTriangles t = tessellateTriangle(patches[p].outer, patches[p].inner, s, o);
      expectedTotal += t.triangleCount();
      if (t.triangleCount() == 0) ++discarded;
      bool same = gl[p].size() == 3 * t.triangleCount();
      size_t firstDiff = 0;
      for (size_t k = 0; same && k < gl[p].size(); ++k) {
        const glm::vec3& c = t.coords[t.indices[k]];
        if (bits(c.x) != bits(gl[p][k].u) || bits(c.y) != bits(gl[p][k].v) ||
            bits(c.z) != bits(gl[p][k].w)) {
          same = false;
          firstDiff = k;
        }
      }
      if (same) {
        ++identical;
        triangles += t.triangleCount();
      } else if (reported++ < 8) {
        std::ostringstream m;
        m << spacingName(s) << (o == TessVertexOrder::ccw ? " ccw " : " cw ")
          << describe(patches[p]) << ": tessera " << t.triangleCount() << " triangles, llvmpipe "
          << gl[p].size() / 3;
        if (gl[p].size() == 3 * t.triangleCount()) {
          const glm::vec3& c = t.coords[t.indices[firstDiff]];
          m << "; first difference at triangle " << firstDiff / 3 << " vertex " << firstDiff % 3
            << ": tessera (" << c.x << ", " << c.y << ", " << c.z << ") llvmpipe ("
            << gl[p][firstDiff].u << ", " << gl[p][firstDiff].v << ", " << gl[p][firstDiff].w
            << ")";
        }
        ADD_FAILURE() << m.str();
      }
    }
    EXPECT_EQ(generated, expectedTotal) << "GL_PRIMITIVES_GENERATED against tessera's total";
    EXPECT_EQ(identical, patches.size());
    std::cout << spacingName(s) << (o == TessVertexOrder::ccw ? ", ccw: " : ", cw: ")
              << patches.size() << " level combinations (" << discarded << " discarded), "
              << identical << " identical to llvmpipe (" << triangles
              << " triangles, every coordinate bit-exact, in emission order); "
              << "GL_PRIMITIVES_GENERATED " << generated << ", tessera " << expectedTotal << "\n";
  }

  std::unique_ptr<glref::Context> ctx_;
};

TEST_F(TessellatorLlvmpipe, MaxTessGenLevelIs64) {
  Tessellation tess(*ctx_);
  EXPECT_EQ(tess.maxTessGenLevel(), kMaxTessGenLevel) << ctx_->renderer();
}

TEST_F(TessellatorLlvmpipe, EqualSpacing) {
  compare(TessSpacing::equal, TessVertexOrder::ccw, allPatches());
}

TEST_F(TessellatorLlvmpipe, FractionalOddSpacing) {
  compare(TessSpacing::fractionalOdd, TessVertexOrder::ccw, allPatches());
}

TEST_F(TessellatorLlvmpipe, FractionalEvenSpacing) {
  compare(TessSpacing::fractionalEven, TessVertexOrder::ccw, allPatches());
}

TEST_F(TessellatorLlvmpipe, ClockwiseOrder) {
  for (TessSpacing s :
       {TessSpacing::equal, TessSpacing::fractionalOdd, TessSpacing::fractionalEven})
    compare(s, TessVertexOrder::cw, uniformPatches());
}

}  // namespace
