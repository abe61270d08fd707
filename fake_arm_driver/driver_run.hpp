#pragma once
// One fake arm driver run: the SimulatedArm of one side (make_master: human attached;
// make_slave: environment attached) on a FixedRateLoop at run.rate_hz, phase-shifted by half a
// period after the node's ticks. Tick k, at (k + 1/2) dt:
//   take the newest ArmCommand (the node computed it at t_k = k dt from the state of t_k),
//   apply it, advance the plant from t_k to t_k + dt (RK4), publish ArmStateMsg{t_exp = t_k + dt}.
// So the node's tick k + 1 finds the state of its own time, and the loop computes what the
// simulator computes whenever each message makes its half period. Before the start it publishes
// the initial state (t_exp = 0; transient-local, so a node that joins later still gets it).
#include <cstdint>
#include <string>
#include <vector>

namespace teleop::fake_arm {

struct DriverOptions {
  std::string config_path;
  std::vector<std::string> sets;
  std::string side;       ///< "master" or "slave"
  std::int64_t start_at_ns = 0;
  double duration_s = 0.0;  ///< > 0 overrides run.duration_s
  double phase = 0.5;       ///< tick offset after the node's ticks, in periods, in [0, 1)
  std::string out_dir;      ///< summary.json (optional)
  std::string dds_config;
};

/// Exit codes: 0 done (also after SIGINT/SIGTERM), 1 bad command line or config, 2 runtime error.
int run_driver(const DriverOptions& opt);

}  // namespace teleop::fake_arm
