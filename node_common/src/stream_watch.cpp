#include "teleop/node/stream_watch.hpp"

#include <algorithm>

namespace teleop::node {

void StreamWatch::log_new(spdlog::logger& log) {
  const std::size_t n = std::min(count_.load(std::memory_order_acquire), kMaxTransitions);
  for (; logged_ < n; ++logged_) {
    const Transition& e = table_[logged_];
    if (e.to == InputStream::kLive) log.info("input stream live at t={:.3f} s: {}", e.t, e.reason);
    else log.warn("input stream {} at t={:.3f} s: {}", to_string(e.to), e.t, e.reason);
  }
}

nlohmann::json StreamWatch::to_json() const {
  const std::size_t n = count_.load(std::memory_order_acquire);
  nlohmann::json ev = nlohmann::json::array();
  for (std::size_t i = 0; i < std::min(n, kMaxTransitions); ++i)
    ev.push_back({{"t", table_[i].t}, {"to", to_string(table_[i].to)}, {"reason", table_[i].reason}});
  return {{"state_at_end", to_string(state_)},
          {"transitions", n},
          {"ends", by_status_[static_cast<std::size_t>(InputStream::kEnded)]},
          {"channel_losses", by_status_[static_cast<std::size_t>(InputStream::kChannelLost)]},
          {"resumes", by_status_[static_cast<std::size_t>(InputStream::kLive)]},
          {"channel_writers_matched", writers_matched_.load(std::memory_order_relaxed)},
          {"end_markers_from_other_writers", foreign_ends_.load(std::memory_order_relaxed)},
          {"last_channel_loss_seen_by_listener_t",
           lost_gen_.load(std::memory_order_acquire) ? nlohmann::json(lost_t_.load(std::memory_order_relaxed))
                                                     : nlohmann::json(nullptr)},
          {"events", ev}};
}

}  // namespace teleop::node
