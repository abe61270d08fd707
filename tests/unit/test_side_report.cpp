// MasterReport / SlaveReport: the finals are the theta columns of the row observed last (passed
// to to_json), [] and three zeros before any row; the torque peak is max |tau| over every row,
// a NaN entry ignored, for the two-link row (n = 2) and a run-time n.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "teleop/report/side_report.hpp"

namespace teleop {
namespace {

RunConfig run() {
  RunConfig r;
  r.duration_s = 1.0;
  r.window_s = 0.5;
  return r;
}

TelemetryRecord row(int n, int p, double t, double scale) {
  TelemetryRecord r(n, p);
  r.t = t;
  for (int i = 0; i < n; ++i) {
    r.e_pm(i) = r.e_ps(i) = r.q_d(i) = r.q_s(i) = 0.0;
    r.tau_m(i) = scale * (i + 1) * (i % 2 ? -1.0 : 1.0);
    r.tau_s(i) = -2.0 * r.tau_m(i);
  }
  for (int i = 0; i < p; ++i) r.theta_m_hat(i) = r.theta_s_hat(i) = scale + i;
  r.theta_ext_rx = r.theta_ext_hat = {scale, -scale, 0.5 * scale};
  return r;
}

std::vector<double> doubles(const nlohmann::json& j) {
  std::vector<double> v;
  for (const auto& x : j) v.push_back(x.get<double>());
  return v;
}

TEST(SideReport, FinalsAreTheLastRowsAndEmptyBeforeAnyRow) {
  for (const auto& [n, p] : {std::pair<int, int>{2, 5}, {3, 15}}) {
    MasterReport m(run(), n);
    SlaveReport s(run(), n);
    const TelemetryRecord none(n, p);
    EXPECT_TRUE(m.to_json(none)["theta_m_final"].empty());
    EXPECT_EQ(doubles(m.to_json(none)["theta_ext_rx_final"]), std::vector<double>(3, 0.0));
    EXPECT_TRUE(s.to_json(none)["theta_s_final"].empty());
    EXPECT_EQ(doubles(s.to_json(none)["theta_ext_final"]), std::vector<double>(3, 0.0));
    const TelemetryRecord a = row(n, p, 0.0, 1.0), b = row(n, p, 1e-3, 3.0);
    m.observe(a, 1e-3);
    s.observe(a, 1e-3);
    m.observe(b, 1e-3);
    s.observe(b, 1e-3);
    const auto jm = m.to_json(b), js = s.to_json(b);
    ASSERT_EQ(jm["theta_m_final"].size(), static_cast<std::size_t>(p));
    for (int i = 0; i < p; ++i) EXPECT_EQ(jm["theta_m_final"][i].get<double>(), 3.0 + i);
    EXPECT_EQ(doubles(jm["theta_ext_rx_final"]), (std::vector<double>{3.0, -3.0, 1.5}));
    ASSERT_EQ(js["theta_s_final"].size(), static_cast<std::size_t>(p));
    EXPECT_EQ(doubles(js["theta_ext_final"]), (std::vector<double>{3.0, -3.0, 1.5}));
  }
}

TEST(SideReport, TorquePeakIsTheLargestMagnitudeOverEveryRowIgnoringNaN) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const int n : {2, 3}) {
    MasterReport m(run(), n);
    SlaveReport s(run(), n);
    std::vector<double> peak_m(n, 0.0), peak_s(n, 0.0);
    const std::vector<double> scales = {1.0, -4.0, 2.0, nan, 0.5};
    for (std::size_t k = 0; k < scales.size(); ++k) {
      TelemetryRecord r = row(n, 5, 1e-3 * k, scales[k]);
      if (k == 2) r.tau_m(1) = r.tau_s(0) = nan;  // one joint NaN, the other a value
      m.observe(r, 1e-3);
      s.observe(r, 1e-3);
      for (int i = 0; i < n; ++i) {
        if (!std::isnan(r.tau_m(i))) peak_m[i] = std::fmax(peak_m[i], std::fabs(r.tau_m(i)));
        if (!std::isnan(r.tau_s(i))) peak_s[i] = std::fmax(peak_s[i], std::fabs(r.tau_s(i)));
      }
    }
    const TelemetryRecord last = row(n, 5, 0.0, 0.5);
    EXPECT_EQ(doubles(m.to_json(last)["tau_m_peak"]), peak_m) << "n " << n;
    EXPECT_EQ(doubles(s.to_json(last)["tau_s_peak"]), peak_s) << "n " << n;
    EXPECT_EQ(peak_m[1], 8.0);  // -4 (joint 2: x2), the largest magnitude, kept past the NaN rows
  }
}

// The final window holds the ticks k dt >= duration_s - window_s: a window of m periods holds m ticks,
// whatever t = k dt rounds to (at 3 Hz, 2 * (1/3.) < 1 - 1/3.: a one-period window was empty, all null).
TEST(SideReport, WindowOfWholePeriodsHoldsThatManyTicks) {
  for (const double rate : {3.0, 7.0, 1000.0}) {
    for (const int periods : {1, 2}) {
      RunConfig r;
      r.rate_hz = rate;
      r.duration_s = 21.0 / rate;  // 21 ticks
      r.window_s = periods / rate;
      const double dt = 1.0 / rate;
      MasterReport m(r, 2);
      SlaveReport s(r, 2);
      for (int k = 0; k < 21; ++k) {
        TelemetryRecord row_k = row(2, 5, k * dt, 1.0);
        row_k.e_pm(0) = row_k.e_ps(0) = k;  // the window's max |e| is the last tick's, its rms counts the ticks
        m.observe(row_k, dt);
        s.observe(row_k, dt);
      }
      const TelemetryRecord last = row(2, 5, 20 * dt, 1.0);
      const double rms = periods == 1 ? 20.0 : std::sqrt((20.0 * 20.0 + 19.0 * 19.0) / 2.0);
      ASSERT_TRUE(m.to_json(last)["e_pm_rms"][0].is_number()) << rate << " Hz, " << periods << " periods";
      ASSERT_TRUE(s.to_json(last)["e_ps_rms"][0].is_number()) << rate << " Hz, " << periods << " periods";
      EXPECT_NEAR(m.to_json(last)["e_pm_rms"][0].get<double>(), rms, 1e-12) << rate << " Hz, " << periods;
      EXPECT_NEAR(s.to_json(last)["e_ps_rms"][0].get<double>(), rms, 1e-12) << rate << " Hz, " << periods;
    }
  }
}

}  // namespace
}  // namespace teleop
