// Kernel benchmarks: `build/bench/zerog_kernels_bench`.
#include <benchmark/benchmark.h>

#include "robot/allocator.hpp"
#include "robot/controller.hpp"
#include "robot/drone.hpp"
#include "robot/free_body.hpp"
#include "sim/contact.hpp"
#include "sim/world.hpp"

namespace zerog {
namespace {

// One Bullet step of the drone multibody with its four rotor forces and two servo torques.
void BM_DroneStep(benchmark::State& state) {
  PhysicsSpec physics;
  World world(physics);
  DroneSpec spec;
  spec.initial_position_m = std::array<double, 3>{0, 0, 1};
  DroneBody drone(spec, world.bullet());
  const RotorSet rotors(spec.rotor, spec.airframe.arm_length_m);
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) drone.AddForceAtPoint_B(Vec3(0, 0, 2.2), rotors.position_B(i));
    drone.AddServoTorques(0.01, -0.01);
    world.Step();
    benchmark::DoNotOptimize(drone.State());
  }
}
BENCHMARK(BM_DroneStep);

void BM_ControllerTick(benchmark::State& state) {
  ControlSpec control;
  DroneSpec drone;
  const RotorSet rotors(drone.rotor, drone.airframe.arm_length_m);
  FlightController c(control, drone, rotors, 0.001, 9.81);
  References ref;
  ref.p_W = Vec3(0.1, 0.2, 1.0);
  Measurements m;
  std::int64_t step = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.Tick(step++, ref, m));
}
BENCHMARK(BM_ControllerTick);

void BM_Allocator(benchmark::State& state) {
  const AttitudeAllocator alloc(ServoSpec{}, ServoSpec{}, DegToRad(5));
  const Mat3 M = Eigen::AngleAxisd(0.7, Vec3(1, 0.4, 0.2).normalized()).toRotationMatrix();
  Allocation prev;
  for (auto _ : state) {
    prev = alloc.Solve(M, 0.05, -0.03, prev);
    benchmark::DoNotOptimize(prev);
  }
}
BENCHMARK(BM_Allocator);

void BM_FreeBodyStep(benchmark::State& state) {
  FreeBodyState x;
  x.w_C = Vec3(0.1, 0.05, 0.02);
  FreeBody b(0.9, Vec3(4e-3, 6e-3, 8e-3), x);
  for (auto _ : state) {
    b.Step(0.001, Vec3(0.1, 0, 0), Vec3::Zero());
    benchmark::DoNotOptimize(b.state());
  }
}
BENCHMARK(BM_FreeBodyStep);

// Cage sphere against the probe sphere, far apart / touching: broadphase + narrowphase.
void BM_ContactQuery(benchmark::State& state) {
  ContactWorld w;
  w.AddSphere(0, 0.18);
  w.AddSphere(1, 0.03);
  const double gap = state.range(0) == 0 ? 0.5 : -0.005;
  w.SetBodyPose(0, Vec3(0, 0, 1), Quat::Identity());
  for (auto _ : state) {
    w.SetBodyPose(1, Vec3(0.21 + gap, 0, 1), Quat::Identity());
    benchmark::DoNotOptimize(w.Collide().size());
  }
  state.SetLabel(state.range(0) == 0 ? "far" : "in contact");
}
BENCHMARK(BM_ContactQuery)->Arg(0)->Arg(1);

}  // namespace
}  // namespace zerog

BENCHMARK_MAIN();
