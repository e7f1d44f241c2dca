// The GPU oracle: the machine's OpenGL (Mesa llvmpipe), headless, through EGL's surfaceless
// platform.
//
// Tests and benchmarks render the same picture with tessera and with a real OpenGL driver and
// compare. This is a thin harness over OpenGL: it knows nothing of scenes, it makes offscreen
// framebuffers, programs, meshes and textures, draws with an explicit DrawState and reads pixels
// back. Names and semantics are the GL spec's; where the harness decides something (row order of
// read-backs, which state a draw sets), the comment says so.
//
// No display and no window system are needed: the context is created on
// eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, ...) and made current with no surface
// (EGL_KHR_surfaceless_context); everything renders into framebuffer objects. Only libEGL is
// linked; every GL entry point is resolved with eglGetProcAddress, so there is no libGL/libOpenGL
// dependency. Only OpenGL 3.3 core functions are used, so a 3.3 fallback context works too.
//
// Threads: llvmpipe reads the environment variable LP_NUM_THREADS (its rasterizer thread count,
// default: the number of CPUs) when the EGL display is initialised, i.e. in the first
// Context::create() of the process, or the first one after every Context was destroyed. To compare
// speed with tessera at equal thread counts, setenv("LP_NUM_THREADS", "N", 1) before create().
// GALLIUM_DRIVER=softpipe selects Mesa's softpipe instead (GL 3.3 core at most, single-threaded).
//
// Conventions that matter when comparing with a CPU rasterizer:
//   - Window coordinates are GL's: origin at the lower left, y up. llvmpipe owns the left and
//     bottom edges of the picture for pixel centres exactly on an edge.
//   - Read-backs are flipped into top-row-first order (row 0 = top of the picture); uploads are not
//     (row 0 of a TextureLevel is GL's texel row t = 0). See each function.
//
// Errors: methods throw std::invalid_argument for misuse (unknown handle, wrong sizes) and
// std::runtime_error for GL failures (compile/link logs, glGetError after an upload, draw or
// framebuffer creation, framebuffer incompleteness), naming the GL call. Only create() does not
// throw: it returns nullptr with the reason.
//
// A Context is used from one thread at a time; every method makes it current on the calling thread
// first (so several Contexts may coexist, and a Context may move between threads if the previous
// thread is done with it).
#pragma once

#include <GL/glcorearb.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace tessera::glref {

/// Colour attachment formats of framebuffer(): GL_RGBA8, GL_SRGB8_ALPHA8, GL_RGBA32F, GL_R32UI.
enum class ColorFormat { rgba8, srgb8Alpha8, rgba32f, r32ui };

/// One vertex attribute inside the interleaved vertex buffer of a MeshDesc.
struct Attribute {
  unsigned location;   ///< layout(location = ...) in the vertex shader
  int components;      ///< 1..4
  size_t offsetBytes;  ///< from the start of a vertex
  /// false: float components, glVertexAttribPointer(GL_FLOAT, normalized = GL_FALSE).
  /// true: uint components, glVertexAttribIPointer(GL_UNSIGNED_INT), for `in uint/uvecN`.
  bool integer = false;
};

/// A mesh: one interleaved vertex buffer, optional 32-bit indices, one primitive mode.
struct MeshDesc {
  const void* vertices;
  size_t vertexBytes;
  size_t strideBytes;
  std::vector<Attribute> attributes;
  /// nullptr: glDrawArrays(mode, 0, vertexCount); else glDrawElements(mode, indexCount,
  /// GL_UNSIGNED_INT). Primitive restart is off.
  const uint32_t* indices = nullptr;
  size_t indexCount = 0;
  uint32_t vertexCount = 0;  ///< for glDrawArrays
  /// GL_TRIANGLES, GL_TRIANGLE_STRIP or GL_TRIANGLE_FAN (other GL modes are passed through).
  GLenum mode = GL_TRIANGLES;
};

/// Every piece of fixed-function state that draw() sets, each time, from its defaults (which are
/// GL's). State not listed here (stencil, polygon mode, colour mask...) is left as GL's default
/// unless the caller changes it with raw GL (see proc()).
struct DrawState {
  bool depthTest = false, depthWrite = true;
  GLenum depthFunc = GL_LESS;
  /// glBlendFuncSeparate(srcRGB, dstRGB, srcAlpha, dstAlpha), glBlendEquationSeparate. Blending is
  /// ignored by GL for the r32ui format.
  bool blend = false;
  GLenum srcRGB = GL_ONE, dstRGB = GL_ZERO, srcAlpha = GL_ONE, dstAlpha = GL_ZERO;
  GLenum equationRGB = GL_FUNC_ADD, equationAlpha = GL_FUNC_ADD;
  bool cull = false;
  GLenum cullFace = GL_BACK;
  GLenum frontFace = GL_CCW;  ///< in GL window coordinates (y up)
  /// glProvokingVertex(GL_FIRST_VERTEX_CONVENTION) when true, GL_LAST_VERTEX_CONVENTION (GL's
  /// default) when false: which vertex a `flat` varying comes from.
  bool provokingFirst = false;
  /// glScissor(x, y, width, height), GL window coordinates (lower-left origin).
  bool scissor = false;
  int scissorBox[4] = {0, 0, 0, 0};
  /// glViewport(x, y, width, height), lower-left origin; {0,0,0,0} = the whole framebuffer.
  int viewport[4] = {0, 0, 0, 0};
};

/// One mip level: width * height texels, tightly packed rows (4 bytes per texel for RGBA8/sRGB,
/// 16, four floats, for RGBA32F/RGBA16F). Row 0 of `data` is uploaded first, which GL calls texel
/// row t = 0, the *bottom* of a 2D texture when it is drawn the usual way (t = 0 at the bottom). If
/// your image is stored top row first, flip it or sample with t' = 1 - t; that choice is the
/// caller's. For cube faces, row 0 is tc = 0 of the spec's face table (OpenGL 4.6, 8.13), which is
/// how cube-map face images are conventionally stored, top row first, with no flip.
struct TextureLevel {
  int width, height;
  const void* data;
};

/// Sampler state, set as texture parameters (names are the GL_TEXTURE_* parameter names).
struct SamplerDesc {
  GLenum minFilter = GL_LINEAR_MIPMAP_LINEAR, magFilter = GL_LINEAR;
  GLenum wrapS = GL_REPEAT, wrapT = GL_REPEAT, wrapR = GL_REPEAT;
  /// > 1 sets GL_TEXTURE_MAX_ANISOTROPY (core in 4.6, else GL_EXT_texture_filter_anisotropic;
  /// throws if neither is there).
  float maxAnisotropy = 1.0f;
  float lodBias = 0;  ///< GL_TEXTURE_LOD_BIAS
  float minLod = -1000, maxLod = 1000;
  /// GL_TEXTURE_CUBE_MAP_SEAMLESS. This is global state in GL, not a texture parameter:
  /// bindTexture(unit, cube, true) applies the value of the texture it binds, so the last cube
  /// texture bound before a draw decides for all of them.
  bool seamlessCube = true;
  float border[4] = {0, 0, 0, 0};  ///< GL_TEXTURE_BORDER_COLOR, for GL_CLAMP_TO_BORDER
};

/// An OpenGL context with nothing on screen. Handles (unsigned) returned by the methods are GL
/// object names: program(), texture*() and framebuffer() return the program, texture and
/// framebuffer names; mesh() returns the vertex array name. 0 is never a valid handle.
class Context {
 public:
  /// Creates an EGL surfaceless display (eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA,
  /// EGL_DEFAULT_DISPLAY, nullptr)), binds EGL_OPENGL_API, creates an OpenGL 4.5 core context
  /// (falling back to 4.3, then 3.3 core), makes it current with no surface and loads the GL
  /// functions. Returns nullptr and fills *why (e.g. "no EGL display") when anything is
  /// unavailable; never throws.
  static std::unique_ptr<Context> create(std::string* why = nullptr);
  /// The same on EGL device `device` of devices() (EGL_EXT_device_enumeration and
  /// EGL_EXT_platform_device: a GPU driver's OpenGL, say, beside llvmpipe) instead of the
  /// surfaceless display. nullptr with *why when there is no such device or it gives no context.
  static std::unique_ptr<Context> create(int device, std::string* why);
  /// The EGL devices of the machine, in eglQueryDevicesEXT's order, each described by its DRM
  /// device file or its extensions ("EGL_MESA_device_software" for Mesa's software device).
  /// Empty, with *why, when EGL cannot enumerate devices.
  static std::vector<std::string> devices(std::string* why = nullptr);
  /// Deletes every object made here, destroys the context and, when it was the last Context of the
  /// process (the surfaceless display is one per process), calls eglTerminate.
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  std::string renderer() const;  ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string version() const;   ///< GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  int majorVersion() const;      ///< GL_MAJOR_VERSION of the context obtained
  int minorVersion() const;      ///< GL_MINOR_VERSION
  bool hasExtension(const char* name) const;  ///< in glGetStringi(GL_EXTENSIONS, i)

  // --- Programs -------------------------------------------------------------------------------
  /// Compiles and links a vertex + fragment program. Throws std::runtime_error with the info log
  /// and the failing stage ("vertex shader", "fragment shader", "link") on failure.
  unsigned program(const std::string& vertexSource, const std::string& fragmentSource);
  /// Uniform setters (glUniform* on `program`). A name that has no location (not declared, or
  /// unused and removed by the compiler) throws std::invalid_argument, so a typo never silently
  /// produces a wrong reference; ask hasUniform() first for optional ones. Samplers: set their
  /// texture unit with the int overload (or use layout(binding = N) in GLSL 4.20+).
  bool hasUniform(unsigned program, const char* name);
  void setUniform(unsigned program, const char* name, float v);
  void setUniform(unsigned program, const char* name, int v);
  void setUniformUInt(unsigned program, const char* name, unsigned v);
  void setUniform(unsigned program, const char* name, const float* vec4);  ///< vec4
  void setUniformVec2(unsigned program, const char* name, const float* v2);
  void setUniformVec3(unsigned program, const char* name, const float* v3);
  void setUniformIVec4(unsigned program, const char* name, const int* v4);
  void setUniformMat3(unsigned program, const char* name, const float* m9);   ///< column-major
  void setUniformMat4(unsigned program, const char* name, const float* m16);  ///< column-major

  // --- Meshes ---------------------------------------------------------------------------------
  /// A vertex array object with its vertex buffer and optional index buffer (GL_STATIC_DRAW,
  /// copied now: desc's pointers need not outlive the call). Returns the VAO name.
  unsigned mesh(const MeshDesc& desc);

  // --- Textures -------------------------------------------------------------------------------
  /// A 2D texture; internalFormat is GL_RGBA8 or GL_SRGB8_ALPHA8 (data: RGBA bytes) or GL_RGBA32F
  /// or GL_RGBA16F (data: RGBA floats). Every mip level is given explicitly, level i of size
  /// max(1, w0 >> i) x max(1, h0 >> i): there is no glGenerateMipmap, whose content is
  /// implementation-defined. GL_TEXTURE_BASE_LEVEL = 0, GL_TEXTURE_MAX_LEVEL = levels - 1, so a
  /// partial chain is complete. Returns the texture name.
  unsigned texture2D(const std::vector<TextureLevel>& levels, GLenum internalFormat,
                     const SamplerDesc& s);
  /// A cube map; faces in the order +X, -X, +Y, -Y, +Z, -Z (GL_TEXTURE_CUBE_MAP_POSITIVE_X + f),
  /// faces[f] is that face's mip chain (square levels, the same count on every face).
  unsigned textureCube(const std::vector<std::vector<TextureLevel>>& faces, GLenum internalFormat,
                       const SamplerDesc& s);
  /// glActiveTexture(GL_TEXTURE0 + unit), glBindTexture(GL_TEXTURE_2D or GL_TEXTURE_CUBE_MAP).
  /// texture 0 unbinds. Binding a cube map also sets GL_TEXTURE_CUBE_MAP_SEAMLESS from its
  /// SamplerDesc (see SamplerDesc::seamlessCube).
  void bindTexture(unsigned unit, unsigned texture, bool cube = false);

  // --- Framebuffers ---------------------------------------------------------------------------
  /// An offscreen framebuffer object: one colour renderbuffer (GL_COLOR_ATTACHMENT0, the draw and
  /// read buffer) of `color` format and, when `depth`, a GL_DEPTH_COMPONENT32F renderbuffer.
  /// Single-sampled. GL_FRAMEBUFFER_SRGB is enabled, so an srgb8Alpha8 framebuffer stores the sRGB
  /// encoding of the linear colours that shaders, blending and clears produce (blending happens in
  /// linear space). Throws if the framebuffer is not complete.
  unsigned framebuffer(int width, int height, ColorFormat color, bool depth);
  int width(unsigned framebuffer) const;
  int height(unsigned framebuffer) const;
  /// Clears the whole framebuffer (scissor off, all channels written): colour to rgba (linear; an
  /// srgb8Alpha8 target stores its encoding; an r32ui target gets uint(rgba[0])), depth to
  /// `depth` when there is a depth attachment.
  void clear(unsigned framebuffer, const float rgba[4], float depth = 1.0f);
  /// Sets DrawState, binds `framebuffer`, `program` and `mesh`, and issues the mesh's one draw
  /// call. Textures stay as bound by bindTexture(). Throws with the GL error if the draw fails.
  void draw(unsigned framebuffer, unsigned program, unsigned mesh, const DrawState& state);
  /// glFinish: waits until every command so far has executed (llvmpipe: rasterizer threads done).
  void finish();

  // --- Read-backs -----------------------------------------------------------------------------
  /// All read-backs return width * height pixels with rows TOP ROW FIRST (flipped from GL's
  /// bottom-up glReadPixels order), so element (x, y) is at [y * width + x] with y = 0 the top of
  /// the picture. Each one requires the matching format and throws std::invalid_argument otherwise.
  /// readRGBA8: rgba8 or srgb8Alpha8 framebuffers; returns the stored bytes (for sRGB, the
  /// encoded values, not decoded to linear), 4 per pixel.
  std::vector<uint8_t> readRGBA8(unsigned framebuffer);
  std::vector<float> readRGBA32F(unsigned framebuffer);   ///< rgba32f, 4 floats per pixel
  std::vector<uint32_t> readR32UI(unsigned framebuffer);  ///< r32ui, one uint per pixel
  /// The depth attachment's window-space depth (0..1), one float per pixel; throws without one.
  std::vector<float> readDepth(unsigned framebuffer);

  // --- Timing ---------------------------------------------------------------------------------
  /// Times `frame` (which issues GL commands, e.g. clear() + draw()): one untimed warm-up call and
  /// glFinish, then `repeats` calls each followed by glFinish, timed with std::chrono::steady_clock
  /// around the call and its glFinish. Returns each frame's milliseconds, in order. No statistics:
  /// the caller decides (median, min...).
  std::vector<double> timeFrames(int repeats, const std::function<void()>& frame);

  // --- Releasing (optional: the destructor releases everything) ------------------------------
  void releaseProgram(unsigned program);
  void releaseMesh(unsigned mesh);
  void releaseTexture(unsigned texture);
  void releaseFramebuffer(unsigned framebuffer);

  // --- Raw GL ---------------------------------------------------------------------------------
  /// eglGetProcAddress(name), for GL calls the harness does not wrap (cast to the PFNGL...PROC type
  /// of glcorearb.h). State the caller changes this way persists unless draw() sets it; a GL error
  /// the caller leaves pending is reported by the next wrapped call as "pending before ...".
  void* proc(const char* name) const;

 private:
  struct Impl;
  explicit Context(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::glref
