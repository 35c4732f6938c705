// The arm's view of the grasp fixture: pose samples at a fixed rate, delayed and noisy, and an
// estimate of the fixture's pose and twist at the current time, predicted forward from a
// least-squares fit over a sliding window (constant linear and angular velocity over the
// window; the residual error of that model at 5°/s over 0.4 s is below 0.01°).
#pragma once

#include <vector>

#include "arm/arm_spec.hpp"
#include "core/random.hpp"
#include "core/ring_buffer.hpp"
#include "core/rotation.hpp"

namespace zerog {

struct FixtureEstimate {
  bool valid{false};
  double age_s{0.0};  // since the newest sample was taken
  Vec3 p_W{Vec3::Zero()};
  Mat3 R_WF{Mat3::Identity()};
  Vec3 v_W{Vec3::Zero()};
  Vec3 w_W{Vec3::Zero()};
};

class TargetObserver {
 public:
  // noisy: sensors.enabled of the scene; without it samples are exact and undelayed.
  TargetObserver(const ArmSensingSpec& spec, bool noisy, std::uint64_t seed);

  // Offers the true fixture pose at time t (called every physics step).
  void Sense(double t_s, const Vec3& p_W, const Mat3& R_WF);
  // The estimate at time t, from the samples available by then.
  FixtureEstimate Estimate(double t_s) const;

 private:
  struct Sample {
    double t_s;
    Vec3 p_W;
    Quat q_WF;
  };
  ArmSensingSpec spec_;
  bool noisy_;
  Rng rng_;
  double next_sample_s_{0.0};
  // Both reserved for the samples they can hold (latency and window at the sampling rate), so
  // a step allocates nothing.
  RingBuffer<Sample> pending_;   // taken, not yet delivered (latency)
  RingBuffer<Sample> window_;    // delivered, within window_s of the newest
  mutable std::vector<Vec3> r_;  // Estimate's rotation vectors, one per window sample
  // The window's fit, made once per change of the window (samples arrive at rate_hz, estimates
  // are asked at the arm's control rate): mean time, position and rotation vector, and rates.
  struct Fit {
    double tm{0.0};
    Vec3 pm{Vec3::Zero()}, rm{Vec3::Zero()}, v_W{Vec3::Zero()}, w_W{Vec3::Zero()};
  };
  mutable Fit fit_;
  mutable bool fit_due_{true};
  void Refit() const;
};

}  // namespace zerog
