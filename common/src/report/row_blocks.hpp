#pragma once
// Private to report/: rows of doubles handed from the thread that produces them (the simulator's
// loop) to a thread that consumes them (formats and writes the CSV), in blocks, so the producer
// pays one copy per row and one lock per block, and the consumer is woken once per kWakeBlocks
// blocks. At most kMaxBlocks blocks exist: a producer that runs ahead waits for the consumer (rows
// are never dropped).
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace teleop::report_detail {

class RowBlocks {
 public:
  /// Blocks in all (64 KiB of rows): few pages to touch (a page fault costs ~12 us on the
  /// benchmark VM), half of them slack for a consumer that is scheduled late.
  static constexpr std::size_t kMaxBlocks = 8;
  /// Doubles per block (8 KiB), whole rows.
  static constexpr std::size_t kBlockValues = 1024;
  /// Full blocks that wake the consumer (or fewer when the producer waits for a block, or at finish()).
  static constexpr std::size_t kWakeBlocks = kMaxBlocks / 2;
  /// consume(values, rows) runs on the consumer thread for each block, in order; an exception it
  /// throws stops the consumer and is rethrown by finish().
  using Consume = std::function<void(const double* values, std::size_t rows)>;
  RowBlocks(std::size_t columns, Consume consume);
  ~RowBlocks();
  RowBlocks(const RowBlocks&) = delete;
  RowBlocks& operator=(const RowBlocks&) = delete;

  /// Room for one row of `columns` values in the current block (filled by the caller before the next call).
  double* next_row();
  /// Hands the partial block over, waits for the consumer to finish every block, and rethrows
  /// its exception if it had one. Idempotent.
  void finish();
  /// Times the consumer was woken to take blocks, and times the producer waited for a free block:
  /// wakeups() <= blocks / kWakeBlocks + producer_waits() + 1 (tests/unit/test_row_blocks.cpp).
  std::uint64_t wakeups() const;
  std::uint64_t producer_waits() const;

 private:
  using Block = std::pair<std::vector<double>, std::size_t>;  // values and row count
  void hand_over();  // the current block to the consumer; a free one becomes current
  void wake_consumer();  // with m_ held: notifies the consumer if it waits and was not yet notified
  void run();

  const std::size_t columns_, rows_per_block_;
  Consume consume_;
  std::vector<double> cur_;
  std::size_t cur_rows_ = 0;
  mutable std::mutex m_;
  std::condition_variable consumer_cv_, producer_cv_;
  std::deque<Block> full_;
  std::vector<std::vector<double>> free_;
  std::size_t blocks_ = 1;  // blocks allocated (the current one included)
  bool done_ = false, failed_ = false, producer_waits_ = false, consumer_waits_ = false;
  std::uint64_t wakeups_ = 0, producer_waits_count_ = 0;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace teleop::report_detail
