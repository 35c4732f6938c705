#include "sim/contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "arm/mesh_geometry.hpp"
#include "core/mobility.hpp"
#include "mesh_files.hpp"
#include "sim/run.hpp"
#include "test_util.hpp"

namespace zerog {
namespace {

TEST(Contact, SphereSphereGivesDepthNormalAndPoint) {
  ContactWorld w;
  w.AddSphere(0, 0.18);
  w.AddSphere(1, 0.03);
  w.SetBodyPose(0, Vec3(0, 0, 1), Quat::Identity());
  w.SetBodyPose(1, Vec3(0.20, 0, 1), Quat::Identity());  // 1 cm overlap along +x
  const auto& c = w.Collide();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].body_a, 0);
  EXPECT_EQ(c[0].body_b, 1);
  EXPECT_NEAR(c[0].depth_m, 0.01, 1e-9);
  EXPECT_LT((c[0].normal_W - Vec3::UnitX()).norm(), 1e-9);  // from the cage into the probe
  EXPECT_NEAR(c[0].point_W.x(), 0.175, 0.006);              // inside the overlap lens
  // Apart: no contact, and the distance query gives the gap.
  w.SetBodyPose(1, Vec3(0.25, 0, 1), Quat::Identity());
  EXPECT_TRUE(w.Collide().empty());
  EXPECT_NEAR(w.Distance(0, 1), 0.04, 1e-9);
}

TEST(Contact, NormalIsOrientedByBodyWhateverTheInsertionOrder) {
  ContactWorld w;
  w.AddSphere(1, 0.03);  // probe registered first
  w.AddSphere(0, 0.18);
  w.SetBodyPose(0, Vec3::Zero(), Quat::Identity());
  w.SetBodyPose(1, Vec3(0, 0.2, 0), Quat::Identity());
  const auto& c = w.Collide();
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].body_a, 0);
  EXPECT_GT(c[0].normal_W.y(), 0.999);
}

TEST(Contact, SphereOnBox) {
  ContactWorld w;
  w.AddBox(0, Vec3(0.1, 0.1, 0.1));
  w.AddSphere(1, 0.1);
  w.SetBodyPose(0, Vec3::Zero(), Quat::Identity());
  w.SetBodyPose(1, Vec3(0, 0, 0.15), Quat::Identity());
  const auto& c = w.Collide();
  ASSERT_FALSE(c.empty());
  // GJK/EPA through libccd: converged to well under a millimetre.
  EXPECT_NEAR(c[0].depth_m, 0.05, 1e-4);
  EXPECT_GT(c[0].normal_W.z(), 0.999);
}

// A link's mesh stands in by its convex hull (arm/mesh_geometry.hpp): a cylinder of N = 64 flat
// sides, read from an STL file, against the cylinder primitive it approximates, each pressed by
// the same probes. The polygon's vertices lie on the circle, its flats inside it by at most the
// sagitta s = r (1 − cos(π/N)) = 60 µm: a depth may differ by s (plus GJK/EPA's convergence,
// well under a micrometre at these sizes, and the hull's rounding, 1e-6 of the extent), and a
// normal on the curved side by the angle between the flat's normal and the radius through the
// contact, at most π/N. On the flat caps, both are the same plane: only EPA's convergence.
// Measured: depth differences 60.2 µm mid-side (the sagitta itself), 37.8 µm a quarter side off a
// vertex, 0.5 µm on a vertex, 1.5 nm on the cap; normals 0.024 rad off-side (π/N = 0.049).
TEST(Contact, MeshedCylinderHullMatchesTheCylinderPrimitive) {
  constexpr double r = 0.05, l = 0.20;
  constexpr int n = 64;
  const double sagitta = r * (1.0 - std::cos(std::numbers::pi / n));
  const double depth_tol = sagitta + 1e-6 + 1e-6 * l;
  const double normal_tol = std::numbers::pi / n;
  test::ScratchDir dir("contact_hull");
  test::WriteStl(dir.path() / "cylinder.stl", test::CylinderMesh(r, l, n));
  const auto g = LoadMeshGeometry(dir.path() / "cylinder.stl", Vec3::Ones());

  // The cylinder lies along a tilted axis, off the origin, so no result leans on the frame.
  const Vec3 p_W(0.3, -0.2, 1.0);
  const Quat q_W(Eigen::AngleAxisd(0.4, Vec3(1, 2, 0.5).normalized()));
  struct Probe {
    const char* what;
    bool sphere;
    Vec3 p_C;     // probe centre in the cylinder's frame C
    double size;  // sphere radius, or cube half side
  };
  const double d = 0.005;                           // 5 mm into the primitive
  const double kSide = 2.0 * std::numbers::pi / n;  // the angle a polygon side spans
  // A 3 cm sphere's centre beside the curved side, at angle a about the axis and height z.
  auto side = [&](double a, double z) {
    return Vec3((r + 0.03 - d) * std::cos(a), (r + 0.03 - d) * std::sin(a), z);
  };
  const Probe probes[] = {
      // Mid-way between two polygon vertices: where the flat is deepest inside (depths differ by
      // the sagitta; the flat's normal is the radius there).
      {"sphere mid-side", true, side(3.5 * kSide, 0.0), 0.03},
      // A quarter of a side from a vertex: both the depth and the normal differ.
      {"sphere off-side", true, side(3.25 * kSide, -0.03), 0.03},
      // On a vertex direction: the flats meet the circle there.
      {"sphere on a vertex", true, side(0.0, 0.02), 0.03},
      {"box on the cap", false, Vec3(0.01, -0.02, 0.5 * l + 0.02 - d), 0.02},
  };
  for (const Probe& pr : probes) {
    SCOPED_TRACE(pr.what);
    ContactPoint c[2];
    for (int hull = 0; hull < 2; ++hull) {
      ContactWorld w;
      if (hull) {
        w.AddConvex(0, g->hull.vertices_M, g->hull.face_count, g->hull.faces);
      } else {
        w.AddCylinder(0, r, l);
      }
      if (pr.sphere) {
        w.AddSphere(1, pr.size);
      } else {
        w.AddBox(1, Vec3::Constant(pr.size));
      }
      w.SetBodyPose(0, p_W, q_W);
      w.SetBodyPose(1, p_W + q_W * pr.p_C, q_W);
      const auto& contacts = w.Collide();
      ASSERT_EQ(contacts.size(), 1u);
      c[hull] = contacts[0];
    }
    EXPECT_GT(c[0].depth_m, 0.9 * d);
    EXPECT_NEAR(c[1].depth_m, c[0].depth_m, depth_tol);
    const double angle = std::acos(std::min(1.0, c[0].normal_W.dot(c[1].normal_W)));
    EXPECT_LE(angle, pr.sphere ? normal_tol : 1e-3)
        << c[0].normal_W.transpose() << " vs " << c[1].normal_W.transpose();
  }
}

TEST(ContactLaw, SpringDampingAndFriction) {
  ContactSpec k;
  k.stiffness_N_m = 1e4;
  k.damping_Ns_m = 10;
  k.friction = 0.5;
  ContactPoint c;
  c.normal_W = Vec3::UnitX();
  c.depth_m = 0.002;  // beyond the damping ramp
  // At rest: the spring alone.
  EXPECT_NEAR(ContactLaw(k, c, Vec3::Zero(), Vec3::Zero()).normal_N, 20.0, 1e-12);
  // b approaching a at 0.1 m/s: spring plus damping.
  EXPECT_NEAR(ContactLaw(k, c, Vec3::Zero(), Vec3(-0.1, 0, 0)).normal_N, 21.0, 1e-12);
  // Separating fast: the damping would pull; the law never does.
  EXPECT_EQ(ContactLaw(k, c, Vec3::Zero(), Vec3(5.0, 0, 0)).normal_N, 0.0);
  // Sliding along +y: friction on b along −y, at most μ F_n.
  const ContactForce f = ContactLaw(k, c, Vec3::Zero(), Vec3(0, 0.5, 0));
  EXPECT_LT(f.force_on_b_W.y(), 0.0);
  EXPECT_NEAR(std::abs(f.force_on_b_W.y()), 0.5 * 20.0, 1e-9);  // tanh(500) = 1
  // At touch-down the force starts from zero: no step in the damping term.
  c.depth_m = 0.0;
  EXPECT_EQ(ContactLaw(k, c, Vec3::Zero(), Vec3(-1.0, 0, 0)).normal_N, 0.0);
}

// The implicit dampers: the velocity the law is given is the one the damping force it then
// produces leaves at the end of the step (self-consistent to round-off), whatever the body's
// mobility; a body too light for the explicit damper (dt c / m = 4: each step would reverse
// and double the velocity) comes to rest monotonically; and a heavy body sees the explicit law.
TEST(ContactLaw, ImplicitDampingIsConsistentStableAndExplicitForHeavyBodies) {
  ContactSpec k;
  k.stiffness_N_m = 1e-9;  // the damper alone (the spring is explicit and not at issue here)
  k.damping_Ns_m = 20.0;
  k.friction = 0.5;
  ContactPoint c;
  c.normal_W = Vec3(1, 2, 2).normalized();
  c.depth_m = 0.002;  // beyond the ramp: the full damping
  const double dt = 1e-3;
  const Vec3 r(0.2, -0.05, 0.1);  // contact point from the body's centre
  Mobility light;
  light.inv_mass_1_kg = 1.0 / 0.005;
  light.inv_inertia_W = Vec3(1.0 / 2e-4, 1.0 / 3e-4, 1.0 / 4e-4).asDiagonal();
  const Mat3 P = light.AtPoint(r);
  const Vec3 v_rel(-0.02, 0.01, -0.03);  // b (kinematic) against a (the body)
  for (const FrictionModel model : {FrictionModel::kAnchored, FrictionModel::kRegularized}) {
    k.friction_model = model;
    const Vec3 v_d = ImplicitDampingVelocity(k, c, v_rel, P, dt);
    // Force on b from the law with v_d (friction: the anchored model's damper, on the anchors'
    // tangential velocity; its spring at zero separation). The body takes −f.
    const Vec3 n = c.normal_W;
    Vec3 f_b = k.damping_Ns_m * std::max(0.0, -v_d.dot(n)) * n;
    if (model == FrictionModel::kAnchored) f_b -= k.damping_Ns_m * (v_d - v_d.dot(n) * n);
    const Vec3 v_end = v_rel + dt * P * f_b;  // b's velocity relative to a after the step
    if (model == FrictionModel::kAnchored) {
      EXPECT_LT((v_end - v_d).norm(), 1e-12);
    } else {
      EXPECT_NEAR(v_end.dot(n), v_d.dot(n), 1e-12);  // the normal damper only
      EXPECT_LT(((v_d - v_rel) - (v_d - v_rel).dot(n) * n).norm(), 1e-15);
    }
  }
  // A 5 g point body pushed by a kinematic wall: explicit damping overshoots, implicit decays.
  Mobility point;
  point.inv_mass_1_kg = 1.0 / 0.005;
  k.friction_model = FrictionModel::kAnchored;
  c.normal_W = Vec3::UnitX();
  double v_explicit = -0.1, v_implicit = -0.1;  // relative normal velocity, approaching
  for (int i = 0; i < 10; ++i) {
    v_explicit += dt * point.inv_mass_1_kg * k.damping_Ns_m * std::max(0.0, -v_explicit);
    const Vec3 v_d = ImplicitDampingVelocity(k, c, Vec3(v_implicit, 0, 0), point.AtPoint(r), dt);
    const double v_next =
        v_implicit + dt * point.inv_mass_1_kg * k.damping_Ns_m * std::max(0.0, -v_d.x());
    EXPECT_LE(v_next, 0.0);  // never thrown back
    EXPECT_GT(v_next, v_implicit);
    v_implicit = v_next;
  }
  EXPECT_GT(v_explicit, 0.1);  // the explicit step threw it back faster than it came
  // A body 10⁶ times heavier: the explicit law to 1e-5 relative.
  Mobility heavy;
  heavy.inv_mass_1_kg = 1.0 / 5e3;
  heavy.inv_inertia_W = light.inv_inertia_W * 1e-6;
  EXPECT_LT((ImplicitDampingVelocity(k, c, v_rel, heavy.AtPoint(r), dt) - v_rel).norm(),
            1e-5 * v_rel.norm());
}

TEST(ContactLaw, OneDimensionalImpactMatchesTheRestitutionFormula) {
  // A 0.9 kg body hits a fixed wall at 0.1 m/s. With the damping ramp negligible the law is a
  // Kelvin–Voigt contact, e = exp(−ζπ/√(1 − ζ²)), ζ = c / (2√(k m)); the force clamp at
  // F ≥ 0 ends the contact slightly early (a fraction c v / k of the penetration), which raises
  // e by under 1 % for ζ = 0.033: 2 % bounds integration and clamp together.
  ContactSpec k;
  k.stiffness_N_m = 1e3;
  k.damping_Ns_m = 2.0;
  k.damping_ramp_m = 1e-9;
  const double m = 0.9, dt = 1e-6;
  double x = 0.0, v = -0.1;  // x < 0 is penetration into the wall at 0
  while (x <= 0.0 || v < 0.0) {
    ContactPoint c;
    c.normal_W = Vec3::UnitX();
    c.depth_m = std::max(0.0, -x);
    const double f = c.depth_m > 0 ? ContactLaw(k, c, Vec3::Zero(), Vec3(v, 0, 0)).normal_N : 0;
    v += f / m * dt;
    x += v * dt;
    if (x > 0.0 && v > 0.0) break;
  }
  const double zeta = 2.0 / (2.0 * std::sqrt(1e3 * m));
  const double e = std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(v / 0.1, e, 0.02 * e);
}

class ProbeScenes : public ::testing::Test {
 protected:
  static Json Both(const std::string& scene, const std::vector<std::string>& sets = {}) {
    return RunScene(LoadScene(test::ScenePath(scene), sets), RunMode::kBoth).summary;
  }
};

TEST_F(ProbeScenes, IdealBodyTakesTheContactImpulse) {
  const Json s = Both("probe_impact.yaml");
  const Json& f = s["fidelity"];
  const Json& free = f["free_reference"];
  // Momentum balance of both free bodies, the contact twin (the headline figures) and the free
  // reference: m Δv = ∫F dt (to the averaging windows' noise, 1 %).
  for (const Json* x : {&f, &free}) {
    EXPECT_NEAR(0.9 * (*x)["delta_v_ideal_m_s"].get<double>(),
                (*x)["impulse_ideal_Ns"].get<double>(),
                0.01 * (*x)["impulse_ideal_Ns"].get<double>());
  }
  // A central strike does not spin the free reference. The contact twin is struck where the
  // emulated cage was, off centre by its tracking (1–2 mm): a spin-up, but below 1°/s, the
  // floor under which the spin-up is not judged (sim/comparison.cpp).
  EXPECT_LT(free["delta_w_ideal_deg_s"].get<double>(), 1e-6);
  EXPECT_GT(f["delta_w_ideal_deg_s"].get<double>(), 1e-3);
  EXPECT_LT(f["delta_w_ideal_deg_s"].get<double>(), 1.0);
  EXPECT_TRUE(f["delta_w_err_rel"].is_null());
  EXPECT_EQ(f["outcomes_agree"], true);
}

TEST_F(ProbeScenes, EmulatedImpactIsCloseAndPassivityControlRemovesTheCreatedEnergy) {
  const std::vector<std::string> stiff = {"contact.stiffness_N_m=1e4"};
  std::vector<std::string> pc = stiff;
  pc.push_back("emulation.passivity_control=true");
  const Json off = Both("probe_impact.yaml", stiff);
  const Json on = Both("probe_impact.yaml", pc);
  const Json& a = off["fidelity"];
  const Json& b = on["fidelity"];
  // Measured 2.5 % / 0.8 % with the state estimator in the loop (docs/validation.md); 5 % / 3 %
  // leave room for retuning, not for a broken loop (the 8 Hz differenced mocap gave 5.3 %).
  EXPECT_LT(a["delta_v_err_rel"].get<double>(), 0.05);
  EXPECT_LT(a["impulse_err_rel"].get<double>(), 0.03);
  // Restitution within the fidelity target's 0.03 of the ideal (measured 0.002; 0.057 with the
  // differenced mocap).
  const double ei = a["restitution_ideal"].get<double>();
  EXPECT_LT(std::abs(a["restitution_emulated"].get<double>() - ei), 0.03);
  // Without the controller the emulated impact creates energy (the rebound is pushed by the
  // sensor's delay); with it the observer's excess is dissipated. It dissipates it from the
  // virtual body's whole motion, so the rebound comes out damped (restitution below the ideal:
  // measured 0.026 below): passivity is a guarantee, not an accuracy lever.
  EXPECT_GT(a["energy_injected_J"].get<double>(), 0.0);
  EXPECT_LT(std::abs(b["energy_injected_J"].get<double>()),
            0.1 * a["energy_injected_J"].get<double>());
  EXPECT_LT(b["restitution_emulated"].get<double>(), ei);
}

TEST_F(ProbeScenes, OffCentreStrikeSpinsTheCageUp) {
  const Json s = Both("probe_offset.yaml");
  EXPECT_GT(s["fidelity"]["delta_w_ideal_deg_s"].get<double>(), 1.0);
  EXPECT_GT(s["fidelity"]["delta_w_emulated_deg_s"].get<double>(), 1.0);
}

}  // namespace
}  // namespace zerog
