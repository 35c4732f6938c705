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

// One trial drawn: where its frames come from and the view that draws them.
struct Side {
  std::unique_ptr<FrameSource> source;
  LiveFrames* live{nullptr};  // the same source where it is simulated
  std::unique_ptr<CaptureView> view;
  std::vector<std::uint8_t> rgb;
  FrameState frame;
};

// The scene to draw and the sources of its frames: a recorded run's (replayed) or the scene
// file's (simulated into OUT/run, or OUT/run/<mode> side by side), one per trial drawn.
SceneSpec LoadInput(const RenderRequest& req, std::vector<Side>& sides) {
  const bool replay = fs::is_directory(req.input);
  const std::vector<RunMode> modes = req.side_by_side
                                         ? std::vector<RunMode>{RunMode::kEmulated, RunMode::kIdeal}
                                         : std::vector<RunMode>{req.mode};
  if (replay) {
    if (req.seed) throw std::invalid_argument("--seed applies to a scene, not to a recorded run");
    SceneSpec scene;
    for (RunMode m : modes) {
      auto r = std::make_unique<ReplayFrames>(req.input, m, req.overrides);
      if (req.side_by_side && r->mode() != m) {
        throw std::invalid_argument(req.input + " holds no " + RunModeName(m) +
                                    " trial (side by side needs a --mode both run)");
      }
      scene = r->scene();
      Side s;
      s.source = std::move(r);
      sides.push_back(std::move(s));
    }
    return scene;
  }
  SceneSpec scene = LoadScene(req.input, req.overrides);
  if (req.seed) scene.seed = *req.seed;
  for (RunMode m : modes) {
    const fs::path dir = req.side_by_side ? req.out / "run" / RunModeName(m) : req.out / "run";
    auto live = std::make_unique<LiveFrames>(scene, m, dir);
    Side s;
    s.live = live.get();
    s.source = std::move(live);
    sides.push_back(std::move(s));
  }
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
      const std::string name = rs.camera + (req.side_by_side ? "_side_by_side.mp4" : ".mp4");
      v.pipe = std::make_unique<VideoPipe>(ffmpeg, req.out / name, rs.width, rs.height, rs.fps);
      v.info = name;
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

FramesDrawn DrawFrames(const RenderRequest& req, const RenderSpec& rs, std::vector<Side>& sides,
                       int side_width, VideoPipe* video) {
  double end = req.until_s.value_or(sides.front().source->end_s());
  for (const Side& s : sides) end = std::min(end, s.source->end_s());
  const long frames = std::lround(std::floor(end * rs.fps + 1e-9)) + 1;
  const long first = std::lround(std::ceil(req.from_s.value_or(0.0) * rs.fps - 1e-9));
  if (first >= frames) {
    throw std::invalid_argument("--from " + std::to_string(req.from_s.value_or(0.0)) +
                                " s is after the last frame (" + std::to_string(end) + " s)");
  }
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
  const std::size_t row = 3 * static_cast<std::size_t>(side_width);
  for (long k = first; k < frames; ++k) {
    const double t = static_cast<double>(k) / rs.fps;
    bool all = true;
    for (Side& s : sides) all = all && s.source->At(t, s.frame);
    if (!all) break;
    const auto r0 = std::chrono::steady_clock::now();
    for (Side& s : sides) s.view->Render(s.frame, rs.camera, s.rgb);
    if (sides.size() == 1) {
      rgb.swap(sides.front().rgb);
    } else {  // the sides left to right, row by row
      rgb.resize(3 * static_cast<std::size_t>(rs.width) * rs.height);
      for (int y = 0; y < rs.height; ++y) {
        for (std::size_t i = 0; i < sides.size(); ++i) {
          std::copy_n(sides[i].rgb.begin() + static_cast<std::ptrdiff_t>(y * row), row,
                      rgb.begin() + static_cast<std::ptrdiff_t>((y * sides.size() + i) * row));
        }
      }
    }
    d.render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    if (pending.valid()) pending.get();  // rethrows what the encoder threw
    encoding.swap(rgb);
    pending = std::async(std::launch::async, encode, k);
    ++d.written;
    d.last = sides.front().frame;
    if (!req.quiet && (k % 60 == 0 || k + 1 == frames)) {
      std::fprintf(stderr, "\rrender: frame %ld/%ld  t %.2f s", k + 1, frames, d.last.t_s);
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
  std::vector<Side> sides;
  SceneSpec scene = LoadInput(req, sides);
  RenderSpec& rs = scene.render;
  ApplyRenderOptions(req, rs);
  if (req.side_by_side && rs.width % 2 != 0) {
    throw std::invalid_argument("--layout side-by-side needs an even width (two halves)");
  }
  const int side_width = rs.width / static_cast<int>(sides.size());

  // The GL context first: a machine that cannot render says so before simulating anything.
  std::unique_ptr<GlContext> gl = CreateGlContext(req.backend);
  RendererOptions ro;
  ro.width = side_width;
  ro.height = rs.height;
  ro.shadows = rs.shadows;
  Renderer renderer(*gl, ro);
  for (Side& s : sides) {
    s.view = std::make_unique<CaptureView>(scene, renderer);
    s.view->SetGuides(req.scale_bar, req.axes);
  }
  sides.front().view->CheckCamera(rs.camera);

  std::error_code ec;
  fs::create_directories(req.out / "frames", ec);
  if (ec) throw std::runtime_error(req.out.string() + ": cannot create: " + ec.message());

  const Video video = OpenVideo(req, rs);
  const FramesDrawn drawn = DrawFrames(req, rs, sides, side_width, video.pipe.get());

  Json trial_status = nullptr;
  for (Side& s : sides) {
    if (!s.live) continue;
    const std::string status = s.live->Finish().value("status", "ok");
    if (sides.size() == 1) {
      trial_status = status;
    } else {
      trial_status[RunModeName(s.live->mode())] = status;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  Json j;
  j["source"] = replay ? "replay" : "scene";
  j["input"] = req.input;
  j["mode"] = req.side_by_side ? "side-by-side" : RunModeName(sides.front().source->mode());
  j["camera"] = rs.camera;
  j["width"] = rs.width;
  j["height"] = rs.height;
  j["fps"] = rs.fps;
  j["frames"] = drawn.written;
  j["from_s"] = req.from_s.value_or(0.0);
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
