#pragma once
// DirectionChannel<Traits>: one direction of the channel shaper. Traits is the wire codec of the
// direction (node_common's link_wire.hpp: MasterStateLink, WaveForwardLink, EnvEstimateLink,
// WaveBackwardLink, SlaveStateLink), chosen by controller.type; the pool keeps its flat values.
//   raw topic --(listener, Cyclone recv thread)--> DelayLine<slot index> + SlotPool
//   ReleaseThread (one for both directions, release_thread.hpp): sleeps until the earliest due
//   time, then release_due(now) republishes every sample due on the delayed topic with
//   dds_write_ts(original source stamp) and logs it to delays.csv.
// Time: a sample is keyed by its nominal tick time t_exp (the sender's k * dt), exactly as the
// simulator keys it: T is evaluated at t_exp and due = t_exp + T(t_exp) (2.8), no earlier than its
// arrival. So the runtime's channel is the simulator's channel up to the release error, the
// smooth process keeps order even when a node catches up after a stall, and a logged run replays
// exactly through the trace process. (t_send = (source_stamp_ns - start_ns) * 1e-9 is logged too.)
// The end of a stream travels in-band (README "how the slave learns the stream has ended"): one
// raw writer is locked (RawWriterLock); its END_OF_STREAM message, or a marker synthesised when
// it is lost without one (the reader's writer status: unmatched / not alive), is queued with
// DelayLine::push_marker, so it is released after every sample of that stream still held,
// never lost, and written with the flags on the delayed topic. Markers are not in delays.csv
// nor in the sample counts (received, released, in_flight_at_end), which stay the data's.
#include <sys/prctl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "delay_log.hpp"
#include "direction_stats.hpp"
#include "held_sample_memory.hpp"
#include "raw_history.hpp"
#include "raw_writer_lock.hpp"
#include "release_thread.hpp"
#include "shaper_clock.hpp"
#include "slot_pool.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/qos.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/delay/delay_process.hpp"
#include "teleop/node/link_wire.hpp"
#include "teleop/runtime/stream_check.hpp"
#include "teleop_msgs.h"

namespace teleop::shaper {

struct DirectionParams {
  Direction dir = Direction::kForward;
  std::string raw_topic, delayed_topic;
  DelayProcessConfig process;
  std::uint64_t delay_seed = 0, loss_seed = 0;
  double rate_hz = 1000.0;   ///< expected sample rate, sizes the buffers
  std::uint32_t width = 1;   ///< joints (count) per sample, the arm's n (Traits::count_for): more is malformed
  std::int64_t start_ns = 0; ///< CLOCK_REALTIME ns of t = 0
  int raw_keep_last = 0;     ///< raw reader history: 0 KEEP_ALL, else KEEP_LAST of this depth
  double future_tolerance_s = 0.02;  ///< a t_exp further ahead of this shaper's clock is dropped (bad_time)
};

/// QoS of the raw-topic readers. Reliable: the network must not lose anything (the only loss
/// is the configured one). keep_last 0, KEEP_ALL (over UDP, the default): a sample is never
/// overwritten in the reader history even if the listener is briefly held up (keep-last-N drops
/// the oldest samples during stalls, notes section 2); the listener runs on the receive thread and
/// drains the history at every arrival, so it stays near empty and the writer's flow control
/// bounds it otherwise. keep_last N > 0 (channel_shaper --raw-keep-last, run.sh --shm): Cyclone
/// 0.10 carries only KEEP_LAST readers over shared memory, whose iceoryx queue holds N samples, so
/// a reader stalled longer than N periods loses the oldest: counted as seq gaps (DirectionStats::
/// raw_missing), never silent. Throws std::invalid_argument outside [0, kMaxRawKeepLast].
dds::Qos raw_reader_qos(int keep_last);

/// QoS of the delayed-topic writers: reliable with a 10 ms blocking bound, keep-last 500
/// (0.5 s at 1 kHz for retransmissions; keep-last never blocks on a stalled reader).
dds::Qos delayed_writer_qos();

template <class Traits>
class DirectionChannel {
 public:
  using Msg = typename Traits::Msg;

  /// Registers itself with `release` (which must not be started yet and must outlive stop_receiving()).
  DirectionChannel(const dds::Participant& p, const DirectionParams& prm, DelayLog& log, ReleaseThread& release)
      : prm_(prm),
        log_(log),
        release_(release),
        raw_topic_(p, prm.raw_topic, Traits::descriptor()),
        delayed_topic_(p, prm.delayed_topic, Traits::descriptor()),
        writer_(p, delayed_topic_, delayed_writer_qos()) {
    if (prm.width == 0 || prm.width > Traits::kMaxCount)
      throw std::invalid_argument(std::string("DirectionChannel ") + to_string(prm.dir) + ": width " +
                                  std::to_string(prm.width) + " out of [1, " +
                                  std::to_string(Traits::kMaxCount) + "]");
    auto process = make_delay_process(prm.process, prm.delay_seed);
    stats_.max_delay_s = process->max_delay();
    stats_.memory = HeldSampleMemory::plan(prm.rate_hz, stats_.max_delay_s, Traits::width(static_cast<int>(prm.width)));
    stats_.capacity = stats_.memory.capacity;
    HeldSamples held = allocate_held_samples(stats_.memory, std::move(process),  // refused now, not part-way
                                             make_loss_model(prm.process, prm.loss_seed), to_string(prm.dir),
                                             prm.rate_hz, stats_.max_delay_s);
    line_ = std::move(held.line);
    pool_ = std::move(held.pool);
    stats_.loss_model = prm.process.loss_model;
    stats_.period_s = 1.0 / prm.rate_hz;
    stats_.raw_history = raw_history_name(prm.raw_keep_last);
    stats_.end_release_t.reserve(RawWriterLock::kMaxEvents);  // the release thread never allocates for it
    batch_.reserve(kMaxBatch);
    release.add({[this] { return next_due(); }, [this](double now) { return release_due(now); }});
    // From here on the listener may run; samples simply queue until the release thread starts.
    reader_.emplace(
        p, raw_topic_, raw_reader_qos(prm.raw_keep_last), [this](const Msg& m, const dds_sample_info_t& si) { on_sample(m, si); },
        [this](const dds::WriterStatus& st) { on_writer(st); });
  }
  ~DirectionChannel() { stop_receiving(); }
  DirectionChannel(const DirectionChannel&) = delete;
  DirectionChannel& operator=(const DirectionChannel&) = delete;

  /// Stop receiving: the listener is removed, nothing is received after this time.
  void stop_receiving() {
    if (!reader_) return;
    reader_.reset();
    stats_.reader_closed_t_s = exp_time(stamp_ns(), prm_.start_ns);
  }

  /// Count what is still in flight. Call after stop_receiving() and after the ReleaseThread stopped.
  void finish() {
    stop_receiving();
    std::lock_guard<std::mutex> lk(mu_);
    const std::uint64_t markers_held = lock_.ends() - stats_.marker_overflow - stats_.ends_released;
    stats_.in_flight_at_end = line_->in_flight() - markers_held;
    stats_.lost = line_->lost();
    stats_.lost_in_outage = line_->loss_model().lost_in_outage();
    stats_.bad_state_fraction = line_->loss_model().bad_state_fraction();
    stats_.overflow = line_->overflow() + slot_overflow_;
    stats_.released = line_->released() - stats_.ends_released;
    stats_.foreign_writer = lock_.foreign();
    stats_.ends_in_flight_at_end = markers_held;
    stats_.stream = lock_.to_json();
  }

  /// Logs (stderr) when the node reading the delayed topic matches or unmatches; call now and then.
  void poll_matches() {
    const std::uint32_t n = writer_.matched_count();
    if (n == delayed_readers_) return;
    std::fprintf(stderr, "channel_shaper %s: t=%.3f: %u reader(s) of %s matched (was %u)\n", to_string(prm_.dir),
                 exp_time(stamp_ns(), prm_.start_ns), n, prm_.delayed_topic.c_str(), delayed_readers_);
    delayed_readers_ = n;
  }

  /// Valid after stop().
  const DirectionStats& stats() const { return stats_; }
  std::uint32_t raw_matched() const { return reader_ ? reader_->matched_count() : 0; }
  std::uint32_t delayed_matched() const { return writer_.matched_count(); }

 private:
  static constexpr std::uint32_t kMarkerSlots = HeldSampleMemory::kMarkerSlots;

  // Cyclone thread: a raw writer matched or was lost. Its delivered samples came first (Reader).
  void on_writer(const dds::WriterStatus& st) {
    const double t = exp_time(stamp_ns(), prm_.start_ns);
    bool synthesised = false;
    {
      std::lock_guard<std::mutex> lk(mu_);
      ++(st.alive ? stats_.writers_matched : stats_.writers_lost);
      if (!st.alive && st.publication == lock_.locked()) {  // lost without its END_OF_STREAM
        queue_end(last_seq_ + 1, stamp_ns(), last_t_exp_, t, true);
        synthesised = true;
        has_seq_ = false;
      }
    }
    std::fprintf(stderr, "channel_shaper %s: t=%.3f: writer %llx of %s %s%s\n", to_string(prm_.dir), t,
                 static_cast<unsigned long long>(st.publication), prm_.raw_topic.c_str(),
                 st.alive ? "matched" : "lost (unmatched or not alive)",
                 synthesised ? "; it was the locked stream: end-of-stream marker synthesised, in-band" : "");
    if (synthesised) release_.wake();
  }

  // Caller holds mu_. Queues the locked stream's end marker behind everything held.
  void queue_end(std::uint64_t seq, std::int64_t stamp, double t_exp, double t_now, bool synthesised) {
    lock_.end(t_now, synthesised);
    const std::uint32_t slot = pool_->acquire();
    if (slot == SlotPool::kNoSlot) {  // kMarkerSlots markers already held: cannot happen short of a flood
      ++stats_.marker_overflow;
      return;
    }
    pool_->stamp(slot) = stamp;
    pool_->t_exp(slot) = t_exp;
    pool_->flags(slot) = teleop_msgs_FLAG_END_OF_STREAM;
    pool_->count(slot) = 0;
    line_->push_marker(t_exp, t_now, seq, slot);
  }

  // Cyclone receive thread: short, non-blocking, never throws.
  void on_sample(const Msg& m, const dds_sample_info_t& si) {
    const double t_arrival = exp_time(stamp_ns(), prm_.start_ns);
    const std::uint32_t n = Traits::count(m);
    DelayRecord rec;
    bool log_lost = false, notify = false;
    {
      std::unique_lock<std::mutex> lk(mu_);
      if (!lock_.admit(si.publication_handle, t_arrival)) {  // a foreign writer: dropped, counted
        if (lock_.foreign() == 1) warn_first(t_arrival, m.seq, "a sample of another writer than the locked one", "dropped.foreign_writer");
        return;
      }
      if (Traits::flags(m) & teleop_msgs_FLAG_END_OF_STREAM) {
        note_seq(m.seq, m.t_exp, t_arrival);  // the marker's seq is the last sample's + 1: a lost tail shows
        has_seq_ = false;            // a restarted node's stream counts afresh
        queue_end(m.seq, m.source_stamp_ns, m.t_exp, t_arrival, false);
        lk.unlock();
        release_.wake();
        return;
      }
      ++stats_.received;
      // The key is t_exp (2.8). One that cannot be (not finite, or ahead of this shaper's clock by
      // more than the tolerance: a sender whose start or clock differs) is dropped below and counted:
      // keyed, it would move the delay process's time on, and every later sample (keyed no earlier
      // than the one before) would be held as long. The receiving node would refuse it as well (bad
      // time or future stamp). Nor is it the reference of the next seq gap's t_exp advance.
      const bool bad_time = !std::isfinite(m.t_exp) || m.t_exp > t_arrival + prm_.future_tolerance_s;
      if (note_seq(m.seq, m.t_exp, t_arrival)) {
        last_seq_ = m.seq;
        if (!bad_time) last_t_exp_ = m.t_exp;
      }
      if (m.source_stamp_ns != si.source_timestamp) ++stats_.stamp_mismatch;
      if (n > prm_.width) {
        if (stats_.malformed++ == 0) {
          char what[96];
          std::snprintf(what, sizeof what, "n_joints %u above the arm's %u", static_cast<unsigned>(n),
                        static_cast<unsigned>(prm_.width));
          warn_first(t_arrival, m.seq, what, "malformed");
        }
        return;
      }
      if (bad_time) {
        if (stats_.bad_time++ == 0) warn_bad_time(m.seq, m.t_exp, t_arrival);
        return;
      }
      const double t_send = exp_time(m.source_stamp_ns, prm_.start_ns);
      double t_key = m.t_exp;  // DelayProcess needs non-decreasing times
      if (has_last_ && t_key < last_t_key_) {
        ++stats_.stamp_regressions;
        t_key = last_t_key_;
      }
      // kNoSlot: every slot is held, by the line or by a batch the release thread is publishing
      // (those have left the line but not yet the pool). The capacity is reached in effect: the
      // sample is dropped and counted as an overflow, never pushed without a slot.
      const std::uint32_t slot = pool_->acquire();
      if (slot == SlotPool::kNoSlot) {
        if (slot_overflow_++ == 0 && line_->overflow() == 0)
          warn_first(t_arrival, m.seq, "every slot held (capacity reached)", "overflow");
        rec = DelayRecord{prm_.dir, false, m.seq, t_send, t_arrival, t_arrival, 0.0, 0.0, t_key};
        log_lost = true;
      } else {
        pool_->stamp(slot) = m.source_stamp_ns;
        pool_->t_exp(slot) = m.t_exp;
        pool_->flags(slot) = Traits::flags(m);
        pool_->count(slot) = static_cast<std::uint8_t>(n);
        Traits::get(m, static_cast<int>(prm_.width), pool_->values(slot));
        const std::optional<double> prev_due = line_->next_due();
        const bool line_was_empty = line_->in_flight() == 0;
        double requested = 0.0;
        typename DelayLine<std::uint32_t>::PushResult r;
        try {
          r = line_->push(t_key, t_arrival, m.seq, slot, &requested);
        } catch (const std::exception& e) {
          if (stats_.process_errors++ == 0)
            std::fprintf(stderr, "channel_shaper %s: delay process error (sample dropped): %s\n", to_string(prm_.dir),
                         e.what());
          pool_->release(slot);
          return;
        }
        has_last_ = true;
        last_t_key_ = t_key;
        stats_.requested.add(requested);
        const double due = std::max(t_key + requested, t_arrival);
        if (r == DelayLine<std::uint32_t>::PushResult::kQueued && line_was_empty && due <= t_arrival) {
          // Fast path (zero or already elapsed delay, nothing else held): publish from here instead
          // of waking the release thread, which saves its ~40-50 us wake-up. The line held only this
          // sample, so order is kept; wmu_ is taken before mu_ is released, as the release thread does.
          Entry e{};
          line_->release_due(t_arrival, [&](const Entry& x) { e = x; });
          std::unique_lock<std::mutex> wl(wmu_);
          lk.unlock();
          publish(e, fast_out_);
          wl.unlock();
          lk.lock();
          pool_->release(e.payload);
        } else if (r == DelayLine<std::uint32_t>::PushResult::kQueued) {
          notify = !prev_due || due < *prev_due;  // a new earliest sample: wake the release thread
        } else {
          if (r == DelayLine<std::uint32_t>::PushResult::kOverflow && line_->overflow() == 1 && slot_overflow_ == 0)
            warn_first(t_arrival, m.seq, "the delay line is full (capacity reached)", "overflow");
          pool_->release(slot);
          rec = DelayRecord{prm_.dir, false, m.seq, t_send, t_arrival, due, 0.0, requested, t_key};
          log_lost = true;
        }
      }
    }
    if (notify) release_.wake();
    if (log_lost) log_.add(rec);
  }

  // Caller holds mu_. The first sample dropped for a reason other than its time, with the summary
  // key that counts the rest (the shaper's drops are all counted; the first of each is logged).
  void warn_first(double t_arrival, std::uint64_t seq, const char* what, const char* key) const {
    std::fprintf(stderr, "channel_shaper %s: t=%.3f: seq %llu: %s: dropped (%s counts these; only the first is logged)\n",
                 to_string(prm_.dir), t_arrival, static_cast<unsigned long long>(seq), what, key);
  }

  // Caller holds mu_. The first sample dropped for its time (bad_time), with what is wrong with it.
  void warn_bad_time(std::uint64_t seq, double t_exp, double t_arrival) const {
    const auto s = static_cast<unsigned long long>(seq);
    if (!std::isfinite(t_exp))
      std::fprintf(stderr, "channel_shaper %s: t=%.3f: seq %llu: t_exp is %f: dropped (dropped.bad_time counts it)\n",
                   to_string(prm_.dir), t_arrival, s, t_exp);
    else
      std::fprintf(stderr,
                   "channel_shaper %s: t=%.3f: seq %llu: t_exp %.3f s is %.3f s ahead of this shaper's clock "
                   "(--future-tolerance-ms %g): dropped (dropped.bad_time counts it); does the sender's "
                   "--start-at-ns or host clock differ from this shaper's?\n",
                   to_string(prm_.dir), t_arrival, s, t_exp, t_exp - t_arrival, 1e3 * prm_.future_tolerance_s);
  }

  // Caller holds mu_. The locked stream's seq runs k, k+1, ... (one sample a tick): a jump is
  // samples that never reached this reader (a KEEP_LAST history overwritten during a stall, or the
  // node's own publish overflow), counted as raw_missing; the first gap is logged. A jump larger
  // than its t_exp advance allows (stream_check.hpp's max_seq_advance) is no gap but a seq that ran
  // ahead (the nodes refuse it: seq_jump): counted as raw_reader.seq_jumps, and not taken as the
  // stream's last seq. Returns whether it is taken.
  bool note_seq(std::uint64_t seq, double t_exp, double t_arrival) {
    if (has_seq_ && seq > last_seq_ + 1) {
      const double dt = t_exp - last_t_exp_;
      if (!(dt > 0.0) || seq - last_seq_ > runtime::max_seq_advance(prm_.rate_hz, dt, runtime::StreamBounds::kSeqSlack)) {
        if (stats_.raw_seq_jumps++ == 0)
          std::fprintf(stderr, "channel_shaper %s: t=%.3f: seq %llu after seq %llu, %g s of t_exp later, on %s: "
                       "a seq ahead of its time, not a gap (counted as raw_reader.seq_jumps)\n",
                       to_string(prm_.dir), t_arrival, static_cast<unsigned long long>(seq),
                       static_cast<unsigned long long>(last_seq_), dt, prm_.raw_topic.c_str());
        return false;
      }
      const std::uint64_t missing = seq - last_seq_ - 1;
      if (stats_.raw_gaps++ == 0)
        std::fprintf(stderr, "channel_shaper %s: t=%.3f: %llu sample(s) missing on %s before seq %llu (raw reader %s)\n",
                     to_string(prm_.dir), t_arrival, static_cast<unsigned long long>(missing), prm_.raw_topic.c_str(),
                     static_cast<unsigned long long>(seq), stats_.raw_history.c_str());
      stats_.raw_missing += missing;
    } else if (has_seq_ && seq <= last_seq_) {
      ++stats_.raw_seq_repeats;
    }
    has_seq_ = true;
    return true;
  }

  using Entry = typename DelayLine<std::uint32_t>::Entry;

  // Republish one released sample with its original source stamp and log it. Caller holds wmu_
  // and owns the entry's slot (it is released from the pool only afterwards).
  void publish(const Entry& e, Msg& out) {
    const std::uint32_t s = e.payload;
    out = Msg{};
    node::set_header(out, e.seq, pool_->stamp(s), pool_->t_exp(s), pool_->flags(s));
    Traits::put(pool_->values(s), static_cast<int>(prm_.width), pool_->count(s), out);
    const double t_release = exp_time(stamp_ns(), prm_.start_ns);
    if (writer_.write(out, pool_->stamp(s)) != DDS_RETCODE_OK) ++stats_.write_errors;
    if (pool_->flags(s) & teleop_msgs_FLAG_END_OF_STREAM) {  // a marker: counted apart, not in delays.csv
      std::fprintf(stderr, "channel_shaper %s: t=%.3f: end-of-stream marker released on %s (due %.3f)\n",
                   to_string(prm_.dir), t_release, prm_.delayed_topic.c_str(), e.due);
      ++stats_.ends_released;
      if (stats_.end_release_t.size() < RawWriterLock::kMaxEvents) stats_.end_release_t.push_back(t_release);
      return;
    }
    const double err = t_release - e.due;
    stats_.release_error.add_s(err);
    if (err > stats_.period_s) ++stats_.release_late;
    // t_exp as logged: the delay process's key (e.t_send), as for a lost sample; it is the sample's
    // t_exp except after a stamp regression (the key held at the last one): due = key + requested.
    log_.add(DelayRecord{prm_.dir, true, e.seq, exp_time(pool_->stamp(s), prm_.start_ns), e.t_arrival, e.due,
                         t_release, e.requested, e.t_send});
  }

  // ReleaseThread: the earliest due time held.
  std::optional<double> next_due() {
    std::lock_guard<std::mutex> lk(mu_);
    return line_->next_due();
  }

  // ReleaseThread: publish every sample due by `now`, in due order; returns the count. batch_ is
  // reserved for kMaxBatch (it grows, once, only after a stall longer than that).
  std::size_t release_due(double now) {
    std::unique_lock<std::mutex> lk(mu_);
    batch_.clear();
    line_->release_due(now, [&](const Entry& e) { batch_.push_back(e); });
    if (batch_.empty()) return 0;
    std::unique_lock<std::mutex> wl(wmu_);  // before mu_ is released: writes stay in release order
    lk.unlock();  // the slots of batch_ are ours until released below
    for (const Entry& e : batch_) publish(e, out_);
    wl.unlock();
    lk.lock();
    for (const Entry& e : batch_) pool_->release(e.payload);
    return batch_.size();
  }

  const DirectionParams prm_;
  DelayLog& log_;
  ReleaseThread& release_;
  dds::Topic<Msg> raw_topic_, delayed_topic_;
  dds::Writer<Msg> writer_;
  std::mutex mu_;   // guards line_, pool_ free list, stats_ counters written by on_sample
  std::mutex wmu_;  // guards writer_, fast_out_, stats_.release_error/write_errors/ends_released/end_release_t; after mu_
  Msg fast_out_{};  // the listener's fast-path message buffer
  Msg out_{};       // the release thread's message buffer
  static constexpr std::size_t kMaxBatch = 1024;
  std::vector<Entry> batch_;  // the release thread's; reserved kMaxBatch
  std::unique_ptr<DelayLine<std::uint32_t>> line_;
  std::unique_ptr<SlotPool> pool_;
  DirectionStats stats_;  // release_error and write_errors: under wmu_
  RawWriterLock lock_;    // under mu_
  bool has_last_ = false;
  bool has_seq_ = false;  // last_seq_ holds a received sample's seq
  double last_t_key_ = 0.0, last_t_exp_ = 0.0;  // last_*: the locked stream's last sample
  std::uint64_t last_seq_ = 0;
  std::uint64_t slot_overflow_ = 0;   // samples dropped with no free slot (under mu_)
  std::uint32_t delayed_readers_ = 0;  // poll_matches() only
  std::optional<dds::Reader<Msg>> reader_;  // declared last: destroyed (listener removed) first
};

}  // namespace teleop::shaper
