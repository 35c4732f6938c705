#include "sim/render/frame_source.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace zerog::render {

namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

std::string PhaseOf(const CageContacts& c) {
  return c.has_arm() ? PhaseName(c.arm()->planner().phase()) : "";
}

}  // namespace

LiveFrames::LiveFrames(const SceneSpec& scene, RunMode mode,
                       const std::optional<std::filesystem::path>& run_dir)
    : scene_(scene), mode_(mode) {
  if (mode != RunMode::kEmulated && mode != RunMode::kIdeal) {
    throw std::invalid_argument(std::string("render mode must be emulated or ideal, not '") +
                                RunModeName(mode) + "'");
  }
  trial_ = MakeTrial(scene, mode, run_dir);
  if (mode == RunMode::kEmulated) drone_ = static_cast<const Trial*>(trial_.get());
  if (scene.probe.enabled) probe_.emplace(scene.probe);
}

bool LiveFrames::At(double t, FrameState& f) {
  const double dt = scene_.physics.dt_s;
  if (t > scene_.duration_s + 0.5 * dt) return false;
  while (!ended_ && trial_->time_s() < t - 0.5 * dt) {
    ended_ = !trial_->Step();
    if (drone_) {
      for (int i = 0; i < 4; ++i) rotor_angle_rad_[i] += drone_->omega_rad_s()[i] * dt;
    }
  }
  // A trial that ended early (aborted, crashed, diverged) has no frames after its last step.
  if (ended_ && trial_->time_s() < t - 0.5 * dt) return false;
  f = FrameState{};
  f.t_s = trial_->time_s();
  f.mode = mode_;
  const CageContacts& cc = trial_->contacts();
  if (drone_) {
    const DroneState s = drone_->state();
    f.p_W = s.p_W;
    f.R_WB = s.R_WB;
    f.alpha_rad = s.alpha_rad;
    f.beta_rad = s.beta_rad;
    f.q_WC = Quat(s.R_WC()).normalized();
    f.v_W = s.v_W;
    for (int i = 0; i < 4; ++i)
      f.rotor_angle_rad[i] = std::fmod(rotor_angle_rad_[i], 2 * std::numbers::pi);
    if (const FreeBody* vb = drone_->virtual_body()) {
      f.ghost_W = Isometry(vb->state().p_W, vb->state().q_WC);
    }
  } else {
    const FreeBodyState x = static_cast<const IdealTrial&>(*trial_).state();
    f.has_drone = false;
    f.p_W = x.p_W;
    f.q_WC = x.q_WC;
    f.v_W = x.v_W;
  }
  if (cc.has_arm()) {
    f.arm_q = cc.arm()->q();
    f.grip_opening_m = cc.arm()->gripper().opening_m();
  }
  if (probe_) {
    Vec3 p, v;
    probe_->At(f.t_s, p, v);
    f.probe_p_W = p;
  }
  f.contacts = cc.points();
  f.phase = PhaseOf(cc);
  return true;
}

Json LiveFrames::Finish() { return trial_->Run(); }

bool IsRunFolder(const std::filesystem::path& p) {
  namespace fs = std::filesystem;
  auto run = [](const fs::path& d) {
    return fs::exists(d / "timeseries.csv") && fs::exists(d / "scene.yaml");
  };
  return run(p) || run(p / "emulated") || run(p / "ideal");
}

ReplayFrames::ReplayFrames(const std::filesystem::path& dir, RunMode mode,
                           const std::vector<std::string>& overrides)
    : mode_(mode) {
  for (const std::string& o : overrides) {
    if (o.rfind("render.", 0) != 0) {
      throw std::invalid_argument("--set " + o +
                                  ": a recorded run can only be drawn differently (render.* "
                                  "keys); re-run the scene to change anything else");
    }
  }
  namespace fs = std::filesystem;
  folder_ = dir;
  if (!fs::exists(dir / "timeseries.csv")) folder_ = dir / RunModeName(mode);
  if (!fs::exists(folder_ / "timeseries.csv") || !fs::exists(folder_ / "scene.yaml")) {
    throw std::runtime_error(dir.string() +
                             " is not a zerog run folder: expected timeseries.csv and "
                             "scene.yaml in it or in its " +
                             RunModeName(mode) + "/ folder");
  }
  scene_ = LoadScene((folder_ / "scene.yaml").string(), overrides);
  if (scene_.probe.enabled) probe_.emplace(scene_.probe);

  std::ifstream csv(folder_ / "timeseries.csv");
  std::string line;
  if (!std::getline(csv, line))
    throw std::runtime_error((folder_ / "timeseries.csv").string() + ": empty");
  columns_ = SplitCsv(line);
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != columns_.size()) break;  // a torn last row of a killed run
    std::vector<double> row(cells.size());
    for (std::size_t i = 0; i < cells.size(); ++i) row[i] = std::strtod(cells[i].c_str(), nullptr);
    rows_.push_back(std::move(row));
  }
  if (rows_.empty()) throw std::runtime_error((folder_ / "timeseries.csv").string() + ": no rows");
  // A recorded run of the emulated trial has the fuselage attitude; the ideal one does not.
  mode_ = Has("roll_deg") ? RunMode::kEmulated : RunMode::kIdeal;
  rotor_angle_rad_.assign(rows_.size(), {});
  if (Has("omega1_rad_s")) {
    static const char* kOmega[] = {"omega1_rad_s", "omega2_rad_s", "omega3_rad_s", "omega4_rad_s"};
    for (std::size_t k = 1; k < rows_.size(); ++k) {
      const double dt = Get(k, "t_s") - Get(k - 1, "t_s");
      for (int i = 0; i < 4; ++i) {
        rotor_angle_rad_[k][i] =
            rotor_angle_rad_[k - 1][i] + 0.5 * (Get(k, kOmega[i]) + Get(k - 1, kOmega[i])) * dt;
      }
    }
  }
  while (Has(("arm_q" + std::to_string(arm_dof_ + 1) + "_rad").c_str())) ++arm_dof_;

  std::ifstream cf(folder_ / "contacts.csv");
  if (cf && std::getline(cf, line)) {
    while (std::getline(cf, line)) {
      const std::vector<std::string> c = SplitCsv(line);
      if (c.size() != 7) break;
      double v[7];
      for (int i = 0; i < 7; ++i) v[i] = std::strtod(c[i].c_str(), nullptr);
      contacts_.push_back({v[0], {Vec3(v[1], v[2], v[3]), Vec3(v[4], v[5], v[6])}});
    }
  }
  if (mode_ == RunMode::kEmulated && folder_ != dir) LoadIdeal(dir / "ideal");
}

void ReplayFrames::LoadIdeal(const std::filesystem::path& ideal) {
  std::ifstream csv(ideal / "timeseries.csv");
  std::ifstream summary(ideal / "summary.json");
  std::string line;
  if (!csv || !summary || !std::getline(csv, line)) return;
  const Json s = Json::parse(summary, nullptr, false);
  if (s.is_discarded() || !s.contains("release_s") || !s["release_s"].is_number()) return;
  const double release_s = s["release_s"].get<double>();
  const std::vector<std::string> names = SplitCsv(line);
  static const char* kWanted[] = {"t_s",     "cage_x_m", "cage_y_m", "cage_z_m",
                                  "cage_qw", "cage_qx",  "cage_qy",  "cage_qz"};
  std::array<std::size_t, 8> at{};
  for (int i = 0; i < 8; ++i) {
    const auto it = std::find(names.begin(), names.end(), kWanted[i]);
    if (it == names.end()) return;
    at[i] = static_cast<std::size_t>(it - names.begin());
  }
  while (std::getline(csv, line)) {
    const std::vector<std::string> cells = SplitCsv(line);
    if (cells.size() != names.size()) break;
    std::array<double, 8> row{};
    for (int i = 0; i < 8; ++i) row[i] = std::strtod(cells[at[i]].c_str(), nullptr);
    if (row[0] >= release_s - 1e-9) ideal_.push_back(row);
  }
}

bool ReplayFrames::Has(const char* column) const {
  return std::find(columns_.begin(), columns_.end(), column) != columns_.end();
}

double ReplayFrames::Get(std::size_t row, const char* column) const {
  const auto it = std::find(columns_.begin(), columns_.end(), column);
  if (it == columns_.end()) return std::nan("");
  return rows_[row][static_cast<std::size_t>(it - columns_.begin())];
}

double ReplayFrames::end_s() const { return rows_.back()[0]; }

bool ReplayFrames::At(double t, FrameState& f) {
  const double tick = rows_.size() > 1 ? rows_[1][0] - rows_[0][0] : 1.0;
  if (t > end_s() + 0.5 * tick) return false;
  // The last row not after t (with half a tick of slack for rounding of the times).
  auto it = std::upper_bound(rows_.begin(), rows_.end(), t + 0.5 * tick,
                             [](double x, const std::vector<double>& r) { return x < r[0]; });
  const std::size_t k = it == rows_.begin() ? 0 : static_cast<std::size_t>(it - rows_.begin()) - 1;
  f = FrameState{};
  f.t_s = Get(k, "t_s");
  f.mode = mode_;
  f.p_W = Vec3(Get(k, "cage_x_m"), Get(k, "cage_y_m"), Get(k, "cage_z_m"));
  f.q_WC = Quat(Get(k, "cage_qw"), Get(k, "cage_qx"), Get(k, "cage_qy"), Get(k, "cage_qz"));
  f.q_WC.normalize();
  f.v_W = Vec3(Get(k, "cage_vx_m_s"), Get(k, "cage_vy_m_s"), Get(k, "cage_vz_m_s"));
  f.has_drone = mode_ == RunMode::kEmulated;
  if (f.has_drone) {
    f.R_WB = RotationFromEuler(
        {DegToRad(Get(k, "roll_deg")), DegToRad(Get(k, "pitch_deg")), DegToRad(Get(k, "yaw_deg"))});
    f.alpha_rad = DegToRad(Get(k, "servo1_deg"));
    f.beta_rad = DegToRad(Get(k, "servo2_deg"));
    for (int i = 0; i < 4; ++i)
      f.rotor_angle_rad[i] = std::fmod(rotor_angle_rad_[k][i], 2 * std::numbers::pi);
    const Vec3 p(Get(k, "cage_ref_x_m"), Get(k, "cage_ref_y_m"), Get(k, "cage_ref_z_m"));
    const Quat q(Get(k, "cage_ref_qw"), Get(k, "cage_ref_qx"), Get(k, "cage_ref_qy"),
                 Get(k, "cage_ref_qz"));
    if (p.allFinite() && q.coeffs().allFinite()) {
      f.ghost_W = Isometry(p, q);
    }
  }
  if (arm_dof_ > 0) {
    f.arm_q.resize(arm_dof_);
    for (int i = 0; i < arm_dof_; ++i) {
      f.arm_q[i] = Get(k, ("arm_q" + std::to_string(i + 1) + "_rad").c_str());
    }
    f.grip_opening_m = Get(k, "grip_opening_m");
    const double phase = Get(k, "capture_phase");
    if (std::isfinite(phase)) f.phase = PhaseName(static_cast<CapturePhase>(std::lround(phase)));
  }
  if (probe_) {
    Vec3 p, v;
    probe_->At(f.t_s, p, v);
    f.probe_p_W = p;
  }
  const double t_row = f.t_s;
  auto lo = std::lower_bound(contacts_.begin(), contacts_.end(), t_row - 1e-9,
                             [](const Contact& c, double x) { return c.t_s < x; });
  for (; lo != contacts_.end() && lo->t_s <= t_row + 1e-9; ++lo) f.contacts.push_back(lo->pf);
  if (!ideal_.empty() && t_row >= ideal_.front()[0] - 1e-9 && t_row <= ideal_.back()[0] + 1e-9) {
    const auto r =
        std::upper_bound(ideal_.begin(), ideal_.end(), t_row + 1e-9,
                         [](double x, const std::array<double, 8>& row) { return x < row[0]; });
    const std::array<double, 8>& x = *(r == ideal_.begin() ? r : r - 1);
    const Quat q(x[4], x[5], x[6], x[7]);
    if (q.coeffs().allFinite()) f.ideal_W = Isometry(Vec3(x[1], x[2], x[3]), q.normalized());
  }
  return true;
}

}  // namespace zerog::render
