// The renderer's GLSL programs: lit meshes, their shadows flattened on the floor, the gridded
// floor, lines, and the overlay's panels and text (docs/rendering.md). Each is compiled and
// linked once per context, its uniforms looked up once.
#pragma once

#include "sim/render/gl_api.hpp"

namespace zerog::render {

// A linked program and the locations of the uniforms the renderer sets (−1 where a program does
// not use one).
struct GlProgram {
  GLuint id{0};
  GLint view_proj{-1}, model{-1}, normal{-1}, color{-1}, eye{-1}, key{-1}, fill{-1}, background{-1},
      size{-1}, atlas{-1}, solid{-1};
};

enum class Program { kMesh, kShadow, kFloor, kLine, kHud };

// Compiles and links `which` in the current context; throws std::runtime_error with the driver's
// log when a shader does not compile or the program does not link.
GlProgram MakeProgram(const Gl& gl, Program which);

}  // namespace zerog::render
