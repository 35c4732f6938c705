// zerog._core: the Python face of the simulator (docs/python.md). Every call goes through the
// code paths the command line uses: LoadScene (the same file:line errors, raised as
// zerog.SceneError), RunScene (the same summary.json), MakeTrial and Step (the same trial
// loop), so a run from Python gives the bytes a run of `zerog run` gives. A capture law written
// in Python is a CaptureLaw (arm/capture_law.hpp) whose Tick calls the object's tick(obs).
// Stepping releases the GIL (run, batch); a Python law takes it back for its tick.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "arm/capture_law.hpp"
#include "robot/flight_law.hpp"
#include "robot/mixer.hpp"
#include "sim/arm_rig.hpp"
#include "sim/ideal.hpp"
#include "sim/run.hpp"
#include "sim/scene/scene.hpp"
#include "sim/scene/sweep.hpp"
#include "sim/trial.hpp"

namespace py = pybind11;

namespace zerog {
namespace {

// --- conversions --------------------------------------------------------------------------

py::object ToPython(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null:
      return py::none();
    case Json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case Json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case Json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case Json::value_t::number_float:
      return py::float_(j.get<double>());
    case Json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case Json::value_t::array: {
      py::list l;
      for (const Json& x : j) l.append(ToPython(x));
      return l;
    }
    case Json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = ToPython(v);
      return d;
    }
    default:
      return py::none();
  }
}

template <class Derived>
py::array_t<double> Array(const Eigen::MatrixBase<Derived>& m) {
  // Row-major copy: a 3-vector comes out as shape (3,), a matrix as (rows, cols).
  const auto rows = static_cast<py::ssize_t>(m.rows()), cols = static_cast<py::ssize_t>(m.cols());
  if (cols == 1) {
    py::array_t<double> a(rows);
    auto r = a.mutable_unchecked<1>();
    for (py::ssize_t i = 0; i < rows; ++i) r(i) = m(i, 0);
    return a;
  }
  py::array_t<double> a({rows, cols});
  auto r = a.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < rows; ++i) {
    for (py::ssize_t k = 0; k < cols; ++k) r(i, k) = m(i, k);
  }
  return a;
}

py::array_t<double> Pose(const Eigen::Isometry3d& X) { return Array(X.matrix()); }

RunMode ModeNamed(const std::string& name) {
  for (const auto& [n, m] : kRunModeNames) {
    if (name == n) return m;
  }
  throw py::value_error("mode must be emulated, ideal or both, not '" + name + "'");
}

std::optional<std::filesystem::path> OutDir(const py::object& out) {
  if (out.is_none()) return std::nullopt;
  return std::filesystem::path(py::str(out).cast<std::string>());
}

// --- a capture law written in Python ------------------------------------------------------

py::dict Observations(const PlannerInputs& in, const CaptureLawContext& c) {
  py::dict o;
  o["t_s"] = in.t_s;
  o["dt_s"] = 1.0 / c.spec.control_rate_hz;  // the tick's period
  const FixtureEstimate& f = in.fixture;
  o["fixture_valid"] = f.valid;
  o["fixture_age_s"] = f.age_s;
  o["fixture_p_W_m"] = Array(f.p_W);
  o["fixture_R_WF"] = Array(f.R_WF);
  o["fixture_v_W_m_s"] = Array(f.v_W);
  o["fixture_w_W_rad_s"] = Array(f.w_W);
  // The tool pose at the grasp on this estimate, and its twist (arm/capture_law.hpp).
  Eigen::Isometry3d X_grasp;
  Vec6 V_grasp;
  GraspPoseOf(f, c.grasp_depth_m, 0.0, X_grasp, V_grasp);
  o["X_W_grasp"] = Pose(X_grasp);
  o["V_W_grasp"] = Array(V_grasp);
  o["X_WT"] = Pose(in.X_WT);
  o["enclosed"] = in.enclosed;
  o["pad_force_N"] = in.pad_force_N;
  o["fully_closed"] = in.fully_closed;
  o["force_on_tool_W_N"] = Array(in.force_on_tool_W);
  o["torque_on_tool_W_Nm"] = Array(in.torque_on_tool_W);
  o["cage_force_N"] = in.cage_force_N;
  o["cage_torque_Nm"] = in.cage_torque_Nm;
  o["in_contact"] = in.in_contact;
  o["envelope_ok"] = in.envelope_ok;
  return o;
}

class PythonLaw : public CaptureLaw {
 public:
  PythonLaw(py::object law, const CaptureLawContext& context)
      : law_(std::move(law)), context_(context) {}
  ~PythonLaw() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
  }

  PlannerCommand Tick(const PlannerInputs& in) override {
    py::gil_scoped_acquire gil;
    if (phase_ == CapturePhase::kIdle && in.t_s >= context_.spec.start_s) {
      ChangePhase(in.t_s, CapturePhase::kObserve);
    }
    if (phase_ == CapturePhase::kIdle || phase_ == CapturePhase::kAborted) return {};
    const py::object r = law_.attr("tick")(Observations(in, context_));
    PlannerCommand cmd;
    py::object V, close, phase, note;
    if (py::isinstance<py::dict>(r)) {
      const py::dict d = r.cast<py::dict>();
      V = d.contains("V_WT") ? py::object(d["V_WT"]) : py::object(py::none());
      close = d.contains("close_gripper") ? py::object(d["close_gripper"])
                                          : py::object(py::bool_(false));
      phase = d.contains("phase") ? py::object(d["phase"]) : py::object(py::none());
      note = d.contains("note") ? py::object(d["note"]) : py::object(py::str(""));
    } else {
      throw py::type_error(
          "a planner's tick(obs) returns a dict with V_WT (6 floats: v_W m/s, "
          "w_W rad/s), and optionally close_gripper, phase, note and "
          "X_W_desired (4x4)");
    }
    if (!V.is_none()) {
      const auto v = V.cast<std::vector<double>>();
      if (v.size() != 6)
        throw py::value_error("V_WT needs 6 floats, got " + std::to_string(v.size()));
      for (int i = 0; i < 6; ++i) cmd.V_WT[i] = v[static_cast<std::size_t>(i)];
    }
    cmd.close_gripper = close.cast<bool>();
    if (!phase.is_none()) {
      const std::string name = phase.cast<std::string>();
      const std::optional<CapturePhase> p = PhaseNamed(name);
      if (!p) throw py::value_error("unknown capture phase '" + name + "'");
      ChangePhase(in.t_s, *p, note.cast<std::string>());
    }
    // The pose the law tracks, for the log's tool_err_m and tool_err_deg.
    if (const py::dict d = r.cast<py::dict>(); d.contains("X_W_desired")) {
      const Eigen::Matrix4d M = d["X_W_desired"].cast<Eigen::Matrix4d>();
      Eigen::Isometry3d X;
      X.matrix() = M;
      SetTracking(X, (X.translation() - in.X_WT.translation()).norm(),
                  RadToDeg(RotationError(X.linear(), in.X_WT.linear()).norm()));
    }
    // An aborting law commands nothing further.
    if (phase_ == CapturePhase::kAborted) return {};
    return cmd;
  }

 private:
  py::object law_;
  CaptureLawContext context_;
};

// --- a flight law written in Python -------------------------------------------------------

const char* FlightModeName(FlightMode mode) {
  for (const auto& [name, m] : kFlightModeNames) {
    if (m == mode) return name;
  }
  return "?";
}

// Called at control.rates.rate_hz with the measurements and the references; the law returns
// the collective thrust and body torques, which the project's mixer turns into throttles (or
// the four throttles themselves).
class PythonFlightLaw : public FlightLaw {
 public:
  PythonFlightLaw(py::object law, const SceneSpec& scene, const RotorSet& rotors,
                  double vehicle_mass_kg)
      : law_(std::move(law)),
        mixer_(rotors),
        every_(StepsPerSample(scene.control.rates.rate_hz, scene.physics.dt_s,
                              "control.rates.rate_hz")),
        dt_s_(scene.physics.dt_s),
        mass_kg_(vehicle_mass_kg),
        gravity_m_s2_(scene.physics.gravity_m_s2) {}
  ~PythonFlightLaw() override {
    py::gil_scoped_acquire gil;
    law_ = py::object();
  }

  const ControlOutput& output() const override { return out_; }
  const ControlOutput& Tick(std::int64_t step, const References& ref,
                            const Measurements& m) override {
    if (step % every_ != 0) return out_;
    py::gil_scoped_acquire gil;
    py::dict o;
    o["t_s"] = static_cast<double>(step) * dt_s_;
    o["dt_s"] = every_ * dt_s_;
    o["mode"] = FlightModeName(ref.mode);
    o["p_W_m"] = Array(m.p_W);
    o["v_W_m_s"] = Array(m.v_W);
    o["roll_rad"] = m.attitude.roll_rad;
    o["pitch_rad"] = m.attitude.pitch_rad;
    o["yaw_rad"] = m.attitude.yaw_rad;
    o["gyro_B_rad_s"] = Array(m.gyro_B);
    o["rate_B_rad_s"] = Array(m.rate_B);
    o["accel_B_m_s2"] = Array(m.accel_B);
    o["servo_rad"] = Array(Eigen::Vector2d(m.servo_rad[0], m.servo_rad[1]));
    o["ref_p_W_m"] = Array(ref.p_W);
    o["ref_v_W_m_s"] = Array(ref.v_W);
    o["ref_a_W_m_s2"] = Array(ref.a_W);
    o["ref_yaw_rad"] = ref.yaw_rad;
    o["ref_servo_rad"] = Array(Eigen::Vector2d(ref.servo_rad[0], ref.servo_rad[1]));
    o["mass_kg"] = mass_kg_;
    o["gravity_m_s2"] = gravity_m_s2_;
    const py::object r = law_.attr("tick")(o);
    if (!py::isinstance<py::dict>(r)) {
      throw py::type_error(
          "a controller's tick(obs) returns a dict with thrust_N and "
          "torque_B_Nm (3 floats), or throttle (4 floats in [0, 1])");
    }
    const py::dict d = r.cast<py::dict>();
    if (d.contains("throttle")) {
      const auto t = d["throttle"].cast<std::vector<double>>();
      if (t.size() != 4) throw py::value_error("throttle needs 4 floats");
      out_.mix = {};
      for (int i = 0; i < 4; ++i) {
        out_.mix.throttle[i] = std::clamp(t[static_cast<std::size_t>(i)], 0.0, 1.0);
      }
    } else {
      out_.thrust_N = d["thrust_N"].cast<double>();
      const auto tau = d["torque_B_Nm"].cast<std::vector<double>>();
      if (tau.size() != 3) throw py::value_error("torque_B_Nm needs 3 floats");
      out_.torque_B = Vec3(tau[0], tau[1], tau[2]);
      out_.mix = mixer_.Mix(out_.thrust_N, out_.torque_B);
    }
    out_.throttle = out_.mix.throttle;
    return out_;
  }

 private:
  py::object law_;
  Mixer mixer_;
  int every_;
  double dt_s_, mass_kg_, gravity_m_s2_;
  ControlOutput out_;
};

// --- the scene and the trial --------------------------------------------------------------

struct Scene {
  SceneSpec spec;
};

class PyTrial {
 public:
  PyTrial(const Scene& scene, const std::string& mode, const py::object& planner,
          const py::object& controller, const py::object& out)
      : mode_(ModeNamed(mode)) {
    if (mode_ == RunMode::kBoth) {
      throw py::value_error("a Trial is one trial: emulated or ideal (zerog.run does both)");
    }
    trial_ = MakeTrial(scene.spec, mode_, OutDir(out));
    if (!planner.is_none()) {
      ArmRig* arm = trial_->arm();
      if (!arm) throw py::value_error("planner= needs a scene with an arm (arm.enabled: true)");
      arm->SetPlanner(std::make_unique<PythonLaw>(planner, arm->law_context()));
    }
    if (!controller.is_none()) {
      auto* t = dynamic_cast<Trial*>(trial_.get());
      if (!t) throw py::value_error("controller= flies the drone: an emulated trial only");
      t->SetFlightLaw(std::make_unique<PythonFlightLaw>(controller, scene.spec, t->rotors(),
                                                        t->drone().total_mass_kg()));
    }
  }

  bool Step() {
    if (summary_) return false;
    return trial_->Step();
  }
  py::object Run() {
    if (!summary_) {
      py::gil_scoped_release release;
      summary_ = trial_->Run();
    }
    return ToPython(*summary_);
  }
  py::object Summary() const {
    if (summary_) return ToPython(*summary_);
    if (const auto* t = dynamic_cast<const Trial*>(trial_.get())) {
      return ToPython(JsonWriter::Write(t->Summary()));
    }
    throw py::value_error("the ideal trial's summary exists once run() has finished it");
  }
  double time_s() const { return trial_->time_s(); }
  std::int64_t steps() const { return trial_->steps(); }
  std::string status() const { return trial_->status(); }
  bool finished() const { return summary_.has_value(); }

  py::dict State() const {
    py::dict d;
    d["t_s"] = trial_->time_s();
    d["status"] = trial_->status();
    if (const auto* t = dynamic_cast<const Trial*>(trial_.get())) {
      const DroneState s = t->state();
      d["vehicle_p_W_m"] = Array(s.p_W);
      d["vehicle_v_W_m_s"] = Array(s.v_W);
      d["vehicle_R_WB"] = Array(s.R_WB);
      d["vehicle_w_B_rad_s"] = Array(s.w_B);
      d["servo_alpha_rad"] = s.alpha_rad;
      d["servo_beta_rad"] = s.beta_rad;
      d["servo_alpha_rate_rad_s"] = s.alpha_rate_rad_s;
      d["servo_beta_rate_rad_s"] = s.beta_rate_rad_s;
      const auto& om = t->omega_rad_s();
      d["rotor_omega_rad_s"] = Array(Eigen::Vector4d(om[0], om[1], om[2], om[3]));
      d["thrust_N"] = t->total_thrust_N();
      d["cage_p_W_m"] = Array(s.p_W);
      d["cage_R_WC"] = Array(s.R_WC());
      d["cage_v_W_m_s"] = Array(s.v_W);
      d["cage_w_W_rad_s"] = Array(s.w_cage_W());
      if (const FreeBody* b = t->virtual_body()) {
        const FreeBodyState& x = b->state();
        d["virtual_p_W_m"] = Array(x.p_W);
        d["virtual_R_WC"] = Array(x.q_WC.toRotationMatrix());
        d["virtual_v_W_m_s"] = Array(x.v_W);
        d["virtual_w_C_rad_s"] = Array(x.w_C);
      }
    } else if (const auto* i = dynamic_cast<const IdealTrial*>(trial_.get())) {
      const FreeBodyState x = i->state();
      d["cage_p_W_m"] = Array(x.p_W);
      d["cage_R_WC"] = Array(x.q_WC.toRotationMatrix());
      d["cage_v_W_m_s"] = Array(x.v_W);
      d["cage_w_W_rad_s"] = Array(Vec3(x.q_WC * x.w_C));
    }
    const CageContacts& c = trial_->contacts();
    d["contact_force_W_N"] = Array(c.force_W());
    d["contact_torque_W_Nm"] = Array(c.torque_W());
    d["in_contact"] = c.in_contact();
    if (const ArmRig* arm = trial_->actors().arm()) {
      d["arm_q_rad"] = Array(arm->q());
      d["arm_qd_rad_s"] = Array(arm->qd());
      d["tool_X_WT"] = Pose(arm->X_WT());
      d["tool_V_WT"] = Array(arm->V_WT());
      d["grip_opening_m"] = arm->gripper().opening_m();
      d["capture_phase"] = PhaseName(arm->planner().phase());
    }
    return d;
  }

 private:
  RunMode mode_;
  std::unique_ptr<TrialBase> trial_;
  std::optional<Json> summary_;
};

py::object RunPy(const Scene& scene, const py::object& out, const std::string& mode) {
  const RunMode m = ModeNamed(mode);
  const std::optional<std::filesystem::path> dir = OutDir(out);
  Json summary;
  {
    py::gil_scoped_release release;
    summary = RunScene(scene.spec, m, dir, std::thread::hardware_concurrency() > 1).summary;
  }
  return ToPython(summary);
}

// Trials on `jobs` worker threads, the GIL released while they run; summaries in input order.
py::list BatchPy(const std::vector<Scene>& scenes, int jobs, const std::string& mode) {
  const RunMode m = ModeNamed(mode);
  std::vector<Json> out(scenes.size());
  std::vector<std::exception_ptr> errors(scenes.size());
  {
    py::gil_scoped_release release;
    std::atomic<std::size_t> next{0};
    auto work = [&] {
      for (std::size_t k = next++; k < scenes.size(); k = next++) {
        try {
          out[k] = RunScene(scenes[k].spec, m).summary;
        } catch (...) {
          errors[k] = std::current_exception();
        }
      }
    };
    const int n = std::max(1, std::min<int>(jobs, static_cast<int>(scenes.size())));
    std::vector<std::thread> pool;
    for (int i = 1; i < n; ++i) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  py::list l;
  for (const Json& j : out) l.append(ToPython(j));
  return l;
}

// A sweep file's trials: (parameters, scene) pairs in trial order, and the sweep's mode.
std::pair<std::vector<std::pair<py::dict, Scene>>, std::string> SweepPy(const std::string& path) {
  const Sweep sweep = LoadSweep(path);
  std::vector<std::pair<py::dict, Scene>> out;
  for (const SweepTrial& t : sweep.trials) {
    py::dict params;
    for (const auto& [key, value] : t.params) params[py::str(key)] = value;
    out.emplace_back(params, Scene{sweep.SceneOf(t)});
  }
  return {out, RunModeName(sweep.mode)};
}

}  // namespace
}  // namespace zerog

PYBIND11_MODULE(_core, m) {
  using namespace zerog;
  m.doc() = "zerog: the simulator's scenes, trials and runs (docs/python.md)";
  py::register_exception<SceneError>(m, "SceneError", PyExc_ValueError);

  py::class_<Scene>(m, "Scene", "A loaded, validated scene (immutable but for its seed)")
      .def(
          "to_yaml", [](const Scene& s) { return SceneToYaml(s.spec); },
          "The effective scene, every key, as YAML (what a run's scene.yaml holds)")
      .def_property_readonly("name", [](const Scene& s) { return s.spec.name; })
      .def_property_readonly("duration_s", [](const Scene& s) { return s.spec.duration_s; })
      .def_property_readonly("has_arm", [](const Scene& s) { return s.spec.arm.enabled; })
      .def_property(
          "seed", [](const Scene& s) { return s.spec.seed; },
          [](Scene& s, std::uint64_t seed) { s.spec.seed = seed; })
      .def("__repr__", [](const Scene& s) { return "<zerog.Scene '" + s.spec.name + "'>"; });

  m.def(
      "load_scene",
      [](const std::string& path, const std::vector<std::string>& sets) {
        return Scene{LoadScene(path, sets)};
      },
      py::arg("path"), py::arg("set") = std::vector<std::string>{},
      "Loads and validates a scene; set: 'dotted.key=value' overrides, as --set. Raises "
      "zerog.SceneError with the command line's 'file:line: key: why'.");
  m.def(
      "scene_from_yaml",
      [](const std::string& yaml, const std::string& name, const std::vector<std::string>& sets) {
        return Scene{LoadSceneFromString(yaml, name, sets)};
      },
      py::arg("yaml"), py::arg("name") = "<string>", py::arg("set") = std::vector<std::string>{},
      "A scene from YAML text; name is what error messages call it");

  m.def("run", &RunPy, py::arg("scene"), py::arg("out") = py::none(), py::arg("mode") = "emulated",
        "One run, as `zerog run`: the summary as a dict (summary.json's figures); with out, "
        "the run's files there too");
  m.def("load_sweep", &SweepPy, py::arg("path"),
        "A sweep file's trials as ([(params, scene), ...], mode): params maps each axis key to "
        "its value's YAML text, the scene carries the trial's seed");
  m.def("batch", &BatchPy, py::arg("scenes"), py::arg("jobs") = 1, py::arg("mode") = "emulated",
        "Runs every scene on `jobs` worker threads (the GIL released); their summaries, in order");

  py::class_<PyTrial>(m, "Trial", "One trial, stepped from Python")
      .def(py::init<const Scene&, const std::string&, const py::object&, const py::object&,
                    const py::object&>(),
           py::arg("scene"), py::arg("mode") = "emulated", py::arg("planner") = py::none(),
           py::arg("controller") = py::none(), py::arg("out") = py::none())
      .def("step", &PyTrial::Step, "Advances one physics step; False once the trial has ended")
      .def("run", &PyTrial::Run, "Steps to the end and finishes; the summary as a dict")
      .def("summary", &PyTrial::Summary, "The summary: as run() finished it, or as it stands")
      .def("state", &PyTrial::State, "The simulated state now: floats and numpy arrays")
      .def_property_readonly("time_s", &PyTrial::time_s)
      .def_property_readonly("steps", &PyTrial::steps)
      .def_property_readonly("status", &PyTrial::status)
      .def_property_readonly("finished", &PyTrial::finished);

  m.def(
      "rotation_error",
      [](const Mat3& R_to, const Mat3& R_from) -> Vec3 { return RotationError(R_to, R_from); },
      py::arg("R_to"), py::arg("R_from"),
      "The rotation vector (rad, world frame) that turns R_from into R_to, as the C++ laws use");
  m.attr("PHASES") = [] {
    py::list l;
    for (int i = 0; i <= static_cast<int>(CapturePhase::kAborted); ++i)
      l.append(PhaseName(static_cast<CapturePhase>(i)));
    return l;
  }();
}
