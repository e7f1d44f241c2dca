// The tessellation stage (raster/tessellation.h, Tessellator::gpu) on a whole mesh against Mesa
// llvmpipe running a tessellation control + evaluation shader pair on the same mesh and levels.
//
// The mesh: a 6 x 6 grid of quads, 72 triangle patches over 49 shared vertices (an indexed
// triangle list), jittered, in clip space with w from 0.6 to 3 (perspective), inside a 256 x 256
// viewport. The levels: constant ones (ConstantEdgeFactor with an inner level; integer and
// fractional) and screen-space ones (ScreenSpaceEdgeFactor: windowLength / target, so every edge
// of every patch has its own level, clamped at 64 on the longer edges of the finest set). GL gets
// the per-patch levels the edge factor gives, computed on the CPU from the stage's corners exactly
// as the stage computes them, through a texture buffer indexed by gl_PrimitiveID in the TCS.
//
// tessera: runTessellationStage with InterpolateDomain on the patches, each patch with its own
// three vertices (the mesh's positions, varyings (1,0,0,0), (0,1,0,0), (0,0,1,0)), so the
// interpolated varyings are gl_TessCoord exactly. llvmpipe: VS passes through, TCS writes the
// levels, TES (triangles, spacing, ccw) writes gl_Position interpolated by gl_TessCoord, and
// gl_TessCoord, captured by transform feedback and counted with GL_PRIMITIVES_GENERATED.
// Compared, in emission order: the triangle count, every triangle corner's gl_TessCoord (bit for
// bit), its patch (gl_PrimitiveID) and its gl_Position (bit for bit).
//
// Coverage: tessera draws the stage's output with a plain draw() (no tessellation), whose
// gl_PrimitiveID is the triangle's index in emission order, writing gl_PrimitiveID + 1 as a 24-bit
// colour into an RGBA8 target, GL convention, no depth. llvmpipe draws the mesh with the same
// shaders plus a geometry shader that passes each tessellated triangle through with
// gl_PrimitiveID = gl_PrimitiveIDIn (its input primitives: the tessellated triangles in emission
// order) and the same fragment colour. Every pixel must be identical. llvmpipe indexes a draw's
// tessellated vertices with 16 bits, so GL draws the patches in groups of at most 60000 generated
// points, with uniform offsets for the patch and triangle ids.
//
// Outer level i is the edge opposite corner i (outer[0]: corners 1 to 2, outer[1]: 2 to 0,
// outer[2]: 0 to 1). Only the screen-space sets can catch a mix-up there: with the stage's outer
// levels 0 and 1 swapped on purpose, they fail (3% to 33% of the corners and 2% to 22% of the
// pixels differ) while the triangle counts stay equal (a patch's count does not
// depend on which edge has which level).
//
// The agreement is printed (ctest -V).
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "glref_compare/gl_entry_points.h"
#include "tessera/glref/glref.h"
#include "tessera/raster/pipeline.h"
#include "tessera/raster/tessellation.h"

using namespace tessera;

using tessera::test::GL;

namespace {

constexpr int kSize = 256;

const char* spacingName(TessSpacing s) {
  return s == TessSpacing::equal           ? "equal_spacing"
         : s == TessSpacing::fractionalOdd ? "fractional_odd_spacing"
                                           : "fractional_even_spacing";
}

uint32_t bits(float f) {
  uint32_t b;
  std::memcpy(&b, &f, 4);
  return b;
}

// --- The mesh -------------------------------------------------------------------------------

struct Mesh {
  std::vector<glm::vec4> clip;    // per shared vertex
  std::vector<uint32_t> indices;  // triangle list: the patches
};

/// A jittered 6 x 6 grid of quads, two triangles each (the diagonal alternating), vertices
/// shared; window coordinates 16..240 (GL: y up), w from 0.6 to 3.
Mesh gridMesh() {
  constexpr int n = 6;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> jitter(-8.0f, 8.0f), wc(0.6f, 3.0f), z(-0.6f, 0.6f);
  Mesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const float step = 224.0f / float(n);
      float x = 16.0f + step * float(i), y = 16.0f + step * float(j);
      if (i > 0 && i < n) x += jitter(rng);
      if (j > 0 && j < n) y += jitter(rng);
      const float w = wc(rng);
      const float nx = x / float(kSize) * 2.0f - 1.0f, ny = y / float(kSize) * 2.0f - 1.0f;
      m.clip.push_back({nx * w, ny * w, z(rng) * w, w});
    }
  auto id = [&](int i, int j) { return uint32_t(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0)
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      else
        m.indices.insert(m.indices.end(), {a, b, d, b, c, d});
    }
  return m;
}

// --- tessera ---------------------------------------------------------------------------------

template <class T>
struct CoordVaryings {
  glm::vec<4, T> coord;  // gl_TessCoord after InterpolateDomain
};
using CoordVF = CoordVaryings<float>;

/// The stage's input: each patch with its own three vertices, the mesh's positions, unit
/// varyings at the corners.
VertexStageOutput patchesOf(const Mesh& m) {
  VertexStageOutput v;
  v.stride = sizeof(CoordVF) / sizeof(float);
  for (size_t k = 0; k < m.indices.size(); ++k) {
    v.position.push_back(m.clip[m.indices[k]]);
    glm::vec4 unit(0.0f);
    unit[int(k % 3)] = 1.0f;
    v.varyings.insert(v.varyings.end(), {unit.x, unit.y, unit.z, unit.w});
    v.triangles.push_back(uint32_t(k));
  }
  return v;
}

const Viewport kViewport{0, 0, float(kSize), float(kSize), 0, 1};

/// Per patch, the levels the stage computes (outer 0..2, inner): corners through the domain, the
/// edge factor on the edge opposite each corner, the inner level from the state.
template <class EdgeFactor>
std::vector<glm::vec4> patchLevels(const Tessellation<EdgeFactor, InterpolateDomain>& tess,
                                   const VertexStageOutput& v) {
  std::vector<glm::vec4> levels;
  for (size_t t = 0; t < v.triangles.size() / 3; ++t) {
    glm::vec4 corner[3];
    for (int c = 0; c < 3; ++c) {
      glm::vec3 coord(0.0f);
      coord[c] = 1.0f;
      tess.domain(detail::patchOf<CoordVF>(v, &v.triangles[3 * t], coord, uint32_t(t)), corner[c]);
    }
    auto level = [&](int i, int j) {
      return float(tess.edgeFactor(TessEdge{{corner[i], corner[j]}, Convention::gl, kViewport}));
    };
    const glm::vec3 outer(level(1, 2), level(2, 0), level(0, 1));
    const float inner = tess.state.innerLevel >= 0.0f
                            ? tess.state.innerLevel
                            : std::max(outer.x, std::max(outer.y, outer.z));
    levels.push_back({outer, inner});
  }
  return levels;
}

template <class T>
struct NoVaryings {
  T unused;
};
struct PositionVS {
  const glm::vec4* positions;
  NoVaryings<float> operator()(uint32_t i, glm::vec4& gl_Position) const {
    gl_Position = positions[i];
    return {0.0f};
  }
};
/// gl_PrimitiveID + 1 as a 24-bit colour (scenes/render's primitive view).
struct PrimitiveIdFS {
  template <class T>
  void operator()(const NoVaryings<T>&, Fragment<T>& frag) const {
    const uint32_t id = uint32_t(frag.gl_PrimitiveID) + 1u;
    frag.color = glm::vec<4, T>(T(float(id & 0xff) / 255.0f), T(float((id >> 8) & 0xff) / 255.0f),
                                T(float((id >> 16) & 0xff) / 255.0f), T(1.0f));
  }
};

/// The stage's output drawn with a plain draw: RGBA8, top row first.
std::vector<uint8_t> coverageTessera(const VertexStageOutput& out) {
  DrawCall call;
  call.state.convention = Convention::gl;
  call.vertexCount = uint32_t(out.position.size());
  call.indexType = IndexType::u32;
  call.indices = out.triangles.data();
  call.indexCount = uint32_t(out.triangles.size());
  ColorTarget target(kSize, kSize, Format::rgba8Unorm);
  target.clear(glm::vec4(0.0f));
  draw(call, Framebuffer{&target, nullptr}, PositionVS{out.position.data()}, PrimitiveIdFS{});
  std::vector<uint8_t> rgba;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const glm::u8vec4 p = target.read8(x, y);
      rgba.insert(rgba.end(), {p.r, p.g, p.b, p.a});
    }
  return rgba;
}

// --- llvmpipe --------------------------------------------------------------------------------

const char* kVS = R"(#version 410 core
layout(location = 0) in vec4 position;
void main() { gl_Position = position; }
)";

// The levels of patch patchBase + gl_PrimitiveID: (outer 0..2, inner).
const char* kTCS = R"(#version 410 core
layout(vertices = 3) out;
uniform samplerBuffer levels;
uniform int patchBase;
void main() {
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  if (gl_InvocationID == 0) {
    vec4 l = texelFetch(levels, patchBase + gl_PrimitiveID);
    gl_TessLevelOuter[0] = l.x;
    gl_TessLevelOuter[1] = l.y;
    gl_TessLevelOuter[2] = l.z;
    gl_TessLevelInner[0] = l.w;
  }
}
)";

std::string tesSource(TessSpacing s) {
  return std::string("#version 410 core\nlayout(triangles, ") + spacingName(s) + R"(, ccw) in;
uniform int patchBase;
out vec3 tc;
out float patchId;
void main() {
  tc = gl_TessCoord;
  patchId = float(patchBase + gl_PrimitiveID);
  gl_Position = gl_TessCoord.x * gl_in[0].gl_Position + gl_TessCoord.y * gl_in[1].gl_Position +
                gl_TessCoord.z * gl_in[2].gl_Position;
}
)";
}

// Each tessellated triangle passed through, numbered in emission order.
const char* kGS = R"(#version 410 core
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
uniform int triangleBase;
void main() {
  for (int i = 0; i < 3; ++i) {
    gl_Position = gl_in[i].gl_Position;
    gl_PrimitiveID = triangleBase + gl_PrimitiveIDIn;
    EmitVertex();
  }
  EndPrimitive();
}
)";

const char* kFS = R"(#version 410 core
out vec4 color;
void main() {
  uint id = uint(gl_PrimitiveID) + 1u;
  color = vec4(float(id & 255u), float((id >> 8) & 255u), float((id >> 16) & 255u), 255.0) / 255.0;
}
)";

// One captured vertex of the TES.
struct Captured {
  float u, v, w, patch;
  glm::vec4 position;
};

struct GLResult {
  std::vector<Captured> vertices;  // 3 per triangle, emission order
  uint64_t generated = 0;          // GL_PRIMITIVES_GENERATED, summed over the draws
  size_t draws = 0;
  std::vector<uint8_t> rgba;  // the coverage picture, top row first
};

class TessellationGL {
 public:
  explicit TessellationGL(glref::Context& ctx) : ctx_(ctx), gl_(ctx) {}

  GLResult run(const Mesh& m, const std::vector<glm::vec4>& levels, TessSpacing s) {
    GLResult r;
    // Groups of patches of at most 60000 generated points each.
    std::vector<size_t> groups = {0};
    for (size_t p = 0, points = 0; p < levels.size(); ++p) {
      const size_t n =
          tessellateTriangle({levels[p].x, levels[p].y, levels[p].z}, levels[p].w, s).coords.size();
      if (p > groups.back() && points + n > 60000) {
        groups.push_back(p);
        points = 0;
      }
      points += n;
    }
    groups.push_back(levels.size());
    r.draws = groups.size() - 1;

    GLuint vao = 0, buffers[3] = {0, 0, 0}, tex = 0, q = 0;
    gl_.GenVertexArrays(1, &vao);
    gl_.BindVertexArray(vao);
    gl_.GenBuffers(3, buffers);
    gl_.BindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(m.clip.size() * sizeof(glm::vec4)), m.clip.data(),
                   GL_STATIC_DRAW);
    gl_.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, sizeof(glm::vec4), nullptr);
    gl_.EnableVertexAttribArray(0);
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)),
                   m.indices.data(), GL_STATIC_DRAW);
    gl_.BindBuffer(GL_TEXTURE_BUFFER, buffers[2]);
    gl_.BufferData(GL_TEXTURE_BUFFER, GLsizeiptr(levels.size() * sizeof(glm::vec4)), levels.data(),
                   GL_STATIC_DRAW);
    gl_.GenTextures(1, &tex);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_BUFFER, tex);
    gl_.TexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, buffers[2]);
    gl_.GenQueries(1, &q);
    const unsigned fb = ctx_.framebuffer(kSize, kSize, glref::ColorFormat::rgba8, false);
    const float zero[4] = {0, 0, 0, 0};
    ctx_.clear(fb, zero);
    gl_.check("the setup");

    // Pass 1: the TES's output through transform feedback, the rasterizer discarded.
    const unsigned capture = program(s, false);
    std::vector<uint64_t> triangleBase = {0};
    for (size_t g = 0; g + 1 < groups.size(); ++g) {
      size_t expected = 0;
      for (size_t p = groups[g]; p < groups[g + 1]; ++p)
        expected += tessellateTriangle({levels[p].x, levels[p].y, levels[p].z}, levels[p].w, s)
                        .triangleCount();
      // Room to spare, so that more triangles than tessera's show as a count mismatch.
      const size_t capacity = 2 * expected + 64;
      GLuint tfb = 0;
      gl_.GenBuffers(1, &tfb);
      gl_.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, tfb);
      gl_.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(capacity * 3 * sizeof(Captured)),
                     nullptr, GL_STREAM_READ);
      gl_.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, tfb);
      gl_.BindFramebuffer(GL_FRAMEBUFFER, fb);
      gl_.UseProgram(capture);
      setPatchBase(capture, groups[g]);
      gl_.Enable(GL_RASTERIZER_DISCARD);
      gl_.BeginQuery(GL_PRIMITIVES_GENERATED, q);
      gl_.BeginTransformFeedback(GL_TRIANGLES);
      drawGroup(groups[g], groups[g + 1]);
      gl_.EndTransformFeedback();
      gl_.EndQuery(GL_PRIMITIVES_GENERATED);
      gl_.Disable(GL_RASTERIZER_DISCARD);
      GLuint generated = 0;
      gl_.GetQueryObjectuiv(q, GL_QUERY_RESULT, &generated);
      gl_.check("the transform feedback draw");
      const size_t kept = std::min<size_t>(generated, capacity);
      std::vector<Captured> data(kept * 3);
      gl_.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                           GLsizeiptr(data.size() * sizeof(Captured)), data.data());
      r.vertices.insert(r.vertices.end(), data.begin(), data.end());
      r.generated += generated;
      triangleBase.push_back(triangleBase.back() + generated);
      gl_.DeleteBuffers(1, &tfb);
    }
    gl_.DeleteProgram(capture);

    // Pass 2: the coverage, each triangle numbered by the geometry shader.
    const unsigned cover = program(s, true);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fb);
    gl_.Viewport(0, 0, kSize, kSize);
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Disable(GL_BLEND);
    gl_.Disable(GL_CULL_FACE);
    gl_.Disable(GL_SCISSOR_TEST);
    gl_.UseProgram(cover);
    for (size_t g = 0; g + 1 < groups.size(); ++g) {
      setPatchBase(cover, groups[g]);
      gl_.Uniform1i(gl_.GetUniformLocation(cover, "triangleBase"), GLint(triangleBase[g]));
      drawGroup(groups[g], groups[g + 1]);
    }
    gl_.check("the coverage draw");
    gl_.DeleteProgram(cover);
    r.rgba = ctx_.readRGBA8(fb);

    ctx_.releaseFramebuffer(fb);
    gl_.DeleteQueries(1, &q);
    gl_.DeleteTextures(1, &tex);
    gl_.DeleteBuffers(3, buffers);
    gl_.DeleteVertexArrays(1, &vao);
    return r;
  }

 private:
  void drawGroup(size_t first, size_t last) {
    gl_.PatchParameteri(GL_PATCH_VERTICES, 3);
    gl_.DrawElements(GL_PATCHES, GLsizei(3 * (last - first)), GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(3 * first * sizeof(uint32_t)));
  }

  void setPatchBase(unsigned prog, size_t first) {
    gl_.Uniform1i(gl_.GetUniformLocation(prog, "levels"), 0);
    gl_.Uniform1i(gl_.GetUniformLocation(prog, "patchBase"), GLint(first));
  }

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

  // coverage: with the geometry and fragment shaders; else the TES's output captured.
  unsigned program(TessSpacing s, bool coverage) {
    const unsigned prog = gl_.CreateProgram();
    std::vector<unsigned> shaders = {shader(GL_VERTEX_SHADER, kVS),
                                     shader(GL_TESS_CONTROL_SHADER, kTCS),
                                     shader(GL_TESS_EVALUATION_SHADER, tesSource(s))};
    if (coverage) {
      shaders.push_back(shader(GL_GEOMETRY_SHADER, kGS));
      shaders.push_back(shader(GL_FRAGMENT_SHADER, kFS));
    } else {
      const char* varyings[3] = {"tc", "patchId", "gl_Position"};
      gl_.TransformFeedbackVaryings(prog, 3, varyings, GL_INTERLEAVED_ATTRIBS);
    }
    for (unsigned sh : shaders) gl_.AttachShader(prog, sh);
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

  glref::Context& ctx_;
  GL gl_;
};

// --- The comparison --------------------------------------------------------------------------

class TessellationStageLlvmpipe : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = glref::Context::create(&why);
    if (!ctx_) TESSERA_NO_GL_REFERENCE(why);
    if (ctx_->majorVersion() < 4)
      TESSERA_NO_GL_REFERENCE("tessellation needs OpenGL 4.0, got " + ctx_->version());
  }

  template <class EdgeFactor>
  void compare(TessSpacing s, const std::string& name, EdgeFactor edgeFactor, float innerLevel) {
    const Mesh mesh = gridMesh();
    Tessellation<EdgeFactor, InterpolateDomain> tess;
    tess.state.tessellator = Tessellator::gpu;
    tess.state.spacing = s;
    tess.state.innerLevel = innerLevel;
    tess.edgeFactor = edgeFactor;
    TessellationStats stats;
    tess.stats = &stats;
    VertexStageOutput v = patchesOf(mesh);
    const std::vector<glm::vec4> levels = patchLevels(tess, v);
    runTessellationStage<CoordVF>(tess, Convention::gl, kViewport, v);
    const size_t triangles = v.triangles.size() / 3;

    TessellationGL gl(*ctx_);
    const GLResult r = gl.run(mesh, levels, s);
    const std::string what = std::string(spacingName(s)) + ", " + name;

    // Count, then per triangle corner in emission order: gl_TessCoord, patch, gl_Position.
    EXPECT_EQ(r.generated, triangles) << what << ": GL_PRIMITIVES_GENERATED against tessera";
    EXPECT_EQ(r.vertices.size(), 3 * triangles) << what << ": triangles captured";
    const size_t corners = std::min(r.vertices.size(), v.triangles.size());
    size_t sameCoord = 0, samePatch = 0, samePosition = 0, reported = 0;
    for (size_t k = 0; k < corners; ++k) {
      const Captured& c = r.vertices[k];
      const uint32_t vertex = v.triangles[k];
      const float* tc = &v.varyings[size_t(vertex) * v.stride];
      const bool coord =
          bits(tc[0]) == bits(c.u) && bits(tc[1]) == bits(c.v) && bits(tc[2]) == bits(c.w);
      const bool patch = float(v.primitiveId[k / 3]) == c.patch;
      const glm::vec4& p = v.position[vertex];
      bool position = true;
      for (int i = 0; i < 4; ++i) position = position && bits(p[i]) == bits(c.position[i]);
      sameCoord += coord;
      samePatch += patch;
      samePosition += position;
      if ((!coord || !patch || !position) && reported++ < 8) {
        ADD_FAILURE() << std::setprecision(9) << what << ": triangle " << k / 3 << " corner "
                      << k % 3 << ": tessera patch " << v.primitiveId[k / 3] << " coord (" << tc[0]
                      << ", " << tc[1] << ", " << tc[2] << ") position (" << p.x << ", " << p.y
                      << ", " << p.z << ", " << p.w << "); llvmpipe patch " << c.patch << " coord ("
                      << c.u << ", " << c.v << ", " << c.w << ") position (" << c.position.x << ", "
                      << c.position.y << ", " << c.position.z << ", " << c.position.w << ")";
      }
    }
    EXPECT_EQ(sameCoord, 3 * triangles) << what;
    EXPECT_EQ(samePatch, 3 * triangles) << what;
    EXPECT_EQ(samePosition, 3 * triangles) << what;

    // Coverage: the last triangle (in emission order) at each pixel.
    const std::vector<uint8_t> mine = coverageTessera(v);
    size_t samePixel = 0, covered = 0;
    for (size_t i = 0; i < mine.size(); i += 4) {
      samePixel += std::equal(&mine[i], &mine[i + 4], &r.rgba[i]);
      covered += (mine[i] | mine[i + 1] | mine[i + 2]) != 0;
    }
    const size_t pixels = size_t(kSize) * kSize;
    EXPECT_EQ(samePixel, pixels) << what << ": pixels with the same triangle";
    EXPECT_GT(covered, pixels / 2) << what;

    // The levels the edge factor gave: their range and how many patches differ.
    float lo = levels[0].x, hi = levels[0].x;
    std::vector<std::array<float, 4>> distinct;
    for (const glm::vec4& l : levels) {
      lo = std::min({lo, l.x, l.y, l.z});
      hi = std::max({hi, l.x, l.y, l.z});
      distinct.push_back({l.x, l.y, l.z, l.w});
    }
    std::sort(distinct.begin(), distinct.end());
    const size_t kinds = size_t(std::unique(distinct.begin(), distinct.end()) - distinct.begin());

    std::cout << what << ": " << levels.size() << " patches (outer levels " << lo << " to " << hi
              << ", " << kinds << " distinct level sets), " << triangles
              << " triangles (GL_PRIMITIVES_GENERATED " << r.generated << ", " << r.draws
              << " GL draws); " << corners << " corners compared: gl_TessCoord bit-identical "
              << sameCoord << ", patch identical " << samePatch << ", gl_Position bit-identical "
              << samePosition << "; " << pixels << " pixels compared, " << samePixel
              << " identical (" << covered << " covered)\n";
  }

  void compareAll(TessSpacing s) {
    compare(s, "outer 1, inner 1", ConstantEdgeFactor{1.0f}, 1.0f);
    compare(s, "outer 3.3, inner 5.7", ConstantEdgeFactor{3.3f}, 5.7f);
    compare(s, "outer 5.7, inner 3.3", ConstantEdgeFactor{5.7f}, 3.3f);
    compare(s, "outer 4, inner max", ConstantEdgeFactor{4.0f}, -1.0f);
    compare(s, "outer 2.5, inner 12.9", ConstantEdgeFactor{2.5f}, 12.9f);
    compare(s, "windowLength / 5, inner max", ScreenSpaceEdgeFactor{5.0f}, -1.0f);
    compare(s, "windowLength / 2.2, inner 7.5", ScreenSpaceEdgeFactor{2.2f}, 7.5f);
    compare(s, "windowLength / 0.7, inner max", ScreenSpaceEdgeFactor{0.7f}, -1.0f);
  }

  std::unique_ptr<glref::Context> ctx_;
};

}  // namespace

TEST_F(TessellationStageLlvmpipe, EqualSpacing) { compareAll(TessSpacing::equal); }

TEST_F(TessellationStageLlvmpipe, FractionalOddSpacing) { compareAll(TessSpacing::fractionalOdd); }

TEST_F(TessellationStageLlvmpipe, FractionalEvenSpacing) {
  compareAll(TessSpacing::fractionalEven);
}
