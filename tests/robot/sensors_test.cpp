#include "robot/sensors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace zerog {
namespace {

DroneState Truth(double t) {
  DroneState s{};
  s.p_W = Vec3(std::sin(t), std::cos(t), 1.0 + 0.1 * t);
  s.R_WB = RotationFromEuler({0.1 * std::sin(3 * t), 0.05 * t, 0.2 * t});
  s.v_W = Vec3(std::cos(t), -std::sin(t), 0.1);
  s.w_B = Vec3(0.3, -0.2, 0.1);
  s.w_W = s.R_WB * s.w_B;
  s.alpha_rad = 0.5 * t;
  s.beta_rad = -0.25 * t;
  s.alpha_rate_rad_s = 0.5;
  s.beta_rate_rad_s = -0.25;
  return s;
}

TEST(Sensors, DisabledMeansExactAndUndelayed) {
  SensorsSpec spec;
  spec.enabled = false;
  const double dt = 0.001;
  Sensors s(spec, 42, dt, 9.81);
  for (int k = 0; k <= 1000; ++k) {
    const DroneState x = Truth(k * dt);
    s.Update(k, x, Vec3::Zero());
    if (k % 5 != 0) continue;  // mocap samples at 200 Hz
    const Measurements& m = s.measured();
    EXPECT_EQ(m.p_W, x.p_W);
    EXPECT_EQ(m.v_W, x.v_W);
    EXPECT_EQ(m.gyro_B, x.w_B);
    EXPECT_EQ(m.servo_rad[0], x.alpha_rad);
    const Euler e = EulerFromRotation(x.R_WB);
    EXPECT_EQ(m.attitude.roll_rad, e.roll_rad);
  }
}

TEST(Sensors, AttitudeDelayAndMocapLatency) {
  SensorsSpec spec;
  spec.attitude.noise_deg = 0.0;
  spec.attitude.delay_s = 0.02;
  spec.mocap.noise_m = 0.0;
  spec.mocap.latency_s = 0.005;
  spec.estimator.enabled = false;      // the mocap samples as they arrive, not the estimate
  spec.attitude.gyro_fusion_hz = 0.0;  // the attitude estimate as it comes
  const double dt = 0.001;
  Sensors s(spec, 42, dt, 9.81);
  for (int k = 0; k <= 500; ++k) {
    s.Update(k, Truth(k * dt), Vec3::Zero());
    if (k < 20 || k % 5 != 0) continue;
    const Euler delayed = EulerFromRotation(Truth((k - 20) * dt).R_WB);
    EXPECT_EQ(s.measured().attitude.pitch_rad, delayed.pitch_rad);
    EXPECT_EQ(s.measured().p_W, Truth((k - 5) * dt).p_W);
  }
}

TEST(Sensors, GyroNoiseHasTheStatedDensity) {
  SensorsSpec spec;
  spec.imu.gyro_bias_rad_s = 0.0;
  spec.imu.gyro_bias_walk_rad_s2_rt_hz = 0.0;
  const double dt = 0.001;
  Sensors s(spec, 7, dt, 9.81);
  DroneState x = Truth(0.0);
  const int n = 20000;
  double sum = 0, sum2 = 0;
  for (int k = 0; k < n; ++k) {
    s.Update(k, x, Vec3::Zero());
    const double e = s.measured().gyro_B.x() - x.w_B.x();
    sum += e;
    sum2 += e * e;
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  const double expected = spec.imu.gyro_noise_rad_s_rt_hz * std::sqrt(spec.imu.rate_hz);
  // The sample standard deviation of 20000 normals has a relative spread of 1/√(2n) = 0.5 %;
  // 3 % is six of those.
  EXPECT_NEAR(sd, expected, 0.03 * expected);
}

TEST(Sensors, SameSeedSameReadingsOtherSeedOthers) {
  SensorsSpec spec;
  Sensors a(spec, 5, 0.001, 9.81), b(spec, 5, 0.001, 9.81), c(spec, 6, 0.001, 9.81);
  bool differs = false;
  for (int k = 0; k < 100; ++k) {
    const DroneState x = Truth(k * 0.001);
    a.Update(k, x, Vec3::Zero());
    b.Update(k, x, Vec3::Zero());
    c.Update(k, x, Vec3::Zero());
    EXPECT_EQ(a.measured().gyro_B, b.measured().gyro_B);
    EXPECT_EQ(a.measured().p_W, b.measured().p_W);
    differs |= a.measured().gyro_B != c.measured().gyro_B;
  }
  EXPECT_TRUE(differs);
}

TEST(Sensors, RateMustDivideThePhysicsRate) {
  EXPECT_EQ(StepsPerSample(200.0, 0.001, "x"), 5);
  EXPECT_THROW(StepsPerSample(120.0, 0.001, "x"), std::invalid_argument);
}

// The rate loop reads the gyro less the fusion's bias estimate. With the raw gyro there, the
// loop's integral settles the fuselage turning at minus the bias, and the attitude loop holds it
// still only with a standing error of b / K_P. A vehicle at rest, a 5e-3 rad/s (1σ) turn-on
// bias, no other error: the fusion at 0.25 Hz is a critically damped pair at −π/4 rad/s, so
// after 40 s what is left of the bias in rate_B is below e^(−31)·(1 + 31) of it, far under the
// 1e-7 rad/s allowed; gyro_B still carries the whole bias.
TEST(Sensors, TheRateLoopReadsTheGyroLessItsEstimatedBias) {
  SensorsSpec spec;
  spec.imu.gyro_noise_rad_s_rt_hz = 0.0;
  spec.imu.gyro_bias_walk_rad_s2_rt_hz = 0.0;
  spec.imu.gyro_bias_rad_s = 5e-3;
  spec.attitude.noise_deg = 0.0;
  spec.mocap.noise_m = 0.0;
  ASSERT_GT(spec.attitude.gyro_fusion_hz, 0.0);
  const double dt = 0.001;
  Sensors s(spec, 7, dt, 9.81);
  DroneState still = Truth(0.0);
  still.R_WB = Mat3::Identity();
  still.w_B.setZero();
  still.w_W.setZero();
  for (int k = 0; k <= 40000; ++k) s.Update(k, still, Vec3::Zero());
  const Measurements& m = s.measured();
  EXPECT_GT(m.gyro_B.cwiseAbs().maxCoeff(), 1e-3) << "the drawn bias should be visible";
  EXPECT_LT(m.rate_B.cwiseAbs().maxCoeff(), 1e-7) << m.rate_B.transpose();
  // The attitude the fusion reports is the truth's, not off by the integrated bias.
  EXPECT_LT(std::abs(m.attitude.roll_rad), 1e-7);
  EXPECT_LT(std::abs(m.attitude.pitch_rad), 1e-7);
}

// Held, the fusion runs at its held crossover. Its attitude error from the estimate's noise
// (gyro exact, no bias) is that noise through the filter H(s) = (K_P s + K_I)/(s² + K_P s + K_I),
// K_I = K_P²/4; the noise (correlated over 0.05 s, a corner at 3.2 Hz) is white against
// H's band, and H's noise bandwidth is proportional to K_P, so the error's RMS goes with
// √f_c: √(0.05 / 0.25) = 0.45. Over 300 s of three axes the error has ~200 independent
// samples held (correlation ~1/K_P = 3 s), so the measured RMS ratio is within ~10 % of it;
// the bounds 0.35–0.58 allow that twice over.
TEST(Sensors, HeldTheFusionLeansOnTheGyro) {
  auto rms_after = [](bool held) {
    SensorsSpec spec;
    spec.imu.gyro_noise_rad_s_rt_hz = 0.0;
    spec.imu.gyro_bias_walk_rad_s2_rt_hz = 0.0;
    spec.imu.gyro_bias_rad_s = 0.0;
    spec.mocap.noise_m = 0.0;
    spec.attitude.gyro_fusion_hz = 0.25;
    spec.attitude.held_gyro_fusion_hz = 0.05;
    const double dt = 0.001;
    Sensors s(spec, 11, dt, 9.81);
    s.SetHeld(held);
    DroneState still = Truth(0.0);
    still.R_WB = Mat3::Identity();
    still.w_B.setZero();
    still.w_W.setZero();
    double sum_sq = 0.0;
    int n = 0;
    for (int k = 0; k <= 320000; ++k) {
      s.Update(k, still, Vec3::Zero());
      if (k < 20000) continue;  // the filter's start
      const Euler& e = s.measured().attitude;
      sum_sq += e.roll_rad * e.roll_rad + e.pitch_rad * e.pitch_rad + e.yaw_rad * e.yaw_rad;
      ++n;
    }
    return std::sqrt(sum_sq / n);
  };
  const double free_rms = rms_after(false), held_rms = rms_after(true);
  ASSERT_GT(free_rms, 1e-5) << "the estimate's noise should reach the fused attitude";
  EXPECT_GT(held_rms / free_rms, 0.35) << held_rms << " against " << free_rms;
  EXPECT_LT(held_rms / free_rms, 0.58) << held_rms << " against " << free_rms;
}

// Injected faults. Truth moves at 1 m/s along x; with noise and latency off the mocap's
// differenced velocity is exact once its 8 Hz low-pass has settled (time constant 20 ms). These
// tests read the mocap channel itself, with the estimator off; the estimator's answer to the
// same faults is tested after them.
DroneState Moving(double t) {
  DroneState s = Truth(0.0);
  s.p_W = Vec3(t, 0.0, 1.0);
  s.v_W = Vec3(1.0, 0.0, 0.0);
  return s;
}

SensorsSpec Quiet() {
  SensorsSpec spec;
  spec.mocap.noise_m = 0.0;
  spec.mocap.latency_s = 0.0;
  spec.estimator.enabled = false;
  return spec;
}

TEST(SensorFaults, ADropoutHoldsTheLastMocapSampleAndItsVelocity) {
  const double dt = 0.001;
  Sensors s(Quiet(), 1, dt, 9.81);
  int k = 0;
  for (; k <= 1000; ++k) s.Update(k, Moving(k * dt), Vec3::Zero());
  const Measurements before = s.measured();
  EXPECT_NEAR(before.v_W.x(), 1.0, 1e-9);  // e^(−2π·8·1 s) of the start transient is left
  s.SetFault(SensorChannel::kMocap, SensorFault::kDropout);
  for (; k <= 1300; ++k) s.Update(k, Moving(k * dt), Vec3::Zero());
  EXPECT_EQ(s.measured().p_W, before.p_W);  // no new samples for 0.3 s
  EXPECT_EQ(s.measured().v_W, before.v_W);
  // Back: the first new sample re-acquires. Differencing across the gap (0.3 m over one 5 ms
  // sample: 60 m/s) would kick the velocity; instead it stays held until the next difference.
  s.SetFault(SensorChannel::kMocap, SensorFault::kNone);
  for (; k <= 1305; ++k) s.Update(k, Moving(k * dt), Vec3::Zero());
  EXPECT_NEAR(s.measured().p_W.x(), 1.305, 1e-12);
  EXPECT_NEAR(s.measured().v_W.x(), 1.0, 1e-9);
}

TEST(SensorFaults, AFrozenMocapKeepsSamplingAStuckValue) {
  const double dt = 0.001;
  Sensors s(Quiet(), 1, dt, 9.81);
  int k = 0;
  for (; k <= 1000; ++k) s.Update(k, Moving(k * dt), Vec3::Zero());
  const Vec3 stuck = s.measured().p_W;
  s.SetFault(SensorChannel::kMocap, SensorFault::kFreeze);
  for (; k <= 1300; ++k) s.Update(k, Moving(k * dt), Vec3::Zero());
  EXPECT_EQ(s.measured().p_W, stuck);
  // The velocity differenced from a stuck position decays through the 8 Hz low-pass:
  // e^(−2π·8·0.3) ≈ 3e-7 of the 1 m/s is left after 0.3 s.
  EXPECT_LT(std::abs(s.measured().v_W.x()), 1e-6);
}

TEST(SensorFaults, ImuAndAttitudeHoldTheirLastValue) {
  SensorsSpec spec;
  spec.enabled = false;
  const double dt = 0.001;
  Sensors s(spec, 1, dt, 9.81);
  s.Update(0, Truth(0.0), Vec3::Zero());
  const Measurements before = s.measured();
  s.SetFault(SensorChannel::kImu, SensorFault::kFreeze);
  s.SetFault(SensorChannel::kAttitude, SensorFault::kDropout);
  for (int k = 1; k <= 100; ++k) s.Update(k, Truth(k * dt), Vec3::Zero());
  EXPECT_EQ(s.measured().gyro_B, before.gyro_B);
  EXPECT_EQ(s.measured().attitude.yaw_rad, before.attitude.yaw_rad);
  EXPECT_NE(s.measured().servo_rad[0], before.servo_rad[0]);  // the encoders still read
}

// The estimator in the loop (its defaults: the IMU and mocap noise of SensorsSpec). Truth flies
// a horizontal circle of radius 0.3 m at 1 rad/s, level, with its acceleration handed to the
// sensors as the physics would (the accelerometer then measures it, with noise and bias).
DroneState Circle(double t) {
  DroneState s = Truth(0.0);
  s.p_W = Vec3(0.3 * std::cos(t), 0.3 * std::sin(t), 1.0);
  s.v_W = Vec3(-0.3 * std::sin(t), 0.3 * std::cos(t), 0.0);
  s.R_WB = Mat3::Identity();
  s.w_B.setZero();
  s.w_W.setZero();
  return s;
}
Vec3 CircleAccel(double t) { return Vec3(-0.3 * std::cos(t), -0.3 * std::sin(t), 0.0); }

// Velocity RMS error over 2–6 s against truth. The mocap's 0.1 mm at 200 Hz differenced and
// low-passed at 8 Hz lags a 0.3 m/s rotating velocity by its 5 ms latency plus the filter's
// 20 ms (≈ 7.5 mm/s); the estimator lags by neither and its noise is the accelerometer's
// integrated between mocap samples. Bound: a quarter of the filter's error.
double VelocityRmsError(bool estimator) {
  SensorsSpec spec;
  spec.estimator.enabled = estimator;
  const double dt = 0.001;
  Sensors s(spec, 3, dt, 9.81);
  double sum2 = 0.0;
  int n = 0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * dt;
    s.Update(k, Circle(t), k == 0 ? Vec3::Zero() : CircleAccel(t - 0.5 * dt));
    if (t < 2.0) continue;
    sum2 += (s.measured().v_W - Circle(t).v_W).squaredNorm();
    ++n;
  }
  return std::sqrt(sum2 / n);
}

TEST(SensorsEstimator, TheEstimateBeatsTheDifferencedMocapInTheLoop) {
  const double filter = VelocityRmsError(false), estimate = VelocityRmsError(true);
  EXPECT_GT(filter, 3e-3) << "the raw channel's lag is what the estimator removes";
  EXPECT_LT(estimate, 0.25 * filter) << estimate << " vs " << filter;
}

// A 0.3 s mocap dropout: the raw channel holds a sample 9 cm behind (0.3 m/s × 0.3 s), the
// estimate coasts on the accelerometer. Its drift over 0.3 s is that of the residual bias and
// noise: ½ b t² with b ≲ 2e-2 m/s² is under 1 mm; 5 mm leaves room for the velocity error at
// the dropout's start.
TEST(SensorsEstimator, ADropoutIsBridgedByTheAccelerometer) {
  SensorsSpec spec;
  const double dt = 0.001;
  Sensors s(spec, 4, dt, 9.81);
  int k = 0;
  auto step = [&] {
    const double t = k * dt;
    s.Update(k, Circle(t), k == 0 ? Vec3::Zero() : CircleAccel(t - 0.5 * dt));
    ++k;
  };
  while (k <= 3000) step();
  s.SetFault(SensorChannel::kMocap, SensorFault::kDropout);
  double worst = 0.0;
  while (k <= 3300) {
    step();
    worst = std::max(worst, (s.measured().p_W - Circle((k - 1) * dt).p_W).norm());
  }
  EXPECT_LT(worst, 5e-3);
  s.SetFault(SensorChannel::kMocap, SensorFault::kNone);
  while (k <= 3500) step();
  EXPECT_LT((s.measured().p_W - Circle((k - 1) * dt).p_W).norm(), 1e-3);
}

}  // namespace
}  // namespace zerog
