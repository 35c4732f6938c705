#include "core/settings.hpp"

#include <cmath>
#include <sstream>

namespace zerog {

std::string Check::Describe() const {
  std::ostringstream os;
  os.precision(6);
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    os << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  } else if (has_lo) {
    os << (lo_open ? "> " : ">= ") << lo;
  } else if (has_hi) {
    os << (hi_open ? "< " : "<= ") << hi;
  } else {
    os << "finite";
  }
  return os.str();
}

std::string FormatNumber(double value, int significant) {
  std::ostringstream os;
  os.precision(significant);
  os << value;
  return os.str();
}

std::string FormatExceeds(double value, double limit, const char* unit) {
  auto fmt = [](double v, int digits) {
    std::ostringstream os;
    os.precision(digits);
    os << v;
    return os.str();
  };
  int digits = 3;
  while (digits < 15 && value != limit && fmt(value, digits) == fmt(limit, digits)) ++digits;
  const std::string u = *unit ? std::string(" ") + unit : std::string();
  return fmt(value, digits) + u + " (limit " + fmt(limit, digits) + u + ")";
}

}  // namespace zerog
