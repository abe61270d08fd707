#pragma once
// Test harness for the TDPA adapters: TdpaMaster and TdpaSlave closed around two plants through a
// pure delay per direction (the sample in use at tick k is the newest one sent at tick j with
// j + d(j) <= k, as the newest-by-stamp receiver keeps it). Independently of the controllers' own
// bookkeeping it records the channel's two ports: the master arm's effort F_m = G - (its actuator torque)
// and its work over every period (Simpson's rule of F_m . qdot_m over substeps of the plant), and the
// slave end's F_s (as sent) times the motion of the coupling's reference q_r; then the delayed
// two-port's observer from those works and the delays.
#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "arm_fixture.hpp"
#include "teleop/plant/arm_from_config.hpp"
#include "teleop/plant/environment.hpp"
#include "teleop/plant/human_operator.hpp"
#include "teleop/plant/simulated_arm.hpp"
#include "teleop/system/safety_supervisor.hpp"
#include "teleop/system/tdpa_controller.hpp"
#include "teleop/util/array_eigen.hpp"
#include "teleop/util/rk4.hpp"
#include "unit_shared.hpp"

namespace teleop::tdpa_test {

using V2 = Vec<2>;
using teleop::test::kTwoLinkJoints;  // the case's arm: the thesis's two_link
using teleop::test::kTwoLinkParams;

/// The smooth delays of the tdpa loop tests, in ticks of 1 ms at send tick k.
inline int delay_f(int k) { return 250 + static_cast<int>(200 * std::sin(2 * M_PI * k / 3700.0)); }  // 50-450 ms
inline int delay_b(int k) { return 400 + static_cast<int>(350 * std::sin(2 * M_PI * k / 2300.0 + 1.0)); }  // 50-750 ms

inline ExperimentConfig config(const std::vector<std::string>& extra = {}) {
  // No local master damping: these loops check the channel's energy bookkeeping at the ports.
  std::vector<std::string> sets = {"controller.type=tdpa", "controller.tdpa.master_damping=0"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml", sets);
}

/// J qddot + B qdot = tau_actuator + interaction (§6.1 (6.8)), RK4, the torque held over a step.
class LinearArm {
 public:
  LinearArm(const ArmConfig& a, std::function<V2(double, const V2&, const V2&)> interaction)
      : J_(to_joint_vec(a.J)), B_(to_joint_vec(a.damping)), interaction_(std::move(interaction)) {}
  ArmState read() const {
    ArmState s;
    s.t = t_;
    s.q = q_;
    s.qdot = qdot_;
    return s;
  }
  void write(const V2& tau) { tau_ = tau; }
  void advance(double h) {
    using X = Vec<4>;  // [q; qdot]
    const auto f = [&](double t, const X& x) {
      const V2 q = x.head<2>(), v = x.tail<2>();
      X d;
      d << v, ((tau_ + interaction_(t, q, v) - B_.cwiseProduct(v)).array() / J_.array()).matrix();
      return d;
    };
    X x;
    x << q_, qdot_;
    x = rk4_step(f, t_, x, h);
    q_ = x.head<2>();
    qdot_ = x.tail<2>();
    t_ += h;
  }

 private:
  V2 J_, B_;
  std::function<V2(double, const V2&, const V2&)> interaction_;
  V2 q_ = V2::Zero(), qdot_ = V2::Zero(), tau_ = V2::Zero();
  double t_ = 0.0;
};

/// The master's and the slave's arm for cfg.arm.model: a SimulatedArm (two_link) or a LinearArm.
struct Plants {
  explicit Plants(const ExperimentConfig& cfg) {
    if (cfg.arm.model == ArmModelKind::kTwoLink) {
      m2 = SimulatedArm::make_master(cfg);
      s2 = SimulatedArm::make_slave(cfg);
    } else {
      const HumanOperator human(cfg.human);
      const Environment env(cfg.environment);
      ml = std::make_unique<LinearArm>(cfg.arm, [human](double t, const V2&, const V2&) { return human.torque(t); });
      sl = std::make_unique<LinearArm>(cfg.arm, [env](double, const V2& q, const V2& v) { return V2(-env.torque(q, v)); });
    }
  }
  ArmState read_m() { return m2 ? m2->read() : ml->read(); }
  ArmState read_s() { return s2 ? s2->read() : sl->read(); }
  void write(const V2& tm_actuator, const V2& ts_actuator) {
    if (m2) { m2->write(tm_actuator); s2->write(ts_actuator); } else { ml->write(tm_actuator); sl->write(ts_actuator); }
  }
  void advance(double h) {
    if (m2) { m2->advance(h); s2->advance(h); } else { ml->advance(h); sl->advance(h); }
  }
  std::unique_ptr<SimulatedArm> m2, s2;
  std::unique_ptr<LinearArm> ml, sl;
};

/// What the test measures on one port, per tick k (after period k).
struct PortLog {
  std::vector<V2> e;          ///< effort applied over period k (force the arm exerts on the network)
  std::vector<V2> e_in, e_out;  ///< E^in, E^out through period k-1 (index k), from the port's work
  std::vector<V2> quant;      ///< |e| |dq - qdot(k) dt|: the period's quantisation of the sampled power
  V2 in = V2::Zero(), out = V2::Zero();
};

struct LoopResult {
  PortLog m, s;
  std::vector<V2> w_m, w_s;   ///< the delayed two-port's observer after period k, per port (J)
  std::vector<V2> ctrl_in_m, ctrl_out_m, ctrl_in_s, ctrl_out_s;  ///< the controllers' own E^in / E^out
  std::vector<V2> ctrl_w_m, ctrl_w_s;  ///< the controllers' own observer before period k
  std::uint64_t saturated_m = 0;  ///< joint-periods where the master's alpha hit alpha_max
  double e_ps_max = 0.0;
  int slave_clamped = 0;  ///< periods in which slave_tau_limit changed tau_s
  bool faulted = false;
  std::string fault;  ///< the first latched fault
};

/// Runs ticks periods; d_f(k), d_b(k) are the delays in ticks of the sample sent at tick k;
/// slave_tau_limit > 0 (per joint) saturates the slave's torque before it reaches the arm.
inline LoopResult run_loop(const ExperimentConfig& cfg, int ticks, const std::function<int(int)>& d_f,
                           const std::function<int(int)>& d_b, int substeps = 10,
                           const V2& slave_tau_limit = V2::Zero()) {
  const double dt = 1.0 / cfg.run.rate_hz, h = dt / substeps;
  Plants p(cfg);
  TdpaMaster master(cfg, dt);
  TdpaSlave slave(cfg, dt);
  SafetySupervisor sup_m(64, TelemetrySide::kMaster, dt, kTwoLinkJoints, kTwoLinkParams);
  SafetySupervisor sup_s(64, TelemetrySide::kSlave, dt, kTwoLinkJoints, kTwoLinkParams);
  const test::ModelEval model{ArmModel::two_link(cfg.arm.g, cfg.arm.coriolis)};
  const auto theta = arm_theta(cfg.arm);
  const bool gc = cfg.arm.model == ArmModelKind::kTwoLink && cfg.controller.tdpa.gravity_compensation;
  auto G = [&](const V2& q) { return gc ? V2(model.gravity(q, theta)) : V2(V2::Zero()); };

  std::vector<ForwardSample> fwd;
  std::vector<BackwardSample> bwd;
  LoopResult r;
  int sf = -1, sb = -1;  // index of the sample in use
  V2 q_r_prev = V2::Zero();
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    const ArmState am = p.read_m(), as = p.read_s();
    for (int j = k - 1; j >= std::max(sb + 1, 0); --j)  // newest backward sample that has arrived
      if (j + d_b(j) <= k) { sb = j; break; }
    for (int j = k - 1; j >= std::max(sf + 1, 0); --j)
      if (j + d_f(j) <= k) { sf = j; break; }
    TelemetryRecord rec_m{kTwoLinkJoints, kTwoLinkParams}, rec_s{kTwoLinkJoints, kTwoLinkParams};
    TickChecks cm(sup_m, t, cfg.run.divergence_bound), cs(sup_s, t, cfg.run.divergence_bound);
    const V2 tau_m_act = master.step(am, sb >= 0 ? &bwd[sb] : nullptr, cm, rec_m);  // -tau_m (2.15)
    ForwardSample f;
    f.q = am.q;
    master.fill(am, f);
    fwd.push_back(f);
    V2 tau_s = slave.step(as, sf >= 0 ? &fwd[sf] : nullptr, cs, rec_s);
    if (slave_tau_limit.minCoeff() > 0.0) {  // as a loop core saturates
      const V2 sat = tau_s.cwiseMax(-slave_tau_limit).cwiseMin(slave_tau_limit);
      r.slave_clamped += sat != tau_s;
      tau_s = sat;
    }
    BackwardSample b;
    slave.fill(as, b);
    bwd.push_back(b);
    if (!r.faulted && (sup_m.faulted() || sup_s.faulted()))
      r.fault = sup_m.faulted() ? "master: " + sup_m.fault() : "slave: " + sup_s.fault();
    r.faulted = r.faulted || sup_m.faulted() || sup_s.faulted();
    if (sf >= 0) r.e_ps_max = std::max(r.e_ps_max, (as.q - fwd[sf].q).cwiseAbs().maxCoeff());

    // The ports' efforts: master F_m = tau_m + G = G - (actuator torque) (2.15); the slave end
    // of the channel -F_s (the force it sent) over the reference's motion in this period.
    const V2 e_m = G(am.q) - tau_m_act, e_s = -b.effort;
    const V2 dq_r = slave.reference() - (k == 0 ? V2(as.q) : q_r_prev);
    q_r_prev = slave.reference();
    r.m.e_in.push_back(r.m.in);
    r.m.e_out.push_back(r.m.out);
    r.s.e_in.push_back(r.s.in);
    r.s.e_out.push_back(r.s.out);
    p.write(tau_m_act, tau_s);
    V2 wm = V2::Zero();  // Simpson's rule of F_m . qdot_m over the substeps (an even count)
    for (int i = 0; i <= substeps; ++i) {
      if (i > 0) p.advance(h);
      const double c = (i == 0 || i == substeps) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      wm += c * h / 3 * e_m.cwiseProduct(p.read_m().qdot);
    }
    const V2 ws = e_s.cwiseProduct(dq_r);
    const ArmState am1 = p.read_m();
    for (int j = 0; j < 2; ++j) {
      (wm(j) > 0 ? r.m.in(j) : r.m.out(j)) += std::fabs(wm(j));
      (ws(j) > 0 ? r.s.in(j) : r.s.out(j)) += std::fabs(ws(j));
    }
    r.m.e.push_back(e_m);
    r.s.e.push_back(e_s);
    r.m.quant.push_back(e_m.cwiseAbs().cwiseProduct((am1.q - am.q - am.qdot * dt).cwiseAbs()));
    r.s.quant.push_back(V2::Zero());  // the reference moves exactly v_r dt: nothing to quantise
    // TDPN observer of the delayed two-port after period k: E_other^in as sent in the sample in use
    // (through the period before it was sent) minus this port's E^out through period k.
    const V2 em_in_rx = sf >= 0 ? r.m.e_in[static_cast<std::size_t>(sf)] : V2::Zero();
    const V2 es_in_rx = sb >= 0 ? r.s.e_in[static_cast<std::size_t>(sb) + 1] : V2::Zero();  // the slave sends period sb too
    r.w_s.push_back(em_in_rx - r.s.out);
    r.w_m.push_back(es_in_rx - r.m.out);
    r.ctrl_w_m.push_back(master.observed());
    r.ctrl_w_s.push_back(slave.observed());
    r.ctrl_in_m.push_back(master.energy().in());
    r.ctrl_out_m.push_back(master.energy().out());
    r.ctrl_in_s.push_back(slave.energy().in());  // the slave books period k in step k
    r.ctrl_out_s.push_back(slave.energy().out());
  }
  r.saturated_m = master.saturated();
  return r;
}

}  // namespace teleop::tdpa_test
