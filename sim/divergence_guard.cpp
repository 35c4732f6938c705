#include "sim/divergence_guard.hpp"

#include <cmath>
#include <sstream>

namespace zerog {

std::string DivergenceGuard::Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string DivergenceGuard::Num(const Vec3& v) {
  // A stream, not "(" + …: GCC 12 reports a false -Wrestrict on the concatenation.
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

void DivergenceGuard::Fail(const std::string& body, const std::string& quantity,
                           const std::string& value, const std::string& why) {
  if (failed_) return;
  failed_ = true;
  body_ = body;
  quantity_ = quantity;
  reason_ = "step " + std::to_string(step_) + " (t = " + Num(t_s_) + " s), " + body + ": " +
            quantity + " = " + value + " " + why;
}

void DivergenceGuard::VectorFailed(const char* body, const char* quantity, const Vec3& v,
                                   const char* unit, double limit) {
  if (!v.allFinite()) return Fail(body, quantity, Num(v) + " " + unit, "is not finite");
  // No norm to take against an unbounded limit (a finite vector's norm never exceeds it).
  if (limit != kUnbounded && v.norm() > limit) {
    std::ostringstream q;
    q << "|" << quantity << "|";
    Fail(body, q.str(), Num(v.norm()) + " " + unit, "exceeds " + Num(limit) + " " + unit);
  }
}

void DivergenceGuard::ScalarFailed(const char* body, const char* quantity, double v,
                                   const char* unit, double limit) {
  if (!std::isfinite(v)) return Fail(body, quantity, Num(v) + " " + unit, "is not finite");
  if (std::abs(v) > limit) {
    Fail(body, quantity, Num(v) + " " + unit, "exceeds " + Num(limit) + " " + unit);
  }
}

void DivergenceGuard::Finite(const char* body, const char* quantity, bool finite,
                             const std::string& value) {
  if (failed_ || finite) return;
  Fail(body, quantity, value, "is not finite");
}

}  // namespace zerog
