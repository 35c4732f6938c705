#include "sim/render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

namespace zerog::render {

namespace {

// llvmpipe rasterizes with LP_NUM_THREADS threads (default: one per core). Its output does
// not depend on the count; set it explicitly so that a render uses the cores it was measured on.
void DefaultRasterizerThreads() {
  if (std::getenv("LP_NUM_THREADS") == nullptr) {
    const unsigned n = std::max(1u, std::thread::hardware_concurrency());
    setenv("LP_NUM_THREADS", std::to_string(n).c_str(), 0);
  }
}

// Mesa dereferences a null screen when GALLIUM_DRIVER names a driver it does not have (a
// segmentation fault inside OSMesa, not an error). zerog renders in software: a driver other
// than Mesa's software rasterizers is replaced by llvmpipe, with a note.
void SoftwareGalliumDriver() {
  const char* d = std::getenv("GALLIUM_DRIVER");
  if (d == nullptr) return;
  const std::string driver = d;
  if (driver == "llvmpipe" || driver == "softpipe") return;
  std::fprintf(stderr,
               "zerog: note: GALLIUM_DRIVER=%s is not one of Mesa's software rasterizers "
               "(llvmpipe, softpipe): rendering with llvmpipe\n",
               driver.c_str());
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
}

class Library {
 public:
  // RTLD_NODELETE: Mesa stays mapped until the process exits (it keeps state and threads
  // behind a destroyed context, and leak reports at exit can then name it).
  explicit Library(const char* name)
      : name_(name), handle_(dlopen(name, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE)) {
    if (handle_ == nullptr) {
      const char* e = dlerror();
      error_ = e ? e : "cannot be opened";
    }
  }
  ~Library() {
    if (handle_ != nullptr) dlclose(handle_);
  }
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;
  bool ok() const { return handle_ != nullptr; }
  const std::string& error() const { return error_; }
  template <class F>
  F Get(const char* symbol) const {
    void* p = dlsym(handle_, symbol);
    if (p == nullptr) throw std::runtime_error(name_ + " has no " + symbol);
    return reinterpret_cast<F>(p);
  }

 private:
  std::string name_;
  void* handle_;
  std::string error_;
};

void RefuseSlowRasterizer(const GlContext& c) {
  const std::string r = c.renderer();
  const char* allow = std::getenv("ZEROG_ALLOW_SLOW_GL");
  if (r.find("softpipe") != std::string::npos && !(allow && std::string(allow) == "1")) {
    throw std::runtime_error(std::string(c.backend()) + " gave the softpipe rasterizer (" + r +
                             "), about 20x slower than llvmpipe; set GALLIUM_DRIVER=llvmpipe, "
                             "or ZEROG_ALLOW_SLOW_GL=1 to accept it");
  }
}

class OsMesaContext final : public GlContext {
 public:
  OsMesaContext() : lib_("libOSMesa.so.8") {
    if (!lib_.ok())
      throw std::runtime_error(lib_.error() + " (Debian: apt-get install libosmesa6)");
    using CreateFn = OSMesaContext (*)(const int*, OSMesaContext);
    using ProcFn = OSMESAproc (*)(const char*);
    auto create = lib_.Get<CreateFn>("OSMesaCreateContextAttribs");
    make_current_ = lib_.Get<MakeCurrentFn>("OSMesaMakeCurrent");
    destroy_ = lib_.Get<void (*)(OSMesaContext)>("OSMesaDestroyContext");
    auto proc = lib_.Get<ProcFn>("OSMesaGetProcAddress");
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx_ = create(attribs, nullptr);
    if (ctx_ == nullptr) throw std::runtime_error("OSMesa could not create a 4.5 core context");
    // The default framebuffer is a token 1×1: every frame is drawn into the renderer's FBO.
    if (!make_current_(ctx_, pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
      destroy_(ctx_);
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
    gl_.Load([&](const char* name) { return reinterpret_cast<void*>(proc(name)); });
  }
  ~OsMesaContext() override {
    if (ctx_ != nullptr) destroy_(ctx_);
  }
  const char* backend() const override { return "osmesa"; }
  void MakeCurrent() override {
    if (!make_current_(ctx_, pixel_, GL_UNSIGNED_BYTE, 1, 1)) {
      throw std::runtime_error("OSMesaMakeCurrent failed");
    }
  }

 private:
  using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
  Library lib_;
  OSMesaContext ctx_{nullptr};
  MakeCurrentFn make_current_{nullptr};
  void (*destroy_)(OSMesaContext){nullptr};
  unsigned char pixel_[4]{};
};

class EglContext final : public GlContext {
 public:
  EglContext() : lib_("libEGL.so.1") {
    if (!lib_.ok()) throw std::runtime_error(lib_.error() + " (Debian: apt-get install libegl1)");
    auto get_proc = lib_.Get<PFNEGLGETPROCADDRESSPROC>("eglGetProcAddress");
    auto query = lib_.Get<PFNEGLQUERYSTRINGPROC>("eglQueryString");
    const char* client = query(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (client == nullptr ||
        std::string(client).find("EGL_MESA_platform_surfaceless") == std::string::npos) {
      throw std::runtime_error("EGL has no EGL_MESA_platform_surfaceless");
    }
    auto get_display =
        reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(get_proc("eglGetPlatformDisplayEXT"));
    if (get_display == nullptr) throw std::runtime_error("EGL has no eglGetPlatformDisplayEXT");
    auto initialize = lib_.Get<PFNEGLINITIALIZEPROC>("eglInitialize");
    auto bind_api = lib_.Get<PFNEGLBINDAPIPROC>("eglBindAPI");
    auto create = lib_.Get<PFNEGLCREATECONTEXTPROC>("eglCreateContext");
    make_current_ = lib_.Get<PFNEGLMAKECURRENTPROC>("eglMakeCurrent");
    destroy_ = lib_.Get<PFNEGLDESTROYCONTEXTPROC>("eglDestroyContext");
    terminate_ = lib_.Get<PFNEGLTERMINATEPROC>("eglTerminate");
    dpy_ = get_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (dpy_ == EGL_NO_DISPLAY || !initialize(dpy_, &major, &minor)) {
      throw std::runtime_error("EGL surfaceless display could not be initialised");
    }
    const std::string ext = query(dpy_, EGL_EXTENSIONS);
    for (const char* need : {"EGL_KHR_no_config_context", "EGL_KHR_surfaceless_context"}) {
      if (ext.find(need) == std::string::npos) {
        terminate_(dpy_);
        throw std::runtime_error(std::string("EGL display lacks ") + need);
      }
    }
    if (!bind_api(EGL_OPENGL_API)) {
      terminate_(dpy_);
      throw std::runtime_error("EGL cannot bind the OpenGL API");
    }
    const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                              4,
                              EGL_CONTEXT_MINOR_VERSION,
                              5,
                              EGL_CONTEXT_OPENGL_PROFILE_MASK,
                              EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                              EGL_NONE};
    ctx_ = create(dpy_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
    if (ctx_ == EGL_NO_CONTEXT || !make_current_(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      if (ctx_ != EGL_NO_CONTEXT) destroy_(dpy_, ctx_);
      terminate_(dpy_);
      throw std::runtime_error("EGL could not create a current 4.5 core context");
    }
    gl_.Load([&](const char* name) { return reinterpret_cast<void*>(get_proc(name)); });
  }
  ~EglContext() override {
    if (ctx_ != EGL_NO_CONTEXT) destroy_(dpy_, ctx_);
    if (dpy_ != EGL_NO_DISPLAY) terminate_(dpy_);
  }
  const char* backend() const override { return "egl"; }
  void MakeCurrent() override {
    if (!make_current_(dpy_, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx_)) {
      throw std::runtime_error("eglMakeCurrent failed");
    }
  }

 private:
  Library lib_;
  EGLDisplay dpy_{EGL_NO_DISPLAY};
  EGLContext ctx_{EGL_NO_CONTEXT};
  PFNEGLMAKECURRENTPROC make_current_{nullptr};
  PFNEGLDESTROYCONTEXTPROC destroy_{nullptr};
  PFNEGLTERMINATEPROC terminate_{nullptr};
};

}  // namespace

Backend ParseBackend(const std::string& name) {
  if (name == "auto") return Backend::kAuto;
  if (name == "osmesa") return Backend::kOsMesa;
  if (name == "egl") return Backend::kEgl;
  throw std::invalid_argument("unknown GL backend '" + name + "' (auto, osmesa or egl)");
}

std::string GlContext::renderer() const {
  const GLubyte* s = gl_.GetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "?";
}
std::string GlContext::version() const {
  const GLubyte* s = gl_.GetString(GL_VERSION);
  return s ? reinterpret_cast<const char*>(s) : "?";
}

std::unique_ptr<GlContext> CreateGlContext(Backend backend) {
  DefaultRasterizerThreads();
  SoftwareGalliumDriver();
  std::vector<std::string> tried;
  auto attempt = [&](auto make, const char* what) -> std::unique_ptr<GlContext> {
    try {
      std::unique_ptr<GlContext> c = make();
      RefuseSlowRasterizer(*c);
      return c;
    } catch (const std::exception& e) {
      tried.push_back(std::string(what) + ": " + e.what());
      return nullptr;
    }
  };
  std::unique_ptr<GlContext> c;
  if (backend != Backend::kEgl) {
    c = attempt([] { return std::make_unique<OsMesaContext>(); }, "osmesa");
    if (c) return c;
  }
  if (backend != Backend::kOsMesa) {
    c = attempt([] { return std::make_unique<EglContext>(); }, "egl");
    if (c) return c;
  }
  std::string msg = "no OpenGL 4.5 core context:";
  for (const std::string& t : tried) msg += " [" + t + "]";
  throw std::runtime_error(msg);
}

}  // namespace zerog::render
