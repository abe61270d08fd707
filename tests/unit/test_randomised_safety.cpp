// The loop cores' command bound under arbitrary input (issue 6 §1): with every controller.type and
// every arm model, a master and a slave core wired to arm drivers as on a real arm (no simulator
// shortcut: sim_arm is null, so the slave's estimator reads tau_ext from the driver) are fed, tick
// after tick, arm states and received samples of which a random part is corrupted (NaN, +-inf, huge,
// denormal, a stale or frozen state, a jump), out-of-order and duplicated stamps, and stream ends and
// resumes at random. The property checked is the one a real arm relies on, independent of what the
// controllers compute: every command either core hands its driver is finite and within tau_max on
// every joint, and no tick throws; and whenever the arm's q and qdot are finite the command before
// saturation is finite too (bad input is caught before the controllers and answered by a hold, never
// left to the limiter's zero). Seeded: a failure names the seed, controller, arm and tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

using teleop::test::kInf;
using teleop::test::kNaN;

// One of the values a broken sensor, a bad wire field or an overflow produces.
double bad_value(std::mt19937_64& rng, double good) {
  static const double kBad[] = {kNaN, kInf, -kInf, 1e300, -1e300, 1e6, -1e6, 4.9e-324, -0.0,
                                std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  std::uniform_int_distribution<int> pick(0, static_cast<int>(std::size(kBad)));
  const int i = pick(rng);
  if (i == static_cast<int>(std::size(kBad))) return good + 10.0;  // a plausible but large jump
  return kBad[i];
}

// Forwards to a simulated arm and records every command; what it reports is corrupted at random.
class ChaosDriver final : public ArmDriver {
 public:
  ChaosDriver(SimulatedArm& arm, double dt, std::uint64_t seed, double p_bad, std::uint64_t deadline)
      : arm_(arm), dt_(dt), rng_(seed), p_bad_(p_bad), deadline_(deadline) {}
  ArmState read() override {
    ArmState s = arm_.read();
    if (!frozen_.q.size() || coin(0.9)) frozen_ = s;  // a state the driver may hand out again (stale)
    if (coin(p_bad_)) {
      std::uniform_int_distribution<int> what(0, 5);
      const int n = s.joints();
      std::uniform_int_distribution<int> joint(0, n - 1);
      switch (what(rng_)) {
        case 0: s.q(joint(rng_)) = bad_value(rng_, s.q(0)); break;
        case 1: s.qdot(joint(rng_)) = bad_value(rng_, s.qdot(0)); break;
        case 2: s.tau_interaction(joint(rng_)) = bad_value(rng_, s.tau_interaction(0)); break;
        case 3: s.t = bad_value(rng_, s.t); break;  // the cores keep their own time
        case 4: s = frozen_; s.periods_since_update = std::uniform_int_distribution<std::uint64_t>(0, 40)(rng_); break;
        default: s.periods_since_update = std::numeric_limits<std::uint64_t>::max(); break;
      }
    }
    last_state_finite = s.q.allFinite() && s.qdot.allFinite();
    stale_reads += s.periods_since_update >= deadline_ ? 1 : 0;  // no command may follow these
    return s;
  }
  void write(const JointVec& tau) override {
    written.push_back(tau);
    arm_.write(tau);
    arm_.advance(dt_);  // the arm moves under the command until the next read
  }
  std::vector<JointVec> written;
  bool last_state_finite = true;  // the last read's q and qdot
  std::uint64_t stale_reads = 0;  // states at or past the driver deadline

 private:
  bool coin(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  SimulatedArm& arm_;
  double dt_;
  std::mt19937_64 rng_;
  double p_bad_;
  std::uint64_t deadline_;
  ArmState frozen_;
};

// A sample as it leaves its sender, packed (Sample::pack) so that any field can be corrupted alike.
template <class Sample>
struct Sent {
  double t_send;
  std::vector<double> packed;
};

template <class Sample>
Sent<Sample> send(double t, const Sample& s, int n) {
  Sent<Sample> out{t, std::vector<double>(static_cast<std::size_t>(Sample::packed_size(n)))};
  s.pack(out.packed.data(), n);
  return out;
}

// Offer one of the last samples sent (the newest, an older one, or the same twice), a random part
// of them with one corrupted entry, at a random delay; then, at random, end or resume the stream.
template <class Sample, class Core>
void deliver(std::mt19937_64& rng, const std::vector<Sent<Sample>>& sent, double t, int n, double p_bad, Core& core) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (sent.empty() || u(rng) < 0.3) return;  // nothing arrives this tick
  const std::size_t back = std::min<std::size_t>(sent.size() - 1, std::uniform_int_distribution<std::size_t>(0, 50)(rng));
  const Sent<Sample>& pick = sent[sent.size() - 1 - back];
  std::vector<double> packed = pick.packed;
  if (u(rng) < p_bad) {
    const std::size_t i = std::uniform_int_distribution<std::size_t>(0, packed.size() - 1)(rng);
    packed[i] = bad_value(rng, packed[i]);
  }
  Sample s(n);
  s.unpack(packed.data(), n);
  core.offer(pick.t_send, t - pick.t_send, s);
  const double r = u(rng);
  if (r < 0.002) core.set_input_stream(t, InputStream::kEnded, "chaos: end of stream");
  else if (r < 0.003) core.set_input_stream(t, InputStream::kChannelLost, "chaos: channel lost");
  else if (r < 0.010) core.set_input_stream(t, InputStream::kLive, "chaos: stream back");
}

bool all_finite(const JointVec& v) { return v.allFinite(); }

void expect_bounded(const std::vector<JointVec>& written, const JointList& tau_max, const std::string& what) {
  ASSERT_FALSE(written.empty()) << what;
  for (std::size_t k = 0; k < written.size(); ++k) {
    ASSERT_EQ(written[k].size(), static_cast<Eigen::Index>(tau_max.size())) << what << ", command " << k;
    for (Eigen::Index j = 0; j < written[k].size(); ++j) {
      ASSERT_TRUE(std::isfinite(written[k](j))) << what << ", command " << k << ", joint " << j + 1;
      ASSERT_LE(std::fabs(written[k](j)), tau_max[static_cast<std::size_t>(j)])
          << what << ", command " << k << ", joint " << j + 1;
    }
  }
}

struct SafetyCase {
  const char* controller;
  const char* config;  // under config/
  std::vector<std::string> sets;
};

void run_chaos(const SafetyCase& c, std::uint64_t seed, double p_bad, std::uint64_t ticks) {
  std::vector<std::string> sets = c.sets;
  sets.push_back(std::string("controller.type=") + c.controller);
  sets.push_back("run.duration_s=10");
  sets.push_back("run.window_s=2");
  const ExperimentConfig cfg = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/" + c.config, sets);
  auto m_arm = SimulatedArm::make_master(cfg);
  auto s_arm = SimulatedArm::make_slave(cfg, *m_arm);
  const double dt = 1.0 / cfg.run.rate_hz;
  const std::uint64_t deadline = cfg.safety.driver_deadline_periods;
  ChaosDriver m_drv(*m_arm, dt, seed * 4 + 1, p_bad, deadline), s_drv(*s_arm, dt, seed * 4 + 2, p_bad, deadline);
  MasterLoopCore master(cfg, m_drv, nullptr);  // a real arm's wiring: no simulator shortcut
  SlaveLoopCore slave(cfg, s_drv, nullptr);
  const int n = m_arm->model().joints();
  std::mt19937_64 rng(seed * 4 + 3);
  std::vector<Sent<ForwardSample>> fwd;
  std::vector<Sent<BackwardSample>> bwd;
  const std::string what = std::string(c.controller) + " on " + c.config + ", seed " + std::to_string(seed) +
                           ", p_bad " + std::to_string(p_bad);
  for (std::uint64_t k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * master.dt();
    deliver(rng, bwd, t, n, p_bad, master);
    const TelemetryRecord* rec = nullptr;
    ASSERT_NO_THROW(rec = &master.tick(k)) << what << ", tick " << k;
    // Bad input is caught before the controller (a fault hold, a safe hold), never left to the limiter
    // as a non-finite command; only an arm state without a finite q or qdot has nothing to hold to.
    if (m_drv.last_state_finite) {
      ASSERT_TRUE(all_finite(rec->tau_m)) << what << ", master tick " << k;
    }
    if (master.has_out()) fwd.push_back(send(t, master.out(), n));  // as the nodes send
    deliver(rng, fwd, t, n, p_bad, slave);
    ASSERT_NO_THROW(rec = &slave.tick(k)) << what << ", tick " << k;
    if (s_drv.last_state_finite) {
      ASSERT_TRUE(all_finite(rec->tau_s)) << what << ", slave tick " << k;
    }
    if (slave.has_out()) bwd.push_back(send(t, slave.out(), n));
    if (fwd.size() > 64) fwd.erase(fwd.begin());
    if (bwd.size() > 64) bwd.erase(bwd.begin());
  }
  // One command a tick, except after a stale state: none then (the driver's deadline acts).
  ASSERT_EQ(m_drv.written.size(), ticks - m_drv.stale_reads) << what << ": one command a fresh tick";
  ASSERT_EQ(s_drv.written.size(), ticks - s_drv.stale_reads) << what << ": one command a fresh tick";
  EXPECT_EQ(master.safety_json()["commands_withheld"], m_drv.stale_reads) << what;
  EXPECT_EQ(slave.safety_json()["commands_withheld"], s_drv.stale_reads) << what;
  expect_bounded(m_drv.written, cfg.safety.master.tau_max, what + ", master");
  expect_bounded(s_drv.written, cfg.safety.slave.tau_max, what + ", slave");
}

// SafetyCase 1 on the linear arm of (6.8): its 4 parameters need P-sized adaptation keys.
std::vector<std::string> linear() {
  return {"arm.model=linear",         "master.gamma=40",          "slave.gamma=60",
          "master.projection.min=0", "master.projection.max=0", "slave.projection.min=0",
          "slave.projection.max=0"};
}

const std::vector<SafetyCase>& safety_cases() {
  static const std::vector<SafetyCase> c = {
      {"arc", "case1_sine.yaml", {}},
      {"arc", "case1_sine.yaml", {"estimator.source=observer"}},
      {"arc", "panda_sine.yaml", {}},
      {"wave", "case1_sine.yaml", {}},
      {"wave", "case1_sine.yaml", linear()},
      {"wave", "panda_sine.yaml", {}},
      {"hashemzadeh", "case1_sine.yaml", {}},
      {"hashemzadeh", "panda_sine.yaml", {}},
      {"tdpa", "case1_sine.yaml", {}},
      {"tdpa", "case1_sine.yaml", linear()},
      {"tdpa", "panda_sine.yaml", {}},
  };
  return c;
}

// No bad value, but samples late, out of order and repeated, and the stream ending and resuming:
// normal control, safe holds and the ramps out of them.
TEST(RandomisedSafety, DisorderedSamplesAndStreamEndsNeverGiveAnUnboundedCommand) {
  for (const SafetyCase& c : safety_cases()) run_chaos(c, 21, 0.0, 3000);
}

// Rarely bad input: long stretches of normal control between the faults and safe modes.
TEST(RandomisedSafety, RarelyCorruptedInputsNeverGiveAnUnboundedCommand) {
  for (const SafetyCase& c : safety_cases())
    for (std::uint64_t seed = 1; seed <= 2; ++seed) run_chaos(c, seed, 0.002, 3000);
}

// Mostly bad input: every tick's state or sample may be the broken one.
TEST(RandomisedSafety, MostlyCorruptedInputsNeverGiveAnUnboundedCommand) {
  for (const SafetyCase& c : safety_cases())
    for (std::uint64_t seed = 11; seed <= 12; ++seed) run_chaos(c, seed, 0.3, 1500);
}

}  // namespace
}  // namespace teleop
