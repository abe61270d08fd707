#pragma once
// TelemetrySink: the control loop push()es telemetry rows into a preallocated SpscRing; a writer
// thread pops them and writes telemetry.csv (TelemetryWriter), so the loop never does file I/O.
// The writer thread also calls `on_status(last_row)` about once per `status_period_s` (status
// files, rate-limited warnings). A full ring drops the row and counts it.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "teleop/report/telemetry.hpp"
#include "teleop/runtime/spsc_ring.hpp"

namespace teleop::runtime {

class TelemetrySink {
 public:
  using StatusFn = std::function<void(const TelemetryRecord* last_row)>;  ///< null before the first row

  /// Opens `path` now (throws std::runtime_error if it cannot) and starts the writer thread.
  /// n joints and P parameters size the columns (TelemetryWriter).
  TelemetrySink(const std::string& path, TelemetrySide side, int n, int p, std::size_t capacity = 4096,
                StatusFn on_status = {}, double status_period_s = 1.0);
  ~TelemetrySink();
  TelemetrySink(const TelemetrySink&) = delete;
  TelemetrySink& operator=(const TelemetrySink&) = delete;

  /// Loop thread: queue a row; false (counted in dropped()) if the ring is full.
  bool push(const TelemetryRecord& r);
  /// Writes what is queued, calls on_status once more, stops the thread, closes the file (idempotent).
  void stop();

  std::uint64_t written() const { return written_.load(std::memory_order_relaxed); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  void run();
  void drain(TelemetryRecord& last, bool& has_last);

  std::unique_ptr<TelemetryWriter> writer_;
  SpscRing<TelemetryRecord> ring_;
  StatusFn on_status_;
  double status_period_s_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> written_{0}, dropped_{0};
  std::thread thread_;
};

/// Writes `text` to `path` atomically (a temporary file, then rename). False on failure.
bool write_file_atomically(const std::string& path, const std::string& text);

}  // namespace teleop::runtime
