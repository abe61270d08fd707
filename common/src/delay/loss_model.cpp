#include "teleop/delay/loss_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "param_check.hpp"
#include "random_draw.hpp"

namespace teleop {
namespace {

using detail::num;

void require_probability(const char* field, double p, bool one_allowed) {
  if (!(p >= 0.0 && (one_allowed ? p <= 1.0 : p < 1.0)))
    throw std::invalid_argument(std::string("LossModel: ") + field + " must be in [0, " + (one_allowed ? "1]" : "1)") +
                                " (got " + num(p) + ")");
}

void require_windows(const std::vector<OutageWindow>& w) {
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::string at = "LossModel: outage[" + std::to_string(i) + "] ";
    if (!std::isfinite(w[i].start_s) || !std::isfinite(w[i].end_s))
      throw std::invalid_argument(at + "must be finite (got [" + num(w[i].start_s) + ", " + num(w[i].end_s) + "))");
    if (!(w[i].start_s < w[i].end_s))
      throw std::invalid_argument(at + "must have start_s < end_s (got [" + num(w[i].start_s) + ", " +
                                  num(w[i].end_s) + "))");
    if (i > 0 && w[i].start_s < w[i - 1].end_s)
      throw std::invalid_argument(at + "must start at or after the end of outage[" + std::to_string(i - 1) +
                                  "] (got " + num(w[i].start_s) + " < " + num(w[i - 1].end_s) + ")");
  }
}

}  // namespace

const char* to_string(LossModelKind kind) {
  switch (kind) {
    case LossModelKind::kBernoulli: return "bernoulli";
    case LossModelKind::kGilbertElliott: return "gilbert_elliott";
  }
  return "unknown";
}

LossModel::LossModel(LossModelKind kind, double loss, const GilbertElliottParams& ge, std::uint64_t seed,
                     std::vector<OutageWindow> outage)
    : kind_(kind), loss_(loss), ge_(ge), outage_(std::move(outage)), rng_(seed),
      lossless_(kind == LossModelKind::kBernoulli && !(loss > 0.0) && outage_.empty()) {
  require_windows(outage_);
}

LossModel LossModel::bernoulli(double loss, std::uint64_t seed, std::vector<OutageWindow> outage) {
  require_probability("loss", loss, false);
  return LossModel(LossModelKind::kBernoulli, loss, GilbertElliottParams{}, seed, std::move(outage));
}

LossModel LossModel::gilbert_elliott(const GilbertElliottParams& ge, std::uint64_t seed,
                                     std::vector<OutageWindow> outage) {
  require_probability("p_good_to_bad", ge.p_good_to_bad, true);
  require_probability("p_bad_to_good", ge.p_bad_to_good, true);
  if (!(ge.p_bad_to_good > 0.0))
    throw std::invalid_argument("LossModel: p_bad_to_good must be > 0, or the bad state never ends (got " +
                                num(ge.p_bad_to_good) + ")");
  require_probability("loss_good", ge.loss_good, false);
  require_probability("loss_bad", ge.loss_bad, true);
  return LossModel(LossModelKind::kGilbertElliott, 0.0, ge, seed, std::move(outage));
}

bool LossModel::in_outage(double t_send) const {
  // First window ending after t_send; lost if it has already started.
  const auto it = std::upper_bound(outage_.begin(), outage_.end(), t_send,
                                   [](double t, const OutageWindow& w) { return t < w.end_s; });
  return it != outage_.end() && it->start_s <= t_send;
}

bool LossModel::drawn_or_outage(double t_send) {
  bool drawn = false;
  if (kind_ == LossModelKind::kBernoulli) {
    drawn = loss_ > 0.0 && unit_(rng_) < loss_;  // the draw DelayLine made before loss models existed
  } else {
    const double u = detail::unit_draw(rng_);  // transition of the two-state chain
    bad_ = bad_ ? !(u < ge_.p_bad_to_good) : (u < ge_.p_good_to_bad);
    if (bad_) ++bad_samples_;
    drawn = detail::unit_draw(rng_) < (bad_ ? ge_.loss_bad : ge_.loss_good);
  }
  const bool outage = !outage_.empty() && in_outage(t_send);
  if (outage) ++lost_in_outage_;
  const bool lost = drawn || outage;
  if (lost) ++lost_;
  return lost;
}

double LossModel::bad_state_fraction() const {
  return samples_ == 0 ? 0.0 : static_cast<double>(bad_samples_) / static_cast<double>(samples_);
}

}  // namespace teleop
