// Bad user input in a scene or on the command line: "where: key: why".
#pragma once

#include <stdexcept>

namespace zerog {

class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace zerog
