// An OpenGL 4.5 core context without a display, behind one small interface with two backends:
//   osmesa  Mesa's off-screen library (libOSMesa.so.8; Debian 12's default; removed in Mesa 25.1)
//   egl     EGL on Mesa's surfaceless platform (EGL_PLATFORM_SURFACELESS_MESA), no config and
//           no surface: the renderer draws into its own framebuffer object either way.
// Both libraries are opened at run time (dlopen), so nothing GL is needed to run trials.
// A context on a software rasterizer slower than llvmpipe (softpipe, about 20× slower) is refused
// unless ZEROG_ALLOW_SLOW_GL=1: a render that silently takes twenty times longer is a trap.
#pragma once

#include <memory>
#include <string>

#include "sim/render/gl_api.hpp"

namespace zerog::render {

enum class Backend { kAuto, kOsMesa, kEgl };
// "auto", "osmesa" or "egl"; throws std::invalid_argument otherwise.
Backend ParseBackend(const std::string& name);

class GlContext {
 public:
  virtual ~GlContext() = default;
  // "osmesa" or "egl".
  virtual const char* backend() const = 0;
  // Makes this the thread's current context again: another context made current since (a second
  // renderer's, a test's) leaves GL calls going to that one, or nowhere once it is destroyed.
  virtual void MakeCurrent() = 0;
  const Gl& gl() const { return gl_; }
  // GL_RENDERER and GL_VERSION of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  std::string renderer() const;
  std::string version() const;

 protected:
  Gl gl_;
};

// Creates and makes current a context of the backend asked for; kAuto tries OSMesa, then EGL.
// Throws std::runtime_error saying what each backend tried answered.
std::unique_ptr<GlContext> CreateGlContext(Backend backend);

}  // namespace zerog::render
