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

void RowBlocks::hand_over() {
  std::unique_lock<std::mutex> lock(m_);
  full_.emplace_back(std::move(cur_), cur_rows_);
  cv_.notify_all();
  // The consumer returns every block, consumed or (after a failure) not: the wait ends.
  cv_.wait(lock, [&] { return !free_.empty() || blocks_ < kMaxBlocks; });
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
  std::unique_lock<std::mutex> lock(m_);
  for (;;) {
    cv_.wait(lock, [&] { return !full_.empty() || done_; });
    if (full_.empty()) return;  // done, and every block consumed
    auto block = std::move(full_.front());
    full_.pop_front();
    lock.unlock();
    if (!failed_) {
      try {
        consume_(block.first.data(), block.second);
      } catch (...) {
        lock.lock();
        error_ = std::current_exception();
        failed_ = true;
        lock.unlock();
      }
    }
    lock.lock();
    free_.push_back(std::move(block.first));
    cv_.notify_all();
  }
}

void RowBlocks::finish() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(m_);
    if (cur_rows_ > 0) full_.emplace_back(std::move(cur_), cur_rows_);
    cur_rows_ = 0;
    done_ = true;
    cv_.notify_all();
  }
  worker_.join();
  if (error_) std::rethrow_exception(error_);
}

}  // namespace teleop::report_detail
