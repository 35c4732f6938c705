// Rendering throughput against its floor, on one context: `build/bench/zerog_render_bench`.
// For each frame size it times (a) the floor: clear + multisample resolve + readback of an empty
// frame, (b) whole frames of capture_tumble (the arm holding the cage, all overlays) drawn and
// read back, (c) the same with PNG encoding on the drawing thread, (d) with PNG encoding on a
// second thread, one frame in flight (as `zerog render` does), and reports frames per second and
// the ratios.
// Best of three runs of 60 frames each (the least disturbed by the other core).
//   zerog_render_bench [--gl auto|osmesa|egl] [--samples N] [--shadows 0|1]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <string>

#include "sim/render/capture_view.hpp"
#include "sim/render/frame_io.hpp"
#include "sim/render/frame_source.hpp"
#include "sim/render/gl_context.hpp"
#include "sim/render/renderer.hpp"
#include "sim/scene/scene.hpp"

namespace {

using Clock = std::chrono::steady_clock;
namespace zr = zerog::render;

template <class F>
double BestFps(int frames, F&& frame) {
  double best = 0.0;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    for (int k = 0; k < frames; ++k) frame(k);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    best = std::max(best, frames / s);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  zr::Backend backend = zr::Backend::kAuto;
  int samples = 4;
  bool shadows = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--gl") == 0) backend = zr::ParseBackend(argv[i + 1]);
    if (std::strcmp(argv[i], "--samples") == 0) samples = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--shadows") == 0) shadows = std::atoi(argv[i + 1]) != 0;
  }
  const zerog::SceneSpec scene =
      zerog::LoadScene(std::string(ZEROG_SOURCE_DIR) + "/scenes/capture_tumble.yaml");
  // A held cage with contacts: the busiest picture of the trial.
  zr::LiveFrames live(scene, zerog::RunMode::kEmulated, std::nullopt);
  zr::FrameState held;
  live.At(14.0, held);

  auto gl = zr::CreateGlContext(backend);
  std::printf("GL: %s, %s; %d samples; LP_NUM_THREADS=%s\n", gl->backend(), gl->renderer().c_str(),
              samples, std::getenv("LP_NUM_THREADS") ? std::getenv("LP_NUM_THREADS") : "-");
  std::printf("%-10s %12s %12s %12s %12s %10s %10s\n", "size", "floor fps", "frame fps", "+png fps",
              "+png 2nd fps", "floor/frame", "triangles");
  const std::filesystem::path png = std::filesystem::temp_directory_path() / "zerog_bench.png";
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
    zr::RendererOptions o;
    o.width = w;
    o.height = h;
    o.samples = samples;
    o.shadows = shadows;
    zr::Renderer r(*gl, o);
    zr::CaptureView view(scene, r);
    std::vector<std::uint8_t> rgb;
    const double floor = BestFps(60, [&](int) { r.ClearAndRead(rgb); });
    const double frame = BestFps(60, [&](int) { view.Render(held, "overview", rgb); });
    const double with_png = BestFps(20, [&](int) {
      view.Render(held, "overview", rgb);
      zr::WritePng(png, w, h, rgb);
    });
    std::vector<std::uint8_t> encoding;
    std::future<void> pending;
    const double png_thread = BestFps(20, [&](int) {
      view.Render(held, "overview", rgb);
      if (pending.valid()) pending.get();
      encoding.swap(rgb);
      pending = std::async(std::launch::async, [&] { zr::WritePng(png, w, h, encoding); });
    });
    if (pending.valid()) pending.get();
    std::printf("%4dx%-5d %12.1f %12.1f %12.1f %12.1f %10.2f %10zu\n", w, h, floor, frame, with_png,
                png_thread, floor / frame, r.triangles_last_frame());
    // Cost of a draw call on its own: 100 small boxes against one.
    const int box = r.AddMesh(zr::Box({0.01, 0.01, 0.01}));
    for (int n : {1, 100}) {
      const double fps = BestFps(30, [&](int) {
        r.Begin(zr::Camera{});
        for (int i = 0; i < n; ++i) {
          Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
          X.translation() = Eigen::Vector3d(0.02 * (i % 10), 0.02 * (i / 10), 1.0);
          r.Draw(box, X, {0.5f, 0.5f, 0.5f, 1.0f});
        }
        r.Finish(rgb);
      });
      std::printf("  %3d boxes: %.1f fps\n", n, fps);
    }
  }
  std::filesystem::remove(png);
  return 0;
}
