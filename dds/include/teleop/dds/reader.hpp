#pragma once
// Reader<T>: a data reader with non-blocking takes into caller storage and an optional
// listener-based on-data callback.
//
// * take_one/take_all copy samples into the caller's T objects. With fixed-size types
//   (Topic::fixed_size(): fixed arrays, no sequences/strings) nothing is allocated. With
//   sequences Cyclone allocates their buffers inside the caller's T: call free_contents().
// * Invalid samples (dispose / writer-gone notifications: valid_data == false) are skipped.
// * on_data(cb): cb(sample, info) runs on a Cyclone receive thread for every valid sample
//   (callbacks are serialized; keep them short, non-blocking and non-throwing: an exception
//   escaping a listener callback calls std::terminate). The listener is removed
//   (dds_set_listener waits for a running callback to finish) before the callback state dies.
// * on writer status (optional): wcb(WriterStatus) runs on a Cyclone thread when a writer of the
//   topic matches (alive) or goes away (not alive: deleted, or its participant's lease expired
//   after a kill -9 or a stop), and when a matched writer's liveliness is lost or regained. The
//   samples that writer had delivered are handed to the on-data callback first, under the same
//   lock, so "writer gone" always follows its last sample. (The NOT_ALIVE invalid samples that
//   accompany a writer's end are still skipped: this status carries the same news, per writer.)
#include <dds/dds.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "teleop/dds/entity.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/matched.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"
#include "teleop/dds/topic.hpp"

namespace teleop::dds {

/// Reliable, keep-last-1, volatile.
Qos default_reader_qos();

/// A change of one matched writer as a reader sees it.
struct WriterStatus {
  dds_instance_handle_t publication = 0;  ///< the writer: dds_sample_info_t::publication_handle of its samples
  bool alive = false;  ///< true: matched or liveliness regained; false: unmatched or not alive
};

/// RAII dds_listener_t with on_data_available set (and, optionally, the writer-status callbacks).
struct ListenerHandle {
  ListenerHandle(dds_on_data_available_fn fn, void* arg);
  ~ListenerHandle();
  void add_writer_status(dds_on_subscription_matched_fn matched, dds_on_liveliness_changed_fn liveliness, void* arg);
  ListenerHandle(const ListenerHandle&) = delete;
  ListenerHandle& operator=(const ListenerHandle&) = delete;
  dds_listener_t* l;
};

template <typename T>
class Reader {
 public:
  using Callback = std::function<void(const T& sample, const dds_sample_info_t& info)>;
  using WriterStatusCallback = std::function<void(const WriterStatus&)>;

  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos = default_reader_qos())
      : state_(std::make_unique<State>(topic)), e_(create(participant, topic, qos, nullptr)) {}

  /// Creates the reader with the callback already installed, so no sample can precede it.
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos, Callback cb)
      : state_(std::make_unique<State>(topic, std::move(cb))),
        e_(create(participant, topic, qos, state_.get())) {}

  /// Also reports writer status changes to `wcb` (see the file comment), installed at creation.
  Reader(const Participant& participant, const Topic<T>& topic, const Qos& qos, Callback cb,
         WriterStatusCallback wcb)
      : state_(std::make_unique<State>(topic, std::move(cb), std::move(wcb))),
        e_(create(participant, topic, qos, state_.get())) {}

  ~Reader() { destroy(); }
  Reader(Reader&&) noexcept = default;  // State stays at its heap address: the listener arg is stable
  Reader& operator=(Reader&& other) noexcept {
    if (this != &other) {
      destroy();
      state_ = std::move(other.state_);
      e_ = std::move(other.e_);
    }
    return *this;
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Take the next valid sample into `out`; false if there is none now.
  bool take_one(T& out, dds_sample_info_t* info = nullptr) {
    dds_sample_info_t si;
    void* p = &out;
    for (;;) {
      const dds_return_t n = dds_take(e_.handle(), &p, &si, 1, 1);
      check(n, "dds_take('" + state_->topic_name + "')");
      if (n == 0) return false;
      if (si.valid_data) {
        if (info) *info = si;
        return true;
      }
    }
  }

  /// Take up to `capacity` valid samples into out[0..), infos into infos[0..) if given.
  /// Returns the number of valid samples stored. Allocation-free for fixed-size types.
  std::size_t take_all(T* out, std::size_t capacity, dds_sample_info_t* infos = nullptr) {
    constexpr std::size_t kChunk = 32;
    void* ptrs[kChunk];
    dds_sample_info_t si[kChunk];
    std::size_t stored = 0;
    while (stored < capacity) {
      const std::size_t want = std::min(kChunk, capacity - stored);
      for (std::size_t i = 0; i < want; ++i) ptrs[i] = &out[stored + i];
      const dds_return_t n =
          dds_take(e_.handle(), ptrs, si, want, static_cast<std::uint32_t>(want));
      check(n, "dds_take('" + state_->topic_name + "')");
      if (n == 0) break;
      // Compact: valid samples to the front of this chunk (the slots are the caller's storage).
      std::size_t valid = 0;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!si[i].valid_data) continue;
        if (static_cast<std::size_t>(i) != valid) swap_samples(out[stored + valid], out[stored + i]);
        if (infos) infos[stored + valid] = si[i];
        ++valid;
      }
      stored += valid;
      if (static_cast<std::size_t>(n) < want) break;
    }
    return stored;
  }

  /// Install (or, with an empty cb, remove) the on-data callback. Samples already queued are
  /// delivered to the new callback right away, on this thread (serialized with the listener).
  void on_data(Callback cb) {
    check(dds_set_listener(e_.handle(), nullptr), "dds_set_listener(remove)");  // waits for a running callback
    {
      std::lock_guard<std::mutex> lk(state_->mu);
      state_->cb = std::move(cb);
    }
    if (!state_->cb) return;
    ListenerHandle lh(&Reader::on_data_available, state_.get());
    if (state_->wcb) lh.add_writer_status(&Reader::on_matched, &Reader::on_liveliness, state_.get());
    check(dds_set_listener(e_.handle(), lh.l), "dds_set_listener('" + state_->topic_name + "')");
    drain(e_.handle(), *state_);
  }

  /// Free sequence buffers Cyclone allocated inside `sample` (no-op for fixed-size types).
  void free_contents(T& sample) const {
    if (!state_->fixed_size) dds_sample_free(&sample, state_->desc, DDS_FREE_CONTENTS);
  }

  std::uint32_t matched_count() const { return reader_matched_count(e_.handle()); }
  /// Wait (polling) until at least `n` writers are matched; false on timeout.
  bool wait_for_match(std::uint32_t n, std::chrono::nanoseconds timeout) const {
    return wait_until_count([this] { return matched_count(); }, n, timeout);
  }

  dds_entity_t handle() const { return e_.handle(); }
  const std::string& topic_name() const { return state_->topic_name; }

 private:
  struct State {
    explicit State(const Topic<T>& t, Callback c = {}, WriterStatusCallback w = {})
        : topic_name(t.name()), desc(&t.descriptor()), fixed_size(t.fixed_size()), cb(std::move(c)),
          wcb(std::move(w)) {}
    ~State() {
      if (!fixed_size)
        for (auto& s : scratch) dds_sample_free(&s, desc, DDS_FREE_CONTENTS);
    }
    std::string topic_name;
    const dds_topic_descriptor_t* desc;
    bool fixed_size;
    std::mutex mu;  // serializes callback invocations (listener thread vs on_data())
    Callback cb;
    WriterStatusCallback wcb;
    T scratch[8]{};  // the listener takes into these, so it allocates nothing for fixed-size T
  };

  static dds_entity_t create(const Participant& participant, const Topic<T>& topic, const Qos& qos,
                             State* listener_state) {
    if (!listener_state)
      return check(dds_create_reader(participant.handle(), topic.handle(), qos.get(), nullptr),
                   "dds_create_reader('" + topic.name() + "')");
    ListenerHandle lh(&Reader::on_data_available, listener_state);
    if (listener_state->wcb) lh.add_writer_status(&Reader::on_matched, &Reader::on_liveliness, listener_state);
    return check(dds_create_reader(participant.handle(), topic.handle(), qos.get(), lh.l),
                 "dds_create_reader('" + topic.name() + "')");
  }

  // Runs on Cyclone's thread: an exception must not unwind through the C library.
  static void on_data_available(dds_entity_t rd, void* arg) noexcept { drain(rd, *static_cast<State*>(arg)); }

  // Subscription matched: +1 a writer matched, -1 one went away (deleted, lease expired).
  static void on_matched(dds_entity_t rd, const dds_subscription_matched_status_t st, void* arg) noexcept {
    if (st.current_count_change != 0) writer_status(rd, *static_cast<State*>(arg), st.last_publication_handle,
                                                    st.current_count_change > 0);
  }
  // Liveliness lost or regained while matched (a writer liveliness lease shorter than the
  // participant's); a writer's plain arrival and departure are reported by on_matched.
  static void on_liveliness(dds_entity_t rd, const dds_liveliness_changed_status_t st, void* arg) noexcept {
    if (st.not_alive_count_change > 0 && st.alive_count_change < 0)
      writer_status(rd, *static_cast<State*>(arg), st.last_publication_handle, false);
    else if (st.not_alive_count_change < 0 && st.alive_count_change > 0)
      writer_status(rd, *static_cast<State*>(arg), st.last_publication_handle, true);
  }
  static void writer_status(dds_entity_t rd, State& s, dds_instance_handle_t pub, bool alive) {
    std::lock_guard<std::mutex> lk(s.mu);
    drain_locked(rd, s);  // the writer's delivered samples first
    if (s.wcb) s.wcb(WriterStatus{pub, alive});
  }

  static void drain(dds_entity_t rd, State& s) {
    std::lock_guard<std::mutex> lk(s.mu);
    drain_locked(rd, s);
  }

  static void drain_locked(dds_entity_t rd, State& s) {
    constexpr std::size_t kN = sizeof(s.scratch) / sizeof(s.scratch[0]);
    void* ptrs[kN];
    dds_sample_info_t si[kN];
    if (!s.cb) return;
    for (;;) {
      for (std::size_t i = 0; i < kN; ++i) ptrs[i] = &s.scratch[i];
      const dds_return_t n = dds_take(rd, ptrs, si, kN, static_cast<std::uint32_t>(kN));
      if (n <= 0) return;  // nothing left (or the reader is being deleted)
      for (dds_return_t i = 0; i < n; ++i)
        if (si[i].valid_data) s.cb(s.scratch[i], si[i]);
      if (static_cast<std::size_t>(n) < kN) return;
    }
  }

  static void swap_samples(T& a, T& b) {
    T tmp = a;  // plain C structs: bitwise copies also move sequence buffer ownership
    a = b;
    b = tmp;
  }

  void destroy() {
    if (e_) (void)dds_set_listener(e_.handle(), nullptr);  // waits for a running callback
    e_.reset();
    state_.reset();
  }

  std::unique_ptr<State> state_;  // declared first, destroyed last: outlives the reader entity
  Entity e_;
};

}  // namespace teleop::dds
