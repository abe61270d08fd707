#pragma once
// Run summaries of each side, accumulated at every control step (not only decimated rows).
// "Final window" = the last window_s seconds of the configured duration.
#include <array>
#include <cmath>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "teleop/config/experiment_config.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/util/running_stats.hpp"

namespace teleop {

/// Tracking error statistics per joint: rms and max |e| over the final window, and the settling
/// time (first time after which |e| < threshold for the rest of the run).
class ErrorStats {
 public:
  using J = JointVec;
  /// n joints (1 <= n <= kMaxJoints).
  ErrorStats(double window_start, double threshold, int n) : window_start_(window_start), threshold_(threshold), n_(n) {
    settle_.fill(0.0);
    settled_now_.fill(true);
  }
  void add(double t, const J& e, double dt);
  template <int N>  // add() with n == N (N > 0) or n at run time (N == 0)
  void add_n(double t, const J& e, double dt);
  nlohmann::json rms_json() const;
  nlohmann::json max_abs_json() const;
  nlohmann::json settle_json() const;  // null entries where the error never settled

 private:
  double window_start_, threshold_;
  int n_;
  std::array<RunningStats, kMaxJoints> window_;  // the first n_ are used
  std::array<double, kMaxJoints> settle_;        // time after the last violation
  std::array<bool, kMaxJoints> settled_now_;
};

/// Delay statistics of one direction: requested per-sample delays, effective delay (age of the
/// sample in use at each control step), losses and stale drops.
struct DelayReport {
  RunningStats requested, effective;
  std::uint64_t lost = 0, dropped_stale = 0;
  nlohmann::json to_json() const;
};

class MasterReport {
 public:
  /// n joints of the arm model.
  MasterReport(const RunConfig& run, int n);
  void observe(const TelemetryRecord& r, double dt);
  DelayReport delay_bwd;
  /// Keys: e_pm_rms, e_pm_max_abs, e_pm_settle_s, q_d_range, theta_m_final, theta_ext_rx_final,
  /// tau_m_peak, delay_bwd. `last` is the row observed last: the finals are its theta_m_hat and
  /// theta_ext_rx (the loop core passes its own row: nothing is copied per tick for them).
  nlohmann::json to_json(const TelemetryRecord& last) const;

 private:
  template <int N>
  void observe_n(const TelemetryRecord& r, double dt);
  double window_start_;
  int n_;
  ErrorStats e_pm_;
  std::array<RunningStats, kMaxJoints> q_d_window_;  // the first n_ are used
  JointVec tau_m_peak_;
  bool observed_ = false;  // a row was observed (else the finals are [] and zeros, as before any row)
};

class SlaveReport {
 public:
  SlaveReport(const RunConfig& run, int n);
  void observe(const TelemetryRecord& r, double dt);
  DelayReport delay_fwd;
  /// Keys: e_ps_rms, e_ps_max_abs, e_ps_settle_s, q_s_range, theta_ext_final, theta_s_final,
  /// tau_s_peak, delay_fwd. `last` is the row observed last: the finals are its theta_ext_hat and
  /// theta_s_hat (the loop core passes its own row).
  nlohmann::json to_json(const TelemetryRecord& last) const;

 private:
  template <int N>
  void observe_n(const TelemetryRecord& r, double dt);
  double window_start_;
  int n_;
  ErrorStats e_ps_;
  std::array<RunningStats, kMaxJoints> q_s_window_;  // the first n_ are used
  JointVec tau_s_peak_;
  bool observed_ = false;
};

/// NaN/inf become JSON null.
nlohmann::json json_number(double v);

}  // namespace teleop
