// A small forward renderer on an OpenGL 4.5 core context: lit meshes (a key light, a fill and a
// sky/ground ambient), planar shadows of the opaque meshes on the lab floor, a procedural floor
// grid, translucent meshes drawn back to front after the opaque ones, line strips (trails) and
// a 2-D layer of panels and text (HUD). Draws into its own multisampled framebuffer object and
// reads frames back as top-down RGB rows.
//
// A frame: Begin(camera) → Draw…/Line…/Text… in any order → Finish(pixels). Draw calls are
// collected and issued at Finish in a fixed order, so the picture does not depend on the order
// the caller makes them in.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/render/font.hpp"
#include "sim/render/gl_context.hpp"
#include "sim/render/mesh.hpp"

namespace zerog::render {

struct Camera {
  Eigen::Vector3d eye_W{3.0, -3.0, 2.0};
  Eigen::Vector3d target_W{0.0, 0.0, 1.0};
  Eigen::Vector3d up_W{0.0, 0.0, 1.0};
  double fov_y_deg{40.0};
};

using Rgba = Eigen::Vector4f;

struct RendererOptions {
  int width{640}, height{480};
  int samples{4};            // multisampling; 1: none
  bool shadows{true};        // planar shadows on the floor
  double floor_half_m{6.0};  // the floor is a square of this half size about the origin
  std::string font_path;     // empty: DefaultFontPath()
};

class Renderer {
 public:
  Renderer(GlContext& context, const RendererOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int width() const { return options_.width; }
  int height() const { return options_.height; }
  const FontAtlas& font() const { return *font_; }

  // Uploads a mesh; returns its handle.
  int AddMesh(const Mesh& mesh);

  void Begin(const Camera& camera);
  // A mesh at pose X_W, scaled along its own axes; alpha < 1 draws it translucent. Opaque
  // meshes cast a shadow on the floor unless `shadow` is false (markers, arrows).
  void Draw(int mesh, const Eigen::Isometry3d& X_W, const Rgba& rgba,
            const Eigen::Vector3d& scale = Eigen::Vector3d::Ones(), bool shadow = true);
  // A polyline in the world (a trail), one pixel wide.
  void Line(const std::vector<Eigen::Vector3f>& points_W, const Rgba& rgba);
  // 2-D layer, pixel coordinates from the top-left corner: a filled rectangle, and text whose
  // baseline starts at (x, y).
  void Panel(int x, int y, int w, int h, const Rgba& rgba);
  void Text(int x, int y, const std::string& text, const Rgba& rgba);
  // Renders what was collected and reads the frame back: width × height × 3 bytes, top row
  // first.
  void Finish(std::vector<std::uint8_t>& rgb);
  // Only clears and reads back (the floor of the rendering benchmark).
  void ClearAndRead(std::vector<std::uint8_t>& rgb);

  std::size_t triangles_last_frame() const { return triangles_; }

 private:
  struct Impl;
  void Resolve(std::vector<std::uint8_t>& rgb);

  GlContext& context_;
  const Gl& gl_;
  RendererOptions options_;
  std::unique_ptr<FontAtlas> font_;
  std::unique_ptr<Impl> impl_;
  std::size_t triangles_{0};
};

}  // namespace zerog::render
