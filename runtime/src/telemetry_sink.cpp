#include "teleop/runtime/telemetry_sink.hpp"

#include <chrono>
#include <cstdio>

namespace teleop::runtime {

TelemetrySink::TelemetrySink(const std::string& path, TelemetrySide side, int n, int p, std::size_t capacity,
                             StatusFn on_status, double status_period_s)
    : writer_(std::make_unique<TelemetryWriter>(path, side, n, p)),
      ring_(capacity),
      on_status_(std::move(on_status)),
      status_period_s_(status_period_s) {
  thread_ = std::thread([this] { run(); });
}

TelemetrySink::~TelemetrySink() { stop(); }

bool TelemetrySink::push(const TelemetryRecord& r) {
  if (ring_.try_push(r)) return true;
  dropped_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

void TelemetrySink::drain(TelemetryRecord& last, bool& has_last) {
  while (const TelemetryRecord* r = ring_.front()) {
    writer_->write(*r);
    last = *r;
    has_last = true;
    ring_.pop();
    written_.fetch_add(1, std::memory_order_relaxed);
  }
}

void TelemetrySink::run() {
  using clock = std::chrono::steady_clock;
  TelemetryRecord last;
  bool has_last = false;
  auto next_status = clock::now() + std::chrono::duration<double>(status_period_s_);
  while (!stop_.load(std::memory_order_acquire)) {
    drain(last, has_last);
    if (on_status_ && clock::now() >= next_status) {
      on_status_(has_last ? &last : nullptr);
      next_status += std::chrono::duration_cast<clock::duration>(std::chrono::duration<double>(status_period_s_));
      if (next_status < clock::now()) next_status = clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  drain(last, has_last);
  if (on_status_) on_status_(has_last ? &last : nullptr);
}

void TelemetrySink::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  thread_.join();
  writer_.reset();  // flush and close
}

bool write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "w");
  if (!f) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) return false;
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace teleop::runtime
