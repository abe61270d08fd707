#pragma once
// SafetySupervisor: the bookkeeping half of a loop core's safety layer (issue 6 §1, §2). It holds
// the safety state and its transitions (time, from, to, reason; the last kTransitionsKept and a
// total), the latched fault (first out-of-bound or non-finite value, with its time and value),
// the time in safe mode, and the fault log: the last fault_log_ticks rows before and at the fault
// (libfranka's ControlException log), kept packed: per row the side's telemetry values, qdot,
// tau_applied (n and P sized, not capacity sized), the state's age and the safety state, by one
// packing function chosen at construction for the side, n and P. Everything is allocated at
// construction; checks, transitions and end_tick allocate nothing. Pure: the time is passed in.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/control/torque_limiter.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/report/telemetry.hpp"

namespace teleop {

enum class SafetyState : std::uint8_t {
  kNormal,         ///< the controller of the thesis runs
  kSafeHold,       ///< slave: input stream ended or lost; hold with damping, adaptation frozen
  kEstimateStale,  ///< master: no fresh theta_ext_hat; the target keeps the last one
  kFault,          ///< latched: hold with damping (or zero torque), everything frozen to the end
};
/// "normal", "safe_hold", "estimate_stale", "fault".
const char* to_string(SafetyState s);

/// Why a fault latched. kNonFinite and kDivergence are the simulator's divergence rule
/// (run.divergence_bound); kLimit is a safe stop on a joint limit (safety.<side>.*); kStale is an
/// arm state older than safety.driver_deadline_periods.
enum class FaultKind : std::uint8_t { kNonFinite, kDivergence, kLimit, kStale };
const char* to_string(FaultKind k);

struct SafetyTransition {
  double t = 0.0;
  SafetyState from = SafetyState::kNormal, to = SafetyState::kNormal;
  std::array<char, 96> reason{};
};

/// One fault-log row: the tick's telemetry plus what telemetry does not carry.
struct FaultLogRow {
  TelemetryRecord rec;   ///< t and the supervisor's side's columns (the others are not copied)
  JointVec qdot;         ///< n entries, as the row's per-joint columns
  JointVec tau_applied;  ///< what reached the arm
  std::uint64_t periods_since_update = 0;
  SafetyState state = SafetyState::kNormal;
};

/// What a measured arm state is checked against (safety.<side>, run.divergence_bound).
struct ArmStateLimits {
  JointVec q_min, q_max, qdot_max;
  double divergence_bound;
  std::uint64_t deadline_periods;  // safety.driver_deadline_periods
  JointVec tau_interaction_max;    // |tau_hum| (2.15) / |tau_ext| (2.16): safety.<side>.tau_interaction_max
  static ArmStateLimits from(const ArmLimitsConfig& side, const ExperimentConfig& cfg);
};
/// The names of one side's measured values in fault messages (thesis terms).
struct ArmStateNames {
  const char *q, *qdot, *tau_interaction;
};

namespace safety_detail {
// Two doubles at once (GCC/Clang vector types: SSE2 compares give -1 where true), for the one-pass
// checks of every tick and the interaction torque's peak.
typedef double V2 __attribute__((vector_size(16)));
typedef long long M2 __attribute__((vector_size(16)));
inline V2 load2(const double* p) {
  V2 r;
  std::memcpy(&r, p, sizeof r);
  return r;
}
inline V2 abs2(V2 v) { return (V2)((M2)v & ~(M2)(V2){-0.0, -0.0}); }  // clears the sign bits

// Every check of check_arm_state passes, in one pass without early exits (the common tick): each
// value finite and within the bound, q in [q_min, q_max], |qdot| <= qdot_max, |tau_interaction| <=
// tau_interaction_max, the state fresh.
// Sound, not exact: true only if every check passes (NaN fails every comparison; min(bound,
// DBL_MAX) makes "<= bound" also "finite", a NaN bound stays NaN); when false, the checks run one
// by one and latch the first fault, if any. N > 0 fixes n == N (unrolled). Inline: every tick.
template <int N>
inline bool arm_state_passes(const ArmState& s, const ArmStateLimits& lim) {
  const double b = std::min(lim.divergence_bound, std::numeric_limits<double>::max());
  bool ok = s.periods_since_update < lim.deadline_periods;
  if constexpr (N == 2) {  // both joints at once
    const auto load = [](const JointVec& v) { return load2(v.data()); };
    const V2 q = load(s.q), aqd = abs2(load(s.qdot)), atau = abs2(load(s.tau_interaction)), bb = {b, b};
    const M2 m = (abs2(q) <= bb) & (aqd <= bb) & (atau <= bb) & (q >= load(lim.q_min)) & (q <= load(lim.q_max)) &
                 (aqd <= load(lim.qdot_max)) & (atau <= load(lim.tau_interaction_max));
    return ok & ((m[0] & m[1]) != 0);
  } else {
    const int n = N > 0 ? N : static_cast<int>(s.q.size());
    for (int i = 0; i < n; ++i) {
      const double q = s.q[i], aqd = std::fabs(s.qdot[i]), atau = std::fabs(s.tau_interaction[i]);
      ok &= (std::fabs(q) <= b) & (aqd <= b) & (atau <= b);
      ok &= (q >= lim.q_min[i]) & (q <= lim.q_max[i]) & (aqd <= lim.qdot_max[i]) & (atau <= lim.tau_interaction_max[i]);
    }
    return ok;
  }
}
}  // namespace safety_detail

/// Every x[0, K) finite and |x| <= bound, in pairs (GCC/Clang vector types: SSE2 compares) and
/// without early exits: |x| <= min(bound, DBL_MAX) is both (NaN fails it). Sound, not exact: a
/// NaN bound passes nothing. The supervisor's checks look at the values one by one only when false.
template <int K>
inline bool all_finite_within(const double* x, double bound) {
  using safety_detail::M2;
  using safety_detail::V2;
  const double b = std::min(bound, std::numeric_limits<double>::max());
  const V2 bb = {b, b};
  M2 m = {-1, -1};
  for (int i = 0; i + 2 <= K; i += 2) m &= safety_detail::abs2(safety_detail::load2(x + i)) <= bb;
  bool ok = (m[0] & m[1]) != 0;
  if constexpr (K % 2 == 1) ok &= std::fabs(x[K - 1]) <= b;
  return ok;
}

class SafetySupervisor {
 public:
  static constexpr std::size_t kTransitionsKept = 64;

  /// log_ticks >= 1 rows of fault log (safety.fault_log_ticks); side picks the log's columns, n
  /// (joints) and p (theta entries) their sizes: every logged row must have them (else std::logic_error).
  SafetySupervisor(std::uint64_t log_ticks, TelemetrySide side, double dt, int n, int p);

  SafetyState state() const { return state_; }
  /// Records a change of state (no-op if `to` is the current state). A latched fault is final.
  void transition(double t, SafetyState to, const char* reason);

  // Checks: each latches the first fault (and enters kFault) and returns true if `v` is bad.
  // `what` names the value in the thesis's terms (q_s, tau_m, theta_ext_hat, ...).
  template <class V>
  bool check_finite_bound(double t, const char* what, const V& v, double bound) {
    if constexpr (V::SizeAtCompileTime != Eigen::Dynamic && (V::Flags & Eigen::DirectAccessBit) != 0 &&
                  V::InnerStrideAtCompileTime == 1)
      if (all_finite_within<V::SizeAtCompileTime>(v.data(), bound)) return false;  // the common tick
    for (int i = 0; i < static_cast<int>(v.size()); ++i) {
      const double x = v(i);
      if (!std::isfinite(x)) return latch(t, FaultKind::kNonFinite, what, i, x, -bound, bound);
      if (std::fabs(x) > bound) return latch(t, FaultKind::kDivergence, what, i, x, -bound, bound);
    }
    return false;
  }
  template <class V, class W>
  bool check_range(double t, const char* what, const V& v, const W& lo, const W& hi) {
    for (int i = 0; i < static_cast<int>(v.size()); ++i)
      if (!(v(i) >= lo(i) && v(i) <= hi(i))) return latch(t, FaultKind::kLimit, what, i, v(i), lo(i), hi(i));
    return false;
  }
  template <class V, class W>
  bool check_abs(double t, const char* what, const V& v, const W& max) {
    for (int i = 0; i < static_cast<int>(v.size()); ++i)
      if (!(std::fabs(v(i)) <= max(i))) return latch(t, FaultKind::kLimit, what, i, v(i), -max(i), max(i));
    return false;
  }
  /// periods >= deadline: the arm's state is stale.
  bool check_stale(double t, std::uint64_t periods, std::uint64_t deadline);
  /// A measured state: the simulator's divergence order first (q, qdot), the interaction torque,
  /// its age, then the joint limits and the interaction torque's bound (a safe stop). The common
  /// tick (all pass) by one inline pass.
  bool check_arm_state(double t, const ArmState& s, const ArmStateLimits& lim, const ArmStateNames& names) {
    const Eigen::Index n = s.q.size();
    const bool sized = n == s.qdot.size() && n == s.tau_interaction.size() && n == lim.q_min.size() &&
                       n == lim.q_max.size() && n == lim.qdot_max.size() && n == lim.tau_interaction_max.size();
    if (sized && (n == 2 ? safety_detail::arm_state_passes<2>(s, lim) : safety_detail::arm_state_passes<0>(s, lim))) {
      note_interaction(s.tau_interaction);
      return false;
    }
    const bool bad = check_arm_state_each(t, s, lim, names);
    if (!bad && sized) note_interaction(s.tau_interaction);  // the one pass is sound, not exact
    return bad;
  }
  /// The largest |tau_interaction| per joint of the states that passed (N m): what the bound
  /// safety.<side>.tau_interaction_max is measured against (0 before the first).
  const JointVec& tau_interaction_seen_max() const { return tau_interaction_seen_; }

  /// No command this tick: the arm's state is at or past the driver deadline (periods_since_update
  /// >= deadline_periods), so nothing closed-loop can be computed from it (a hold from a frozen
  /// reading is open loop, and each command would reset the driver's own deadline). The driver's
  /// deadline safe action then takes over with the arm's fresh state. Counted (commands_withheld).
  bool withhold_command(const ArmState& s, const ArmStateLimits& lim) {
    const bool stale = s.periods_since_update >= lim.deadline_periods;
    withheld_ += stale ? 1u : 0u;
    return stale;
  }
  std::uint64_t commands_withheld() const { return withheld_; }

  bool faulted() const { return fault_.latched; }
  /// The simulator's divergence rule fired (non-finite, or above run.divergence_bound).
  bool diverged() const {
    return fault_.latched && (fault_.kind == FaultKind::kNonFinite || fault_.kind == FaultKind::kDivergence);
  }
  /// "" or "tau_s[1] = 1.9e+22 at t = 0.5 s (bound 1000)" (the simulator's divergence format).
  const std::string& fault() const { return message_; }
  double fault_time() const { return fault_.t; }

  /// Once per tick, after the command was written: time in safe mode, and the fault log (kept
  /// until the fault, then frozen so it ends with the faulting tick).
  void end_tick(const FaultLogRow& row);
  /// The same from the tick's parts: its row, the arm state read and the torque written (the
  /// loop cores' call, every tick: inline, the row packed by one call).
  void end_tick(const TelemetryRecord& rec, const ArmState& measured, const JointVec& tau_applied) {
    if (state_ != SafetyState::kNormal) ++safe_ticks_;
    if (!log_frozen_) (this->*log_row_)(rec, measured.qdot, tau_applied, measured.periods_since_update, state_);
  }
  /// Doubles per packed log row: the side's telemetry columns, then qdot and tau_applied (n each).
  std::size_t log_row_width() const { return width_; }

  std::uint64_t transitions() const { return transitions_total_; }
  /// The latest transition (a default one before any).
  const SafetyTransition& last_transition() const;
  std::uint64_t safe_mode_ticks() const { return safe_ticks_; }
  /// Rows in the fault log, oldest first (copied; for reports and tests, not for the loop).
  std::vector<FaultLogRow> fault_log() const;

  /// state, transitions_total, transitions [{t, from, to, reason}], safe_mode_ticks, safe_mode_s,
  /// fault (null or {t, kind, what, joint, value, bound, message}), fault_log (null or
  /// {columns, rows}).
  nlohmann::json to_json() const;
  /// to_json() plus the limiter's saturated_ticks, tau_max and rate keys, and the arm state's
  /// tau_interaction_max (the bound) and tau_interaction_seen_max.
  nlohmann::json to_json(const TorqueLimiter& limiter, const ArmStateLimits& limits) const;

 private:
  struct Fault {
    bool latched = false;
    double t = 0.0;
    FaultKind kind = FaultKind::kNonFinite;
    const char* what = "";
    int index = 0;
    double value = 0.0, lo = 0.0, hi = 0.0;
  };
  bool latch(double t, FaultKind kind, const char* what, int index, double value, double lo, double hi);
  // check_arm_state's checks one by one: the first bad value latches.
  bool check_arm_state_each(double t, const ArmState& s, const ArmStateLimits& lim, const ArmStateNames& names);
  // One row into the log, the sizes checked (else std::logic_error); N > 0 fixes n == N, P > 0 p == P.
  using LogRow = void (SafetySupervisor::*)(const TelemetryRecord&, const JointVec&, const JointVec&, std::uint64_t,
                                            SafetyState);
  template <int N, int P, TelemetrySide S>
  void log_row_n(const TelemetryRecord& rec, const JointVec& qdot, const JointVec& tau_applied, std::uint64_t periods,
                 SafetyState state);
  [[noreturn]] void throw_row_sizes(int n, int p, int n_qdot, int n_tau) const;
  std::size_t log_size() const { return log_full_ ? log_rows_ : log_next_ / stride_; }
  std::size_t first_log_row() const { return log_full_ ? log_next_ / stride_ : 0; }  // the oldest row's index

  TelemetrySide side_;
  double dt_;
  SafetyState state_ = SafetyState::kNormal;
  std::array<SafetyTransition, kTransitionsKept> transitions_{};
  std::uint64_t transitions_total_ = 0;
  std::uint64_t safe_ticks_ = 0;
  std::uint64_t withheld_ = 0;  // ticks without a command (withhold_command)
  Fault fault_;
  std::string message_;
  int n_, p_;
  std::size_t columns_;                 // the side's telemetry columns (TelemetryWriter::columns)
  std::size_t width_;                   // columns_ + 2 n_
  std::size_t stride_;                  // width_ + 2: periods_since_update (its bits), the state
  std::size_t log_rows_;                // safety.fault_log_ticks
  std::vector<double> log_values_;      // log_rows_ rows of stride_
  std::size_t log_end_;                 // log_values_.size()
  std::size_t log_next_ = 0;            // offset of the next row in log_values_
  bool log_full_ = false;               // the ring wrapped: log_rows_ rows kept, else log_next_ / stride_
  bool log_frozen_ = false;
  LogRow log_row_;
  JointVec tau_interaction_seen_;  // tau_interaction_seen_max(); declared last (the hot members keep their offsets)

  // A passed state's (finite, n = tau_interaction_seen_'s size): the largest |tau| per joint so far.
  void note_interaction(const JointVec& tau) {
    const Eigen::Index n = tau.size();
    double* seen = tau_interaction_seen_.data();
    if (n == 2) {  // one SSE2 max of the two |tau|
      const safety_detail::V2 a = safety_detail::abs2(safety_detail::load2(tau.data())), m = safety_detail::load2(seen);
      const safety_detail::V2 r = a > m ? a : m;
      std::memcpy(seen, &r, sizeof r);
      return;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      const double a = std::fabs(tau[i]);
      if (a > seen[i]) seen[i] = a;
    }
  }
};

}  // namespace teleop
