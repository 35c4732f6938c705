// Kinematics of the shipped 7-DOF arm: forward kinematics against poses worked out by hand from
// the URDF, the Jacobian against finite differences of FK, the IK round trip on seeded random
// reachable poses, and the limits of the resolved-rate step.
#include "arm/kinematics.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <sstream>

#include "arm/resource_path.hpp"
#include "core/number_text.hpp"

namespace zerog {
namespace {

ArmKinematics& Arm() {
  static ArmKinematics arm(LoadArmUrdf(ShippedArmUrdf(), "space_arm7"));
  return arm;
}

Eigen::VectorXd Q(std::initializer_list<double> deg) {
  Eigen::VectorXd q(deg.size());
  int i = 0;
  for (double d : deg) q[i++] = DegToRad(d);
  return q;
}

Eigen::VectorXd RandomJoints(Rng& rng) {
  const ArmModel& m = Arm().model();
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i) {
    const double lo = std::max(m.q_min_rad[i], -M_PI), hi = std::min(m.q_max_rad[i], M_PI);
    q[i] = lo + (hi - lo) * rng.Uniform();
  }
  return q;
}

TEST(ArmModel, ShippedUrdfLoads) {
  const ArmModel& m = Arm().model();
  EXPECT_EQ(m.dof(), 7);
  EXPECT_EQ(m.joint_names.front(), "shoulder_roll");
  EXPECT_EQ(m.joint_names.back(), "wrist_roll");
  // Reach: the link offsets after the shoulder roll joint, 0.10 + 0.10 + 0.50 + 0.50 + 0.10 +
  // 0.10 + 0.06 m.
  EXPECT_NEAR(m.reach_m, 1.46, 1e-12);
  EXPECT_NEAR(m.q_max_rad[0], 4.712, 1e-12);
  EXPECT_NEAR(m.qd_max_rad_s[6], 1.5, 1e-12);
}

TEST(ArmModel, BadUrdfIsAClearError) {
  EXPECT_THROW(LoadArmUrdf("<robot name='x'><link name='a'/>", "bad.urdf"), std::runtime_error);
  try {
    LoadArmUrdf("<robot name='x'><link name='a'/></robot>", "lonely.urdf");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lonely.urdf"), std::string::npos) << e.what();
  }
}

// Hand-computed from the URDF: at q = 0 every joint frame is a pure translation; the arm points
// up with the shoulder offset of 0.10 m along y.
TEST(ArmKinematics, ForwardAtKnownJoints) {
  struct Case {
    Eigen::VectorXd q;
    Vec3 p;
    Mat3 R;
  };
  const Mat3 I = Mat3::Identity();
  const Mat3 Rz90 = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  const Mat3 Rx90 = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  const Case cases[] = {
      // Straight up: z = 0.12 + 0.10 + 0.50 + 0.50 + 0.10 + 0.10 + 0.06.
      {Q({0, 0, 0, 0, 0, 0, 0}), {0.0, 0.10, 1.48}, I},
      // Shoulder roll 90°: the y offset turns to −x.
      {Q({90, 0, 0, 0, 0, 0, 0}), {-0.10, 0.0, 1.48}, Rz90},
      // Shoulder pitch 90° about x at (0, 0.10, 0.22): the 1.26 m beyond it turns from +z to −y.
      {Q({0, 0, 90, 0, 0, 0, 0}), {0.0, 0.10 - 1.26, 0.22}, Rx90},
      // Elbow 90° about x at (0, 0.10, 0.72): the 0.76 m beyond it turns to −y.
      {Q({0, 0, 0, 90, 0, 0, 0}), {0.0, 0.10 - 0.76, 0.72}, Rx90},
      // Wrist roll only turns the tool about its own axis.
      {Q({0, 0, 0, 0, 0, 0, 90}), {0.0, 0.10, 1.48}, Rz90},
  };
  for (const Case& c : cases) {
    const Eigen::Isometry3d X = Arm().Forward(c.q);
    EXPECT_LT((X.translation() - c.p).norm(), 1e-12) << X.translation().transpose();
    EXPECT_LT((X.linear() - c.R).norm(), 1e-12);
  }
}

TEST(ArmKinematics, LinkFramesEndAtTheTool) {
  Rng rng(5);
  std::vector<Eigen::Isometry3d> X;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = RandomJoints(rng);
    Arm().LinkFrames(q, X);
    EXPECT_LT((X.back().matrix() - Arm().Forward(q).matrix()).norm(), 1e-12);
  }
}

// Central differences have truncation error O(h²)·|FK'''| ≈ 1e-12 at h = 1e-6 and round-off
// about 1e-16 / 1e-6 = 1e-10: 1e-7 leaves a wide margin and still catches any wrong column.
TEST(ArmKinematics, JacobianMatchesFiniteDifferencesOfForward) {
  Rng rng(11);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = RandomJoints(rng);
    const Jacobian J = Arm().JacobianAt(q);
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Xp = Arm().Forward(qp), Xm = Arm().Forward(qm);
      const Vec3 v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Vec3 w = RotationError(Xp.linear(), Xm.linear()) / (2 * h);
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-7) << "joint " << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-7) << "joint " << i;
    }
  }
}

// 1000 poses made by FK of seeded random joints (so reachable, within limits), solved from an
// unrelated seed. The stated success rate is 100 %; the test allows 0.5 % for poses close to a
// singularity, where LMA with 20 restarts may still stop short.
// The chain posed directly (Rodrigues per joint) against KDL's own forward kinematics and
// Jacobian solver, on both shipped arms at seeded random joints: the same frames and columns to
// round-off (1e-12: a few hundred ulps of metre-sized numbers through seven products).
TEST(ArmKinematics, DirectFramesAndJacobianAgreeWithKdl) {
  const std::filesystem::path urdf =
      std::filesystem::path(ZEROG_SOURCE_DIR) / "arm" / "models" / "panda" / "panda.urdf";
  std::ifstream in(urdf);
  std::stringstream xml;
  xml << in.rdbuf();
  static ArmKinematics panda(
      LoadArmUrdf(xml.str(), urdf.string(), "", "", MakeResourcePaths(urdf, {})));
  for (ArmKinematics* arm : {&Arm(), &panda}) {
    Rng rng(11);
    const ArmModel& m = arm->model();
    ASSERT_TRUE(arm->direct());
    KDL::ChainFkSolverPos_recursive fk(m.chain);
    KDL::ChainJntToJacSolver jac(m.chain);
    std::vector<Eigen::Isometry3d> X;
    Jacobian J;
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(m.dof());
      for (int i = 0; i < m.dof(); ++i) q[i] = -3.0 + 6.0 * rng.Uniform();
      arm->LinkFrames(q, X);
      KDL::JntArray qk(static_cast<unsigned>(m.dof()));
      qk.data = q;
      for (unsigned s = 0; s < m.chain.getNrOfSegments(); ++s) {
        KDL::Frame F;
        fk.JntToCart(qk, F, static_cast<int>(s) + 1);
        for (int r = 0; r < 3; ++r) {
          EXPECT_NEAR(X[s].translation()[r], F.p(r), 1e-12);
          for (int c = 0; c < 3; ++c) EXPECT_NEAR(X[s].linear()(r, c), F.M(r, c), 1e-12);
        }
      }
      KDL::Jacobian Jk(static_cast<unsigned>(m.dof()));
      jac.JntToJac(qk, Jk);
      arm->JacobianFromFrames(X, J);
      EXPECT_LT((J - Jk.data).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
      arm->JacobianAt(q, J);
      EXPECT_LT((J - Jk.data).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
      // Posed in a world frame W (a base turned and moved): the frames are X_WB X_BL and the
      // Jacobian's rows the base's turned by R_WB (about the tool origin, as before). 1e-12:
      // round-off of a dozen composed rigid transforms of unit scale, as above.
      const Eigen::Isometry3d X_WB =
          Isometry(Vec3(0.3, -1.2, 0.7), Quat(Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized())));
      std::vector<Eigen::Isometry3d> X_W;
      arm->LinkFrames(q, X_W, X_WB);
      for (std::size_t s = 0; s < X.size(); ++s) {
        EXPECT_LT(((X_WB * X[s]).matrix() - X_W[s].matrix()).cwiseAbs().maxCoeff(), 1e-12);
      }
      Jacobian J_W;
      arm->JacobianFromFrames(X_W, J_W, X_WB);
      Jacobian J_turned(6, m.dof());
      J_turned.topRows<3>() = X_WB.linear() * Jk.data.topRows<3>();
      J_turned.bottomRows<3>() = X_WB.linear() * Jk.data.bottomRows<3>();
      EXPECT_LT((J_W - J_turned).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    }
  }
}

TEST(ArmKinematics, InverseRoundTripOnRandomReachablePoses) {
  Rng rng(2026);
  const Eigen::VectorXd seed = Q({-79, -45, -58, 135.5, -92.5, -43.5, -10.5});
  int ok = 0;
  double worst_p = 0.0, worst_r = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Isometry3d target = Arm().Forward(RandomJoints(rng));
    const ArmKinematics::IkResult r = Arm().Inverse(target, seed, rng, 20);
    if (!r.ok) continue;
    ++ok;
    const Eigen::Isometry3d X = Arm().Forward(r.q);
    worst_p = std::max(worst_p, (X.translation() - target.translation()).norm());
    worst_r = std::max(worst_r, RotationError(target.linear(), X.linear()).norm());
    const ArmModel& m = Arm().model();
    EXPECT_TRUE(
        ((r.q.array() >= m.q_min_rad.array()) && (r.q.array() <= m.q_max_rad.array())).all());
  }
  EXPECT_GE(ok, 995) << "IK success " << ok << " / 1000";
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_r, 1e-6);
  RecordProperty("ik_success_per_1000", ok);
}

RateLimits Limits() {
  const ArmModel& m = Arm().model();
  return {m.q_min_rad, m.q_max_rad, m.qd_max_rad_s, Eigen::VectorXd::Constant(7, 2.0)};
}

TEST(ResolvedRate, ReproducesAFeasibleTwistAwayFromSingularities) {
  const Eigen::VectorXd q = Q({-79, -45, -58, 135.5, -92.5, -43.5, -10.5});
  const Jacobian J = Arm().JacobianAt(q);
  Vec6 V;
  V << 0.02, -0.01, 0.015, 0.02, 0.01, -0.03;
  // Previous rates already at the solution's neighbourhood: no acceleration limit binds.
  RateTuning tune;
  tune.null_space_gain_1_s = 0.0;
  RateResult r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), 1.0, Limits(), tune);
  EXPECT_NEAR(r.scale, 1.0, 1e-12);
  EXPECT_LT((J * r.qd - V).norm(), 1e-10);
  // The null-space pull changes the joints but not the twist.
  tune.null_space_gain_1_s = 0.5;
  r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), 1.0, Limits(), tune);
  EXPECT_LT((J * r.qd - V).norm(), 1e-9);
}

TEST(ResolvedRate, KeepsJointRateAndAccelerationLimitsAndTheTwistDirection) {
  const Eigen::VectorXd q = Q({-79, -45, -58, 135.5, -92.5, -43.5, -10.5});
  const Jacobian J = Arm().JacobianAt(q);
  Vec6 V;
  V << 5.0, 0, 0, 0, 0, 0;  // far beyond the joint rates
  const RateLimits lim = Limits();
  RateTuning tune;
  tune.null_space_gain_1_s = 0.0;
  const double dt = 0.004;
  RateResult r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), dt, lim, tune);
  EXPECT_LT(r.scale, 1.0);
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(r.qd[i]), lim.qdd_max[i] * dt + 1e-12);
  // Scaled, not bent: the achieved twist is parallel to the command.
  const Vec6 got = J * r.qd;
  EXPECT_GT(got.normalized().dot(V.normalized()), 1.0 - 1e-9);
  // After enough steps the velocity limit binds instead.
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(7);
  for (int k = 0; k < 2000; ++k) qd = ResolvedRate(J, V, q, qd, dt, lim, tune).qd;
  for (int i = 0; i < 7; ++i) EXPECT_LE(std::abs(qd[i]), lim.qd_max[i] + 1e-12);
  EXPECT_GT((J * qd).normalized().dot(V.normalized()), 1.0 - 1e-9);
}

TEST(ResolvedRate, StaysBoundedAtASingularity) {
  // Straight up, every pitch joint aligned: J loses rank.
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const Jacobian J = Arm().JacobianAt(q);
  Vec6 V;
  V << 0.0, 0.0, 0.1, 0, 0, 0;  // along the stretched arm: unreachable direction
  const RateResult r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), 1.0, Limits(), RateTuning{});
  EXPECT_LT(r.min_singular_value, 0.05);
  EXPECT_TRUE(r.qd.allFinite());
  EXPECT_LT(r.qd.norm(), 10.0);
}

TEST(ResolvedRate, BrakesBeforeAJointLimit) {
  // Joint 1 a hair below its upper limit, asked to move on: its rate goes to zero.
  const ArmModel& m = Arm().model();
  Eigen::VectorXd q = Q({-79, -45, -58, 135.5, -92.5, -43.5, -10.5});
  q[0] = m.q_max_rad[0] - 1e-6;
  const Jacobian J = Arm().JacobianAt(q);
  const Vec6 V = J.col(0);  // exactly the motion of joint 1
  RateTuning tune;
  tune.null_space_gain_1_s = 0.0;
  const RateResult r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), 0.004, Limits(), tune);
  EXPECT_LE(q[0] + r.qd[0] * 0.004, m.q_max_rad[0] + 1e-12);
}

// The solve through an LDLT of the damped normal matrix against the damped pseudo-inverse of a
// full SVD, V diag(σ / (σ² + λ²)) Uᵀ, with the same damping law and the same null-space pull,
// on random joints and near-singular ones: the elbow straightened to within 1e-2 … 0 rad (the
// boom pitches aligned) and the wrist aligned (wrist yaw at 0) on top. Limits far away, so the
// rates are the unlimited solve.
// Tolerances: both are backward stable, so each result carries an error of about the condition
// number of its damped matrix times the unit round-off. With damping rising as σ_min falls below
// the threshold ε, σ² + λ² ≥ min(ε², λ_max²) = 0.0025 at the defaults (and 4e-4 for the lighter
// damping tried below), and ‖J‖² ≤ 4 for this arm's reach, so κ ≤ 1e4 and the rates agree to
// about 1e4 · 2.2e-16 ≈ 2e-12 relative: 1e-10 leaves a margin of 50. σ_min² is an eigenvalue of
// J Jᵀ, exact to ε_mach ‖J‖² ≈ 1e-15 in absolute terms (σ_min itself to √1e-15 ≈ 3e-8 at an
// exact singularity, where the damping depends only on σ_min², through (σ_min/ε)²).
TEST(ResolvedRate, LdltSolveMatchesTheSvdSolveNearAndAwayFromSingularities) {
  Rng rng(4242);
  RateLimits lim = Limits();
  lim.q_min = Eigen::VectorXd::Constant(7, -1e3);  // beyond the 100 rad "finite range": no pull
  lim.q_max = Eigen::VectorXd::Constant(7, 1e3);
  lim.qd_max = Eigen::VectorXd::Constant(7, 1e9);
  lim.qdd_max = Eigen::VectorXd::Constant(7, 1e12);
  RateLimits pulled = Limits();  // the arm's ranges: the null-space pull acts
  pulled.qd_max = lim.qd_max;
  pulled.qdd_max = lim.qdd_max;
  int near_singular = 0;
  double worst_rate = 0.0, worst_sigma2 = 0.0;
  for (int k = 0; k < 400; ++k) {
    Eigen::VectorXd q = RandomJoints(rng);
    if (k % 4 != 0) q[3] = std::pow(10.0, -2.0 * (k % 4)) * (k % 8 < 4 ? 1 : -1);  // elbow
    if (k % 8 == 5) q[3] = 0.0;
    if (k % 16 >= 8) q[5] = 0.0;  // wrist yaw: roll axes aligned
    const Jacobian J = Arm().JacobianAt(q);
    Vec6 V;
    for (int i = 0; i < 6; ++i) V[i] = rng.Uniform() - 0.5;
    for (const RateLimits* l : {&lim, &pulled}) {
      for (double max_damping : {0.05, 0.02}) {
        RateTuning tune;
        tune.max_damping = max_damping;
        const RateResult r = ResolvedRate(J, V, q, Eigen::VectorXd::Zero(7), 1e-3, *l, tune);
        // The reference: the SVD's damped pseudo-inverse, the same damping law.
        // JacobiSVD of the Jacobian type, not of MatrixXd: KDL instantiates JacobiSVD<MatrixXd> in
        // its library, and a second instantiation here, built with the sanitizer's flags, is the
        // one KDL's solver then allocates with and frees without (AddressSanitizer: bad-free).
        const Eigen::JacobiSVD<Jacobian> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
        const Eigen::VectorXd sigma = svd.singularValues();
        const double s_min = sigma(sigma.size() - 1);
        const double eps = tune.singular_value_threshold;
        const double lambda2 =
            s_min < eps ? (1.0 - (s_min / eps) * (s_min / eps)) * max_damping * max_damping : 0.0;
        Eigen::VectorXd inv(sigma.size());
        for (int i = 0; i < sigma.size(); ++i) inv[i] = sigma[i] / (sigma[i] * sigma[i] + lambda2);
        const Eigen::MatrixXd Jp = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
        Eigen::VectorXd pull = Eigen::VectorXd::Zero(7);
        for (int i = 0; i < 7; ++i) {
          if (l->q_max[i] - l->q_min[i] < 100.0) {
            pull[i] = tune.null_space_gain_1_s * (0.5 * (l->q_max[i] + l->q_min[i]) - q[i]);
          }
        }
        const Eigen::VectorXd want = Jp * V + (Eigen::MatrixXd::Identity(7, 7) - Jp * J) * pull;
        const double err = (r.qd - want).norm() / std::max(1.0, want.norm());
        const double err_s2 = std::abs(r.min_singular_value * r.min_singular_value - s_min * s_min);
        worst_rate = std::max(worst_rate, err);
        worst_sigma2 = std::max(worst_sigma2, err_s2);
        EXPECT_LT(err, 1e-10) << "k " << k << ", sigma_min " << s_min;
        EXPECT_LT(err_s2, 1e-14 * std::max(1.0, sigma(0) * sigma(0))) << "k " << k;
        EXPECT_DOUBLE_EQ(r.scale, 1.0);
        near_singular += (l == &lim && max_damping == 0.05 && s_min < eps) ? 1 : 0;
      }
    }
  }
  EXPECT_GT(near_singular, 100) << "the damped branch must be exercised";
  RecordProperty("worst_relative_rate_error", NumberText(worst_rate));
  RecordProperty("worst_sigma_min_squared_error", NumberText(worst_sigma2));
}

}  // namespace
}  // namespace zerog
