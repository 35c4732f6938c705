#include "arm/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <limits>
#include <stdexcept>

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
  return RotationVectorFromQuat(Quat(Mat3(R_to * R_from.transpose())));
}

ArmKinematics::ArmKinematics(ArmModel model)
    : model_(std::move(model)),
      fk_(std::make_unique<KDL::ChainFkSolverPos_recursive>(model_.chain)),
      jac_(std::make_unique<KDL::ChainJntToJacSolver>(model_.chain)),
      ik_(std::make_unique<KDL::ChainIkSolverPos_LMA>(model_.chain, 1e-12, 500, 1e-15)),
      q_kdl_(std::make_unique<KDL::JntArray>(model_.chain.getNrOfJoints())),
      J_kdl_(std::make_unique<KDL::Jacobian>(model_.chain.getNrOfJoints())) {
  const unsigned n = model_.chain.getNrOfSegments();
  segments_.resize(n);
  direct_ = true;
  for (unsigned i = 0; i < n; ++i) {
    const KDL::Segment& s = model_.chain.getSegment(i);
    SegmentForm& f = segments_[i];
    const KDL::Joint& joint = s.getJoint();
    f.moves = joint.getType() != KDL::Joint::Fixed;
    const Eigen::Isometry3d pose0 = FromKdl(s.pose(0.0));
    if (!f.moves) {
      f.B = pose0;
      continue;
    }
    const KDL::Vector o = joint.JointOrigin(), a = joint.JointAxis();
    f.origin = Vec3(o.x(), o.y(), o.z());
    f.axis = Vec3(a.x(), a.y(), a.z()).normalized();
    f.B = Eigen::Translation3d(-f.origin) * pose0;
    for (const double q : {0.7, -1.9, 2.8}) {
      const Eigen::Isometry3d want = FromKdl(s.pose(q));
      const Eigen::Isometry3d got =
          Eigen::Translation3d(f.origin) * Eigen::AngleAxisd(q, f.axis) * f.B;
      direct_ = direct_ && (want.matrix() - got.matrix()).cwiseAbs().maxCoeff() < 1e-12;
    }
  }
}

ArmKinematics::~ArmKinematics() = default;

Eigen::Isometry3d ArmKinematics::Forward(const Eigen::VectorXd& q) const {
  KDL::Frame F;
  fk_->JntToCart(ToJnt(q), F);
  return FromKdl(F);
}

void ArmKinematics::LinkFrames(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X,
                               const Eigen::Isometry3d& X_W_B) const {
  const unsigned n = model_.chain.getNrOfSegments();
  X.resize(n);
  if (direct_) {
    Eigen::Isometry3d F = X_W_B;
    int j = 0;
    for (unsigned i = 0; i < n; ++i) {
      const SegmentForm& f = segments_[i];
      if (f.moves) {
        // Rodrigues: R = c I + s [a]× + (1 − c) a aᵀ, one sine and cosine a joint.
        const double c = std::cos(q[j]), s = std::sin(q[j]);
        ++j;
        const Vec3& a = f.axis;
        Mat3 R = (1.0 - c) * a * a.transpose();
        R.diagonal().array() += c;
        R(0, 1) -= s * a.z();
        R(1, 0) += s * a.z();
        R(0, 2) += s * a.y();
        R(2, 0) -= s * a.y();
        R(1, 2) -= s * a.x();
        R(2, 1) += s * a.x();
        Eigen::Isometry3d J = Eigen::Isometry3d::Identity();
        J.linear() = R;
        J.translation() = f.origin;  // Trans(o) Rot(a, q), then B = Trans(−o) pose(0)
        F = F * J * f.B;
      } else {
        F = F * f.B;
      }
      X[i] = F;
    }
    return;
  }
  KDL::Frame F = ToKdl(X_W_B);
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

void ArmKinematics::JacobianAt(const Eigen::VectorXd& q, Jacobian& J) const {
  if (direct_) {
    LinkFrames(q, frames_);
    JacobianFromFrames(frames_, J);
    return;
  }
  q_kdl_->data = q;  // same size: no allocation
  jac_->JntToJac(*q_kdl_, *J_kdl_);
  J = J_kdl_->data;
}

void ArmKinematics::JacobianFromFrames(const std::vector<Eigen::Isometry3d>& X, Jacobian& J,
                                       const Eigen::Isometry3d& X_W_B) const {
  if (!direct_ || X.size() != segments_.size()) {
    throw std::logic_error("JacobianFromFrames: needs the chain's link frames in direct form");
  }
  J.resize(6, dof());
  const Vec3 p_tool = X.back().translation();
  int j = 0;
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    const SegmentForm& f = segments_[i];
    if (!f.moves) continue;
    // The axis through o, in the segment's root frame: the frame the segment before ends in.
    const Eigen::Isometry3d& F = i == 0 ? X_W_B : X[i - 1];
    const Vec3 a = F.linear() * f.axis;
    const Vec3 p = F * f.origin;
    J.col(j).head<3>() = a.cross(p_tool - p);
    J.col(j).tail<3>() = a;
    ++j;
  }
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
  RateSolver solver(static_cast<int>(q.size()));
  RateResult r;
  solver.Solve(J, V, q, qd_prev, dt, lim, tune, r);
  r.min_singular_value = solver.MinSingularValue();
  return r;
}

RateSolver::RateSolver(int n)
    : G_(std::min(6, n), std::min(6, n)),
      shifted_(std::min(6, n), std::min(6, n)),
      eigen_(std::min(6, n)),
      llt_(std::min(6, n)),
      ldlt_(std::min(6, n)),
      y_(std::min(6, n)),
      qd_(n),
      pull_(n),
      lo_(n),
      hi_(n),
      target_(n) {}

double RateSolver::MinSingularValue() const {
  if (!solved_) return 1.0;
  if (!sigma_known_) {
    eigen_.compute(G_, Eigen::EigenvaluesOnly);
    sigma_ = std::sqrt(std::max(0.0, eigen_.eigenvalues()(0)));
    sigma_known_ = true;
  }
  return sigma_;
}

void RateSolver::Solve(const Jacobian& J, const Vec6& V, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& qd_prev, double dt, const RateLimits& lim,
                       const RateTuning& tune, RateResult& r) {
  const int n = static_cast<int>(q.size());
  // Damped least squares, damping only where the smallest singular value drops below the
  // threshold (Maciejewski–Klein style): exact pseudo-inverse elsewhere. Through the normal
  // matrix of the smaller side (J Jᵀ, 6×6, for an arm of 6 joints or more; Jᵀ J below): its
  // smallest eigenvalue is σ_min², and with J = U Σ Vᵀ the damped pseudo-inverse
  // V diag(σ / (σ² + λ²)) Uᵀ is Jᵀ (J Jᵀ + λ² I)⁻¹ = (Jᵀ J + λ² I)⁻¹ Jᵀ, one LDLT of the damped
  // normal matrix. Both are 6×6 at most: a fraction of a 6×7 Jacobi SVD with U and V.
  const bool wide = n >= 6;
  if (wide) {
    G_.noalias() = J * J.transpose();
  } else {
    G_.noalias() = J.transpose() * J;
  }
  solved_ = true;
  // Damping only below the threshold ε: σ_min ≥ ε exactly when G − ε² I is positive
  // semidefinite, which a Cholesky factorisation of it answers for a fraction of an
  // eigenvalue solve. σ_min itself is computed only below ε (the damping needs it) or when
  // asked (MinSingularValue).
  const double eps = tune.singular_value_threshold;
  shifted_ = G_;
  shifted_.diagonal().array() -= eps * eps;
  llt_.compute(shifted_);
  sigma_known_ = false;
  double lambda2 = 0.0;
  r.near_singular = false;
  if (llt_.info() != Eigen::Success) {
    const double sigma = MinSingularValue();
    const double ratio = sigma / eps;
    r.near_singular = sigma < eps;
    lambda2 = r.near_singular ? (1.0 - ratio * ratio) * tune.max_damping * tune.max_damping : 0.0;
  }
  // G + λ² I is positive definite but where J loses rank with no damping (max_damping 0):
  // LDLT's zero pivots then drop that direction, as the SVD's zero singular values did.
  if (lambda2 > 0.0) {
    shifted_ = G_;
    shifted_.diagonal().array() += lambda2;
    ldlt_.compute(shifted_);
  } else {
    ldlt_.compute(G_);
  }
  Eigen::VectorXd& qd = qd_;
  // Redundancy: pull toward the middle of each finite range, inside the null space of J:
  // (I − J⁺ J) pull.
  pull_.setZero();
  for (int i = 0; i < n; ++i) {
    const double range = lim.q_max[i] - lim.q_min[i];
    if (range < 100.0) {
      pull_[i] = tune.null_space_gain_1_s * (0.5 * (lim.q_max[i] + lim.q_min[i]) - q[i]);
    }
  }
  if (wide) {
    // qd = Jᵀ G⁻¹ (V − J pull) + pull
    task_.noalias() = V - J * pull_;
    y_ = ldlt_.solve(task_);
    qd = pull_;
    qd.noalias() += J.transpose() * y_;
  } else {
    // qd = G⁻¹ Jᵀ V + (pull − G⁻¹ Jᵀ J pull) = G⁻¹ Jᵀ (V − J pull) + pull
    task_.noalias() = V - J * pull_;
    y_.noalias() = J.transpose() * task_;
    qd = pull_;
    qd += ldlt_.solve(y_);
  }

  // Velocity and position limits (braking distance at the acceleration limit) bound each joint
  // in an interval around zero; the whole vector is scaled to fit, keeping its direction.
  Eigen::VectorXd &lo = lo_, &hi = hi_;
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
  target_ = s * qd;
  // Acceleration limit: move from the previous rates toward the target along a straight line in
  // joint-rate space, as far as every joint's acceleration allows.
  double t = 1.0;
  for (int i = 0; i < n; ++i) {
    const double change = std::abs(target_[i] - qd_prev[i]);
    const double allowed = lim.qdd_max[i] * dt;
    if (change > allowed) t = std::min(t, allowed / change);
  }
  r.qd.resize(n);
  r.qd = qd_prev + t * (target_ - qd_prev);
  for (int i = 0; i < n; ++i)
    r.qd[i] = std::clamp(r.qd[i], std::min(lo[i], 0.0), std::max(hi[i], 0.0));
  r.scale = s * t;
}

}  // namespace zerog
