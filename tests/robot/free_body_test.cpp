#include "robot/free_body.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace zerog {
namespace {

FreeBody Spinning(const Vec3& J, const Vec3& w_C) {
  FreeBodyState x;
  x.w_C = w_C;
  return FreeBody(1.0, J, x);
}

TEST(FreeBody, AxisymmetricBodyPrecessesAtTheClosedFormRate) {
  const double J1 = 4e-3, J3 = 7e-3, w_perp = 0.3, w3 = 1.2, dt = 1e-3;
  FreeBody b = Spinning(Vec3(J1, J1, J3), Vec3(w_perp, 0, w3));
  const Vec3 H = b.AngularMomentum_W();
  const Vec3 z0 = b.state().q_WC * Vec3::UnitZ();
  // Body frame: ω⊥ turns about z at λ = (J3 − J1) ω3 / J1 (Euler's equations, J1 = J2).
  // Space frame: the symmetry axis cones about H at Ω_p = |H| / J1.
  const double lambda = (J3 - J1) * w3 / J1, omega_p = H.norm() / J1;
  for (int k = 1; k <= 20000; ++k) {
    b.Step(dt);
    if (k % 1000) continue;
    const double t = k * dt;
    const Vec3& w = b.state().w_C;
    // RK4 at ω dt ≈ 1e-3: global error ~1e-12 over 20 s; 1e-9 leaves room for round-off.
    EXPECT_NEAR(w.x(), w_perp * std::cos(lambda * t), 1e-9);
    EXPECT_NEAR(w.y(), w_perp * std::sin(lambda * t), 1e-9);
    EXPECT_NEAR(w.z(), w3, 1e-12);
    const Vec3 z_expected = Eigen::AngleAxisd(omega_p * t, H.normalized()) * z0;
    EXPECT_LT((b.state().q_WC * Vec3::UnitZ() - z_expected).norm(), 1e-9);
  }
}

TEST(FreeBody, IntermediateAxisFlipsAndConservesMomentumAndEnergy) {
  // Spun almost exactly about the intermediate axis: the Dzhanibekov flip.
  FreeBody b = Spinning(Vec3(1e-3, 2e-3, 3e-3), Vec3(1e-3, 2.0, 1e-3));
  const Vec3 H0 = b.AngularMomentum_W();
  const double T0 = b.KineticEnergy_J();
  double min_wy = 2.0;
  for (int k = 0; k < 100000; ++k) {  // 100 s at 1 ms
    b.Step(1e-3);
    min_wy = std::min(min_wy, b.state().w_C.y());
  }
  EXPECT_LT(min_wy, -1.9);  // the spin turned over (ω_y from +2 to about −2 rad/s)
  // RK4's global error here is about (ω dt)⁴ ω t ≈ 1.6e-11 · 2 · 100 ≈ 3e-9 relative; 1e-8
  // bounds it with a margin. A first-order integrator would miss this by orders of magnitude.
  EXPECT_LT((b.AngularMomentum_W() - H0).norm() / H0.norm(), 1e-8);
  EXPECT_NEAR(b.KineticEnergy_J() / T0, 1.0, 1e-8);
}

TEST(FreeBody, ErrorShrinksAtFourthOrder) {
  const Vec3 J(1e-3, 2e-3, 3e-3), w0(0.5, 2.0, -0.7);
  auto final_w = [&](double dt) {
    FreeBody b = Spinning(J, w0);
    const int n = static_cast<int>(std::lround(5.0 / dt));
    for (int k = 0; k < n; ++k) b.Step(dt);
    return b.state();
  };
  const FreeBodyState ref = final_w(0.01 / 16);
  const FreeBodyState a = final_w(0.02), c = final_w(0.01);
  const double ea = (a.w_C - ref.w_C).norm(), ec = (c.w_C - ref.w_C).norm();
  // Halving dt divides a fourth-order error by 16; [12, 20] allows the higher-order terms.
  EXPECT_GT(ea / ec, 12.0);
  EXPECT_LT(ea / ec, 20.0);
  const double qa = a.q_WC.angularDistance(ref.q_WC), qc = c.q_WC.angularDistance(ref.q_WC);
  EXPECT_GT(qa / qc, 12.0);
  EXPECT_LT(qa / qc, 20.0);
}

TEST(FreeBody, ConstantForceGivesTheParabola) {
  FreeBodyState x;
  x.v_W = Vec3(0.05, 0, 0);
  FreeBody b(2.0, Vec3(1e-3, 1e-3, 1e-3), x);
  for (int k = 0; k < 1000; ++k) b.Step(1e-3, Vec3(0, 0.4, 0));
  // RK4 is exact for polynomials in t of degree ≤ 4: only round-off remains.
  EXPECT_NEAR(b.state().p_W.x(), 0.05, 1e-12);
  EXPECT_NEAR(b.state().p_W.y(), 0.5 * 0.2 * 1.0, 1e-12);
  EXPECT_NEAR(b.state().v_W.y(), 0.2, 1e-12);
}

TEST(FreeBody, ImpulseChangesTheMomentaAndNotThePose) {
  FreeBodyState x;
  x.p_W = Vec3(0.1, 0.2, 0.3);
  x.q_WC = Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  x.v_W = Vec3(0.05, 0, 0);
  x.w_C = Vec3(0.1, -0.2, 0.3);
  FreeBody b(2.0, Vec3(1e-3, 2e-3, 3e-3), x);
  const Vec3 H0 = b.AngularMomentum_W();
  const Vec3 linear_Ns_W(0.02, -0.04, 0.06), angular_Nms_W(1e-4, 2e-4, -3e-4);
  b.ApplyImpulse(linear_Ns_W, angular_Nms_W);
  EXPECT_EQ(b.state().p_W, x.p_W);
  EXPECT_EQ(b.state().q_WC.coeffs(), x.q_WC.coeffs());
  // m Δv = J and ΔH = angular impulse, both in the world frame, to round-off.
  EXPECT_LT((2.0 * (b.state().v_W - x.v_W) - linear_Ns_W).norm(), 1e-15);
  EXPECT_LT((b.AngularMomentum_W() - H0 - angular_Nms_W).norm(), 1e-15);
}

TEST(FreeBody, FromSpecUsesBodyFrameAngularVelocity) {
  TargetSpec s;
  s.attitude_deg = {0, 0, 90};
  s.angular_velocity_deg_s = {10, 0, 0};
  const FreeBody b = FreeBody::FromSpec(s);
  // Body x is world y after a 90° yaw.
  EXPECT_LT((b.w_W() - Vec3(0, DegToRad(10), 0)).norm(), 1e-15);
}

}  // namespace
}  // namespace zerog
