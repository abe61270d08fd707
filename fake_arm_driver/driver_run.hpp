#pragma once
// One fake arm driver run: the SimulatedArm of one side (make_master: human attached;
// make_slave: environment attached) at run.rate_hz. Tick k (k = 0, 1, ...):
//   wait for the node's ArmCommand of t_k = k dt (t_exp = t_k), at most until (k + d) dt with
//   d = --command-deadline (0.9); apply the newest command then (the one of t_k, or an older one
//   when it came too late: counted), advance the plant from t_k to t_k + dt (RK4), publish
//   ArmStateMsg{t_exp = t_k + dt} at once.
// So the node's tick k + 1 finds the state of its own time as long as the round trip (command
// out, state back) fits in d periods, and the loop computes what the simulator computes. When
// the node is late the plant advances anyway with the last torque, as a real arm would; after a
// stall of the driver itself the missed ticks run back to back (the plant catches up with the
// clock). Before the start it publishes the initial state (t_exp = 0; transient-local, so a
// node that joins later still gets it).
// The driver contract's deadline (issue 6 §1, node/command_deadline.hpp): with no fresh command
// for safety.driver_deadline_periods periods, after a refused command (|tau| > tau_max,
// non-finite: runtime::SampleGate), and before the first command it applies
// safety.driver_safe_action (hold_damped: -driver_damping qdot, or zero torque), logs entry and
// resumption on stderr and counts them; once the silent node's writer is unmatched it releases
// the writer lock so the next node's commands are accepted.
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
  double command_deadline = 0.9;  ///< latest point of tick k, in periods after t_k, in (0, 1)
  int rt_priority = 0;      ///< > 0: SCHED_FIFO priority of the driver's loop
  std::string out_dir;      ///< summary.json (optional)
  std::string dds_config;
};

/// Exit codes (teleop/exit_codes.hpp): 0 done (also after SIGINT/SIGTERM), 1 bad command line or
/// config, 2 runtime error, 4 DDS error.
int run_driver(const DriverOptions& opt);

}  // namespace teleop::fake_arm
