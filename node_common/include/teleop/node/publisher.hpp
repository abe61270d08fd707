#pragma once
// Publisher<T>: takes DDS writes off the control loop. The loop publish()es a message into a
// preallocated SpscRing and posts a semaphore (no lock, no allocation, no DDS call); a publisher
// thread waits on the semaphore and writes each queued message with dds_write_ts, its
// source_stamp_ns as the source timestamp (taken by the loop at the tick). Cyclone's write path
// allocates (2-5 mallocs per write, measured) and takes the writer's lock, which the receive
// thread also takes for acknowledgements: neither may happen in the loop.
#include <pthread.h>
#include <sched.h>
#include <semaphore.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>

#include "teleop/dds/writer.hpp"
#include "teleop/runtime/spsc_ring.hpp"
#include "teleop_msgs.h"  // teleop_msgs_FLAG_END_OF_STREAM

namespace teleop::node {

template <typename T>
class Publisher {
 public:
  /// `writer` must outlive this object (stop() or the destructor joins the thread).
  explicit Publisher(dds::Writer<T>& writer, std::size_t capacity = 1024) : writer_(writer), ring_(capacity) {
    if (sem_init(&sem_, 0, 0) != 0) throw std::runtime_error("Publisher: sem_init failed");
    thread_ = std::thread([this] { run(); });
  }
  ~Publisher() {
    stop();
    sem_destroy(&sem_);
  }
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  /// Loop thread (the single producer): queue `msg`; false (counted in overflow()) if the ring is full.
  bool publish(const T& msg) {
    if (!ring_.try_push(msg)) {
      overflow_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    sem_post(&sem_);
    return true;
  }

  /// Writes what is queued, then ends the thread (idempotent).
  void stop() {
    if (!thread_.joinable()) return;
    stop_.store(true, std::memory_order_release);
    sem_post(&sem_);
    thread_.join();
  }

  /// SCHED_FIFO `priority` for the publisher thread (the loop's, so the hop adds no preemption).
  /// False if not permitted.
  bool set_realtime(int priority) {
    if (!thread_.joinable()) return false;
    sched_param sp{};
    sp.sched_priority = priority;
    return pthread_setschedparam(thread_.native_handle(), SCHED_FIFO, &sp) == 0;
  }

  /// Samples written; an END_OF_STREAM marker queued in-band (a fault's end of the stream) counts
  /// in markers() instead.
  std::uint64_t sent() const { return sent_.load(std::memory_order_relaxed); }
  std::uint64_t markers() const { return markers_.load(std::memory_order_relaxed); }
  std::uint64_t send_errors() const { return errors_.load(std::memory_order_relaxed); }
  std::uint64_t overflow() const { return overflow_.load(std::memory_order_relaxed); }
  const std::string& topic_name() const { return writer_.topic_name(); }

 private:
  void run() {
    for (;;) {
      while (sem_wait(&sem_) != 0 && errno == EINTR) {
      }
      while (const T* m = ring_.front()) {
        if (writer_.write(*m, m->source_stamp_ns) == DDS_RETCODE_OK) (is_marker(*m) ? markers_ : sent_).fetch_add(1, std::memory_order_relaxed);
        else errors_.fetch_add(1, std::memory_order_relaxed);
        ring_.pop();
      }
      if (stop_.load(std::memory_order_acquire) && ring_.size() == 0) return;
    }
  }

  template <typename U, typename = void>
  struct HasFlags : std::false_type {};
  template <typename U>
  struct HasFlags<U, std::void_t<decltype(std::declval<const U&>().flags)>> : std::true_type {};
  static bool is_marker(const T& m) {
    if constexpr (HasFlags<T>::value) return (m.flags & teleop_msgs_FLAG_END_OF_STREAM) != 0;
    else return false;
  }

  dds::Writer<T>& writer_;
  runtime::SpscRing<T> ring_;
  sem_t sem_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> sent_{0}, markers_{0}, errors_{0}, overflow_{0};
  std::thread thread_;
};

}  // namespace teleop::node
