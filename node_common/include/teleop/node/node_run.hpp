#pragma once
// run_node<Traits>(argc, argv): the whole life of master_node / slave_node.
//  1. Command line and config (node_options.hpp); OUT/config.yaml, OUT/node.log.
//  2. Experiment clock from --start-at-ns; DDS participant, the raw output writer, the delayed
//     input reader (a listener validates each sample and queues it in a preallocated Inbox),
//     the arm (SimulatedArm or DdsArmDriver). Waits (bounded) for the channel_shaper and the arm
//     driver to match, so the first samples are not lost.
//  3. The control loop on a FixedRateLoop at run.rate_hz from the common start, run.duration_s
//     long: per tick k (t = k dt) take the samples that arrived by t, Core::tick(k) (the
//     simulator's per-step computation of this side), hand the output (stamped CLOCK_REALTIME,
//     t_exp = t) to the publisher thread (dds_write_ts there), queue a decimated telemetry row for
//     the writer thread. No file I/O, no lock, no DDS call, no heap allocation (operator new and
//     malloc counted) inside the loop.
//     The input stream's status (StreamWatch, issue 6 §2): an END_OF_STREAM marker from the
//     channel writer is queued like a sample and, drained at its arrival, makes the loop call
//     core.set_input_stream(t, kEnded, ...); the loss of the channel writer (an atomic set by the
//     listener) -> kChannelLost at once; the first sample after either -> kLive. A sample queued
//     after refused ones (Arrival::after_refusal) is announced to the core first (after_refusal).
//     --join: a restart into the running experiment, from tick ceil(now / dt).
//  4. Stops at the end, on SIGINT/SIGTERM or on divergence; writes its END_OF_STREAM marker
//     (flushed: acknowledged or 0.5 s), deletes the DDS entities; writes OUT/summary.json (side
//     report keys + timing, messages, start, stream and safety sections).
// Traits (LinkTraits<Side, Out, In>, link_traits.hpp, one per side and pair of wire types) supply:
//   kName, kSide, kTelemetry, kOutSuffix, kInSuffix, Core, OutMsg, InMsg, out_desc(), in_desc(),
//   make_sim_arm(cfg), in_width(n), in_names(n), unpack(msg, n, arrival_rt, limits, values, detail)
//   -> SampleFault, in_bounds(cfg) -> StreamBounds (what is plausible on the input,
//   plausibility.hpp), offer(core, arrival, n), fill(out_msg, k, t, stamp, core, n),
//   status(row) -> std::string, after_refusal(core) (the next sample follows refused ones),
//   reference_fades(core), last_fade_t(core) (samples taken with their step faded in, for the log),
//   kEndedReason (the input stream's end, for the log and the core), kJoinStart (what the side
//   does at a --join, for the log).
// n is the arm model's joint count (experiment_joints): every buffer is sized by it at start.
// run_node<Side> picks them from controller.type after the config is loaded (Side::with_traits:
// master_node/master_traits.hpp, slave_node/slave_traits.hpp).
#include <sched.h>
#include <sys/prctl.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "teleop/config/config_loader.hpp"
#include "teleop/dds/error.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/reader.hpp"
#include "teleop/dds/topic.hpp"
#include "teleop/dds/writer.hpp"
#include "teleop/node/dds_arm_driver.hpp"
#include "teleop/node/node_options.hpp"
#include "teleop/node/node_qos.hpp"
#include "teleop/node/publisher.hpp"
#include "teleop/node/secure_participant.hpp"
#include "teleop/node/stream_watch.hpp"
#include "teleop/node/topics.hpp"
#include "teleop/node/udp_buffers.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/system/safety_supervisor.hpp"
#include "teleop/runtime/alloc_counter.hpp"
#include "teleop/runtime/cpu_usage.hpp"
#include "teleop/runtime/experiment_clock.hpp"
#include "teleop/runtime/fixed_rate_loop.hpp"
#include "teleop/runtime/inbox.hpp"
#include "teleop/runtime/sample_gate.hpp"
#include "teleop/runtime/spsc_ring.hpp"
#include "teleop/runtime/stop_signal.hpp"
#include "teleop/runtime/telemetry_sink.hpp"

namespace teleop::node {

/// A start time further in the past than this is refused (the loop would have to catch up).
constexpr double kMaxLateStartS = 2.0;

template <class Tr>
class NodeRun {
 public:
  NodeRun(const NodeOptions& opt, const ExperimentConfig& cfg)
      : opt_(opt), cfg_(cfg), n_(wire_joints(cfg)), rx_values_(Tr::in_width(n_), 0.0), in_names_(Tr::in_names(n_)),
        inbox_(16384, Tr::in_width(n_)) {}
  ~NodeRun() { close_dds(); }

  int run() {
    namespace fs = std::filesystem;
    const auto wall0 = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(opt_.out_dir, ec);
    if (ec) {
      std::fprintf(stderr, "%s: cannot create --out folder %s: %s\n", Tr::kName, opt_.out_dir.c_str(),
                   ec.message().c_str());
      return kExitRuntime;
    }
    out_ = fs::path(opt_.out_dir);
    log_ = make_node_logger(Tr::kSide, (out_ / "node.log").string(), opt_.log_level);
    try {
      const int rc = run_logged();
      write_summary(std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
      return rc;
    } catch (const std::invalid_argument& e) {
      log_->error("{}", e.what());
      return kExitUsage;
    } catch (const dds::DdsError& e) {
      log_->error("DDS error: {}", e.what());
      return kExitPeer;
    } catch (const std::exception& e) {
      log_->error("error: {}", e.what());
      return kExitRuntime;
    }
  }

 private:
  int run_logged() {
    std::ofstream(out_ / "config.yaml") << to_yaml(cfg_);
    runtime::install_stop_handlers();
    use_dds_config(opt_.dds_config);
    runtime::check_start_ahead(opt_.start_at_ns);
    clock_.emplace(opt_.start_at_ns);
    const double t_now = clock_->now();
    if (t_now > kMaxLateStartS && !opt_.join)
      throw std::invalid_argument("--start-at-ns lies " + std::to_string(t_now) + " s in the past (limit " +
                                  std::to_string(kMaxLateStartS) +
                                  " s): give a start time in the future, or --join to join a running experiment");
    limits_.start_realtime_ns = opt_.start_at_ns;
    limits_.future_tolerance_ns = static_cast<std::int64_t>(std::llround(opt_.future_tolerance_ms * 1e6));
    dt_ = 1.0 / cfg_.run.rate_hz;
    steps_ = static_cast<std::uint64_t>(std::llround(cfg_.run.duration_s * cfg_.run.rate_hz));
    decimation_ = std::max<std::uint64_t>(1, std::llround(cfg_.run.rate_hz / cfg_.run.telemetry_rate_hz));

    open_dds();
    log_udp_buffers();
    log_->info("{} s at {} Hz ({} ticks) from the start in {:.3f} s; arm {}; domain {}; out {} -> in {}",
               cfg_.run.duration_s, cfg_.run.rate_hz, steps_, -t_now, opt_.arm, cfg_.dds.domain,
               writer_->topic_name(), reader_->topic_name());
    // The telemetry ring (4096 capacity-sized rows, ~20 MB written at construction) is set up before
    // the wait, not after it: done after, it made the first tick late by up to 0.5 s under load.
    sink_.emplace((out_ / "telemetry.csv").string(), Tr::kTelemetry, experiment_joints(cfg_), arm_model(cfg_.arm).base_params(), 4096,
                  [this](const TelemetryRecord* r) { on_status(r); });
    if (!wait_for_peers()) return kExitPeer;  // no external arm driver
    wait_for_start();
    if (opt_.join) {
      first_k_ = static_cast<std::uint64_t>(std::max(0.0, std::ceil(clock_->now() / dt_)));
      if (first_k_ >= steps_)
        throw std::invalid_argument("--join: the experiment started at --start-at-ns is over (t = " +
                                    std::to_string(clock_->now()) + " s, duration " +
                                    std::to_string(cfg_.run.duration_s) + " s)");
      core_->join();  // no start-position check: the side starts from the arm's measured position
      log_->info("joining the running experiment at tick {} (t = {:.3f} s): {}", first_k_,
                 static_cast<double>(first_k_) * dt_, Tr::kJoinStart);
    }
    if (runtime::stop_requested()) {
      stopped_by_ = runtime::stop_signal_name();
      log_->warn("stopped by {} before the start", stopped_by_);
      sink_->stop();  // telemetry.csv: the header only
      close_dds();
      return kExitOk;
    }
    control_loop();
    sink_->stop();
    log_safety_transitions();  // what the telemetry thread had not logged yet
    log_reference_fades();
    close_dds();  // peers see us leave at once; the listener stops counting here
    if (core_->diverged()) {
      log_->error("DIVERGED: {}", core_->divergence());
      return kExitFault;
    }
    if (core_->faulted()) {  // a safe stop: the arm was held with damping from the fault on
      log_->error("SAFE STOP: {}", core_->fault());
      return kExitFault;
    }
    log_->info("done ({}): {} ticks, overruns {}, late wake-ups {}, stalls > 10 ms {}, loop allocations {} "
               "(operator new) / {} (malloc)",
               stopped_by_, ticks_done_, timing_["overruns"].template get<std::uint64_t>(),
               timing_["late_wakeups"].template get<std::uint64_t>(),
               timing_["stalls_over_10ms"].template get<std::uint64_t>(), loop_allocations_, loop_mallocs_);
    return kExitOk;
  }

  void open_dds() {
    participant_.emplace(open_participant(cfg_, Tr::kSide));
    out_topic_.emplace(*participant_, topic_name(cfg_.dds.topic_prefix, Tr::kOutSuffix), Tr::out_desc());
    in_topic_.emplace(*participant_, topic_name(cfg_.dds.topic_prefix, Tr::kInSuffix), Tr::in_desc());
    writer_.emplace(*participant_, *out_topic_, raw_writer_qos());
    publisher_.emplace(*writer_);
    if (opt_.external_arm()) {
      ext_arm_ = std::make_unique<DdsArmDriver>(*participant_, cfg_, Tr::kSide, *clock_, limits_,
                                                [this](const std::string& line) { log_->warn("{}", line); });
      arm_ = ext_arm_.get();
    } else {
      sim_arm_ = Tr::make_sim_arm(cfg_);
      arm_ = sim_arm_.get();
    }
    core_.emplace(cfg_, *arm_, sim_arm_.get());
    gate_.emplace(inbox_, Tr::in_bounds(cfg_), *clock_, topic_name(cfg_.dds.topic_prefix, Tr::kInSuffix), in_names_.data(),
                  [this](const std::string& line) { log_->warn("{}", line); });
    reader_.emplace(
        *participant_, *in_topic_, delayed_reader_qos(),
        [this](const typename Tr::InMsg& m, const dds_sample_info_t& si) { on_sample(m, si); },
        [this](const dds::WriterStatus& st) { on_channel_writer(st); });
  }

  // Cyclone's UDP sockets exist now: what their kernel receive buffers hold of this node's input
  // (the delayed stream, and the arm state with an external driver) at run.rate_hz.
  void log_udp_buffers() {
    bool warn = false;
    const double per_s = cfg_.run.rate_hz * (opt_.external_arm() ? 2.0 : 1.0);
    const std::string line = udp_buffer_line(udp_receive_buffers(), per_s, warn);
    log_->log(warn ? spdlog::level::warn : spdlog::level::info, "{}", line);
  }

  // Cyclone thread: a writer of the delayed topic matched or was lost (after its last sample).
  // The lost writer the wire checks locked leaves the lock (the channel's loss), so a restarted
  // (or rediscovered) channel_shaper, whose writer has a new handle, is accepted.
  void on_channel_writer(const dds::WriterStatus& st) { stream_.on_writer(st, clock_->now(), gate_->writer_lock()); }

  // Cyclone's receive thread: validate (per sample, then the stream's writer, box, seq and jump
  // checks: runtime/sample_gate.hpp), stamp the arrival, queue. No lock, no allocation.
  void on_sample(const typename Tr::InMsg& m, const dds_sample_info_t& si) {
    const std::int64_t now_rt = runtime::stamp_ns();
    runtime::Arrival a;
    if (m.flags & teleop_msgs_FLAG_END_OF_STREAM) {  // in-band end marker: no values, in order
      if (!stream_.end_from_channel(si.publication_handle, gate_->writer_lock())) return;
      gate_->end_of_stream();  // a restarted sender's E^in (tdpa) counts from 0 again
      a.flags = m.flags;
      a.t_exp = m.t_exp;
      a.t_send = clock_->t_of_realtime(m.source_stamp_ns);
      a.t_arrival = clock_->now();
      a.seq = m.seq;
      inbox_.accept_marker(a);
      return;
    }
    runtime::FaultDetail d;
    const runtime::SampleFault fault = Tr::unpack(m, n_, now_rt, limits_, rx_values_.data(), d);
    a.t_exp = m.t_exp;
    a.t_send = clock_->t_of_realtime(m.source_stamp_ns);
    a.t_arrival = clock_->now();
    a.seq = m.seq;
    a.width = static_cast<std::uint32_t>(rx_values_.size());
    a.values = rx_values_.data();
    gate_->receive(fault, si.publication_handle, a, d);
  }

  void close_dds() {
    if (publisher_) {
      publisher_->stop();  // writes what the loop queued
      sent_ = publisher_->sent();
      end_markers_ = publisher_->markers();
      send_errors_ = publisher_->send_errors();
      publish_overflow_ = publisher_->overflow();
      publisher_.reset();
      send_end_of_stream();
    }
    if (ext_arm_) {
      ext_arm_->stop();
      ext_arm_stats_ = ext_arm_->stats_json();
    }
    if (reader_ && clock_) closed_t_ = clock_->now();
    reader_.reset();  // removes the listener first
    if (gate_) {
      writer_locks_ = gate_->writer_lock().locks();
      writer_releases_ = gate_->writer_lock().releases();
      seq_reanchors_ = gate_->seq_reanchors();
      monotone_reanchors_ = gate_->monotone_reanchors();
    }
    gate_.reset();  // its drop log sums up a burst still going
    ext_arm_.reset();
    writer_.reset();
    in_topic_.reset();
    out_topic_.reset();
    participant_.reset();
  }

  /// A latched fault ends this node's output stream where it happens: its arm is in the fault's
  /// hold for the rest of the run, and what it would send from here (the held q_m, a frozen
  /// estimate) is nothing its peer should follow. END_OF_STREAM goes in-band behind the fault
  /// tick's sample (the publisher's ring keeps the order), so the peer takes it as it takes a
  /// node's exit: the slave holds where its arm is, the master keeps the last estimate.
  void end_stream_at_fault(typename Tr::OutMsg& m, std::uint64_t k, double t) {
    ended_at_fault_ = true;
    ended_at_fault_t_ = t;
    m = typename Tr::OutMsg{};
    m.seq = k + 1;  // the fault tick's sample's seq + 1, as after the last tick
    m.source_stamp_ns = runtime::stamp_ns();
    m.t_exp = t;
    m.flags = teleop_msgs_FLAG_END_OF_STREAM;
    publisher_->publish(m);
  }

  /// The last message of this node's stream (issue 6 §2): END_OF_STREAM after the last tick's
  /// sample, flushed (acknowledged by the channel, at most 0.5 s) before the writer is deleted.
  /// After a fault it went in-band already (end_stream_at_fault): only the flush is left.
  void send_end_of_stream() {
    if (!writer_ || ticks_done_ == 0) return;
    if (ended_at_fault_ && end_markers_ > 0) {
      end_sent_ = true;
      const dds_return_t acked = writer_->wait_for_acks(std::chrono::milliseconds(500));
      if (log_)
        log_->warn("the fault at t={:.3f} s ended the stream on {}: end-of-stream marker sent in-band{}", ended_at_fault_t_,
                   writer_->topic_name(), acked == DDS_RETCODE_OK ? ", acknowledged" : ", not acknowledged within 0.5 s");
      return;
    }  // else not written in-band (the ring was full, or a write error): written here
    typename Tr::OutMsg m{};
    m.seq = first_k_ + ticks_done_;  // the last sample's seq + 1
    m.source_stamp_ns = runtime::stamp_ns();
    m.t_exp = static_cast<double>(first_k_ + ticks_done_ - 1) * dt_;
    m.flags = teleop_msgs_FLAG_END_OF_STREAM;
    const dds_return_t w = writer_->write(m, m.source_stamp_ns);
    const dds_return_t acked = w == DDS_RETCODE_OK ? writer_->wait_for_acks(std::chrono::milliseconds(500)) : w;
    end_sent_ = w == DDS_RETCODE_OK;
    if (log_) {
      if (acked == DDS_RETCODE_OK) log_->info("end-of-stream marker sent on {} (seq {}), acknowledged", writer_->topic_name(), m.seq);
      else log_->warn("end-of-stream marker on {} (seq {}): {}", writer_->topic_name(), m.seq,
                      w == DDS_RETCODE_OK ? "not acknowledged within 0.5 s" : dds_strretcode(w));
    }
  }

  /// Waits until the shaper (both topics) and the arm driver matched. The channel: until the
  /// start, however far ahead it lies (it may join later: what is sent before is lost and shows
  /// in the counts); when joining a running experiment, at most --match-timeout. The external
  /// arm, which the loop cannot run without: at most --match-timeout from now.
  bool wait_for_peers() {
    const std::int64_t t0 = runtime::monotonic_ns();
    const std::int64_t start_mono = clock_->start_monotonic_ns() - 20'000'000;
    const std::int64_t hard = t0 + static_cast<std::int64_t>(opt_.match_timeout_s * 1e9);
    bool peers = false, arm_ok = false;
    for (;;) {
      peers = writer_->matched_count() > 0 && reader_->matched_count() > 0;
      arm_ok = !ext_arm_ || ext_arm_->ready();
      if ((peers && arm_ok) || runtime::stop_requested()) break;
      const std::int64_t now = runtime::monotonic_ns();
      if (now >= hard && (!arm_ok || opt_.join)) break;  // joining: the experiment runs, wait for the peers
      if (now >= start_mono && arm_ok && !opt_.join) break;
      if (ext_arm_) ext_arm_->drain_arrived();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    match_wait_s_ = 1e-9 * static_cast<double>(runtime::monotonic_ns() - t0);
    matched_before_start_ = peers && clock_->now() < 0.0;
    if (!peers)
      log_->warn("channel not matched before the start ({} matched reader(s) on {}, {} matched writer(s) on {}): "
                 "is channel_shaper running on domain {}? Samples sent before it joins are lost",
                 writer_->matched_count(), writer_->topic_name(), reader_->matched_count(), reader_->topic_name(),
                 cfg_.dds.domain);
    else
      log_->info("channel matched after {:.3f} s, {:.3f} s before the start", match_wait_s_, -clock_->now());
    if (ext_arm_ && !arm_ok && !runtime::stop_requested()) {
      log_->error("no external arm driver within {} s: expected ArmStateMsg on {} and a reader of {} "
                  "(start fake_arm_driver --side {} or a real driver)",
                  opt_.match_timeout_s, ext_arm_->state_topic(), ext_arm_->command_topic(), Tr::kSide);
      return false;
    }
    return true;
  }

  /// With an external arm, sleeps to 20 ms before the start in 2 ms steps, taking the driver's
  /// states as they arrive (DdsArmDriver::drain_arrived: a driver may stream them before the start).
  /// The loop's own wait does the rest.
  void wait_for_start() {
    if (!ext_arm_ || opt_.join) return;
    while (!runtime::stop_requested() && clock_->now() < -0.020) {
      ext_arm_->drain_arrived();
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }

  void prepare_loop_thread() {
    prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0);  // wake within ~1 us of the deadline, not 50 us later
    if (opt_.rt_priority > 0) {
      sched_param sp{};
      sp.sched_priority = opt_.rt_priority;
      const bool loop_ok = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
      const int err = errno;
      const bool pub_ok = publisher_->set_realtime(opt_.rt_priority) && (!ext_arm_ || ext_arm_->set_realtime(opt_.rt_priority));
      if (!loop_ok || !pub_ok)
        log_->warn("SCHED_FIFO priority {} not granted to the {} ({}); running with normal priority", opt_.rt_priority,
                   loop_ok ? "publisher thread" : "control loop", std::strerror(loop_ok ? EPERM : err));
      else
        log_->info("control loop and publisher thread run SCHED_FIFO priority {}", opt_.rt_priority);
    }
  }

  void control_loop() {
    prepare_loop_thread();
    runtime::FixedRateLoop loop(clock_->start_monotonic_ns(), cfg_.run.rate_hz,
                                runtime::MissedTickPolicy::kRunBackToBack, &runtime::stop_flag(), first_k_);
    runtime::CpuSample cpu0 = runtime::cpu_sample();  // retaken at tick 0: the run, not the wait before it
    runtime::alloc::reset();
    runtime::alloc::arm();  // from here to the end of the loop every operator new is counted
    double t = 0.0;
    auto offer = [this, &t](const runtime::Arrival& a) {
      if (a.flags & teleop_msgs_FLAG_END_OF_STREAM) {
        stream_to(t, InputStream::kEnded, Tr::kEndedReason);
        return;
      }
      if (stream_.state() != InputStream::kLive) stream_to(t, InputStream::kLive, "live samples resumed");
      if (a.after_refusal) Tr::after_refusal(*core_);  // the wire checks refused samples before this one
      Tr::offer(*core_, a, n_);
    };
    typename Tr::OutMsg out;
    runtime::LoopTick tk;
    const std::uint64_t ticks_planned = steps_ - first_k_;
    while (ticks_done_ < ticks_planned && loop.wait_next(tk)) {
      if (tk.k == first_k_) {
        first_tick_rt_ = runtime::stamp_ns();
        cpu0 = runtime::cpu_sample();
      }
      t = static_cast<double>(tk.k) * dt_;
      if (ext_arm_) ext_arm_->begin_tick(tk.k, t);
      inbox_.drain_until(t, offer);
      if (stream_.take_lost()) stream_to(t, InputStream::kChannelLost, "channel_shaper gone");
      const TelemetryRecord& rec = core_->tick(tk.k);
      if (core_->transitions() != safety_seen_) {  // the telemetry thread logs it (no I/O here)
        safety_seen_ = core_->transitions();
        if (!safety_log_.try_push(core_->last_transition())) ++safety_log_overflow_;
      }
      if (core_->has_out() && !ended_at_fault_) {  // nothing until the arm gave a state that passed
        const std::int64_t stamp = runtime::stamp_ns();
        Tr::fill(out, tk.k, t, stamp, *core_, n_);
        publisher_->publish(out);
      }
      if (core_->faulted() && !ended_at_fault_) end_stream_at_fault(out, tk.k, t);
      ++ticks_done_;
      const bool diverged = core_->diverged();
      if (tk.k % decimation_ == 0 || diverged) sink_->push(rec);
      loop.end_tick();
      status_overruns_.store(loop.overruns(), std::memory_order_relaxed);
      status_late_.store(loop.late_wakeups(), std::memory_order_relaxed);
      status_stalls_.store(loop.stats().stalls(), std::memory_order_relaxed);
      if (const std::uint64_t f = Tr::reference_fades(*core_); f != fades_seen_) {  // the telemetry thread logs it
        fades_seen_ = f;
        status_fade_t_.store(Tr::last_fade_t(*core_), std::memory_order_relaxed);
        status_fades_.store(f, std::memory_order_release);
      }
      if (diverged) break;
    }
    runtime::alloc::disarm();
    loop_allocations_ = runtime::alloc::count();
    loop_mallocs_ = runtime::alloc::malloc_count();
    loop_end_rt_ = runtime::stamp_ns();
    const runtime::CpuUse cpu = runtime::cpu_use(cpu0, runtime::cpu_sample());
    stopped_by_ = core_->diverged()               ? "diverged"
                  : ticks_done_ >= ticks_planned  ? "completed"
                  : runtime::stop_requested()     ? runtime::stop_signal_name()
                                                  : "stopped";
    timing_ = loop.timing_json();
    timing_["cpu_percent"] = cpu.process_percent;
    timing_["loop_thread_cpu_percent"] = cpu.thread_percent;
    timing_["cpu"] = cpu.to_json();
    timing_["loop_heap_allocations"] = loop_allocations_;
    timing_["alloc_counter_active"] = runtime::alloc::counter_active();
    timing_["loop_malloc_calls"] = loop_mallocs_;
    timing_["malloc_counter_active"] = runtime::alloc::malloc_counter_active();
  }

  // Loop thread: a change of the input stream's status, to the core and the transition table.
  void stream_to(double t, InputStream s, const char* reason) {
    if (stream_.transition(t, s, reason)) core_->set_input_stream(t, s, reason);
  }

  // Telemetry thread (and once after the loop): the core's safety transitions queued by the loop.
  // summary.json has all of them; the log shows the last one of each tick that had any.
  void log_safety_transitions() {
    while (const SafetyTransition* x = safety_log_.front()) {
      const bool worse = x->to != SafetyState::kNormal;
      log_->log(worse ? spdlog::level::warn : spdlog::level::info, "safety: t={:.3f} s {} -> {}: {}", x->t,
                to_string(x->from), to_string(x->to), x->reason.data());
      safety_log_.pop();
    }
  }

  // Telemetry thread (and once after the loop): received samples the core took with their step
  // faded in since the last line (the slave's ReferenceStepFade), the count and the last one's time.
  void log_reference_fades() {
    const std::uint64_t f = status_fades_.load(std::memory_order_acquire);
    if (f == fades_logged_) return;
    log_->warn("{} received sample(s) taken with the step faded in over safety.ramp_s ({} in all, the last at t={:.3f} s): "
               "after refused samples or a hole in the stream (summary.json safety.reference_fades)",
               f - fades_logged_, f, status_fade_t_.load(std::memory_order_relaxed));
    fades_logged_ = f;
  }

  // Telemetry writer thread, about once a second: OUT/status.txt and rate-limited warnings.
  void on_status(const TelemetryRecord* r) {
    stream_.log_new(*log_);
    log_safety_transitions();
    log_reference_fades();
    std::string text = r ? Tr::status(*r) : std::string("t=nan");
    char b[160];
    std::snprintf(b, sizeof b, " overruns=%llu late=%llu stalls=%llu invalid=%llu\n",
                  static_cast<unsigned long long>(status_overruns_.load(std::memory_order_relaxed)),
                  static_cast<unsigned long long>(status_late_.load(std::memory_order_relaxed)),
                  static_cast<unsigned long long>(status_stalls_.load(std::memory_order_relaxed)),
                  static_cast<unsigned long long>(inbox_.invalid_total()));
    text += b;
    runtime::write_file_atomically((out_ / "status.txt").string(), text);  // drops: gate_'s DropLog
  }

  nlohmann::json messages_json() const {
    const auto& rx = core_->receiver();
    return {{"topic_out", topic_name(cfg_.dds.topic_prefix, Tr::kOutSuffix)},
            {"topic_in", topic_name(cfg_.dds.topic_prefix, Tr::kInSuffix)},
            {"sent", sent_},
            {"send_errors", send_errors_},
            {"publish_overflow", publish_overflow_},
            {"arrived", inbox_.received() + inbox_.overflow() + inbox_.invalid_total()},  // samples, not markers
            {"received", inbox_.received()},
            {"accepted", rx.accepted()},
            {"dropped_stale", rx.dropped_stale()},
            {"dropped_duplicate", rx.dropped_duplicate()},
            {"dropped_invalid", inbox_.invalid_total()},
            {"invalid_by_kind", runtime::invalid_by_kind(inbox_.invalid_counts())},
            {"writer_lock", {{"locks", writer_locks_}, {"releases", writer_releases_}}},
            {"seq_reanchors", seq_reanchors_},
            {"monotone_reanchors", monotone_reanchors_},
            {"inbox_overflow", inbox_.overflow()},
            {"pending_at_end", inbox_.pending()}};
  }

  void write_summary(double process_wall_s) {
    if (!core_) return;  // failed before the loop existed: nothing to report
    nlohmann::json j = {{"side", Tr::kSide}, {"name", cfg_.run.name}, {"config", cfg_.source_file}, {"arm", opt_.arm}};
    j.update(core_->report_json());
    const Environment env(cfg_.environment);  // the true [B, K, C] (4.2), as the simulator reports it
    j["theta_ext_true"] = {env.theta()(0), env.theta()(1), env.theta()(2)};
    stream_.log_new(*log_);
    const double t_end = static_cast<double>(first_k_ + ticks_done_) * dt_;
    const double loop_wall = first_tick_rt_ ? 1e-9 * static_cast<double>(loop_end_rt_ - first_tick_rt_) + dt_ : 0.0;
    j["duration_s"] = cfg_.run.duration_s;
    j["rate_hz"] = cfg_.run.rate_hz;
    j["seed"] = cfg_.run.seed;
    j["window_s"] = cfg_.run.window_s;
    j["t_end_s"] = t_end;
    j["steps"] = ticks_done_;
    j["steps_planned"] = steps_ - first_k_;
    j["joined_at_s"] = opt_.join ? nlohmann::json(static_cast<double>(first_k_) * dt_) : nlohmann::json(nullptr);
    j["diverged"] = core_->diverged();
    if (core_->diverged()) j["divergence"] = core_->divergence();
    j["stopped_by"] = stopped_by_;
    j["wall_s"] = loop_wall;  // first tick to the end of the last tick
    j["realtime_factor"] = loop_wall > 0.0 ? nlohmann::json(t_end / loop_wall) : nlohmann::json(nullptr);
    j["process_wall_s"] = process_wall_s;
    j["timing"] = timing_;
    j["messages"] = messages_json();
    j["stream"] = stream_.to_json();
    j["stream"]["end_markers_received"] = inbox_.markers();
    j["stream"]["end_marker_sent"] = end_sent_;
    j["stream"]["ended_at_fault_s"] = ended_at_fault_ ? nlohmann::json(ended_at_fault_t_) : nlohmann::json(nullptr);
    j["safety"] = core_->safety_json();
    j["start"] = {{"start_at_ns", opt_.start_at_ns},
                  {"first_tick_realtime_ns", first_tick_rt_},
                  {"start_error_us", first_tick_rt_ ? nlohmann::json(1e-3 * static_cast<double>(first_tick_rt_ - opt_.start_at_ns) -
                                                                     1e6 * static_cast<double>(first_k_) * dt_)
                                                    : nlohmann::json(nullptr)},
                  {"matched_before_start", matched_before_start_},
                  {"match_wait_s", match_wait_s_},
                  {"clock_offset_ns", clock_ ? clock_->offset_ns() : 0},
                  {"reader_closed_t_s", json_number(closed_t_)}};  // arrivals are counted until then
    j["telemetry"] = {{"rows", sink_ ? sink_->written() : 0},
                      {"dropped", sink_ ? sink_->dropped() : 0},
                      {"decimation", decimation_}};
    if (ext_arm_stats_.is_object()) j["arm_link"] = ext_arm_stats_;
    std::ofstream f(out_ / "summary.json");
    f << j.dump(2) << "\n";
    if (!f) log_->error("cannot write {}", (out_ / "summary.json").string());
  }

  const NodeOptions& opt_;
  const ExperimentConfig cfg_;
  std::filesystem::path out_;
  std::shared_ptr<spdlog::logger> log_;
  std::optional<runtime::ExperimentClock> clock_;
  runtime::SampleLimits limits_;
  const int n_;                   // the arm model's joints: the wire's n_joints
  std::vector<double> rx_values_;  // the listener's unpack buffer (in_width(n_) values)
  const ValueNames in_names_;      // the input's value names, for gate_'s drop log
  runtime::Inbox inbox_;  // outlives the reader whose listener fills it
  std::optional<runtime::SampleGate> gate_;  // the listener's checks; also outlives the reader
  double dt_ = 0.0;
  std::uint64_t steps_ = 0, decimation_ = 1, ticks_done_ = 0, sent_ = 0, send_errors_ = 0, publish_overflow_ = 0;
  std::uint64_t first_k_ = 0;  // > 0 with --join
  std::uint64_t safety_seen_ = 0, safety_log_overflow_ = 0;  // loop thread
  runtime::SpscRing<SafetyTransition> safety_log_{64};       // loop -> telemetry thread
  bool end_sent_ = false;
  bool ended_at_fault_ = false;  // a latched fault ended the output stream (end_stream_at_fault)
  double ended_at_fault_t_ = 0.0;
  std::uint64_t end_markers_ = 0;
  StreamWatch stream_;
  std::uint64_t loop_allocations_ = 0, loop_mallocs_ = 0;
  std::int64_t first_tick_rt_ = 0, loop_end_rt_ = 0;
  double match_wait_s_ = 0.0, closed_t_ = TelemetryRecord::kNaN;
  bool matched_before_start_ = false;
  std::string stopped_by_ = "not_started";
  nlohmann::json timing_ = nlohmann::json::object(), ext_arm_stats_;
  std::atomic<std::uint64_t> status_overruns_{0}, status_late_{0}, status_stalls_{0};
  std::uint64_t fades_seen_ = 0;                 // loop only: Tr::reference_fades at the last change
  std::atomic<std::uint64_t> status_fades_{0};   // published after status_fade_t_
  std::atomic<double> status_fade_t_{0.0};
  std::uint64_t fades_logged_ = 0;               // telemetry thread (then the main thread, after it stopped)
  // of gate_, kept when it closes
  std::uint64_t writer_locks_ = 0, writer_releases_ = 0, seq_reanchors_ = 0, monotone_reanchors_ = 0;
  std::unique_ptr<SimulatedArm> sim_arm_;
  ArmDriver* arm_ = nullptr;
  std::optional<typename Tr::Core> core_;
  std::optional<runtime::TelemetrySink> sink_;
  // DDS entities, parent first; close_dds() deletes them children first.
  std::optional<dds::Participant> participant_;
  std::optional<dds::Topic<typename Tr::OutMsg>> out_topic_;
  std::optional<dds::Topic<typename Tr::InMsg>> in_topic_;
  std::optional<dds::Writer<typename Tr::OutMsg>> writer_;
  std::optional<Publisher<typename Tr::OutMsg>> publisher_;  // its thread writes with writer_
  std::unique_ptr<DdsArmDriver> ext_arm_;
  std::optional<dds::Reader<typename Tr::InMsg>> reader_;
};

/// main() of a node: Side's NodeRun with the wire types of the configured controller.type.
template <class Side>
int run_node(int argc, char** argv) {
  NodeOptions opt;
  if (const int rc = parse_node_options(Side::kName, argc, argv, opt); rc >= 0) return rc;
  ExperimentConfig cfg;
  try {
    cfg = load_node_config(opt);
    check_security_identity(cfg, Side::kSide);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "%s: config error: %s\n", Side::kName, e.what());
    return kExitUsage;
  }
  if (opt.check_config) {  // --check-config: the config loads and passes every check; nothing runs
    std::printf("%s: config ok: %s\n", Side::kName, opt.config_path.c_str());
    return kExitOk;
  }
  return Side::with_traits(cfg.controller.type, [&](auto traits) { return NodeRun<decltype(traits)>(opt, cfg).run(); });
}

}  // namespace teleop::node
