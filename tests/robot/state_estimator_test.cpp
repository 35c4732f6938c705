#include "robot/state_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "core/random.hpp"
#include "robot/sensors.hpp"

namespace zerog {
namespace {

constexpr double kDt_s = 1e-3;        // IMU and physics step
constexpr int kMocapEvery = 5;        // 200 Hz
constexpr int kLatencySteps = 5;      // 5 ms, robot/sensors.hpp's default
constexpr double kAccelNoise = 2e-3;  // m/s²/√Hz (ImuSpec)
constexpr double kAccelBias = 2e-2;   // m/s², drawn per axis
constexpr double kMocapNoise_m = 1e-4;

struct Truth {
  Vec3 p_W, v_W, a_W;
};

struct Errors {
  double kf_v_rms_m_s{0.0}, lowpass_v_rms_m_s{0.0};
  double kf_p_rms_m{0.0}, mocap_p_rms_m{0.0};
};

// Runs the estimator and the 8 Hz low-passed mocap difference side by side on the same noisy,
// delayed samples of a trajectory; RMS errors against the truth after the first 2 s.
Errors Compare(const std::function<Truth(double)>& truth, double duration_s) {
  Rng rng(7, 1);
  const Vec3 bias(kAccelBias * rng.Normal(), kAccelBias * rng.Normal(), kAccelBias * rng.Normal());
  StateEstimator est(StateEstimatorSpec{}, kDt_s);
  const Truth t0 = truth(0.0);
  est.Reset(0.0, t0.p_W + Vec3(2e-3, -2e-3, 1e-3), t0.v_W + Vec3(0.02, 0.0, -0.02));
  std::vector<Vec3> past;  // truth positions, one per step
  const double k_lp = LowPassGain(8.0, kMocapEvery * kDt_s);
  Vec3 lp_v = t0.v_W, last_p = t0.p_W, latest_mocap = t0.p_W;
  const int steps = static_cast<int>(std::lround(duration_s / kDt_s));
  double se_kf = 0, se_lp = 0, sp_kf = 0, sp_mc = 0;
  int n = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt_s;
    const Truth x = truth(t);
    past.push_back(x.p_W);
    // The accelerometer over [t, t + dt): the mean acceleration of the step, bias, white noise.
    const Vec3 a_mean = (truth(t + kDt_s).v_W - x.v_W) / kDt_s;
    Vec3 a = a_mean + bias;
    for (int i = 0; i < 3; ++i) a[i] += kAccelNoise / std::sqrt(kDt_s) * rng.Normal();
    // Mocap at t: the position of kLatencySteps earlier, noisy.
    if (k % kMocapEvery == 0 && k >= kLatencySteps) {
      Vec3 p = past[static_cast<std::size_t>(k - kLatencySteps)];
      for (int i = 0; i < 3; ++i) p[i] += kMocapNoise_m * rng.Normal();
      est.CorrectPosition(t - kLatencySteps * kDt_s, p);
      lp_v += k_lp * ((p - last_p) / (kMocapEvery * kDt_s) - lp_v);
      last_p = p;
      latest_mocap = p;
    }
    if (t >= 2.0) {
      se_kf += (est.v_W() - x.v_W).squaredNorm();
      se_lp += (lp_v - x.v_W).squaredNorm();
      sp_kf += (est.p_W() - x.p_W).squaredNorm();
      sp_mc += (latest_mocap - x.p_W).squaredNorm();
      ++n;
    }
    est.Propagate(a);
  }
  return {std::sqrt(se_kf / n), std::sqrt(se_lp / n), std::sqrt(sp_kf / n), std::sqrt(sp_mc / n)};
}

TEST(StateEstimator, ConstantAccelerationBeatsTheLowPassedDifference) {
  // 0.2 m/s² along x, 0.1 along y: the low pass lags the ramp by a/(2π 8 Hz) plus the
  // latency and half a sample, a·(20 + 7.5) ms ≈ 6 mm/s along x. Measured (seed 7, 2–10 s):
  // estimator 1.26 mm/s, low pass 10.1 mm/s RMS velocity error; position 0.07 mm against the
  // latest mocap sample's 10.3 mm (it lags the 2 m/s motion by 5–10 ms). The filter is linear
  // and its model exact here, so its error does not depend on the trajectory: the same
  // 1.26 mm/s in the sinusoid below.
  const Vec3 a(0.2, 0.1, 0.0);
  const Errors e = Compare([&](double t) { return Truth{0.5 * a * t * t, a * t, a}; }, 10.0);
  EXPECT_LT(e.kf_v_rms_m_s, 0.2 * e.lowpass_v_rms_m_s)
      << e.kf_v_rms_m_s << " vs " << e.lowpass_v_rms_m_s;
  EXPECT_LT(e.kf_v_rms_m_s, 2e-3);
  EXPECT_LT(e.kf_p_rms_m, 0.5 * e.mocap_p_rms_m);
}

TEST(StateEstimator, SinusoidBeatsTheLowPassedDifference) {
  // ±5 cm at 1 Hz along x and z (0.31 m/s peak): the low pass's phase lag (7°) and the 7.5 ms
  // delay leave ≈ 0.04 m/s peak per axis. Measured (seed 7, 2–10 s): estimator 1.26 mm/s,
  // low pass 53.6 mm/s RMS velocity error; position 0.07 mm against the latest sample's 2.3 mm.
  const double w = 2 * kPi * 1.0, A = 0.05;
  const Errors e = Compare(
      [&](double t) {
        const double s = std::sin(w * t), c = std::cos(w * t);
        return Truth{Vec3(A * s, 0.0, 1.0 + A * s), Vec3(A * w * c, 0.0, A * w * c),
                     Vec3(-A * w * w * s, 0.0, -A * w * w * s)};
      },
      10.0);
  EXPECT_LT(e.kf_v_rms_m_s, 0.1 * e.lowpass_v_rms_m_s)
      << e.kf_v_rms_m_s << " vs " << e.lowpass_v_rms_m_s;
  EXPECT_LT(e.kf_p_rms_m, 0.5 * e.mocap_p_rms_m);
}

TEST(StateEstimator, EstimatesTheAccelerometerBias) {
  // At rest with a bias of (0.03, −0.02, 0.01) m/s² and no noise: the bias is observable from
  // the positions. After 10 s the estimate has it to 1.2e-5 m/s² (measured) and the velocity
  // error is 7e-7 m/s; bounds 1e-4 m/s² and 1e-5 m/s.
  StateEstimator est(StateEstimatorSpec{}, kDt_s);
  est.Reset(0.0, Vec3(0, 0, 1));
  const Vec3 bias(0.03, -0.02, 0.01);
  for (int k = 0; k < 10000; ++k) {
    if (k % kMocapEvery == 0 && k >= kLatencySteps) {
      EXPECT_TRUE(est.CorrectPosition((k - kLatencySteps) * kDt_s, Vec3(0, 0, 1)));
    }
    est.Propagate(bias);
  }
  EXPECT_LT((est.accel_bias_W() - bias).norm(), 1e-4) << est.accel_bias_W().transpose();
  EXPECT_LT(est.v_W().norm(), 1e-5);
}

TEST(StateEstimator, IgnoresSamplesOutsideTheHistory) {
  StateEstimator est(StateEstimatorSpec{}, kDt_s);  // 50 ms of history
  est.Reset(0.0, Vec3::Zero());
  for (int k = 0; k < 200; ++k) est.Propagate(Vec3::Zero());
  EXPECT_FALSE(est.CorrectPosition(0.1, Vec3::Ones()));   // 100 ms old
  EXPECT_FALSE(est.CorrectPosition(0.25, Vec3::Ones()));  // in the future
  EXPECT_TRUE(est.CorrectPosition(0.19, Vec3::Ones()));
  EXPECT_GT(est.p_W().x(), 0.5);  // 1e-4 m noise against a 1 cm prior: the sample wins
}

TEST(StateEstimator, GravityFreeAccelerationAtHoverIsZero) {
  const Mat3 R = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized())).toRotationMatrix();
  const Vec3 f_B = R.transpose() * Vec3(0, 0, 9.81);  // hover: the rotors cancel gravity
  EXPECT_LT(StateEstimator::GravityFreeAccel_W(R, f_B, 9.81).norm(), 1e-12);
}

}  // namespace
}  // namespace zerog
