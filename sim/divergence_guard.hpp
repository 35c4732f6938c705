// The divergence guard (docs/design.md §11), every step, on every simulated body of a trial,
// emulated or ideal: the same limits and the same wording for both. Each check names the step,
// the body and the quantity; the first that fails ends the trial as "diverged: …".
//
// Limits: finite, and below a runaway speed no lab flight reaches: the vehicle's own limits
// (thrust to weight 3.4, servos ≤ 10 rad/s) are orders of magnitude below 100 m/s and
// 500 rad/s. Contact: a force no lab contact with a 0.9 kg target reaches (the stiffest shipped
// contact, 1e4 N/m, gives 100 N at 1 cm), 1e5 N and 1e4 N m.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/rotation.hpp"

namespace zerog {

class DivergenceGuard {
 public:
  static constexpr double kMaxSpeed_m_s = 100.0;
  static constexpr double kMaxRate_rad_s = 500.0;
  static constexpr double kMaxContactForce_N = 1e5;
  static constexpr double kMaxContactTorque_Nm = 1e4;
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();

  // Starts the checks of one step (step index and time after the step).
  void Begin(std::int64_t step, double t_s) {
    step_ = step;
    t_s_ = t_s;
  }
  // A vector quantity of a body: finite, and |v| ≤ limit. The passing case inline (two dozen
  // checks a step), the message out of line.
  void Vector(const char* body, const char* quantity, const Vec3& v, const char* unit,
              double limit) {
    // A NaN fails every comparison and an infinity the bound; an unbounded quantity need only
    // be finite. The exact test (on the norm) is the message's, for what is left.
    if (failed_) return;
    const double n2 = v.squaredNorm();
    if (limit == kUnbounded ? std::isfinite(n2) : n2 <= limit * limit) return;
    VectorFailed(body, quantity, v, unit, limit);
  }
  // A scalar quantity: finite, and |v| ≤ limit.
  void Scalar(const char* body, const char* quantity, double v, const char* unit, double limit) {
    if (failed_) return;
    if (limit == kUnbounded ? std::isfinite(v) : std::abs(v) <= limit) return;
    ScalarFailed(body, quantity, v, unit, limit);
  }
  // A quaternion or matrix: finite (value: what to print).
  void Finite(const char* body, const char* quantity, bool finite, const std::string& value);
  // A failure found by the caller (the energy bound): value and why, as printed.
  void Fail(const std::string& body, const std::string& quantity, const std::string& value,
            const std::string& why);

  bool failed() const { return failed_; }
  // "step N (t = T s), body: quantity = value why" (the status text adds "diverged: ").
  const std::string& reason() const { return reason_; }
  const std::string& body() const { return body_; }
  const std::string& quantity() const { return quantity_; }

  // Shortest round-trip-free formatting the messages use (a stream's default).
  static std::string Num(double v);
  static std::string Num(const Vec3& v);

 private:
  std::int64_t step_{0};
  double t_s_{0.0};
  bool failed_{false};
  std::string reason_, body_, quantity_;
  void VectorFailed(const char* body, const char* quantity, const Vec3& v, const char* unit,
                    double limit);
  void ScalarFailed(const char* body, const char* quantity, double v, const char* unit,
                    double limit);
};

}  // namespace zerog
