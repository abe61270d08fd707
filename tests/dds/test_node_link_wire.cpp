// The wire codecs of the link samples (issue 7, node_common/link_wire.hpp), for the 2-link (n = 2)
// and a 7-joint arm (n = 7): every field a wire type carries makes the round trip
// sample -> message -> sample bit for bit, the entries past n stay zero, a message whose n_joints
// is not the model's n (one more, one less, a 17-joint claim) is refused as wrong_count, and the
// receiver's bounds (issue 6 §1, plausibility.hpp) let a value one ulp inside pass and drop one
// ulp outside, against the sender's limits, for the first and the last joint: positions (joint
// limits, jump), velocities (kWireQdotFactor qdot_max), wave variables
// ((b qdot_max + tau_max)/sqrt(2b), 6.2), efforts (tau_max), energies (run.divergence_bound,
// nondecreasing along t_exp).
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "teleop/node/link_traits.hpp"
#include "teleop/runtime/sample_check.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop/system/master_loop_core.hpp"
#include "teleop/system/slave_loop_core.hpp"
#include "unit_shared.hpp"

namespace teleop::node {
namespace {

using runtime::SampleFault;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// Limits that differ per joint and per side (joint j's values grow with j), for an arm of n
/// joints: the two_link for n = 2, the linear model of n joints otherwise.
ExperimentConfig config(int n) {
  ExperimentConfig c;
  if (n != 2) {
    c.arm.model = ArmModelKind::kLinear;
    c.arm.J.assign(n, 1.0);
    c.arm.damping.assign(n, 2.0);
  }
  for (ArmLimitsConfig* l : {&c.safety.master, &c.safety.slave})
    for (JointList* v : {&l->q_min, &l->q_max, &l->qdot_max, &l->tau_max}) v->resize(n);
  c.controller.wave.b.resize(n);
  for (int j = 0; j < n; ++j) {
    const double s = 1.0 + 0.25 * j;
    c.safety.master.q_min[j] = -1.5 * s;
    c.safety.master.q_max[j] = 1.0 * s;
    c.safety.master.qdot_max[j] = 2.0 * s;
    c.safety.master.tau_max[j] = 40.0 / s;
    c.safety.slave.q_min[j] = -0.5 * s;
    c.safety.slave.q_max[j] = 0.7 * s;
    c.safety.slave.qdot_max[j] = 1.0 * s;
    c.safety.slave.tau_max[j] = 30.0 / s;
    c.controller.wave.b[j] = 2.0 * s;
  }
  c.safety.jump_margin_rad = 0.02;
  return c;
}

using teleop::test::next_down;
using teleop::test::next_up;

/// A sample whose every field and joint has its own value, so a swapped or lost entry shows.
ForwardSample forward(int n) {
  ForwardSample s(n);
  for (int j = 0; j < n; ++j) {
    s.q(j) = 0.125 * (j + 1);
    s.qdot(j) = -1.5 - j;
    s.w(j) = 3.0625 + 0.5 * j;
    s.energy(j) = -0.03125 * (j + 2);
  }
  return s;
}
BackwardSample backward(int n) {
  BackwardSample s(n);
  s.theta_ext << 1.5, 72.0, -0.5;
  for (int j = 0; j < n; ++j) {
    s.q(j) = -0.0625 * (j + 1);
    s.qdot(j) = 0.875 + j;
    s.w(j) = -1.25 - 0.25 * j;
    s.effort(j) = 9.5 - 2.0 * j;
    s.energy(j) = 4.0 + 0.5 * j;
  }
  return s;
}

/// pack -> get -> sample: what arrives, as the receiver's sample.
template <class L>
typename L::Sample through_wire(const typename L::Sample& s, int n) {
  typename L::Msg m{};
  L::pack(s, n, m);
  std::vector<double> v(L::width(n), std::nan(""));
  L::get(m, n, v.data());
  return L::sample(v.data(), n);
}

class LinkWire : public ::testing::TestWithParam<int> {
 protected:
  const int n = GetParam();
};

TEST_P(LinkWire, MasterStateCarriesQQdotEnergy) {
  const ForwardSample s = forward(n), r = through_wire<MasterStateLink>(s, n);
  EXPECT_EQ(r.q, s.q);
  EXPECT_EQ(r.qdot, s.qdot);
  EXPECT_EQ(r.energy, s.energy);
  EXPECT_EQ(r.w, JointVec::Zero(n));  // not on this type (wave's)
  teleop_msgs_MasterState m{};
  MasterStateLink::pack(s, n, m);
  EXPECT_EQ(m.n_joints, static_cast<std::uint32_t>(n));
  EXPECT_EQ(m.qdot[n - 1], -1.5 - (n - 1));
  EXPECT_EQ(m.energy[0], -0.0625);
  for (int j = n; j < teleop_msgs_MAX_JOINTS; ++j) EXPECT_EQ(m.q[j], 0.0) << "entry " << j << " past n";
}

TEST_P(LinkWire, WaveVariablesCarryTheWaveAndThePosition) {
  const ForwardSample f = forward(n), rf = through_wire<WaveForwardLink>(f, n);
  EXPECT_EQ(rf.w, f.w);
  EXPECT_EQ(rf.q, f.q);
  EXPECT_EQ(rf.qdot, JointVec::Zero(n));
  const BackwardSample b = backward(n), rb = through_wire<WaveBackwardLink>(b, n);
  EXPECT_EQ(rb.w, b.w);
  EXPECT_EQ(rb.q, b.q);
  EXPECT_EQ(rb.effort, JointVec::Zero(n));
  EXPECT_EQ(rb.theta_ext, EnvVec::Zero());
}

TEST_P(LinkWire, SlaveStateCarriesQQdotEffortEnergy) {
  const BackwardSample s = backward(n), r = through_wire<SlaveStateLink>(s, n);
  EXPECT_EQ(r.q, s.q);
  EXPECT_EQ(r.qdot, s.qdot);
  EXPECT_EQ(r.effort, s.effort);
  EXPECT_EQ(r.energy, s.energy);
  EXPECT_EQ(r.w, JointVec::Zero(n));
}

TEST_P(LinkWire, EnvEstimateCarriesThetaExtForAnyN) {
  const BackwardSample s = backward(n), r = through_wire<EnvEstimateLink>(s, n);
  EXPECT_EQ(r.theta_ext, s.theta_ext);
  EXPECT_EQ(r.q, JointVec::Zero(n));
  EXPECT_EQ(EnvEstimateLink::width(n), 3u);
}

TEST_P(LinkWire, FlatValuesAreFieldByFieldAndNamedPerJoint) {
  // value f * n + j is field f of joint j: arc's slave reads q_m as the first n values.
  teleop_msgs_MasterState m{};
  MasterStateLink::pack(forward(n), n, m);
  std::vector<double> v(MasterStateLink::width(n));
  ASSERT_EQ(v.size(), static_cast<std::size_t>(3 * n));
  MasterStateLink::get(m, n, v.data());
  EXPECT_EQ(v[n - 1], 0.125 * n);            // q_m[n-1]
  EXPECT_EQ(v[n], -1.5);                     // qdot_m[0]
  EXPECT_EQ(v[2 * n + n - 1], -0.03125 * (n + 1));  // E_m_in[n-1]
  const ValueNames names = MasterStateLink::names(n);
  ASSERT_EQ(names.size(), v.size());
  EXPECT_EQ(names[0], "q_m[0]");
  EXPECT_EQ(names[n - 1], "q_m[" + std::to_string(n - 1) + "]");
  EXPECT_EQ(names[2 * n], "E_m_in[0]");
  EXPECT_STREQ(SlaveStateLink::names(n).data()[2 * n + 1], "F_s[1]");
}

TEST_P(LinkWire, PutWritesCountJointsAtStrideN) {
  // channel_shaper's path: the flat values of stride n back into a message with the received count.
  const BackwardSample s = backward(n);
  teleop_msgs_SlaveState in{}, out{};
  SlaveStateLink::pack(s, n, in);
  std::vector<double> v(SlaveStateLink::width(n));
  SlaveStateLink::get(in, n, v.data());
  SlaveStateLink::put(v.data(), n, in.n_joints, out);
  EXPECT_EQ(std::memcmp(&in, &out, sizeof in), 0);
  teleop_msgs_SlaveState fewer{};
  SlaveStateLink::put(v.data(), n, static_cast<std::uint32_t>(n - 1), fewer);  // a short count is forwarded as short
  EXPECT_EQ(fewer.n_joints, static_cast<std::uint32_t>(n - 1));
  EXPECT_EQ(fewer.effort[n - 2], s.effort(n - 2));
  EXPECT_EQ(fewer.effort[n - 1], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Joints, LinkWire, ::testing::Values(2, 7), [](const auto& i) {
  return "n" + std::to_string(i.param);
});

// ---- the receiver's unpack: n_joints must be the model's n ----

struct MasterSide {
  using Core = MasterLoopCore;
};
struct SlaveSide {
  using Core = SlaveLoopCore;
};
using MasterRx = LinkTraits<MasterSide, MasterStateLink, SlaveStateLink>;
using SlaveRx = LinkTraits<SlaveSide, SlaveStateLink, MasterStateLink>;
using WaveRx = LinkTraits<SlaveSide, WaveBackwardLink, WaveForwardLink>;

template <class Rx, class Msg>
SampleFault unpack(const Msg& m, int n, runtime::FaultDetail& d) {
  std::vector<double> v(Rx::in_width(n));
  return Rx::unpack(m, n, 1'000'000, runtime::SampleLimits{}, v.data(), d);
}

TEST_P(LinkWire, AnotherJointCountIsRefusedAsWrongCountWithBothCounts) {
  teleop_msgs_SlaveState m{};
  SlaveStateLink::pack(backward(n), n, m);
  m.source_stamp_ns = 1'000'000;
  m.t_exp = 0.001;
  runtime::FaultDetail d;
  ASSERT_EQ(unpack<MasterRx>(m, n, d), SampleFault::kNone);
  for (const std::uint32_t claim : {static_cast<std::uint32_t>(n + 1), static_cast<std::uint32_t>(n - 1), 0u, 17u,
                                    0xffffffffu}) {
    m.n_joints = claim;
    runtime::FaultDetail dc;
    EXPECT_EQ(unpack<MasterRx>(m, n, dc), SampleFault::kCount) << "n_joints " << claim;
    EXPECT_EQ(dc.id, claim);
    EXPECT_EQ(dc.ref_id, static_cast<std::uint64_t>(n));
    EXPECT_EQ(runtime::describe(SampleFault::kCount, dc, nullptr),
              "wrong_count: " + std::to_string(claim) + " announced, " + std::to_string(n) + " expected");
  }
  // The same message of n joints to a receiver of another model is refused too.
  m.n_joints = static_cast<std::uint32_t>(n);
  EXPECT_EQ(unpack<MasterRx>(m, n == 2 ? 7 : 2, d), SampleFault::kCount);
  teleop_msgs_MasterState f{};
  MasterStateLink::pack(forward(n), n, f);
  f.source_stamp_ns = 1'000'000;
  f.n_joints = 17;  // more than the arrays carry
  EXPECT_EQ(unpack<SlaveRx>(f, n, d), SampleFault::kCount);
  teleop_msgs_WaveVariable w{};
  WaveForwardLink::pack(forward(n), n, w);
  w.n_joints = static_cast<std::uint32_t>(n + 1);
  EXPECT_EQ(unpack<WaveRx>(w, n, d), SampleFault::kCount);
}

TEST_P(LinkWire, NonFiniteValueOfTheLastJointIsDroppedBeforeTheBounds) {
  teleop_msgs_SlaveState m{};
  SlaveStateLink::pack(backward(n), n, m);
  m.source_stamp_ns = 1'000'000;
  m.t_exp = 0.001;
  std::vector<double> v(MasterRx::in_width(n));
  runtime::FaultDetail d;
  EXPECT_EQ(MasterRx::unpack(m, n, 1'000'000, runtime::SampleLimits{}, v.data(), d), SampleFault::kNone);
  EXPECT_EQ(v[2 * n + n - 1], 9.5 - 2.0 * (n - 1));  // F_s[n-1]
  m.energy[n - 1] = kInf;
  EXPECT_EQ(MasterRx::unpack(m, n, 1'000'000, runtime::SampleLimits{}, v.data(), d), SampleFault::kNonFinite);
  m.energy[n - 1] = 0.0;
  m.energy[n] = kInf;  // past n: not a value of this arm, never read
  EXPECT_EQ(MasterRx::unpack(m, n, 1'000'000, runtime::SampleLimits{}, v.data(), d), SampleFault::kNone);
}

// ---- bounds ----

/// A fresh stream check of codec L's bounds for n joints: the verdict on a sample whose value i
/// is x (the others at zero, a valid sample).
template <class L>
SampleFault verdict(int n, std::size_t i, double x) {
  runtime::WriterLock lock;
  const runtime::StreamBounds b = L::bounds(config(n));
  EXPECT_EQ(b.width(), L::width(n));
  runtime::StreamCheck c(b, lock);
  std::vector<double> v(L::width(n), 0.0);
  v[i] = x;
  runtime::FaultDetail d;
  return c.check(1, 1, 0.0, v.data(), d);
}

template <class L>
void expect_edge(int n, std::size_t i, double edge) {
  const std::string name = L::names(n)[i];
  const double inside = edge > 0 ? next_down(edge) : next_up(edge), outside = edge > 0 ? next_up(edge) : next_down(edge);
  EXPECT_EQ(verdict<L>(n, i, edge), SampleFault::kNone) << name << " at " << edge;
  EXPECT_EQ(verdict<L>(n, i, inside), SampleFault::kNone) << name << " one ulp inside " << edge;
  EXPECT_EQ(verdict<L>(n, i, outside), SampleFault::kOutOfRange) << name << " one ulp outside " << edge;
}

TEST(LinkWireBounds, WaveBoundIsTheLargestWaveOfASenderWithinItsLimits) {
  // u = (b qdot + F)/sqrt(2b) (6.2) at qdot = qdot_max, F = tau_max; v = (b qdot - F)/sqrt(2b) at -tau_max.
  const double b = 8.0, qdot = 1.5, tau = 10.0;
  EXPECT_EQ(wave_bound(b, qdot, tau), (b * qdot + tau) / std::sqrt(2.0 * b));
  EXPECT_EQ(wave_bound(b, qdot, tau), (b * qdot - (-tau)) / 4.0);
  EXPECT_LT((b * 0.9 * qdot + 0.9 * tau) / 4.0, wave_bound(b, qdot, tau));  // inside the limits: inside the bound
  EXPECT_THROW(wave_bound(0.0, qdot, tau), std::invalid_argument);
}

/// Limit of joint j as config(n) sets it: base * (1 + 0.25 j) (or / for the torques).
double s_of(int j) { return 1.0 + 0.25 * j; }

TEST_P(LinkWire, MasterStateAgainstTheMastersLimits) {
  const int l = n - 1;  // the last joint (joint 7 of the 7-joint arm)
  const auto at = [&](int f, int j) { return static_cast<std::size_t>(f * n + j); };
  expect_edge<MasterStateLink>(n, at(0, 0), 1.0);                 // q_m[0] <= q_max
  expect_edge<MasterStateLink>(n, at(0, l), -1.5 * s_of(l));      // q_m[n-1] >= q_min
  expect_edge<MasterStateLink>(n, at(1, l), kWireQdotFactor * 2.0 * s_of(l));  // qdot_m[n-1]
  expect_edge<MasterStateLink>(n, at(1, 0), -kWireQdotFactor * 2.0);          // qdot_m[0]
  const double e = ExperimentConfig().run.divergence_bound;  // energy: boxed where the core would diverge
  expect_edge<MasterStateLink>(n, at(2, l), e);                                 // E_m_in[n-1]
  expect_edge<MasterStateLink>(n, at(2, 0), -e);
}

TEST_P(LinkWire, SlaveStateAgainstTheSlavesLimits) {
  const int l = n - 1;
  const auto at = [&](int f, int j) { return static_cast<std::size_t>(f * n + j); };
  expect_edge<SlaveStateLink>(n, at(0, l), 0.7 * s_of(l));                  // q_s[n-1]: the slave's q_max
  expect_edge<SlaveStateLink>(n, at(1, l), -kWireQdotFactor * 1.0 * s_of(l));  // qdot_s[n-1]
  expect_edge<SlaveStateLink>(n, at(2, 0), 30.0);                           // F_s[0] <= tau_max
  expect_edge<SlaveStateLink>(n, at(2, l), -30.0 / s_of(l));                // F_s[n-1]
  expect_edge<SlaveStateLink>(n, at(3, l), -ExperimentConfig().run.divergence_bound);  // E_s_in[n-1]
}

TEST_P(LinkWire, WaveVariablesAgainstTheSendersBAndLimits) {
  const int l = n - 1;
  const auto at = [&](int f, int j) { return static_cast<std::size_t>(f * n + j); };
  expect_edge<WaveForwardLink>(n, at(0, 0), wave_bound(2.0, kWireQdotFactor * 2.0, 40.0));  // u_m[0]: master
  expect_edge<WaveForwardLink>(n, at(0, l),
                               -wave_bound(2.0 * s_of(l), kWireQdotFactor * 2.0 * s_of(l), 40.0 / s_of(l)));
  expect_edge<WaveForwardLink>(n, at(1, l), -1.5 * s_of(l));  // q_m[n-1]
  expect_edge<WaveBackwardLink>(n, at(0, l),
                                wave_bound(2.0 * s_of(l), kWireQdotFactor * 1.0 * s_of(l), 30.0 / s_of(l)));  // v_s
  expect_edge<WaveBackwardLink>(n, at(1, l), 0.7 * s_of(l));  // q_s[n-1]
}

TEST_P(LinkWire, EnvEstimateAgainstTheEstimatorBoxForAnyN) {
  const ExperimentConfig c = config(n);
  expect_edge<EnvEstimateLink>(n, 1, c.estimator.max[1]);  // K
  expect_edge<EnvEstimateLink>(n, 0, c.estimator.min[0]);  // B
}

TEST_P(LinkWire, PositionsJumpBoundedVelocitiesAndWavesNot) {
  const int l = n - 1;
  runtime::WriterLock lock;
  runtime::StreamCheck c(MasterStateLink::bounds(config(n)), lock);
  runtime::FaultDetail d;
  std::vector<double> v(MasterStateLink::width(n), 0.0);
  ASSERT_EQ(c.check(1, 1, 0.0, v.data(), d), SampleFault::kNone);
  c.accepted(1, 0.0, v.data());
  // 1 ms later: qdot_m[n-1] from 0 to its bound is a plausible step; q_m[n-1] by
  // qdot_max 0.001 + 0.02 is the edge of the jump bound, one ulp further is a jump.
  const double rate = 2.0 * s_of(l);
  v[static_cast<std::size_t>(n + l)] = kWireQdotFactor * rate;
  EXPECT_EQ(c.check(1, 2, 0.001, v.data(), d), SampleFault::kNone);
  v[static_cast<std::size_t>(l)] = next_down(rate * 0.001 + 0.02);
  EXPECT_EQ(c.check(1, 2, 0.001, v.data(), d), SampleFault::kNone);
  v[static_cast<std::size_t>(l)] = next_up(rate * 0.001 + 0.02);
  EXPECT_EQ(c.check(1, 2, 0.001, v.data(), d), SampleFault::kJump);
  EXPECT_EQ(d.index, l);
}

// E^in (tdpa) never decreases along t_exp (PortEnergy adds only positive works): the energies of
// both state links are nondecreasing, one ulp lower in a newer sample is non_monotone; no other
// value is (a position or an effort may fall).
template <class L>
void expect_energies_nondecreasing(int n, int energy_field) {
  const runtime::StreamBounds b = L::bounds(config(n));
  ASSERT_EQ(b.nondecreasing.size(), b.width());
  for (std::size_t i = 0; i < b.width(); ++i)
    EXPECT_EQ(b.nondecreasing[i] != 0, static_cast<int>(i) / n == energy_field) << L::names(n)[i];
  runtime::WriterLock lock;
  runtime::StreamCheck c(b, lock);
  runtime::FaultDetail d;
  std::vector<double> v(b.width(), 0.0);
  const auto e_last = static_cast<std::size_t>(energy_field * n + n - 1);
  v[e_last] = 2.0;
  ASSERT_EQ(c.check(1, 1, 0.0, v.data(), d), SampleFault::kNone);
  c.accepted(1, 0.0, v.data());
  v[0] = -0.01;  // q[0] falls: not an energy
  EXPECT_EQ(c.check(1, 2, 0.001, v.data(), d), SampleFault::kNone);
  v[e_last] = next_down(2.0);
  EXPECT_EQ(c.check(1, 2, 0.001, v.data(), d), SampleFault::kNonMonotone);
  EXPECT_EQ(d.index, static_cast<int>(e_last));
}

TEST_P(LinkWire, EnergiesNeverDecreaseAndNothingElseIsHeldToIt) {
  expect_energies_nondecreasing<MasterStateLink>(n, 2);  // q_m, qdot_m, E_m_in
  expect_energies_nondecreasing<SlaveStateLink>(n, 3);   // q_s, qdot_s, F_s, E_s_in
  for (const runtime::StreamBounds& b : {WaveForwardLink::bounds(config(n)), WaveBackwardLink::bounds(config(n)),
                                         EnvEstimateLink::bounds(config(n))})
    for (std::uint8_t m : b.nondecreasing) EXPECT_EQ(m, 0);
}

TEST(LinkWireGet, MoreJointsThanAMessageCarriesIsACallersErrorNotARead) {
  // get() copies the receiver's own n entries per field; an n above MAX_JOINTS would read past the
  // message's arrays, so it throws before reading.
  teleop_msgs_MasterState m{};
  std::vector<double> v(MasterStateLink::width(MasterStateLink::kMaxCount + 1));
  EXPECT_THROW(MasterStateLink::get(m, static_cast<int>(MasterStateLink::kMaxCount) + 1, v.data()),
               std::invalid_argument);
  EXPECT_THROW(MasterStateLink::get(m, -1, v.data()), std::invalid_argument);
  EXPECT_NO_THROW(MasterStateLink::get(m, static_cast<int>(MasterStateLink::kMaxCount), v.data()));
}

}  // namespace
}  // namespace teleop::node
