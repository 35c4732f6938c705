#include "sim/render/renderer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim/render/shaders.hpp"

namespace zerog::render {

namespace {

using Mat4f = Eigen::Matrix4f;

Mat4f LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, Eigen::Vector3d up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  if (std::abs(f.dot(up.normalized())) > 0.999) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m.cast<float>();
}

Mat4f Perspective(double fov_y_deg, double aspect, double near_m, double far_m) {
  const double t = 1.0 / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = t / aspect;
  m(1, 1) = t;
  m(2, 2) = (far_m + near_m) / (near_m - far_m);
  m(2, 3) = 2.0 * far_m * near_m / (near_m - far_m);
  m(3, 2) = -1.0;
  return m.cast<float>();
}

}  // namespace

struct Renderer::Impl {
  struct GpuMesh {
    GLuint vao{0}, vbo{0}, ebo{0};
    GLsizei count{0};
    bool closed{false};  // Mesh::closed: opaque draws cull its back faces
  };
  struct Item {
    int mesh;
    Mat4f model;
    Rgba rgba;
    float depth;  // distance to the eye, for sorting the translucent ones
    bool shadow;
  };
  std::vector<GpuMesh> meshes;
  std::vector<Item> opaque, translucent;
  std::vector<std::pair<std::vector<Eigen::Vector3f>, Rgba>> lines;
  std::vector<float> hud_text;  // x, y, u, v per vertex, 6 vertices per glyph
  std::vector<std::pair<std::size_t, Rgba>> text_runs;  // (vertex count, colour)
  std::vector<std::pair<std::array<float, 4>, Rgba>> panels;
  GlProgram mesh, shadow, floor, line, hud;
  GLuint fbo_ms{0}, color_ms{0}, depth_ms{0}, fbo{0}, color{0};
  GLuint line_vao{0}, line_vbo{0}, hud_vao{0}, hud_vbo{0}, atlas{0};
  int floor_mesh{-1};
  Mat4f view_proj{Mat4f::Identity()};
  Eigen::Vector3d eye{Eigen::Vector3d::Zero()};
  std::vector<std::uint8_t> readback;  // the last frame as read (RGBA, bottom row first)

  // The steps of a frame (Renderer::Finish), in order; the draws add their triangles to
  // `triangles`.
  void Clear(const Gl& gl, int width, int height) const;
  void Use(const Gl& gl, const GlProgram& p) const;
  // `cull`: cull the back faces of a closed mesh (opaque and shadow draws; translucent ones
  // show both faces, as they blend both).
  void DrawItem(const Gl& gl, const GlProgram& p, const Item& it, bool cull,
                std::size_t& triangles) const;
  void DrawFloor(const Gl& gl, std::size_t& triangles) const;
  void DrawShadows(const Gl& gl, std::size_t& triangles) const;
  void DrawLines(const Gl& gl) const;
  void DrawTranslucent(const Gl& gl, std::size_t& triangles);
  void DrawHud(const Gl& gl, int width, int height) const;
};

namespace {

const Eigen::Vector3f kBackground(0.80, 0.84, 0.88);
// Light directions (towards the light).
const Eigen::Vector3f kKey = Eigen::Vector3f(0.35, 0.45, 0.82).normalized();
const Eigen::Vector3f kFill = Eigen::Vector3f(-0.6, -0.3, 0.4).normalized();

}  // namespace

Renderer::Renderer(GlContext& context, const RendererOptions& options)
    : context_(context), gl_(context.gl()), options_(options), impl_(std::make_unique<Impl>()) {
  if (options_.width <= 0 || options_.height <= 0 || options_.width > 8192 ||
      options_.height > 8192) {
    throw std::invalid_argument("frame size must be between 1x1 and 8192x8192");
  }
  context_.MakeCurrent();
  font_ = std::make_unique<FontAtlas>(
      options_.font_path.empty() ? DefaultFontPath() : options_.font_path,
      std::max(10, options_.height / 36));
  const Gl& gl = gl_;
  Impl& m = *impl_;
  m.mesh = MakeProgram(gl, Program::kMesh);
  m.shadow = MakeProgram(gl, Program::kShadow);
  m.floor = MakeProgram(gl, Program::kFloor);
  m.line = MakeProgram(gl, Program::kLine);
  m.hud = MakeProgram(gl, Program::kHud);

  // Multisampled colour + depth/stencil, resolved into a single-sample colour buffer.
  const int samples = options_.samples <= 1 ? 0 : options_.samples;
  gl.GenFramebuffers(1, &m.fbo_ms);
  gl.GenRenderbuffers(1, &m.color_ms);
  gl.GenRenderbuffers(1, &m.depth_ms);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo_ms);
  gl.BindRenderbuffer(GL_RENDERBUFFER, m.color_ms);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, options_.width,
                                    options_.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.color_ms);
  gl.BindRenderbuffer(GL_RENDERBUFFER, m.depth_ms);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, options_.width,
                                    options_.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                             m.depth_ms);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("multisampled framebuffer is incomplete");
  }
  gl.GenFramebuffers(1, &m.fbo);
  gl.GenRenderbuffers(1, &m.color);
  gl.BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  gl.BindRenderbuffer(GL_RENDERBUFFER, m.color);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, options_.width, options_.height);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.color);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("resolve framebuffer is incomplete");
  }

  gl.GenVertexArrays(1, &m.line_vao);
  gl.GenBuffers(1, &m.line_vbo);
  gl.BindVertexArray(m.line_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.line_vbo);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  gl.GenVertexArrays(1, &m.hud_vao);
  gl.GenBuffers(1, &m.hud_vbo);
  gl.BindVertexArray(m.hud_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, m.hud_vbo);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 4, GL_FLOAT, GL_FALSE, 4 * sizeof(float), nullptr);
  gl.BindVertexArray(0);

  gl.GenTextures(1, &m.atlas);
  gl.BindTexture(GL_TEXTURE_2D, m.atlas);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_R8, font_->width(), font_->height(), 0, GL_RED,
                GL_UNSIGNED_BYTE, font_->coverage().data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);

  Mesh floor;
  const double h = options_.floor_half_m;
  floor.vertices = {float(-h), float(-h), 0, 0, 0, 1, float(h),  float(-h), 0, 0, 0, 1,
                    float(h),  float(h),  0, 0, 0, 1, float(-h), float(h),  0, 0, 0, 1};
  floor.indices = {0, 1, 2, 0, 2, 3};
  m.floor_mesh = AddMesh(floor);
  if (gl.GetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL error while setting up");
}

Renderer::~Renderer() {
  try {
    context_.MakeCurrent();  // its objects live in its own context
  } catch (const std::exception&) {
    return;  // nothing to delete them in: they go with the context
  }
  const Gl& gl = gl_;
  Impl& m = *impl_;
  for (const auto& g : m.meshes) {
    gl.DeleteVertexArrays(1, &g.vao);
    gl.DeleteBuffers(1, &g.vbo);
    gl.DeleteBuffers(1, &g.ebo);
  }
  gl.DeleteVertexArrays(1, &m.line_vao);
  gl.DeleteBuffers(1, &m.line_vbo);
  gl.DeleteVertexArrays(1, &m.hud_vao);
  gl.DeleteBuffers(1, &m.hud_vbo);
  gl.DeleteTextures(1, &m.atlas);
  gl.DeleteRenderbuffers(1, &m.color_ms);
  gl.DeleteRenderbuffers(1, &m.depth_ms);
  gl.DeleteRenderbuffers(1, &m.color);
  gl.DeleteFramebuffers(1, &m.fbo_ms);
  gl.DeleteFramebuffers(1, &m.fbo);
  for (GLuint p : {m.mesh.id, m.shadow.id, m.floor.id, m.line.id, m.hud.id}) gl.DeleteProgram(p);
}

int Renderer::AddMesh(const Mesh& mesh) {
  const Gl& gl = gl_;
  Impl::GpuMesh g;
  gl.GenVertexArrays(1, &g.vao);
  gl.GenBuffers(1, &g.vbo);
  gl.GenBuffers(1, &g.ebo);
  gl.BindVertexArray(g.vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
                mesh.vertices.data(), GL_STATIC_DRAW);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER,
                static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                mesh.indices.data(), GL_STATIC_DRAW);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                         reinterpret_cast<const void*>(3 * sizeof(float)));
  gl.BindVertexArray(0);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  g.closed = mesh.closed;
  impl_->meshes.push_back(g);
  return static_cast<int>(impl_->meshes.size()) - 1;
}

void Renderer::Begin(const Camera& camera) {
  context_.MakeCurrent();  // a frame draws into this renderer's context, whatever is current
  Impl& m = *impl_;
  m.opaque.clear();
  m.translucent.clear();
  m.lines.clear();
  m.hud_text.clear();
  m.text_runs.clear();
  m.panels.clear();
  m.eye = camera.eye_W;
  const double aspect = static_cast<double>(options_.width) / options_.height;
  m.view_proj = Perspective(camera.fov_y_deg, aspect, 0.02, 60.0) *
                LookAt(camera.eye_W, camera.target_W, camera.up_W);
}

void Renderer::Draw(int mesh, const Eigen::Isometry3d& X_W, const Rgba& rgba,
                    const Eigen::Vector3d& scale, bool shadow) {
  Eigen::Matrix4d model = X_W.matrix();
  model.block<3, 3>(0, 0) = X_W.linear() * scale.asDiagonal();
  const float depth = static_cast<float>((X_W.translation() - impl_->eye).norm());
  Impl::Item item{mesh, model.cast<float>(), rgba, depth, shadow};
  (rgba.w() < 1.0f ? impl_->translucent : impl_->opaque).push_back(item);
}

void Renderer::Line(const std::vector<Eigen::Vector3f>& points, const Rgba& rgba) {
  if (points.size() >= 2) impl_->lines.emplace_back(points, rgba);
}

void Renderer::Panel(int x, int y, int w, int h, const Rgba& rgba) {
  impl_->panels.push_back({{float(x), float(y), float(w), float(h)}, rgba});
}

void Renderer::Text(int x, int y, const std::string& text, const Rgba& rgba) {
  Impl& m = *impl_;
  const float aw = static_cast<float>(font_->width()), ah = static_cast<float>(font_->height());
  std::size_t n = 0;
  for (char c : text) {
    const FontAtlas::Glyph& g = font_->glyph(c);
    if (g.w > 0 && g.h > 0) {
      const float x0 = float(x + g.bearing_x), y0 = float(y - g.bearing_y);
      const float x1 = x0 + float(g.w), y1 = y0 + float(g.h);
      const float u0 = g.x / aw, v0 = g.y / ah, u1 = (g.x + g.w) / aw, v1 = (g.y + g.h) / ah;
      m.hud_text.insert(m.hud_text.end(), {x0, y0, u0, v0, x1, y0, u1, v0, x1, y1, u1, v1,
                                           x0, y0, u0, v0, x1, y1, u1, v1, x0, y1, u0, v1});
      n += 6;
    }
    x += g.advance;
  }
  m.text_runs.emplace_back(n, rgba);
}

void Renderer::Impl::Clear(const Gl& gl, int width, int height) const {
  gl.BindFramebuffer(GL_FRAMEBUFFER, fbo_ms);
  gl.Viewport(0, 0, width, height);
  gl.ClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
  gl.ClearStencil(0);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  gl.Disable(GL_CULL_FACE);
  gl.Disable(GL_BLEND);
}

void Renderer::Impl::DrawItem(const Gl& gl, const GlProgram& p, const Item& it, bool cull,
                              std::size_t& triangles) const {
  const GpuMesh& g = meshes[it.mesh];
  // Culling back faces halves what the rasterizer does for a solid, whose back faces the front
  // ones hide (with 4× multisampling llvmpipe's rasterizer, not its vertex work, sets the
  // pace). A mirroring pose turns the winding over.
  if (cull && g.closed) {
    gl.Enable(GL_CULL_FACE);
    gl.FrontFace(it.model.block<3, 3>(0, 0).determinant() < 0.0f ? GL_CW : GL_CCW);
  } else {
    gl.Disable(GL_CULL_FACE);
  }
  const Eigen::Matrix3f normal = it.model.block<3, 3>(0, 0).inverse().transpose();
  gl.UniformMatrix4fv(p.model, 1, GL_FALSE, it.model.data());
  if (p.normal >= 0) gl.UniformMatrix3fv(p.normal, 1, GL_FALSE, normal.data());
  if (p.color >= 0) gl.Uniform4fv(p.color, 1, it.rgba.data());
  gl.BindVertexArray(g.vao);
  gl.DrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT, nullptr);
  triangles += static_cast<std::size_t>(g.count) / 3;
}

void Renderer::Impl::Use(const Gl& gl, const GlProgram& p) const {
  const Eigen::Vector3f eye_f = eye.cast<float>();
  gl.UseProgram(p.id);
  gl.UniformMatrix4fv(p.view_proj, 1, GL_FALSE, view_proj.data());
  if (p.eye >= 0) gl.Uniform3fv(p.eye, 1, eye_f.data());
  if (p.key >= 0) gl.Uniform3fv(p.key, 1, kKey.data());
  if (p.fill >= 0) gl.Uniform3fv(p.fill, 1, kFill.data());
  if (p.background >= 0) gl.Uniform3fv(p.background, 1, kBackground.data());
}

void Renderer::Impl::DrawFloor(const Gl& gl, std::size_t& triangles) const {
  Use(gl, floor);
  DrawItem(gl, floor, {floor_mesh, Mat4f::Identity(), Rgba::Ones(), 0.0f, false}, false, triangles);
}

// Each opaque mesh flattened onto z = 0 along the key light; the stencil lets a floor pixel
// darken once however many shadows overlap there. Of a closed mesh only the triangles facing
// the light are drawn: flattened, they cover its whole shadow (its silhouette from the light),
// and seen from above the floor they are the front faces.
void Renderer::Impl::DrawShadows(const Gl& gl, std::size_t& triangles) const {
  Mat4f project = Mat4f::Identity();
  project(0, 2) = -kKey.x() / kKey.z();
  project(1, 2) = -kKey.y() / kKey.z();
  project(2, 2) = 0.0f;
  project(2, 3) = 0.0005f;  // just above the floor
  Use(gl, shadow);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  gl.Enable(GL_STENCIL_TEST);
  gl.StencilFunc(GL_EQUAL, 0, 0xff);
  gl.StencilOp(GL_KEEP, GL_KEEP, GL_INCR);
  gl.DepthMask(GL_FALSE);
  for (const Item& it : opaque) {
    if (!it.shadow || it.model(2, 3) < -0.01f) continue;  // below the floor: none
    Item s = it;
    s.model = project * it.model;
    DrawItem(gl, shadow, s, true, triangles);
  }
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_STENCIL_TEST);
  gl.Disable(GL_BLEND);
  gl.Disable(GL_CULL_FACE);
}

void Renderer::Impl::DrawLines(const Gl& gl) const {
  if (lines.empty()) return;
  Use(gl, line);
  gl.BindVertexArray(line_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, line_vbo);
  for (const auto& [pts, rgba] : lines) {
    gl.Uniform4fv(line.color, 1, rgba.data());
    gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pts.size() * sizeof(pts[0])), pts.data(),
                  GL_STREAM_DRAW);
    gl.DrawArrays(GL_LINE_STRIP, 0, static_cast<GLsizei>(pts.size()));
  }
}

// Back to front, without depth writes.
void Renderer::Impl::DrawTranslucent(const Gl& gl, std::size_t& triangles) {
  std::stable_sort(translucent.begin(), translucent.end(),
                   [](const Item& a, const Item& b) { return a.depth > b.depth; });
  Use(gl, mesh);
  gl.DepthMask(GL_FALSE);
  for (const Item& it : translucent) DrawItem(gl, mesh, it, false, triangles);
  gl.DepthMask(GL_TRUE);
}

// Panels, then text, over everything.
void Renderer::Impl::DrawHud(const Gl& gl, int width, int height) const {
  gl.Disable(GL_DEPTH_TEST);
  gl.UseProgram(hud.id);
  gl.Uniform2f(hud.size, float(width), float(height));
  gl.BindVertexArray(hud_vao);
  gl.BindBuffer(GL_ARRAY_BUFFER, hud_vbo);
  gl.Uniform1i(hud.solid, 1);
  for (const auto& [r, rgba] : panels) {
    const float x0 = r[0], y0 = r[1], x1 = r[0] + r[2], y1 = r[1] + r[3];
    const float q[] = {x0, y0, 0, 0, x1, y0, 0, 0, x1, y1, 0, 0,
                       x0, y0, 0, 0, x1, y1, 0, 0, x0, y1, 0, 0};
    gl.Uniform4fv(hud.color, 1, rgba.data());
    gl.BufferData(GL_ARRAY_BUFFER, sizeof q, q, GL_STREAM_DRAW);
    gl.DrawArrays(GL_TRIANGLES, 0, 6);
  }
  if (hud_text.empty()) return;
  gl.Uniform1i(hud.solid, 0);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, atlas);
  gl.Uniform1i(hud.atlas, 0);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(hud_text.size() * sizeof(float)),
                hud_text.data(), GL_STREAM_DRAW);
  GLint first = 0;
  for (const auto& [n, rgba] : text_runs) {
    gl.Uniform4fv(hud.color, 1, rgba.data());
    gl.DrawArrays(GL_TRIANGLES, first, static_cast<GLsizei>(n));
    first += static_cast<GLint>(n);
  }
}

void Renderer::Finish(std::vector<std::uint8_t>& rgb) {
  const Gl& gl = gl_;
  Impl& m = *impl_;
  triangles_ = 0;
  m.Clear(gl, options_.width, options_.height);
  // 1. Floor, 2. shadows on it, 3. opaque meshes, 4. line strips, 5. translucent meshes,
  // 6. the HUD.
  m.DrawFloor(gl, triangles_);
  if (options_.shadows) m.DrawShadows(gl, triangles_);
  m.Use(gl, m.mesh);
  for (const Impl::Item& it : m.opaque) m.DrawItem(gl, m.mesh, it, true, triangles_);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_BLEND);
  gl.BlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  m.DrawLines(gl);
  m.DrawTranslucent(gl, triangles_);
  m.DrawHud(gl, options_.width, options_.height);
  gl.Disable(GL_BLEND);
  gl.BindVertexArray(0);
  Resolve(rgb);
}

void Renderer::ClearAndRead(std::vector<std::uint8_t>& rgb) {
  const Gl& gl = gl_;
  gl.BindFramebuffer(GL_FRAMEBUFFER, impl_->fbo_ms);
  gl.Viewport(0, 0, options_.width, options_.height);
  gl.ClearColor(kBackground.x(), kBackground.y(), kBackground.z(), 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  Resolve(rgb);
}

void Renderer::Resolve(std::vector<std::uint8_t>& rgb) {
  const Gl& gl = gl_;
  Impl& m = *impl_;
  const int w = options_.width, h = options_.height;
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo_ms);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, m.fbo);
  gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
  gl.PixelStorei(GL_PACK_ALIGNMENT, 4);
  // Read as RGBA, the buffer's own layout (Mesa copies it; asked for RGB it converts pixel by
  // pixel, about 30 % slower at 640×480), then drop alpha while flipping the rows: GL rows run
  // bottom-up, image files top-down.
  m.readback.resize(static_cast<std::size_t>(w) * h * 4);
  gl.ReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, m.readback.data());
  rgb.resize(static_cast<std::size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* src = m.readback.data() + static_cast<std::size_t>(h - 1 - y) * w * 4;
    std::uint8_t* dst = rgb.data() + static_cast<std::size_t>(y) * w * 3;
    for (int x = 0; x < w; ++x, src += 4, dst += 3) {
      dst[0] = src[0];
      dst[1] = src[1];
      dst[2] = src[2];
    }
  }
  if (gl.GetError() != GL_NO_ERROR) throw std::runtime_error("OpenGL error while rendering");
}

}  // namespace zerog::render
