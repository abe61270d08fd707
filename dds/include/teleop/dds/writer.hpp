#pragma once
// Writer<T>: a data writer that stamps each sample with the caller's source timestamp.
// write() never blocks unboundedly: a reliable writer's max_blocking_time must be finite and
// at most kMaxWriterBlocking (Qos::reliable() defaults to 10 ms); otherwise construction throws.
#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "teleop/dds/entity.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/matched.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"
#include "teleop/dds/topic.hpp"

namespace teleop::dds {

constexpr dds_duration_t kMaxWriterBlocking = DDS_SECS(1);

/// Reliable, keep-last-1, volatile, 10 ms max blocking.
Qos default_writer_qos();

/// Throws std::invalid_argument if `writer`'s effective QoS may block longer than kMaxWriterBlocking.
void check_bounded_blocking(dds_entity_t writer, const std::string& topic_name);

template <typename T>
class Writer {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const Qos& qos = default_writer_qos())
      : e_(check(dds_create_writer(participant.handle(), topic.handle(), qos.get(), nullptr),
                 "dds_create_writer('" + topic.name() + "')")),
        topic_name_(topic.name()) {
    check_bounded_blocking(e_.handle(), topic_name_);
  }

  /// Publish `sample` with source timestamp `source_stamp_ns` (CLOCK_REALTIME ns at the origin;
  /// readers see it in dds_sample_info_t::source_timestamp). Returns DDS_RETCODE_OK, or e.g.
  /// DDS_RETCODE_TIMEOUT when a reliable writer stayed blocked for max_blocking_time, or
  /// DDS_RETCODE_BAD_PARAMETER when a bounded sequence is longer than its bound.
  [[nodiscard]] dds_return_t write(const T& sample, std::int64_t source_stamp_ns) {
    return dds_write_ts(e_.handle(), &sample, static_cast<dds_time_t>(source_stamp_ns));
  }

  /// Blocks until every matched reliable reader acknowledged what was written, at most
  /// `timeout`: a last message is flushed before the writer is deleted. DDS_RETCODE_OK or _TIMEOUT.
  dds_return_t wait_for_acks(std::chrono::nanoseconds timeout) const {
    return dds_wait_for_acks(e_.handle(), static_cast<dds_duration_t>(timeout.count()));
  }

  std::uint32_t matched_count() const { return writer_matched_count(e_.handle()); }
  /// Wait (polling) until at least `n` readers are matched; false on timeout.
  bool wait_for_match(std::uint32_t n, std::chrono::nanoseconds timeout) const {
    return wait_until_count([this] { return matched_count(); }, n, timeout);
  }

  dds_entity_t handle() const { return e_.handle(); }
  dds_instance_handle_t instance_handle() const { return e_.instance_handle(); }
  const std::string& topic_name() const { return topic_name_; }

 private:
  Entity e_;
  std::string topic_name_;
};

}  // namespace teleop::dds
