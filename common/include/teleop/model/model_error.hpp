#pragma once
// The error an arm model raises for bad input (a URDF file, a link or joint, a parameter vector).
#include <stdexcept>
#include <string>

namespace teleop {

/// Thrown by model loaders and builders; the message names the file, link or joint at fault.
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace teleop
