// Kinematics of an ArmModel: forward kinematics of every link, the geometric Jacobian, inverse
// kinematics and a resolved-rate solver with redundancy resolution.
//
// KDL does FK (ChainFkSolverPos_recursive, plus one pass over the segments for all link frames),
// the Jacobian (ChainJntToJacSolver) and position IK (ChainIkSolverPos_LMA,
// Levenberg–Marquardt, robust through singularities), wrapped here with seeded random restarts
// and joint limits, which KDL's LMA does not enforce. The resolved-rate step is written here on
// KDL's Jacobian, because no KDL velocity solver combines what a capture needs in one step:
// damped least squares with damping that rises only near a singularity, a null-space motion
// toward mid-range joints, and joint position, velocity and acceleration limits that keep the
// direction of the commanded tool twist.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "arm/arm_model.hpp"
#include "core/random.hpp"

namespace KDL {
class Jacobian;
class JntArray;
class ChainFkSolverPos_recursive;
class ChainJntToJacSolver;
class ChainIkSolverPos_LMA;
}  // namespace KDL

namespace zerog {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class ArmKinematics {
 public:
  explicit ArmKinematics(ArmModel model);
  ~ArmKinematics();
  ArmKinematics(const ArmKinematics&) = delete;
  ArmKinematics& operator=(const ArmKinematics&) = delete;

  const ArmModel& model() const { return model_; }
  int dof() const { return model_.dof(); }

  // Tool frame in the base frame.
  Eigen::Isometry3d Forward(const Eigen::VectorXd& q) const;
  // Frames of every chain segment in the base frame (X_B_L[i] for segment i); with X_W_B given,
  // in the frame W the base is posed in (X_W_L = X_W_B X_B_L, composed down the chain).
  void LinkFrames(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_B_L,
                  const Eigen::Isometry3d& X_W_B = Eigen::Isometry3d::Identity()) const;
  // Geometric Jacobian of the tool origin, base frame: [v; ω] = J q̇.
  Jacobian JacobianAt(const Eigen::VectorXd& q) const;
  // The same into J (resized only when its size differs): no allocation once J has its size.
  void JacobianAt(const Eigen::VectorXd& q, Jacobian& J) const;
  // The same from the link frames LinkFrames gave for those joints (no second pass down the
  // chain): each revolute joint's column is [a × (p_tool − p); a], its axis a through p in the
  // base frame. From frames in W (LinkFrames with X_W_B), the same X_W_B: the Jacobian in W.
  void JacobianFromFrames(const std::vector<Eigen::Isometry3d>& X_B_L, Jacobian& J,
                          const Eigen::Isometry3d& X_W_B = Eigen::Isometry3d::Identity()) const;
  // Whether the chain is posed in the direct form (every moving joint revolute, as KDL agrees).
  bool direct() const { return direct_; }

  struct IkResult {
    bool ok{false};
    Eigen::VectorXd q;
    double position_err_m{0.0}, rotation_err_rad{0.0};
    int attempts{0};
  };
  // Joints within limits putting the tool at X_B_T, starting from `seed` and then from up to
  // `restarts` random joint vectors drawn from rng. Converged: position within 1e-6 m and
  // rotation within 1e-6 rad.
  IkResult Inverse(const Eigen::Isometry3d& X_B_T, const Eigen::VectorXd& seed, Rng& rng,
                   int restarts = 20) const;

 private:
  ArmModel model_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> ik_;
  // KDL's joint and Jacobian storage for JacobianAt, sized once.
  std::unique_ptr<KDL::JntArray> q_kdl_;
  std::unique_ptr<KDL::Jacobian> J_kdl_;
  // Each segment as KDL poses it, Trans(o) Rot(a, q) B for a revolute joint of axis a through o
  // (segment-root frame), B = Trans(−o) pose(0); fixed: its pose. Checked against KDL's own
  // poses when built; where they differ (a joint kind this form does not cover) KDL poses the
  // chain (direct_ false).
  struct SegmentForm {
    bool moves{false};
    Vec3 origin{Vec3::Zero()}, axis{Vec3::UnitZ()};
    Eigen::Isometry3d B{Eigen::Isometry3d::Identity()};
  };
  std::vector<SegmentForm> segments_;
  bool direct_{false};
  mutable std::vector<Eigen::Isometry3d> frames_;  // JacobianAt's link frames, sized once
};

// Limits and tuning of one resolved-rate step.
struct RateLimits {
  Eigen::VectorXd q_min, q_max, qd_max, qdd_max;
};
struct RateTuning {
  double singular_value_threshold{0.05};
  double max_damping{0.05};
  double null_space_gain_1_s{0.5};
};
struct RateResult {
  Eigen::VectorXd qd;              // joint rates to hold over dt
  double scale{1.0};               // ≤ 1: the twist was slowed to respect a limit
  bool near_singular{false};       // σ_min of J below the threshold: the solve was damped
  double min_singular_value{0.0};  // of J (ResolvedRate; RateSolver::MinSingularValue)
};
// Joint rates that produce the tool twist V_B (base frame, [v; ω] of the tool origin) as well as
// the limits allow, from joints q moving at qd_prev, for a step of dt_s.
RateResult ResolvedRate(const Jacobian& J, const Vec6& V_B, const Eigen::VectorXd& q,
                        const Eigen::VectorXd& qd_prev, double dt_s, const RateLimits& limits,
                        const RateTuning& tuning);

// ResolvedRate with its working storage kept for an arm of `dof` joints, so that a control tick
// allocates nothing. Damped least squares through the 6×6 normal matrix (an LDLT of J Jᵀ + λ² I);
// whether σ_min is below the threshold from a Cholesky factorisation of J Jᵀ − ε² I, σ_min from
// the normal matrix's eigenvalues only where the damping needs it or a caller asks: no SVD.
class RateSolver {
 public:
  explicit RateSolver(int dof);
  // ResolvedRate(J, V_B, q, qd_prev, dt_s, limits, tuning) into `out` (out.qd sized once).
  void Solve(const Jacobian& J, const Vec6& V_B, const Eigen::VectorXd& q,
             const Eigen::VectorXd& qd_prev, double dt_s, const RateLimits& limits,
             const RateTuning& tuning, RateResult& out);
  // σ_min of the last solve's J (1 before any), computed on first ask.
  double MinSingularValue() const;

 private:
  // At most 6×6 (the smaller side of J), on the stack.
  using Normal = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using Small = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  Normal G_, shifted_;  // J Jᵀ (or Jᵀ J), and it shifted by −ε² or damped by +λ²
  mutable Eigen::SelfAdjointEigenSolver<Normal> eigen_;
  Eigen::LLT<Normal> llt_;
  Eigen::LDLT<Normal> ldlt_;
  bool solved_{false};
  mutable bool sigma_known_{false};
  mutable double sigma_{1.0};
  Vec6 task_;
  Small y_;
  Eigen::VectorXd qd_, pull_, lo_, hi_, target_;
};

// Rotation vector taking R_from to R_to, in the frame both are expressed in:
// R_to = exp([e]×) R_from.
Vec3 RotationError(const Mat3& R_to, const Mat3& R_from);

}  // namespace zerog
