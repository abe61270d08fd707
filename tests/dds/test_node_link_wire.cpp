// The wire codecs of the link samples (issue 7, node_common/link_wire.hpp): every field a wire type
// carries makes the round trip sample -> message -> sample bit for bit, and the receiver's bounds
// (issue 6 §1, plausibility.hpp) let a value one ulp inside pass and drop one ulp outside, against
// the sender's limits: positions (joint limits, jump), velocities (kWireQdotFactor qdot_max),
// wave variables ((b qdot_max + tau_max)/sqrt(2b), 6.2), efforts (tau_max), energies (finite).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "teleop/node/link_traits.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/system/master_loop_core.hpp"

namespace teleop::node {
namespace {

using runtime::SampleFault;
constexpr double kInf = std::numeric_limits<double>::infinity();

ExperimentConfig config() {
  ExperimentConfig c;
  c.safety.master.q_min = {-1.5, -2.5};
  c.safety.master.q_max = {1.0, 2.0};
  c.safety.master.qdot_max = {2.0, 4.0};
  c.safety.master.tau_max = {40.0, 20.0};
  c.safety.slave.q_min = {-0.5, -0.6};
  c.safety.slave.q_max = {0.7, 0.8};
  c.safety.slave.qdot_max = {1.0, 1.5};
  c.safety.slave.tau_max = {30.0, 10.0};
  c.safety.jump_margin_rad = 0.02;
  c.controller.wave.b = {2.0, 8.0};
  return c;
}

double up(double x) { return std::nextafter(x, kInf); }
double down(double x) { return std::nextafter(x, -kInf); }

/// A sample whose every field has its own values, so a swapped or lost field shows.
ForwardSample forward() {
  ForwardSample s(kArmJoints);
  s.q << 0.125, -0.25;
  s.qdot << 1.5, -2.75;
  s.w << 3.0625, -4.5;
  s.energy << 0.03125, -7.0;
  return s;
}
BackwardSample backward() {
  BackwardSample s(kArmJoints);
  s.theta_ext << 1.5, 72.0, -0.5;
  s.q << 0.375, -0.0625;
  s.qdot << -0.5, 0.875;
  s.w << -1.25, 2.5;
  s.effort << 9.5, -3.25;
  s.energy << -0.015625, 4.0;
  return s;
}

/// put -> get: what arrives, as the receiver's sample.
template <class L>
typename L::Sample through_wire(const typename L::Sample& s) {
  typename L::Msg m{};
  L::put(L::values(s).data(), L::kMaxCount, m);
  typename L::Values v{};
  L::get(m, v.data());
  return L::sample(v);
}

TEST(LinkWire, MasterStateCarriesQQdotEnergy) {
  const ForwardSample s = forward(), r = through_wire<MasterStateLink>(s);
  EXPECT_EQ(r.q, s.q);
  EXPECT_EQ(r.qdot, s.qdot);
  EXPECT_EQ(r.energy, s.energy);
  EXPECT_EQ(r.w, ForwardSample::JVec::Zero(kArmJoints));  // not on this type (wave's)
  teleop_msgs_MasterState m{};
  MasterStateLink::put(MasterStateLink::values(s).data(), MasterStateLink::kMaxCount, m);
  EXPECT_EQ(m.n_joints, static_cast<std::uint32_t>(kArmJoints));
  EXPECT_EQ(m.qdot[1], -2.75);
  EXPECT_EQ(m.energy[0], 0.03125);
}

TEST(LinkWire, WaveVariablesCarryTheWaveAndThePosition) {
  const ForwardSample f = forward(), rf = through_wire<WaveForwardLink>(f);
  EXPECT_EQ(rf.w, f.w);
  EXPECT_EQ(rf.q, f.q);
  EXPECT_EQ(rf.qdot, ForwardSample::JVec::Zero(kArmJoints));
  const BackwardSample b = backward(), rb = through_wire<WaveBackwardLink>(b);
  EXPECT_EQ(rb.w, b.w);
  EXPECT_EQ(rb.q, b.q);
  EXPECT_EQ(rb.effort, BackwardSample::JVec::Zero(kArmJoints));
  EXPECT_EQ(rb.theta_ext, EnvVec::Zero());
}

TEST(LinkWire, SlaveStateCarriesQQdotEffortEnergy) {
  const BackwardSample s = backward(), r = through_wire<SlaveStateLink>(s);
  EXPECT_EQ(r.q, s.q);
  EXPECT_EQ(r.qdot, s.qdot);
  EXPECT_EQ(r.effort, s.effort);
  EXPECT_EQ(r.energy, s.energy);
  EXPECT_EQ(r.w, BackwardSample::JVec::Zero(kArmJoints));
}

TEST(LinkWire, EnvEstimateCarriesThetaExt) {
  const BackwardSample s = backward(), r = through_wire<EnvEstimateLink>(s);
  EXPECT_EQ(r.theta_ext, s.theta_ext);
  EXPECT_EQ(r.q, BackwardSample::JVec::Zero(kArmJoints));
}

TEST(LinkWire, ArcForwardPathUnchangedQmIsTheFirstValues) {
  // arc's slave reads q_m where it always was: values 0 and 1, named q_m[j].
  EXPECT_STREQ(MasterStateLink::kNames[0], "q_m[0]");
  EXPECT_STREQ(MasterStateLink::kNames[1], "q_m[1]");
  const auto v = MasterStateLink::values(forward());
  EXPECT_EQ(v[0], 0.125);
  EXPECT_EQ(v[1], -0.25);
}

// ---- bounds ----

/// A fresh stream check of codec L's bounds: the verdict on a sample whose value i is x (the
/// others at the valid sample `base`).
template <class L>
SampleFault verdict(const typename L::Values& base, std::size_t i, double x) {
  runtime::WriterLock lock;
  runtime::StreamCheck<L::kValues> c(L::bounds(config()), lock);
  typename L::Values v = base;
  v[i] = x;
  runtime::FaultDetail d;
  return c.check(1, 1, 0.0, v, d);
}

template <class L>
void expect_edge(const typename L::Values& base, std::size_t i, double edge) {
  const double inside = edge > 0 ? down(edge) : up(edge), outside = edge > 0 ? up(edge) : down(edge);
  EXPECT_EQ(verdict<L>(base, i, edge), SampleFault::kNone) << L::kNames[i] << " at " << edge;
  EXPECT_EQ(verdict<L>(base, i, inside), SampleFault::kNone) << L::kNames[i] << " one ulp inside " << edge;
  EXPECT_EQ(verdict<L>(base, i, outside), SampleFault::kOutOfRange) << L::kNames[i] << " one ulp outside " << edge;
}

TEST(LinkWireBounds, WaveBoundIsTheLargestWaveOfASenderWithinItsLimits) {
  // u = (b qdot + F)/sqrt(2b) (6.2) at qdot = qdot_max, F = tau_max; v = (b qdot - F)/sqrt(2b) at -tau_max.
  const double b = 8.0, qdot = 1.5, tau = 10.0;
  EXPECT_EQ(wave_bound(b, qdot, tau), (b * qdot + tau) / std::sqrt(2.0 * b));
  EXPECT_EQ(wave_bound(b, qdot, tau), (b * qdot - (-tau)) / 4.0);
  EXPECT_LT((b * 0.9 * qdot + 0.9 * tau) / 4.0, wave_bound(b, qdot, tau));  // inside the limits: inside the bound
  EXPECT_THROW(wave_bound(0.0, qdot, tau), std::invalid_argument);
}

TEST(LinkWireBounds, MasterStateAgainstTheMastersLimits) {
  const auto base = MasterStateLink::values(ForwardSample(kArmJoints));
  expect_edge<MasterStateLink>(base, 0, 1.0);    // q_m[0] <= q_max
  expect_edge<MasterStateLink>(base, 1, -2.5);   // q_m[1] >= q_min
  expect_edge<MasterStateLink>(base, 2, kWireQdotFactor * 2.0);    // qdot_m[0]
  expect_edge<MasterStateLink>(base, 3, -kWireQdotFactor * 4.0);   // qdot_m[1]
  EXPECT_EQ(verdict<MasterStateLink>(base, 4, 1e300), SampleFault::kNone);  // energy: finite, any size
}

TEST(LinkWireBounds, SlaveStateAgainstTheSlavesLimits) {
  const auto base = SlaveStateLink::values(BackwardSample(kArmJoints));
  expect_edge<SlaveStateLink>(base, 0, 0.7);                          // q_s[0]: the slave's q_max
  expect_edge<SlaveStateLink>(base, 3, -kWireQdotFactor * 1.5);       // qdot_s[1]
  expect_edge<SlaveStateLink>(base, 4, 30.0);                         // F_s[0] <= tau_max
  expect_edge<SlaveStateLink>(base, 5, -10.0);                        // F_s[1]
  EXPECT_EQ(verdict<SlaveStateLink>(base, 7, -1e300), SampleFault::kNone);  // E_s_in
}

TEST(LinkWireBounds, WaveVariablesAgainstTheSendersBAndLimits) {
  const auto f = WaveForwardLink::values(ForwardSample(kArmJoints));
  expect_edge<WaveForwardLink>(f, 0, wave_bound(2.0, kWireQdotFactor * 2.0, 40.0));   // u_m[0]: master
  expect_edge<WaveForwardLink>(f, 1, -wave_bound(8.0, kWireQdotFactor * 4.0, 20.0));  // u_m[1]
  expect_edge<WaveForwardLink>(f, 2, -1.5);                                           // q_m[0]
  const auto b = WaveBackwardLink::values(BackwardSample(kArmJoints));
  expect_edge<WaveBackwardLink>(b, 0, -wave_bound(2.0, kWireQdotFactor * 1.0, 30.0));  // v_s[0]: slave
  expect_edge<WaveBackwardLink>(b, 1, wave_bound(8.0, kWireQdotFactor * 1.5, 10.0));   // v_s[1]
  expect_edge<WaveBackwardLink>(b, 3, 0.8);                                            // q_s[1]
}

TEST(LinkWireBounds, PositionsJumpBoundedVelocitiesAndWavesNot) {
  runtime::WriterLock lock;
  runtime::StreamCheck<MasterStateLink::kValues> c(MasterStateLink::bounds(config()), lock);
  runtime::FaultDetail d;
  MasterStateLink::Values v{};
  ASSERT_EQ(c.check(1, 1, 0.0, v, d), SampleFault::kNone);
  c.accepted(1, 0.0, v);
  // 1 ms later: qdot_m[0] from 0 to its bound is a plausible step; q_m[0] by 2 * 0.001 + 0.02 is
  // the edge of the jump bound, one ulp further is a jump.
  v[2] = kWireQdotFactor * 2.0;
  EXPECT_EQ(c.check(1, 2, 0.001, v, d), SampleFault::kNone);
  v[0] = down(2.0 * 0.001 + 0.02);
  EXPECT_EQ(c.check(1, 2, 0.001, v, d), SampleFault::kNone);
  v[0] = up(2.0 * 0.001 + 0.02);
  EXPECT_EQ(c.check(1, 2, 0.001, v, d), SampleFault::kJump);
  EXPECT_EQ(d.index, 0);
}

struct TestSide {
  using Core = MasterLoopCore;
};
using MasterRx = LinkTraits<TestSide, MasterStateLink, SlaveStateLink>;

TEST(LinkWireBounds, NonFiniteEnergyOrWrongJointCountIsDroppedBeforeTheBounds) {
  teleop_msgs_SlaveState m{};
  SlaveStateLink::put(SlaveStateLink::values(backward()).data(), SlaveStateLink::kMaxCount, m);
  m.source_stamp_ns = 1'000'000;
  m.t_exp = 0.001;
  std::array<double, SlaveStateLink::kValues> v{};
  runtime::SampleLimits lim;
  EXPECT_EQ(MasterRx::unpack(m, 1'000'000, lim, v), SampleFault::kNone);
  EXPECT_EQ(v[5], -3.25);  // F_s[1]
  m.energy[1] = kInf;
  EXPECT_EQ(MasterRx::unpack(m, 1'000'000, lim, v), SampleFault::kNonFinite);
  m.energy[1] = 0.0;
  m.n_joints = kArmJoints + 1;
  EXPECT_EQ(MasterRx::unpack(m, 1'000'000, lim, v), SampleFault::kCount);
}

}  // namespace
}  // namespace teleop::node
