// The flight controller's plug-in point: a law that turns the script's references and the
// vehicle's measurements (estimates, not truth: robot/sensors.hpp) into the rotors' throttles,
// called every physics step (each of its loops at its own rate). The paper's controller
// (robot/controller.hpp) flies every trial unless a law is set on the trial
// (Trial::SetFlightLaw); the Python module sets laws written in Python (docs/python.md).
#pragma once

#include <cstdint>

#include "robot/controller.hpp"
#include "robot/sensors.hpp"

namespace zerog {

class FlightLaw {
 public:
  virtual ~FlightLaw() = default;
  // The command of this step, and the same as last returned.
  virtual const ControlOutput& Tick(std::int64_t step, const References& ref,
                                    const Measurements& m) = 0;
  virtual const ControlOutput& output() const = 0;
};

}  // namespace zerog
