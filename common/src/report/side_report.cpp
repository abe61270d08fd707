#include "teleop/report/side_report.hpp"

#include <algorithm>

#include "teleop/report/row_columns.hpp"

namespace teleop {

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

namespace {
template <class V>  // std::array or a run-time-sized Eigen vector
nlohmann::json json_array(const V& a) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < static_cast<int>(a.size()); ++i) j.push_back(json_number(a[i]));
  return j;
}
nlohmann::json range_json(const std::array<RunningStats, kMaxJoints>& s, int n) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < n; ++i) j.push_back({json_number(s[i].min()), json_number(s[i].max())});
  return j;
}
}  // namespace

void ErrorStats::add(double t, const J& e, double dt) { n_ == 2 ? add_n<2>(t, e, dt) : add_n<0>(t, e, dt); }

template <int N>  // N > 0: n_ == N (unrolled)
void ErrorStats::add_n(double t, const J& e, double dt) {
  const int n = N > 0 ? N : n_;
  const bool in_window = t >= window_start_;
  for (int j = 0; j < n; ++j) {
    const double a = std::fabs(e[j]);
    if (in_window) window_[j].add(a);  // rms(|e|) = rms(e); max = max |e|
    const bool settled = a < threshold_;  // false for NaN
    settled_now_[j] = settled;
    if (!settled) settle_[j] = t + dt;  // earliest candidate: the next step
  }
}

nlohmann::json ErrorStats::rms_json() const {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < n_; ++i) j.push_back(json_number(window_[i].rms()));
  return j;
}
nlohmann::json ErrorStats::max_abs_json() const {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < n_; ++i) j.push_back(json_number(window_[i].max()));
  return j;
}
nlohmann::json ErrorStats::settle_json() const {
  nlohmann::json j = nlohmann::json::array();
  for (int k = 0; k < n_; ++k) j.push_back(settled_now_[k] ? json_number(settle_[k]) : nlohmann::json(nullptr));
  return j;
}

nlohmann::json DelayReport::to_json() const {
  return {{"requested_mean_s", json_number(requested.mean())},
          {"requested_max_s", json_number(requested.max())},
          {"effective_mean_s", json_number(effective.mean())},
          {"effective_max_s", json_number(effective.max())},
          {"lost", lost},
          {"dropped_stale", dropped_stale}};
}

MasterReport::MasterReport(const RunConfig& run, int n)
    : window_start_(run.duration_s - run.window_s),
      n_(n),
      e_pm_(window_start_, run.settle_threshold, n),
      tau_m_peak_(JointVec::Zero(n)) {}

void MasterReport::observe(const TelemetryRecord& r, double dt) { n_ == 2 ? observe_n<2>(r, dt) : observe_n<0>(r, dt); }

template <int N>  // N > 0: n_ == N (unrolled)
void MasterReport::observe_n(const TelemetryRecord& r, double dt) {
  const int n = N > 0 ? N : n_;
  e_pm_.add_n<N>(r.t, r.e_pm, dt);
  const bool in_window = r.t >= window_start_;
  for (int j = 0; j < n; ++j) {
    if (in_window) q_d_window_[j].add(r.q_d[j]);
    tau_m_peak_[j] = std::max(tau_m_peak_[j], std::fabs(r.tau_m[j]));
  }
  delay_bwd.effective.add(r.delay_bwd_eff);
  set_column(theta_final_, r.theta_m_hat);  // the finals only: a whole row is n- and P-sized
  theta_ext_final_ = r.theta_ext_rx;
}

nlohmann::json MasterReport::to_json() const {
  return {{"e_pm_rms", e_pm_.rms_json()},           {"e_pm_max_abs", e_pm_.max_abs_json()},
          {"e_pm_settle_s", e_pm_.settle_json()},   {"q_d_range", range_json(q_d_window_, n_)},
          {"theta_m_final", json_array(theta_final_)}, {"theta_ext_rx_final", json_array(theta_ext_final_)},
          {"tau_m_peak", json_array(tau_m_peak_)},  {"delay_bwd", delay_bwd.to_json()}};
}

SlaveReport::SlaveReport(const RunConfig& run, int n)
    : window_start_(run.duration_s - run.window_s),
      n_(n),
      e_ps_(window_start_, run.settle_threshold, n),
      tau_s_peak_(JointVec::Zero(n)) {}

void SlaveReport::observe(const TelemetryRecord& r, double dt) { n_ == 2 ? observe_n<2>(r, dt) : observe_n<0>(r, dt); }

template <int N>  // N > 0: n_ == N (unrolled)
void SlaveReport::observe_n(const TelemetryRecord& r, double dt) {
  const int n = N > 0 ? N : n_;
  e_ps_.add_n<N>(r.t, r.e_ps, dt);
  const bool in_window = r.t >= window_start_;
  for (int j = 0; j < n; ++j) {
    if (in_window) q_s_window_[j].add(r.q_s[j]);
    tau_s_peak_[j] = std::max(tau_s_peak_[j], std::fabs(r.tau_s[j]));
  }
  delay_fwd.effective.add(r.delay_fwd_eff);
  set_column(theta_final_, r.theta_s_hat);
  theta_ext_final_ = r.theta_ext_hat;
}

nlohmann::json SlaveReport::to_json() const {
  return {{"e_ps_rms", e_ps_.rms_json()},         {"e_ps_max_abs", e_ps_.max_abs_json()},
          {"e_ps_settle_s", e_ps_.settle_json()}, {"q_s_range", range_json(q_s_window_, n_)},
          {"theta_ext_final", json_array(theta_ext_final_)}, {"theta_s_final", json_array(theta_final_)},
          {"tau_s_peak", json_array(tau_s_peak_)}, {"delay_fwd", delay_fwd.to_json()}};
}

}  // namespace teleop
