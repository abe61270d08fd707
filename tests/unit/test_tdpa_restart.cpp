// tdpa across a node restart (--join) in a running experiment: the two loop cores closed around
// their simulated arms through time-varying delays, one side killed and a new one joined on the same
// arm, the end marker delivered behind the dead side's last sample (as channel_shaper does).
// Properties, computed by the test from the ports' efforts and motions, not from the controllers'
// observers:
// - the new incarnation of the channel is passive at its slave end (exact there: the reference
//   moves v_r dt): what the slave end gives out from the new incarnation's start never exceeds
//   what the master port put in within it, as far as it has arrived (TDPN), counting only the
//   master's input after the joining side started (its predecessor may have used the rest);
// - the scheme works again after the restart: the slave follows the master, and the master renders
//   the slave's force (its port gives energy out again), as before the restart;
// - every command is finite and within tau_max, with no fault.
// Before the energy observers were re-based on a restart (control/energy_epoch.hpp), a joining
// slave counted the master's input of the whole run and a surviving slave stopped following.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "teleop/system/tdpa_controller.hpp"
#include "tdpa_loop.hpp"

namespace teleop {
namespace {

using V2 = Vec<2>;

using tdpa_test::delay_f;
using tdpa_test::delay_b;

ExperimentConfig restart_config() {
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                {"controller.type=tdpa", "arm.model=linear", "run.duration_s=30", "run.window_s=5"});
}

// One direction of the channel: samples keyed by their arrival tick, the end marker behind the last.
template <class Sample>
struct Link {
  struct Entry {
    int sent;
    bool end;
    Sample s;
  };
  std::multimap<int, Entry> due;
  int last_arrival = -1;
  void send(int k, int d, const Sample& s) {
    due.insert({k + d, Entry{k, false, s}});
    last_arrival = std::max(last_arrival, k + d);
  }
  void end(int k) { due.insert({std::max(last_arrival, k), Entry{k, true, Sample{}}}); }  // behind every sample in flight
  // Delivers what is due at k: offer(sent, sample), ended() at the marker, live() at the first sample after one.
  template <class Offer, class Ended, class Live>
  void deliver(int k, bool& stream_ended, Offer&& offer, Ended&& ended, Live&& live) {
    for (auto it = due.begin(); it != due.end() && it->first <= k; it = due.erase(it)) {
      if (it->second.end) {
        stream_ended = true;
        ended();
        continue;
      }
      if (stream_ended) live();
      stream_ended = false;
      offer(it->second.sent, it->second.s);
    }
  }
};

// Forwards to the simulated arm and keeps the largest |command| written.
class MaxDriver final : public ArmDriver {
 public:
  explicit MaxDriver(SimulatedArm& arm) : arm_(arm) {}
  ArmState read() override { return arm_.read(); }
  void write(const JointVec& tau) override {
    finite = finite && tau.allFinite();
    max_abs = std::max(max_abs, tau.cwiseAbs().maxCoeff());
    arm_.write(tau);
  }
  double max_abs = 0.0;
  bool finite = true;

 private:
  SimulatedArm& arm_;
};

enum class Restarted { kMaster, kSlave };

struct Run {
  double e_ps_rms_before = 0, e_ps_rms_after = 0, e_ps_rms_rejoin = 0;  ///< q_s - q_m(t - T1) over the 3 s before the kill, the last 3 s
  double master_out_before = 0, master_out_after = 0;  ///< the master port's output over those windows (J)
  double w_s_min = 0;           ///< the new incarnation's slave-end observer, computed by the test (J)
  int w_s_ticks = 0;            ///< ticks at which it was evaluated with a sample of the new incarnation in use
  double slave_out_new = 0;     ///< the slave end's output within the new incarnation (J)
  int k_new_sample = -1;        ///< the first tick with a sample of the new incarnation in use at the slave
  int k_first_out = -1;         ///< the first tick after it at which the slave end has given out 0.1 mJ
  double tau_m_max = 0, tau_s_max = 0;
  bool finite = true, faulted = false;
  std::string fault;
};

// Kills `side` at k_kill, joins a new one on the same arm at k_join, runs to k_end.
Run run_restart(Restarted side, int k_kill, int k_join, int k_end) {
  const ExperimentConfig cfg = restart_config();
  const double dt = 1.0 / cfg.run.rate_hz;
  auto am = SimulatedArm::make_master(cfg);
  auto as = SimulatedArm::make_slave(cfg);
  MaxDriver dm(*am), ds(*as);
  auto master = std::make_unique<MasterLoopCore>(cfg, dm, am.get());
  auto slave = std::make_unique<SlaveLoopCore>(cfg, ds, as.get());
  Link<ForwardSample> fwd;
  Link<BackwardSample> bwd;
  bool fwd_ended = false, bwd_ended = false, fwd_end_seen = false;
  Run r;
  // The test's own port bookkeeping: per-period work into the channel (positive) or out of it.
  std::vector<V2> m_in_through;  // index j: the master port's input through period j - 1 (all incarnations)
  V2 m_in = V2::Zero();
  V2 m_in_new = V2::Zero();      // the new master's input (a master restart), through the last period
  std::vector<V2> m_in_new_through(static_cast<std::size_t>(k_end) + 1, V2::Zero());
  V2 s_out_new = V2::Zero();     // the slave end's output within the new incarnation
  bool slave_epoch = false;      // the slave end's new incarnation has begun (test's definition below)
  V2 q_r_prev = V2::Zero();
  bool slave_fresh = true;       // the slave controller's first tick (its reference starts at the arm)
  double e2_before = 0, e2_after = 0;
  int n_before = 0, n_after = 0;
  double e2_rejoin = 0;
  int n_rejoin = 0;
  const int w = static_cast<int>(3.0 / dt);
  for (int k = 0; k < k_end; ++k) {
    const double t = k * dt;
    const bool master_alive = side != Restarted::kMaster || k < k_kill || k >= k_join;
    const bool slave_alive = side != Restarted::kSlave || k < k_kill || k >= k_join;
    if (k == k_join) {
      if (side == Restarted::kMaster) {
        master = std::make_unique<MasterLoopCore>(cfg, dm, am.get());
        master->join();
      } else {
        slave = std::make_unique<SlaveLoopCore>(cfg, ds, as.get());
        slave->join();
        slave_fresh = true;
      }
    }
    if (k == k_kill) {  // the dead side's end marker, behind its samples in flight
      if (side == Restarted::kMaster) fwd.end(k);
      else bwd.end(k);
    }

    // master
    m_in_through.push_back(m_in);
    const V2 qm0 = am->read().q;
    V2 f_m = V2::Zero();
    if (master_alive) {
      bwd.deliver(k, bwd_ended, [&](int sent, const BackwardSample& s) { master->offer(sent * dt, (k - sent) * dt, s); },
                  [&] { master->set_input_stream(t, InputStream::kEnded, "test: slave stream ended"); },
                  [&] { master->set_input_stream(t, InputStream::kLive, "test: live"); });
      const TelemetryRecord& rec = master->tick(static_cast<std::uint64_t>(k));
      for (int j = 0; j < 2; ++j) f_m(j) = rec.tau_fb[static_cast<std::size_t>(j)];
      if (master->has_out()) fwd.send(k, delay_f(k), master->out());
      r.faulted = r.faulted || master->faulted();
      if (master->faulted() && r.fault.empty()) r.fault = "master: " + master->fault();
    } else {  // the dead node writes nothing: the arm under the operator alone
      am->write(V2::Zero());
      am->advance(dt);
    }
    const V2 wm = f_m.cwiseProduct(am->read().q - qm0);  // the held F_m's exact work over the period
    V2 out_m = V2::Zero();
    for (int j = 0; j < 2; ++j) {
      if (wm(j) > 0) m_in(j) += wm(j);
      else out_m(j) = -wm(j);
    }
    if (side == Restarted::kMaster && k >= k_join) m_in_new += wm.cwiseMax(0.0);
    m_in_new_through[static_cast<std::size_t>(k) + 1] = m_in_new;
    if (k >= k_kill - w && k < k_kill) r.master_out_before += out_m.sum();
    if (k >= k_end - w) r.master_out_after += out_m.sum();

    // slave
    if (slave_alive) {
      fwd.deliver(k, fwd_ended, [&](int sent, const ForwardSample& s) { slave->offer(sent * dt, (k - sent) * dt, s); },
                  [&] {
                    fwd_end_seen = true;
                    slave->set_input_stream(t, InputStream::kEnded, "test: master stream ended");
                  },
                  [&] { slave->set_input_stream(t, InputStream::kLive, "test: live"); });
      const V2 qs0 = as->read().q;
      slave->tick(static_cast<std::uint64_t>(k));
      const auto& ctrl = dynamic_cast<const TdpaSlave&>(slave->controller());
      const V2 dq_r = ctrl.reference() - (slave_fresh ? qs0 : q_r_prev);
      slave_fresh = false;
      q_r_prev = ctrl.reference();
      const V2 ws = -V2(slave->out().effort).cwiseProduct(dq_r);  // the channel's slave end: -F_s v_r dt
      if (slave->has_out()) bwd.send(k, delay_b(k), slave->out());
      r.faulted = r.faulted || slave->faulted();
      if (slave->faulted() && r.fault.empty()) r.fault = "slave: " + slave->fault();
      // The new incarnation at the slave end: after the master's end marker (a master restart), or
      // from the new slave's first tick. Its budget: the master's input after the joining side
      // started, as sent in the sample in use.
      slave_epoch = slave_epoch || (side == Restarted::kMaster ? fwd_end_seen : k >= k_join);
      if (slave_epoch) {
        s_out_new += (-ws).cwiseMax(0.0);
        const auto& rx = slave->receiver();
        const int j = rx.has_value() ? static_cast<int>(std::lround(rx.stamp() / dt)) : -1;
        if (j >= k_join && r.k_new_sample < 0) r.k_new_sample = k;
        if (j >= k_join && r.k_first_out < 0 && s_out_new.sum() > 1e-4) r.k_first_out = k;
        if (j >= k_join) {
          const V2 budget = side == Restarted::kMaster ? m_in_new_through[static_cast<std::size_t>(j)]
                                                       : V2(m_in_through[static_cast<std::size_t>(j)] -
                                                            m_in_through[static_cast<std::size_t>(k_join)]);
          r.w_s_min = std::min(r.w_s_min, (budget - s_out_new).minCoeff());
          ++r.w_s_ticks;
        } else {
          r.w_s_min = std::min(r.w_s_min, -s_out_new.maxCoeff());
        }
      }
      const double e2 = (as->read().q - slave->reference_input()).squaredNorm();
      if (k >= k_kill - w && k < k_kill) e2_before += e2, ++n_before;
      if (k >= k_end - w) e2_after += e2, ++n_after;
      if (r.k_new_sample >= 0 && k < r.k_new_sample + w) e2_rejoin += e2, ++n_rejoin;
    } else {
      as->write(V2::Zero());
      as->advance(dt);
    }
    r.finite = r.finite && am->read().q.allFinite() && as->read().q.allFinite();
  }
  r.slave_out_new = s_out_new.sum();
  r.tau_m_max = dm.max_abs;
  r.tau_s_max = ds.max_abs;
  r.finite = r.finite && dm.finite && ds.finite;
  r.e_ps_rms_before = std::sqrt(e2_before / n_before);
  r.e_ps_rms_after = std::sqrt(e2_after / n_after);
  r.e_ps_rms_rejoin = std::sqrt(e2_rejoin / n_rejoin);
  return r;
}

void expect_recovered(const Run& r, const ExperimentConfig& cfg) {
  std::printf("e_ps rms %.3g rad before the kill, %.3g in the last 3 s; master port output %.3g J before, %.3g J "
              "in the last 3 s; new incarnation: slave-end output %.3g J, observer min %.3g J over %d ticks; "
              "|tau| max %.3g / %.3g N m\n",
              r.e_ps_rms_before, r.e_ps_rms_after, r.master_out_before, r.master_out_after, r.slave_out_new, r.w_s_min,
              r.w_s_ticks, r.tau_m_max, r.tau_s_max);
  std::printf("first new sample in use at tick %d, the slave end's first 0.1 mJ out at tick %d; e_ps rms %.3g rad "
              "over the 3 s from the first new sample\n", r.k_new_sample, r.k_first_out, r.e_ps_rms_rejoin);
  EXPECT_FALSE(r.faulted) << r.fault;
  EXPECT_TRUE(r.finite);
  EXPECT_LE(r.tau_m_max, cfg.safety.master.tau_max[0]);
  EXPECT_LE(r.tau_s_max, cfg.safety.slave.tau_max[0]);
  EXPECT_GE(r.w_s_min, -1e-9) << "the slave end gave out more than the master put in within the new incarnation";
  EXPECT_GT(r.w_s_ticks, 1000);
  EXPECT_GT(r.slave_out_new, 1e-3) << "the new incarnation's channel is exercised";
  // Before the re-basing, a surviving slave gave out nothing for 7.4 s after the new master's first
  // sample (its E_s^out of the whole run against the new master's E_m^in from 0).
  ASSERT_GE(r.k_new_sample, 0);
  EXPECT_GE(r.k_first_out, r.k_new_sample);
  EXPECT_LT(r.k_first_out - r.k_new_sample, 2000) << "the slave end works again within 2 s of the first new sample";
  EXPECT_LT(r.e_ps_rms_after, 2.0 * r.e_ps_rms_before + 0.01) << "the slave follows the master again";
  EXPECT_GT(r.master_out_after, 0.25 * r.master_out_before) << "the master renders the slave's force again";
}

TEST(TdpaRestart, AJoiningMasterIsFollowedAgainWithinTheNewIncarnationsBudget) {
  expect_recovered(run_restart(Restarted::kMaster, 8000, 9000, 20000), restart_config());
}

TEST(TdpaRestart, AJoiningSlaveGivesOutNoMoreThanTheMasterPutInSinceItJoined) {
  expect_recovered(run_restart(Restarted::kSlave, 8000, 9000, 20000), restart_config());
}

}  // namespace
}  // namespace teleop
