#pragma once
// DelayLog: streams OUT/delays.csv (`direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp`,
// seconds since the experiment start; lost samples have an empty release; t_exp is the sender's
// nominal tick time, the argument of T(t): `tools/delays_to_trace` turns it into a replay trace). Producers (the DDS
// listener and the release threads) only copy a record into a bounded ring; a writer thread
// formats and writes it, so no file I/O happens on the relay path and nothing accumulates.
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace teleop::shaper {

enum class Direction : std::uint8_t { kForward, kBackward };
const char* to_string(Direction d);  // "fwd" / "bwd"

struct DelayRecord {
  Direction dir = Direction::kForward;
  bool released = false;  // false: lost (release column empty)
  std::uint64_t seq = 0;
  double send = 0.0, arrival = 0.0, due = 0.0, release = 0.0, requested = 0.0;
  double t_exp = 0.0;  // nominal send time (the delay process's argument)
};

class DelayLog {
 public:
  /// Opens `path` (truncating) and writes the header; throws std::runtime_error on failure.
  /// The default ring holds 8192 records: ~4 s of both directions at 1 kHz (0.45 MB).
  DelayLog(const std::string& path, std::size_t ring_capacity = 1u << 13);
  ~DelayLog();
  DelayLog(const DelayLog&) = delete;
  DelayLog& operator=(const DelayLog&) = delete;

  /// Thread-safe, never blocks on I/O. If the ring is full the record is dropped and counted.
  void add(const DelayRecord& r);
  /// Writes everything queued, stops the writer thread and closes the file (idempotent).
  void close();

  std::uint64_t written() const;
  std::uint64_t dropped() const;
  const std::string& path() const { return path_; }

 private:
  void run();
  void write_batch(const DelayRecord* recs, std::size_t n);

  std::string path_;
  std::FILE* f_ = nullptr;
  std::vector<DelayRecord> ring_;
  std::size_t head_ = 0, size_ = 0;  // guarded by mu_
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::uint64_t written_ = 0, dropped_ = 0;
  bool write_failed_ = false;
  std::thread thread_;
};

}  // namespace teleop::shaper
