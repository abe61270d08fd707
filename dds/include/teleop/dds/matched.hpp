#pragma once
// Matched-endpoint counts of readers and writers, and a bounded wait for them.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>

namespace teleop::dds {

/// Number of currently matched readers of `writer` (publication_matched.current_count).
std::uint32_t writer_matched_count(dds_entity_t writer);
/// Number of currently matched writers of `reader` (subscription_matched.current_count).
std::uint32_t reader_matched_count(dds_entity_t reader);

/// Polls (1 ms period) until `count()` >= n or `timeout` passed; returns whether it was reached.
template <class CountFn>
bool wait_until_count(CountFn&& count, std::uint32_t n, std::chrono::nanoseconds timeout);

void sleep_briefly();  // 1 ms

template <class CountFn>
bool wait_until_count(CountFn&& count, std::uint32_t n, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (count() >= n) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    sleep_briefly();
  }
}

}  // namespace teleop::dds
