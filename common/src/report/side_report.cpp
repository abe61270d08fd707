#include "teleop/report/side_report.hpp"

#include <algorithm>

#if defined(__SSE2__)
#include <emmintrin.h>  // the x86-64 baseline
#endif

namespace teleop {

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

namespace {
template <class V>  // std::array or a run-time-sized Eigen vector
nlohmann::json json_array(const V& a) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < static_cast<int>(a.size()); ++i) j.push_back(json_number(a[i]));
  return j;
}
// The finals of the row observed last: before any row, [] and three zeros.
nlohmann::json theta_final_json(bool observed, const ParamVec& theta) {
  return observed ? json_array(theta) : nlohmann::json::array();
}
nlohmann::json theta_ext_final_json(bool observed, const std::array<double, kEnvParams>& theta) {
  return json_array(observed ? theta : std::array<double, kEnvParams>{});
}
// max(peak, |x|) per joint: n = 2 by one SSE2 pair (maxpd(|x|, peak) keeps peak for a NaN, as
// std::max(peak, |x|) does: the same bits), any other n one by one.
template <int N>
void update_peak(JointVec& peak, const JointVec& x, int n) {
#if defined(__SSE2__)
  if constexpr (N == 2) {
    const __m128d a = _mm_andnot_pd(_mm_set1_pd(-0.0), _mm_loadu_pd(x.data()));
    _mm_storeu_pd(peak.data(), _mm_max_pd(a, _mm_loadu_pd(peak.data())));
    return;
  }
#endif
  for (int j = 0; j < (N > 0 ? N : n); ++j) peak[j] = std::max(peak[j], std::fabs(x[j]));
}
nlohmann::json range_json(const std::array<RunningStats, kMaxJoints>& s, int n) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < n; ++i) j.push_back({json_number(s[i].min()), json_number(s[i].max())});
  return j;
}
// The final window's start: halfway between the last tick before it and its first tick, the first k with
// k / rate_hz >= duration_s - window_s in exact arithmetic (t = k dt rounds: a one-period window read as
// t >= duration_s - window_s lost its only tick at 3 Hz), so a window of m periods holds m ticks.
double final_window_start(const RunConfig& run) {
  const double x = (run.duration_s - run.window_s) * run.rate_hz;  // ticks before the window
  const double first = std::ceil(x - 1e-12 * std::max(1.0, std::fabs(x)));
  return (first - 0.5) / run.rate_hz;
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
    : window_start_(final_window_start(run)),
      n_(n),
      e_pm_(window_start_, run.settle_threshold, n),
      tau_m_peak_(JointVec::Zero(n)) {}

void MasterReport::observe(const TelemetryRecord& r, double dt) { n_ == 2 ? observe_n<2>(r, dt) : observe_n<0>(r, dt); }

template <int N>  // N > 0: n_ == N (unrolled)
void MasterReport::observe_n(const TelemetryRecord& r, double dt) {
  const int n = N > 0 ? N : n_;
  e_pm_.add_n<N>(r.t, r.e_pm, dt);
  const bool in_window = r.t >= window_start_;
  if (in_window)
    for (int j = 0; j < n; ++j) q_d_window_[j].add(r.q_d[j]);
  update_peak<N>(tau_m_peak_, r.tau_m, n);
  delay_bwd.effective.add(r.delay_bwd_eff);
  observed_ = true;  // the finals: to_json(last)
}

nlohmann::json MasterReport::to_json(const TelemetryRecord& last) const {
  return {{"e_pm_rms", e_pm_.rms_json()},           {"e_pm_max_abs", e_pm_.max_abs_json()},
          {"e_pm_settle_s", e_pm_.settle_json()},   {"q_d_range", range_json(q_d_window_, n_)},
          {"theta_m_final", theta_final_json(observed_, last.theta_m_hat)},
          {"theta_ext_rx_final", theta_ext_final_json(observed_, last.theta_ext_rx)},
          {"tau_m_peak", json_array(tau_m_peak_)},  {"delay_bwd", delay_bwd.to_json()}};
}

SlaveReport::SlaveReport(const RunConfig& run, int n)
    : window_start_(final_window_start(run)),
      n_(n),
      e_ps_(window_start_, run.settle_threshold, n),
      tau_s_peak_(JointVec::Zero(n)) {}

void SlaveReport::observe(const TelemetryRecord& r, double dt) { n_ == 2 ? observe_n<2>(r, dt) : observe_n<0>(r, dt); }

template <int N>  // N > 0: n_ == N (unrolled)
void SlaveReport::observe_n(const TelemetryRecord& r, double dt) {
  const int n = N > 0 ? N : n_;
  e_ps_.add_n<N>(r.t, r.e_ps, dt);
  const bool in_window = r.t >= window_start_;
  if (in_window)
    for (int j = 0; j < n; ++j) q_s_window_[j].add(r.q_s[j]);
  update_peak<N>(tau_s_peak_, r.tau_s, n);
  delay_fwd.effective.add(r.delay_fwd_eff);
  observed_ = true;
}

nlohmann::json SlaveReport::to_json(const TelemetryRecord& last) const {
  return {{"e_ps_rms", e_ps_.rms_json()},         {"e_ps_max_abs", e_ps_.max_abs_json()},
          {"e_ps_settle_s", e_ps_.settle_json()}, {"q_s_range", range_json(q_s_window_, n_)},
          {"theta_ext_final", theta_ext_final_json(observed_, last.theta_ext_hat)},
          {"theta_s_final", theta_final_json(observed_, last.theta_s_hat)},
          {"tau_s_peak", json_array(tau_s_peak_)}, {"delay_fwd", delay_fwd.to_json()}};
}

}  // namespace teleop
