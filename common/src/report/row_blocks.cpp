#include "row_blocks.hpp"

#include <algorithm>

namespace teleop::report_detail {

RowBlocks::RowBlocks(std::size_t columns, Consume consume)
    : columns_(columns), rows_per_block_(std::max<std::size_t>(1, kBlockValues / columns)), consume_(std::move(consume)) {
  cur_.resize(rows_per_block_ * columns_);
  worker_ = std::thread([this] { run(); });
}

RowBlocks::~RowBlocks() {
  try {
    finish();
  } catch (...) {  // the owner that wants the error calls finish() itself
  }
}

double* RowBlocks::next_row() {
  if (cur_rows_ == rows_per_block_) hand_over();
  return cur_.data() + columns_ * cur_rows_++;
}

std::uint64_t RowBlocks::wakeups() const {
  std::lock_guard<std::mutex> lock(m_);
  return wakeups_;
}

std::uint64_t RowBlocks::producer_waits() const {
  std::lock_guard<std::mutex> lock(m_);
  return producer_waits_count_;
}

void RowBlocks::wake_consumer() {
  if (!consumer_waits_) return;  // running, or already woken: it looks at full_ before it waits again
  consumer_waits_ = false;
  consumer_cv_.notify_one();
}

void RowBlocks::hand_over() {
  std::unique_lock<std::mutex> lock(m_);
  full_.emplace_back(std::move(cur_), cur_rows_);
  if (free_.empty() && blocks_ == kMaxBlocks) {
    // The consumer returns every block, consumed or (after a failure) not: the wait ends.
    producer_waits_ = true;
    ++producer_waits_count_;
    wake_consumer();
    producer_cv_.wait(lock, [&] { return !free_.empty(); });
    producer_waits_ = false;
  } else if (full_.size() >= kWakeBlocks) {
    wake_consumer();
  }
  if (!free_.empty()) {
    cur_ = std::move(free_.back());
    free_.pop_back();
  } else {
    ++blocks_;
    cur_.assign(rows_per_block_ * columns_, 0.0);
  }
  cur_rows_ = 0;
}

void RowBlocks::run() {
  std::deque<Block> taken;
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    while (!(full_.size() >= kWakeBlocks || (producer_waits_ && !full_.empty()) || done_)) {
      consumer_waits_ = true;  // wake_consumer() clears it when it notifies
      consumer_cv_.wait(lock);
    }
    consumer_waits_ = false;
    if (full_.empty()) return;  // done (the only way past the wait with no block), every block consumed
    ++wakeups_;
    taken.swap(full_);  // every full block, in order
    lock.unlock();
    for (auto& block : taken) {
      if (failed_) break;
      try {
        consume_(block.first.data(), block.second);
      } catch (...) {
        error_ = std::current_exception();  // read by finish() after the join
        failed_ = true;
      }
    }
    lock.lock();
    for (auto& block : taken) free_.push_back(std::move(block.first));
    taken.clear();
    if (producer_waits_) producer_cv_.notify_one();
  }
}

void RowBlocks::finish() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (cur_rows_ > 0) full_.emplace_back(std::move(cur_), cur_rows_);
    cur_rows_ = 0;
    done_ = true;
    wake_consumer();
  }
  worker_.join();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace teleop::report_detail
