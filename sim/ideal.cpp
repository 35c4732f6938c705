#include "sim/ideal.hpp"

#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "robot/bullet_eigen.hpp"

namespace zerog {

IdealTrial::IdealTrial(const SceneSpec& scene, const std::optional<std::filesystem::path>& out)
    : TrialBase(scene, RunMode::kIdeal, out) {
  for (const ScriptEntry& e : scene.script) {
    if (e.mode == FlightMode::kEmulate) {
      release_s_ = e.t_s;
      break;
    }
  }
  const TargetSpec& t = scene.target;
  inertia_kg_m2_ = Vec3(t.inertia_kg_m2[0], t.inertia_kg_m2[1], t.inertia_kg_m2[2]);

  world_ = std::make_unique<World>(scene.physics, World::Kind::kSpace);

  shape_ = std::make_unique<btSphereShape>(scene.drone.airframe.cage_radius_m);
  const FreeBody initial = FreeBody::FromSpec(t);
  btTransform tr;
  tr.setOrigin(ToBt(initial.state().p_W));
  tr.setRotation(ToBt(initial.state().q_WC));
  btRigidBody::btRigidBodyConstructionInfo info(t.mass_kg, nullptr, shape_.get(),
                                                ToBt(inertia_kg_m2_));
  info.m_startWorldTransform = tr;
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_linearSleepingThreshold = 0.0;
  info.m_angularSleepingThreshold = 0.0;
  body_ = std::make_unique<btRigidBody>(info);
  body_->setFlags(body_->getFlags() | BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  body_->setActivationState(DISABLE_DEACTIVATION);
  world_->bullet()->addRigidBody(body_.get());

  Log();
}

IdealTrial::~IdealTrial() { world_->bullet()->removeRigidBody(body_.get()); }

FreeBodyState IdealTrial::state() const {
  FreeBodyState x;
  const btTransform& tr = body_->getCenterOfMassTransform();
  x.p_W = FromBt(tr.getOrigin());
  x.q_WC = FromBt(tr.getRotation()).normalized();
  x.v_W = FromBt(body_->getLinearVelocity());
  x.w_C = x.q_WC.conjugate() * FromBt(body_->getAngularVelocity());
  return x;
}

Vec3 IdealTrial::AngularMomentum_W() const {
  const FreeBodyState x = state();
  return x.q_WC * inertia_kg_m2_.cwiseProduct(x.w_C);
}

double IdealTrial::KineticEnergy_J() const {
  const FreeBodyState x = state();
  return 0.5 * scene_.target.mass_kg * x.v_W.squaredNorm() +
         0.5 * x.w_C.dot(inertia_kg_m2_.cwiseProduct(x.w_C));
}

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
    const FreeBody initial = FreeBody::FromSpec(scene_.target);
    body_->setLinearVelocity(ToBt(initial.state().v_W));
    body_->setAngularVelocity(ToBt(initial.w_W()));
    released_ = true;
    H0_W_ = AngularMomentum_W();
    T0_J_ = KineticEnergy_J();
    Event({{"t_s", time_s()}, {"type", "release"}});
  }
  {
    // The arm runs on the same clock as in the emulated trial; before the release the body
    // waits at its initial pose and contact does not move it.
    const FreeBodyState x = state();
    Actors& actors = contacts_.actors();
    actors.Step(time_s(), dt_s_, contacts_.X_WF(x.p_W, x.q_WC));
    contacts_.Compute(x.p_W, x.q_WC, x.v_W, x.q_WC * x.w_C);
  }
  if (released_) {
    const FreeBodyState x = state();
    if (contacts_.in_contact()) {
      body_->applyCentralForce(ToBt(contacts_.force_W()));
      body_->applyTorque(ToBt(contacts_.torque_W()));
      energy_J_ +=
          (contacts_.force_W().dot(x.v_W) + contacts_.torque_W().dot(x.q_WC * x.w_C)) * dt_s_;
    }
    world_->Step();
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
  if (released_ && contacts_.episodes().empty()) {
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
  Json j = SummaryHead();
  j["release_s"] = release_s_;
  // How well Bullet's integrator keeps the invariants of torque-free motion.
  // Drifts are those of torque-free motion, counted until the first contact.
  j["ideal"] = {{"angular_momentum_drift_rel", max_h_drift_},
                {"kinetic_energy_drift_rel", max_t_drift_}};
  j["contact"] = contacts_.Summary();
  if (actors().any()) j["contact"]["energy_real_J"] = energy_J_;
  j["capture"] = actors().CaptureSummary();
  Finish(j);
  return j;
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

}  // namespace zerog
