#pragma once
// Private to report/: rows of doubles handed from the thread that produces them (the simulator's
// loop) to a thread that consumes them (formats and writes the CSV), in blocks, so the producer
// pays one copy per row and one lock per block. At most kMaxBlocks blocks exist: a producer that
// runs ahead waits for the consumer (rows are never dropped).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace teleop::report_detail {

class RowBlocks {
 public:
  static constexpr std::size_t kMaxBlocks = 4;
  /// Doubles per block (16 KiB), whole rows: small, so the few blocks in use touch few pages (a
  /// page fault costs ~12 us on the benchmark VM) and a block's text stays small too.
  static constexpr std::size_t kBlockValues = 2048;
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

 private:
  void hand_over();  // the current block to the consumer; a free one becomes current
  void run();

  const std::size_t columns_, rows_per_block_;
  Consume consume_;
  std::vector<double> cur_;
  std::size_t cur_rows_ = 0;
  std::mutex m_;
  std::condition_variable cv_;
  std::deque<std::pair<std::vector<double>, std::size_t>> full_;  // blocks and their row counts
  std::vector<std::vector<double>> free_;
  std::size_t blocks_ = 1;  // blocks allocated (the current one included)
  bool done_ = false, failed_ = false;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace teleop::report_detail
