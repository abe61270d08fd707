#pragma once
// Helpers shared by the serial-chain tests: the shipped models, random states, and an independent
// forward kinematics for the potential energy V(q) = -sum m_i g . c_i (the chain's own fields only).
#include <random>
#include <string>

#include <Eigen/Geometry>

#include "teleop/model/serial_chain.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace chain_test {

inline std::string model_path(const std::string& file) { return std::string(TELEOP_SOURCE_DIR) + "/models/" + file; }
inline teleop::SerialChain two_link() { return teleop::load_urdf_chain(model_path("two_link.urdf"), "base", "link2"); }
inline teleop::SerialChain panda() {
  return teleop::load_urdf_chain(model_path("panda.urdf"), "panda_link0", "panda_link8");
}

/// Uniform in [-scale, scale] per joint.
inline teleop::JointVec random_vec(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  teleop::JointVec v(n);
  for (int i = 0; i < n; ++i) v(i) = u(rng);
  return v;
}

/// Potential energy from the link masses and centres of mass, by plain forward kinematics.
inline double potential_energy(const teleop::SerialChain& c, const teleop::JointVec& q) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double V = 0.0;
  for (int i = 0; i < c.n; ++i) {
    p += R * c.p0[i];
    R = R * c.R0[i] * Eigen::AngleAxisd(q(i), c.axis[i]).toRotationMatrix();
    const int o = teleop::kLinkInertialParams * i;
    const double m = c.pi(o);
    const Eigen::Vector3d mc = c.pi.segment<3>(o + 1);
    V -= c.gravity.dot(m * p + R * mc);
  }
  return V;
}

}  // namespace chain_test
