// tessera::glref: an OpenGL context on EGL's surfaceless platform (see glref.h).
#include "tessera/glref/glref.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace tessera::glref {

namespace {

// Every GL function the harness calls, all of them OpenGL 3.3 core, resolved with
// eglGetProcAddress (EGL 1.5 / EGL_KHR_get_all_proc_addresses return core functions too).
#define TESSERA_GLREF_FUNCTIONS(X)                               \
  X(PFNGLGETERRORPROC, glGetError)                               \
  X(PFNGLGETSTRINGPROC, glGetString)                             \
  X(PFNGLGETSTRINGIPROC, glGetStringi)                           \
  X(PFNGLGETINTEGERVPROC, glGetIntegerv)                         \
  X(PFNGLFINISHPROC, glFinish)                                   \
  X(PFNGLENABLEPROC, glEnable)                                   \
  X(PFNGLDISABLEPROC, glDisable)                                 \
  X(PFNGLPIXELSTOREIPROC, glPixelStorei)                         \
  X(PFNGLCREATESHADERPROC, glCreateShader)                       \
  X(PFNGLSHADERSOURCEPROC, glShaderSource)                       \
  X(PFNGLCOMPILESHADERPROC, glCompileShader)                     \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv)                         \
  X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)               \
  X(PFNGLDELETESHADERPROC, glDeleteShader)                       \
  X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                     \
  X(PFNGLATTACHSHADERPROC, glAttachShader)                       \
  X(PFNGLDETACHSHADERPROC, glDetachShader)                       \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram)                         \
  X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                       \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog)             \
  X(PFNGLDELETEPROGRAMPROC, glDeleteProgram)                     \
  X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)           \
  X(PFNGLUNIFORM1FPROC, glUniform1f)                             \
  X(PFNGLUNIFORM1IPROC, glUniform1i)                             \
  X(PFNGLUNIFORM1UIPROC, glUniform1ui)                           \
  X(PFNGLUNIFORM2FVPROC, glUniform2fv)                           \
  X(PFNGLUNIFORM3FVPROC, glUniform3fv)                           \
  X(PFNGLUNIFORM4FVPROC, glUniform4fv)                           \
  X(PFNGLUNIFORM4IVPROC, glUniform4iv)                           \
  X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv)               \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)               \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays)                 \
  X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                 \
  X(PFNGLDELETEVERTEXARRAYSPROC, glDeleteVertexArrays)           \
  X(PFNGLGENBUFFERSPROC, glGenBuffers)                           \
  X(PFNGLBINDBUFFERPROC, glBindBuffer)                           \
  X(PFNGLBUFFERDATAPROC, glBufferData)                           \
  X(PFNGLDELETEBUFFERSPROC, glDeleteBuffers)                     \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray) \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer)         \
  X(PFNGLVERTEXATTRIBIPOINTERPROC, glVertexAttribIPointer)       \
  X(PFNGLGENTEXTURESPROC, glGenTextures)                         \
  X(PFNGLBINDTEXTUREPROC, glBindTexture)                         \
  X(PFNGLDELETETEXTURESPROC, glDeleteTextures)                   \
  X(PFNGLACTIVETEXTUREPROC, glActiveTexture)                     \
  X(PFNGLTEXIMAGE2DPROC, glTexImage2D)                           \
  X(PFNGLTEXPARAMETERIPROC, glTexParameteri)                     \
  X(PFNGLTEXPARAMETERFPROC, glTexParameterf)                     \
  X(PFNGLTEXPARAMETERFVPROC, glTexParameterfv)                   \
  X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)                 \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer)                 \
  X(PFNGLDELETEFRAMEBUFFERSPROC, glDeleteFramebuffers)           \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer) \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus)   \
  X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)               \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer)               \
  X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)         \
  X(PFNGLDELETERENDERBUFFERSPROC, glDeleteRenderbuffers)         \
  X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)                         \
  X(PFNGLREADBUFFERPROC, glReadBuffer)                           \
  X(PFNGLREADPIXELSPROC, glReadPixels)                           \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv)                     \
  X(PFNGLCLEARBUFFERUIVPROC, glClearBufferuiv)                   \
  X(PFNGLCOLORMASKPROC, glColorMask)                             \
  X(PFNGLDEPTHFUNCPROC, glDepthFunc)                             \
  X(PFNGLDEPTHMASKPROC, glDepthMask)                             \
  X(PFNGLBLENDFUNCSEPARATEPROC, glBlendFuncSeparate)             \
  X(PFNGLBLENDEQUATIONSEPARATEPROC, glBlendEquationSeparate)     \
  X(PFNGLCULLFACEPROC, glCullFace)                               \
  X(PFNGLFRONTFACEPROC, glFrontFace)                             \
  X(PFNGLPROVOKINGVERTEXPROC, glProvokingVertex)                 \
  X(PFNGLSCISSORPROC, glScissor)                                 \
  X(PFNGLVIEWPORTPROC, glViewport)                               \
  X(PFNGLDRAWARRAYSPROC, glDrawArrays)                           \
  X(PFNGLDRAWELEMENTSPROC, glDrawElements)

struct GL {
#define TESSERA_GLREF_MEMBER(type, name) type name = nullptr;
  TESSERA_GLREF_FUNCTIONS(TESSERA_GLREF_MEMBER)
#undef TESSERA_GLREF_MEMBER
};

const char* eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return "unknown EGL error";
  }
}

const char* glErrorName(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM:
      return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
      return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
      return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
      return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
      return "GL_OUT_OF_MEMORY";
    case GL_STACK_UNDERFLOW:
      return "GL_STACK_UNDERFLOW";
    case GL_STACK_OVERFLOW:
      return "GL_STACK_OVERFLOW";
    default:
      return "unknown GL error";
  }
}

const char* framebufferStatusName(GLenum s) {
  switch (s) {
    case GL_FRAMEBUFFER_UNDEFINED:
      return "GL_FRAMEBUFFER_UNDEFINED";
    case GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT:
      return "GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT";
    case GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER:
      return "GL_FRAMEBUFFER_INCOMPLETE_DRAW_BUFFER";
    case GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER:
      return "GL_FRAMEBUFFER_INCOMPLETE_READ_BUFFER";
    case GL_FRAMEBUFFER_UNSUPPORTED:
      return "GL_FRAMEBUFFER_UNSUPPORTED";
    case GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE:
      return "GL_FRAMEBUFFER_INCOMPLETE_MULTISAMPLE";
    case GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS:
      return "GL_FRAMEBUFFER_INCOMPLETE_LAYER_TARGETS";
    default:
      return "unknown framebuffer status";
  }
}

// True when the space-separated extension list `list` contains `name` as a whole word.
bool hasWord(const char* list, const char* name) {
  if (!list) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  }
  return false;
}

// The surfaceless display is one per process: eglGetPlatformDisplayEXT returns the same handle
// every time, and eglTerminate would terminate it under every other Context. So displays are
// counted and terminated with the last Context.
// Device displays (Context::create(device, ...)) are counted the same way, one per device.
std::mutex displayMutex;
struct SharedDisplay {
  EGLDisplay display = EGL_NO_DISPLAY;
  int users = 0;
};
std::map<int, SharedDisplay> sharedDisplays;  // by device; -1: the surfaceless display

// The EGL devices (eglQueryDevicesEXT), or the reason there are none.
std::vector<EGLDeviceEXT> eglDevices(std::string& why) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client || !(hasWord(client, "EGL_EXT_device_enumeration") ||
                   hasWord(client, "EGL_EXT_device_base"))) {
    why = "EGL_EXT_device_enumeration not supported";
    return {};
  }
  auto query =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (!query) {
    why = "no eglQueryDevicesEXT";
    return {};
  }
  EGLint n = 0;
  if (!query(0, nullptr, &n) || n <= 0) {
    why = "eglQueryDevicesEXT found no device";
    return {};
  }
  std::vector<EGLDeviceEXT> d(static_cast<size_t>(n));
  if (!query(n, d.data(), &n)) {
    why = std::string("eglQueryDevicesEXT: ") + eglErrorName(eglGetError());
    return {};
  }
  d.resize(size_t(n));
  return d;
}

struct Framebuffer {
  GLuint fbo = 0, color = 0, depth = 0;
  int width = 0, height = 0;
  ColorFormat format = ColorFormat::rgba8;
};

struct Mesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLenum mode = GL_TRIANGLES;
  GLsizei count = 0;
  bool indexed = false;
};

struct Texture {
  bool cube = false;
  bool seamless = true;
};

}  // namespace

struct Context::Impl {
  std::string create(int device);
  void destroy();
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  bool displayCounted = false;  // this Context holds one count of the shared display
  int device = -1;              // its key in sharedDisplays
  GL gl;
  int major = 0, minor = 0;
  std::unordered_set<GLuint> programs;
  std::unordered_map<GLuint, Mesh> meshes;
  std::unordered_map<GLuint, Texture> textures;
  std::unordered_map<GLuint, Framebuffer> framebuffers;

  // Makes the context current on this thread if it is not (cheap when it is).
  void current() const {
    if (eglGetCurrentContext() == context) return;
    if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context))
      throw std::runtime_error(std::string("glref: eglMakeCurrent: ") +
                               eglErrorName(eglGetError()));
  }

  // current(), and refuses to run on top of a GL error left by the caller's own GL calls, which
  // would otherwise be reported as ours.
  void begin(const char* what) const {
    current();
    std::string errors;
    for (GLenum e; (e = gl.glGetError()) != GL_NO_ERROR;) {
      errors += errors.empty() ? "" : ", ";
      errors += glErrorName(e);
    }
    if (!errors.empty())
      throw std::runtime_error(std::string("glref: GL error pending before ") + what +
                               " (from earlier raw GL calls): " + errors);
  }

  // Throws std::runtime_error naming `call` when GL recorded an error.
  void check(const char* call) const {
    std::string errors;
    for (GLenum e; (e = gl.glGetError()) != GL_NO_ERROR;) {
      errors += errors.empty() ? "" : ", ";
      errors += glErrorName(e);
    }
    if (!errors.empty()) throw std::runtime_error(std::string("glref: ") + call + ": " + errors);
  }

  const Framebuffer& framebuffer(unsigned name) const {
    auto it = framebuffers.find(name);
    if (it == framebuffers.end())
      throw std::invalid_argument("glref: unknown framebuffer " + std::to_string(name));
    return it->second;
  }

  void requireProgram(unsigned name) const {
    if (!programs.count(name))
      throw std::invalid_argument("glref: unknown program " + std::to_string(name));
  }

  // glUseProgram(program) and the location of `name`; throws when it has none.
  GLint uniform(unsigned program, const char* name) const {
    begin("setUniform");
    requireProgram(program);
    GLint loc = gl.glGetUniformLocation(program, name);
    if (loc < 0)
      throw std::invalid_argument(std::string("glref: uniform '") + name +
                                  "' not found in program " + std::to_string(program) +
                                  " (not declared, or unused and removed by the compiler)");
    gl.glUseProgram(program);
    return loc;
  }

  GLuint compile(GLenum stage, const std::string& source) const {
    const char* stageName = stage == GL_VERTEX_SHADER ? "vertex shader" : "fragment shader";
    GLuint shader = gl.glCreateShader(stage);
    if (!shader) throw std::runtime_error(std::string("glref: glCreateShader(") + stageName + ")");
    const char* text = source.c_str();
    const GLint length = GLint(source.size());
    gl.glShaderSource(shader, 1, &text, &length);
    gl.glCompileShader(shader);
    GLint ok = GL_FALSE, logLength = 0;
    gl.glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
      gl.glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &logLength);
      std::string log(size_t(logLength > 0 ? logLength : 1), '\0');
      gl.glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
      gl.glDeleteShader(shader);
      throw std::runtime_error(std::string("glref: ") + stageName + " compile failed:\n" +
                               log.c_str());
    }
    return shader;
  }

  // Texture parameters from a SamplerDesc, on the texture bound to `target`.
  void sampler(GLenum target, const SamplerDesc& s) const {
    gl.glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GLint(s.minFilter));
    gl.glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GLint(s.magFilter));
    gl.glTexParameteri(target, GL_TEXTURE_WRAP_S, GLint(s.wrapS));
    gl.glTexParameteri(target, GL_TEXTURE_WRAP_T, GLint(s.wrapT));
    gl.glTexParameteri(target, GL_TEXTURE_WRAP_R, GLint(s.wrapR));
    gl.glTexParameterf(target, GL_TEXTURE_LOD_BIAS, s.lodBias);
    gl.glTexParameterf(target, GL_TEXTURE_MIN_LOD, s.minLod);
    gl.glTexParameterf(target, GL_TEXTURE_MAX_LOD, s.maxLod);
    gl.glTexParameterfv(target, GL_TEXTURE_BORDER_COLOR, s.border);
    if (s.maxAnisotropy != 1.0f) {
      if (!(major > 4 || (major == 4 && minor >= 6)) &&
          !hasExtension("GL_EXT_texture_filter_anisotropic") &&
          !hasExtension("GL_ARB_texture_filter_anisotropic"))
        throw std::runtime_error(
            "glref: SamplerDesc::maxAnisotropy needs GL 4.6 or GL_EXT_texture_filter_anisotropic");
      // GL_TEXTURE_MAX_ANISOTROPY (4.6) has the value of GL_TEXTURE_MAX_ANISOTROPY_EXT.
      gl.glTexParameterf(target, GL_TEXTURE_MAX_ANISOTROPY, s.maxAnisotropy);
    }
    check("glTexParameter");
  }

  bool hasExtension(const char* name) const {
    GLint n = 0;
    gl.glGetIntegerv(GL_NUM_EXTENSIONS, &n);
    for (GLint i = 0; i < n; ++i) {
      const char* e = reinterpret_cast<const char*>(gl.glGetStringi(GL_EXTENSIONS, GLuint(i)));
      if (e && std::strcmp(e, name) == 0) return true;
    }
    return false;
  }

  // The glTexImage2D format/type of the data for internalFormat.
  static GLenum uploadType(GLenum internalFormat) {
    switch (internalFormat) {
      case GL_RGBA8:
      case GL_SRGB8_ALPHA8:
        return GL_UNSIGNED_BYTE;
      case GL_RGBA32F:
      case GL_RGBA16F:
        return GL_FLOAT;
      default:
        throw std::invalid_argument(
            "glref: texture internalFormat must be GL_RGBA8, GL_SRGB8_ALPHA8, GL_RGBA32F or "
            "GL_RGBA16F");
    }
  }

  // Uploads a mip chain to `target` (GL_TEXTURE_2D or a cube face) of the bound texture.
  void uploadLevels(GLenum target, const std::vector<TextureLevel>& levels, GLenum internalFormat,
                    bool square) const {
    const GLenum type = uploadType(internalFormat);
    if (levels.empty()) throw std::invalid_argument("glref: a texture needs at least one level");
    const int w0 = levels[0].width, h0 = levels[0].height;
    if (w0 <= 0 || h0 <= 0) throw std::invalid_argument("glref: texture level 0 size must be > 0");
    if (square && w0 != h0) throw std::invalid_argument("glref: cube map faces must be square");
    if (levels.size() > 31) throw std::invalid_argument("glref: too many mip levels");
    for (size_t i = 0; i < levels.size(); ++i) {
      const int w = std::max(1, w0 >> i), h = std::max(1, h0 >> i);
      if (levels[i].width != w || levels[i].height != h)
        throw std::invalid_argument("glref: mip level " + std::to_string(i) + " must be " +
                                    std::to_string(w) + "x" + std::to_string(h));
      if (!levels[i].data) throw std::invalid_argument("glref: texture level data is null");
      gl.glTexImage2D(target, GLint(i), GLint(internalFormat), w, h, 0, GL_RGBA, type,
                      levels[i].data);
    }
    check("glTexImage2D");
  }

  // Reads the colour (or depth) attachment into `out` with rows top first. `pixelBytes` is the
  // size of one pixel in the format/type read.
  void readPixels(const Framebuffer& f, GLenum format, GLenum type, size_t pixelBytes,
                  void* out) const {
    gl.glBindFramebuffer(GL_READ_FRAMEBUFFER, f.fbo);
    gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
    gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
    const size_t rowBytes = size_t(f.width) * pixelBytes;
    std::vector<uint8_t> bottomUp(rowBytes * size_t(f.height));
    gl.glReadPixels(0, 0, f.width, f.height, format, type, bottomUp.data());
    check("glReadPixels");
    auto* dst = static_cast<uint8_t*>(out);
    for (int y = 0; y < f.height; ++y)
      std::memcpy(dst + size_t(y) * rowBytes, bottomUp.data() + size_t(f.height - 1 - y) * rowBytes,
                  rowBytes);
  }
};

// create()'s work; returns the reason on failure. Whatever was made so far is recorded in *this,
// for destroy().
std::string Context::Impl::create(int device) {
  Impl& impl = *this;
  const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!clientExtensions) return "no EGL client extensions (is an EGL vendor library installed?)";
  if (!hasWord(clientExtensions, "EGL_EXT_platform_base"))
    return "EGL_EXT_platform_base not supported";
  if (device < 0 && !hasWord(clientExtensions, "EGL_MESA_platform_surfaceless"))
    return "EGL_MESA_platform_surfaceless not supported (not Mesa's EGL?)";
  if (device >= 0 && !hasWord(clientExtensions, "EGL_EXT_platform_device"))
    return "EGL_EXT_platform_device not supported";
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (!getPlatformDisplay) return "no eglGetPlatformDisplayEXT";

  {
    std::lock_guard<std::mutex> lock(displayMutex);
    SharedDisplay& shared = sharedDisplays[device];
    if (shared.users == 0) {
      EGLDisplay d = EGL_NO_DISPLAY;
      if (device < 0) {
        d = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      } else {
        std::string why;
        const std::vector<EGLDeviceEXT> devices = eglDevices(why);
        if (devices.empty()) return why;
        if (size_t(device) >= devices.size())
          return "no EGL device " + std::to_string(device) + " (the machine has " +
                 std::to_string(devices.size()) + ": 0.." + std::to_string(devices.size() - 1) +
                 ")";
        d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[size_t(device)], nullptr);
      }
      if (d == EGL_NO_DISPLAY) return "no EGL display";
      EGLint maj = 0, min = 0;
      if (!eglInitialize(d, &maj, &min))
        return std::string("eglInitialize: ") + eglErrorName(eglGetError());
      shared.display = d;
    }
    ++shared.users;
    impl.displayCounted = true;
    impl.device = device;
    impl.display = shared.display;
  }

  const char* displayExtensions = eglQueryString(impl.display, EGL_EXTENSIONS);
  if (!hasWord(displayExtensions, "EGL_KHR_surfaceless_context"))
    return "EGL_KHR_surfaceless_context not supported";
  if (!hasWord(displayExtensions, "EGL_KHR_create_context"))
    return "EGL_KHR_create_context not supported (needed for a core profile)";
  if (!eglBindAPI(EGL_OPENGL_API))
    return std::string("eglBindAPI(EGL_OPENGL_API): ") + eglErrorName(eglGetError());

  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasWord(displayExtensions, "EGL_KHR_no_config_context")) {
    const EGLint attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0,
                                 EGL_NONE};
    EGLint count = 0;
    if (!eglChooseConfig(impl.display, attributes, &config, 1, &count) || count < 1)
      return "no EGL config for OpenGL";
  }

  std::string failures;
  for (auto [maj, min] : {std::pair{4, 5}, std::pair{4, 3}, std::pair{3, 3}}) {
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION_KHR,
                                 maj,
                                 EGL_CONTEXT_MINOR_VERSION_KHR,
                                 min,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR,
                                 EGL_NONE};
    impl.context = eglCreateContext(impl.display, config, EGL_NO_CONTEXT, attributes);
    if (impl.context != EGL_NO_CONTEXT) break;
    // Appended piece by piece: `" " + std::string` trips GCC 12's false -Wrestrict (PR 105329).
    failures.append(" ").append(std::to_string(maj)).append(".").append(std::to_string(min));
    failures.append(": ").append(eglErrorName(eglGetError())).append(";");
  }
  if (impl.context == EGL_NO_CONTEXT)
    return "eglCreateContext (OpenGL 4.5/4.3/3.3 core) failed:" + failures;
  if (!eglMakeCurrent(impl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl.context))
    return std::string("eglMakeCurrent(EGL_NO_SURFACE): ") + eglErrorName(eglGetError());

#define TESSERA_GLREF_LOAD(type, name)                             \
  impl.gl.name = reinterpret_cast<type>(eglGetProcAddress(#name)); \
  if (!impl.gl.name) return "eglGetProcAddress(" #name ") returned null";
  TESSERA_GLREF_FUNCTIONS(TESSERA_GLREF_LOAD)
#undef TESSERA_GLREF_LOAD

  impl.gl.glGetIntegerv(GL_MAJOR_VERSION, &impl.major);
  impl.gl.glGetIntegerv(GL_MINOR_VERSION, &impl.minor);
  if (impl.major * 10 + impl.minor < 33) return "the context is older than OpenGL 3.3";
  // Enabled here, and again by clear() and draw() in case raw GL turned it off; it only affects
  // sRGB attachments.
  impl.gl.glEnable(GL_FRAMEBUFFER_SRGB);
  impl.gl.glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  impl.gl.glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (GLenum e = impl.gl.glGetError(); e != GL_NO_ERROR)
    return std::string("GL error after context creation: ") + glErrorName(e);
  return {};
}

// Destroys the EGL objects (GL objects die with the context).
void Context::Impl::destroy() {
  Impl& impl = *this;
  if (impl.context != EGL_NO_CONTEXT) {
    if (eglGetCurrentContext() == impl.context)
      eglMakeCurrent(impl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl.display, impl.context);
    impl.context = EGL_NO_CONTEXT;
  }
  if (impl.displayCounted) {
    impl.displayCounted = false;
    std::lock_guard<std::mutex> lock(displayMutex);
    SharedDisplay& shared = sharedDisplays[impl.device];
    if (--shared.users == 0) {
      eglTerminate(shared.display);
      shared.display = EGL_NO_DISPLAY;
    }
  }
}

std::unique_ptr<Context> Context::create(std::string* why) { return create(-1, why); }

std::vector<std::string> Context::devices(std::string* why) {
  std::string reason;
  const std::vector<EGLDeviceEXT> d = eglDevices(reason);
  if (d.empty() && why) *why = reason;
  auto queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(
      eglGetProcAddress("eglQueryDeviceStringEXT"));
  std::vector<std::string> names;
  for (EGLDeviceEXT dev : d) {
    std::string name;
    if (queryString) {
      const char* ext = queryString(dev, EGL_EXTENSIONS);
      if (ext && hasWord(ext, "EGL_EXT_device_drm")) {
        const char* file = queryString(dev, EGL_DRM_DEVICE_FILE_EXT);
        if (file) name = file;
      }
      if (name.empty() && ext) name = ext;
    }
    names.push_back(name.empty() ? "(no description)" : name);
  }
  return names;
}

std::unique_ptr<Context> Context::create(int device, std::string* why) {
  try {
    auto impl = std::make_unique<Impl>();
    std::string failure = impl->create(device);
    if (!failure.empty()) {
      impl->destroy();
      if (why) *why = failure;
      return nullptr;
    }
    return std::unique_ptr<Context>(new Context(std::move(impl)));
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return nullptr;
  }
}

Context::Context(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Context::~Context() {
  Impl& m = *impl_;
  // Deleting GL objects is courtesy (they die with the context), but it keeps a context that is
  // shared with raw GL calls tidy; it needs the context current.
  if (eglGetCurrentContext() == m.context ||
      eglMakeCurrent(m.display, EGL_NO_SURFACE, EGL_NO_SURFACE, m.context)) {
    for (GLuint p : m.programs) m.gl.glDeleteProgram(p);
    for (auto& [name, mesh] : m.meshes) {
      m.gl.glDeleteVertexArrays(1, &mesh.vao);
      m.gl.glDeleteBuffers(1, &mesh.vbo);
      if (mesh.ibo) m.gl.glDeleteBuffers(1, &mesh.ibo);
    }
    for (auto& [name, texture] : m.textures) m.gl.glDeleteTextures(1, &name);
    for (auto& [name, f] : m.framebuffers) {
      m.gl.glDeleteFramebuffers(1, &f.fbo);
      m.gl.glDeleteRenderbuffers(1, &f.color);
      if (f.depth) m.gl.glDeleteRenderbuffers(1, &f.depth);
    }
    m.gl.glFinish();
  }
  m.destroy();
}

std::string Context::renderer() const {
  impl_->current();
  auto s = reinterpret_cast<const char*>(impl_->gl.glGetString(GL_RENDERER));
  return s ? s : "";
}

std::string Context::version() const {
  impl_->current();
  auto s = reinterpret_cast<const char*>(impl_->gl.glGetString(GL_VERSION));
  return s ? s : "";
}

int Context::majorVersion() const { return impl_->major; }
int Context::minorVersion() const { return impl_->minor; }

bool Context::hasExtension(const char* name) const {
  impl_->current();
  return impl_->hasExtension(name);
}

unsigned Context::program(const std::string& vertexSource, const std::string& fragmentSource) {
  Impl& m = *impl_;
  m.begin("program");
  GLuint vs = m.compile(GL_VERTEX_SHADER, vertexSource);
  GLuint fs = 0;
  try {
    fs = m.compile(GL_FRAGMENT_SHADER, fragmentSource);
  } catch (...) {
    m.gl.glDeleteShader(vs);
    throw;
  }
  GLuint p = m.gl.glCreateProgram();
  m.gl.glAttachShader(p, vs);
  m.gl.glAttachShader(p, fs);
  m.gl.glLinkProgram(p);
  m.gl.glDetachShader(p, vs);
  m.gl.glDetachShader(p, fs);
  m.gl.glDeleteShader(vs);
  m.gl.glDeleteShader(fs);
  GLint ok = GL_FALSE, logLength = 0;
  m.gl.glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    m.gl.glGetProgramiv(p, GL_INFO_LOG_LENGTH, &logLength);
    std::string log(size_t(logLength > 0 ? logLength : 1), '\0');
    m.gl.glGetProgramInfoLog(p, GLsizei(log.size()), nullptr, log.data());
    m.gl.glDeleteProgram(p);
    throw std::runtime_error(std::string("glref: link failed:\n") + log.c_str());
  }
  m.check("glLinkProgram");
  m.programs.insert(p);
  return p;
}

bool Context::hasUniform(unsigned program, const char* name) {
  impl_->begin("hasUniform");
  impl_->requireProgram(program);
  return impl_->gl.glGetUniformLocation(program, name) >= 0;
}

void Context::setUniform(unsigned program, const char* name, float v) {
  impl_->gl.glUniform1f(impl_->uniform(program, name), v);
  impl_->check("glUniform1f");
}

void Context::setUniform(unsigned program, const char* name, int v) {
  impl_->gl.glUniform1i(impl_->uniform(program, name), v);
  impl_->check("glUniform1i");
}

void Context::setUniformUInt(unsigned program, const char* name, unsigned v) {
  impl_->gl.glUniform1ui(impl_->uniform(program, name), v);
  impl_->check("glUniform1ui");
}

void Context::setUniform(unsigned program, const char* name, const float* vec4) {
  impl_->gl.glUniform4fv(impl_->uniform(program, name), 1, vec4);
  impl_->check("glUniform4fv");
}

void Context::setUniformVec2(unsigned program, const char* name, const float* v2) {
  impl_->gl.glUniform2fv(impl_->uniform(program, name), 1, v2);
  impl_->check("glUniform2fv");
}

void Context::setUniformVec3(unsigned program, const char* name, const float* v3) {
  impl_->gl.glUniform3fv(impl_->uniform(program, name), 1, v3);
  impl_->check("glUniform3fv");
}

void Context::setUniformIVec4(unsigned program, const char* name, const int* v4) {
  impl_->gl.glUniform4iv(impl_->uniform(program, name), 1, v4);
  impl_->check("glUniform4iv");
}

void Context::setUniformMat3(unsigned program, const char* name, const float* m9) {
  impl_->gl.glUniformMatrix3fv(impl_->uniform(program, name), 1, GL_FALSE, m9);
  impl_->check("glUniformMatrix3fv");
}

void Context::setUniformMat4(unsigned program, const char* name, const float* m16) {
  impl_->gl.glUniformMatrix4fv(impl_->uniform(program, name), 1, GL_FALSE, m16);
  impl_->check("glUniformMatrix4fv");
}

unsigned Context::mesh(const MeshDesc& d) {
  Impl& m = *impl_;
  m.begin("mesh");
  if (!d.vertices || d.vertexBytes == 0)
    throw std::invalid_argument("glref: MeshDesc has no vertices");
  if (d.strideBytes == 0 || d.strideBytes > 2048)
    throw std::invalid_argument("glref: MeshDesc::strideBytes must be 1..2048");
  if (d.indices ? d.indexCount == 0 : d.vertexCount == 0)
    throw std::invalid_argument("glref: MeshDesc draws nothing (indexCount/vertexCount is 0)");
  for (const Attribute& a : d.attributes) {
    if (a.components < 1 || a.components > 4)
      throw std::invalid_argument("glref: Attribute::components must be 1..4");
    if (a.offsetBytes + size_t(a.components) * 4 > d.strideBytes)
      throw std::invalid_argument("glref: attribute at location " + std::to_string(a.location) +
                                  " does not fit in strideBytes");
  }
  Mesh mesh;
  mesh.mode = d.mode;
  mesh.indexed = d.indices != nullptr;
  mesh.count = GLsizei(mesh.indexed ? d.indexCount : d.vertexCount);
  m.gl.glGenVertexArrays(1, &mesh.vao);
  m.gl.glBindVertexArray(mesh.vao);
  m.gl.glGenBuffers(1, &mesh.vbo);
  m.gl.glBindBuffer(GL_ARRAY_BUFFER, mesh.vbo);
  m.gl.glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(d.vertexBytes), d.vertices, GL_STATIC_DRAW);
  for (const Attribute& a : d.attributes) {
    m.gl.glEnableVertexAttribArray(a.location);
    const void* offset = reinterpret_cast<const void*>(a.offsetBytes);
    if (a.integer)
      m.gl.glVertexAttribIPointer(a.location, a.components, GL_UNSIGNED_INT, GLsizei(d.strideBytes),
                                  offset);
    else
      m.gl.glVertexAttribPointer(a.location, a.components, GL_FLOAT, GL_FALSE,
                                 GLsizei(d.strideBytes), offset);
  }
  if (mesh.indexed) {
    m.gl.glGenBuffers(1, &mesh.ibo);
    m.gl.glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.ibo);  // recorded in the VAO
    m.gl.glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(d.indexCount * sizeof(uint32_t)),
                      d.indices, GL_STATIC_DRAW);
  }
  m.gl.glBindVertexArray(0);
  m.gl.glBindBuffer(GL_ARRAY_BUFFER, 0);
  m.meshes[mesh.vao] = mesh;  // before check(): the destructor then frees it if check() throws
  m.check("mesh (glBufferData/glVertexAttribPointer)");
  return mesh.vao;
}

unsigned Context::texture2D(const std::vector<TextureLevel>& levels, GLenum internalFormat,
                            const SamplerDesc& s) {
  Impl& m = *impl_;
  m.begin("texture2D");
  GLuint t = 0;
  m.gl.glGenTextures(1, &t);
  m.textures[t] = Texture{false, s.seamlessCube};
  m.gl.glActiveTexture(GL_TEXTURE0);
  m.gl.glBindTexture(GL_TEXTURE_2D, t);
  m.uploadLevels(GL_TEXTURE_2D, levels, internalFormat, false);
  m.gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
  m.gl.glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, GLint(levels.size() - 1));
  m.sampler(GL_TEXTURE_2D, s);
  return t;
}

unsigned Context::textureCube(const std::vector<std::vector<TextureLevel>>& faces,
                              GLenum internalFormat, const SamplerDesc& s) {
  Impl& m = *impl_;
  m.begin("textureCube");
  if (faces.size() != 6) throw std::invalid_argument("glref: a cube map needs 6 faces");
  for (const auto& face : faces)
    if (face.size() != faces[0].size() || face.empty() || face[0].width != faces[0][0].width)
      throw std::invalid_argument("glref: cube faces must have the same size and level count");
  GLuint t = 0;
  m.gl.glGenTextures(1, &t);
  m.textures[t] = Texture{true, s.seamlessCube};
  m.gl.glActiveTexture(GL_TEXTURE0);
  m.gl.glBindTexture(GL_TEXTURE_CUBE_MAP, t);
  for (int f = 0; f < 6; ++f)
    m.uploadLevels(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), faces[size_t(f)], internalFormat,
                   true);
  m.gl.glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
  m.gl.glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, GLint(faces[0].size() - 1));
  m.sampler(GL_TEXTURE_CUBE_MAP, s);
  return t;
}

void Context::bindTexture(unsigned unit, unsigned texture, bool cube) {
  Impl& m = *impl_;
  m.begin("bindTexture");
  if (texture != 0) {
    auto it = m.textures.find(texture);
    if (it == m.textures.end())
      throw std::invalid_argument("glref: unknown texture " + std::to_string(texture));
    if (it->second.cube != cube)
      throw std::invalid_argument("glref: bindTexture: texture " + std::to_string(texture) +
                                  (cube ? " is not a cube map" : " is a cube map (pass cube)"));
    if (cube) {
      if (it->second.seamless)
        m.gl.glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
      else
        m.gl.glDisable(GL_TEXTURE_CUBE_MAP_SEAMLESS);
    }
  }
  m.gl.glActiveTexture(GL_TEXTURE0 + unit);
  m.gl.glBindTexture(cube ? GL_TEXTURE_CUBE_MAP : GL_TEXTURE_2D, texture);
  m.check("glBindTexture");
}

unsigned Context::framebuffer(int width, int height, ColorFormat color, bool depth) {
  Impl& m = *impl_;
  m.begin("framebuffer");
  GLint maxSize = 0;
  m.gl.glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &maxSize);
  if (width <= 0 || height <= 0 || width > maxSize || height > maxSize)
    throw std::invalid_argument("glref: framebuffer size must be 1.." + std::to_string(maxSize));
  GLenum internalFormat = GL_RGBA8;
  switch (color) {
    case ColorFormat::rgba8:
      internalFormat = GL_RGBA8;
      break;
    case ColorFormat::srgb8Alpha8:
      internalFormat = GL_SRGB8_ALPHA8;
      break;
    case ColorFormat::rgba32f:
      internalFormat = GL_RGBA32F;
      break;
    case ColorFormat::r32ui:
      internalFormat = GL_R32UI;
      break;
  }
  Framebuffer f;
  f.width = width;
  f.height = height;
  f.format = color;
  m.gl.glGenFramebuffers(1, &f.fbo);
  m.gl.glBindFramebuffer(GL_FRAMEBUFFER, f.fbo);
  m.gl.glGenRenderbuffers(1, &f.color);
  m.gl.glBindRenderbuffer(GL_RENDERBUFFER, f.color);
  m.gl.glRenderbufferStorage(GL_RENDERBUFFER, internalFormat, width, height);
  m.gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f.color);
  if (depth) {
    m.gl.glGenRenderbuffers(1, &f.depth);
    m.gl.glBindRenderbuffer(GL_RENDERBUFFER, f.depth);
    m.gl.glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
    m.gl.glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, f.depth);
  }
  const GLenum drawBuffer = GL_COLOR_ATTACHMENT0;
  m.gl.glDrawBuffers(1, &drawBuffer);  // framebuffer-object state
  m.gl.glReadBuffer(GL_COLOR_ATTACHMENT0);
  m.gl.glBindRenderbuffer(GL_RENDERBUFFER, 0);
  m.framebuffers[f.fbo] = f;  // the destructor frees it if a check below throws
  m.check("framebuffer (glRenderbufferStorage/glFramebufferRenderbuffer)");
  const GLenum status = m.gl.glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error(std::string("glref: glCheckFramebufferStatus: ") +
                             framebufferStatusName(status));
  return f.fbo;
}

int Context::width(unsigned framebuffer) const { return impl_->framebuffer(framebuffer).width; }
int Context::height(unsigned framebuffer) const { return impl_->framebuffer(framebuffer).height; }

void Context::clear(unsigned framebuffer, const float rgba[4], float depth) {
  Impl& m = *impl_;
  m.begin("clear");
  const Framebuffer& f = m.framebuffer(framebuffer);
  m.gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, f.fbo);
  // Clears obey the scissor test and the write masks: make them whole.
  m.gl.glDisable(GL_SCISSOR_TEST);
  m.gl.glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  m.gl.glEnable(GL_FRAMEBUFFER_SRGB);
  if (f.format == ColorFormat::r32ui) {
    const GLuint v[4] = {GLuint(rgba[0]), 0, 0, 0};
    m.gl.glClearBufferuiv(GL_COLOR, 0, v);
  } else {
    m.gl.glClearBufferfv(GL_COLOR, 0, rgba);
  }
  if (f.depth) {
    m.gl.glDepthMask(GL_TRUE);
    m.gl.glClearBufferfv(GL_DEPTH, 0, &depth);
  }
  m.check("glClearBuffer");
}

void Context::draw(unsigned framebuffer, unsigned program, unsigned mesh, const DrawState& s) {
  Impl& m = *impl_;
  m.begin("draw");
  const Framebuffer& f = m.framebuffer(framebuffer);
  m.requireProgram(program);
  auto it = m.meshes.find(mesh);
  if (it == m.meshes.end())
    throw std::invalid_argument("glref: unknown mesh " + std::to_string(mesh));
  const Mesh& me = it->second;
  const GL& gl = m.gl;

  gl.glBindFramebuffer(GL_DRAW_FRAMEBUFFER, f.fbo);
  const bool wholeViewport =
      s.viewport[0] == 0 && s.viewport[1] == 0 && s.viewport[2] == 0 && s.viewport[3] == 0;
  if (wholeViewport)
    gl.glViewport(0, 0, f.width, f.height);
  else
    gl.glViewport(s.viewport[0], s.viewport[1], s.viewport[2], s.viewport[3]);
  if (s.depthTest)
    gl.glEnable(GL_DEPTH_TEST);
  else
    gl.glDisable(GL_DEPTH_TEST);
  gl.glDepthMask(s.depthWrite ? GL_TRUE : GL_FALSE);
  gl.glDepthFunc(s.depthFunc);
  if (s.blend)
    gl.glEnable(GL_BLEND);
  else
    gl.glDisable(GL_BLEND);
  gl.glBlendFuncSeparate(s.srcRGB, s.dstRGB, s.srcAlpha, s.dstAlpha);
  gl.glBlendEquationSeparate(s.equationRGB, s.equationAlpha);
  if (s.cull)
    gl.glEnable(GL_CULL_FACE);
  else
    gl.glDisable(GL_CULL_FACE);
  gl.glCullFace(s.cullFace);
  gl.glFrontFace(s.frontFace);
  gl.glProvokingVertex(s.provokingFirst ? GL_FIRST_VERTEX_CONVENTION : GL_LAST_VERTEX_CONVENTION);
  if (s.scissor) {
    gl.glEnable(GL_SCISSOR_TEST);
    gl.glScissor(s.scissorBox[0], s.scissorBox[1], s.scissorBox[2], s.scissorBox[3]);
  } else {
    gl.glDisable(GL_SCISSOR_TEST);
  }
  gl.glEnable(GL_FRAMEBUFFER_SRGB);
  m.check("draw (state: an invalid enum in DrawState?)");

  gl.glUseProgram(program);
  gl.glBindVertexArray(me.vao);
  if (me.indexed) {
    gl.glDrawElements(me.mode, me.count, GL_UNSIGNED_INT, nullptr);
    m.check("glDrawElements");
  } else {
    gl.glDrawArrays(me.mode, 0, me.count);
    m.check("glDrawArrays");
  }
  gl.glBindVertexArray(0);
}

void Context::finish() {
  impl_->begin("finish");
  impl_->gl.glFinish();
}

std::vector<uint8_t> Context::readRGBA8(unsigned framebuffer) {
  Impl& m = *impl_;
  m.begin("readRGBA8");
  const Framebuffer& f = m.framebuffer(framebuffer);
  if (f.format != ColorFormat::rgba8 && f.format != ColorFormat::srgb8Alpha8)
    throw std::invalid_argument("glref: readRGBA8 needs an rgba8 or srgb8Alpha8 framebuffer");
  std::vector<uint8_t> out(size_t(f.width) * size_t(f.height) * 4);
  m.readPixels(f, GL_RGBA, GL_UNSIGNED_BYTE, 4, out.data());
  return out;
}

std::vector<float> Context::readRGBA32F(unsigned framebuffer) {
  Impl& m = *impl_;
  m.begin("readRGBA32F");
  const Framebuffer& f = m.framebuffer(framebuffer);
  if (f.format != ColorFormat::rgba32f)
    throw std::invalid_argument("glref: readRGBA32F needs an rgba32f framebuffer");
  std::vector<float> out(size_t(f.width) * size_t(f.height) * 4);
  m.readPixels(f, GL_RGBA, GL_FLOAT, 16, out.data());
  return out;
}

std::vector<uint32_t> Context::readR32UI(unsigned framebuffer) {
  Impl& m = *impl_;
  m.begin("readR32UI");
  const Framebuffer& f = m.framebuffer(framebuffer);
  if (f.format != ColorFormat::r32ui)
    throw std::invalid_argument("glref: readR32UI needs an r32ui framebuffer");
  // GL_RGBA_INTEGER/GL_UNSIGNED_INT is the combination the spec guarantees for unsigned-integer
  // buffers; keep the red channel.
  std::vector<uint32_t> rgba(size_t(f.width) * size_t(f.height) * 4);
  m.readPixels(f, GL_RGBA_INTEGER, GL_UNSIGNED_INT, 16, rgba.data());
  std::vector<uint32_t> out(size_t(f.width) * size_t(f.height));
  for (size_t i = 0; i < out.size(); ++i) out[i] = rgba[i * 4];
  return out;
}

std::vector<float> Context::readDepth(unsigned framebuffer) {
  Impl& m = *impl_;
  m.begin("readDepth");
  const Framebuffer& f = m.framebuffer(framebuffer);
  if (!f.depth) throw std::invalid_argument("glref: readDepth needs a depth attachment");
  std::vector<float> out(size_t(f.width) * size_t(f.height));
  m.readPixels(f, GL_DEPTH_COMPONENT, GL_FLOAT, 4, out.data());
  return out;
}

std::vector<double> Context::timeFrames(int repeats, const std::function<void()>& frame) {
  Impl& m = *impl_;
  if (repeats < 0) throw std::invalid_argument("glref: timeFrames: repeats must be >= 0");
  m.begin("timeFrames");
  frame();
  m.gl.glFinish();
  std::vector<double> ms;
  ms.reserve(size_t(repeats));
  for (int i = 0; i < repeats; ++i) {
    m.current();  // `frame` may have used another Context
    const auto t0 = std::chrono::steady_clock::now();
    frame();
    m.current();
    m.gl.glFinish();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  m.check("timeFrames (a GL call inside frame)");
  return ms;
}

void Context::releaseProgram(unsigned program) {
  Impl& m = *impl_;
  m.begin("releaseProgram");
  m.requireProgram(program);
  m.gl.glDeleteProgram(program);
  m.programs.erase(program);
}

void Context::releaseMesh(unsigned mesh) {
  Impl& m = *impl_;
  m.begin("releaseMesh");
  auto it = m.meshes.find(mesh);
  if (it == m.meshes.end())
    throw std::invalid_argument("glref: unknown mesh " + std::to_string(mesh));
  m.gl.glDeleteVertexArrays(1, &it->second.vao);
  m.gl.glDeleteBuffers(1, &it->second.vbo);
  if (it->second.ibo) m.gl.glDeleteBuffers(1, &it->second.ibo);
  m.meshes.erase(it);
}

void Context::releaseTexture(unsigned texture) {
  Impl& m = *impl_;
  m.begin("releaseTexture");
  if (!m.textures.erase(texture))
    throw std::invalid_argument("glref: unknown texture " + std::to_string(texture));
  m.gl.glDeleteTextures(1, &texture);
}

void Context::releaseFramebuffer(unsigned framebuffer) {
  Impl& m = *impl_;
  m.begin("releaseFramebuffer");
  const Framebuffer f = m.framebuffer(framebuffer);
  m.gl.glDeleteFramebuffers(1, &f.fbo);
  m.gl.glDeleteRenderbuffers(1, &f.color);
  if (f.depth) m.gl.glDeleteRenderbuffers(1, &f.depth);
  m.framebuffers.erase(framebuffer);
}

void* Context::proc(const char* name) const {
  return reinterpret_cast<void*>(eglGetProcAddress(name));
}

}  // namespace tessera::glref
