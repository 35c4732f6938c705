// Rendering: golden images of a capture from each built-in camera (compared with a tolerance;
// ZEROG_UPDATE_GOLDEN=1 rewrites them), the same frame twice is the same bytes, replaying a
// recorded run draws what the live trial drew, both GL backends agree, --from and the
// side-by-side layout, the free body's inertia box, every shipped scene renders, and the video
// path with and without ffmpeg.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "meshed_arm.hpp"
#include "sim/render/capture_view.hpp"
#include "sim/render/frame_io.hpp"
#include "sim/render/frame_source.hpp"
#include "sim/render/gl_context.hpp"
#include "sim/render/render_run.hpp"
#include "sim/render/renderer.hpp"
#include "sim/run.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/sweep.hpp"
#include "test_util.hpp"

namespace zerog::render {
namespace {

namespace fs = std::filesystem;

constexpr int kW = 200, kH = 150;

// One context for the whole test program (as `zerog render` has one).
GlContext& Context() {
  static std::unique_ptr<GlContext> c = CreateGlContext(Backend::kAuto);
  return *c;
}

struct Difference {
  double mean_abs;       // mean |a − b| over all channels, in 0..255 steps
  double share_over_32;  // share of pixels with a channel differing by more than 32
};
Difference Compare(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  EXPECT_EQ(a.size(), b.size());
  double sum = 0.0;
  std::size_t over = 0;
  for (std::size_t p = 0; p + 2 < a.size() && p + 2 < b.size(); p += 3) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(a[p + c]) - int(b[p + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    over += worst > 32;
  }
  return {sum / static_cast<double>(a.size()), 3.0 * static_cast<double>(over) / a.size()};
}

// Same Mesa, same frame: identical in practice. The tolerance admits what another CPU's JIT
// (vector width, FMA) or an LLVM point release can change — ±1 in shading and a few edge
// pixels — and nothing a real change to the picture would stay under (moving a link by one
// pixel changes more than 0.5 % of a 200×150 frame's pixels by > 32).
void ExpectLooksLike(const std::vector<std::uint8_t>& got, const std::vector<std::uint8_t>& want,
                     const std::string& what) {
  const Difference d = Compare(got, want);
  EXPECT_LT(d.mean_abs, 1.0) << what;
  EXPECT_LT(d.share_over_32, 0.005) << what;
}

// Frames of capture_static at 16 s: the arm holds the cage (contacts, arrows, ghost, trails).
struct Held {
  SceneSpec scene;
  FrameState frame;
};
const Held& HeldFrame() {
  static const Held h = [] {
    Held x;
    x.scene = LoadScene(test::ScenePath("capture_static.yaml"));
    LiveFrames live(x.scene, RunMode::kEmulated, std::nullopt);
    // Trails are built from the frames shown: feed a second of them before the one we keep.
    for (double t = 0.0; t <= 16.0 + 1e-9; t += 0.5) live.At(t, x.frame);
    return x;
  }();
  return h;
}

std::vector<std::uint8_t> Draw(const SceneSpec& scene, const FrameState& f,
                               const std::string& camera, GlContext& gl) {
  RendererOptions o;
  o.width = kW;
  o.height = kH;
  Renderer r(gl, o);
  CaptureView view(scene, r);
  std::vector<std::uint8_t> rgb;
  view.Render(f, camera, rgb);
  return rgb;
}

// A quick render request: a small frame, no progress output.
RenderRequest SmallRequest(const std::string& input, const fs::path& out, double fps) {
  RenderRequest r;
  r.input = input;
  r.out = out;
  r.fps = fps;
  r.width = 96;
  r.height = 72;
  r.quiet = true;
  return r;
}

// An ffmpeg that stops reading (here a stand-in that never reads its input) makes the render
// fail after the stall limit, instead of blocking on the pipe for ever.
TEST(VideoPipe, AnFfmpegThatStopsReadingIsAnErrorNotAHang) {
  ::signal(SIGPIPE, SIG_IGN);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "zerog_stalled";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::filesystem::path fake = dir / "ffmpeg";
  std::ofstream(fake) << "#!/bin/sh\nexec sleep 2\n";
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  VideoPipe pipe(fake.string(), dir / "v.mp4", 640, 480, 30.0, 0.5);
  const std::vector<std::uint8_t> frame(640u * 480u * 3u, 128);  // 900 kB: past a pipe's buffer
  try {
    pipe.Write(frame);
    ADD_FAILURE() << "a frame nobody read was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg took no frame data for 0.5 s"), std::string::npos)
        << e.what();
  }
}

TEST(Render, ContextIsCoreProfileOnAFastRasterizer) {
  GlContext& c = Context();
  EXPECT_NE(c.version().find("Core Profile"), std::string::npos) << c.version();
  EXPECT_EQ(c.renderer().find("softpipe"), std::string::npos) << c.renderer();
}

TEST(Render, GoldenImagesOfAHeldCage) {
  const Held& h = HeldFrame();
  ASSERT_EQ(h.frame.phase.empty(), false);
  ASSERT_FALSE(h.frame.contacts.empty()) << "the cage should be held at 16 s";
  const fs::path dir = fs::path(ZEROG_SOURCE_DIR) / "tests/data/golden";
  const bool update = std::getenv("ZEROG_UPDATE_GOLDEN") != nullptr;
  for (const char* camera : {"overview", "follow", "gripper"}) {
    const std::vector<std::uint8_t> rgb = Draw(h.scene, h.frame, camera, Context());
    const fs::path golden = dir / (std::string("capture_static_16s_") + camera + ".png");
    if (update) {
      WritePng(golden, kW, kH, rgb);
      continue;
    }
    ASSERT_TRUE(fs::exists(golden)) << golden << " missing: ZEROG_UPDATE_GOLDEN=1 makes it";
    int w = 0, hh = 0;
    const std::vector<std::uint8_t> want = ReadPng(golden, w, hh);
    ASSERT_EQ(w, kW);
    ASSERT_EQ(hh, kH);
    ExpectLooksLike(rgb, want, camera);
  }
}

TEST(Render, SameFrameSameBytes) {
  const Held& h = HeldFrame();
  EXPECT_EQ(Draw(h.scene, h.frame, "follow", Context()),
            Draw(h.scene, h.frame, "follow", Context()));
}

TEST(Render, APictureChangesWithWhatItShows) {
  // The golden comparison must be able to fail: the frame a second later (the cage moved, the
  // rotors turned) is told apart from the held one.
  const Held& h = HeldFrame();
  FrameState later = h.frame;
  later.p_W += Vec3(0.0, 0.05, 0.0);
  later.q_WC = later.q_WC * Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  const Difference d = Compare(Draw(h.scene, h.frame, "follow", Context()),
                               Draw(h.scene, later, "follow", Context()));
  EXPECT_GT(d.share_over_32, 0.005);
}

// An arm is drawn by its <visual> elements where a link has them, by its collision shapes (hulls
// included) where not. The held frame drawn with the arm's cylinders as collision meshes looks
// like the primitives' picture (the same solids, 32 flat sides against 24 smooth ones); drawn
// with visual meshes 1.5 times as wide, it does not (the links are wider on screen).
TEST(Render, AnArmIsDrawnByItsVisualMeshesOrItsCollisionHulls) {
  const Held& h = HeldFrame();
  test::ScratchDir dir("render_meshed");
  const test::MeshedArmFiles hulls = test::WriteMeshedArm(dir.path() / "hulls");
  const test::MeshedArmFiles visuals =
      test::WriteMeshedArm(dir.path() / "visuals", 32, test::MeshedAs::kVisual, 1.5);
  auto with = [&](const test::MeshedArmFiles& f) {
    return LoadScene(
        test::ScenePath("capture_static.yaml"),
        {"arm.urdf=" + f.urdf.string(), "arm.package_path=[" + f.package_root.string() + "]"});
  };
  const auto primitive = Draw(h.scene, h.frame, "gripper", Context());
  // Measured: hulls 0.18 mean, no pixel over 32; visuals 3.7 mean, 5 % of the pixels over 32.
  ExpectLooksLike(Draw(with(hulls), h.frame, "gripper", Context()), primitive, "hulls");
  const Difference d = Compare(primitive, Draw(with(visuals), h.frame, "gripper", Context()));
  EXPECT_GT(d.share_over_32, 0.005);
  // On request (render.arm_collision_shapes) the wide visuals give way to the collision shapes
  // they dress, the primitives themselves: the primitive arm's picture, byte for byte.
  SceneSpec collision = with(visuals);
  collision.render.arm_collision_shapes = true;
  EXPECT_TRUE(Draw(collision, h.frame, "gripper", Context()) == primitive);
}

TEST(Render, BothBackendsDrawTheSameFrame) {
  std::unique_ptr<GlContext> osmesa, egl;
  try {
    osmesa = CreateGlContext(Backend::kOsMesa);
    egl = CreateGlContext(Backend::kEgl);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "both backends are not available here: " << e.what();
  }
  const Held& h = HeldFrame();
  const auto a = Draw(h.scene, h.frame, "follow", *osmesa);
  const auto b = Draw(h.scene, h.frame, "follow", *egl);
  ExpectLooksLike(a, b, std::string(osmesa->renderer()) + " vs " + egl->renderer());
}

TEST(Render, ReplayOfARecordedRunDrawsWhatTheLiveTrialDrew) {
  const fs::path out = fs::temp_directory_path() / "zerog_render_replay";
  fs::remove_all(out);
  RenderRequest live;
  live.input = test::ScenePath("capture_static.yaml");
  live.out = out / "live";
  live.fps = 2.0;
  live.width = kW;
  live.height = kH;
  live.camera = "follow";
  live.until_s = 16.0;
  live.video = false;
  live.quiet = true;
  const Json a = Render(live);
  EXPECT_EQ(a["frames"], 33);
  EXPECT_TRUE(test::RanToEnd(a["trial_status"])) << a["trial_status"];
  RenderRequest replay = live;
  replay.input = (out / "live" / "run").string();
  replay.out = out / "replay";
  const Json b = Render(replay);
  EXPECT_EQ(b["source"], "replay");
  EXPECT_EQ(b["frames"], 33);
  for (const char* frame : {"frame_000000.png", "frame_000020.png", "frame_000028.png"}) {
    int w = 0, h = 0;
    const auto x = ReadPng(out / "live/frames" / frame, w, h);
    const auto y = ReadPng(out / "replay/frames" / frame, w, h);
    // The log keeps 10 significant digits: sub-micrometre differences, no visible ones.
    ExpectLooksLike(x, y, frame);
  }
  // A replay may be drawn differently (render.*), not simulated differently.
  replay.overrides = {"physics.dt_s=0.002"};
  EXPECT_THROW(Render(replay), std::invalid_argument);
  replay.overrides = {"render.trails=false", "render.hud=false"};
  replay.until_s = 0.0;
  EXPECT_EQ(Render(replay)["frames"], 1);
  fs::remove_all(out);
}

TEST(Render, TheIdealTrialIsDrawnAndReplayedAsIdeal) {
  const fs::path out = fs::temp_directory_path() / "zerog_render_ideal";
  fs::remove_all(out);
  RenderRequest r = SmallRequest(test::ScenePath("hover.yaml"), out / "live", 2.0);
  r.mode = RunMode::kIdeal;
  r.until_s = 1.0;
  r.video = false;
  const Json a = Render(r);
  EXPECT_EQ(a["mode"], "ideal");
  EXPECT_EQ(a["frames"], 3);
  // A recorded run says itself which trial it is (the ideal one has no fuselage attitude).
  RenderRequest replay = r;
  replay.input = (out / "live" / "run").string();
  replay.out = out / "replay";
  replay.mode = RunMode::kEmulated;
  const Json b = Render(replay);
  EXPECT_EQ(b["source"], "replay");
  EXPECT_EQ(b["mode"], "ideal");
  // Both is two trials: not one to draw.
  const SceneSpec scene = LoadScene(test::ScenePath("hover.yaml"));
  EXPECT_THROW(LiveFrames(scene, RunMode::kBoth, std::nullopt), std::invalid_argument);
  fs::remove_all(out);
}

TEST(Render, FromStartsLaterAndSideBySideDrawsBothTrials) {
  const fs::path out = fs::temp_directory_path() / "zerog_render_side_by_side";
  fs::remove_all(out);
  RenderRequest r = SmallRequest(test::ScenePath("hover.yaml"), out / "live", 4.0);
  r.width = 2 * kW;
  r.height = kH;
  r.from_s = 0.5;
  r.until_s = 1.0;
  r.video = false;
  r.side_by_side = true;
  const Json a = Render(r);
  EXPECT_EQ(a["mode"], "side-by-side");
  // Frames keep t = k / fps: 0.5, 0.75 and 1.0 s are frames 2, 3 and 4.
  EXPECT_EQ(a["frames"], 3);
  EXPECT_FALSE(fs::exists(out / "live/frames/frame_000001.png"));
  ASSERT_TRUE(fs::exists(out / "live/frames/frame_000004.png"));
  EXPECT_TRUE(test::RanToEnd(a["trial_status"]["emulated"])) << a["trial_status"];
  EXPECT_TRUE(test::RanToEnd(a["trial_status"]["ideal"])) << a["trial_status"];
  EXPECT_TRUE(fs::exists(out / "live/run/emulated/summary.json"));
  EXPECT_TRUE(fs::exists(out / "live/run/ideal/summary.json"));
  // The left half is the emulated trial (the drone), the right half the ideal (the free body
  // alone): each as the single-trial render draws it at half the width.
  int w = 0, h = 0;
  const auto both = ReadPng(out / "live/frames/frame_000004.png", w, h);
  ASSERT_EQ(w, 2 * kW);
  for (const RunMode m : {RunMode::kEmulated, RunMode::kIdeal}) {
    RenderRequest one = r;
    one.side_by_side = false;
    one.mode = m;
    one.width = kW;
    one.out = out / RunModeName(m);
    Render(one);
    int w1 = 0, h1 = 0;
    const auto single = ReadPng(one.out / "frames/frame_000004.png", w1, h1);
    std::vector<std::uint8_t> half;
    const std::size_t x0 = m == RunMode::kEmulated ? 0 : 3 * kW;
    for (int y = 0; y < kH; ++y) {
      const auto row = both.begin() + static_cast<std::ptrdiff_t>(y * 3 * 2 * kW + x0);
      half.insert(half.end(), row, row + 3 * kW);
    }
    ExpectLooksLike(half, single, RunModeName(m));
  }
  // A --from after the last frame, and a replay side by side of a run that has one trial.
  RenderRequest late = r;
  late.from_s = 2.0;
  EXPECT_THROW(Render(late), std::invalid_argument);
  RenderRequest replay = r;
  replay.input = (out / "emulated" / "run").string();
  replay.out = out / "replay";
  replay.from_s.reset();
  EXPECT_THROW(Render(replay), std::invalid_argument);
  fs::remove_all(out);
}

TEST(Render, AReplayBesideItsIdealTrialDrawsTheIdealBody) {
  // An emulated trial replayed from a --mode both folder knows where the ideal body is: its
  // ghost is drawn (render.ghost), which a replay of the emulated folder alone cannot do.
  const fs::path out = fs::temp_directory_path() / "zerog_render_ideal_ghost";
  fs::remove_all(out);
  RunScene(LoadScene(test::ScenePath("capture_static.yaml")), RunMode::kBoth, out / "run");
  auto frame = [&](const fs::path& input, const std::string& name, bool ghost) {
    RenderRequest r = SmallRequest(input.string(), out / name, 1.0);
    r.width = kW;
    r.height = kH;
    r.camera = "follow";
    r.from_s = 16.0;
    r.until_s = 16.0;
    r.video = false;
    if (!ghost) r.overrides = {"render.ghost=false"};
    Render(r);
    int w = 0, h = 0;
    return ReadPng(out / name / "frames/frame_000016.png", w, h);
  };
  const auto beside = frame(out / "run", "beside", true);
  const auto alone = frame(out / "run" / "emulated", "alone", true);
  EXPECT_GT(Compare(beside, alone).share_over_32, 0.002);
  ExpectLooksLike(frame(out / "run", "beside_no_ghost", false),
                  frame(out / "run" / "emulated", "alone_no_ghost", false), "render.ghost=false");
  fs::remove_all(out);
}

TEST(Render, TheScaleBarAndTheAxesAreDrawnOnRequest) {
  const Held& h = HeldFrame();
  auto draw = [&](bool bar, bool axes) {
    RendererOptions o;
    o.width = kW;
    o.height = kH;
    Renderer r(Context(), o);
    CaptureView view(h.scene, r);
    view.SetGuides(bar, axes);
    std::vector<std::uint8_t> rgb;
    view.Render(h.frame, "overview", rgb);
    return rgb;
  };
  const auto plain = draw(false, false);
  EXPECT_EQ(plain, Draw(h.scene, h.frame, "overview", Context()));  // off by default
  EXPECT_GT(Compare(draw(true, false), plain).share_over_32, 0.001);
  EXPECT_GT(Compare(draw(false, true), plain).share_over_32, 0.001);
}

TEST(Render, TheFreeBodyIsDrawnAsTheBoxOfItsInertia) {
  // The ideal trial's cage is the free body: with render.ghost the box of the target's inertia
  // is drawn on it, and an elongated target's box differs from the shipped one's.
  SceneSpec scene = LoadScene(test::ScenePath("hover.yaml"));
  LiveFrames live(scene, RunMode::kIdeal, std::nullopt);
  FrameState f;
  ASSERT_TRUE(live.At(0.5, f));
  const auto with_box = Draw(scene, f, "follow", Context());
  SceneSpec elongated = scene;
  elongated.target.inertia_kg_m2 = {2.0e-3, 9.0e-3, 9.0e-3};
  const auto long_box = Draw(elongated, f, "follow", Context());
  scene.render.ghost = false;
  const auto without = Draw(scene, f, "follow", Context());
  EXPECT_GT(Compare(with_box, without).share_over_32, 0.005);
  EXPECT_GT(Compare(with_box, long_box).share_over_32, 0.002);
}

TEST(Render, EveryShippedSceneRenders) {
  const fs::path out = fs::temp_directory_path() / "zerog_render_scenes";
  for (const auto& entry : fs::directory_iterator(fs::path(ZEROG_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".yaml" || IsSweepFile(entry.path().string())) continue;
    fs::remove_all(out);
    RenderRequest r = SmallRequest(entry.path().string(), out, 2.0);
    r.until_s = 1.0;
    r.video = false;
    const Json j = Render(r);
    EXPECT_EQ(j["frames"], 3) << entry.path();
    int w = 0, h = 0;
    const auto rgb = ReadPng(out / "frames/frame_000002.png", w, h);
    // Not a blank frame: the floor, the sky and the drone give many distinct colours.
    std::set<int> colours;
    for (std::size_t p = 0; p + 2 < rgb.size(); p += 3)
      colours.insert(rgb[p] << 16 | rgb[p + 1] << 8 | rgb[p + 2]);
    EXPECT_GT(colours.size(), 50u) << entry.path();
  }
  fs::remove_all(out);
}

TEST(Render, ATrialThatEndsEarlyEndsItsFrames) {
  // fault_rotor_failure crashes at about 4.8 s of its 6 s: frames stop there, the status says so.
  const fs::path out = fs::temp_directory_path() / "zerog_render_crash";
  fs::remove_all(out);
  RenderRequest r = SmallRequest(test::ScenePath("fault_rotor_failure.yaml"), out, 10.0);
  r.video = false;
  const Json j = Render(r);
  EXPECT_EQ(j["trial_status"].get<std::string>().rfind("crashed:", 0), 0u) << j.dump();
  EXPECT_GT(j["frames"].get<int>(), 40);
  EXPECT_LT(j["frames"].get<int>(), 60);  // 61 for the whole 6 s
  EXPECT_LT(j["sim_time_s"].get<double>(), 5.5);
  fs::remove_all(out);
}

TEST(Render, VideoWithFfmpegAndFramesOnlyWithout) {
  const fs::path out = fs::temp_directory_path() / "zerog_render_video";
  fs::remove_all(out);
  RenderRequest r = SmallRequest(test::ScenePath("hover.yaml"), out / "with", 10.0);
  r.until_s = 1.0;
  if (!FindFfmpeg().empty()) {
    const Json j = Render(r);
    ASSERT_TRUE(j["video"].is_string());
    EXPECT_GT(fs::file_size(out / "with" / j["video"].get<std::string>()), 1000u);
  }
  setenv("ZEROG_FFMPEG", "/nonexistent/ffmpeg", 1);
  r.out = out / "without";
  const Json j = Render(r);
  unsetenv("ZEROG_FFMPEG");
  EXPECT_TRUE(j["video"].is_null());
  EXPECT_NE(j["video_note"].get<std::string>().find("no ffmpeg"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "without/frames/frame_000010.png"));
  fs::remove_all(out);
}

TEST(Render, BadRequestsSayWhatIsWrong) {
  RenderRequest r;
  r.input = test::ScenePath("hover.yaml");
  r.out = fs::temp_directory_path() / "zerog_render_bad";
  r.quiet = true;
  r.camera = "gripper";  // hover has no arm
  try {
    Render(r);
    FAIL() << "a camera the scene does not have must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no camera 'gripper'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overview, follow"), std::string::npos) << e.what();
  }
  r.camera.reset();
  r.input = fs::temp_directory_path().string();  // a folder without a run
  EXPECT_THROW(Render(r), std::runtime_error);
  fs::remove_all(r.out);
}

}  // namespace
}  // namespace zerog::render
