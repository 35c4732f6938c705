#include "sim/render/gl_api.hpp"

#include <stdexcept>

namespace zerog::render {

void Gl::Load(const std::function<void*(const char*)>& lookup) {
#define ZEROG_GL_LOAD(ret, name, params)                                          \
  name = reinterpret_cast<ret(APIENTRY*) params>(lookup("gl" #name));             \
  if (name == nullptr) {                                                          \
    throw std::runtime_error("the OpenGL library has no gl" #name                 \
                             " (an OpenGL 4.5 core implementation is required)"); \
  }
  ZEROG_GL_FUNCTIONS(ZEROG_GL_LOAD)
#undef ZEROG_GL_LOAD
}

}  // namespace zerog::render
