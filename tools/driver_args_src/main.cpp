// driver_args CONFIG --side master|slave [--set key=value ...]: the options of
// examples/minimal_arm_driver for one side of an experiment, from its config, so that a lab's driver
// runs with the node's own values (master_node/README.md, "What a driver needs from the config")
// instead of numbers copied by hand: its rate, joints, torque bound, deadline and safe action,
// domain and topic prefix. Prints them on one line (add --start-at-ns of the run); a config the
// example cannot serve (the secure profile) is refused with the reason.
// Exit codes (teleop/exit_codes.hpp): 0 printed, 1 bad command line or config.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/config/arm_size.hpp"
#include "teleop/exit_codes.hpp"
#include "teleop/util/cli.hpp"
#include "teleop/util/format_number.hpp"

using namespace teleop;

namespace {

std::string joined(const JointList& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + format_number(v[i]);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"driver_args: examples/minimal_arm_driver's options for one side of an experiment, from its config"};
  std::string config, side;
  std::vector<std::string> sets;
  app.add_option("CONFIG", config, "experiment config (the nodes' --config)")->required();
  app.add_option("--side", side, "master or slave")->required()->check(CLI::IsMember({"master", "slave"}));
  app.add_option("--set", sets, "key=value override, as the nodes take it (repeatable)");
  if (const int rc = cli::parse(app, "driver_args", argc, argv); rc >= 0) return rc;
  ExperimentConfig cfg;
  try {
    cfg = load_experiment_config(config, sets);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "driver_args: %s\n", e.what());
    return kExitUsage;
  }
  if (cfg.security.enabled) {
    std::fprintf(stderr, "driver_args: security.enabled: the nodes join a DDS Security domain, and minimal_arm_driver "
                         "has no DDS Security (its participant would not match theirs)\n");
    return kExitUsage;
  }
  const int n = arm_joint_count(cfg.arm);  // at most kMaxJoints = the wire's MAX_JOINTS (the loader's check)
  const ArmLimitsConfig& lim = side == "master" ? cfg.safety.master : cfg.safety.slave;
  std::printf("--side %s --domain %d --prefix %s --rate %s --n %d --tau-max %s --deadline-periods %llu "
              "--safe-action %s --damping %s\n",
              side.c_str(), cfg.dds.domain, cfg.dds.topic_prefix.c_str(), format_number(cfg.run.rate_hz).c_str(), n,
              joined(lim.tau_max).c_str(), static_cast<unsigned long long>(cfg.safety.driver_deadline_periods),
              cfg.safety.driver_safe_action == DriverSafeAction::kZeroTorque ? "zero_torque" : "hold_damped",
              joined(cfg.safety.driver_damping).c_str());
  return kExitOk;
}
