#include "robot/settings.hpp"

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

}  // namespace zerog
