// What a scene asks of the vehicle against what it has, before anything runs (zerog check, and
// the head of every emulated run): the target's mass against the range the emulation has been
// measured faithful on, the thrust margin, the tumble against the servos' and the yaw loop's
// rates, the drift against the arm's tool speed. Each note carries its numbers; a warning says
// the trial is expected to leave the envelope or be unfaithful (it still runs, and its verdict
// says what happened).
#pragma once

#include <string>
#include <vector>

#include "sim/run_writer.hpp"
#include "sim/scene/scene.hpp"

namespace zerog {

struct FeasibilityNote {
  bool warning{false};  // false: for information
  std::string what;     // "target mass", "thrust margin", …
  std::string text;     // the sentence, with the numbers
};

// feasibility[] of an emulated trial's summary.json.
template <class A>
void Visit(A& a, FeasibilityNote& n) {
  a.Field("what", n.what);
  a.Field("warning", n.warning);
  a.Field("text", n.text);
}

// Target mass over vehicle mass the emulation is validated for: measured with probe_impact
// (0.1 m/s strike, 1e3 N/m) and capture_static in --mode both at 0.2, 0.45, 0.9, 1.8, 3.6, 10
// and 100 kg (docs/verdicts.md): from 0.9 to 1.8 kg the rotors stay out of sustained
// saturation; at 0.45 kg and below, and 3.6 kg and above, the strike saturates them.
constexpr double kValidatedMassRatioLow = 1.0;
constexpr double kValidatedMassRatioHigh = 2.0;

std::vector<FeasibilityNote> CheckFeasibility(const SceneSpec& scene);

}  // namespace zerog
