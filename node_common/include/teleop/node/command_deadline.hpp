#pragma once
// CommandDeadline: what an arm driver applies at each tick under the driver contract's deadline
// (issue 6 §1, master_node/README.md): the newest valid command, or its safe action when
//   - no command has arrived yet (kNoCommandYet),
//   - the newest valid command is driver_deadline_periods or more periods old (kDeadline: the node
//     stalled, exited or was killed; libfranka stops after 20 missed 1 kHz packets),
//   - the node's newest command was refused (kRefused: out of range or non-finite; a driver
//     refuses such a command, it does not clip it), until a valid newer one arrives.
// Pure: times are experiment times passed in. Transitions are reported for the caller to log.
#include <cmath>
#include <cstdint>

namespace teleop::node {

class CommandDeadline {
 public:
  enum class Reason : std::uint8_t { kNone, kNoCommandYet, kDeadline, kRefused };
  static const char* to_string(Reason r) {
    switch (r) {
      case Reason::kNone: return "none";
      case Reason::kNoCommandYet: return "no_command_yet";
      case Reason::kDeadline: return "deadline";
      case Reason::kRefused: return "refused_command";
    }
    return "unknown";
  }

  CommandDeadline(std::uint64_t deadline_periods, double dt) : periods_(deadline_periods), dt_(dt) {}

  /// Tick at t. command_t: t_exp of the newest valid command (NaN: none yet); refused_t: when the
  /// newest refused one arrived (experiment time, no earlier than its t_exp; NaN: none), so only a
  /// valid command stamped after that ends the refusal. Returns why the safe action applies (kNone:
  /// apply the command).
  Reason decide(double t, double command_t, double refused_t) {
    Reason r = Reason::kNone;
    if (std::isnan(command_t)) r = std::isnan(refused_t) ? Reason::kNoCommandYet : Reason::kRefused;
    else if (!std::isnan(refused_t) && refused_t >= command_t) r = Reason::kRefused;
    else if (t - command_t >= (static_cast<double>(periods_) - 0.25) * dt_) r = Reason::kDeadline;  // 20 periods at t_k granularity
    entered_ = r != Reason::kNone && r != Reason::kNoCommandYet && last_ != r;
    resumed_ = r == Reason::kNone && last_ != Reason::kNone && last_ != Reason::kNoCommandYet;
    last_ = r;
    return r;
  }
  /// The last decide() entered the safe action for a new reason (kDeadline or kRefused).
  bool entered() const { return entered_; }
  /// The last decide() returned to the command after a deadline or a refusal.
  bool resumed() const { return resumed_; }
  std::uint64_t periods() const { return periods_; }

 private:
  std::uint64_t periods_;
  double dt_;
  Reason last_ = Reason::kNoCommandYet;
  bool entered_ = false, resumed_ = false;
};

}  // namespace teleop::node
