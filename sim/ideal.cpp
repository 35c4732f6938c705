#include "sim/ideal.hpp"

#include <algorithm>
#include <cmath>

namespace zerog {

namespace {

// The target at its initial pose, at rest: the body before the release.
FreeBody AtRest(const TargetSpec& t) {
  FreeBodyState x = FreeBody::FromSpec(t).state();
  x.v_W = Vec3::Zero();
  x.w_C = Vec3::Zero();
  return FreeBody(t.mass_kg, Vec3(t.inertia_kg_m2[0], t.inertia_kg_m2[1], t.inertia_kg_m2[2]), x);
}

}  // namespace

IdealTrial::IdealTrial(const SceneSpec& scene, const std::optional<std::filesystem::path>& out)
    : TrialBase(scene, RunMode::kIdeal, out), body_(AtRest(scene.target)) {
  for (const ScriptEntry& e : scene.script) {
    if (e.mode == FlightMode::kEmulate) {
      release_s_ = e.t_s;
      break;
    }
  }
  Log();
}

IdealTrial::~IdealTrial() = default;

FreeBodyState IdealTrial::state() const { return body_.state(); }

Vec3 IdealTrial::AngularMomentum_W() const { return body_.AngularMomentum_W(); }

double IdealTrial::KineticEnergy_J() const { return body_.KineticEnergy_J(); }

void IdealTrial::CheckDivergence() {
  using G = DivergenceGuard;
  const FreeBodyState x = state();
  guard_.Begin(step_, time_s());
  // The contact (the step's input) before the body it drove.
  guard_.Vector("contact", "force_W", contacts_.force_W(), "N", G::kMaxContactForce_N);
  guard_.Vector("contact", "torque_W", contacts_.torque_W(), "N m", G::kMaxContactTorque_Nm);
  guard_.Vector("ideal body", "p_W", x.p_W, "m", G::kUnbounded);
  guard_.Vector("ideal body", "v_W", x.v_W, "m/s", G::kMaxSpeed_m_s);
  guard_.Vector("ideal body", "w_C", x.w_C, "rad/s", G::kMaxRate_rad_s);
  if (guard_.failed()) Diverged();
}

bool IdealTrial::Step() {
  if (!status_.ok() || step_ >= total_steps_) return false;
  if (!released_ && time_s() >= release_s_ - 0.5 * dt_s_) {
    // The body has waited at the initial pose: the release gives it the initial velocities.
    body_ = FreeBody::FromSpec(scene_.target);
    released_ = true;
    H0_W_ = AngularMomentum_W();
    T0_J_ = KineticEnergy_J();
    Record(ReleaseEvent{time_s()});
  }
  if (following()) {
    // The contact twin: where the emulated cage was at the start of this step. From the last
    // sample (the first touch's step) on, the body answers with its own mass and inertia.
    const CageShadowSample& c = path_[static_cast<std::size_t>(step_)];
    const bool last = static_cast<std::size_t>(step_) + 1 == path_.size();
    const Vec3 w_W = last ? Vec3(c.w_W + kick_w_W_) : c.w_W;
    body_.set_state({c.p_W, c.v_W, c.q_WC, c.q_WC.conjugate() * w_W});
  }
  {
    // The arm runs on the same clock as in the emulated trial; before the release the body
    // waits at its initial pose and contact does not move it.
    const FreeBodyState x = state();
    Actors& actors = contacts_.actors();
    actors.Step(time_s(), dt_s_, contacts_.X_WF(x.p_W, x.q_WC));
    // Held before the release, the body does not answer the contact; free, it answers with its
    // own mass and inertia.
    contacts_.Compute(x.p_W, x.q_WC, x.v_W, x.q_WC * x.w_C,
                      [this] { return released_ ? body_.mobility() : Mobility{}; });
  }
  if (released_) {
    if (contacts_.in_contact()) {
      const FreeBodyState x = state();
      const Vec3& force_W = contacts_.force_W();
      const Vec3& torque_W = contacts_.torque_W();
      energy_J_ += (force_W.dot(x.v_W) + torque_W.dot(x.q_WC * x.w_C)) * dt_s_;
      // The wrench of the step, evaluated at its start, as an impulse before the step's
      // motion: symplectic Euler (kick, then drift with the new velocity), which is what
      // Bullet does to the emulated trial's real cage and to the Bullet body this one replaced.
      // Passing the wrench to Step, held over the step, instead moves the body by
      // v dt + a dt²/2: a spring sampled once a step then acts dt/2 late, the step's map has
      // determinant 1 + (ω dt)²/2 and a contact half-cycle gains ΔE/E ≈ π ω dt / 2. Measured
      // on probe_impact (ideal restitution, dt = 1 ms / 0.1 ms): 1e4 N/m, held 1.0722 /
      // 0.9950, kick 0.9878 / 0.9868 (the contact law's exact value: 0.98684); 1e3 N/m, held
      // 0.9457 / 0.9238, kick 0.9215 / 0.9214.
      body_.ApplyImpulse(force_W * dt_s_, torque_W * dt_s_);
    }
    // Torque-free motion over the step, sub-stepped. Measured as the largest relative drift
    // of H / T over 36 s of the intermediate-axis tumble (J = [0.01, 0.02, 0.03] kg m²,
    // ω = s·[1, 30, 1] °/s, dt = 1 ms):
    //   s = 1 (30°/s):     N = 1: 2.0e-14 / 1.1e-14   N = 4: 8.6e-14 / 4.0e-14 (round-off)
    //   s = 20 (600°/s):   N = 1: 1.5e-10 / 1.3e-11   N = 4: 5.8e-13 / 5.0e-14
    //   s = 120 (3600°/s): N = 1: 2.4e-7 / 3.2e-7     N = 2: 1.3e-8 / 1.0e-8
    //                      N = 4: 7.5e-10 / 3.4e-10   N = 8: 4.6e-11 / 1.2e-11
    // N = 1 is the virtual body's own accuracy; N = 4 keeps the reference below 1e-9 up to the
    // fastest spin a scene admits (3600°/s), 300 times below the virtual body there, for four
    // RK4 evaluations a step (capture_tumble's ideal run: 0.19 s against Bullet's 0.21 s,
    // best of 12 wall times).
    const double h_s = dt_s_ / kSubsteps;
    for (int i = 0; i < kSubsteps; ++i) body_.Step(h_s);
  }
  ++step_;
  // Contact events; an abort of the capture ends the trial (after the guard has looked: a
  // divergence in the same step names the trial's end).
  AccountContacts();
  CheckDivergence();
  if (!status_.ok()) {
    Log();
    return false;
  }
  if (released_ && contacts_.episodes().empty() && !following()) {
    const double h = H0_W_.norm();
    if (h > 0) max_h_drift_ = std::max(max_h_drift_, (AngularMomentum_W() - H0_W_).norm() / h);
    if (T0_J_ > 0) max_t_drift_ = std::max(max_t_drift_, std::abs(KineticEnergy_J() / T0_J_ - 1));
  }
  if (step_ % log_every_ == 0) Log();
  return step_ < total_steps_;
}

void IdealTrial::Log() {
  const FreeBodyState x = state();
  Quat q = x.q_WC;
  if (!cage_log_.empty() && q.coeffs().dot(cage_log_.back().q_WC.coeffs()) < 0) q.coeffs() *= -1;
  const Vec3 w = q * x.w_C;
  LogCage(x.p_W, q, x.v_W, w);
  if (!recorder_.active()) return;
  const Vec3& f = contacts_.force_W();
  const Vec3& tq = contacts_.torque_W();
  recorder_.Row([&](auto& col) {
    col("t_s", time_s());
    col("cage_x_m", x.p_W.x());
    col("cage_y_m", x.p_W.y());
    col("cage_z_m", x.p_W.z());
    col("cage_qw", q.w());
    col("cage_qx", q.x());
    col("cage_qy", q.y());
    col("cage_qz", q.z());
    col("cage_vx_m_s", x.v_W.x());
    col("cage_vy_m_s", x.v_W.y());
    col("cage_vz_m_s", x.v_W.z());
    col("cage_wx_rad_s", w.x());
    col("cage_wy_rad_s", w.y());
    col("cage_wz_rad_s", w.z());
    col("fc_x_N", f.x());
    col("fc_y_N", f.y());
    col("fc_z_N", f.z());
    col("tc_x_Nm", tq.x());
    col("tc_y_Nm", tq.y());
    col("tc_z_Nm", tq.z());
    col("energy_real_J", energy_J_);
    actors().Columns(col);
  });
  for (const CageContacts::PointForce& c : contacts_.points()) {
    recorder_.Contact(time_s(), c.point_W.data(), c.force_on_cage_W.data());
  }
}

Json IdealTrial::Run() {
  while (Step()) {
  }
  IdealSummary& s = summary_;
  s.head = Head();
  s.release_s = release_s_;
  // How well the reference's integrator keeps the invariants of torque-free motion, counted
  // from the release until the first contact.
  s.ideal = {max_h_drift_, max_t_drift_};
  s.contact = contacts_.Summary();
  if (actors().any()) s.contact.energy_real_J = energy_J_;
  s.capture = actors().Capture();
  return Finish(s);
}

PoseComparison CompareCageLogs(const std::vector<CageSample>& a, const std::vector<CageSample>& b,
                               double from_s, double to_s) {
  PoseComparison c;
  double sp = 0.0, sa = 0.0;
  const std::size_t n = std::min(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (a[i].t_s < from_s - 1e-9 || a[i].t_s >= to_s) continue;
    const double dp = (a[i].p_W - b[i].p_W).norm();
    const double da = RadToDeg(a[i].q_WC.angularDistance(b[i].q_WC));
    sp += dp * dp;
    sa += da * da;
    c.pos_err_max_m = std::max(c.pos_err_max_m, dp);
    c.att_err_max_deg = std::max(c.att_err_max_deg, da);
    ++c.samples;
  }
  if (c.samples > 0) {
    c.pos_err_rms_m = std::sqrt(sp / c.samples);
    c.att_err_rms_deg = std::sqrt(sa / c.samples);
  }
  return c;
}

std::optional<Vec3> MeanRateDiff_Wdeg_s(const std::vector<CageSample>& a,
                                        const std::vector<CageSample>& b, double t0, double t1) {
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i].t_s < t0 - 1e-9 || a[i].t_s > t1 + 1e-9) continue;
    sum += a[i].w_W - b[i].w_W;
    ++n;
  }
  if (n == 0) return std::nullopt;
  return RadToDeg(1.0) * sum / n;
}

}  // namespace zerog
