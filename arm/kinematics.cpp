#include "arm/kinematics.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <limits>

namespace zerog {

namespace {

Eigen::Isometry3d FromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
    X.translation()(r) = F.p(r);
  }
  return X;
}

KDL::Frame ToKdl(const Eigen::Isometry3d& X) {
  const Mat3 R = X.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(X.translation().x(), X.translation().y(), X.translation().z()));
}

KDL::JntArray ToJnt(const Eigen::VectorXd& q) {
  KDL::JntArray j(static_cast<unsigned>(q.size()));
  j.data = q;
  return j;
}

bool WithinLimits(const ArmModel& m, const Eigen::VectorXd& q) {
  return ((q.array() >= m.q_min_rad.array()) && (q.array() <= m.q_max_rad.array())).all();
}

// Brings revolute angles into range by whole turns where that is possible.
void WrapIntoLimits(const ArmModel& m, Eigen::VectorXd& q) {
  constexpr double kTwoPi = 6.283185307179586;
  for (int i = 0; i < q.size(); ++i) {
    while (q[i] > m.q_max_rad[i] && q[i] - kTwoPi >= m.q_min_rad[i]) q[i] -= kTwoPi;
    while (q[i] < m.q_min_rad[i] && q[i] + kTwoPi <= m.q_max_rad[i]) q[i] += kTwoPi;
  }
}

}  // namespace

Vec3 RotationError(const Mat3& R_to, const Mat3& R_from) {
  const Eigen::AngleAxisd aa(R_to * R_from.transpose());
  return aa.angle() * aa.axis();
}

ArmKinematics::ArmKinematics(ArmModel model)
    : model_(std::move(model)),
      fk_(std::make_unique<KDL::ChainFkSolverPos_recursive>(model_.chain)),
      jac_(std::make_unique<KDL::ChainJntToJacSolver>(model_.chain)),
      ik_(std::make_unique<KDL::ChainIkSolverPos_LMA>(model_.chain, 1e-12, 500, 1e-15)) {}

ArmKinematics::~ArmKinematics() = default;

Eigen::Isometry3d ArmKinematics::Forward(const Eigen::VectorXd& q) const {
  KDL::Frame F;
  fk_->JntToCart(ToJnt(q), F);
  return FromKdl(F);
}

void ArmKinematics::LinkFrames(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X) const {
  const unsigned n = model_.chain.getNrOfSegments();
  X.resize(n);
  KDL::Frame F = KDL::Frame::Identity();
  int j = 0;
  for (unsigned i = 0; i < n; ++i) {
    const KDL::Segment& s = model_.chain.getSegment(i);
    const bool moves = s.getJoint().getType() != KDL::Joint::Fixed;
    F = F * s.pose(moves ? q[j++] : 0.0);
    X[i] = FromKdl(F);
  }
}

Jacobian ArmKinematics::JacobianAt(const Eigen::VectorXd& q) const {
  KDL::Jacobian J(model_.chain.getNrOfJoints());
  jac_->JntToJac(ToJnt(q), J);
  return J.data;
}

ArmKinematics::IkResult ArmKinematics::Inverse(const Eigen::Isometry3d& X_B_T,
                                               const Eigen::VectorXd& seed, Rng& rng,
                                               int restarts) const {
  IkResult best;
  best.position_err_m = std::numeric_limits<double>::infinity();
  const KDL::Frame target = ToKdl(X_B_T);
  Eigen::VectorXd start = seed;
  for (int attempt = 0; attempt <= restarts; ++attempt) {
    if (attempt > 0) {
      for (int i = 0; i < dof(); ++i) {
        const double lo = std::max(model_.q_min_rad[i], -M_PI);
        const double hi = std::min(model_.q_max_rad[i], M_PI);
        start[i] = lo + (hi - lo) * rng.Uniform();
      }
    }
    KDL::JntArray out(static_cast<unsigned>(dof()));
    ik_->CartToJnt(ToJnt(start), target, out);
    Eigen::VectorXd q = out.data;
    WrapIntoLimits(model_, q);
    const Eigen::Isometry3d X = Forward(q);
    const double ep = (X.translation() - X_B_T.translation()).norm();
    const double er = RotationError(X_B_T.linear(), X.linear()).norm();
    const bool ok = ep < 1e-6 && er < 1e-6 && WithinLimits(model_, q);
    if (ok || (!best.ok && ep + er < best.position_err_m + best.rotation_err_rad)) {
      best.ok = ok;
      best.q = q;
      best.position_err_m = ep;
      best.rotation_err_rad = er;
    }
    best.attempts = attempt + 1;
    if (ok) break;
  }
  return best;
}

RateResult ResolvedRate(const Jacobian& J, const Vec6& V, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_prev, double dt, const RateLimits& lim,
                        const RateTuning& tune) {
  const int n = static_cast<int>(q.size());
  RateResult r;
  // Damped least squares, damping only where the smallest singular value drops below the
  // threshold (Maciejewski–Klein style): exact pseudo-inverse elsewhere.
  const Eigen::JacobiSVD<Jacobian> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  r.min_singular_value = sigma(sigma.size() - 1);
  const double eps = tune.singular_value_threshold;
  const double ratio = r.min_singular_value / eps;
  const double lambda2 = r.min_singular_value < eps
                             ? (1.0 - ratio * ratio) * tune.max_damping * tune.max_damping
                             : 0.0;
  Eigen::VectorXd inv(sigma.size());
  for (int i = 0; i < sigma.size(); ++i) {
    const double s = sigma(i);
    inv(i) = (s * s + lambda2) > 1e-18 ? s / (s * s + lambda2) : 0.0;
  }
  const Eigen::MatrixXd J_pinv = svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
  Eigen::VectorXd qd = J_pinv * V;
  // Redundancy: pull toward the middle of each finite range, inside the null space of J.
  Eigen::VectorXd pull = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    const double range = lim.q_max[i] - lim.q_min[i];
    if (range < 100.0) {
      pull[i] = tune.null_space_gain_1_s * (0.5 * (lim.q_max[i] + lim.q_min[i]) - q[i]);
    }
  }
  const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(n, n) - J_pinv * J;
  qd += N * pull;

  // Velocity and position limits (braking distance at the acceleration limit) bound each joint
  // in an interval around zero; the whole vector is scaled to fit, keeping its direction.
  Eigen::VectorXd lo(n), hi(n);
  for (int i = 0; i < n; ++i) {
    const double a = lim.qdd_max[i];
    const double up = std::max(0.0, lim.q_max[i] - q[i]);
    const double down = std::max(0.0, q[i] - lim.q_min[i]);
    hi[i] = std::min({lim.qd_max[i], std::sqrt(2.0 * a * up), up / dt});
    lo[i] = -std::min({lim.qd_max[i], std::sqrt(2.0 * a * down), down / dt});
  }
  double s = 1.0;
  for (int i = 0; i < n; ++i) {
    if (qd[i] > hi[i]) s = std::min(s, hi[i] / qd[i]);
    if (qd[i] < lo[i]) s = std::min(s, lo[i] / qd[i]);
  }
  s = std::max(0.0, s);
  Eigen::VectorXd target = s * qd;
  // Acceleration limit: move from the previous rates toward the target along a straight line in
  // joint-rate space, as far as every joint's acceleration allows.
  double t = 1.0;
  for (int i = 0; i < n; ++i) {
    const double change = std::abs(target[i] - qd_prev[i]);
    const double allowed = lim.qdd_max[i] * dt;
    if (change > allowed) t = std::min(t, allowed / change);
  }
  r.qd = qd_prev + t * (target - qd_prev);
  for (int i = 0; i < n; ++i)
    r.qd[i] = std::clamp(r.qd[i], std::min(lo[i], 0.0), std::max(hi[i], 0.0));
  r.scale = s * t;
  return r;
}

}  // namespace zerog
