#pragma once
// Test helper of the config tests: runs a load that must be refused.
#include <gtest/gtest.h>

#include <functional>

#include "teleop/config/config_loader.hpp"

namespace teleop {

/// Runs `f`, which must throw ConfigError; returns it.
inline ConfigError expect_config_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "expected a ConfigError";
  return ConfigError("", "", "");
}

}  // namespace teleop
