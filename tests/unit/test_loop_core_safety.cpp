// The loop cores' safety layer (issue 6 §1, §2), through a recording arm driver: whatever arrives
// or is measured, every command that reaches the arm is finite and within tau_max; a fault holds
// with adaptation frozen bit for bit; a stream end holds, a resume leaves only after a new sample
// and ramps the filter input without a jump; the master keeps the last estimate and flags it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/system/arc_controller.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/util/array_eigen.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

// theta_s_hat of an arc slave (the core itself is controller-agnostic).
ParamVec arc_theta_s_hat(const SlaveLoopCore& core) {
  return dynamic_cast<const ArcSlave&>(core.controller()).theta_s_hat();
}

using V2 = Vec<2>;
using teleop::test::kNaN;

using teleop::test::case1_10s;

// Forwards to a simulated arm, records every command, and can corrupt what it reports.
class RecordingDriver final : public ArmDriver {
 public:
  explicit RecordingDriver(SimulatedArm& arm) : arm_(arm) {}
  ArmState read() override {
    ArmState s = arm_.read();
    if (corrupt) corrupt(s);
    return s;
  }
  void write(const JointVec& tau) override {
    written.push_back(tau);
    arm_.write(tau);
  }
  std::function<void(ArmState&)> corrupt;
  std::vector<V2> written;

 private:
  SimulatedArm& arm_;
};

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

void expect_bounded(const std::vector<V2>& written, const JointList& tau_max) {
  ASSERT_FALSE(written.empty());
  for (std::size_t k = 0; k < written.size(); ++k)
    for (int j = 0; j < 2; ++j) {
      ASSERT_TRUE(std::isfinite(written[k](j))) << "tick " << k;
      ASSERT_LE(std::fabs(written[k](j)), tau_max[static_cast<std::size_t>(j)]) << "tick " << k;
    }
}

// The slave fed with the master's initial position, then one bad sample at tick 500.
struct SlaveRig {
  explicit SlaveRig(const ExperimentConfig& c)
      : cfg(c), arm(SimulatedArm::make_slave(cfg)), driver(*arm), core(cfg, driver, arm.get()) {}
  double t(std::uint64_t k) const { return static_cast<double>(k) * core.dt(); }
  V2 live(double t) const { return V2(0.01 * std::sin(t), 0.01 * std::cos(t)); }  // a master motion
  ExperimentConfig cfg;
  std::unique_ptr<SimulatedArm> arm;
  RecordingDriver driver;
  SlaveLoopCore core;
};

void run_with_bad_sample(const ExperimentConfig& cfg, double bad, const char* expect_what, bool expect_diverged) {
  SlaveRig r(cfg);
  for (std::uint64_t k = 0; k < 1500; ++k) {
    const double t = r.t(k);
    r.core.offer(t, 0.0, k == 500 ? V2(bad, 0.0) : r.live(t));
    r.core.tick(k);
    ASSERT_EQ(r.core.faulted(), k >= 500) << "tick " << k;
  }
  expect_bounded(r.driver.written, cfg.safety.slave.tau_max);
  EXPECT_EQ(r.core.fault().rfind(expect_what, 0), 0u) << r.core.fault();
  EXPECT_EQ(r.core.diverged(), expect_diverged);
  const auto j = r.core.safety_json();
  EXPECT_EQ(j["state"], "fault");
  EXPECT_NEAR(j["fault"]["t"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(j["fault_log"]["rows"].size(), cfg.safety.fault_log_ticks);
  // The hold after the fault: the arm stays near where it was (no run-away), torque small.
  EXPECT_LT((r.arm->read().q - r.core.reference_input()).cwiseAbs().maxCoeff(), 0.1);
}

TEST(SlaveSafety, ReceivedOutOfRangePositionNeverReachesTheArm) {
  run_with_bad_sample(case1_10s(), 3.0, "q_m_rx[1] = 3 at t = 0.5 s (limit [-2.9, 2.9])", false);  // safety.master.q_max
  run_with_bad_sample(case1_10s(), 1e6, "q_m_rx[1] = 1e+06 at t = 0.5 s (bound 1000)", true);  // run.divergence_bound
}

TEST(SlaveSafety, HugeFinitePositionPastTheRangeCheckIsStoppedOnTheDivergingTick) {
  // With joint limits wide enough to let 500 rad in, the torque of that tick is the divergence:
  // the command of that very tick is already the safe one.
  run_with_bad_sample(case1_10s({"safety.master.q_min=-1e7", "safety.master.q_max=1e7"}), 500.0, "tau_s[1]", true);
}

TEST(SlaveSafety, Position1e300AndNaNNeverReachTheArm) {
  run_with_bad_sample(case1_10s(), 1e300, "q_m_rx[1] = 1e+300", true);
  run_with_bad_sample(case1_10s(), kNaN, "q_m_rx[1] = nan", true);
}

TEST(SlaveSafety, NonFiniteArmStateGivesZeroTorqueAndFreezesAdaptation) {
  SlaveRig r(case1_10s());
  ParamVec theta_at_fault;
  EnvVec ext_at_fault;
  for (std::uint64_t k = 0; k < 1000; ++k) {
    if (k == 400) r.driver.corrupt = [](ArmState& s) { s.qdot(1) = kNaN; };
    if (k == 410) r.driver.corrupt = nullptr;  // the driver recovers: the fault stays latched
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
    if (k == 400) {
      EXPECT_EQ(r.driver.written.back(), V2::Zero());
      theta_at_fault = arc_theta_s_hat(r.core);
      ext_at_fault = r.core.theta_ext_hat();
    }
    if (k > 400) {
      ASSERT_TRUE(same_bits(arc_theta_s_hat(r.core), theta_at_fault));
      ASSERT_TRUE(same_bits(r.core.theta_ext_hat(), ext_at_fault));
    }
  }
  expect_bounded(r.driver.written, r.cfg.safety.slave.tau_max);
  EXPECT_TRUE(r.core.diverged());
  EXPECT_EQ(r.core.fault(), "qdot_s[2] = nan at t = 0.4 s (bound 1000)");
}

// The fault hold's position is the last one that passed every check, never the reading that
// latched the fault: a non-finite one (zero torque while it lasts), or a finite one beyond the
// divergence bound, which as the hold's target would be a full-torque command for ever.
TEST(SlaveSafety, BadPositionHoldsAtTheLastOneThatPassed) {
  for (const double bad : {kNaN, 1e6, -1.7e308}) {
    SCOPED_TRACE(bad);
    SlaveRig r(case1_10s());
    V2 last_good;
    for (std::uint64_t k = 0; k < 1500; ++k) {
      if (k == 399) last_good = r.arm->read().q;  // what tick 399 reads, the last that passes
      if (k == 400) r.driver.corrupt = [bad](ArmState& s) { s.q(0) = bad; };
      if (k == 410) r.driver.corrupt = nullptr;
      r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
      r.core.tick(k);
      if (k >= 400 && k < 410) {
        ASSERT_EQ(r.driver.written.back(), V2::Zero()) << "tick " << k;  // nothing to hold from
      }
    }
    EXPECT_TRUE(r.core.faulted());
    EXPECT_EQ(r.core.reference_input(), last_good);
    EXPECT_NE(r.driver.written.back(), V2::Zero());
    // Held near it against the environment's spring, never by a saturated command.
    EXPECT_LT((r.arm->read().q - last_good).cwiseAbs().maxCoeff(), 0.1);
    EXPECT_EQ(r.core.limiter().saturated(), std::vector<std::uint64_t>(2, 0));
    expect_bounded(r.driver.written, r.cfg.safety.slave.tau_max);
  }
}

TEST(SlaveSafety, StaleArmStateAndVelocityLimitAreSafeStops) {
  SlaveRig stale(case1_10s());
  for (std::uint64_t k = 0; k < 300; ++k) {
    if (k == 100) stale.driver.corrupt = [&](ArmState& s) { s.periods_since_update = stale.cfg.safety.driver_deadline_periods; };
    stale.core.offer(stale.t(k), 0.0, stale.live(stale.t(k)));
    stale.core.tick(k);
  }
  EXPECT_TRUE(stale.core.faulted());
  EXPECT_FALSE(stale.core.diverged());
  EXPECT_EQ(stale.core.safety_json()["fault"]["kind"], "stale_state");
  expect_bounded(stale.driver.written, stale.cfg.safety.slave.tau_max);

  SlaveRig fast(case1_10s());
  for (std::uint64_t k = 0; k < 300; ++k) {
    if (k == 100) fast.driver.corrupt = [](ArmState& s) { s.qdot(0) = 3.5; };
    fast.core.offer(fast.t(k), 0.0, fast.live(fast.t(k)));
    fast.core.tick(k);
  }
  EXPECT_EQ(fast.core.fault(), "qdot_s[1] = 3.5 at t = 0.1 s (limit [-3, 3])");
  EXPECT_FALSE(fast.core.diverged());
}

// A driver whose state froze at tick 100 (it keeps applying what it gets, as the audit's did):
// from the deadline on the core sends nothing, so the driver's own deadline safe action acts with
// the arm's fresh state, instead of a hold computed from the frozen reading (open loop) that would
// keep renewing that deadline; the state fresh again, the fault hold commands again.
template <class Core>
void expect_no_command_while_stale(const ExperimentConfig& cfg, std::unique_ptr<SimulatedArm> arm,
                                   const JointList& tau_max) {
  RecordingDriver driver(*arm);
  Core core(cfg, driver, arm.get());
  const std::uint64_t deadline = cfg.safety.driver_deadline_periods;
  ArmState frozen;
  for (std::uint64_t k = 0; k < 300; ++k) {
    if (k == 100) {
      frozen = arm->read();
      driver.corrupt = [&](ArmState& s) {
        const std::uint64_t periods = static_cast<std::uint64_t>(std::llround(s.t / core.dt())) - 100;
        s = frozen;
        s.periods_since_update = periods;
      };
    }
    if (k == 200) driver.corrupt = nullptr;
    core.tick(k);
    const std::size_t expected = k < 100 + deadline ? k + 1 : k < 200 ? 100 + deadline : k + 1 - (100 - deadline);
    ASSERT_EQ(driver.written.size(), expected) << "tick " << k;
  }
  EXPECT_EQ(core.safety_json()["fault"]["kind"], "stale_state");
  EXPECT_EQ(core.safety_json()["commands_withheld"], 100 - deadline);
  expect_bounded(driver.written, tau_max);
}

TEST(SlaveSafety, AStaleArmStateGetsNoCommandSoTheDriversDeadlineActs) {
  const ExperimentConfig cfg = case1_10s();
  expect_no_command_while_stale<SlaveLoopCore>(cfg, SimulatedArm::make_slave(cfg), cfg.safety.slave.tau_max);
}

TEST(MasterSafety, AStaleArmStateGetsNoCommandSoTheDriversDeadlineActs) {
  const ExperimentConfig cfg = case1_10s();
  expect_no_command_while_stale<MasterLoopCore>(cfg, SimulatedArm::make_master(cfg), cfg.safety.master.tau_max);
}

// safety.<side>.tau_interaction_max (libfranka's collision thresholds): a measured interaction
// torque (tau_ext on the slave, tau_hum on the master) above its bound at tick 100 latches a safe
// stop naming it; the hold is at the last position that passed (tick 99's), every command stays
// bounded, and the summary's tau_interaction_seen_max is the largest |torque| of the states that
// passed (every tick but 100, the hold's included), taken from what the driver reported.
// held_within: how far from tick 99's position the hold may leave the arm at tick 299. The plants
// carry the thesis's disturbance Delta = 3 sin(4 pi t / 3) N m (4.4) against hold_kp = [20, 5] N m/rad
// (measured: slave 0.011 rad, master 0.066 rad).
template <class Core>
void expect_interaction_bound_stops(const ExperimentConfig& cfg, std::unique_ptr<SimulatedArm> arm,
                                    const ArmLimitsConfig& limits, const char* name, double held_within) {
  RecordingDriver driver(*arm);
  Core core(cfg, driver, arm.get());
  V2 seen = V2::Zero(), q_passed = V2::Zero();
  std::uint64_t k = 0;
  driver.corrupt = [&](ArmState& s) {
    if (k == 100) {
      s.tau_interaction(1) = limits.tau_interaction_max[1] * 1.2;
      return;
    }
    seen = seen.cwiseMax(V2(std::fabs(s.tau_interaction(0)), std::fabs(s.tau_interaction(1))));
    if (k < 100) q_passed = V2(s.q(0), s.q(1));
  };
  for (; k < 300; ++k) core.tick(k);
  ASSERT_TRUE(core.faulted());
  EXPECT_FALSE(core.diverged());
  char expected[160];
  std::snprintf(expected, sizeof expected, "%s[2] = %g at t = 0.1 s (limit [%g, %g])", name,
                limits.tau_interaction_max[1] * 1.2, -limits.tau_interaction_max[1], limits.tau_interaction_max[1]);
  EXPECT_EQ(core.fault(), expected);
  const nlohmann::json j = core.safety_json();
  EXPECT_EQ(j["fault"]["kind"], "limit");
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(j["tau_interaction_max"][i].get<double>(), limits.tau_interaction_max[static_cast<std::size_t>(i)]);
    EXPECT_EQ(j["tau_interaction_seen_max"][i].get<double>(), seen(i)) << "joint " << i;  // not tick 100's
  }
  EXPECT_GT(seen.maxCoeff(), 0.0);
  expect_bounded(driver.written, limits.tau_max);
  const ArmState end = arm->read();
  std::printf("%s: seen max %.4f, %.4f N m; at 0.3 s |q - q(0.099)| %.4f rad, |qdot| %.4f rad/s\n", name, seen(0),
              seen(1), (end.q - JointVec(q_passed)).cwiseAbs().maxCoeff(), end.qdot.cwiseAbs().maxCoeff());
  EXPECT_LT((end.q - JointVec(q_passed)).cwiseAbs().maxCoeff(), held_within);  // held near tick 99's position
}

TEST(SlaveSafety, AContactTorqueOverItsBoundIsASafeStopHeldWhereTheLastStatePassed) {
  const ExperimentConfig cfg = case1_10s();
  expect_interaction_bound_stops<SlaveLoopCore>(cfg, SimulatedArm::make_slave(cfg), cfg.safety.slave, "tau_ext", 0.02);
}

TEST(MasterSafety, AnOperatorTorqueOverItsBoundIsASafeStopHeldWhereTheLastStatePassed) {
  const ExperimentConfig cfg = case1_10s();
  expect_interaction_bound_stops<MasterLoopCore>(cfg, SimulatedArm::make_master(cfg), cfg.safety.master, "tau_hum", 0.1);
}

// The audit's case: with alpha = 0 (refused by the config's checks, set here behind them) one
// Euler step of (3.43) makes Gamma indefinite; clip_to_box kept theta_ext_hat finite at the box's
// corners, and nothing fired. The Gamma check latches it at once, and the commands stay bounded.
TEST(SlaveSafety, AGammaThatIsNoLongerPositiveDefiniteIsAFault) {
  ExperimentConfig cfg = case1_10s();
  cfg.estimator.alpha = 0.0;
  cfg.estimator.gamma0 = 1000.0;
  SlaveRig r(cfg);
  for (std::uint64_t k = 0; k < 200 && !r.core.faulted(); ++k) {
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
  }
  ASSERT_TRUE(r.core.faulted());
  EXPECT_EQ(r.core.safety_json()["fault"]["what"], "Gamma") << r.core.fault();
  expect_bounded(r.driver.written, cfg.safety.slave.tau_max);
  // The thesis's alpha: no fault over the same ticks.
  SlaveRig ok(case1_10s());
  for (std::uint64_t k = 0; k < 2000; ++k) {
    ok.core.offer(ok.t(k), 0.0, ok.live(ok.t(k)));
    ok.core.tick(k);
  }
  EXPECT_FALSE(ok.core.faulted()) << ok.core.fault();
}

// The audit's case: an arm that is not at master.q0 at the start (a real arm anywhere else, a
// driver started elsewhere) got a step command that saturated at once. The first state is
// checked: beyond safety.start_tolerance_rad it is a fault, and the hold keeps the arm where it is.
template <class Core>
void expect_start_checked(const char* what, std::unique_ptr<SimulatedArm> (*make)(const ExperimentConfig&),
                          double offset, bool refused) {
  // Nothing pushes the arm but the command: no operator, no disturbance, the environment out of reach.
  std::vector<std::string> quiet = {"human.amplitude=[0, 0]", "disturbance.amplitude=[0, 0]",
                                    "environment.contact.enabled=true", "environment.contact.q_contact=[1, 1]"};
  const ExperimentConfig cfg = case1_10s(quiet);
  const std::string side = std::string(what) == "q_m_start" ? "master" : "slave";
  quiet.push_back(side + ".q0=[" + std::to_string(offset) + ", 0]");
  const ExperimentConfig elsewhere = case1_10s(quiet);
  auto arm = make(elsewhere);  // the arm starts at q0 + offset on joint 1; the core expects master.q0
  RecordingDriver driver(*arm);
  Core core(cfg, driver, arm.get());
  for (std::uint64_t k = 0; k < 500; ++k) core.tick(k);
  EXPECT_EQ(core.faulted(), refused) << what << " " << offset << ": " << core.fault();
  if (refused) {
    EXPECT_EQ(core.safety_json()["fault"]["what"], what);
    EXPECT_EQ(core.safety_json()["fault"]["t"], 0.0);
    EXPECT_NEAR(arm->read().q(0), offset, 0.02) << "the hold moved the arm towards master.q0";
  }
  expect_bounded(driver.written, cfg.safety.slave.tau_max);
}

TEST(MasterSafety, AnArmAwayFromQ0AtTheStartIsAFaultHeldWhereItIs) {
  expect_start_checked<MasterLoopCore>("q_m_start", &SimulatedArm::make_master, 0.3, true);
  expect_start_checked<MasterLoopCore>("q_m_start", &SimulatedArm::make_master, -0.06, true);
  expect_start_checked<MasterLoopCore>("q_m_start", &SimulatedArm::make_master, 0.04, false);
}

TEST(SlaveSafety, AnArmAwayFromTheStartReferenceIsAFaultHeldWhereItIs) {
  expect_start_checked<SlaveLoopCore>("q_s_start", &SimulatedArm::make_slave, 0.3, true);
  expect_start_checked<SlaveLoopCore>("q_s_start", &SimulatedArm::make_slave, 0.04, false);
}

// A --join (a restart into the running experiment) starts from the arm wherever it is: before,
// the master's target restarted at master.q0, so a real arm that had moved got the start check's
// fault (or, without it, a step). Independent property: joining at q is a fresh start with the
// experiment's start moved to q (master.q0 = q, and hashemzadeh's reference before the first q_s,
// slave.q0 = q), command for command, bit for bit, for every controller; nothing time-dependent
// drives the arm (no operator, no disturbance), so the join's later tick times do not matter.
TEST(MasterSafety, AJoinStartsTheSchemeAtRestWhereTheArmIsForEveryController) {
  for (const std::string type : {"arc", "wave", "hashemzadeh", "tdpa"}) {
    SCOPED_TRACE(type);
    // No environment estimate either: arc's join fades it in (the next test), a fresh start does not.
    std::vector<std::string> quiet = {"controller.type=" + type, "human.amplitude=[0, 0]",
                                      "disturbance.amplitude=[0, 0]", "estimator.theta0=[0, 0, 0]"};
    if (type == "wave" || type == "tdpa") quiet.push_back("arm.model=linear");
    const ExperimentConfig cfg = case1_10s(quiet);
    quiet.insert(quiet.end(), {"master.q0=[0.5, -0.3]", "slave.q0=[0.5, -0.3]"});
    const ExperimentConfig there = case1_10s(quiet);  // the experiment started where the arm is

    auto ref_arm = SimulatedArm::make_master(there);
    RecordingDriver ref_drv(*ref_arm);
    MasterLoopCore ref(there, ref_drv, ref_arm.get());
    auto arm = SimulatedArm::make_master(there);
    RecordingDriver drv(*arm);
    MasterLoopCore joined(cfg, drv, arm.get());  // the running experiment's config: master.q0 = 0
    joined.join();
    auto unjoined_arm = SimulatedArm::make_master(there);
    RecordingDriver unjoined_drv(*unjoined_arm);
    MasterLoopCore unjoined(cfg, unjoined_drv, unjoined_arm.get());

    const std::uint64_t k_join = 5000;
    for (std::uint64_t i = 0; i < 1000; ++i) {
      ref.tick(i);
      joined.tick(k_join + i);
      unjoined.tick(k_join + i);
      ASSERT_TRUE(same_bits(drv.written.back(), ref_drv.written.back())) << "tick " << i;
    }
    EXPECT_FALSE(joined.faulted()) << joined.fault();
    EXPECT_LT((arm->read().q - V2(0.5, -0.3)).norm(), 0.05) << "the target at rest holds the arm";
    EXPECT_TRUE(unjoined.faulted()) << "without join() the start check applies";
    EXPECT_EQ(unjoined.safety_json()["fault"]["what"], "q_m_start");
  }
}

// arc's master after a --join: the target starts at rest where the arm is, but nothing balances the
// environment torque rebuilt there (K_hat q + C_hat; no operator here). Felt at once, it pulls the
// target away with only B_hat's damping: a fresh start at the same position (K_hat = 50 at 0.5 rad)
// trips the joint-velocity limit within tens of ms. The join fades tau_env_hat in over
// safety.ramp_s: theta_ext_hat is used times i / (ramp_s / dt) at the join's i-th tick, and the arm
// settles without a fault.
TEST(MasterSafety, AJoinFadesTheEnvironmentTorqueInOverTheRamp) {
  std::vector<std::string> quiet = {"human.amplitude=[0, 0]", "disturbance.amplitude=[0, 0]", "safety.ramp_s=1"};
  const ExperimentConfig cfg = case1_10s(quiet);
  quiet.push_back("master.q0=[0.5, -0.3]");
  const ExperimentConfig there = case1_10s(quiet);
  const EnvVec theta0(cfg.estimator.theta0[0], cfg.estimator.theta0[1], cfg.estimator.theta0[2]);
  ASSERT_GT(theta0(1), 0.0) << "the case needs a spring in the estimate";

  auto fresh_arm = SimulatedArm::make_master(there);
  RecordingDriver fresh_drv(*fresh_arm);
  MasterLoopCore fresh(there, fresh_drv, fresh_arm.get());
  for (std::uint64_t k = 0; k < 3000 && !fresh.faulted(); ++k) fresh.tick(k);
  ASSERT_TRUE(fresh.faulted()) << "without a fade-in the case does not show what it is for";
  EXPECT_EQ(fresh.safety_json()["fault"]["what"], "qdot_m");

  auto arm = SimulatedArm::make_master(there);
  RecordingDriver drv(*arm);
  MasterLoopCore joined(cfg, drv, arm.get());
  joined.join();
  const std::uint64_t k0 = 4000, ramp_ticks = 1000;
  double qdot_peak = 0.0;
  for (std::uint64_t i = 1; i <= 3000; ++i) {
    const TelemetryRecord& r = joined.tick(k0 + i - 1);
    const double s = std::min(1.0, static_cast<double>(i) / static_cast<double>(ramp_ticks));
    for (int e = 0; e < 3; ++e)
      ASSERT_EQ(r.theta_ext_rx[static_cast<std::size_t>(e)], theta0(e) * s) << "tick " << i << " element " << e;
    qdot_peak = std::max(qdot_peak, arm->read().qdot.cwiseAbs().maxCoeff());
  }
  EXPECT_FALSE(joined.faulted()) << joined.fault();
  EXPECT_LT(qdot_peak, cfg.safety.master.qdot_max[0]);
  expect_bounded(drv.written, cfg.safety.master.tau_max);
}

// A restarted slave's estimator starts again from estimator.theta0: the master's target blends
// from the estimate it used to the new stream's over safety.ramp_s, instead of a step in the
// environment torque the operator feels (0.28 N m in one tick in e2e_fault_slave_restart). A stream
// that is lost and returns (the same estimator behind a restarted channel_shaper) is not blended.
TEST(MasterSafety, ARestartedSlavesEstimateIsBlendedInOverTheRamp) {
  const ExperimentConfig cfg = case1_10s({"safety.ramp_s=0.5"});
  auto arm = SimulatedArm::make_master(cfg);
  RecordingDriver drv(*arm);
  MasterLoopCore core(cfg, drv, arm.get());
  const double dt = core.dt();
  const EnvVec old_est(4.4, 95.0, -0.2), new_est(2.0, 50.0, 0.0), later(2.1, 51.0, -0.01);
  std::uint64_t k = 0;
  auto rx_col = [&](const TelemetryRecord& r) {
    return EnvVec(r.theta_ext_rx[0], r.theta_ext_rx[1], r.theta_ext_rx[2]);
  };
  for (; k < 2000; ++k) {  // the first slave's estimate
    core.offer(static_cast<double>(k) * dt, 0.0, old_est);
    ASSERT_EQ(rx_col(core.tick(k)), old_est);
  }
  core.set_input_stream(static_cast<double>(k) * dt, InputStream::kEnded, "test: end marker");
  for (const std::uint64_t end = k + 300; k < end; ++k) ASSERT_EQ(rx_col(core.tick(k)), old_est) << "kept while stale";
  core.set_input_stream(static_cast<double>(k) * dt, InputStream::kLive, "test: a new slave");
  const std::uint64_t ramp = 500;
  for (std::uint64_t i = 1; i <= ramp + 200; ++i, ++k) {
    core.offer(static_cast<double>(k) * dt, 0.0, new_est);
    const EnvVec used = rx_col(core.tick(k));
    const double s = static_cast<double>(i) / static_cast<double>(ramp);
    const EnvVec expected = i < ramp ? EnvVec(old_est + s * (new_est - old_est)) : new_est;
    for (int e = 0; e < 3; ++e) ASSERT_EQ(used(e), expected(e)) << "tick " << i << " of the blend, element " << e;
  }
  // Lost and back (no end marker): the same estimator, taken as it comes.
  core.set_input_stream(static_cast<double>(k) * dt, InputStream::kChannelLost, "test: shaper gone");
  for (const std::uint64_t end = k + 300; k < end; ++k) core.tick(k);
  core.set_input_stream(static_cast<double>(k) * dt, InputStream::kLive, "test: shaper back");
  core.offer(static_cast<double>(k) * dt, 0.0, later);
  EXPECT_EQ(rx_col(core.tick(k)), later);
  EXPECT_FALSE(core.faulted()) << core.fault();
  expect_bounded(drv.written, cfg.safety.master.tau_max);
}

// The slave's --join holds where its arm is until a q_m arrives, then ramps to it over
// safety.ramp_s, as after a stream's return: no step however far the arm is from master.q0.
TEST(SlaveSafety, AJoinHoldsWhereTheArmIsThenRampsToTheFirstQm) {
  std::vector<std::string> quiet = {"human.amplitude=[0, 0]", "disturbance.amplitude=[0, 0]",
                                    "environment.contact.enabled=true", "environment.contact.q_contact=[1, 1]",
                                    "safety.ramp_s=0.5"};
  const ExperimentConfig cfg = case1_10s(quiet);
  quiet.push_back("slave.q0=[0.4, -0.2]");
  const ExperimentConfig there = case1_10s(quiet);
  auto arm = SimulatedArm::make_slave(there);
  RecordingDriver drv(*arm);
  SlaveLoopCore core(cfg, drv, arm.get());
  core.join();
  const V2 q_join = arm->read().q;
  const double dt = core.dt();
  const auto live = [](double t) { return V2(0.01 * std::sin(t), 0.01 * std::cos(t)); };

  std::uint64_t k = 7000;
  for (const std::uint64_t end = k + 500; k < end; ++k) {  // nothing arrives yet: held where it is
    core.tick(k);
    ASSERT_TRUE(core.in_safe_mode()) << "tick " << k;
    ASSERT_EQ(core.reference_input(), q_join) << "tick " << k;
  }
  EXPECT_LT((arm->read().q - q_join).norm(), 0.02);
  V2 prev = core.reference_input();
  double max_excess = -1.0;
  const std::uint64_t k_first = k;
  for (; k < k_first + 1000; ++k) {
    const double t = static_cast<double>(k) * dt;
    core.offer(t, 0.0, live(t));
    core.tick(k);
    const V2 step = core.reference_input() - prev;
    for (int j = 0; j < 2; ++j)  // the ramp's rate, plus the live sample's own motion
      max_excess = std::max(max_excess, std::fabs(step(j)) - (std::fabs(live(t)(j) - q_join(j)) * dt / 0.5 +
                                                            std::fabs(live(t)(j) - live(t - dt)(j)) + 1e-15));
    prev = core.reference_input();
  }
  EXPECT_LE(max_excess, 0.0);
  EXPECT_FALSE(core.in_safe_mode());
  EXPECT_FALSE(core.faulted()) << core.fault();
  EXPECT_EQ(core.reference_input(), live(static_cast<double>(k - 1) * dt));  // the ramp is over
  EXPECT_LT((arm->read().q - live(static_cast<double>(k - 1) * dt)).norm(), 0.05);
  expect_bounded(drv.written, cfg.safety.slave.tau_max);
  const auto j = core.safety_json();
  ASSERT_EQ(j["transitions_total"], 2);
  EXPECT_EQ(j["transitions"][0]["to"], "safe_hold");
  EXPECT_NEAR(j["transitions"][0]["t"].get<double>(), 7.0, 1e-12);
  EXPECT_EQ(j["transitions"][1]["to"], "normal");
  EXPECT_NEAR(j["transitions"][1]["t"].get<double>(), static_cast<double>(k_first) * dt, 1e-12);

  // The same arm without join(): the start check's fault.
  auto arm2 = SimulatedArm::make_slave(there);
  RecordingDriver drv2(*arm2);
  SlaveLoopCore unjoined(cfg, drv2, arm2.get());
  unjoined.tick(k_first);
  EXPECT_EQ(unjoined.safety_json()["fault"]["what"], "q_s_start");
}

TEST(SlaveSafety, StreamEndHoldsFrozenThenResumesWithoutAJump) {
  // Without the thesis's Delta(t) (3 N m, which a PD hold cannot reject: see the README), the
  // hold's static error is the environment's torque over hold_kp.
  const ExperimentConfig cfg = case1_10s({"safety.ramp_s=0.5", "disturbance.amplitude=[0, 0]"});
  SlaveRig r(cfg);
  const double dt = r.core.dt();
  std::uint64_t k = 0;
  for (; k < 2000; ++k) {  // 2 s of tracking
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
  }
  ASSERT_FALSE(r.core.in_safe_mode());
  r.core.set_input_stream(r.t(k), InputStream::kEnded, "end of stream delivered");
  r.core.set_input_stream(r.t(k), InputStream::kEnded, "again");  // idempotent
  EXPECT_TRUE(r.core.in_safe_mode());
  EXPECT_EQ(r.core.transitions(), 1u);
  const ParamVec theta = arc_theta_s_hat(r.core);
  const EnvVec ext = r.core.theta_ext_hat();
  const V2 q_entry = r.arm->read().q;
  for (; k < 4000; ++k) {  // 2 s of hold: nothing arrives
    r.core.tick(k);
    ASSERT_TRUE(same_bits(arc_theta_s_hat(r.core), theta)) << "adaptation moved in safe mode at tick " << k;
    ASSERT_TRUE(same_bits(r.core.theta_ext_hat(), ext)) << "estimator moved in safe mode at tick " << k;
    ASSERT_EQ(r.core.reference_input(), q_entry);
  }
  // Held near the entry position, against the environment's spring: |K q + C| / hold_kp at most.
  const ArmState held = r.arm->read();
  for (int j = 0; j < 2; ++j)
    EXPECT_LT(std::fabs(held.q(j) - q_entry(j)), std::fabs(held.tau_interaction(j)) / cfg.safety.hold_kp[j] + 1e-4);
  EXPECT_LT(r.arm->read().qdot.norm(), 1e-3);

  // Live again: still holding until a sample has been accepted.
  r.core.set_input_stream(r.t(k), InputStream::kLive, "stream live again");
  for (int i = 0; i < 50; ++i, ++k) r.core.tick(k);
  EXPECT_TRUE(r.core.in_safe_mode());
  ASSERT_TRUE(same_bits(arc_theta_s_hat(r.core), theta));
  // Samples flow: the first accepted one ends the hold; the filter input ramps.
  V2 prev = r.core.reference_input();
  double max_excess = -1.0;
  const std::uint64_t k_resume = k;
  for (; k < k_resume + 1000; ++k) {
    const double t = r.t(k);
    r.core.offer(t, 0.0, r.live(t));
    r.core.tick(k);
    const V2 step = r.core.reference_input() - prev;
    const V2 live_step = r.live(t) - r.live(t - dt);
    for (int j = 0; j < 2; ++j)
      max_excess = std::max(max_excess, std::fabs(step(j)) - (std::fabs(r.live(t)(j) - q_entry(j)) * dt / 0.5 +
                                                            std::fabs(live_step(j)) + 1e-15));
    prev = r.core.reference_input();
  }
  EXPECT_LE(max_excess, 0.0);
  EXPECT_FALSE(r.core.in_safe_mode());
  EXPECT_EQ(r.core.reference_input(), r.live(r.t(k - 1)));  // the ramp is over: the live sample
  EXPECT_FALSE(same_bits(arc_theta_s_hat(r.core), theta)) << "adaptation did not resume";
  expect_bounded(r.driver.written, cfg.safety.slave.tau_max);
  const auto j = r.core.safety_json();
  ASSERT_EQ(j["transitions_total"], 2);
  EXPECT_EQ(j["transitions"][0]["to"], "safe_hold");
  EXPECT_EQ(j["transitions"][0]["reason"], "end of stream delivered");
  EXPECT_NEAR(j["transitions"][0]["t"].get<double>(), 2.0, 1e-12);
  EXPECT_EQ(j["transitions"][1]["to"], "normal");
  EXPECT_NEAR(j["transitions"][1]["t"].get<double>(), r.t(k_resume), 1e-12);
  EXPECT_EQ(j["safe_mode_ticks"], 2050);
  EXPECT_FALSE(r.core.faulted());
}

TEST(SlaveSafety, ChannelLossWhileHoldingKeepsTheHoldPosition) {
  SlaveRig r(case1_10s());
  std::uint64_t k = 0;
  for (; k < 500; ++k) {
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
  }
  r.core.set_input_stream(r.t(k), InputStream::kEnded, "ended");
  for (int i = 0; i < 200; ++i, ++k) r.core.tick(k);
  const V2 hold = r.core.reference_input();
  r.core.set_input_stream(r.t(k), InputStream::kChannelLost, "shaper gone");
  for (int i = 0; i < 200; ++i, ++k) r.core.tick(k);
  EXPECT_EQ(r.core.reference_input(), hold);
  EXPECT_EQ(r.core.transitions(), 1u);
  EXPECT_EQ(r.core.safety_json()["stream"], "channel_lost");
}

// A q_m taken into use that is not continuous with the one before it: 2 s of live(t), then
// `gap_ticks` ticks without a sample, then (announced as following refused samples, if `refused`)
// live(t) + step for 1.5 s. Before, such a sample stepped the reference-filter input, and the arc
// law answered a 1.2 rad step with -41453 N m in one tick (the stop 26 note).
struct StepRun {
  V2 r_before;                    // the filter input of the last tick before the new sample
  std::vector<V2> r, x;           // from the new sample on: the filter input and the sample in use
  V2 tau_peak = V2::Zero();       // the largest |tau_s| commanded per joint (before saturation) from then on
  std::uint64_t after_refusal = 0, after_gap = 0;
  double offset_max = 0.0, last_t = -1.0;  // safety_json()["reference_fades"]
  bool faulted = false;
};
StepRun run_step(const ExperimentConfig& cfg, std::uint64_t gap_ticks, bool refused, const V2& step) {
  SlaveRig rig(cfg);
  std::uint64_t k = 0;
  for (; k < 2000; ++k) {
    rig.core.offer(rig.t(k), 0.0, rig.live(rig.t(k)));
    rig.core.tick(k);
  }
  for (const std::uint64_t end = k + gap_ticks; k < end; ++k) rig.core.tick(k);
  StepRun run;
  run.r_before = rig.core.reference_input();
  if (refused) rig.core.input_refused();
  for (const std::uint64_t end = k + 1500; k < end; ++k) {
    const V2 x = rig.live(rig.t(k)) + step;
    rig.core.offer(rig.t(k), 0.0, x);
    const TelemetryRecord& rec = rig.core.tick(k);
    run.r.push_back(rig.core.reference_input());
    run.x.push_back(x);
    run.tau_peak = run.tau_peak.cwiseMax(V2(rec.tau_s.cwiseAbs()));
  }
  run.after_refusal = rig.core.fades_after_refusal();
  run.after_gap = rig.core.fades_after_gap();
  run.faulted = rig.core.faulted();
  const auto fades = rig.core.safety_json()["reference_fades"];
  run.offset_max = fades["offset_max_rad"].get<double>();
  if (!fades["last_t"].is_null()) run.last_t = fades["last_t"].get<double>();
  return run;
}

// The fade's properties along the run: the first input is the last one before (no step); between
// ticks the input moves at most |d0| dt / ramp_s beyond the sample's own motion; it is the sample
// from ramp_s on.
void expect_faded(const StepRun& run, double dt, double ramp_s) {
  ASSERT_FALSE(run.r.empty());
  const V2 d0 = run.r_before - run.x[0];
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(run.r[0](j), run.r_before(j), 1e-15);
  double max_excess = -1.0;
  for (std::size_t i = 1; i < run.r.size(); ++i)
    for (int j = 0; j < 2; ++j)
      max_excess = std::max(max_excess, std::fabs(run.r[i](j) - run.r[i - 1](j)) -
                                            (std::fabs(d0(j)) * dt / ramp_s + std::fabs(run.x[i](j) - run.x[i - 1](j)) + 1e-12));
  EXPECT_LE(max_excess, 0.0);
  const auto ramp_ticks = static_cast<std::size_t>(std::llround(ramp_s / dt));
  for (std::size_t i = ramp_ticks + 1; i < run.r.size(); ++i) ASSERT_EQ(run.r[i], run.x[i]) << "tick " << i;
  EXPECT_FALSE(run.faulted);
}

TEST(SlaveSafety, ASampleAfterRefusedOnesFadesItsStepInsteadOfSteppingTheReference) {
  const ExperimentConfig cfg = case1_10s({"safety.ramp_s=0.5", "disturbance.amplitude=[0, 0]"});
  const V2 step(0.3, -0.2);  // where a master's arm that teleported would be
  const double dt = 1.0 / cfg.run.rate_hz;
  const StepRun faded = run_step(cfg, 100, true, step);  // 0.1 s of refused samples: far within reference_gap_s
  expect_faded(faded, dt, 0.5);
  EXPECT_EQ(faded.after_refusal, 1u);
  EXPECT_EQ(faded.after_gap, 0u);
  EXPECT_NEAR(faded.offset_max, (faded.r_before - faded.x[0]).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_NEAR(faded.last_t, 2.1, 1e-12);  // the first tick after 2 s of samples and 0.1 s of refusals
  for (int j = 0; j < 2; ++j)  // no command at the limits
    EXPECT_LT(faded.tau_peak(j), cfg.safety.slave.tau_max[static_cast<std::size_t>(j)]) << "joint " << j;

  // The same samples without the refusals announced are taken as they come: the input steps.
  const StepRun stepped = run_step(cfg, 100, false, step);
  EXPECT_EQ(stepped.after_refusal + stepped.after_gap, 0u);
  EXPECT_EQ(stepped.r[0], stepped.x[0]);
  EXPECT_GT((stepped.r[0] - stepped.r_before).cwiseAbs().maxCoeff(), 0.9 * 0.3);
  std::printf("tau_s peak per joint (N m): faded %.1f, %.1f; stepped %.1f, %.1f%s\n", faded.tau_peak(0),
              faded.tau_peak(1), stepped.tau_peak(0), stepped.tau_peak(1), stepped.faulted ? " (then a fault)" : "");
  EXPECT_GT(stepped.tau_peak.maxCoeff(), 3.0 * faded.tau_peak.maxCoeff());
}

TEST(SlaveSafety, ASampleAfterAGapLongerThanReferenceGapFadesItsStep) {
  const ExperimentConfig cfg = case1_10s({"safety.ramp_s=0.5", "safety.reference_gap_s=0.5", "disturbance.amplitude=[0, 0]"});
  const V2 step(0.3, -0.2);
  const double dt = 1.0 / cfg.run.rate_hz;
  const StepRun faded = run_step(cfg, 800, false, step);  // 0.8 s without a sample, e.g. a loss burst
  expect_faded(faded, dt, 0.5);
  EXPECT_EQ(faded.after_gap, 1u);
  EXPECT_EQ(faded.after_refusal, 0u);
  // A gap within reference_gap_s is the channel's own: every sample is taken as it is (a step as
  // small as such a gap gives, or the step faults the arm).
  const StepRun within = run_step(cfg, 300, false, V2(0.01, -0.01));
  EXPECT_EQ(within.after_gap, 0u);
  for (std::size_t i = 0; i < within.r.size(); ++i) ASSERT_EQ(within.r[i], within.x[i]) << "tick " << i;
}

TEST(SlaveSafety, TheFirstSampleAfterAHoldIsRampedNotFaded) {
  SlaveRig r(case1_10s({"safety.ramp_s=0.5"}));
  std::uint64_t k = 0;
  for (; k < 500; ++k) {
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
  }
  r.core.set_input_stream(r.t(k), InputStream::kEnded, "ended");
  for (int i = 0; i < 4000; ++i, ++k) r.core.tick(k);  // 4 s: longer than reference_gap_s
  r.core.input_refused();  // refusals during the hold are the hold's business
  r.core.set_input_stream(r.t(k), InputStream::kLive, "live");
  for (int i = 0; i < 100; ++i, ++k) {
    r.core.offer(r.t(k), 0.0, r.live(r.t(k)));
    r.core.tick(k);
  }
  EXPECT_FALSE(r.core.in_safe_mode());
  EXPECT_EQ(r.core.fades_after_gap() + r.core.fades_after_refusal(), 0u);
  EXPECT_TRUE(r.core.safety_json()["ramp_active"].get<bool>());
}

TEST(MasterSafety, StaleEstimateKeepsTheLastOneFlagsItAndCounts) {
  const ExperimentConfig cfg = case1_10s();
  auto arm = SimulatedArm::make_master(cfg);
  RecordingDriver driver(*arm);
  MasterLoopCore core(cfg, driver, arm.get());
  const EnvVec last(3.0, 70.0, -0.1);
  std::uint64_t k = 0;
  for (; k < 1000; ++k) {
    core.offer(k * core.dt(), 0.0, k < 999 ? EnvVec(2.0, 50.0, 0.0) : last);
    core.tick(k);
  }
  core.set_input_stream(k * core.dt(), InputStream::kChannelLost, "channel_shaper gone");
  EXPECT_TRUE(core.estimate_stale());
  EXPECT_TRUE(core.in_safe_mode());
  double q_d_lo = 1e9, q_d_hi = -1e9;
  for (int i = 0; i < 2000; ++i, ++k) {
    const TelemetryRecord& rec = core.tick(k);
    ASSERT_EQ(to_vec(rec.theta_ext_rx), last);
    q_d_lo = std::min(q_d_lo, rec.q_d[0]);
    q_d_hi = std::max(q_d_hi, rec.q_d[0]);
  }
  EXPECT_GT(q_d_hi - q_d_lo, 1e-4) << "the target impedance stopped while the estimate was stale";
  core.set_input_stream(k * core.dt(), InputStream::kLive, "live");
  core.tick(k++);
  EXPECT_FALSE(core.estimate_stale());
  const auto j = core.safety_json();
  EXPECT_EQ(j["estimate_stale_ticks"], 2000);
  EXPECT_EQ(j["transitions_total"], 2);
  EXPECT_EQ(j["transitions"][0]["to"], "estimate_stale");
  EXPECT_EQ(j["transitions"][0]["reason"], "channel_shaper gone");
  EXPECT_FALSE(core.faulted());
  expect_bounded(driver.written, cfg.safety.master.tau_max);
}

TEST(MasterSafety, NonFiniteEstimateNeverReachesTheArm) {
  const ExperimentConfig cfg = case1_10s();
  auto arm = SimulatedArm::make_master(cfg);
  RecordingDriver driver(*arm);
  MasterLoopCore core(cfg, driver, arm.get());
  for (std::uint64_t k = 0; k < 1000; ++k) {
    core.offer(k * core.dt(), 0.0, k == 300 ? EnvVec(kNaN, 50.0, 0.0) : EnvVec(2.0, 50.0, 0.0));
    core.tick(k);
  }
  EXPECT_EQ(core.fault(), "theta_ext_rx[1] = nan at t = 0.3 s (bound 1000)");
  expect_bounded(driver.written, cfg.safety.master.tau_max);
  EXPECT_TRUE(core.q_m().allFinite());
}

TEST(MasterSafety, SaturationIsCountedPerJoint) {
  // A tau_max below the thesis's torques: every tick is clamped and counted, the bound holds.
  const ExperimentConfig cfg = case1_10s({"safety.master.tau_max=[30, 50]"});
  auto arm = SimulatedArm::make_master(cfg);
  RecordingDriver driver(*arm);
  MasterLoopCore core(cfg, driver, arm.get());
  std::array<std::uint64_t, 2> over{};
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const TelemetryRecord& rec = core.tick(k);  // tau_m: the command before saturation
    for (std::size_t j = 0; j < 2; ++j) over[j] += std::fabs(rec.tau_m[j]) > cfg.safety.master.tau_max[j];
  }
  EXPECT_FALSE(core.faulted());
  expect_bounded(driver.written, cfg.safety.master.tau_max);
  EXPECT_EQ(core.limiter().saturated(), std::vector<std::uint64_t>(over.begin(), over.end()));
  EXPECT_GT(over[0], 100u);
  EXPECT_EQ(over[1], 0u);
}


// The largest |tau[k] - tau[k-1]| of the commands a driver got, per joint.
V2 largest_step(const std::vector<V2>& written) {
  V2 m = V2::Zero();
  for (std::size_t k = 1; k < written.size(); ++k) m = m.cwiseMax((written[k] - written[k - 1]).cwiseAbs());
  return m;
}

// safety.<side>.limit_rate (libfranka's limitRate): through the tracking of Case 1 (its sgn terms
// step 10-11 N m a tick), a bad q_m at 0.5 s and the fault hold after it, no two commands the arm
// gets differ by more than tau_rate_max dt; without it the same run steps far more, and the steps
// above the bound are counted all the same.
TEST(SlaveSafety, WithLimitRateNoTwoCommandsStepMoreThanTheRateBound) {
  const double dt = 1e-3, rate = 1000.0;
  auto run = [&](bool limit) {
    auto r = std::make_unique<SlaveRig>(case1_10s({"safety.slave.limit_rate=" + std::string(limit ? "true" : "false")}));
    for (std::uint64_t k = 0; k < 1500; ++k) {
      const double t = r->t(k);
      r->core.offer(t, 0.0, k == 500 ? V2(kNaN, 0.0) : r->live(t));
      r->core.tick(k);
    }
    return r;
  };
  const auto limited = run(true), free = run(false);
  ASSERT_TRUE(limited->core.faulted());  // the bad sample: a fault hold from tick 500
  expect_bounded(limited->driver.written, limited->cfg.safety.slave.tau_max);
  const V2 step = largest_step(limited->driver.written), free_step = largest_step(free->driver.written);
  const auto j = limited->core.safety_json(), jf = free->core.safety_json();
  for (int i = 0; i < 2; ++i) {
    EXPECT_LE(step(i), rate * dt * (1.0 + 1e-12)) << "joint " << i;
    EXPECT_GT(free_step(i), 3.0 * rate * dt) << "joint " << i;  // the bound is not idle
    EXPECT_GT(j["rate_over_ticks"][i].get<std::uint64_t>(), 100u);
    EXPECT_GT(jf["rate_over_ticks"][i].get<std::uint64_t>(), 100u);
    EXPECT_NEAR(j["tau_rate_seen_max"][i].get<double>(), step(i) / dt, 1e-6);
    EXPECT_NEAR(jf["tau_rate_seen_max"][i].get<double>(), free_step(i) / dt, 1e-6);
  }
  EXPECT_TRUE(j["limit_rate"].get<bool>());
  EXPECT_FALSE(jf["limit_rate"].get<bool>());
  std::printf("largest step per tick (N m): limited %.3f, %.3f; free %.3f, %.3f\n", step(0), step(1), free_step(0),
              free_step(1));
}

TEST(MasterSafety, WithLimitRateNoTwoCommandsStepMoreThanTheRateBound) {
  const ExperimentConfig cfg = case1_10s({"safety.master.limit_rate=true", "safety.master.tau_rate_max=[2000, 1500]"});
  auto arm = SimulatedArm::make_master(cfg);
  RecordingDriver driver(*arm);
  MasterLoopCore core(cfg, driver, arm.get());
  for (std::uint64_t k = 0; k < 2000; ++k) core.tick(k);
  EXPECT_FALSE(core.faulted());
  const V2 step = largest_step(driver.written);
  EXPECT_LE(step(0), 2.0 * (1.0 + 1e-12));
  EXPECT_LE(step(1), 1.5 * (1.0 + 1e-12));
  EXPECT_GT(core.limiter().rate_over()[0], 100u);
}

// Every controller.type (issue 7): one bad element in any field of the sample in use (NaN or 1e300)
// never reaches an arm: every command written is finite and within tau_max, and the receiving core
// latches a fault naming the field. The two cores exchange out() directly (no delay).
namespace every_controller {

struct Pair {
  explicit Pair(const ExperimentConfig& c)
      : cfg(c),
        m_arm(SimulatedArm::make_master(cfg)),
        s_arm(SimulatedArm::make_slave(cfg)),
        m_drv(*m_arm),
        s_drv(*s_arm),
        master(cfg, m_drv, m_arm.get()),
        slave(cfg, s_drv, s_arm.get()) {}
  ExperimentConfig cfg;
  std::unique_ptr<SimulatedArm> m_arm, s_arm;
  RecordingDriver m_drv, s_drv;
  MasterLoopCore master;
  SlaveLoopCore slave;
};

// field: which element to corrupt at tick 300 (forward: at the slave; backward: at the master).
void run_with_bad_field(const std::string& type, bool forward, int field, double bad) {
  std::vector<std::string> sets = {"controller.type=" + type};
  if (type == "wave" || type == "tdpa") sets.push_back("arm.model=linear");
  Pair p(case1_10s(sets));
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const double t = static_cast<double>(k) * p.master.dt();
    if (k > 0) {
      BackwardSample b = p.slave.out();
      ForwardSample f = p.master.out();
      if (k == 300) {
        if (forward) {
          JointVec* fields[] = {&f.q, &f.qdot, &f.w, &f.energy};
          (*fields[field])(1) = bad;
        } else {
          if (field == 0) b.theta_ext(1) = bad;
          JointVec* fields[] = {nullptr, &b.q, &b.qdot, &b.w, &b.effort, &b.energy};
          if (field > 0) (*fields[field])(1) = bad;
        }
      }
      p.master.offer(t - p.master.dt(), p.master.dt(), b);
      p.slave.offer(t - p.master.dt(), p.master.dt(), f);
    }
    p.master.tick(k);
    p.slave.tick(k);
  }
  const std::string what = type + (forward ? " forward field " : " backward field ") + std::to_string(field);
  SCOPED_TRACE(what);
  expect_bounded(p.m_drv.written, p.cfg.safety.master.tau_max);
  expect_bounded(p.s_drv.written, p.cfg.safety.slave.tau_max);
  EXPECT_TRUE(forward ? p.slave.faulted() : p.master.faulted()) << what;
  EXPECT_FALSE(forward ? p.master.faulted() : p.slave.faulted()) << what;
}

TEST(EveryControllerSafety, BadReceivedFieldNeverReachesTheArm) {
  for (const char* type : {"arc", "wave", "hashemzadeh", "tdpa"})
    for (double bad : {kNaN, 1e300}) {
      for (int f = 0; f < 4; ++f) run_with_bad_field(type, true, f, bad);
      for (int f = 0; f < 6; ++f) run_with_bad_field(type, false, f, bad);
    }
}

// A side's own arm reading that failed its checks is never sent (published_arm_state.hpp): the
// faulting side sends the last state that passed, at rest, so the other side tracks a holding arm and
// keeps running. Before, a master glitch (q = 1e6, or a joint past its limit) went on the wire and
// the slave refused it with a fault of its own: one glitch stopped both arms.
struct Sent {
  JointVec q, qdot;
};

void run_with_bad_reading(const std::string& type, bool master_side, double bad) {
  std::vector<std::string> sets = {"controller.type=" + type};
  if (type == "wave" || type == "tdpa") sets.push_back("arm.model=linear");
  Pair p(case1_10s(sets));
  RecordingDriver& drv = master_side ? p.m_drv : p.s_drv;
  SimulatedArm& arm = master_side ? *p.m_arm : *p.s_arm;
  // Which fields carry this side's own arm state (link_sample.hpp): q always forward, backward not
  // for arc; qdot for hashemzadeh and tdpa.
  const bool sends_q = master_side || type != "arc";
  const bool sends_qdot = type == "hashemzadeh" || type == "tdpa";
  JointVec last_good;
  std::vector<JointVec> measured(1000);
  for (std::uint64_t k = 0; k < 1000; ++k) {
    const double t = static_cast<double>(k) * p.master.dt();
    if (k > 0) {
      ASSERT_TRUE(p.master.has_out() && p.slave.has_out()) << "tick " << k;
      p.master.offer(t - p.master.dt(), p.master.dt(), p.slave.out());
      p.slave.offer(t - p.master.dt(), p.master.dt(), p.master.out());
    }
    if (k == 300) drv.corrupt = [bad](ArmState& s) { s.q(0) = bad; };
    if (k == 310) drv.corrupt = nullptr;
    measured[k] = arm.read().q;  // what this tick reads, before any corruption
    if (k == 299) last_good = measured[k];
    p.master.tick(k);
    p.slave.tick(k);
    const Sent sent = master_side ? Sent{p.master.out().q, p.master.out().qdot} : Sent{p.slave.out().q, p.slave.out().qdot};
    if (k >= 300 && k < 310) {
      if (sends_q) {
        ASSERT_EQ(sent.q, last_good) << "tick " << k;
      }
      if (sends_qdot) {
        ASSERT_EQ(sent.qdot, JointVec::Zero(2)) << "tick " << k;
      }
    } else if (sends_q) {
      ASSERT_EQ(sent.q, measured[k]) << "tick " << k;  // a reading that passed: sent as it is
    }
  }
  expect_bounded(p.m_drv.written, p.cfg.safety.master.tau_max);
  expect_bounded(p.s_drv.written, p.cfg.safety.slave.tau_max);
  EXPECT_TRUE(master_side ? p.master.faulted() : p.slave.faulted());
  EXPECT_FALSE(master_side ? p.slave.faulted() : p.master.faulted())
      << (master_side ? p.slave.fault() : p.master.fault());
}

TEST(EveryControllerSafety, AFailedArmReadingIsNeverSent) {
  const ExperimentConfig cfg = case1_10s();
  for (const char* type : {"arc", "wave", "hashemzadeh", "tdpa"})
    for (const bool master_side : {true, false}) {
      const double past_limit = (master_side ? cfg.safety.master.q_max : cfg.safety.slave.q_max)[0] + 0.3;
      for (const double bad : {kNaN, 1e6, past_limit}) {
        SCOPED_TRACE(std::string(type) + (master_side ? " master" : " slave") + " q(0) = " + std::to_string(bad));
        run_with_bad_reading(type, master_side, bad);
      }
    }
}

// Until its arm has given a state that passed, a side has nothing to send: not zeros, not the
// failed reading.
TEST(EveryControllerSafety, NothingIsSentBeforeAStatePassed) {
  for (const bool master_side : {true, false}) {
    SCOPED_TRACE(master_side ? "master" : "slave");
    Pair p(case1_10s());
    (master_side ? p.m_drv : p.s_drv).corrupt = [](ArmState& s) { s.q(1) = 1e6; };
    for (std::uint64_t k = 0; k < 20; ++k) {
      if (k == 10) (master_side ? p.m_drv : p.s_drv).corrupt = nullptr;
      const JointVec q = (master_side ? *p.m_arm : *p.s_arm).read().q;
      p.master.tick(k);
      p.slave.tick(k);
      ASSERT_EQ(master_side ? p.master.has_out() : p.slave.has_out(), k >= 10) << "tick " << k;
      ASSERT_TRUE(master_side ? p.slave.has_out() : p.master.has_out()) << "tick " << k;
      if (master_side && k >= 10) {
        ASSERT_EQ(p.master.out().q, q) << "tick " << k;
      }
    }
    EXPECT_TRUE(master_side ? p.master.faulted() : p.slave.faulted());
  }
}

}  // namespace every_controller

}  // namespace
}  // namespace teleop
