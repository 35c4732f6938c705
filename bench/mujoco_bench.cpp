// The MuJoCo yardstick: `build/bench/zerog_mujoco_bench [SCENE]` (built only where CMake finds
// MuJoCo, e.g. Debian's libmujoco-dev). In one process it runs zerog's whole capture trial
// (default capture_tumble, emulated, no files) and then steps MuJoCo for the same number of
// steps of the same dt on a model of the same scene, built in memory as MJCF:
//   - the drone: the fuselage on a free joint, the inner ring on servo 1 (hinge about the
//     fuselage's y), the cage on servo 2 (hinge about the ring's x), with zerog's mass split
//     (all three centres at the cage centre) and its rotors' hover thrust applied to the
//     fuselage; the servos as position actuators; the cage sphere, the fixture's bar segments
//     and stem as contact geoms;
//   - the arm: every link of the URDF chain with its joint origin and axis and its collision
//     primitives, the seven joints position-actuated, the palm and two sliding fingers of two
//     pad boxes each;
//   - the state of zerog's trial at the moment the capture holds the target (joints, opening,
//     drone pose and servo angles), so MuJoCo steps a held grasp: pads pressed on the bar.
// MuJoCo's contact is its own (soft constraints, pyramidal friction, Newton solver), so the two
// steps do the same work, not the same arithmetic. Reported: steps/s of each, best of three,
// and zerog's step time over MuJoCo's.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "sim/trial.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using zerog::Vec3;

std::string V(const Vec3& v) {
  std::ostringstream o;
  o.precision(17);
  o << v.x() << ' ' << v.y() << ' ' << v.z();
  return o.str();
}
std::string Q(const zerog::Quat& q) {
  std::ostringstream o;
  o.precision(17);
  o << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return o.str();
}

// contype/conaffinity: the drone's geoms touch the arm's and the floor, never each other; the
// arm's never each other (zerog's groups).
constexpr const char* kDroneGeom = R"( contype="2" conaffinity="1")";
constexpr const char* kArmGeom = R"( contype="1" conaffinity="2")";

std::string Geom(const zerog::ContactWorld::ShapeInfo& s, const char* cls) {
  using K = zerog::ContactWorld::ShapeInfo::Kind;
  std::ostringstream o;
  o.precision(17);
  const Vec3 p = s.X_body_shape.translation();
  const zerog::Quat q(s.X_body_shape.linear());
  o << "<geom pos=\"" << V(p) << "\" quat=\"" << Q(q) << "\"" << cls;
  switch (s.kind) {
    case K::kSphere:
      o << " type=\"sphere\" size=\"" << s.size.x() << "\"";
      break;
    case K::kBox:
      o << " type=\"box\" size=\"" << V(s.size) << "\"";
      break;
    case K::kCapsule:
      o << " type=\"capsule\" size=\"" << s.size.x() << ' ' << 0.5 * s.size.y() << "\"";
      break;
    case K::kCylinder:
      o << " type=\"cylinder\" size=\"" << s.size.x() << ' ' << 0.5 * s.size.y() << "\"";
      break;
    case K::kConvex:  // the yardstick's model is the shipped arm: primitives only
      throw std::runtime_error("the MuJoCo yardstick models primitive shapes only");
  }
  o << "/>\n";
  return o.str();
}

struct Held {
  std::string xml;
  int steps{0};
  double zerog_s{0.0};  // the whole trial
  int held_steps{0};    // from the capture to the end
  double zerog_held_s{0.0};
  zerog::Mat3 R_WC;  // zerog's cage attitude and tool position at the capture, to check the model
  Vec3 p_WT;
};

// zerog's trial to its end, timed; the MJCF of its scene in the state at the first held step.
Held RunZerogAndModel(const zerog::SceneSpec& scene) {
  Held h;
  zerog::Trial trial(scene);
  std::string xml;
  const auto t0 = Clock::now();
  double paused_s = 0.0;
  Clock::time_point held0;
  std::int64_t held_from = 0;
  while (trial.Step()) {
    if (xml.empty() && trial.actors().captured_s()) {
      const auto p0 = Clock::now();  // the model is written outside the timed steps
      const zerog::ArmRig& arm = *trial.contacts().arm();
      const auto shapes = trial.contacts().world().Shapes();
      const zerog::DroneState s = trial.state();
      const zerog::MassSplit m = trial.drone().mass_split();
      auto shapes_of = [&](int body, const char* cls) {
        std::string g;
        for (const auto& x : shapes) {
          if (x.body == body) g += Geom(x, cls);
        }
        return g;
      };
      std::ostringstream o;
      o.precision(17);
      o << "<mujoco model=\"zerog_capture\">\n<option timestep=\"" << scene.physics.dt_s
        << "\" gravity=\"0 0 " << -scene.physics.gravity_m_s2 << "\"/>\n<worldbody>\n"
        << "<geom type=\"plane\" size=\"5 5 0.1\"" << kArmGeom << "/>\n";
      // The drone.
      o << "<body name=\"fuselage\" pos=\"" << V(s.p_W) << "\" quat=\"" << Q(zerog::Quat(s.R_WB))
        << "\">\n<freejoint/>\n<inertial pos=\"0 0 0\" mass=\"" << m.base_mass_kg
        << "\" diaginertia=\"" << V(m.base_inertia_kg_m2) << "\"/>\n"
        << "<body name=\"inner_ring\">\n<joint name=\"servo1\" type=\"hinge\" axis=\"0 1 0\"/>\n"
        << "<inertial pos=\"0 0 0\" mass=\"" << m.inner_mass_kg << "\" diaginertia=\""
        << V(m.inner_inertia_kg_m2) << "\"/>\n"
        << "<body name=\"cage\">\n<joint name=\"servo2\" type=\"hinge\" axis=\"1 0 0\"/>\n"
        << "<inertial pos=\"0 0 0\" mass=\"" << m.cage_mass_kg << "\" diaginertia=\""
        << V(m.cage_inertia_kg_m2) << "\"/>\n"
        << shapes_of(zerog::CageContacts::kCage, kDroneGeom)
        << shapes_of(zerog::CageContacts::kFixture, kDroneGeom) << "</body>\n</body>\n</body>\n";
      // The arm: the chain's segments as nested bodies (the KDL segment's tip frame at q = 0 is
      // the URDF joint origin; the joint axis is given in the parent frame there).
      const zerog::ArmModel& model = arm.kinematics().model();
      const auto& base = arm.body_poses().front().X_W;
      o << "<body name=\"arm_base\" pos=\"" << V(base.translation()) << "\" quat=\""
        << Q(zerog::Quat(base.linear())) << "\">\n"
        << shapes_of(zerog::ArmRig::kBase, kArmGeom);
      const unsigned n = model.chain.getNrOfSegments();
      int j = 0;
      for (unsigned i = 0; i < n; ++i) {
        const KDL::Segment& seg = model.chain.getSegment(i);
        const KDL::Frame F = seg.getFrameToTip();
        const Vec3 p(F.p.x(), F.p.y(), F.p.z());
        zerog::Mat3 R;
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) R(r, c) = F.M(r, c);
        }
        o << "<body name=\"" << model.link_names[i] << "\" pos=\"" << V(p) << "\" quat=\""
          << Q(zerog::Quat(R)) << "\">\n";
        if (seg.getJoint().getType() != KDL::Joint::Fixed) {
          const KDL::Vector a = F.M.Inverse(seg.getJoint().JointAxis());
          o << "<joint name=\"j" << j << "\" type=\"hinge\" axis=\"" << V(Vec3(a.x(), a.y(), a.z()))
            << "\"/>\n";
          ++j;
        }
        // Nominal link masses (zerog's arm is kinematic): 1 kg, the inertia of a 10 cm sphere.
        o << "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.004 0.004 0.004\"/>\n"
          << shapes_of(zerog::ArmRig::kFirstLink + static_cast<int>(i), kArmGeom);
        if (i + 1 == n) {
          // The fingers slide along the tool's y, each with its pad boxes.
          for (int k = 0; k < 2; ++k) {
            const Vec3 c = arm.gripper().FingerCentre_T(k);
            o << "<body name=\"finger" << k << "\" pos=\"" << V(c) << "\">\n"
              << "<joint name=\"f" << k << "\" type=\"slide\" axis=\"0 1 0\"/>\n"
              << "<inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n"
              << shapes_of(arm.finger_body(k), kArmGeom) << "</body>\n";
          }
        }
      }
      for (unsigned i = 0; i < n; ++i) o << "</body>\n";
      o << "</body>\n</worldbody>\n<actuator>\n"
        << "<position joint=\"servo1\" kp=\"2\"/>\n<position joint=\"servo2\" kp=\"2\"/>\n";
      for (int k = 0; k < j; ++k) o << "<position joint=\"j" << k << "\" kp=\"2000\"/>\n";
      for (int k = 0; k < 2; ++k) o << "<position joint=\"f" << k << "\" kp=\"400\"/>\n";
      o << "</actuator>\n</mujoco>\n";
      xml = o.str();
      // The held state: joints and servo angles as the trial has them (qpos0 is the model's
      // pose, so the hinge angles of the arm and the servos are set in RunMujoco).
      std::ostringstream state;
      state.precision(17);
      state << s.alpha_rad << ' ' << s.beta_rad;
      for (int k = 0; k < arm.q().size(); ++k) state << ' ' << arm.q()[k];
      h.xml = xml + "<!-- state " + state.str() + " -->";
      h.R_WC = s.R_WC();
      h.p_WT = arm.X_WT().translation();
      held_from = trial.steps();
      held0 = Clock::now();
      paused_s = std::chrono::duration<double>(held0 - p0).count();
    }
  }
  const auto t1 = Clock::now();
  h.zerog_s = std::chrono::duration<double>(t1 - t0).count() - paused_s;
  h.steps = static_cast<int>(trial.steps());
  h.held_steps = static_cast<int>(trial.steps() - held_from);
  h.zerog_held_s = std::chrono::duration<double>(t1 - held0).count();
  if (xml.empty()) throw std::runtime_error("the trial never held the target");
  return h;
}

// MuJoCo from the model's XML (through its in-memory file system), the held state set, stepped
// `steps` times; seconds of stepping and the mean number of contacts.
double RunMujoco(const Held& h, int steps, double thrust_N, double* contacts, double* model_err) {
  const std::string& text = h.xml;
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "capture.xml";
  const auto end = text.find("<!-- state ");
  const std::string xml = text.substr(0, end);
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("mujoco: no room in the file system");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("mujoco: ") + error);
  mjData* d = mj_makeData(m);
  // The held state: servo angles (qpos 7, 8 after the free joint's 7), arm joints (9..15), the
  // fingers where the model put them; the actuators hold all of it.
  std::istringstream state(text.substr(end + 11));
  for (int k = 7; k < m->nq - 2; ++k) state >> d->qpos[k];
  for (int a = 0; a < m->nu; ++a) {
    const int jnt = m->actuator_trnid[2 * a];
    d->ctrl[a] = d->qpos[m->jnt_qposadr[jnt]];
  }
  d->ctrl[m->nu - 2] = -0.002;  // the fingers pressed 2 mm into the bar
  d->ctrl[m->nu - 1] = 0.002;
  const int fuselage = mj_name2id(m, mjOBJ_BODY, "fuselage");
  d->xfrc_applied[6 * fuselage + 2] = thrust_N;  // the rotors' hover thrust
  mj_forward(m, d);
  // The model against zerog's state: the cage's attitude and the tool's position.
  const int cage = mj_name2id(m, mjOBJ_BODY, "cage");
  const int tool = m->nbody - 3;  // the last link; the two fingers follow it
  double err = 0.0;
  for (int r = 0; r < 3; ++r) {
    err = std::max(err, std::abs(d->xpos[3 * tool + r] - h.p_WT[r]));
    for (int c = 0; c < 3; ++c)
      err = std::max(err, std::abs(d->xmat[9 * cage + 3 * r + c] - h.R_WC(r, c)));
  }
  *model_err = err;
  long ncon = 0;
  const auto t0 = Clock::now();
  for (int k = 0; k < steps; ++k) {
    mj_step(m, d);
    ncon += d->ncon;
  }
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  *contacts = static_cast<double>(ncon) / steps;
  mj_deleteData(d);
  mj_deleteModel(m);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string name = argc > 1 ? argv[1] : "capture_tumble";
  const zerog::SceneSpec scene =
      zerog::LoadScene(std::string(ZEROG_SOURCE_DIR) + "/scenes/" + name + ".yaml");
  Held best;
  best.zerog_s = 1e300;
  for (int r = 0; r < 3; ++r) {
    Held h = RunZerogAndModel(scene);
    if (h.zerog_s < best.zerog_s) best = h;
  }
  const double thrust = scene.drone.airframe.mass_kg * scene.physics.gravity_m_s2;
  double mujoco = 1e300, contacts = 0.0, model_err = 0.0;
  for (int r = 0; r < 3; ++r) {
    mujoco = std::min(mujoco, RunMujoco(best, best.steps, thrust, &contacts, &model_err));
  }
  if (model_err > 1e-9) {
    std::fprintf(stderr, "the MuJoCo model departs from zerog's state by %g\n", model_err);
    return 1;
  }
  // Ratios of time per step: below 1, zerog's step is the faster.
  const double mujoco_step = mujoco / best.steps;
  std::printf("%-16s %8s %14s %14s %14s %8s %12s %12s\n", "scene", "steps", "zerog steps/s",
              "held steps/s", "mujoco steps/s", "mj con", "zerog/mj", "held/mj");
  std::printf("%-16s %8d %14.0f %14.0f %14.0f %8.1f %12.2f %12.2f\n", name.c_str(), best.steps,
              best.steps / best.zerog_s, best.held_steps / best.zerog_held_s, 1.0 / mujoco_step,
              contacts, best.zerog_s / best.steps / mujoco_step,
              best.zerog_held_s / best.held_steps / mujoco_step);
  return 0;
}
