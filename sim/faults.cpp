#include "sim/faults.hpp"

namespace zerog {

std::string FaultSpec::TypeName() const {
  for (const auto& [name, t] : kFaultTypeNames) {
    if (type && t == *type) return name;
  }
  return "?";
}

std::string FaultSpec::Target() const {
  if (is_rotor()) return "rotor " + std::to_string(rotor.value_or(0));
  if (type == FaultType::kServoStall) return "servo " + std::to_string(servo.value_or(0));
  if (type == FaultType::kFtBias) return "force_torque";
  for (const auto& [name, c] : kSensorChannelNames) {
    if (sensor && c == *sensor) return name;
  }
  return "?";
}

}  // namespace zerog
