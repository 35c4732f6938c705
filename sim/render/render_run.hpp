// `zerog render`: frames of a scene simulated as it is drawn, or of a recorded run replayed.
//
//   OUT/frames/frame_000000.png …   every frame, numbered from 0 at t = 0
//   OUT/<camera>.mp4                 H.264 video, where the ffmpeg command exists
//                                    (side by side: <camera>_side_by_side.mp4)
//   OUT/render.json                  what was rendered: source, camera, size, fps, frames, GL
//                                    backend and renderer, wall time, the trial's status
//   OUT/run/                         (a scene only) the trial's own files, as `zerog run` writes
//                                    (side by side: run/emulated/ and run/ideal/)
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sim/render/gl_context.hpp"
#include "sim/run_writer.hpp"
#include "sim/trial_base.hpp"

namespace zerog::render {

struct RenderRequest {
  std::string input;  // a scene file or a run folder
  std::filesystem::path out;
  std::vector<std::string> overrides;  // --set, for a scene
  std::optional<std::uint64_t> seed;
  std::optional<double> fps;
  std::optional<int> width, height;
  std::optional<std::string> camera;
  RunMode mode{RunMode::kEmulated};  // which trial: emulated or ideal
  Backend backend{Backend::kAuto};
  bool png{true};
  bool video{true};
  std::optional<double> from_s;   // the first frame drawn (default: 0; frames keep t = k / fps)
  std::optional<double> until_s;  // stop at this time (default: the end)
  // Emulated | ideal in one frame, each half as wide: a scene's two trials simulated side by
  // side, or a --mode both run folder's two trials replayed (`mode` is then not used).
  bool side_by_side{false};
  bool scale_bar{false};  // a 0.5 m bar on the floor (five 0.1 m segments)
  bool axes{false};       // the world axes at the bar's start, the cage's body axes on it
  bool quiet{false};
};

// Renders; returns render.json's content. Throws std::runtime_error / std::invalid_argument /
// SceneError with a one-line reason.
Json Render(const RenderRequest& request);

}  // namespace zerog::render
