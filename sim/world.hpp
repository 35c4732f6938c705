// The Bullet world of one trial: a Featherstone multibody world (it holds rigid bodies too),
// in the lab (gravity, a floor) or in space (no gravity, no floor: the ideal reference).
// One instance per trial, never shared between threads.
#pragma once

#include <memory>

#include "sim/scene/scene.hpp"

class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btCollisionShape;
class btRigidBody;
class btMotionState;

namespace zerog {

class World {
 public:
  enum class Kind { kLab, kSpace };
  explicit World(const PhysicsSpec& physics, Kind kind = Kind::kLab);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  btMultiBodyDynamicsWorld* bullet() { return world_.get(); }
  // Advances one fixed step of dt_s (a single Bullet sub-step; applied forces are then cleared).
  void Step();
  double dt_s() const { return dt_s_; }

 private:
  double dt_s_;
  std::unique_ptr<btDefaultCollisionConfiguration> config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btCollisionShape> floor_shape_;
  std::unique_ptr<btMotionState> floor_motion_;
  std::unique_ptr<btRigidBody> floor_;
};

}  // namespace zerog
