// Which limit of the vehicle sets a miss of the emulation
// (docs/verdicts.md#which-limit-sets-a-miss). A trial of `--mode both` whose comparison misses a
// tolerance is run again as a whole (the emulated trial, its free reference and its contact twin,
// no files) with limits of the vehicle lifted, and the missed figures are read off again:
//   sensing  every sensor exact (sensors.enabled=false): the vehicle's IMU, attitude, motion
//            capture, encoders and F/T, and the arm's view of the target. Without noise the
//            lifted run is the same for every seed.
//   rotors   exact sensing, and rotors of 10 ms motor time constant (the shipped 0.127 s is the
//            paper's vehicle's).
//   servos   exact sensing, and cage servos of ten times the stiffness, stall torque and speed at
//            the same damping ratio (√10 times the natural frequency).
// The rotors and the servos are lifted on top of exact sensing so that each lifted run is
// deterministic and tells the vehicle's dynamics apart from its noise. Lifting one noise source
// at a time from a noisy run would only draw another outcome: on capture_tumble with pads of
// 1e3 N/m the arm's sensing made exact takes seed 2 from 0.62 to 0.29 deg after contact and
// seed 1 from 0.44 to 0.75 deg.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/scene/scene.hpp"
#include "sim/trial_summary.hpp"

namespace zerog {

enum class LimitLift { kSensing, kRotors, kServos };

// "sensing", "rotors", "servos": fidelity.limits[].limit.
const char* LimitLiftName(LimitLift lift);

// The motor time constant and the servos' factor of a lifted run.
inline constexpr double kLiftedMotorTimeConstant_s = 0.01;
inline constexpr double kLiftedServoFactor = 10.0;

// `scene` with `lift` lifted (the rotors and the servos with exact sensing as well); what it
// changed is appended to `set` as `--set` takes it.
SceneSpec Lifted(const SceneSpec& scene, LimitLift lift, std::vector<std::string>& set);

// fidelity.limits[].figures: each of the comparison's misses (`missed`) as a lifted run has it,
// by the key its reason names (a field of fidelity.*, or the held target's final speed and rate
// of the emulated trial's capture.*), within where `lifted_reasons` do not name it; `lifted`
// null where that run diverged (no values, none within).
std::vector<LiftedFigure> LiftedFigures(const std::vector<FidelityReason>& missed,
                                        const ComparisonFidelity* lifted,
                                        const std::vector<FidelityReason>& lifted_reasons,
                                        const TrialSummary* emulated);

// The limit named (fidelity.limit): the first lifted whose run takes every missed figure
// within; null where none does.
std::optional<std::string> NamedLimit(const std::vector<LiftedLimit>& lifted);

// What the reason of the missed figure `what` adds: each lifted run's value of it, and the
// first lift that takes it within.
std::string LiftedText(const std::vector<LiftedLimit>& lifted, const std::string& what,
                       const std::string& unit, const SceneSpec& scene);

}  // namespace zerog
