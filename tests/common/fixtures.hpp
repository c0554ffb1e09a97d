// Test helper: the example environments, read once per call from examples/environments.
#pragma once

#include <carepath/core/environment_io.hpp>

#include <string>

namespace carepath::test {

inline core::Environment example_environment(const std::string& name = "bungalow.json") {
  return core::read_environment(std::string(CAREPATH_SOURCE_DIR) + "/examples/environments/" + name).environment;
}

}  // namespace carepath::test
