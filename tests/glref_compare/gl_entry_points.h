// The GL entry points the llvmpipe comparison tests call beyond what tessera::glref wraps
// (shaders, buffers, transform feedback, queries, tessellation), loaded once per context.
#pragma once

#include <stdexcept>
#include <string>

#include "tessera/glref/glref.h"

namespace tessera::test {

#define TESSERA_GL_ENTRY_POINTS(X)                                 \
  X(PFNGLCREATESHADERPROC, CreateShader)                           \
  X(PFNGLSHADERSOURCEPROC, ShaderSource)                           \
  X(PFNGLCOMPILESHADERPROC, CompileShader)                         \
  X(PFNGLGETSHADERIVPROC, GetShaderiv)                             \
  X(PFNGLGETSHADERINFOLOGPROC, GetShaderInfoLog)                   \
  X(PFNGLCREATEPROGRAMPROC, CreateProgram)                         \
  X(PFNGLATTACHSHADERPROC, AttachShader)                           \
  X(PFNGLDELETESHADERPROC, DeleteShader)                           \
  X(PFNGLTRANSFORMFEEDBACKVARYINGSPROC, TransformFeedbackVaryings) \
  X(PFNGLLINKPROGRAMPROC, LinkProgram)                             \
  X(PFNGLGETPROGRAMIVPROC, GetProgramiv)                           \
  X(PFNGLGETPROGRAMINFOLOGPROC, GetProgramInfoLog)                 \
  X(PFNGLUSEPROGRAMPROC, UseProgram)                               \
  X(PFNGLDELETEPROGRAMPROC, DeleteProgram)                         \
  X(PFNGLGENBUFFERSPROC, GenBuffers)                               \
  X(PFNGLDELETEBUFFERSPROC, DeleteBuffers)                         \
  X(PFNGLBINDBUFFERPROC, BindBuffer)                               \
  X(PFNGLBUFFERDATAPROC, BufferData)                               \
  X(PFNGLBINDBUFFERBASEPROC, BindBufferBase)                       \
  X(PFNGLGETBUFFERSUBDATAPROC, GetBufferSubData)                   \
  X(PFNGLGENVERTEXARRAYSPROC, GenVertexArrays)                     \
  X(PFNGLDELETEVERTEXARRAYSPROC, DeleteVertexArrays)               \
  X(PFNGLBINDVERTEXARRAYPROC, BindVertexArray)                     \
  X(PFNGLVERTEXATTRIBPOINTERPROC, VertexAttribPointer)             \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, EnableVertexAttribArray)     \
  X(PFNGLPATCHPARAMETERIPROC, PatchParameteri)                     \
  X(PFNGLENABLEPROC, Enable)                                       \
  X(PFNGLDISABLEPROC, Disable)                                     \
  X(PFNGLGENQUERIESPROC, GenQueries)                               \
  X(PFNGLDELETEQUERIESPROC, DeleteQueries)                         \
  X(PFNGLBEGINQUERYPROC, BeginQuery)                               \
  X(PFNGLENDQUERYPROC, EndQuery)                                   \
  X(PFNGLGETQUERYOBJECTUIVPROC, GetQueryObjectuiv)                 \
  X(PFNGLBEGINTRANSFORMFEEDBACKPROC, BeginTransformFeedback)       \
  X(PFNGLENDTRANSFORMFEEDBACKPROC, EndTransformFeedback)           \
  X(PFNGLDRAWARRAYSPROC, DrawArrays)                               \
  X(PFNGLGETINTEGERVPROC, GetIntegerv)                             \
  X(PFNGLGETERRORPROC, GetError)                                   \
  X(PFNGLBINDFRAMEBUFFERPROC, BindFramebuffer)                     \
  X(PFNGLGETUNIFORMLOCATIONPROC, GetUniformLocation)               \
  X(PFNGLUNIFORM1IPROC, Uniform1i)                                 \
  X(PFNGLGENTEXTURESPROC, GenTextures)                             \
  X(PFNGLDELETETEXTURESPROC, DeleteTextures)                       \
  X(PFNGLBINDTEXTUREPROC, BindTexture)                             \
  X(PFNGLACTIVETEXTUREPROC, ActiveTexture)                         \
  X(PFNGLTEXBUFFERPROC, TexBuffer)                                 \
  X(PFNGLVIEWPORTPROC, Viewport)                                   \
  X(PFNGLDRAWELEMENTSPROC, DrawElements)                           \
  X(PFNGLUNIFORM1FPROC, Uniform1f)                                 \
  X(PFNGLUNIFORM2FPROC, Uniform2f)                                 \
  X(PFNGLUNIFORMMATRIX4FVPROC, UniformMatrix4fv)

struct GL {
#define TESSERA_GL_MEMBER(type, name) type name = nullptr;
  TESSERA_GL_ENTRY_POINTS(TESSERA_GL_MEMBER)
#undef TESSERA_GL_MEMBER
  explicit GL(const glref::Context& c) {
#define TESSERA_GL_LOAD(type, name)                  \
  name = reinterpret_cast<type>(c.proc("gl" #name)); \
  if (!name) throw std::runtime_error("no GL entry point gl" #name);
    TESSERA_GL_ENTRY_POINTS(TESSERA_GL_LOAD)
#undef TESSERA_GL_LOAD
  }
  /// Throws, naming `what`, when GL has recorded an error.
  void check(const char* what) {
    if (const GLenum err = GetError(); err != GL_NO_ERROR)
      throw std::runtime_error("GL error " + std::to_string(err) + " in " + what);
  }
};

}  // namespace tessera::test
