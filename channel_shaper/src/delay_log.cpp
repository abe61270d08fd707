#include "delay_log.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace teleop::shaper {

const char* to_string(Direction d) { return d == Direction::kForward ? "fwd" : "bwd"; }

DelayLog::DelayLog(const std::string& path, std::size_t ring_capacity) : path_(path), ring_(ring_capacity) {
  if (ring_capacity == 0) throw std::invalid_argument("DelayLog: ring capacity must be positive");
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open '" + path + "' for writing: " + std::strerror(errno));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
  std::fputs("direction,seq,send_stamp,arrival,due,release,requested_delay,t_exp\n", f_);
  thread_ = std::thread([this] { run(); });
}

DelayLog::~DelayLog() {
  try {
    close();
  } catch (...) {  // a write error is reported by an explicit close(); a destructor must not throw
  }
}

void DelayLog::add(const DelayRecord& r) {
  std::lock_guard<std::mutex> lk(mu_);
  if (size_ == ring_.size()) {
    ++dropped_;
    return;
  }
  ring_[(head_ + size_) % ring_.size()] = r;
  ++size_;
  if (size_ == ring_.size() / 2) cv_.notify_one();  // a burst: do not wait for the next poll
}

void DelayLog::run() {
  constexpr std::size_t kBatch = 1024;
  std::vector<DelayRecord> batch(kBatch);
  std::unique_lock<std::mutex> lk(mu_);
  for (;;) {
    // Producers notify only when the ring is half full (not per record): otherwise poll every 20 ms.
    cv_.wait_for(lk, std::chrono::milliseconds(20), [this] { return stop_ || size_ >= ring_.size() / 2; });
    while (size_ > 0) {
      std::size_t n = 0;
      while (n < kBatch && size_ > 0) {
        batch[n++] = ring_[head_];
        head_ = (head_ + 1) % ring_.size();
        --size_;
      }
      lk.unlock();
      write_batch(batch.data(), n);
      lk.lock();
      written_ += n;
    }
    if (stop_) return;
  }
}

void DelayLog::write_batch(const DelayRecord* recs, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    const DelayRecord& r = recs[i];
    int rc;
    if (r.released)
      rc = std::fprintf(f_, "%s,%llu,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f\n", to_string(r.dir),
                        static_cast<unsigned long long>(r.seq), r.send, r.arrival, r.due, r.release, r.requested,
                        r.t_exp);
    else
      rc = std::fprintf(f_, "%s,%llu,%.9f,%.9f,%.9f,,%.9f,%.9f\n", to_string(r.dir),
                        static_cast<unsigned long long>(r.seq), r.send, r.arrival, r.due, r.requested, r.t_exp);
    if (rc < 0) write_failed_ = true;
  }
}

void DelayLog::close() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    if (!f_) return;
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  const bool flush_failed = std::fflush(f_) != 0;
  std::fclose(f_);
  f_ = nullptr;
  if (write_failed_ || flush_failed) throw std::runtime_error("error writing '" + path_ + "'");
}

std::uint64_t DelayLog::written() const {
  std::lock_guard<std::mutex> lk(mu_);
  return written_;
}

std::uint64_t DelayLog::dropped() const {
  std::lock_guard<std::mutex> lk(mu_);
  return dropped_;
}

}  // namespace teleop::shaper
