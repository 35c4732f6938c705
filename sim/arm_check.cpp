#include "sim/arm_check.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>

#include "core/random.hpp"
#include "robot/free_body.hpp"
#include "sim/arm_rig.hpp"
#include "sim/contact.hpp"

namespace zerog {

namespace {

// printf into a std::string.
std::string Format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

// When the scene releases the target (its first `mode: emulate` entry); 0 without one.
double ReleaseTime(const SceneSpec& scene) {
  for (const ScriptEntry& e : scene.script) {
    if (e.mode == FlightMode::kEmulate) return e.t_s;
  }
  return 0.0;
}

// The fixture as the arm's observer would see it without noise, from the target's free state.
FixtureEstimate FixtureOf(const FreeBodyState& x, const Eigen::Isometry3d& X_CF) {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = x.q_WC.toRotationMatrix();
  X_WC.translation() = x.p_W;
  const Eigen::Isometry3d X_WF = X_WC * X_CF;
  FixtureEstimate f;
  f.valid = true;
  f.p_W = X_WF.translation();
  f.R_WF = X_WF.linear();
  f.w_W = x.q_WC * x.w_C;
  f.v_W = x.v_W + f.w_W.cross(f.p_W - x.p_W);
  return f;
}

Vec3 RpyDeg(const Mat3& R) {
  const Euler e = EulerFromRotation(R);
  return Vec3(RadToDeg(e.roll_rad), RadToDeg(e.pitch_rad), RadToDeg(e.yaw_rad));
}

}  // namespace

ArmCheck CheckArm(const SceneSpec& scene) {
  if (!scene.arm.enabled) {
    throw std::runtime_error(scene.name + ": the scene has no arm (arm.enabled is false)");
  }
  ContactWorld world;
  const ArmRig rig(scene, world);
  const ArmKinematics& kin = rig.kinematics();
  const ArmModel& m = kin.model();
  const CaptureLawContext& law = rig.law_context();
  const Eigen::Isometry3d& X_WB = rig.X_WB();
  const int n = m.dof();
  ArmCheck out;
  std::string& s = out.text;

  s +=
      Format("arm %s (%s): %d joints, base link %s, tool link %s, reach %.3f m from the shoulder\n",
             m.name.c_str(), scene.arm.urdf.empty() ? "shipped" : scene.arm.urdf.c_str(), n,
             scene.arm.base_link.empty() ? "(the URDF's root)" : scene.arm.base_link.c_str(),
             m.link_names.empty() ? "-" : m.link_names.back().c_str(), m.reach_m);
  const Vec3 base_rpy = RpyDeg(X_WB.linear());
  s += Format("base at [%.3f, %.3f, %.3f] m, roll/pitch/yaw [%.1f, %.1f, %.1f] deg (world)\n",
              X_WB.translation().x(), X_WB.translation().y(), X_WB.translation().z(), base_rpy.x(),
              base_rpy.y(), base_rpy.z());

  // The chain, joint by joint, with the scene's initial pose against the limits.
  s += "\nchain (base to tool), initial pose against the limits:\n";
  s += "  joint                 link                  axis (parent)          min deg   max deg  "
       "rate deg/s  initial deg\n";
  int j = 0;
  for (unsigned i = 0; i < m.chain.getNrOfSegments(); ++i) {
    const KDL::Segment& seg = m.chain.getSegment(i);
    const KDL::Joint& joint = seg.getJoint();
    if (joint.getType() == KDL::Joint::Fixed || joint.getType() == KDL::Joint::None) {
      s += Format("  %-21s %-21s fixed\n", joint.getName().c_str(), seg.getName().c_str());
      continue;
    }
    const KDL::Vector a = joint.JointAxis();
    const double lo = RadToDeg(m.q_min_rad[j]), hi = RadToDeg(m.q_max_rad[j]);
    const double q0 = scene.arm.initial_joints_deg[static_cast<std::size_t>(j)];
    const bool outside = q0 < lo - 1e-9 || q0 > hi + 1e-9;
    s += Format("  %-21s %-21s [%5.2f, %5.2f, %5.2f]    %8.1f  %8.1f  %10.1f  %11.2f%s\n",
                joint.getName().c_str(), seg.getName().c_str(), a.x(), a.y(), a.z(), lo, hi,
                RadToDeg(m.qd_max_rad_s[j]), q0, outside ? "  OUTSIDE" : "");
    if (outside) {
      out.problems.push_back(
          Format("arm.initial_joints_deg: joint %s at %.2f deg is outside its "
                 "limits [%.1f, %.1f] deg",
                 joint.getName().c_str(), q0, lo, hi));
    }
    ++j;
  }

  s += "\ntool frame (what the planner and the gripper assume): z approaches (out of the palm "
       "toward the fixture),\n  y is the closing direction of the fingers, x lies along the "
       "grasped bar; the palm plate lies in front of the tool\n  link's origin along z, "
       "and the grasp puts the bar's axis " +
       Format("%.3f m", law.grasp_depth_m) +
       " along z from it (palm depth + half the finger length).\n";

  Eigen::VectorXd q0(n);
  for (int i = 0; i < n; ++i) q0[i] = DegToRad(scene.arm.initial_joints_deg[i]);
  const Eigen::Isometry3d X_WT0 = X_WB * kin.Forward(q0);
  const Vec3 tool_rpy = RpyDeg(X_WT0.linear());
  s += Format(
      "\ninitial pose: tool at [%.3f, %.3f, %.3f] m, roll/pitch/yaw [%.1f, %.1f, %.1f] deg "
      "(world)\n",
      X_WT0.translation().x(), X_WT0.translation().y(), X_WT0.translation().z(), tool_rpy.x(),
      tool_rpy.y(), tool_rpy.z());

  // The target's free path over the arm's window, and the stand-off grasp pose along it.
  const double t_release = ReleaseTime(scene);
  const double t0 = std::max(t_release, scene.arm.start_s);
  const double t1 = std::min(scene.duration_s, scene.arm.start_s + scene.arm.timeout_s);
  FreeBody body = FreeBody::FromSpec(scene.target);
  const double dt = 1e-3;
  double t = t_release;
  Rng rng(scene.seed, 0xA53);
  Eigen::VectorXd seed = q0;
  const Eigen::Isometry3d X_BW = X_WB.inverse();
  auto step_to = [&](double until) {
    while (t < until - 0.5 * dt) {
      body.Step(dt);
      t += dt;
    }
  };
  std::vector<Eigen::VectorXd> solutions;
  for (double ts = t0; ts <= t1 + 1e-9; ts += 0.5) {
    step_to(ts);
    const FixtureEstimate f = FixtureOf(body.state(), law.target.X_CF);
    Eigen::Isometry3d X_WG;
    Vec6 V;
    GraspPoseOf(f, law.grasp_depth_m, scene.arm.standoff_m, X_WG, V);
    ArmPathSample p;
    p.t_s = ts;
    p.distance_m = (X_WG.translation() - law.shoulder_W).norm();
    p.in_reach = p.distance_m <= m.reach_m;
    const ArmKinematics::IkResult ik = kin.Inverse(X_BW * X_WG, seed, rng, 10);
    p.ik_ok = ik.ok;
    if (ik.ok) {
      const Jacobian J = kin.JacobianAt(ik.q);
      const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
      p.manipulability = std::sqrt(std::max(0.0, JJt.determinant()));
      p.min_singular_value = Eigen::JacobiSVD<Jacobian>(J).singularValues().tail<1>()(0);
      seed = ik.q;
    }
    solutions.push_back(ik.ok ? ik.q : Eigen::VectorXd());
    out.path.push_back(p);
  }

  s += Format(
      "\ntarget path (free body from the release at %.2f s), the stand-off grasp pose (%.3f m "
      "out) every 0.5 s\nfrom the start of observation (%.2f s) to the arm's timeout or the "
      "scene's end (%.2f s):\n",
      t_release, scene.arm.standoff_m, t0, t1);
  s += "     t s   shoulder distance m   in reach   IK   manipulability   min singular value\n";
  int reach_fail = 0, ik_fail = 0;
  double w_min = INFINITY;
  for (const ArmPathSample& p : out.path) {
    s += Format("  %6.2f   %19.3f   %8s   %3s   %14.4f   %18.4f\n", p.t_s, p.distance_m,
                p.in_reach ? "yes" : "NO", p.ik_ok ? "ok" : "NO", p.manipulability,
                p.min_singular_value);
    reach_fail += !p.in_reach;
    ik_fail += !p.ik_ok;
    if (p.ik_ok) w_min = std::min(w_min, p.min_singular_value);
  }
  if (out.path.empty()) {
    out.problems.push_back(
        Format("the arm's window is empty: arm.start_s %.2f s is after the "
               "end of the scene or its timeout (%.2f s)",
               scene.arm.start_s, t1));
  }
  if (reach_fail > 0) {
    out.problems.push_back(
        Format("the stand-off grasp pose is out of reach at %d of %zu samples "
               "of the target's path",
               reach_fail, out.path.size()));
  }
  if (ik_fail > 0) {
    out.problems.push_back(
        Format("no joint solution within the limits for the stand-off grasp "
               "pose at %d of %zu samples of the target's path",
               ik_fail, out.path.size()));
  }
  if (std::isfinite(w_min) && w_min < scene.arm.singular_value_threshold) {
    out.problems.push_back(
        Format("the arm passes near a singularity along the target's path "
               "(smallest singular value %.4f, arm.singular_value_threshold "
               "%.3f): the resolved-rate step will damp there",
               w_min, scene.arm.singular_value_threshold));
  }

  // A pose facing the target: the first stand-off solution, the one the arm starts from.
  if (!solutions.empty() && solutions.front().size() == n) {
    const Eigen::VectorXd& q = solutions.front();
    std::string line = "arm.initial_joints_deg: [";
    for (int i = 0; i < n; ++i) {
      out.suggested_joints_deg.push_back(RadToDeg(q[i]));
      line += Format("%s%.1f", i ? ", " : "", RadToDeg(q[i]));
    }
    line += "]";
    const double d0 = (X_WT0.translation() - (X_WB * kin.Forward(q)).translation()).norm();
    s += Format(
        "\nsuggested initial pose (the stand-off grasp pose at %.2f s, %.3f m from the "
        "scene's initial tool position):\n  %s\n",
        t0, d0, line.c_str());
  } else {
    s += "\nno suggested initial pose: the stand-off grasp pose has no joint solution when "
         "observation starts\n";
  }

  s += out.problems.empty() ? "\nready: no problem found\n" : "\nproblems:\n";
  for (const std::string& p : out.problems) s += "  - " + p + "\n";
  return out;
}

}  // namespace zerog
