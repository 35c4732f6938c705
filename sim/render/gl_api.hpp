// The OpenGL 4.5 core entry points the renderer uses, loaded at run time from the context's own
// GetProcAddress (OSMesa or EGL). zerog links no GL library: the program starts and runs trials
// on a machine without one, and `zerog render` says which library is missing.
#pragma once

#include <GL/glcorearb.h>

#include <functional>
#include <string>

namespace zerog::render {

// X(return type, name, parameter list)
#define ZEROG_GL_FUNCTIONS(X)                                                            \
  X(const GLubyte*, GetString, (GLenum))                                                 \
  X(GLenum, GetError, ())                                                                \
  X(void, GetIntegerv, (GLenum, GLint*))                                                 \
  X(void, Viewport, (GLint, GLint, GLsizei, GLsizei))                                    \
  X(void, ClearColor, (GLfloat, GLfloat, GLfloat, GLfloat))                              \
  X(void, Clear, (GLbitfield))                                                           \
  X(void, Enable, (GLenum))                                                              \
  X(void, Disable, (GLenum))                                                             \
  X(void, CullFace, (GLenum))                                                            \
  X(void, FrontFace, (GLenum))                                                           \
  X(void, BlendFunc, (GLenum, GLenum))                                                   \
  X(void, DepthMask, (GLboolean))                                                        \
  X(void, DepthFunc, (GLenum))                                                           \
  X(void, StencilFunc, (GLenum, GLint, GLuint))                                          \
  X(void, StencilOp, (GLenum, GLenum, GLenum))                                           \
  X(void, ClearStencil, (GLint))                                                         \
  X(void, PolygonOffset, (GLfloat, GLfloat))                                             \
  X(void, PixelStorei, (GLenum, GLint))                                                  \
  X(void, ReadPixels, (GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void*))           \
  X(void, Finish, ())                                                                    \
  X(void, GenFramebuffers, (GLsizei, GLuint*))                                           \
  X(void, DeleteFramebuffers, (GLsizei, const GLuint*))                                  \
  X(void, BindFramebuffer, (GLenum, GLuint))                                             \
  X(GLenum, CheckFramebufferStatus, (GLenum))                                            \
  X(void, GenRenderbuffers, (GLsizei, GLuint*))                                          \
  X(void, DeleteRenderbuffers, (GLsizei, const GLuint*))                                 \
  X(void, BindRenderbuffer, (GLenum, GLuint))                                            \
  X(void, RenderbufferStorageMultisample, (GLenum, GLsizei, GLenum, GLsizei, GLsizei))   \
  X(void, FramebufferRenderbuffer, (GLenum, GLenum, GLenum, GLuint))                     \
  X(void, BlitFramebuffer,                                                               \
    (GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLint, GLbitfield, GLenum))        \
  X(GLuint, CreateShader, (GLenum))                                                      \
  X(void, DeleteShader, (GLuint))                                                        \
  X(void, ShaderSource, (GLuint, GLsizei, const GLchar* const*, const GLint*))           \
  X(void, CompileShader, (GLuint))                                                       \
  X(void, GetShaderiv, (GLuint, GLenum, GLint*))                                         \
  X(void, GetShaderInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                        \
  X(GLuint, CreateProgram, ())                                                           \
  X(void, DeleteProgram, (GLuint))                                                       \
  X(void, AttachShader, (GLuint, GLuint))                                                \
  X(void, LinkProgram, (GLuint))                                                         \
  X(void, GetProgramiv, (GLuint, GLenum, GLint*))                                        \
  X(void, GetProgramInfoLog, (GLuint, GLsizei, GLsizei*, GLchar*))                       \
  X(void, UseProgram, (GLuint))                                                          \
  X(GLint, GetUniformLocation, (GLuint, const GLchar*))                                  \
  X(void, UniformMatrix4fv, (GLint, GLsizei, GLboolean, const GLfloat*))                 \
  X(void, UniformMatrix3fv, (GLint, GLsizei, GLboolean, const GLfloat*))                 \
  X(void, Uniform4fv, (GLint, GLsizei, const GLfloat*))                                  \
  X(void, Uniform3fv, (GLint, GLsizei, const GLfloat*))                                  \
  X(void, Uniform2f, (GLint, GLfloat, GLfloat))                                          \
  X(void, Uniform1i, (GLint, GLint))                                                     \
  X(void, Uniform1f, (GLint, GLfloat))                                                   \
  X(void, GenVertexArrays, (GLsizei, GLuint*))                                           \
  X(void, DeleteVertexArrays, (GLsizei, const GLuint*))                                  \
  X(void, BindVertexArray, (GLuint))                                                     \
  X(void, GenBuffers, (GLsizei, GLuint*))                                                \
  X(void, DeleteBuffers, (GLsizei, const GLuint*))                                       \
  X(void, BindBuffer, (GLenum, GLuint))                                                  \
  X(void, BufferData, (GLenum, GLsizeiptr, const void*, GLenum))                         \
  X(void, VertexAttribPointer, (GLuint, GLint, GLenum, GLboolean, GLsizei, const void*)) \
  X(void, EnableVertexAttribArray, (GLuint))                                             \
  X(void, DrawElements, (GLenum, GLsizei, GLenum, const void*))                          \
  X(void, DrawArrays, (GLenum, GLint, GLsizei))                                          \
  X(void, GenTextures, (GLsizei, GLuint*))                                               \
  X(void, DeleteTextures, (GLsizei, const GLuint*))                                      \
  X(void, BindTexture, (GLenum, GLuint))                                                 \
  X(void, ActiveTexture, (GLenum))                                                       \
  X(void, TexImage2D,                                                                    \
    (GLenum, GLint, GLint, GLsizei, GLsizei, GLint, GLenum, GLenum, const void*))        \
  X(void, TexParameteri, (GLenum, GLenum, GLint))

struct Gl {
#define ZEROG_GL_DECLARE(ret, name, params) ret(APIENTRY* name) params = nullptr;
  ZEROG_GL_FUNCTIONS(ZEROG_GL_DECLARE)
#undef ZEROG_GL_DECLARE

  // Fills every entry from `lookup` (name with the "gl" prefix → address). Throws naming the
  // first entry point the implementation lacks.
  void Load(const std::function<void*(const char*)>& lookup);
};

}  // namespace zerog::render
