// The scene's script (docs/scenes.md): entries with t_s ≤ t take effect at the start of a step
// (events.jsonl: "script"), changing the flight mode, the setpoints and the servo commands.
// Position setpoints and servo commands move along minimum-jerk profiles; `mode: emulate`
// releases the virtual body (robot/zero_g_emulator.hpp).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "robot/allocator.hpp"
#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/zero_g_emulator.hpp"
#include "sim/events.hpp"
#include "sim/scene/scene.hpp"
#include "sim/trial_metrics.hpp"

namespace zerog {

// Minimum-jerk blend 10 s³ − 15 s⁴ + 6 s⁵ on s ∈ [0, 1]: zero velocity and acceleration at
// both ends.
double MinJerk(double s);

// align event: the vehicle turns the fixture's attitude to the target's before the release.
struct AlignEvent {
  double t_s{0.0};
  std::array<double, 3> attitude_deg{0.0, 0.0, 0.0};
  double release_s{0.0};
};

template <class A>
void Visit(A& a, AlignEvent& e) {
  std::string type = "align";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("attitude_deg", e.attitude_deg);
  a.Field("release_s", e.release_s);
}

// script event: an entry of the scene's script applies (release and mode where it changes the
// flight mode; release only when that releases the virtual body).
struct ScriptEvent {
  double t_s{0.0};
  std::string label;
  bool release{false};
  std::optional<FlightMode> mode;
};

template <class A>
void Visit(A& a, ScriptEvent& e) {
  std::string type = "script";
  a.Field("t_s", e.t_s);
  a.Field("type", type);
  a.Field("label", e.label);
  if (e.release) a.Field("release", e.release);
  if (e.mode) a.Enum("mode", *e.mode, kFlightModeNames);
}

struct ServoMove {
  double from_rad{0.0}, to_rad{0.0}, t0_s{0.0}, duration_s{0.0};
  double At(double t) const;
};
// A quintic from (from_W, v_from_W, a_from_W) at t0_s to (to_W, v_to_W, 0) at t0_s + duration_s:
// with the velocities and the acceleration zero, the minimum-jerk move. Before t0_s it holds
// from_W; after its end it goes on at v_to_W (a run-up to a drifting target's release).
struct PositionMove {
  Vec3 from_W{Vec3::Zero()}, to_W{Vec3::Zero()};
  double t0_s{0.0}, duration_s{0.0};
  Vec3 v_from_W{Vec3::Zero()}, a_from_W{Vec3::Zero()}, v_to_W{Vec3::Zero()};
  // Reference position, velocity and acceleration at t.
  void At(double t, Vec3& p, Vec3& v, Vec3& a) const;
};

class ScriptRunner {
 public:
  // p0_W: the vehicle's position at t = 0 (the first position setpoint).
  ScriptRunner(const std::vector<ScriptEntry>& script, const TargetSpec& target,
               const DroneSpec& drone, const EmulationSpec& emulation, double dt_s,
               const Vec3& p0_W);

  // Entries (or the alignment before the release) are due at t: Apply would change something.
  bool Due(double t_s) const;
  // What the entries due at t change. s: the vehicle now; omega1: rotor 1's speed (an
  // open-loop segment starts from it).
  void Apply(double t_s, const DroneState& s, double omega1_rad_s, References& refs,
             TrialMetrics& metrics, ZeroGEmulator& emulator, const EventSink& event);
  // References outside emulation: servo commands, the yaw while the cage is aligned to the
  // target before the release, and the position, along their moves.
  void Moves(double t_s, References& refs) const;
  // A scripted servo move is in progress at t, or ended less than 0.5 s ago.
  bool CageMoving(double t_s) const;

 private:
  const std::vector<ScriptEntry>& script_;
  const TargetSpec& target_;
  double dt_s_;
  std::size_t next_{0};
  // Starts the moves that bring the cage to the target's attitude by the release at release_s.
  // The alignment before the release has not started and its time has come.
  bool AlignDue(double t_s) const {
    return release_s_ && !aligned_ && t_s >= *release_s_ - align_s_ - 0.5 * dt_s_;
  }
  // Returns whether anything has to move.
  bool Align(double t_s, double release_s, const References& refs);

  std::array<ServoMove, 2> servo_moves_;
  PositionMove position_move_;
  AttitudeAllocator allocator_;
  double align_s_;
  std::optional<double> release_s_;  // the first `mode: emulate` entry
  bool aligned_{false};
  std::optional<ServoMove> yaw_move_;  // while aligning (a yaw angle, rad)
};

}  // namespace zerog
