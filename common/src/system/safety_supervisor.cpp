#include "teleop/system/safety_supervisor.hpp"

#include <cstdio>
#include <cstring>

#include "teleop/report/side_report.hpp"
#include "teleop/util/array_eigen.hpp"
#include "teleop/util/bounded_copy.hpp"

namespace teleop {

const char* to_string(SafetyState s) {
  switch (s) {
    case SafetyState::kNormal: return "normal";
    case SafetyState::kSafeHold: return "safe_hold";
    case SafetyState::kEstimateStale: return "estimate_stale";
    case SafetyState::kFault: return "fault";
  }
  return "unknown";
}

const char* to_string(FaultKind k) {
  switch (k) {
    case FaultKind::kNonFinite: return "non_finite";
    case FaultKind::kDivergence: return "divergence";
    case FaultKind::kLimit: return "limit";
    case FaultKind::kStale: return "stale_state";
  }
  return "unknown";
}

SafetySupervisor::SafetySupervisor(std::uint64_t log_ticks, TelemetrySide side, double dt)
    : side_(side), dt_(dt), log_(static_cast<std::size_t>(log_ticks < 1 ? 1 : log_ticks)) {
  message_.reserve(256);  // the fault message is formatted into it without allocating
}

void SafetySupervisor::transition(double t, SafetyState to, const char* reason) {
  if (to == state_ || state_ == SafetyState::kFault) return;
  SafetyTransition& tr = transitions_[transitions_total_ % kTransitionsKept];
  tr.t = t;
  tr.from = state_;
  tr.to = to;
  std::snprintf(tr.reason.data(), tr.reason.size(), "%s", reason ? reason : "");
  ++transitions_total_;
  state_ = to;
}

const SafetyTransition& SafetySupervisor::last_transition() const {
  static const SafetyTransition kNone{};
  return transitions_total_ ? transitions_[(transitions_total_ - 1) % kTransitionsKept] : kNone;
}

bool SafetySupervisor::latch(double t, FaultKind kind, const char* what, int index, double value, double lo,
                             double hi) {
  if (fault_.latched) return true;
  fault_ = {true, t, kind, what, index, value, lo, hi};
  char buf[256];
  // The simulator's divergence format ("name[j] = x at t = T s (bound B)"), 1-based joints.
  if (kind == FaultKind::kLimit)
    std::snprintf(buf, sizeof buf, "%s[%d] = %g at t = %g s (limit [%g, %g])", what, index + 1, value, t, lo, hi);
  else if (kind == FaultKind::kStale)
    std::snprintf(buf, sizeof buf, "%s = %g periods at t = %g s (deadline %g)", what, value, t, hi);
  else
    std::snprintf(buf, sizeof buf, "%s[%d] = %g at t = %g s (bound %g)", what, index + 1, value, t, hi);
  message_.assign(buf);
  char reason[96];
  std::snprintf(reason, sizeof reason, "%s: %s", to_string(kind), what);
  transition(t, SafetyState::kFault, reason);
  return true;
}

bool SafetySupervisor::check_stale(double t, std::uint64_t periods, std::uint64_t deadline) {
  if (periods < deadline) return false;
  return latch(t, FaultKind::kStale, "arm_state_age", 0, static_cast<double>(periods), 0.0,
               static_cast<double>(deadline));
}

ArmStateLimits ArmStateLimits::from(const ArmLimitsConfig& side, const ExperimentConfig& cfg) {
  return {to_joint_vec(side.q_min), to_joint_vec(side.q_max), to_joint_vec(side.qdot_max), cfg.run.divergence_bound,
          cfg.safety.driver_deadline_periods};
}

bool SafetySupervisor::check_arm_state(double t, const ArmState& s, const ArmStateLimits& lim,
                                       const ArmStateNames& n) {
  return check_finite_bound(t, n.q, s.q, lim.divergence_bound) ||
         check_finite_bound(t, n.qdot, s.qdot, lim.divergence_bound) ||
         check_finite_bound(t, n.tau_interaction, s.tau_interaction, lim.divergence_bound) ||
         check_stale(t, s.periods_since_update, lim.deadline_periods) || check_range(t, n.q, s.q, lim.q_min, lim.q_max) ||
         check_abs(t, n.qdot, s.qdot, lim.qdot_max);
}

void SafetySupervisor::end_tick(const FaultLogRow& row) {
  if (state_ != SafetyState::kNormal) ++safe_ticks_;
  if (log_frozen_) return;
  if (&log_[log_next_] != &row) log_[log_next_] = row;  // end_tick(rec, ...) wrote it in place
  log_next_ = (log_next_ + 1) % log_.size();
  if (log_size_ < log_.size()) ++log_size_;
  if (fault_.latched) log_frozen_ = true;  // the log ends with the faulting tick
}

void SafetySupervisor::end_tick(const TelemetryRecord& rec, const ArmState& measured, const JointVec& tau) {
  if (log_frozen_) {  // as end_tick(row), without assembling a row nobody keeps
    if (state_ != SafetyState::kNormal) ++safe_ticks_;
    return;
  }
  FaultLogRow& row = log_[log_next_];  // written in place: a row is n- and P-sized
  take_columns(row.rec, rec, side_);  // the columns the log reports (t and this side's)
  assign_bounded(row.qdot, measured.qdot);  // capacity-bounded: no allocation
  assign_bounded(row.tau_applied, tau);
  row.periods_since_update = measured.periods_since_update;
  row.state = state_;
  end_tick(row);
}

std::vector<FaultLogRow> SafetySupervisor::fault_log() const {
  std::vector<FaultLogRow> rows;
  rows.reserve(log_size_);
  const std::size_t first = (log_next_ + log_.size() - log_size_) % log_.size();
  for (std::size_t i = 0; i < log_size_; ++i) rows.push_back(log_[(first + i) % log_.size()]);
  return rows;
}

nlohmann::json SafetySupervisor::to_json(const TorqueLimiter& limiter) const {
  nlohmann::json j = to_json();
  j["saturated_ticks"] = limiter.saturated();
  j["tau_max"] = nlohmann::json::array();
  for (int i = 0; i < limiter.tau_max().size(); ++i) j["tau_max"].push_back(limiter.tau_max()(i));
  return j;
}

nlohmann::json SafetySupervisor::to_json() const {
  nlohmann::json j;
  j["state"] = to_string(state_);
  j["transitions_total"] = transitions_total_;
  nlohmann::json list = nlohmann::json::array();
  const std::uint64_t kept = transitions_total_ < kTransitionsKept ? transitions_total_ : kTransitionsKept;
  for (std::uint64_t i = transitions_total_ - kept; i < transitions_total_; ++i) {
    const SafetyTransition& tr = transitions_[i % kTransitionsKept];
    list.push_back({{"t", tr.t}, {"from", to_string(tr.from)}, {"to", to_string(tr.to)}, {"reason", tr.reason.data()}});
  }
  j["transitions"] = std::move(list);
  j["safe_mode_ticks"] = safe_ticks_;
  j["safe_mode_s"] = static_cast<double>(safe_ticks_) * dt_;
  j["faulted"] = fault_.latched;
  if (!fault_.latched) {
    j["fault"] = nullptr;
    j["fault_log"] = nullptr;
    return j;
  }
  j["fault"] = {{"t", fault_.t},
                {"kind", to_string(fault_.kind)},
                {"what", fault_.what},
                {"joint", fault_.kind == FaultKind::kStale ? nlohmann::json(nullptr) : nlohmann::json(fault_.index + 1)},
                {"value", json_number(fault_.value)},
                {"bound", {json_number(fault_.lo), json_number(fault_.hi)}},
                {"message", message_}};
  const std::vector<FaultLogRow> log = fault_log();
  // Sizes from this side's columns (the log copies only those).
  const TelemetryRecord* r0 = log.empty() ? nullptr : &log.front().rec;
  const bool slave = side_ == TelemetrySide::kSlave;
  const int n = !r0 ? 0 : static_cast<int>(slave ? r0->q_s.size() : r0->q_m.size());
  const int p = !r0 ? 0 : static_cast<int>(slave ? r0->theta_s_hat.size() : r0->theta_m_hat.size());
  std::vector<std::string> cols = TelemetryWriter::columns(side_, n, p);
  for (int i = 1; i <= n; ++i) cols.push_back("qdot_" + std::to_string(i));
  for (int i = 1; i <= n; ++i) cols.push_back("tau_applied_" + std::to_string(i));
  cols.push_back("periods_since_update");
  cols.push_back("state");
  nlohmann::json rows = nlohmann::json::array();
  for (const FaultLogRow& r : log) {
    nlohmann::json row = nlohmann::json::array();
    for (double x : TelemetryWriter::values(r.rec, side_)) row.push_back(json_number(x));
    for (double x : r.qdot) row.push_back(json_number(x));
    for (double x : r.tau_applied) row.push_back(json_number(x));
    row.push_back(r.periods_since_update);
    row.push_back(to_string(r.state));
    rows.push_back(std::move(row));
  }
  j["fault_log"] = {{"columns", cols}, {"rows", std::move(rows)}};
  return j;
}

}  // namespace teleop
