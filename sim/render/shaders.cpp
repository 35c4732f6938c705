#include "sim/render/shaders.hpp"

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace zerog::render {

namespace {

constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_view_proj;
uniform mat4 u_model;
uniform mat3 u_normal;
out vec3 v_pos;
out vec3 v_normal;
void main() {
  vec4 p = u_model * vec4(a_pos, 1.0);
  v_pos = p.xyz;
  v_normal = u_normal * a_normal;
  gl_Position = u_view_proj * p;
}
)";

// Key light from above and behind the default view, a weaker fill from the other side, sky and
// ground ambient by the normal's z, Blinn-Phong highlights. Both faces are lit (open ducts).
constexpr const char* kMeshFs = R"(#version 330 core
in vec3 v_pos;
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_eye;
uniform vec3 u_key;
uniform vec3 u_fill;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_eye - v_pos);
  if (dot(n, v) < 0.0) n = -n;
  float key = max(dot(n, u_key), 0.0);
  float fill = max(dot(n, u_fill), 0.0);
  vec3 ambient = mix(vec3(0.20, 0.19, 0.18), vec3(0.34, 0.37, 0.42), 0.5 + 0.5 * n.z);
  vec3 h = normalize(u_key + v);
  float spec = pow(max(dot(n, h), 0.0), 48.0) * 0.35;
  vec3 c = u_color.rgb * (ambient + 0.75 * key + 0.25 * fill) + vec3(spec);
  o_color = vec4(c, u_color.a);
}
)";

constexpr const char* kShadowFs = R"(#version 330 core
out vec4 o_color;
void main() { o_color = vec4(0.0, 0.0, 0.0, 0.32); }
)";

// The floor: a light grey square with lines every 0.5 m (heavier every 1 m), anti-aliased by
// their screen-space width, fading into the background with distance.
constexpr const char* kFloorFs = R"(#version 330 core
in vec3 v_pos;
in vec3 v_normal;
uniform vec3 u_eye;
uniform vec3 u_background;
out vec4 o_color;
float grid(vec2 p, float spacing, float width) {
  vec2 q = p / spacing;
  vec2 d = abs(fract(q - 0.5) - 0.5) / fwidth(q);
  return 1.0 - clamp(min(d.x, d.y) - width, 0.0, 1.0);
}
void main() {
  vec3 base = vec3(0.62, 0.63, 0.62);
  float minor = grid(v_pos.xy, 0.5, 0.2);
  float major = grid(v_pos.xy, 1.0, 0.8);
  vec3 c = mix(base, vec3(0.45, 0.46, 0.47), minor * 0.6);
  c = mix(c, vec3(0.32, 0.33, 0.35), major * 0.8);
  float fade = clamp((length(v_pos - u_eye) - 6.0) / 10.0, 0.0, 1.0);
  o_color = vec4(mix(c, u_background, fade), 1.0);
}
)";

constexpr const char* kLineVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
void main() { gl_Position = u_view_proj * vec4(a_pos, 1.0); }
)";
constexpr const char* kLineFs = R"(#version 330 core
uniform vec4 u_color;
out vec4 o_color;
void main() { o_color = u_color; }
)";

// 2-D layer: x, y in pixels (top-left origin), u, v in the glyph atlas; u_solid draws panels.
constexpr const char* kHudVs = R"(#version 330 core
layout(location = 0) in vec4 a_xyuv;
uniform vec2 u_size;
out vec2 v_uv;
void main() {
  v_uv = a_xyuv.zw;
  gl_Position = vec4(2.0 * a_xyuv.x / u_size.x - 1.0, 1.0 - 2.0 * a_xyuv.y / u_size.y, 0.0, 1.0);
}
)";
constexpr const char* kHudFs = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_atlas;
uniform vec4 u_color;
uniform int u_solid;
out vec4 o_color;
void main() {
  float a = u_solid == 1 ? 1.0 : texture(u_atlas, v_uv).r;
  o_color = vec4(u_color.rgb, u_color.a * a);
}
)";

GLuint Compile(const Gl& gl, GLenum type, const char* src) {
  const GLuint s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader does not compile: ") + log);
  }
  return s;
}

void Link(const Gl& gl, GlProgram& p, const char* vs, const char* fs) {
  const GLuint v = Compile(gl, GL_VERTEX_SHADER, vs), f = Compile(gl, GL_FRAGMENT_SHADER, fs);
  p.id = gl.CreateProgram();
  gl.AttachShader(p.id, v);
  gl.AttachShader(p.id, f);
  gl.LinkProgram(p.id);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p.id, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetProgramInfoLog(p.id, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shaders do not link: ") + log);
  }
  auto u = [&](const char* n) { return gl.GetUniformLocation(p.id, n); };
  p.view_proj = u("u_view_proj");
  p.model = u("u_model");
  p.normal = u("u_normal");
  p.color = u("u_color");
  p.eye = u("u_eye");
  p.key = u("u_key");
  p.fill = u("u_fill");
  p.background = u("u_background");
  p.size = u("u_size");
  p.atlas = u("u_atlas");
  p.solid = u("u_solid");
}

}  // namespace

GlProgram MakeProgram(const Gl& gl, Program which) {
  // Vertex and fragment source of each Program, in the enum's order.
  static constexpr std::array<std::array<const char*, 2>, 5> kSources = {{
      {kMeshVs, kMeshFs},
      {kMeshVs, kShadowFs},
      {kMeshVs, kFloorFs},
      {kLineVs, kLineFs},
      {kHudVs, kHudFs},
  }};
  const auto& [vs, fs] = kSources[static_cast<std::size_t>(which)];
  GlProgram p;
  Link(gl, p, vs, fs);
  return p;
}

}  // namespace zerog::render
