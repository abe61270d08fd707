// NewestDelayLine + LatestSampleReceiver (kNewestByStamp) against the reference DelayLine +
// LatestSampleReceiver, step by step on the simulator's grid t = k dt: for every delay process,
// equal due times (a trace of slope -1 on a dyadic grid), Bernoulli and Gilbert-Elliott loss,
// outages, a small capacity (overflows), both orders of push and release within a step and a
// random stop, the same accepted samples (stamp, step), the same stale / duplicate / lost /
// overflow counts and the same samples in flight after every step. Plus the line's own rules.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "delay_config_util.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/delay/newest_delay_line.hpp"
#include "teleop/delay/receiver.hpp"

namespace teleop {
namespace {

using Kind = DelayProcessConfig::Kind;
using Rx = LatestSampleReceiver<std::uint64_t>;

struct Scenario {
  std::string name;
  DelayProcessConfig channel;
  double rate_hz = 1000.0;
  std::size_t capacity = 0;    ///< 0: delay_line_capacity (no overflow)
  bool release_first = false;  ///< the backward direction's order: release, then push
};

DelayProcessConfig process(Kind kind, double lo, double hi) { return test::delay_config(kind, lo, hi, 0.25); }

DelayProcessConfig trace(std::vector<double> t, std::vector<double> d) {
  DelayProcessConfig c = process(Kind::kTrace, 0.0, 0.0);
  c.trace_t = std::move(t);
  c.trace_delay = std::move(d);
  return c;
}

std::vector<Scenario> scenarios() {
  std::vector<Scenario> s;
  s.push_back({"uniform", process(Kind::kUniform, 0.0, 0.3)});
  s.push_back({"uniform_bwd_order", process(Kind::kUniform, 0.0, 0.3), 1000.0, 0, true});
  s.push_back({"uniform_3kHz", process(Kind::kUniform, 0.0, 0.1), 3000.0});
  s.push_back({"constant", process(Kind::kConstant, 0.0, 0.002)});
  s.push_back({"constant_zero_bwd_order", process(Kind::kConstant, 0.0, 0.0), 1000.0, 0, true});
  s.push_back({"piecewise", process(Kind::kPiecewise, 0.0, 0.2)});
  s.push_back({"piecewise_bwd_order", process(Kind::kPiecewise, 0.0, 0.05), 1000.0, 0, true});
  s.push_back({"smooth", process(Kind::kSmooth, 0.0, 0.4)});
  // At 1024 Hz (dt = 2^-10) T(t) = 1 - t on [0, 1) is exact, so every due is 1: all ties (held,
  // released in push order); then slope -2 (reordering), flat and rising segments.
  s.push_back({"trace_ties_1024Hz", trace({0.0, 1.0, 1.25, 1.5, 2.0}, {1.0, 0.0, 0.5, 0.0, 0.25}), 1024.0});
  s.push_back({"trace_ties_1024Hz_bwd_order", trace({0.0, 1.0, 1.25, 1.5, 2.0}, {1.0, 0.0, 0.5, 0.0, 0.25}), 1024.0,
               0, true});
  s.push_back({"trace", trace({0.0, 0.3, 0.4, 0.5, 1.0, 2.0}, {0.3, 0.0, 0.2, 0.0, 0.0, 0.25})});
  Scenario bern{"uniform_bernoulli_outage", process(Kind::kUniform, 0.0, 0.3)};
  bern.channel.loss = 0.3;
  bern.channel.outage = {{0.5, 0.8}, {1.5, 1.51}};
  s.push_back(bern);
  Scenario ge{"uniform_gilbert_elliott", process(Kind::kUniform, 0.0, 0.2), 1000.0, 0, true};
  ge.channel.loss_model = LossModelKind::kGilbertElliott;
  ge.channel.ge = {0.02, 0.2, 0.01, 0.9};
  s.push_back(ge);
  s.push_back({"uniform_overflow", process(Kind::kUniform, 0.0, 0.5), 1000.0, 60});
  s.push_back({"uniform_overflow_bwd_order", process(Kind::kUniform, 0.0, 0.5), 1000.0, 40, true});
  return s;
}

struct Accepted {
  double t_send;
  std::uint64_t step;
  bool operator==(const Accepted& o) const { return t_send == o.t_send && step == o.step; }
};

struct Exercised {
  std::uint64_t dropped = 0, overflow = 0, grown = 0;  // dropped at push (due or not), overflows, ring growths
};

// One run of both pairs to `stop` steps; every mismatch is a gtest failure naming the step.
void run_both(const Scenario& sc, std::uint64_t seed, std::uint64_t stop, Exercised& ex) {
  const double dt = 1.0 / sc.rate_hz;
  const std::size_t cap =
      sc.capacity ? sc.capacity : delay_line_capacity(sc.rate_hz, make_delay_process(sc.channel, 0)->max_delay());
  DelayLine<std::uint64_t> ref(make_delay_process(sc.channel, seed), make_loss_model(sc.channel, seed + 1), cap);
  NewestDelayLine line(make_delay_process(sc.channel, seed), make_loss_model(sc.channel, seed + 1), cap, dt, 2);
  Rx ref_rx, rx;
  std::vector<Accepted> ref_acc, acc;
  auto push = [&](std::uint64_t k, double t) {
    double ref_req = -1.0, req = -2.0;
    const auto r0 = ref.push(t, t, k, k, &ref_req);  // in process: arrival = send
    const auto r1 = line.push(t, k, &req);
    ASSERT_EQ(r0, r1) << "push result at step " << k;
    if (r1 == NewestDelayLine::PushResult::kQueued) {  // a payload of its own, kept through the ring's growth
      line.last_payload()[0] = static_cast<double>(k);
      line.last_payload()[1] = -t;
    }
    ASSERT_EQ(ref_req, req) << "T(t) at step " << k;
  };
  auto release = [&](std::uint64_t k, double t) {
    ref.release_due(t, [&](const DelayLine<std::uint64_t>::Entry& e) {
      if (ref_rx.offer(e.t_send, e.payload)) ref_acc.push_back({e.t_send, k});
    });
    const std::uint64_t stale = line.release_step(k, [&](const NewestDelayLine::Entry& e, const double* p) {
      EXPECT_LE(e.due, t) << "released before due at step " << k;
      EXPECT_EQ(p[0], static_cast<double>(e.seq)) << "payload of sample " << e.seq;
      EXPECT_EQ(p[1], -e.t_send) << "payload of sample " << e.seq;
      if (rx.offer(e.t_send, e.seq)) acc.push_back({e.t_send, k});
    });
    rx.count_stale(stale);
  };
  for (std::uint64_t k = 0; k < stop; ++k) {
    const double t = static_cast<double>(k) * dt;  // the simulator's t()
    if (sc.release_first) release(k, t);
    push(k, t);
    if (!sc.release_first) release(k, t);
    if (::testing::Test::HasFatalFailure()) return;
    ASSERT_EQ(ref.in_flight(), line.in_flight()) << "in flight after step " << k;
    ASSERT_EQ(ref_rx.accepted(), rx.accepted()) << "accepted after step " << k;
    ASSERT_EQ(ref_rx.dropped_stale(), rx.dropped_stale()) << "stale after step " << k;
    ASSERT_EQ(ref_rx.stamp(), rx.stamp()) << "sample in use after step " << k;
  }
  EXPECT_EQ(ref_acc, acc);
  EXPECT_EQ(ref_rx.dropped_duplicate(), rx.dropped_duplicate());
  EXPECT_EQ(rx.dropped_duplicate(), 0u) << "one stamp per step: no duplicate";
  EXPECT_EQ(ref.overflow(), line.overflow());
  EXPECT_EQ(ref.lost(), line.lost());
  EXPECT_EQ(ref.loss_model().lost_in_outage(), line.loss_model().lost_in_outage());
  EXPECT_EQ(ref.pushed(), line.pushed());
  EXPECT_EQ(ref.released(), line.released());
  EXPECT_EQ(line.released(), rx.accepted() + rx.dropped_stale()) << "every released sample offered or counted";
  ex.dropped += line.stale() + (line.in_flight() - line.held());
  ex.overflow += line.overflow();
  ex.grown += line.slots() > 256 ? 1 : 0;
}

TEST(newest_delay_line, SameAcceptedSamplesAndCountsAsDelayLineWithTheReceiver) {
  std::mt19937_64 pick(20261215);
  for (const Scenario& sc : scenarios()) {
    Exercised ex;
    for (std::uint64_t seed = 1; seed <= 24; ++seed) {
      const std::uint64_t stop = 1 + pick() % static_cast<std::uint64_t>(2.2 * sc.rate_hz);  // a random end
      SCOPED_TRACE(sc.name + " seed " + std::to_string(seed) + " stop " + std::to_string(stop));
      run_both(sc, seed, stop, ex);
      if (HasFailure()) return;
    }
    // The scenarios exercise what they claim: reordering processes drop at push, order-keeping
    // ones never do, and only the small capacities overflow.
    const bool keeps_order = sc.channel.kind == Kind::kSmooth || sc.channel.kind == Kind::kConstant;
    EXPECT_EQ(ex.dropped > 0, !keeps_order) << sc.name << ": " << ex.dropped << " dropped at push";
    EXPECT_EQ(ex.overflow > 0, sc.capacity != 0) << sc.name << ": " << ex.overflow << " overflows";
    if (sc.channel.kind == Kind::kSmooth || sc.name.rfind("trace_ties", 0) == 0) {  // hundreds held at once
      EXPECT_GT(ex.grown, 0u) << sc.name << ": the ring never grew past 256 slots";
    }
  }
}

// Equal dues release in push order, so both samples are taken into use and neither may be
// dropped at push.
TEST(newest_delay_line, EqualDuesAreBothHeldAndReleasedInPushOrder) {
  DelayProcessConfig c = trace({0.0, 1.0, 2.0, 3.0}, {4.0, 3.0, 3.0, 3.0});  // dues 4, 4, 5, 6, ...
  NewestDelayLine line(make_delay_process(c, 0), LossModel::bernoulli(0.0, 0), 16, 1.0);
  line.push(0.0, 0);  // due 4
  line.push(1.0, 1);  // due 4: a tie, held
  EXPECT_EQ(line.held(), 2u);
  line.push(2.0, 2);  // due 5
  EXPECT_EQ(line.held(), 3u);
  std::vector<std::uint64_t> seqs;
  std::uint64_t stale = 0;
  auto run_to = [&](std::uint64_t k_end) {
    while (line.next_step() <= k_end)
      stale += line.release_step(line.next_step(),
                                 [&](const NewestDelayLine::Entry& e, const double*) { seqs.push_back(e.seq); });
  };
  run_to(4);
  EXPECT_EQ(seqs, (std::vector<std::uint64_t>{0, 1}));
  EXPECT_EQ(stale, 0u);
  EXPECT_EQ(line.in_flight(), 1u);
}

// A dropped sample stays in flight until its own release step, and counts stale only then.
TEST(newest_delay_line, DroppedSampleCountsAtItsReleaseStepAndNotBefore) {
  DelayProcessConfig c = trace({0.0, 1.0}, {10.0, 1.0});  // due 10 at t = 0, due 2 at t = 1
  NewestDelayLine line(make_delay_process(c, 0), LossModel::bernoulli(0.0, 0), 16, 1.0);
  line.push(0.0, 0);
  line.push(1.0, 1);  // sample 0 is dropped now
  EXPECT_EQ(line.held(), 1u);
  std::uint64_t k = 0;
  for (; k < 10; ++k) {
    EXPECT_EQ(line.release_step(k, [](const NewestDelayLine::Entry&, const double*) {}), 0u) << k;
    EXPECT_EQ(line.in_flight(), k < 2 ? 2u : 1u) << k;
  }
  EXPECT_EQ(line.release_step(k, [](const NewestDelayLine::Entry&, const double*) {}), 1u);
  EXPECT_EQ(line.in_flight(), 0u);
  EXPECT_EQ(line.stale(), 1u);
}

TEST(newest_delay_line, RefusesStampsThatDoNotRiseAndStepsOutOfOrder) {
  NewestDelayLine line(make_delay_process(process(Kind::kUniform, 0.0, 0.1), 1), LossModel::bernoulli(0.0, 0), 200,
                       1e-3);
  line.push(0.0, 0);
  EXPECT_THROW(line.push(0.0, 1), std::invalid_argument);
  EXPECT_THROW(line.release_step(1, [](const NewestDelayLine::Entry&, const double*) {}), std::logic_error);
  line.release_step(0, [](const NewestDelayLine::Entry&, const double*) {});
  EXPECT_THROW(line.release_step(0, [](const NewestDelayLine::Entry&, const double*) {}), std::logic_error);
  EXPECT_THROW(NewestDelayLine(make_delay_process(process(Kind::kUniform, 0.0, 0.1), 1), LossModel::bernoulli(0.0, 0),
                               200, 0.0),
               std::invalid_argument);
  EXPECT_THROW(NewestDelayLine(nullptr, LossModel::bernoulli(0.0, 0), 200, 1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace teleop
