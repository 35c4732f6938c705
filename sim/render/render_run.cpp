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
#include "sim/scene/scene.hpp"

namespace zerog::render {

namespace {

namespace fs = std::filesystem;

// The scene to draw: a recorded run's (then `replayed` reads it) or the scene file's.
SceneSpec LoadInput(const RenderRequest& req, bool replay,
                    std::unique_ptr<ReplayFrames>& replayed) {
  if (replay) {
    if (req.seed) throw std::invalid_argument("--seed applies to a scene, not to a recorded run");
    replayed = std::make_unique<ReplayFrames>(req.input, req.mode, req.overrides);
    return replayed->scene();
  }
  SceneSpec scene = LoadScene(req.input, req.overrides);
  if (req.seed) scene.seed = *req.seed;
  return scene;
}

// The request's --fps, --size and --camera over the scene's render settings, checked.
void ApplyRenderOptions(const RenderRequest& req, RenderSpec& rs) {
  if (req.fps) rs.fps = *req.fps;
  if (req.width) rs.width = *req.width;
  if (req.height) rs.height = *req.height;
  if (req.camera) rs.camera = *req.camera;
  if (!(rs.fps > 0.0 && rs.fps <= 1000.0))
    throw std::invalid_argument("--fps must be in (0, 1000]");
  if (rs.width < 16 || rs.height < 16 || rs.width > 8192 || rs.height > 8192) {
    throw std::invalid_argument("--size must be between 16x16 and 8192x8192");
  }
}

// The video, where one is asked for and can be made; else why not (`note`).
struct Video {
  std::unique_ptr<VideoPipe> pipe;
  Json info = nullptr;  // the file's name
  std::string note;
};

Video OpenVideo(const RenderRequest& req, const RenderSpec& rs) {
  Video v;
  if (req.video) {
    const std::string ffmpeg = FindFfmpeg();
    if (ffmpeg.empty()) {
      v.note = "no ffmpeg on PATH: frames only (Debian: apt-get install ffmpeg)";
    } else if (rs.width % 2 != 0 || rs.height % 2 != 0) {
      v.note = "odd frame size: H.264 (yuv420p) needs an even width and height; frames only";
    } else {
      std::signal(SIGPIPE, SIG_IGN);  // a dead ffmpeg is an error, not a silent exit
      v.pipe = std::make_unique<VideoPipe>(ffmpeg, req.out / (rs.camera + ".mp4"), rs.width,
                                           rs.height, rs.fps);
      v.info = (req.out / (rs.camera + ".mp4")).filename().string();
    }
  } else {
    v.note = "video not asked for";
  }
  if (!v.note.empty() && !req.quiet) std::fprintf(stderr, "render: %s\n", v.note.c_str());
  return v;
}

// What the frame loop did: the last frame drawn, the frames written, the time in drawing and
// reading back.
struct FramesDrawn {
  FrameState last;
  long written{0};
  double render_s{0.0};
};

FramesDrawn DrawFrames(const RenderRequest& req, const RenderSpec& rs, FrameSource& source,
                       CaptureView& view, VideoPipe* video) {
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
  FramesDrawn d;
  FrameState& f = d.last;
  for (long k = 0; k < frames; ++k) {
    const double t = static_cast<double>(k) / rs.fps;
    if (!source.At(t, f)) break;
    const auto r0 = std::chrono::steady_clock::now();
    view.Render(f, rs.camera, rgb);
    d.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    if (pending.valid()) pending.get();  // rethrows what the encoder threw
    encoding.swap(rgb);
    pending = std::async(std::launch::async, encode, k);
    ++d.written;
    if (!req.quiet && (k % 60 == 0 || k + 1 == frames)) {
      std::fprintf(stderr, "\rrender: frame %ld/%ld  t %.2f s", k + 1, frames, f.t_s);
    }
  }
  if (pending.valid()) pending.get();
  if (!req.quiet) std::fprintf(stderr, "\n");
  if (video) video->Close();
  return d;
}

}  // namespace

Json Render(const RenderRequest& req) {
  const auto wall0 = std::chrono::steady_clock::now();
  const bool replay = fs::is_directory(req.input);
  std::unique_ptr<ReplayFrames> replayed;
  SceneSpec scene = LoadInput(req, replay, replayed);
  RenderSpec& rs = scene.render;
  ApplyRenderOptions(req, rs);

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
  std::unique_ptr<LiveFrames> live;
  if (!replay) live = std::make_unique<LiveFrames>(scene, req.mode, req.out / "run");
  FrameSource& source = replay ? static_cast<FrameSource&>(*replayed) : *live;

  const Video video = OpenVideo(req, rs);
  const FramesDrawn drawn = DrawFrames(req, rs, source, view, video.pipe.get());

  Json trial_status = nullptr;
  if (live) trial_status = live->Finish().value("status", "ok");
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  Json j;
  j["source"] = replay ? "replay" : "scene";
  j["input"] = req.input;
  j["mode"] = RunModeName(source.mode());
  j["camera"] = rs.camera;
  j["width"] = rs.width;
  j["height"] = rs.height;
  j["fps"] = rs.fps;
  j["frames"] = drawn.written;
  j["sim_time_s"] = drawn.last.t_s;
  j["video"] = video.info;
  if (!video.note.empty()) j["video_note"] = video.note;
  j["gl_backend"] = gl->backend();
  j["gl_renderer"] = gl->renderer();
  j["gl_version"] = gl->version();
  j["triangles_per_frame"] = renderer.triangles_last_frame();
  j["wall_time_s"] = wall;
  j["draw_and_read_s"] = drawn.render_s;
  j["trial_status"] = trial_status;
  RunWriter::WriteJson(req.out / "render.json", j);
  return j;
}

}  // namespace zerog::render
