#include "sim/render/render_run.hpp"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <future>
#include <stdexcept>

#include "sim/render/capture_view.hpp"
#include "sim/render/frame_io.hpp"
#include "sim/render/frame_source.hpp"
#include "sim/render/renderer.hpp"
#include "sim/scene.hpp"

namespace zerog::render {

Json Render(const RenderRequest& req) {
  namespace fs = std::filesystem;
  const auto wall0 = std::chrono::steady_clock::now();
  const bool replay = fs::is_directory(req.input);
  SceneSpec scene;
  std::unique_ptr<ReplayFrames> replayed;
  std::unique_ptr<LiveFrames> live;
  if (replay) {
    if (req.seed) throw std::invalid_argument("--seed applies to a scene, not to a recorded run");
    replayed = std::make_unique<ReplayFrames>(req.input, req.mode, req.overrides);
    scene = replayed->scene();
  } else {
    scene = LoadScene(req.input, req.overrides);
    if (req.seed) scene.seed = *req.seed;
  }
  RenderSpec& rs = scene.render;
  if (req.fps) rs.fps = *req.fps;
  if (req.width) rs.width = *req.width;
  if (req.height) rs.height = *req.height;
  if (req.camera) rs.camera = *req.camera;
  if (!(rs.fps > 0.0 && rs.fps <= 1000.0))
    throw std::invalid_argument("--fps must be in (0, 1000]");
  if (rs.width < 16 || rs.height < 16 || rs.width > 8192 || rs.height > 8192) {
    throw std::invalid_argument("--size must be between 16x16 and 8192x8192");
  }

  // The GL context first: a machine that cannot render says so before simulating anything.
  std::unique_ptr<GlContext> gl = CreateGlContext(req.backend);
  RendererOptions ro;
  ro.width = rs.width;
  ro.height = rs.height;
  ro.shadows = rs.shadows;
  Renderer renderer(*gl, ro);
  CaptureView view(scene, renderer);
  view.CheckCamera(rs.camera);

  std::error_code ec;
  fs::create_directories(req.out / "frames", ec);
  if (ec) throw std::runtime_error(req.out.string() + ": cannot create: " + ec.message());
  if (!replay) live = std::make_unique<LiveFrames>(scene, req.mode, req.out / "run");
  FrameSource& source = replay ? static_cast<FrameSource&>(*replayed) : *live;

  std::unique_ptr<VideoPipe> video;
  Json video_info = nullptr;
  std::string video_note;
  if (req.video) {
    const std::string ffmpeg = FindFfmpeg();
    if (ffmpeg.empty()) {
      video_note = "no ffmpeg on PATH: frames only (Debian: apt-get install ffmpeg)";
    } else if (rs.width % 2 != 0 || rs.height % 2 != 0) {
      video_note = "odd frame size: H.264 (yuv420p) needs an even width and height; frames only";
    } else {
      std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is an error, not a silent exit
      video = std::make_unique<VideoPipe>(ffmpeg, req.out / (rs.camera + ".mp4"), rs.width,
                                          rs.height, rs.fps);
      video_info = (req.out / (rs.camera + ".mp4")).filename().string();
    }
  } else {
    video_note = "video not asked for";
  }
  if (!video_note.empty() && !req.quiet) std::fprintf(stderr, "render: %s\n", video_note.c_str());

  const double end = std::min(source.end_s(), req.until_s.value_or(source.end_s()));
  const long frames = std::lround(std::floor(end * rs.fps + 1e-9)) + 1;
  // Frame k is encoded (PNG, video pipe) on a second thread while frame k + 1 is simulated
  // and drawn; one frame in flight, so files and video keep their order.
  std::vector<std::uint8_t> rgb, encoding;
  std::future<void> pending;
  auto encode = [&, out = req.out, png = req.png, w = rs.width, h = rs.height](long k) {
    if (png) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06ld.png", k);
      WritePng(out / "frames" / name, w, h, encoding);
    }
    if (video) video->Write(encoding);
  };
  FrameState f;
  double render_s = 0.0;
  long written = 0;
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / rs.fps;
    if (!source.At(t, f)) break;
    const auto r0 = std::chrono::steady_clock::now();
    view.Render(f, rs.camera, rgb);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    if (pending.valid()) pending.get();  // rethrows what the encoder threw
    encoding.swap(rgb);
    pending = std::async(std::launch::async, encode, k);
    ++written;
    if (!req.quiet && (k % 60 == 0 || k + 1 == frames)) {
      std::fprintf(stderr, "\rrender: frame %ld/%ld  t %.2f s", k + 1, frames, f.t_s);
    }
  }
  if (pending.valid()) pending.get();
  if (!req.quiet) std::fprintf(stderr, "\n");
  if (video) video->Close();

  Json trial_status = nullptr;
  if (live) trial_status = live->Finish().value("status", "ok");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  Json j;
  j["source"] = replay ? "replay" : "scene";
  j["input"] = req.input;
  j["mode"] = f.mode;
  j["camera"] = rs.camera;
  j["width"] = rs.width;
  j["height"] = rs.height;
  j["fps"] = rs.fps;
  j["frames"] = written;
  j["sim_time_s"] = f.t_s;
  j["video"] = video_info;
  if (!video_note.empty()) j["video_note"] = video_note;
  j["gl_backend"] = gl->backend();
  j["gl_renderer"] = gl->renderer();
  j["gl_version"] = gl->version();
  j["triangles_per_frame"] = renderer.triangles_last_frame();
  j["wall_time_s"] = wall;
  j["draw_and_read_s"] = render_s;
  j["trial_status"] = trial_status;
  RunWriter::WriteJson(req.out / "render.json", j);
  return j;
}

}  // namespace zerog::render
