#include "robot/drone.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <sstream>

#include "robot/bullet_eigen.hpp"

namespace zerog {

MassSplit SplitMass(const AirframeSpec& a, std::string* error) {
  MassSplit m{};
  const double ri2 = a.inner_ring_radius_m * a.inner_ring_radius_m;
  const double ro2 = a.outer_ring_radius_m * a.outer_ring_radius_m;
  const double rc2 = a.cage_radius_m * a.cage_radius_m;
  m.inner_mass_kg = a.inner_ring_mass_kg;
  m.inner_inertia_kg_m2 = a.inner_ring_mass_kg * ri2 * Vec3(0.5, 0.5, 1.0);
  m.cage_mass_kg = a.outer_ring_mass_kg + a.cage_mass_kg;
  m.cage_inertia_kg_m2 = a.outer_ring_mass_kg * ro2 * Vec3(0.5, 0.5, 1.0) +
                         (2.0 / 3.0) * a.cage_mass_kg * rc2 * Vec3::Ones();
  m.base_mass_kg = a.mass_kg - m.inner_mass_kg - m.cage_mass_kg;
  const Vec3 J(a.inertia_kg_m2[0], a.inertia_kg_m2[1], a.inertia_kg_m2[2]);
  m.base_inertia_kg_m2 = J - m.inner_inertia_kg_m2 - m.cage_inertia_kg_m2;

  std::ostringstream why;
  const Vec3& Jb = m.base_inertia_kg_m2;
  if (m.base_mass_kg <= 0.0) {
    why << "rings and cage (" << m.inner_mass_kg + m.cage_mass_kg
        << " kg) leave no mass for the fuselage";
  } else if (Jb.minCoeff() <= 0.0 || Jb.x() + Jb.y() < Jb.z() || Jb.y() + Jb.z() < Jb.x() ||
             Jb.x() + Jb.z() < Jb.y()) {
    why << "rings and cage take more inertia than the vehicle has: fuselage would get [" << Jb.x()
        << ", " << Jb.y() << ", " << Jb.z() << "] kg m^2";
  }
  if (error) *error = why.str();
  return m;
}

namespace {
Vec3 CageRate_W(const DroneState& s, const Mat3& R_WI) {
  return s.w_W + s.R_WB * Vec3(0, s.alpha_rate_rad_s, 0) + R_WI * Vec3(s.beta_rate_rad_s, 0, 0);
}
}  // namespace

Vec3 DroneState::w_cage_W() const {
  const Mat3 R_WI = R_WB * RotY(alpha_rad);
  return CageRate_W(*this, R_WI);
}

RingFrames::RingFrames(const DroneState& s)
    : R_WI(s.R_WB * RotY(s.alpha_rad)),
      R_WC(R_WI * RotX(s.beta_rad)),
      w_cage_W(CageRate_W(s, R_WI)) {}

DroneBody::DroneBody(const DroneSpec& spec, btMultiBodyDynamicsWorld* world)
    : spec_(spec), world_(world) {
  std::string why;
  split_ = SplitMass(spec.airframe, &why);
  if (!why.empty()) throw std::invalid_argument("airframe: " + why);
  const AirframeSpec& a = spec.airframe;

  mb_ = std::make_unique<btMultiBody>(2, split_.base_mass_kg, ToBt(split_.base_inertia_kg_m2),
                                      spec.fixed_base, /*canSleep=*/false);
  const btVector3 zero(0, 0, 0);
  // Every pivot and every COM at the common origin (balanced design).
  mb_->setupRevolute(0, split_.inner_mass_kg, ToBt(split_.inner_inertia_kg_m2), -1,
                     btQuaternion::getIdentity(), btVector3(0, 1, 0), zero, zero, true);
  mb_->setupRevolute(1, split_.cage_mass_kg, ToBt(split_.cage_inertia_kg_m2), 0,
                     btQuaternion::getIdentity(), btVector3(1, 0, 0), zero, zero, true);
  mb_->finalizeMultiDof();
  // Bullet's defaults (0.04 linear and angular damping) would bleed momentum from a body that
  // must float freely; the gyroscopic term is what makes an asymmetric body tumble.
  mb_->setLinearDamping(0.0);
  mb_->setAngularDamping(0.0);
  mb_->setUseGyroTerm(true);
  mb_->setHasSelfCollision(false);
  mb_->setCanSleep(false);
  mb_->setMaxCoordinateVelocity(1e3);

  Vec3 p0(0, 0, a.cage_radius_m);
  if (spec.initial_position_m) {
    const auto& p = *spec.initial_position_m;
    p0 = Vec3(p[0], p[1], p[2]);
  }
  mb_->setBasePos(ToBt(p0));
  const Quat q_WB(Eigen::AngleAxisd(DegToRad(spec.initial_yaw_deg), Vec3::UnitZ()));
  mb_->setWorldToBaseRot(ToBt(q_WB.conjugate()));
  world_->addMultiBody(mb_.get());

  // Collision geometry, convex primitives: the fuselage as a box plus four duct cylinders, the
  // cage as its bounding sphere. The inner ring sits inside the cage and gets none.
  auto fuselage = std::make_unique<btCompoundShape>();
  auto hub = std::make_unique<btBoxShape>(btVector3(0.05, 0.04, 0.025));
  auto duct = std::make_unique<btCylinderShapeZ>(
      btVector3(a.duct_radius_m, a.duct_radius_m, 0.5 * a.duct_height_m));
  fuselage->addChildShape(btTransform::getIdentity(), hub.get());
  const RotorSet rotors(spec.rotor, a.arm_length_m);
  for (int i = 0; i < 4; ++i) {
    btTransform t = btTransform::getIdentity();
    t.setOrigin(ToBt(rotors.position_B(i)));
    fuselage->addChildShape(t, duct.get());
  }
  auto cage = std::make_unique<btSphereShape>(a.cage_radius_m);

  auto make_collider = [&](int link, btCollisionShape* shape) {
    auto c = std::make_unique<btMultiBodyLinkCollider>(mb_.get(), link);
    c->setCollisionShape(shape);
    c->setFriction(0.8);
    c->setActivationState(DISABLE_DEACTIVATION);
    btTransform tr = btTransform::getIdentity();
    tr.setOrigin(ToBt(p0));
    tr.setRotation(ToBt(q_WB));
    c->setWorldTransform(tr);
    world_->addCollisionObject(c.get(), btBroadphaseProxy::DefaultFilter,
                               btBroadphaseProxy::AllFilter);
    if (link < 0) {
      mb_->setBaseCollider(c.get());
    } else {
      mb_->getLink(link).m_collider = c.get();
    }
    colliders_.push_back(std::move(c));
  };
  make_collider(-1, fuselage.get());
  make_collider(1, cage.get());
  shapes_.push_back(std::move(hub));
  shapes_.push_back(std::move(duct));
  shapes_.push_back(std::move(fuselage));
  shapes_.push_back(std::move(cage));
}

DroneBody::~DroneBody() {
  for (auto& c : colliders_) world_->removeCollisionObject(c.get());
  world_->removeMultiBody(mb_.get());
}

DroneState DroneBody::State() const {
  DroneState s;
  s.p_W = FromBt(mb_->getBasePos());
  s.R_WB = FromBt(mb_->getWorldToBaseRot()).conjugate().toRotationMatrix();
  s.v_W = FromBt(mb_->getBaseVel());
  s.w_W = FromBt(mb_->getBaseOmega());
  s.w_B = s.R_WB.transpose() * s.w_W;
  s.alpha_rad = mb_->getJointPos(0);
  s.beta_rad = mb_->getJointPos(1);
  s.alpha_rate_rad_s = mb_->getJointVel(0);
  s.beta_rate_rad_s = mb_->getJointVel(1);
  return s;
}

void DroneBody::AddForceAtPoint_B(const Vec3& f_B, const Vec3& point_B) {
  const Mat3 R_WB = FromBt(mb_->getWorldToBaseRot()).conjugate().toRotationMatrix();
  const Vec3 f_W = R_WB * f_B;
  mb_->addBaseForce(ToBt(f_W));
  mb_->addBaseTorque(ToBt((R_WB * point_B).cross(f_W)));
}

void DroneBody::AddTorque_B(const Vec3& tau_B) {
  const Mat3 R_WB = FromBt(mb_->getWorldToBaseRot()).conjugate().toRotationMatrix();
  mb_->addBaseTorque(ToBt(R_WB * tau_B));
}

void DroneBody::AddBaseForce_W(const Vec3& f_W) { mb_->addBaseForce(ToBt(f_W)); }

void DroneBody::AddBaseTorque_W(const Vec3& tau_W) { mb_->addBaseTorque(ToBt(tau_W)); }

void DroneBody::AddServoTorques(double tau1_Nm, double tau2_Nm) {
  mb_->addJointTorque(0, tau1_Nm);
  mb_->addJointTorque(1, tau2_Nm);
}

void DroneBody::AddCageWrench_W(const Vec3& f, const Vec3& tau) {
  mb_->addLinkForce(1, ToBt(f));
  mb_->addLinkTorque(1, ToBt(tau));
}

Vec3 DroneBody::BaseAngularMomentum_W() const {
  const DroneState s = State();
  return s.R_WB * split_.base_inertia_kg_m2.asDiagonal() * s.w_B;
}

Vec3 DroneBody::AngularMomentum_W() const {
  // All COMs coincide, so the total is the sum of each body's spin angular momentum.
  const DroneState s = State();
  const Mat3 R_WI = s.R_WB * RotY(s.alpha_rad);
  const Mat3 R_WC = s.R_WC();
  const Vec3 w_I_W = s.w_W + s.R_WB * Vec3(0, s.alpha_rate_rad_s, 0);
  const Vec3 w_C_W = s.w_cage_W();
  auto spin = [](const Mat3& R, const Vec3& J, const Vec3& w_W) {
    return Vec3(R * J.asDiagonal() * (R.transpose() * w_W));
  };
  return spin(s.R_WB, split_.base_inertia_kg_m2, s.w_W) +
         spin(R_WI, split_.inner_inertia_kg_m2, w_I_W) +
         spin(R_WC, split_.cage_inertia_kg_m2, w_C_W);
}

double DroneBody::KineticEnergy_J(const DroneState& s) const {
  return KineticEnergy_J(s, RingFrames(s));
}

double DroneBody::KineticEnergy_J(const DroneState& s, const RingFrames& f) const {
  // All COMs coincide: ½ m v² of the whole plus ½ ωᵀ J ω of each body about it.
  const Mat3& R_WI = f.R_WI;
  const Vec3 w_I_W = s.w_W + s.R_WB * Vec3(0, s.alpha_rate_rad_s, 0);
  auto spin = [](const Mat3& R, const Vec3& J, const Vec3& w_W) {
    const Vec3 w = R.transpose() * w_W;
    return 0.5 * w.dot(J.cwiseProduct(w));
  };
  return 0.5 * spec_.airframe.mass_kg * s.v_W.squaredNorm() +
         spin(s.R_WB, split_.base_inertia_kg_m2, s.w_W) +
         spin(R_WI, split_.inner_inertia_kg_m2, w_I_W) +
         spin(f.R_WC, split_.cage_inertia_kg_m2, f.w_cage_W);
}

Mobility DroneBody::CageMobility(const DroneState& s) const {
  // Generalised velocities u = (ω_B, α̇, β̇): ω_I = ω_B + a₁ α̇, ω_C = ω_I + a₂ β̇ (world
  // frame), and the kinetic energy of the rotation ½ Σ ω_iᵀ J_i ω_i = ½ uᵀ M u with
  // M = Σ G_iᵀ J_i G_i. A torque τ on the cage is the generalised force G_Cᵀ τ, so the cage's
  // angular acceleration answers it by G_C M⁻¹ G_Cᵀ.
  const Mat3 R_WI = s.R_WB * RotY(s.alpha_rad);
  const Mat3 R_WC = s.R_WC();
  const Vec3 a1_W = s.R_WB.col(1);  // servo 1 about B's y
  const Vec3 a2_W = R_WI.col(0);    // servo 2 about I's x
  auto world_inertia = [](const Mat3& R, const Vec3& J) {
    return Mat3(R * J.asDiagonal() * R.transpose());
  };
  const Mat3 J_B = world_inertia(s.R_WB, split_.base_inertia_kg_m2);
  const Mat3 J_I = world_inertia(R_WI, split_.inner_inertia_kg_m2);
  const Mat3 J_C = world_inertia(R_WC, split_.cage_inertia_kg_m2);
  Mobility m;
  if (spec_.fixed_base) {
    Eigen::Matrix<double, 3, 5> G_I = Eigen::Matrix<double, 3, 5>::Zero();
    G_I.leftCols<3>() = Mat3::Identity();
    G_I.col(3) = a1_W;
    Eigen::Matrix<double, 3, 5> G_C = G_I;
    G_C.col(4) = a2_W;
    Eigen::Matrix<double, 5, 5> M = G_I.transpose() * J_I * G_I + G_C.transpose() * J_C * G_C;
    M.topLeftCorner<3, 3>() += J_B;
    // Only the servo angles move: u = (α̇, β̇).
    const Eigen::Matrix<double, 3, 2> G = G_C.rightCols<2>();
    m.inv_inertia_W = G * M.bottomRightCorner<2, 2>().ldlt().solve(G.transpose());
    return m;
  }
  m.inv_mass_1_kg = 1.0 / spec_.airframe.mass_kg;
  // With the cage's own rate as the coordinates, u' = (ω_C, α̇, β̇): ω_I = ω_C − a₂ β̇ and
  // ω_B = ω_C − a₁ α̇ − a₂ β̇, the cage's rows of the mass matrix are its top three, and the
  // cage's mobility is the inverse of their Schur complement: (A − B D⁻¹ Bᵀ)⁻¹, with
  // A = J_B + J_I + J_C, B = −[J_B a₁, (J_B + J_I) a₂] and D the servos' 2×2 block. A few
  // dozen flops instead of a 5×5 solve with three right-hand sides; the same matrix.
  const Mat3 J_BI = J_B + J_I;
  const Vec3 Ja1 = J_B * a1_W, Ja2 = J_BI * a2_W;
  const double d11 = a1_W.dot(Ja1), d12 = a2_W.dot(Ja1), d22 = a2_W.dot(Ja2);
  const double det = d11 * d22 - d12 * d12;
  // B D⁻¹ Bᵀ with B = −[Ja1, Ja2] and D⁻¹ = [[d22, −d12], [−d12, d11]] / det.
  const Mat3 BDB =
      (d22 * Ja1 * Ja1.transpose() - d12 * (Ja1 * Ja2.transpose() + Ja2 * Ja1.transpose()) +
       d11 * Ja2 * Ja2.transpose()) /
      det;
  const Mat3 S = J_BI + J_C - BDB;
  m.inv_inertia_W = S.inverse();
  return m;
}

}  // namespace zerog
