#pragma once
// The shaper's memory per direction, counted from its data structures (issue 9: bounded at 10 kHz
// with 200 s delays both ways, 4 million samples in flight). A held sample costs
//   DelayLine:      heap key (due, order and slot) + slab slot (t_send, t_arrival, requested, seq, payload = slot index)
//   SlotPool slot:  stamp + t_exp + flags + count + `width` doubles (the codec's flat values) + free-list index
// Capacity rule: capacity = ceil(rate_hz * (max_delay_s + 1 s)) + 256 samples (delay_line_capacity,
// at most kMaxDelayLineSamples, refused by the config loader above), the pool kMarkerSlots more.
// Both are reserved at start (the pool written, the line's heap reserved): a run that cannot get
// them is refused then, with the sizes in the message, never part-way through.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "slot_pool.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/util/format_number.hpp"

namespace teleop::shaper {

struct HeldSampleMemory {
  static constexpr std::uint32_t kMarkerSlots = 16;  ///< pool slots beyond the line's capacity, for end markers

  /// The capacity rule at rate_hz with delays up to max_delay_s (throws past kMaxDelayLineSamples).
  static HeldSampleMemory plan(double rate_hz, double max_delay_s, std::uint32_t width) {
    const std::size_t cap = delay_line_capacity(rate_hz, max_delay_s);
    return {cap, cap + kMarkerSlots, width};
  }

  std::size_t capacity = 0;    ///< samples the line may hold
  std::size_t pool_slots = 0;  ///< capacity + marker slots
  std::uint32_t width = 0;     ///< doubles per pool slot

  /// The line's bytes per held sample: its heap key and its slab slot (DelayLine::bytes_per_held).
  static constexpr std::size_t kLineBytes = DelayLine<std::uint32_t>::bytes_per_held();
  /// stamp (int64) + t_exp (double) + flags (uint32) + count (uint8) + free-list index (uint32).
  static constexpr std::size_t kPoolFixedBytes = 8 + 8 + 4 + 1 + 4;

  std::size_t pool_bytes_per_slot() const { return kPoolFixedBytes + sizeof(double) * width; }
  std::size_t bytes_per_held_sample() const { return kLineBytes + pool_bytes_per_slot(); }
  std::size_t reserved_bytes() const { return kLineBytes * capacity + pool_bytes_per_slot() * pool_slots; }

  nlohmann::json to_json() const {
    return {{"capacity", capacity},
            {"pool_slots", pool_slots},
            {"values_per_slot", width},
            {"line_bytes_per_sample", kLineBytes},
            {"pool_bytes_per_slot", pool_bytes_per_slot()},
            {"bytes_per_held_sample", bytes_per_held_sample()},
            {"reserved_mb", 1e-6 * static_cast<double>(reserved_bytes())}};
  }

  /// The error of a run whose buffers cannot be allocated: what was asked and why that much.
  std::string refusal(const char* dir, double rate_hz, double max_delay_s, const char* why) const {
    return std::string("channel_shaper ") + dir + ": cannot allocate the delay line: " + std::to_string(capacity) +
           " samples x " + std::to_string(bytes_per_held_sample()) + " bytes = " +
           std::to_string(reserved_bytes() / 1000000) + " MB (run.rate_hz " + format_number(rate_hz) +
           " x (max delay " + format_number(max_delay_s) + " s + 1 s) + 256): " + why +
           "; lower run.rate_hz or the channel's maximum delay, or give the process more memory";
  }
};

/// The held samples of one direction: the delay line (slot indices) and the payload pool.
struct HeldSamples {
  HeldSampleMemory memory;
  std::unique_ptr<DelayLine<std::uint32_t>> line;
  std::unique_ptr<SlotPool> pool;
};

/// Allocates both at their full size now; std::runtime_error (HeldSampleMemory::refusal) if that fails.
inline HeldSamples allocate_held_samples(const HeldSampleMemory& m, std::unique_ptr<DelayProcess> process,
                                         LossModel loss, const char* dir, double rate_hz, double max_delay_s) {
  HeldSamples h;
  h.memory = m;
  try {
    h.line = std::make_unique<DelayLine<std::uint32_t>>(std::move(process), std::move(loss), m.capacity);
    h.pool = std::make_unique<SlotPool>(m.pool_slots, m.width);
  } catch (const std::bad_alloc& e) {
    throw std::runtime_error(m.refusal(dir, rate_hz, max_delay_s, e.what()));
  } catch (const std::length_error& e) {
    throw std::runtime_error(m.refusal(dir, rate_hz, max_delay_s, e.what()));
  }
  return h;
}

}  // namespace teleop::shaper
