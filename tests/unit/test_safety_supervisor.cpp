// SafetySupervisor (issue 6 §1, §2): the fault log holds the last N ticks in order and ends with
// the faulting tick; the first fault is latched with its value and time; transitions are kept
// (the last 64) and counted; time in safe mode is counted per tick.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "teleop/report/telemetry.hpp"
#include "teleop/system/safety_supervisor.hpp"
#include "teleop/types.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

FaultLogRow row(double t) {  // a 2-joint, 5-parameter row
  FaultLogRow r;
  r.rec = TelemetryRecord(2, 5);
  r.rec.t = t;
  r.rec.q_s = Vec<2>(t, -t);
  r.qdot = Vec<2>(0.5 * t, 0.0);
  r.tau_applied = Vec<2>(1.0, -t);
  return r;
}

TEST(SafetySupervisor, FaultLogHoldsTheLastNTicksInOrderEndingAtTheFault) {
  const std::uint64_t n = 7;
  SafetySupervisor s(n, TelemetrySide::kSlave, 1e-3, 2, 5);
  for (int k = 0; k < 30; ++k) s.end_tick(row(k));
  EXPECT_TRUE(s.check_finite_bound(30.0, "q_s", V2(1.0, 5e3), 1e3));
  s.end_tick(row(30));  // the faulting tick
  for (int k = 31; k < 40; ++k) s.end_tick(row(k));  // after the fault: not logged
  const auto log = s.fault_log();
  ASSERT_EQ(log.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 30.0 - static_cast<double>(n - 1 - i);
    EXPECT_EQ(log[i].rec.t, t);
    EXPECT_EQ(log[i].rec.q_s, Vec<2>(t, -t));  // the packed row unpacked: every part of its tick
    EXPECT_EQ(log[i].qdot, Vec<2>(0.5 * t, 0.0));
    EXPECT_EQ(log[i].tau_applied, Vec<2>(1.0, -t));
    EXPECT_TRUE(std::isnan(log[i].rec.e_ps(0)));
  }
  const auto j = s.to_json();
  ASSERT_EQ(j["fault_log"]["rows"].size(), n);
  EXPECT_EQ(j["fault_log"]["columns"][0], "t");
  EXPECT_EQ(j["fault_log"]["rows"][n - 1][0].get<double>(), 30.0);
  EXPECT_EQ(j["fault"]["what"], "q_s");
  EXPECT_EQ(j["fault"]["joint"], 2);
  EXPECT_EQ(j["fault"]["value"].get<double>(), 5e3);
  EXPECT_EQ(j["fault"]["kind"], "divergence");
  EXPECT_EQ(s.fault(), "q_s[2] = 5000 at t = 30 s (bound 1000)");
}

// The log as the loop cores fill it (end_tick(rec, state, tau)): each side's columns, sized by
// that side's n and P, with the values of the tick, whatever the other side's columns hold.
TEST(SafetySupervisor, FaultLogColumnsAndRowsAreTheSidesOwn) {
  for (const TelemetrySide side : {TelemetrySide::kMaster, TelemetrySide::kSlave}) {
    SafetySupervisor s(3, side, 1e-3, 2, 5);
    ArmState measured(2);
    measured.qdot << 0.5, -0.5;
    TelemetryRecord rec(2, 5);
    for (int k = 0; k < 4; ++k) {
      rec.t = k;
      rec.q_m << k, -k;
      rec.q_s << 10.0 * k, -10.0 * k;
      s.end_tick(rec, measured, Vec<2>(1.0, 2.0));
    }
    EXPECT_TRUE(s.check_finite_bound(4.0, "q", V2(0.0, 5e3), 1e3));
    s.end_tick(rec, measured, Vec<2>(1.0, 2.0));
    const auto j = s.to_json()["fault_log"];
    const auto cols = TelemetryWriter::columns(side, 2, 5);
    ASSERT_EQ(j["columns"].size(), cols.size() + 2 * 2 + 2);  // + qdot, tau_applied, periods, state
    const std::string q = side == TelemetrySide::kMaster ? "q_m_1" : "q_s_1";
    const auto at = std::find(cols.begin(), cols.end(), q) - cols.begin();
    const double scale = side == TelemetrySide::kMaster ? 1.0 : 10.0;
    for (const auto& r : j["rows"]) {
      ASSERT_EQ(r.size(), j["columns"].size());
      EXPECT_EQ(r[at].get<double>(), scale * r[0].get<double>());  // this tick's value
    }
  }
}

// Every value of a dumped row is its tick's: each of the side's telemetry columns (in the order
// of TelemetryWriter::values, the CSV's), qdot, tau_applied, the state's age (exact, past 2^53)
// and the safety state, for the two-link row and run-time n and P, on a ring that wrapped.
TEST(SafetySupervisor, FaultLogRowsAreEveryValueOfTheirTick) {
  for (const auto& [n, p] : {std::pair<int, int>{2, 5}, {2, 3}, {3, 15}}) {
    for (const TelemetrySide side : {TelemetrySide::kMaster, TelemetrySide::kSlave}) {
      const std::size_t kept = 4;
      SafetySupervisor s(kept, side, 1e-3, n, p);
      const std::size_t both = TelemetryWriter::columns(TelemetrySide::kBoth, n, p).size();
      std::vector<std::vector<double>> expect;  // per tick: the row the dump must show
      std::vector<std::uint64_t> periods;
      std::vector<std::string> states;
      const int ticks = 11;
      for (int k = 0; k < ticks; ++k) {
        TelemetryRecord rec(n, p);
        std::vector<double> v(both);
        for (std::size_t c = 0; c < both; ++c) v[c] = 1000.0 * k + static_cast<double>(c) + 0.25;  // all distinct
        ASSERT_EQ(TelemetryWriter::assign_values(rec, TelemetrySide::kBoth, v.data(), both), both);
        ArmState measured(n);
        for (int i = 0; i < n; ++i) measured.qdot(i) = -1000.0 * k - i - 0.5;
        measured.periods_since_update = (std::uint64_t{1} << 60) + 3 * k + 1;  // not a double's integer
        JointVec tau(n);
        for (int i = 0; i < n; ++i) tau(i) = -2000.0 * k - i - 0.75;
        if (k == 6) s.transition(k * 1e-3, SafetyState::kSafeHold, "ended");
        if (k == ticks - 1) {
          EXPECT_TRUE(s.check_finite_bound(k * 1e-3, "q", V2(0.0, 5e3), 1e3));
        }
        s.end_tick(rec, measured, tau);
        std::vector<double> row = TelemetryWriter::values(rec, side);
        for (int i = 0; i < n; ++i) row.push_back(measured.qdot(i));
        for (int i = 0; i < n; ++i) row.push_back(tau(i));
        expect.push_back(row);
        periods.push_back(measured.periods_since_update);
        states.push_back(to_string(s.state()));
      }
      s.end_tick(TelemetryRecord(n, p), ArmState(n), JointVec::Zero(n));  // after the fault: not logged
      const auto j = s.to_json()["fault_log"];
      const auto log = s.fault_log();
      ASSERT_EQ(j["rows"].size(), kept);
      ASSERT_EQ(log.size(), kept);
      ASSERT_EQ(j["columns"].size(), expect[0].size() + 2);
      for (std::size_t r = 0; r < kept; ++r) {
        const std::size_t k = ticks - kept + r;
        const auto& got = j["rows"][r];
        ASSERT_EQ(got.size(), expect[k].size() + 2);
        for (std::size_t c = 0; c < expect[k].size(); ++c)
          EXPECT_EQ(got[c].get<double>(), expect[k][c]) << "n " << n << " row " << r << " column " << j["columns"][c];
        EXPECT_EQ(got[expect[k].size()].get<std::uint64_t>(), periods[k]);
        EXPECT_EQ(got[expect[k].size() + 1], states[k]);
        const std::vector<double> back = TelemetryWriter::values(log[r].rec, side);  // fault_log(): the same
        for (std::size_t c = 0; c < back.size(); ++c) EXPECT_EQ(back[c], expect[k][c]) << "column " << c;
        for (int i = 0; i < n; ++i) {
          EXPECT_EQ(log[r].qdot(i), expect[k][back.size() + i]);
          EXPECT_EQ(log[r].tau_applied(i), expect[k][back.size() + n + i]);
        }
        EXPECT_EQ(log[r].periods_since_update, periods[k]);
        EXPECT_EQ(to_string(log[r].state), states[k]);
      }
    }
  }
}

// A row of other sizes than the log's is a bug of the caller, not a row silently cut.
TEST(SafetySupervisor, RefusesARowOfOtherSizes) {
  SafetySupervisor s(4, TelemetrySide::kSlave, 1e-3, 2, 5);
  FaultLogRow r = row(0.0);
  r.rec = TelemetryRecord(3, 5);
  EXPECT_THROW(s.end_tick(r), std::logic_error);
  r = row(0.0);
  r.qdot = Vec<3>(0.0, 0.0, 0.0);
  EXPECT_THROW(s.end_tick(r), std::logic_error);
  EXPECT_THROW(SafetySupervisor(4, TelemetrySide::kSlave, 1e-3, 0, 5), std::invalid_argument);
  EXPECT_EQ(s.log_row_width(), TelemetryWriter::columns(TelemetrySide::kSlave, 2, 5).size() + 4);
}

TEST(SafetySupervisor, ShortRunLogsOnlyWhatHappened) {
  SafetySupervisor s(50, TelemetrySide::kMaster, 1e-3, 2, 5);
  for (int k = 0; k < 3; ++k) s.end_tick(row(k));
  EXPECT_FALSE(s.faulted());
  EXPECT_TRUE(s.to_json()["fault"].is_null());
  EXPECT_EQ(s.fault_log().size(), 3u);
}

TEST(SafetySupervisor, FirstFaultIsLatchedAndFinal) {
  SafetySupervisor s(4, TelemetrySide::kSlave, 1e-3, 2, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.check_range(1.0, "q_s", V2(0.0, 1.0), V2(-1.0, -1.0), V2(1.0, 1.0)));
  EXPECT_TRUE(s.check_abs(2.0, "qdot_s", V2(0.0, -3.5), V2(3.0, 3.0)));
  EXPECT_TRUE(s.check_finite_bound(3.0, "tau_s", V2(nan, 0.0), 1e3));  // already faulted: kept the first
  EXPECT_TRUE(s.faulted());
  EXPECT_FALSE(s.diverged());  // a joint limit is a safe stop, not the divergence rule
  EXPECT_EQ(s.fault_time(), 2.0);
  EXPECT_EQ(s.fault(), "qdot_s[2] = -3.5 at t = 2 s (limit [-3, 3])");
  s.transition(4.0, SafetyState::kNormal, "live");
  EXPECT_EQ(s.state(), SafetyState::kFault);
  EXPECT_EQ(s.transitions(), 1u);
  EXPECT_EQ(std::string(s.last_transition().reason.data()), "limit: qdot_s");
}

TEST(SafetySupervisor, StaleStateAndNonFiniteAreReported) {
  SafetySupervisor a(4, TelemetrySide::kSlave, 1e-3, 2, 5), b(4, TelemetrySide::kSlave, 1e-3, 2, 5);
  EXPECT_FALSE(a.check_stale(0.1, 19, 20));
  EXPECT_TRUE(a.check_stale(0.2, 20, 20));
  EXPECT_EQ(a.to_json()["fault"]["kind"], "stale_state");
  EXPECT_TRUE(b.check_finite_bound(0.5, "q_m_rx", V2(0.0, std::numeric_limits<double>::infinity()), 1e3));
  EXPECT_TRUE(b.diverged());
  EXPECT_TRUE(b.to_json()["fault"]["value"].is_null());  // JSON has no inf: null, the message says it
  EXPECT_EQ(b.fault(), "q_m_rx[2] = inf at t = 0.5 s (bound 1000)");
}

TEST(SafetySupervisor, TransitionsKeepTheLast64AndCountAllAndSafeTimeAccumulates) {
  SafetySupervisor s(4, TelemetrySide::kSlave, 0.01, 2, 5);
  s.transition(0.0, SafetyState::kNormal, "no-op");  // not a change
  EXPECT_EQ(s.transitions(), 0u);
  for (int i = 0; i < 100; ++i) {
    s.transition(i, i % 2 ? SafetyState::kNormal : SafetyState::kSafeHold, i % 2 ? "live" : "ended");
    s.end_tick(row(i));
  }
  EXPECT_EQ(s.transitions(), 100u);
  const auto j = s.to_json();
  ASSERT_EQ(j["transitions"].size(), SafetySupervisor::kTransitionsKept);
  EXPECT_EQ(j["transitions"][0]["t"].get<double>(), 100.0 - 64.0);
  EXPECT_EQ(j["transitions"][63]["t"].get<double>(), 99.0);
  EXPECT_EQ(j["transitions"][63]["to"], "normal");
  EXPECT_EQ(j["transitions"][63]["from"], "safe_hold");
  EXPECT_EQ(s.safe_mode_ticks(), 50u);  // the ticks ended in safe_hold
  EXPECT_DOUBLE_EQ(j["safe_mode_s"].get<double>(), 0.5);
}

}  // namespace
}  // namespace teleop

namespace teleop {
namespace {
// check_arm_state's one-pass test of the common tick decides only "all pass": every single bad
// value (each kind, each joint, n = 2 and 7) still latches its own fault, in the checks' order.
TEST(SafetySupervisor, ArmStateChecksLatchEveryKindOfBadValueOnEveryJoint) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const int n : {2, 7}) {
    ArmStateLimits lim{JointVec::Constant(n, -1.0), JointVec::Constant(n, 1.0), JointVec::Constant(n, 2.0), 1e3, 5,
                       JointVec::Constant(n, 950.0)};
    const ArmStateNames names{"q_s", "qdot_s", "tau_ext"};
    struct Bad {
      int field;  // 0 q, 1 qdot, 2 tau_interaction
      double value;
      const char* what;
      FaultKind kind;
    };
    const Bad bads[] = {{0, nan, "q_s", FaultKind::kNonFinite},     {0, -inf, "q_s", FaultKind::kNonFinite},
                        {0, 2e3, "q_s", FaultKind::kDivergence},    {0, 1.5, "q_s", FaultKind::kLimit},
                        {0, -1.5, "q_s", FaultKind::kLimit},        {1, nan, "qdot_s", FaultKind::kNonFinite},
                        {1, -3.0, "qdot_s", FaultKind::kLimit},     {1, 1e4, "qdot_s", FaultKind::kDivergence},
                        {2, inf, "tau_ext", FaultKind::kNonFinite}, {2, -5e3, "tau_ext", FaultKind::kDivergence},
                        {2, 960.0, "tau_ext", FaultKind::kLimit},   {2, -960.0, "tau_ext", FaultKind::kLimit}};
    for (const Bad& bad : bads) {
      for (int j = 0; j < n; ++j) {
        SafetySupervisor s(4, TelemetrySide::kSlave, 1e-3, n, 5);
        ArmState a(n);
        a.q = JointVec::Constant(n, 0.5);
        a.qdot = JointVec::Constant(n, -1.5);
        a.tau_interaction = JointVec::Constant(n, 900.0);
        EXPECT_FALSE(s.check_arm_state(0.0, a, lim, names));  // at the edges, inside
        (bad.field == 0 ? a.q : bad.field == 1 ? a.qdot : a.tau_interaction)(j) = bad.value;
        EXPECT_TRUE(s.check_arm_state(1.0, a, lim, names)) << bad.what << "[" << j << "] = " << bad.value;
        const auto f = s.to_json()["fault"];
        EXPECT_EQ(f["what"], bad.what);
        EXPECT_EQ(f["joint"], j + 1);
        EXPECT_EQ(f["kind"], to_string(bad.kind));
      }
    }
    SafetySupervisor s(4, TelemetrySide::kSlave, 1e-3, n, 5);
    ArmState a(n);
    a.periods_since_update = 5;
    EXPECT_TRUE(s.check_arm_state(0.0, a, lim, names));
    EXPECT_EQ(s.to_json()["fault"]["kind"], "stale_state");
  }
}
// An infinite bound and infinite limits: every finite value passes the one-pass test, and an
// infinite one still latches kNonFinite (the one-pass test takes "<= bound" as "finite" too).
TEST(SafetySupervisor, ArmStateChecksWithInfiniteBoundsStillCatchInfinity) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const int n : {2, 7}) {
    const ArmStateLimits lim{JointVec::Constant(n, -inf), JointVec::Constant(n, inf), JointVec::Constant(n, inf), inf, 5,
                             JointVec::Constant(n, inf)};
    const ArmStateNames names{"q_m", "qdot_m", "tau_hum"};
    for (int field = 0; field < 3; ++field) {
      for (int j = 0; j < n; ++j) {
        SafetySupervisor s(4, TelemetrySide::kMaster, 1e-3, n, 5);
        ArmState a(n);
        a.q = JointVec::Constant(n, -1e300);
        a.qdot = JointVec::Constant(n, 1e300);
        a.tau_interaction = JointVec::Constant(n, std::numeric_limits<double>::max());
        EXPECT_FALSE(s.check_arm_state(0.0, a, lim, names));
        (field == 0 ? a.q : field == 1 ? a.qdot : a.tau_interaction)(j) = field == 1 ? -inf : inf;
        EXPECT_TRUE(s.check_arm_state(1.0, a, lim, names));
        const auto f = s.to_json()["fault"];
        EXPECT_EQ(f["what"], field == 0 ? "q_m" : field == 1 ? "qdot_m" : "tau_hum");
        EXPECT_EQ(f["joint"], j + 1);
        EXPECT_EQ(f["kind"], "non_finite");
      }
    }
  }
}

// The one-pass test of fixed-size checks (all_finite_within) against the plain definition
// (every value finite and |x| <= bound), over values at and around the bound, the infinities,
// NaN, DBL_MAX, -0 and subnormals, every K from 1 to 6, every position, and three bounds.
template <int K>
void expect_all_finite_within_is_the_definition(double bound) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const double big = std::numeric_limits<double>::max(), tiny = std::numeric_limits<double>::denorm_min();
  const double values[] = {0.0, -0.0, tiny, -tiny, 1.0, -1.0, bound, -bound, std::nextafter(bound, inf),
                           -std::nextafter(bound, inf), std::nextafter(bound, 0.0), big, -big, inf, -inf, nan};
  for (const double fill : {0.0, -bound, std::nextafter(bound, 0.0)}) {
    for (int pos = 0; pos < K; ++pos) {
      for (const double x : values) {
        Eigen::Matrix<double, K, 1> v = Eigen::Matrix<double, K, 1>::Constant(fill);
        v(pos) = x;
        bool expect = true;
        for (int i = 0; i < K; ++i) expect = expect && std::isfinite(v(i)) && std::fabs(v(i)) <= bound;
        EXPECT_EQ(all_finite_within<K>(v.data(), bound), expect) << "K " << K << " pos " << pos << " x " << x
                                                                 << " fill " << fill << " bound " << bound;
        // The supervisor's verdict is the definition's either way.
        SafetySupervisor s(2, TelemetrySide::kMaster, 1e-3, 2, 5);
        EXPECT_EQ(s.check_finite_bound(0.0, "v", v, bound), !expect);
      }
    }
  }
}

TEST(SafetySupervisor, FixedSizeOnePassCheckIsFiniteAndWithinTheBound) {
  for (const double bound : {1000.0, 1.0, std::numeric_limits<double>::infinity()}) {
    expect_all_finite_within_is_the_definition<1>(bound);
    expect_all_finite_within_is_the_definition<2>(bound);
    expect_all_finite_within_is_the_definition<3>(bound);
    expect_all_finite_within_is_the_definition<4>(bound);
    expect_all_finite_within_is_the_definition<5>(bound);
    expect_all_finite_within_is_the_definition<6>(bound);
  }
}
}  // namespace
}  // namespace teleop
