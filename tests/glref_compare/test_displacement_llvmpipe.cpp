// Displacement (techniques/displacement.h, Displace) against its GLSL twin (displacement.tese, as
// embedded in tessera_techniques) on Mesa llvmpipe: the same mesh, matrices, levels and height
// texels through tessera's tessellation stage (tessellateSurface, Tessellator::gpu,
// ConstantEdgeFactor) and through llvmpipe's (a pass-through VS and TCS, then displacement.tese),
// whose outputs tePosition, teNormal and teUv0 are captured by transform feedback.
//
// The mesh: a section of the cylinder x^2 + z^2 = 1 (140 degrees around, 1.2 high) as 6 x 4
// quads, 48 triangle patches over 35 shared vertices with NORMAL, TANGENT, TEXCOORD_0 (crossing
// u = 1, so REPEAT is used), TEXCOORD_1 and COLOR_0; dp/du and dp/dv from surfaceDerivatives(),
// passed to GL as vertex attributes. A perspective camera looks at it off axis (256 x 256). The
// height: 128 x 128 texels of smooth bumps, a finer ripple of period 8 texels (averaged away by
// level 3, so that a wrong level of detail shows) and a ramp in u (a step where u wraps), with
// tessera's box mip chain uploaded level by level to GL, trilinear, REPEAT; one channel float
// (r32Float, uploaded as RGBA32F) and 8-bit (r8Unorm, uploaded as RGBA8).
//
// Compared per triangle corner in emission order (tessera's vertex indices[3t + c] against the
// corner GL captured): the triangle count (GL_PRIMITIVES_GENERATED), the position's distance
// (object units), the angle between the normals, and TEXCOORD_0 (in ulps). The agreement is
// printed (ctest -V). Cases: levels 4 and 7.5 (equal spacing) and 5.3 (fractional odd, the
// TES's layout line patched), normals from the map and keepNormals, lambda 0 and lambda from
// edgePixels 8 and 12 (2.3 to 6.2 here).
//
// The tolerances, from what was measured on llvmpipe (LLVM 15, Mesa 22.3):
//   - TEXCOORD_0: 1 ulp (the same interpolation; a compiler may contract it into fused
//     multiply-adds). Measured: bit-identical everywhere.
//   - float map: positions 1e-6 (measured 1.2e-7 at most: 1 ulp of coordinates near 1), normals
//     1e-3 degrees (measured 6e-5). llvmpipe filters float texels in float, as tessera does, and
//     lambda's log2 differs too little to matter.
//   - 8-bit map: llvmpipe filters 8-bit texels in 8-bit fixed point (weights and the result: a
//     filtered height comes back as a multiple of 1/255), so heights differ by up to 1/255
//     bilinear and 1.25/255 trilinear (measured; signed, either way). Positions: 1.5/255 of
//     `scale` at most, 1.1/255 for the 99th percentile. Normals: the central differences divide
//     those errors by two texels, so the slope can be off by 0.5 (per unit of u) times `scale`
//     bilinear: up to ~3.8 degrees on this mesh in theory, 2.5 measured; the tolerance is 3.5
//     degrees at most and 2.5 for the 99th percentile.
// Where lambda is not 0 the test also checks that it matters: tessera at lambda 0 would be
// 0.02 to 0.04 from llvmpipe, far outside the tolerance (the ripple is averaged away).
// Each of these mistakes in the C++ functor fails the test (tried): the bias's sign flipped,
// dh/du's sign flipped in the normal, lambda always 0.
#include <gtest/gtest.h>

#include "glref/gl_or_skip.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "glref_compare/gl_entry_points.h"
#include "tessera/glref/glref.h"
#include "tessera/raster/projection.h"
#include "tessera/techniques/displacement.h"

namespace tessera::techniques::glsl {
extern const char displacement_tese[];
}  // namespace tessera::techniques::glsl

using namespace tessera;
using namespace tessera::techniques;

using tessera::test::GL;

namespace {

constexpr int kSize = 256;    // the viewport
constexpr int kTexels = 128;  // the height map's level 0
constexpr double kPi = 3.14159265358979323846;

// --- The mesh and the height map -----------------------------------------------------------

struct PatchMesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec4> tangents, colors;
  std::vector<glm::vec2> uv0, uv1;
  std::vector<uint32_t> indices;

  Surface surface(const glm::mat4& mvp) const {
    Surface s;
    s.vertices.positions = positions;
    s.vertices.normals = normals;
    s.vertices.tangents = tangents;
    s.vertices.texcoords[0] = uv0;
    s.vertices.texcoords[1] = uv1;
    s.vertices.colors = colors;
    s.mvp = mvp;
    return s;
  }
};

/// The cylinder section of the file comment: angle a from -70 to 70 degrees (x = sin a,
/// z = cos a), y from -0.6 to 0.6; u = 0.3..1.5 with a, v = 0.15..1.05 with y; the quads' diagonals
/// alternate; counter-clockwise seen from outside.
PatchMesh cylinderSection() {
  constexpr int nu = 6, nv = 4;
  PatchMesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i) {
      const double fu = double(i) / nu, fv = double(j) / nv;
      const double a = (-70.0 + 140.0 * fu) * kPi / 180.0;
      // sin/cos build test geometry only.
      const float s = float(std::sin(a)), c = float(std::cos(a));
      m.positions.push_back({s, float(-0.6 + 1.2 * fv), c});
      m.normals.push_back({s, 0.0f, c});
      m.tangents.push_back({c, 0.0f, -s, 1.0f});
      m.uv0.push_back({float(0.3 + 1.2 * fu), float(0.15 + 0.9 * fv)});
      m.uv1.push_back({float(fu), float(fv)});
      m.colors.push_back({float(fu), float(fv), 0.5f, 1.0f});
    }
  auto id = [&](int i, int j) { return uint32_t(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const uint32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if ((i + j) % 2 == 0)
        m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
      else
        m.indices.insert(m.indices.end(), {a, b, d, b, c, d});
    }
  return m;
}

/// The height of the file comment at texel centre (u, v) of level 0, in 0..1.
float heightAt(double u, double v) {
  const double bumps = 0.2 * std::sin(2.0 * kPi * 2.0 * u) * std::sin(2.0 * kPi * 3.0 * v);
  const double ripple = 0.12 * std::sin(2.0 * kPi * 16.0 * u) * std::cos(2.0 * kPi * 16.0 * v);
  return float(0.4 + bumps + ripple + 0.2 * u);
}

/// The height map, one channel: float (componentBytes 4) or 8-bit (1), tessera's box mip chain.
Texture2D heightMap(int componentBytes) {
  std::vector<float> f(size_t(kTexels) * kTexels);
  std::vector<uint8_t> b(f.size());
  for (int y = 0; y < kTexels; ++y)
    for (int x = 0; x < kTexels; ++x) {
      const size_t i = size_t(y) * kTexels + size_t(x);
      f[i] = heightAt((x + 0.5) / kTexels, (y + 0.5) / kTexels);
      b[i] = uint8_t(std::lround(std::clamp(f[i], 0.0f, 1.0f) * 255.0f));
    }
  return Texture2D::fromPixels(kTexels, kTexels, 1, componentBytes,
                               componentBytes == 4 ? static_cast<const void*>(f.data()) : b.data(),
                               false, true);
}

/// The camera: perspective (45 degrees), off axis, GL's clip space.
glm::mat4 cameraMvp() {
  return perspective(float(kPi / 4.0), 1.0f, 0.5f, 10.0f, Convention::gl) *
         glm::lookAt(glm::vec3(0.4f, 0.5f, 3.0f), glm::vec3(0.0f, 0.0f, 0.3f),
                     glm::vec3(0.0f, 1.0f, 0.0f));
}

// --- The cases -----------------------------------------------------------------------------

struct Case {
  const char* name;
  TessSpacing spacing;
  float level;  // every outer level and the inner one
  float scale, bias;
  bool keepNormals;
  float edgePixels;
};

const char* spacingName(TessSpacing s) {
  return s == TessSpacing::equal           ? "equal_spacing"
         : s == TessSpacing::fractionalOdd ? "fractional_odd_spacing"
                                           : "fractional_even_spacing";
}

TessellatedSurface tessellateTessera(const PatchMesh& m, const SurfaceDerivatives& d,
                                     const Texture2D& height, const Case& c, const glm::mat4& mvp) {
  const Surface s = m.surface(mvp);
  Tessellation<ConstantEdgeFactor, Displace> tess;
  tess.state.tessellator = Tessellator::gpu;
  tess.state.spacing = c.spacing;
  tess.state.innerLevel = c.level;
  tess.edgeFactor = ConstantEdgeFactor{c.level};
  tess.domain.settings.height = sampler2D{&height, Sampler{}};  // trilinear, REPEAT
  tess.domain.settings.scale = c.scale;
  tess.domain.settings.bias = c.bias;
  tess.domain.settings.keepNormals = c.keepNormals;
  tess.domain.mvp = mvp;
  tess.domain.viewport = glm::vec2(float(kSize));
  tess.domain.edgePixels = c.edgePixels;
  PipelineState st;
  st.convention = Convention::gl;
  return tessellateSurface(s, m.indices, &d, tess, st, glm::ivec2(kSize));
}

// --- llvmpipe ------------------------------------------------------------------------------

// techniques::AttributeVS: every attribute, in object space.
const char* kVS = R"(#version 410 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec4 tangent;
layout(location = 3) in vec2 uv0;
layout(location = 4) in vec2 uv1;
layout(location = 5) in vec4 color;
layout(location = 6) in vec3 dpdu;
layout(location = 7) in vec3 dpdv;
uniform mat4 mvp;
out vec3 vPosition, vNormal, vDpdu, vDpdv;
out vec4 vTangent, vColor;
out vec2 vUv0, vUv1;
void main() {
  vPosition = position;
  vNormal = normal;
  vTangent = tangent;
  vUv0 = uv0;
  vUv1 = uv1;
  vColor = color;
  vDpdu = dpdu;
  vDpdv = dpdv;
  gl_Position = mvp * vec4(position, 1.0);
}
)";

// The constant levels (ConstantEdgeFactor, innerLevel), the attributes passed through.
const char* kTCS = R"(#version 410 core
layout(vertices = 3) out;
uniform float level;
in vec3 vPosition[], vNormal[], vDpdu[], vDpdv[];
in vec4 vTangent[], vColor[];
in vec2 vUv0[], vUv1[];
out vec3 tcPosition[], tcNormal[], tcDpdu[], tcDpdv[];
out vec4 tcTangent[], tcColor[];
out vec2 tcUv0[], tcUv1[];
// Outputs may be indexed by gl_InvocationID only (the name itself, not a copy).
#define PASS(name) tc##name[gl_InvocationID] = v##name[gl_InvocationID]
void main() {
  PASS(Position);
  PASS(Normal);
  PASS(Dpdu);
  PASS(Dpdv);
  PASS(Tangent);
  PASS(Color);
  PASS(Uv0);
  PASS(Uv1);
  gl_out[gl_InvocationID].gl_Position = gl_in[gl_InvocationID].gl_Position;
  if (gl_InvocationID == 0) {
    gl_TessLevelOuter[0] = level;
    gl_TessLevelOuter[1] = level;
    gl_TessLevelOuter[2] = level;
    gl_TessLevelInner[0] = level;
  }
}
)";

/// displacement.tese as embedded, its spacing replaced by `s` (it says equal_spacing).
std::string tesSource(TessSpacing s) {
  std::string src = glsl::displacement_tese;
  const std::string from = "equal_spacing";
  const size_t at = src.find("layout(triangles, " + from);
  if (at == std::string::npos)
    throw std::runtime_error("displacement.tese: no `layout(triangles, equal_spacing` line");
  src.replace(at + std::strlen("layout(triangles, "), from.size(), spacingName(s));
  return src;
}

struct VertexGL {
  glm::vec3 position, normal;
  glm::vec4 tangent;
  glm::vec2 uv0, uv1;
  glm::vec4 color;
  glm::vec3 dpdu, dpdv;
};

// One corner the TES emitted, as transform feedback writes it.
struct Captured {
  glm::vec3 position, normal;
  glm::vec2 uv0;
};

struct GLResult {
  std::vector<Captured> corners;  // 3 per triangle, emission order
  uint64_t generated = 0;         // GL_PRIMITIVES_GENERATED
};

class DisplacementGL {
 public:
  explicit DisplacementGL(glref::Context& ctx) : ctx_(ctx), gl_(ctx) {}

  GLResult run(const PatchMesh& m, const SurfaceDerivatives& d, const Texture2D& height,
               const Case& c, const glm::mat4& mvp, size_t expectedTriangles) {
    // tessera's texels and mip chain, level by level.
    const bool bytes = height.format() == Format::r8Unorm;
    std::vector<glref::TextureLevel> levels;
    std::vector<std::vector<glm::vec4>> floats(size_t(height.levels()));
    for (int l = 0; l < height.levels(); ++l) {
      const void* data = nullptr;
      if (bytes) {
        data = height.bytes() + height.level(l).offset;
      } else {
        for (int y = 0; y < height.height(l); ++y)
          for (int x = 0; x < height.width(l); ++x)
            floats[size_t(l)].push_back(height.texel(l, x, y));
        data = floats[size_t(l)].data();
      }
      levels.push_back({height.width(l), height.height(l), data});
    }
    glref::SamplerDesc sd;  // GL_LINEAR_MIPMAP_LINEAR, GL_LINEAR, GL_REPEAT
    const unsigned tex = ctx_.texture2D(levels, bytes ? GL_RGBA8 : GL_RGBA32F, sd);
    ctx_.bindTexture(0, tex);

    std::vector<VertexGL> vertices;
    for (size_t i = 0; i < m.positions.size(); ++i)
      vertices.push_back({m.positions[i], m.normals[i], m.tangents[i], m.uv0[i], m.uv1[i],
                          m.colors[i], d.dpdu[i], d.dpdv[i]});
    GLuint vao = 0, buffers[3] = {0, 0, 0}, q = 0;
    gl_.GenVertexArrays(1, &vao);
    gl_.BindVertexArray(vao);
    gl_.GenBuffers(3, buffers);
    gl_.BindBuffer(GL_ARRAY_BUFFER, buffers[0]);
    gl_.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(VertexGL)), vertices.data(),
                   GL_STATIC_DRAW);
    const struct {
      GLint components;
      size_t offset;
    } attributes[8] = {{3, offsetof(VertexGL, position)}, {3, offsetof(VertexGL, normal)},
                       {4, offsetof(VertexGL, tangent)},  {2, offsetof(VertexGL, uv0)},
                       {2, offsetof(VertexGL, uv1)},      {4, offsetof(VertexGL, color)},
                       {3, offsetof(VertexGL, dpdu)},     {3, offsetof(VertexGL, dpdv)}};
    for (GLuint a = 0; a < 8; ++a) {
      gl_.VertexAttribPointer(a, attributes[a].components, GL_FLOAT, GL_FALSE, sizeof(VertexGL),
                              reinterpret_cast<const void*>(attributes[a].offset));
      gl_.EnableVertexAttribArray(a);
    }
    gl_.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
    gl_.BufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(m.indices.size() * sizeof(uint32_t)),
                   m.indices.data(), GL_STATIC_DRAW);
    // Room to spare, so that more triangles than tessera's show as a count mismatch.
    const size_t capacity = 2 * expectedTriangles + 64;
    gl_.BindBuffer(GL_TRANSFORM_FEEDBACK_BUFFER, buffers[2]);
    gl_.BufferData(GL_TRANSFORM_FEEDBACK_BUFFER, GLsizeiptr(capacity * 3 * sizeof(Captured)),
                   nullptr, GL_STREAM_READ);
    gl_.BindBufferBase(GL_TRANSFORM_FEEDBACK_BUFFER, 0, buffers[2]);
    gl_.GenQueries(1, &q);
    // Nothing is drawn (rasterizer discard), but a draw needs a complete framebuffer: the
    // surfaceless context has no default one.
    const unsigned fb = ctx_.framebuffer(kSize, kSize, glref::ColorFormat::rgba8, false);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, fb);
    gl_.check("the setup");

    const unsigned prog = program(c.spacing);
    gl_.UseProgram(prog);
    gl_.Uniform1i(location(prog, "height"), 0);
    gl_.Uniform1f(location(prog, "scale"), c.scale);
    gl_.Uniform1f(location(prog, "bias"), c.bias);
    gl_.Uniform1i(location(prog, "keepNormals"), c.keepNormals ? 1 : 0);
    gl_.UniformMatrix4fv(location(prog, "mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
    gl_.Uniform2f(location(prog, "viewport"), float(kSize), float(kSize));
    gl_.Uniform1f(location(prog, "edgePixels"), c.edgePixels);
    gl_.Uniform1f(location(prog, "level"), c.level);
    gl_.check("the uniforms");

    gl_.Enable(GL_RASTERIZER_DISCARD);
    gl_.BeginQuery(GL_PRIMITIVES_GENERATED, q);
    gl_.BeginTransformFeedback(GL_TRIANGLES);
    gl_.PatchParameteri(GL_PATCH_VERTICES, 3);
    gl_.DrawElements(GL_PATCHES, GLsizei(m.indices.size()), GL_UNSIGNED_INT, nullptr);
    gl_.EndTransformFeedback();
    gl_.EndQuery(GL_PRIMITIVES_GENERATED);
    gl_.Disable(GL_RASTERIZER_DISCARD);
    GLuint generated = 0;
    gl_.GetQueryObjectuiv(q, GL_QUERY_RESULT, &generated);
    gl_.check("the transform feedback draw");

    GLResult r;
    r.generated = generated;
    r.corners.resize(std::min<size_t>(generated, capacity) * 3);
    gl_.GetBufferSubData(GL_TRANSFORM_FEEDBACK_BUFFER, 0,
                         GLsizeiptr(r.corners.size() * sizeof(Captured)), r.corners.data());
    gl_.check("the read-back");

    gl_.DeleteProgram(prog);
    gl_.DeleteQueries(1, &q);
    gl_.DeleteBuffers(3, buffers);
    gl_.DeleteVertexArrays(1, &vao);
    ctx_.releaseTexture(tex);
    ctx_.releaseFramebuffer(fb);
    return r;
  }

 private:
  GLint location(unsigned prog, const char* name) {
    const GLint l = gl_.GetUniformLocation(prog, name);
    if (l < 0) throw std::runtime_error(std::string("no uniform ") + name + " in the program");
    return l;
  }

  unsigned shader(GLenum type, const std::string& src, const char* what) {
    const unsigned sh = gl_.CreateShader(type);
    const char* p = src.c_str();
    gl_.ShaderSource(sh, 1, &p, nullptr);
    gl_.CompileShader(sh);
    GLint ok = 0;
    gl_.GetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {};
      gl_.GetShaderInfoLog(sh, sizeof log, nullptr, log);
      throw std::runtime_error(std::string(what) + " compile: " + log);
    }
    return sh;
  }

  unsigned program(TessSpacing s) {
    const unsigned prog = gl_.CreateProgram();
    const unsigned shaders[3] = {
        shader(GL_VERTEX_SHADER, kVS, "vertex shader"),
        shader(GL_TESS_CONTROL_SHADER, kTCS, "tessellation control shader"),
        shader(GL_TESS_EVALUATION_SHADER, tesSource(s), "displacement.tese")};
    const char* varyings[3] = {"tePosition", "teNormal", "teUv0"};
    gl_.TransformFeedbackVaryings(prog, 3, varyings, GL_INTERLEAVED_ATTRIBS);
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

// --- The comparison ------------------------------------------------------------------------

/// Distance in ulps between two floats of the same sign (a large number across signs).
int64_t ulps(float a, float b) {
  int32_t ia, ib;
  std::memcpy(&ia, &a, 4);
  std::memcpy(&ib, &b, 4);
  if (ia < 0) ia = int32_t(0x80000000u - uint32_t(ia));
  if (ib < 0) ib = int32_t(0x80000000u - uint32_t(ib));
  return std::llabs(int64_t(ia) - int64_t(ib));
}

double angleDegrees(glm::vec3 a, glm::vec3 b) {
  // atan2 of |a x b| and a . b keeps small angles accurate.
  const glm::dvec3 x(a), y(b);
  return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y)) * 180.0 / kPi;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(p * double(v.size())))];
}

/// The tolerances of one height-map format (the file comment). A position may differ by
/// `position` plus `height` of the map's range times `scale`.
struct Tolerance {
  double position, height, positionP99, heightP99;
  double normalDegrees, normalP99Degrees;
  int64_t uvUlps = 1;
  double maxPosition(float scale) const { return position + height * double(scale); }
  double p99Position(float scale) const { return positionP99 + heightP99 * double(scale); }
};
constexpr Tolerance kFloatTolerance{1e-6, 0.0, 2.5e-7, 0.0, 1e-3, 2e-4};
constexpr Tolerance kByteTolerance{1e-6, 1.5 / 255.0, 1e-6, 1.1 / 255.0, 3.5, 2.5};

/// lambda as Displace computes it (displacement.h), at `p` with tangent vectors dpdu, dpdv: for
/// the printed range only.
float lambdaAt(const glm::mat4& mvp, float edgePixels, glm::vec3 p, glm::vec3 dpdu,
               glm::vec3 dpdv) {
  const glm::vec4 c = mvp * glm::vec4(p, 1.0f);
  auto pixelsPerUnit = [&](glm::vec3 d) {
    const glm::vec4 cd = mvp * glm::vec4(d, 0.0f);
    return glm::length(0.5f * float(kSize) * (glm::vec2(cd) * c.w - glm::vec2(c) * cd.w) /
                       (c.w * c.w));
  };
  const float footprint =
      std::max(edgePixels / pixelsPerUnit(dpdu), edgePixels / pixelsPerUnit(dpdv)) * kTexels;
  return footprint > 1.0f ? std::log2(footprint) : 0.0f;
}

class DisplacementLlvmpipe : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    ctx_ = glref::Context::create(&why);
    if (!ctx_) TESSERA_NO_GL_REFERENCE(why);
    if (ctx_->majorVersion() < 4)
      TESSERA_NO_GL_REFERENCE("tessellation needs OpenGL 4.0, got " + ctx_->version());
  }

  void compare(const Texture2D& height, const char* format, const Tolerance& tol, const Case& c) {
    const PatchMesh mesh = cylinderSection();
    const SurfaceDerivatives d = surfaceDerivatives(mesh.positions, mesh.uv0, mesh.indices);
    const glm::mat4 mvp = cameraMvp();
    const TessellatedSurface t = tessellateTessera(mesh, d, height, c, mvp);
    const size_t triangles = t.indices.size() / 3;
    DisplacementGL gl(*ctx_);
    const GLResult r = gl.run(mesh, d, height, c, mvp, triangles);
    const std::string what = std::string(format) + ", " + spacingName(c.spacing) + ", " + c.name;

    EXPECT_EQ(r.generated, triangles) << what << ": GL_PRIMITIVES_GENERATED against tessera";
    ASSERT_EQ(r.corners.size(), t.indices.size()) << what << ": corners captured";
    ASSERT_EQ(t.normals.size(), t.positions.size());
    ASSERT_EQ(t.texcoords[0].size(), t.positions.size());

    const double pTol = tol.maxPosition(c.scale), nTol = tol.normalDegrees;
    std::vector<double> dp, dn;
    int64_t uvMax = 0;
    size_t uvSame = 0, uvWithin = 0, pWithin = 0, nWithin = 0, reported = 0;
    double pMax = 0, nMax = 0, displacedMin = 1e30, displacedMax = -1e30;
    size_t pArg = 0, nArg = 0;
    for (size_t k = 0; k < t.indices.size(); ++k) {
      const uint32_t v = t.indices[k];
      const Captured& g = r.corners[k];
      const glm::vec2 uv = t.texcoords[0][v];
      const int64_t du = std::max(ulps(uv.x, g.uv0.x), ulps(uv.y, g.uv0.y));
      uvMax = std::max(uvMax, du);
      uvSame += du == 0;
      uvWithin += du <= tol.uvUlps;
      const double p = glm::length(glm::dvec3(t.positions[v]) - glm::dvec3(g.position));
      const double n = angleDegrees(t.normals[v], g.normal);
      dp.push_back(p);
      dn.push_back(n);
      if (p > pMax) pMax = p, pArg = k;
      if (n > nMax) nMax = n, nArg = k;
      pWithin += p <= pTol;
      nWithin += n <= nTol;
      // How far the displacement moved the point, radially (the cylinder's radius is 1).
      const double radial = glm::length(glm::dvec2(t.positions[v].x, t.positions[v].z));
      displacedMin = std::min(displacedMin, radial - 1.0);
      displacedMax = std::max(displacedMax, radial - 1.0);
      if ((du > tol.uvUlps || p > pTol || n > nTol) && reported++ < 6) {
        ADD_FAILURE() << std::setprecision(9) << what << ": triangle " << k / 3 << " corner "
                      << k % 3 << " uv (" << uv.x << ", " << uv.y << "): tessera position ("
                      << t.positions[v].x << ", " << t.positions[v].y << ", " << t.positions[v].z
                      << ") normal (" << t.normals[v].x << ", " << t.normals[v].y << ", "
                      << t.normals[v].z << "); llvmpipe uv (" << g.uv0.x << ", " << g.uv0.y
                      << ") position (" << g.position.x << ", " << g.position.y << ", "
                      << g.position.z << ") normal (" << g.normal.x << ", " << g.normal.y << ", "
                      << g.normal.z << "): " << p << " apart, " << n << " degrees";
      }
    }
    const size_t corners = t.indices.size();
    const double p99 = percentile(dp, 0.99), n99 = percentile(dn, 0.99);
    EXPECT_EQ(uvWithin, corners) << what << ": TEXCOORD_0 within " << tol.uvUlps << " ulp";
    EXPECT_EQ(pWithin, corners) << what << ": positions within " << pTol;
    EXPECT_EQ(nWithin, corners) << what << ": normals within " << nTol << " degrees";
    EXPECT_LE(p99, tol.p99Position(c.scale)) << what << ": 99th percentile of the positions";
    EXPECT_LE(n99, tol.normalP99Degrees) << what << ": 99th percentile of the normal angles";
    EXPECT_GT(displacedMax - displacedMin, 0.5 * double(c.scale)) << what << ": displaced?";

    // lambda at the mesh's vertices; and, where it is not 0, the control: tessera at lambda 0
    // must be far from llvmpipe, or this case would not test the level of detail.
    float lambdaMin = 1e30f, lambdaMax = 0.0f;
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      const float l = lambdaAt(mvp, c.edgePixels, mesh.positions[i], d.dpdu[i], d.dpdv[i]);
      lambdaMin = std::min(lambdaMin, l);
      lambdaMax = std::max(lambdaMax, l);
    }
    double lambda0 = 0.0;
    if (c.edgePixels > 0.0f) {
      Case flat = c;
      flat.edgePixels = 0.0f;
      const TessellatedSurface f = tessellateTessera(mesh, d, height, flat, mvp);
      for (size_t k = 0; k < f.indices.size() && k < r.corners.size(); ++k)
        lambda0 = std::max(lambda0, glm::length(glm::dvec3(f.positions[f.indices[k]]) -
                                                glm::dvec3(r.corners[k].position)));
      EXPECT_GT(lambda0, 10.0 * pTol) << what << ": the level of detail makes no difference";
    }

    auto uvAt = [&](size_t k) { return t.texcoords[0][t.indices[k]]; };
    std::cout << std::setprecision(3) << what << ": lambda " << lambdaMin << " to " << lambdaMax
              << " at the mesh's vertices; " << triangles << " triangles (GL_PRIMITIVES_GENERATED "
              << r.generated << "), " << corners << " corners; radial displacement " << displacedMin
              << " to " << displacedMax << "; TEXCOORD_0 identical " << uvSame << ", max " << uvMax
              << " ulp; position difference max " << pMax << " (at uv " << uvAt(pArg).x << ", "
              << uvAt(pArg).y << "), p99 " << p99 << ", median " << percentile(dp, 0.5)
              << ", within " << pTol << ": " << pWithin << "; normal angle max " << nMax
              << " deg (at uv " << uvAt(nArg).x << ", " << uvAt(nArg).y << "), p99 " << n99
              << ", median " << percentile(dn, 0.5) << ", within " << nTol << ": " << nWithin;
    if (c.edgePixels > 0.0f) std::cout << "; tessera at lambda 0 would be " << lambda0 << " away";
    std::cout << "\n";
  }

  void compareAll(int componentBytes, const char* format, const Tolerance& tol) {
    const Texture2D height = heightMap(componentBytes);
    const Case cases[] = {
        {"level 4, scale 0.15, bias -0.05, normals from the map, lambda 0", TessSpacing::equal,
         4.0f, 0.15f, -0.05f, false, 0.0f},
        {"level 7.5, scale 0.15, bias -0.05, normals from the map, lambda 0", TessSpacing::equal,
         7.5f, 0.15f, -0.05f, false, 0.0f},
        {"level 7.5, scale 0.15, bias -0.05, keepNormals, lambda 0", TessSpacing::equal, 7.5f,
         0.15f, -0.05f, true, 0.0f},
        {"level 4, scale 0.15, bias 0.03, normals from the map, edgePixels 8", TessSpacing::equal,
         4.0f, 0.15f, 0.03f, false, 8.0f},
        {"level 7.5, scale 0.15, bias 0.03, keepNormals, edgePixels 8", TessSpacing::equal, 7.5f,
         0.15f, 0.03f, true, 8.0f},
        {"level 5.3, scale 0.1, bias 0, normals from the map, edgePixels 12",
         TessSpacing::fractionalOdd, 5.3f, 0.1f, 0.0f, false, 12.0f},
    };
    for (const Case& c : cases) compare(height, format, tol, c);
  }

  std::unique_ptr<glref::Context> ctx_;
};

}  // namespace

TEST_F(DisplacementLlvmpipe, FloatHeightMap) { compareAll(4, "r32Float", kFloatTolerance); }

TEST_F(DisplacementLlvmpipe, ByteHeightMap) { compareAll(1, "r8Unorm", kByteTolerance); }
