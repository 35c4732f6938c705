// A scene: what a trial is (immutable once loaded). Everything that changes while it runs lives
// in sim/trial.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arm/arm_spec.hpp"
#include "core/settings.hpp"
#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/free_body.hpp"
#include "robot/sensors.hpp"
#include "robot/zero_g_emulator.hpp"
#include "sim/contact.hpp"
#include "sim/faults.hpp"
#include "sim/probe.hpp"
#include "sim/scene/scene_error.hpp"
#include "sim/verdict.hpp"

namespace zerog {

struct PhysicsSpec {
  double dt_s{0.001};  // fixed step; ≥ 1 kHz by default
  double gravity_m_s2{9.81};
  double floor_friction{0.8};
};
struct LogSpec {
  double rate_hz{100.0};  // rows of timeseries.csv per second
};
struct MetricsSpec {
  double from_s{0.0};        // tracking figures count from here (after take-off)
  double settle_band{0.05};  // settled: error within this fraction of the step, for good
};

// How `zerog render` draws the scene. Cameras: the scene's own fixed views by name, and the
// built-in "overview" (fixed, framing the drone and the arm), "follow" (tracking the cage) and
// "gripper" (riding on the arm's tool frame, looking along the approach).
struct CameraSpec {
  std::string name;
  std::array<double, 3> position_m{3.0, -3.0, 2.0};
  std::array<double, 3> look_at_m{0.0, 0.0, 1.0};
  double fov_deg{40.0};  // vertical
};
struct RenderSpec {
  double fps{30.0};
  int width{640};
  int height{480};
  std::string camera{"overview"};
  std::vector<CameraSpec> cameras;
  // Overlays.
  bool contacts{true};  // contact points, force arrows scaled by magnitude
  bool ghost{true};     // the virtual (emulated) free body as a translucent cage
  bool trails{true};    // paths of the cage and of the tool over the last trail_s
  bool hud{true};       // time, capture phase, contact force, speeds
  bool shadows{true};
  bool arm_collision_shapes{false};  // the arm as the contact world sees it, not its visuals
  double trail_s{4.0};
  double force_scale_m_N{0.02};  // arrow length per newton
};

// One entry of the experiment script: from t_s on, the fields it sets hold until a later entry
// changes them. Servo moves are smooth (minimum-jerk) over servo_move_s.
struct ScriptEntry {
  double t_s{0.0};
  std::string label;
  std::optional<FlightMode> mode;
  std::optional<std::array<double, 3>> position_m;  // position mode setpoint
  double position_move_s{0.0};  // 0: a step; > 0: minimum-jerk move with v, a feedforward
  std::optional<double> yaw_deg;
  std::optional<double> roll_deg;   // attitude mode
  std::optional<double> pitch_deg;  // attitude mode
  std::optional<double> thrust_N;   // attitude mode; unset on entering it: altitude held
  std::optional<std::array<double, 4>> throttle;  // open-loop mode
  std::optional<double> servo1_deg;
  std::optional<double> servo2_deg;
  double servo_move_s{0.0};
};

struct SceneSpec {
  std::string name;
  double duration_s{10.0};
  std::uint64_t seed{1};
  PhysicsSpec physics;
  DroneSpec drone;
  SensorsSpec sensors;
  ControlSpec control;
  TargetSpec target;  // the virtual free body, released by a script entry `mode: emulate`
  EmulationSpec emulation;
  ContactSpec contact;
  ProbeSpec probe;
  ArmSpec arm;
  LogSpec log;
  MetricsSpec metrics;
  std::vector<ScriptEntry> script;
  RenderSpec render;
  std::vector<FaultSpec> faults;  // injected faults (sim/faults.hpp); none: the nominal trial
  FaultRecoverySpec fault_recovery;
  FidelitySpec fidelity;  // tolerances of the fidelity verdict (sim/verdict.hpp)
};

template <class A>
void Visit(A& a, PhysicsSpec& s) {
  // From 100 kHz (a finer step only multiplies the cost and the sensors' delay lines) to 100 Hz.
  a.Field("dt_s", s.dt_s, Check{1e-5, 0.01});
  a.Field("gravity_m_s2", s.gravity_m_s2, Check::NonNegative());
  a.Field("floor_friction", s.floor_friction, Check::NonNegative());
}
template <class A>
void Visit(A& a, EmulationSpec& s) {
  a.Field("passivity_control", s.passivity_control);
  a.Field("max_passivity_damping_Ns_m", s.max_passivity_damping_Ns_m, Check::NonNegative());
  a.Field("lock_threshold_deg", s.lock_threshold_deg, Check{0.0, 45.0, true, false});
  a.Field("align_s", s.align_s, Check::Positive());
  a.Field("servo_torque_feedforward", s.servo_torque_feedforward);
  a.Field("wrench_lag_compensation", s.wrench_lag_compensation);
}
template <class A>
void Visit(A& a, LogSpec& s) {
  a.Field("rate_hz", s.rate_hz, Check::Positive());
}
template <class A>
void Visit(A& a, MetricsSpec& s) {
  a.Field("from_s", s.from_s, Check::NonNegative());
  a.Field("settle_band", s.settle_band, Check{0.0, 1.0, true, true});
}
template <class A>
void Visit(A& a, CameraSpec& s) {
  a.Field("name", s.name);
  a.Require(!s.name.empty(), "name", "a camera needs a name");
  // Its frames and video are named after it inside the output folder: a name, never a path.
  a.Require(IsFileName(s.name), "name",
            "must be a name of letters, digits, '_', '-' and '.' (not a path, not '.' or '..')");
  a.Field("position_m", s.position_m);
  a.Field("look_at_m", s.look_at_m);
  a.Field("fov_deg", s.fov_deg, Check{0.0, 170.0, true, true});
}
template <class A>
void Visit(A& a, RenderSpec& s) {
  a.Field("fps", s.fps, Check{0.0, 1000.0, true, false});
  a.Field("width", s.width, Check{16, 8192});
  a.Field("height", s.height, Check{16, 8192});
  a.Field("camera", s.camera);
  a.List("cameras", s.cameras);
  a.Field("contacts", s.contacts);
  a.Field("ghost", s.ghost);
  a.Field("trails", s.trails);
  a.Field("hud", s.hud);
  a.Field("shadows", s.shadows);
  a.Field("arm_collision_shapes", s.arm_collision_shapes);
  a.Field("trail_s", s.trail_s, Check::NonNegative());
  a.Field("force_scale_m_N", s.force_scale_m_N, Check::Positive());
}
template <class A>
void Visit(A& a, ScriptEntry& s) {
  a.Field("t_s", s.t_s, Check::NonNegative());
  a.Field("label", s.label);
  a.Enum("mode", s.mode, kFlightModeNames);
  a.Field("position_m", s.position_m);
  a.Field("position_move_s", s.position_move_s, Check::NonNegative());
  a.Field("yaw_deg", s.yaw_deg, Check::Range(-360, 360));
  a.Field("roll_deg", s.roll_deg, Check::Range(-60, 60));
  a.Field("pitch_deg", s.pitch_deg, Check::Range(-60, 60));
  a.Field("thrust_N", s.thrust_N, Check::NonNegative());
  a.Field("throttle", s.throttle, Check::Range(0, 1));
  a.Field("servo1_deg", s.servo1_deg, Check::Range(-360, 360));
  a.Field("servo2_deg", s.servo2_deg, Check::Range(-360, 360));
  a.Field("servo_move_s", s.servo_move_s, Check::NonNegative());
}
// The most physics steps one trial may take: a bound on its run time and on what a typo in
// duration_s or physics.dt_s can cost (1e8 steps are about an hour of wall time).
inline constexpr double kMaxTrialSteps = 1e8;

template <class A>
void Visit(A& a, SceneSpec& s) {
  a.Field("name", s.name);
  a.Field("duration_s", s.duration_s, Check::Positive());
  a.Field("seed", s.seed);
  a.Section("physics", s.physics);
  a.Require(s.duration_s / s.physics.dt_s <= kMaxTrialSteps, "duration_s",
            "must be at most 100000000 physics steps of physics.dt_s (28 h at 1 kHz)");
  a.Section("drone", s.drone);
  a.Section("sensors", s.sensors);
  a.Section("control", s.control);
  a.Section("target", s.target);
  a.Section("emulation", s.emulation);
  a.Section("contact", s.contact);
  a.Section("probe", s.probe);
  a.Section("arm", s.arm);
  a.Require(!s.arm.enabled || s.drone.fixture.enabled, "arm",
            "the arm needs a grasp fixture on the cage (drone.fixture.enabled: true)");
  a.Section("log", s.log);
  a.Section("metrics", s.metrics);
  a.List("script", s.script);
  bool sorted = true;
  for (std::size_t i = 1; i < s.script.size(); ++i)
    sorted &= s.script[i - 1].t_s <= s.script[i].t_s;
  a.Require(sorted, "script", "entries must be in order of t_s");
  a.Section("render", s.render);
  a.List("faults", s.faults);
  a.Section("fault_recovery", s.fault_recovery);
  a.Section("fidelity", s.fidelity);
}

// Loads and validates a scene; `overrides` are "dotted.key=value" strings applied first.
// Throws SceneError with "file:line: key: why".
SceneSpec LoadScene(const std::string& path, const std::vector<std::string>& overrides = {});
SceneSpec LoadSceneFromString(const std::string& yaml, const std::string& name_for_errors,
                              const std::vector<std::string>& overrides = {});
// The effective scene, defaults included, as YAML that LoadScene reads back to the same spec.
std::string SceneToYaml(const SceneSpec& scene);

}  // namespace zerog
