#include "sim/world.hpp"

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletCollision/CollisionDispatch/btDefaultCollisionConfiguration.h>
#include <BulletCollision/CollisionShapes/btStaticPlaneShape.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <LinearMath/btDefaultMotionState.h>

namespace zerog {

namespace {

// The floor plane z = 0 with a finite bounding box, 1 km square and 1 m deep. Bullet's plane
// reports an unbounded box, so every body overlapped it in the broadphase at any height and the
// drone's compound collider went through the plane's narrowphase on every step of a hover (a
// tenth of a capture trial's time). Contact with the floor is unchanged: still the plane
// algorithm, once a body's box reaches down to z = 0.
class FloorShape final : public btStaticPlaneShape {
 public:
  FloorShape() : btStaticPlaneShape(btVector3(0, 0, 1), 0.0) {}
  void getAabb(const btTransform&, btVector3& aabb_min, btVector3& aabb_max) const override {
    aabb_min.setValue(-500.0, -500.0, -1.0);
    aabb_max.setValue(500.0, 500.0, 0.0);
  }
};

}  // namespace

World::World(const PhysicsSpec& physics, Kind kind) : dt_s_(physics.dt_s) {
  // Bullet's default pools hold 4096 contact manifolds and 4096 collision algorithms, 6.4 MB
  // zeroed when the world is built (a tenth of a whole capture run's wall clock, in page faults);
  // one drone and a floor use a handful. Past the pool Bullet takes the heap, with the same
  // numbers.
  btDefaultCollisionConstructionInfo pools;
  pools.m_defaultMaxPersistentManifoldPoolSize = 64;
  pools.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  config_ = std::make_unique<btDefaultCollisionConfiguration>(pools);
  dispatcher_ = std::make_unique<btCollisionDispatcher>(config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                      solver_.get(), config_.get());
  world_->setGravity(btVector3(0, 0, kind == Kind::kLab ? -physics.gravity_m_s2 : 0.0));
  if (kind == Kind::kSpace) return;

  floor_shape_ = std::make_unique<FloorShape>();
  floor_motion_ = std::make_unique<btDefaultMotionState>();
  btRigidBody::btRigidBodyConstructionInfo info(0.0, floor_motion_.get(), floor_shape_.get());
  info.m_friction = physics.floor_friction;
  floor_ = std::make_unique<btRigidBody>(info);
  world_->addRigidBody(floor_.get());
}

World::~World() {
  if (floor_) world_->removeRigidBody(floor_.get());
}

void World::Step() { world_->stepSimulation(dt_s_, 1, dt_s_); }

}  // namespace zerog
