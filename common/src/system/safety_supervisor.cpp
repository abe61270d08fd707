#include "teleop/system/safety_supervisor.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "teleop/report/pack_side.hpp"
#include "teleop/report/packed_values.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/util/array_eigen.hpp"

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

SafetySupervisor::SafetySupervisor(std::uint64_t log_ticks, TelemetrySide side, double dt, int n, int p)
    : side_(side),
      dt_(dt),
      n_(n),
      p_(p),
      columns_(TelemetryWriter::columns(side, n, p).size()),
      width_(columns_ + 2 * static_cast<std::size_t>(n)),
      stride_(width_ + 2),
      log_rows_(static_cast<std::size_t>(log_ticks < 1 ? 1 : log_ticks)),
      log_values_(log_rows_ * stride_),
      log_end_(log_values_.size()),
      tau_interaction_seen_(JointVec::Zero(n < 1 || n > kMaxJoints ? 1 : n)) {
  if (side == TelemetrySide::kBoth) throw std::invalid_argument("SafetySupervisor: the log is one side's");
  if (n < 1 || n > kMaxJoints || p < 0 || p > kMaxArmParams)
    throw std::invalid_argument("SafetySupervisor: n = " + std::to_string(n) + ", p = " + std::to_string(p) +
                                " outside [1, " + std::to_string(kMaxJoints) + "], [0, " +
                                std::to_string(kMaxArmParams) + "]");
  message_.reserve(256);  // the fault message is formatted into it without allocating
  // The row's packing for this side, n and P: (2, 5) the two-link arm, (2, run time), run time.
  const bool master = side == TelemetrySide::kMaster;
  if (n == 2 && p == 5)
    log_row_ = master ? &SafetySupervisor::log_row_n<2, 5, TelemetrySide::kMaster>
                      : &SafetySupervisor::log_row_n<2, 5, TelemetrySide::kSlave>;
  else if (n == 2)
    log_row_ = master ? &SafetySupervisor::log_row_n<2, 0, TelemetrySide::kMaster>
                      : &SafetySupervisor::log_row_n<2, 0, TelemetrySide::kSlave>;
  else
    log_row_ = master ? &SafetySupervisor::log_row_n<0, 0, TelemetrySide::kMaster>
                      : &SafetySupervisor::log_row_n<0, 0, TelemetrySide::kSlave>;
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
  return {to_joint_vec(side.q_min),         to_joint_vec(side.q_max),
          to_joint_vec(side.qdot_max),      cfg.run.divergence_bound,
          cfg.safety.driver_deadline_periods, to_joint_vec(side.tau_interaction_max)};
}

bool SafetySupervisor::check_arm_state_each(double t, const ArmState& s, const ArmStateLimits& lim,
                                            const ArmStateNames& n) {
  return check_finite_bound(t, n.q, s.q, lim.divergence_bound) ||
         check_finite_bound(t, n.qdot, s.qdot, lim.divergence_bound) ||
         check_finite_bound(t, n.tau_interaction, s.tau_interaction, lim.divergence_bound) ||
         check_stale(t, s.periods_since_update, lim.deadline_periods) || check_range(t, n.q, s.q, lim.q_min, lim.q_max) ||
         check_abs(t, n.qdot, s.qdot, lim.qdot_max) ||
         check_abs(t, n.tau_interaction, s.tau_interaction, lim.tau_interaction_max);
}

void SafetySupervisor::throw_row_sizes(int n, int p, int n_qdot, int n_tau) const {
  throw std::logic_error("SafetySupervisor: a fault-log row of " + std::to_string(n) + " joints, " +
                         std::to_string(p) + " parameters, qdot " + std::to_string(n_qdot) + ", tau " +
                         std::to_string(n_tau) + "; the log's are " + std::to_string(n_) + " and " +
                         std::to_string(p_));
}

template <int N, int P, TelemetrySide S>
void SafetySupervisor::log_row_n(const TelemetryRecord& rec, const JointVec& qdot, const JointVec& tau_applied,
                                 std::uint64_t periods, SafetyState state) {
  const auto& q = S == TelemetrySide::kSlave ? rec.q_s : rec.q_m;  // the row's sizes: this side's n_ and p_
  const auto& theta = S == TelemetrySide::kSlave ? rec.theta_s_hat : rec.theta_m_hat;
  const Eigen::Index n = N > 0 ? N : n_, p = P > 0 ? P : p_;  // N, P: n_ and p_ (chosen so at construction)
  // rec.joints() and rec.params() are q_m's and theta_m_hat's sizes: one branch for the six.
  if (((rec.q_m.size() ^ n) | (q.size() ^ n) | (rec.theta_m_hat.size() ^ p) | (theta.size() ^ p) |
       (qdot.size() ^ n) | (tau_applied.size() ^ n)) != 0)
    throw_row_sizes(static_cast<int>(q.size()), static_cast<int>(theta.size()), static_cast<int>(qdot.size()),
                    static_cast<int>(tau_applied.size()));
  double* const row = log_values_.data() + log_next_;
  double* d = pack_side_s<N, P, S>(rec, row);  // columns_ values (the sizes checked above)
  d = pack_values<N>(pack_values<N>(d, qdot, static_cast<int>(n)), tau_applied, static_cast<int>(n));
  std::memcpy(d, &periods, sizeof periods);  // its bits: read back exactly
  d[1] = static_cast<double>(state);
  log_next_ += stride_;
  if (log_next_ == log_end_) {
    log_next_ = 0;
    log_full_ = true;
  }
  if (fault_.latched) log_frozen_ = true;  // the log ends with the faulting tick
}

void SafetySupervisor::end_tick(const FaultLogRow& row) {
  if (state_ != SafetyState::kNormal) ++safe_ticks_;
  if (!log_frozen_) (this->*log_row_)(row.rec, row.qdot, row.tau_applied, row.periods_since_update, row.state);
}

namespace {
std::uint64_t logged_periods(const double* v) {  // the bits log_row_n stored
  std::uint64_t p;
  std::memcpy(&p, v, sizeof p);
  return p;
}
SafetyState logged_state(const double* v) { return static_cast<SafetyState>(static_cast<int>(*v)); }
}  // namespace

std::vector<FaultLogRow> SafetySupervisor::fault_log() const {
  std::vector<FaultLogRow> rows;
  const std::size_t size = log_size(), first = first_log_row();
  rows.reserve(size);
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t k = (first + i) % log_rows_;
    const double* v = log_values_.data() + k * stride_;
    FaultLogRow r;
    r.rec = TelemetryRecord(n_, p_);
    TelemetryWriter::assign_values(r.rec, side_, v, columns_);
    r.qdot = Eigen::Map<const JointVec>(v + columns_, n_);
    r.tau_applied = Eigen::Map<const JointVec>(v + columns_ + n_, n_);
    r.periods_since_update = logged_periods(v + width_);
    r.state = logged_state(v + width_ + 1);
    rows.push_back(std::move(r));
  }
  return rows;
}

nlohmann::json SafetySupervisor::to_json(const TorqueLimiter& limiter, const ArmStateLimits& limits) const {
  nlohmann::json j = to_json();
  j["saturated_ticks"] = limiter.saturated();
  j["commands_withheld"] = withheld_;
  j["tau_max"] = nlohmann::json::array();
  for (int i = 0; i < limiter.tau_max().size(); ++i) j["tau_max"].push_back(limiter.tau_max()(i));
  j["limit_rate"] = limiter.limit_rate();
  j["tau_cutoff_hz"] = limiter.cutoff_hz();
  j["tau_rate_max"] = nlohmann::json::array();
  j["tau_rate_seen_max"] = nlohmann::json::array();
  const JointVec seen = limiter.rate_seen_max();
  for (int i = 0; i < limiter.tau_max().size(); ++i) {
    j["tau_rate_max"].push_back(limiter.tau_rate_max()(i));
    j["tau_rate_seen_max"].push_back(seen(i));
  }
  j["rate_over_ticks"] = limiter.rate_over();
  j["tau_interaction_max"] = nlohmann::json::array();
  j["tau_interaction_seen_max"] = nlohmann::json::array();
  for (int i = 0; i < limits.tau_interaction_max.size(); ++i) j["tau_interaction_max"].push_back(limits.tau_interaction_max(i));
  for (int i = 0; i < tau_interaction_seen_.size(); ++i) j["tau_interaction_seen_max"].push_back(tau_interaction_seen_(i));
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
  std::vector<std::string> cols = TelemetryWriter::columns(side_, n_, p_);
  for (int i = 1; i <= n_; ++i) cols.push_back("qdot_" + std::to_string(i));
  for (int i = 1; i <= n_; ++i) cols.push_back("tau_applied_" + std::to_string(i));
  cols.push_back("periods_since_update");
  cols.push_back("state");
  nlohmann::json rows = nlohmann::json::array();
  const std::size_t size = log_size(), first = first_log_row();
  for (std::size_t i = 0; i < size; ++i) {
    const std::size_t k = (first + i) % log_rows_;
    const double* v = log_values_.data() + k * stride_;
    nlohmann::json row = nlohmann::json::array();
    for (std::size_t c = 0; c < width_; ++c) row.push_back(json_number(v[c]));
    row.push_back(logged_periods(v + width_));
    row.push_back(to_string(logged_state(v + width_ + 1)));
    rows.push_back(std::move(row));
  }
  j["fault_log"] = {{"columns", cols}, {"rows", std::move(rows)}};
  return j;
}

}  // namespace teleop
