#include "robot/free_body.hpp"

namespace zerog {

namespace {

struct Derivative {
  Vec3 dp, dv;
  Eigen::Vector4d dq;  // (w, x, y, z)
  Vec3 dw;
};

Eigen::Vector4d Coeffs(const Quat& q) { return Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()); }
Quat FromCoeffs(const Eigen::Vector4d& c) { return Quat(c[0], c[1], c[2], c[3]); }

}  // namespace

FreeBody::FreeBody(double mass_kg, const Vec3& inertia_kg_m2, const FreeBodyState& initial)
    : mass_kg_(mass_kg), J_(inertia_kg_m2), x_(initial) {
  x_.q_WC.normalize();
}

FreeBody FreeBody::FromSpec(const TargetSpec& s) {
  FreeBodyState x;
  x.p_W = Vec3(s.position_m[0], s.position_m[1], s.position_m[2]);
  x.v_W = Vec3(s.velocity_m_s[0], s.velocity_m_s[1], s.velocity_m_s[2]);
  x.q_WC = Quat(RotationFromEuler(
      {DegToRad(s.attitude_deg[0]), DegToRad(s.attitude_deg[1]), DegToRad(s.attitude_deg[2])}));
  x.w_C = Vec3(DegToRad(s.angular_velocity_deg_s[0]), DegToRad(s.angular_velocity_deg_s[1]),
               DegToRad(s.angular_velocity_deg_s[2]));
  return FreeBody(s.mass_kg, Vec3(s.inertia_kg_m2[0], s.inertia_kg_m2[1], s.inertia_kg_m2[2]), x);
}

void FreeBody::Step(double dt, const Vec3& force_W, const Vec3& torque_C) {
  last_force_W_ = force_W;
  const Vec3 a = force_W / mass_kg_;
  auto f = [&](const Vec3& v, const Eigen::Vector4d& qc, const Vec3& w) {
    Derivative d;
    d.dp = v;
    d.dv = a;
    // q̇ = ½ q ⊗ (0, ω)
    const Quat q = FromCoeffs(qc);
    const Quat qw = q * Quat(0.0, w.x(), w.y(), w.z());
    d.dq = 0.5 * Coeffs(qw);
    d.dw = (torque_C - w.cross(J_.cwiseProduct(w))).cwiseQuotient(J_);
    return d;
  };
  const Eigen::Vector4d q0 = Coeffs(x_.q_WC);
  const Derivative k1 = f(x_.v_W, q0, x_.w_C);
  const Derivative k2 =
      f(x_.v_W + 0.5 * dt * k1.dv, q0 + 0.5 * dt * k1.dq, x_.w_C + 0.5 * dt * k1.dw);
  const Derivative k3 =
      f(x_.v_W + 0.5 * dt * k2.dv, q0 + 0.5 * dt * k2.dq, x_.w_C + 0.5 * dt * k2.dw);
  const Derivative k4 = f(x_.v_W + dt * k3.dv, q0 + dt * k3.dq, x_.w_C + dt * k3.dw);
  x_.p_W += dt / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
  x_.v_W += dt / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
  x_.q_WC = FromCoeffs(q0 + dt / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq)).normalized();
  x_.w_C += dt / 6.0 * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
}

void FreeBody::ApplyImpulse(const Vec3& linear_Ns_W, const Vec3& angular_Nms_W) {
  x_.v_W += linear_Ns_W / mass_kg_;
  // Δω = J⁻¹ Δh, in the body frame where J is diagonal (the same as I_W⁻¹ Δh in the world).
  x_.w_C += (x_.q_WC.conjugate() * angular_Nms_W).cwiseQuotient(J_);
}

double FreeBody::KineticEnergy_J() const {
  return 0.5 * mass_kg_ * x_.v_W.squaredNorm() + 0.5 * x_.w_C.dot(J_.cwiseProduct(x_.w_C));
}

}  // namespace zerog
