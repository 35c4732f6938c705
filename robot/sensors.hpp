// Onboard and lab sensing: IMU (gyro, accelerometer), the attitude estimate the flight
// controller reads (the paper's EKF output: delayed and noisy), motion-capture position at a
// lab rate with latency, and the servo encoders. Every noise source is seeded; with
// `enabled: false` every measurement is the exact, undelayed truth (sampling rates stay).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/random.hpp"
#include "core/rotation.hpp"
#include "core/settings.hpp"
#include "robot/drone.hpp"
#include "robot/ft_sensor.hpp"
#include "robot/state_estimator.hpp"

namespace zerog {

// Defaults: ADIS16448-class MEMS IMU as modelled by RotorS (gyro noise density ≈ 2.9e-4
// rad/s/√Hz, REFERENCES.md); lab motion capture at 200 Hz with a few ms latency.
struct ImuSpec {
  double rate_hz{1000.0};
  double gyro_noise_rad_s_rt_hz{2.9e-4};     // white noise density
  double gyro_bias_rad_s{2e-3};              // turn-on bias, 1σ per axis, drawn once
  double gyro_bias_walk_rad_s2_rt_hz{4e-5};  // bias random walk
  double accel_noise_m_s2_rt_hz{2e-3};
  double accel_bias_m_s2{2e-2};  // turn-on bias, 1σ per axis
};
struct AttitudeEstimateSpec {
  double delay_s{0.01};  // filter lag of the onboard estimate
  // Estimate error per angle: a first-order Gauss–Markov process (what a filter's output error
  // looks like: correlated, not white at the sample rate) of this stationary 1σ ...
  double noise_deg{0.05};
  double noise_correlation_s{0.05};  // ... and this correlation time
  // What the controller reads is this estimate fused with the gyro (0 = the estimate as it
  // comes): the gyro, bias-corrected, carries the attitude at 1 kHz and the estimate, compared
  // with the fused attitude of its own time stamp, corrects it below this crossover and
  // estimates the gyro bias (a complementary filter; the output predictor of flight stacks
  // such as PX4's EKF2 does the same to put the delayed filter's state at the present). It
  // removes the estimate's delay, and its noise above the crossover, from the attitude the
  // controller, the allocator and the position estimator use.
  // 0.25 Hz: the estimate's error (0.05°, correlated over 0.05 s) passes below the crossover,
  // the gyro's bias walk above it; halving it from 0.5 Hz took 0.05–0.5° off the cage's
  // attitude after contact on most capture seeds with no change before contact.
  double gyro_fusion_hz{0.25};
  // The crossover while a gripper holds the cage (Sensors::SetHeld). Held, the cage rocks about
  // the gripped bar at 0.3-0.4 Hz, above 0.25 Hz but inside the band where the estimate's
  // error still passes: g times that error pushes the vehicle against the grip, the F/T sensor
  // reads the grip's answer and the virtual body takes it as the target's motion, so the
  // emulated rocking grew where the ideal one decays. By the grip the fusion has learnt the
  // gyro's bias in free flight, so it may lean on the gyro for the seconds the grasp lasts:
  // 0.05 Hz took the held target's end speed over seeds 1-10 of the four captures from at most
  // 7.0 to 4.4 mm/s; 0.03 Hz and below let the gyro's bias walk take the cage off its virtual
  // body through the grasp (docs/fidelity_levers.md, "The held target").
  double held_gyro_fusion_hz{0.05};
};
struct MocapSpec {
  double rate_hz{200.0};
  double latency_s{0.005};
  double noise_m{1e-4};            // 1σ per axis (sub-millimetre lab systems)
  double velocity_cutoff_hz{8.0};  // low-pass on the differenced velocity
};
// The vehicle's translational estimator (robot/state_estimator.hpp): position and velocity from
// the 1 kHz accelerometer fused with motion capture, its latency compensated. Its noise model
// takes the IMU's and the motion capture's from their sections; what it adds is the
// acceleration error those do not describe (the attitude estimate's error × g, vibration) and
// the bias's walk. With `enabled: false` the controller reads the mocap position as sampled
// (held between samples) and its velocity as the difference of samples low-passed at
// mocap.velocity_cutoff_hz.
struct EstimatorSpec {
  bool enabled{true};
  double accel_model_noise_m_s2_rt_hz{5e-3};
  double accel_bias_walk_m_s3_rt_hz{3e-3};
};
struct EncoderSpec {
  double resolution_deg{0.022};     // 14-bit magnetic encoder
  double velocity_cutoff_hz{50.0};  // low-pass on the differenced rate
};
struct SensorsSpec {
  bool enabled{true};
  ImuSpec imu;
  AttitudeEstimateSpec attitude;
  MocapSpec mocap;
  EncoderSpec encoder;
  ForceTorqueSpec force_torque;
  EstimatorSpec estimator;
};

template <class A>
void Visit(A& a, ImuSpec& s) {
  a.Field("rate_hz", s.rate_hz, Check::Positive());
  a.Field("gyro_noise_rad_s_rt_hz", s.gyro_noise_rad_s_rt_hz, Check::NonNegative());
  a.Field("gyro_bias_rad_s", s.gyro_bias_rad_s, Check::NonNegative());
  a.Field("gyro_bias_walk_rad_s2_rt_hz", s.gyro_bias_walk_rad_s2_rt_hz, Check::NonNegative());
  a.Field("accel_noise_m_s2_rt_hz", s.accel_noise_m_s2_rt_hz, Check::NonNegative());
  a.Field("accel_bias_m_s2", s.accel_bias_m_s2, Check::NonNegative());
}
template <class A>
void Visit(A& a, AttitudeEstimateSpec& s) {
  a.Field("delay_s", s.delay_s, Check::Range(0, 1));
  a.Field("noise_deg", s.noise_deg, Check::NonNegative());
  a.Field("noise_correlation_s", s.noise_correlation_s, Check::Positive());
  a.Field("gyro_fusion_hz", s.gyro_fusion_hz, Check::NonNegative());
  a.Field("held_gyro_fusion_hz", s.held_gyro_fusion_hz, Check::Positive());
}
template <class A>
void Visit(A& a, MocapSpec& s) {
  a.Field("rate_hz", s.rate_hz, Check::Positive());
  a.Field("latency_s", s.latency_s, Check::Range(0, 1));
  a.Field("noise_m", s.noise_m, Check::NonNegative());
  a.Field("velocity_cutoff_hz", s.velocity_cutoff_hz, Check::Positive());
}
template <class A>
void Visit(A& a, EstimatorSpec& s) {
  a.Field("enabled", s.enabled);
  a.Field("accel_model_noise_m_s2_rt_hz", s.accel_model_noise_m_s2_rt_hz, Check::NonNegative());
  a.Field("accel_bias_walk_m_s3_rt_hz", s.accel_bias_walk_m_s3_rt_hz, Check::NonNegative());
}
template <class A>
void Visit(A& a, EncoderSpec& s) {
  a.Field("resolution_deg", s.resolution_deg, Check::NonNegative());
  a.Field("velocity_cutoff_hz", s.velocity_cutoff_hz, Check::Positive());
}
template <class A>
void Visit(A& a, SensorsSpec& s) {
  a.Field("enabled", s.enabled);
  a.Section("imu", s.imu);
  a.Section("attitude", s.attitude);
  a.Section("mocap", s.mocap);
  a.Section("encoder", s.encoder);
  a.Section("force_torque", s.force_torque);
  a.Section("estimator", s.estimator);
}

// What the flight controller sees.
struct Measurements {
  Vec3 gyro_B{Vec3::Zero()};  // rad/s, as the gyro reads it
  // The gyro less the attitude fusion's estimate of its bias (the gyro itself without fusion):
  // the rate the rate loop holds at its reference. With the raw gyro there, the loop's integral
  // settles the fuselage turning at minus the bias, which the attitude loop's proportional gain
  // can only stop with a standing attitude error b / K_P (0.01° for a 2e-3 rad/s bias), and
  // that tilt error is a standing push of g·0.01° on the position loop (1–2 mm off the
  // reference before any contact).
  Vec3 rate_B{Vec3::Zero()};
  Vec3 accel_B{Vec3::Zero()};         // specific force, m/s²
  Euler attitude;                     // estimate
  Vec3 p_W{Vec3::Zero()};             // position estimate (or mocap position), m
  Vec3 v_W{Vec3::Zero()};             // velocity estimate (or from mocap), m/s
  std::array<double, 2> servo_rad{};  // encoders
  std::array<double, 2> servo_rate_rad_s{};
};

// Injected sensor faults (sim/faults.hpp), per channel. A dropout delivers no new samples: the
// controller keeps the last measurement, and the channel's differencing filters re-acquire
// afterwards (no derivative across the gap). A freeze keeps sampling a stuck value: what the
// channel derives from it (mocap velocity, encoder rate) decays to zero through its low-pass,
// and the jump when the value unsticks goes through the same filters. For the IMU and the
// attitude estimate, which the controller reads directly, both hold the last value.
enum class SensorChannel { kImu, kAttitude, kMocap, kEncoder, kForceTorque };
inline const EnumNames<SensorChannel> kSensorChannelNames = {
    {"imu", SensorChannel::kImu},
    {"attitude", SensorChannel::kAttitude},
    {"mocap", SensorChannel::kMocap},
    {"encoder", SensorChannel::kEncoder},
    {"force_torque", SensorChannel::kForceTorque}};
enum class SensorFault { kNone, kDropout, kFreeze };

// Number of physics steps per sample of a rate; throws std::invalid_argument unless the rate
// divides the physics rate exactly.
int StepsPerSample(double rate_hz, double dt_s, const char* what);

// Gain of a first-order low-pass at cutoff fc_hz sampled every dt_s (exact for a held input):
// y += k (u − y), k = 1 − exp(−2π fc dt).
double LowPassGain(double fc_hz, double dt_s);

class Sensors {
 public:
  Sensors(const SensorsSpec& spec, std::uint64_t seed, double dt_s, double gravity_m_s2);
  ~Sensors();
  Sensors(const Sensors&) = delete;
  Sensors& operator=(const Sensors&) = delete;

  // Called once per physics step, after the step, with the true state and the true linear
  // acceleration over the step. Sensors sample at their own rates.
  void Update(std::int64_t step, const DroneState& truth, const Vec3& accel_W);
  // The same with the truth's attitude, EulerFromRotation(truth.R_WB), in hand.
  void Update(std::int64_t step, const DroneState& truth, const Euler& truth_attitude,
              const Vec3& accel_W);
  const Measurements& measured() const { return m_; }
  // From the next Update on (kForceTorque belongs to ForceTorqueSensor and is ignored here).
  void SetFault(SensorChannel channel, SensorFault fault);
  // Whether a gripper holds the cage, from the next Update on: the attitude fusion then runs
  // at AttitudeEstimateSpec::held_gyro_fusion_hz.
  void SetHeld(bool held) { held_ = held; }

 private:
  struct Sample {
    Vec3 p_W;
    Euler attitude;
  };
  const Sample& Past(int delay) const;
  SensorsSpec spec_;
  double dt_s_, gravity_;
  int imu_every_, mocap_every_;
  int attitude_delay_steps_, mocap_delay_steps_;
  Rng gyro_rng_, accel_rng_, att_rng_, mocap_rng_;
  Vec3 gyro_bias_, accel_bias_;
  Vec3 attitude_error_rad_{Vec3::Zero()};  // Gauss–Markov state (roll, pitch, yaw)
  std::vector<Sample> history_;            // ring buffer of past truth, one entry per physics step
  std::int64_t history_count_{0};
  bool have_mocap_{false};
  Vec3 last_mocap_p_{Vec3::Zero()};
  std::array<double, 2> last_encoder_{};
  bool have_encoder_{false};
  std::array<SensorFault, 4> fault_{};  // by SensorChannel, kImu … kEncoder
  Vec3 frozen_p_W_{Vec3::Zero()};       // what a frozen mocap keeps reporting
  std::array<double, 2> frozen_encoder_{};
  Measurements m_;
  // The gyro-fused attitude (AttitudeEstimateSpec::gyro_fusion_hz): its state, the gyro bias
  // it estimates, and its past values back to the estimate's delay.
  bool fusing_{false}, fused_started_{false}, held_{false};
  Quat fused_q_WB_{Quat::Identity()};
  Vec3 fused_gyro_bias_{Vec3::Zero()};
  std::vector<Quat> fused_history_;
  std::size_t fused_count_{0}, fused_delay_ticks_{0};
  Euler raw_attitude_;  // the estimate as it comes (held through its faults)
  // Per-sample constants of the noise and filters (from the spec and the sample periods).
  double gyro_noise_{0.0}, accel_noise_{0.0}, gyro_walk_{0.0};  // 1σ per sample
  double attitude_decay_{0.0}, attitude_drive_rad_{0.0};        // Gauss–Markov a and b
  double encoder_gain_{0.0}, mocap_gain_{0.0};                  // velocity low-passes
  void Fuse(const Mat3& R_WB_estimate);  // the estimate as it comes, as a rotation
  // The stages of Update, each on its own channel's tick.
  void SampleImu(const DroneState& truth, const Vec3& accel_W);
  void SampleAttitude();
  void SampleEncoders(const DroneState& truth, bool frozen);
  void SampleMocap(std::int64_t step, const DroneState& truth, bool frozen);
  // Present when sensors and estimator are enabled.
  std::unique_ptr<StateEstimator> estimator_;
};

// The estimator's spec from the sensors' own noise figures and its section.
StateEstimatorSpec EstimatorSpecOf(const SensorsSpec& spec);

}  // namespace zerog
