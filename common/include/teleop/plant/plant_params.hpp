#pragma once
// Parameters of the simulated plant's inputs (the experiment config holds them as they are, and
// config/ reads them): the disturbance Delta(t) (4.4), the human operator's tau_hum (4.1) and the
// environment (2.7, 4.2). Plain data for the math library (Eigen-free, no config headers).
#include <string>
#include <vector>

namespace teleop {

/// A per-joint list, length n (the same alias as teleop/config/experiment_config.hpp's).
using JointList = std::vector<double>;

struct DisturbanceConfig {  // Delta(t) = amplitude * sin(2 pi t / period + phase) per joint (4.4)
  JointList amplitude{3.0, 3.0};
  JointList period_s{1.5, 1.5};  // 3 sin(4 pi t / 3)
  JointList phase_rad{0.0, 0.0};
};

struct HumanInputConfig {  // tau_hum (4.1)
  enum class Kind { kSine, kSquare, kStep, kZero, kCsv };
  Kind kind = Kind::kSine;
  JointList amplitude{1.0, 1.0};
  JointList period_s{20.0, 10.0};   // sine/square: sin(0.1 pi t), sin(pi t / 5)
  JointList offset{0.0, 0.0};
  JointList step_time_s{1.0, 1.0};  // step: amplitude from step_time on
  std::string csv_path;              // csv: header `t,tau1..taun`, linear interpolation, held after end
  std::vector<double> csv_t;         // filled by the loader
  std::vector<JointList> csv_tau;
};

struct EnvironmentConfig {  // tau_ext_j = B qdot_j + K q_j + C (2.7, 4.2)
  double B = 4.5, K = 100.0, C = -0.2;
  bool contact_enabled = false;    // optional boundary: contact only where q_j >= q_contact_j
  JointList q_contact{0.0, 0.0};
};

}  // namespace teleop
