#pragma once
// Which samples a channel direction loses: independent (Bernoulli) loss or bursty loss from a
// two-state Gilbert-Elliott Markov chain, plus outage windows in experiment time in which every
// sample is lost. Shared by the simulator and channel_shaper through DelayLine, so both lose the
// same samples for the same seed. Pure: the sample's send time is passed in, no clocks.
#include <cstdint>
#include <random>
#include <vector>

namespace teleop {

/// Gilbert-Elliott chain: per sample P(good->bad), P(bad->good), and the loss probability in each state.
struct GilbertElliottParams {
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_good = 0.0;
  double loss_bad = 1.0;
};

/// Every sample with start_s <= t_send < end_s is lost (t_send: nominal send time, s).
struct OutageWindow {
  double start_s = 0.0;
  double end_s = 0.0;
};

enum class LossModelKind { kBernoulli, kGilbertElliott };
const char* to_string(LossModelKind kind);

class LossModel {
 public:
  /// Independent loss with probability `loss` in [0, 1): one draw per sample when loss > 0.
  static LossModel bernoulli(double loss, std::uint64_t seed, std::vector<OutageWindow> outage = {});
  /// The chain starts in the good state; before each sample it takes one transition draw, then one
  /// loss draw in the new state. Needs p_bad_to_good > 0 and loss_good < 1 (the channel recovers).
  static LossModel gilbert_elliott(const GilbertElliottParams& ge, std::uint64_t seed,
                                   std::vector<OutageWindow> outage = {});

  /// Advance the model by one sample sent at t_send; true if the sample is lost. The random draws
  /// do not depend on the outage windows, so adding a window changes nothing outside it.
  bool lose(double t_send) {
    ++samples_;
    return !lossless_ && drawn_or_outage(t_send);  // Bernoulli 0 without outages: no draw, kept
  }

  LossModelKind kind() const { return kind_; }
  std::uint64_t samples() const { return samples_; }
  std::uint64_t lost() const { return lost_; }
  std::uint64_t lost_in_outage() const { return lost_in_outage_; }
  /// Samples drawn while the chain was in the bad state (0 for Bernoulli).
  std::uint64_t bad_state_samples() const { return bad_samples_; }
  /// bad_state_samples / samples (0 before the first sample).
  double bad_state_fraction() const;

 private:
  LossModel(LossModelKind kind, double loss, const GilbertElliottParams& ge, std::uint64_t seed,
            std::vector<OutageWindow> outage);
  bool in_outage(double t_send) const;
  bool drawn_or_outage(double t_send);  // lose() but for the sample count


  LossModelKind kind_;
  double loss_;
  GilbertElliottParams ge_;
  std::vector<OutageWindow> outage_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit_{0.0, 1.0};  // Bernoulli: the draw DelayLine always used
  bool bad_ = false;
  bool lossless_;  // Bernoulli with loss 0 and no outage window: never a draw, never a loss
  std::uint64_t samples_ = 0, lost_ = 0, lost_in_outage_ = 0, bad_samples_ = 0;
};

}  // namespace teleop
