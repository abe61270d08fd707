// The RAII layer over Cyclone DDS, in a hermetic in-process domain (lo only, no multicast,
// ParticipantIndex none: other test processes cannot see it; notes section 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "teleop/dds/dds.hpp"
#include "teleop_msgs.h"
#include "test_types.h"

namespace tdds = teleop::dds;
using namespace std::chrono_literals;

namespace {

constexpr dds_domainid_t kDomain = TEST_DDS_DOMAIN;

class DdsLayer : public ::testing::Test {
 protected:
  tdds::Domain domain_{kDomain, tdds::hermetic_config_xml()};
  tdds::Participant pp_{kDomain};
};

teleop_msgs_MasterState make_state(std::uint64_t seq) {
  teleop_msgs_MasterState m{};
  m.seq = seq;
  m.source_stamp_ns = 1'000'000'000LL + static_cast<std::int64_t>(seq);
  m.t_exp = 0.001 * static_cast<double>(seq);
  m.n_joints = 2;
  m.q[0] = 0.5 + static_cast<double>(seq);
  m.q[1] = -0.25;
  return m;
}

template <class Pred>
bool eventually(Pred&& p, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (p()) return true;
    std::this_thread::sleep_for(1ms);
  }
  return p();
}

tdds::Qos reliable_all() {
  tdds::Qos q;
  q.reliable().keep_all();
  return q;
}

}  // namespace

TEST_F(DdsLayer, WriteTakeRoundTripPreservesSourceStampAndFields) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/round_trip", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic);
  tdds::Reader<teleop_msgs_MasterState> r(pp_, topic, reliable_all());
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  ASSERT_TRUE(r.wait_for_match(1, 5s));

  const std::int64_t stamp = 5'000'000'123LL;  // far from "now": must come back exactly
  teleop_msgs_MasterState in = make_state(7);
  ASSERT_EQ(w.write(in, stamp), DDS_RETCODE_OK);

  teleop_msgs_MasterState out{};
  dds_sample_info_t info{};
  ASSERT_TRUE(eventually([&] { return r.take_one(out, &info); }));
  EXPECT_EQ(info.source_timestamp, stamp);
  EXPECT_TRUE(info.valid_data);
  EXPECT_EQ(out.seq, in.seq);
  EXPECT_EQ(out.n_joints, 2u);
  EXPECT_EQ(out.q[0], in.q[0]);
  EXPECT_EQ(out.q[1], in.q[1]);
  EXPECT_EQ(out.t_exp, in.t_exp);
  EXPECT_FALSE(r.take_one(out));  // exactly one sample was written
}

TEST_F(DdsLayer, TakeAllRespectsCapacityAndKeepsOrder) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/take_all", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic, tdds::Qos().reliable().keep_all());
  tdds::Reader<teleop_msgs_MasterState> r(pp_, topic, reliable_all());
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  constexpr std::size_t kN = 50;  // more than one internal chunk of 32
  for (std::size_t i = 0; i < kN; ++i) ASSERT_EQ(w.write(make_state(i), 1000 + static_cast<std::int64_t>(i)), DDS_RETCODE_OK);

  std::vector<teleop_msgs_MasterState> buf(kN + 5);
  std::vector<dds_sample_info_t> infos(kN + 5);
  std::vector<std::uint64_t> seqs;
  ASSERT_TRUE(eventually([&] {
    const std::size_t n = r.take_all(buf.data(), 7, infos.data());
    EXPECT_LE(n, 7u);
    for (std::size_t i = 0; i < n; ++i) {
      seqs.push_back(buf[i].seq);
      EXPECT_EQ(infos[i].source_timestamp, 1000 + static_cast<std::int64_t>(buf[i].seq));
    }
    return seqs.size() >= kN;
  }));
  ASSERT_EQ(seqs.size(), kN);
  for (std::size_t i = 0; i < kN; ++i) EXPECT_EQ(seqs[i], i);
  EXPECT_EQ(r.take_all(buf.data(), buf.size()), 0u);
}

TEST_F(DdsLayer, ListenerDeliversEverySampleInOrderAndStopsAfterDestruction) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/listener", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic, tdds::Qos().reliable().keep_all());
  std::mutex mu;
  std::vector<std::uint64_t> got;
  std::atomic<int> calls{0};
  auto cb = [&](const teleop_msgs_MasterState& m, const dds_sample_info_t& si) {
    EXPECT_TRUE(si.valid_data);
    std::lock_guard<std::mutex> lk(mu);
    got.push_back(m.seq);
    ++calls;
  };
  constexpr int kN = 200;
  {
    tdds::Reader<teleop_msgs_MasterState> r(pp_, topic, reliable_all(), cb);
    ASSERT_TRUE(w.wait_for_match(1, 5s));
    for (int i = 0; i < kN; ++i) ASSERT_EQ(w.write(make_state(static_cast<std::uint64_t>(i)), i + 1), DDS_RETCODE_OK);
    ASSERT_TRUE(eventually([&] { return calls.load() >= kN; }));
  }
  // The reader (and its listener) is gone: further writes must not reach the callback.
  for (int i = 0; i < 20; ++i) (void)w.write(make_state(1000), 1);
  std::this_thread::sleep_for(50ms);
  std::lock_guard<std::mutex> lk(mu);
  ASSERT_EQ(got.size(), static_cast<std::size_t>(kN));
  for (int i = 0; i < kN; ++i) EXPECT_EQ(got[static_cast<std::size_t>(i)], static_cast<std::uint64_t>(i));
}

// The writer-status callback names each writer by the handle its samples carry, reports it alive
// on match and not alive when it is deleted, and only after that writer's last sample.
TEST_F(DdsLayer, WriterStatusNamesEachWriterAndFollowsItsLastSample) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/writer_status", teleop_msgs_MasterState_desc);
  std::mutex mu;
  std::vector<std::string> events;  // "s<seq>@<handle>" for samples, "+<handle>" / "-<handle>" for status
  auto cb = [&](const teleop_msgs_MasterState& m, const dds_sample_info_t& si) {
    std::lock_guard<std::mutex> lk(mu);
    events.push_back("s" + std::to_string(m.seq) + "@" + std::to_string(si.publication_handle));
  };
  auto wcb = [&](const tdds::WriterStatus& st) {
    std::lock_guard<std::mutex> lk(mu);
    events.push_back((st.alive ? "+" : "-") + std::to_string(st.publication));
  };
  auto count = [&](const std::string& e) {
    std::lock_guard<std::mutex> lk(mu);
    return std::count(events.begin(), events.end(), e);
  };
  tdds::Reader<teleop_msgs_MasterState> r(pp_, topic, reliable_all(), cb, wcb);
  dds_instance_handle_t h1 = 0, h2 = 0;
  {
    tdds::Writer<teleop_msgs_MasterState> w1(pp_, topic, tdds::Qos().reliable().keep_all());
    h1 = w1.instance_handle();
    ASSERT_TRUE(eventually([&] { return count("+" + std::to_string(h1)) == 1; }));
    tdds::Writer<teleop_msgs_MasterState> w2(pp_, topic, tdds::Qos().reliable().keep_all());
    h2 = w2.instance_handle();
    ASSERT_NE(h1, h2);
    ASSERT_TRUE(eventually([&] { return count("+" + std::to_string(h2)) == 1; }));
    for (std::uint64_t i = 0; i < 20; ++i) ASSERT_EQ(w1.write(make_state(i), 1 + static_cast<std::int64_t>(i)), DDS_RETCODE_OK);
    ASSERT_EQ(w2.write(make_state(100), 200), DDS_RETCODE_OK);
    ASSERT_EQ(w1.wait_for_acks(2s), DDS_RETCODE_OK);
  }  // w2 deleted, then w1
  ASSERT_TRUE(eventually([&] { return count("-" + std::to_string(h1)) == 1 && count("-" + std::to_string(h2)) == 1; }));
  std::this_thread::sleep_for(50ms);  // nothing more may come
  std::vector<std::string> ev;
  {
    std::lock_guard<std::mutex> lk(mu);
    ev = events;
  }
  const auto pos = [&](const std::string& e) { return std::find(ev.begin(), ev.end(), e) - ev.begin(); };
  const std::string sh1 = "@" + std::to_string(h1);
  for (std::uint64_t i = 0; i < 20; ++i) {
    ASSERT_EQ(count("s" + std::to_string(i) + sh1), 1) << "sample " << i << " of writer 1, by its handle";
    EXPECT_LT(pos("s" + std::to_string(i) + sh1), pos("-" + std::to_string(h1)));
    EXPECT_GT(pos("s" + std::to_string(i) + sh1), pos("+" + std::to_string(h1)));
  }
  EXPECT_EQ(count("s100@" + std::to_string(h2)), 1);
  EXPECT_LT(pos("s100@" + std::to_string(h2)), pos("-" + std::to_string(h2)));
  EXPECT_EQ(ev.size(), 21u + 4u) << "one alive and one not-alive per writer, no duplicates";
}

TEST_F(DdsLayer, OnDataInstalledLaterAlsoGetsSamplesQueuedBefore) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/on_data_late", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic, tdds::Qos().reliable().keep_all());
  tdds::Reader<teleop_msgs_MasterState> r(pp_, topic, reliable_all());
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  for (int i = 0; i < 5; ++i) ASSERT_EQ(w.write(make_state(static_cast<std::uint64_t>(i)), 1), DDS_RETCODE_OK);
  std::this_thread::sleep_for(100ms);  // let them arrive while no listener is installed
  std::atomic<int> calls{0};
  r.on_data([&](const teleop_msgs_MasterState&, const dds_sample_info_t&) { ++calls; });
  ASSERT_TRUE(eventually([&] { return calls.load() >= 5; }));
  ASSERT_EQ(w.write(make_state(5), 1), DDS_RETCODE_OK);
  ASSERT_TRUE(eventually([&] { return calls.load() >= 6; }));
  r.on_data({});  // removed: nothing more is delivered to it, samples stay for take_one
  ASSERT_EQ(w.write(make_state(6), 1), DDS_RETCODE_OK);
  teleop_msgs_MasterState out{};
  ASSERT_TRUE(eventually([&] { return r.take_one(out); }));
  EXPECT_EQ(out.seq, 6u);
  EXPECT_EQ(calls.load(), 6);
}

TEST_F(DdsLayer, MovedReaderKeepsItsListenerAndEntityMoveTransfersOwnership) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/move", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic, tdds::Qos().reliable().keep_all());
  std::atomic<int> calls{0};
  tdds::Reader<teleop_msgs_MasterState> a(pp_, topic, reliable_all(),
                                          [&](const teleop_msgs_MasterState&, const dds_sample_info_t&) { ++calls; });
  const dds_entity_t h = a.handle();
  tdds::Reader<teleop_msgs_MasterState> b(std::move(a));
  EXPECT_EQ(b.handle(), h);
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  ASSERT_EQ(w.write(make_state(1), 1), DDS_RETCODE_OK);
  ASSERT_TRUE(eventually([&] { return calls.load() == 1; }));

  // Entity: moving transfers the handle; destroying the owner deletes the entity.
  tdds::Entity e1(dds_create_topic(pp_.handle(), &teleop_msgs_MasterState_desc, "test/move_entity", nullptr, nullptr));
  const dds_entity_t raw = e1.handle();
  tdds::Entity e2(std::move(e1));
  EXPECT_FALSE(e1);
  EXPECT_EQ(e2.handle(), raw);
  dds_instance_handle_t ih;
  EXPECT_EQ(dds_get_instance_handle(raw, &ih), DDS_RETCODE_OK);
  { tdds::Entity e3(std::move(e2)); }
  EXPECT_LT(dds_get_instance_handle(raw, &ih), 0);  // deleted
  EXPECT_THROW(tdds::Entity(-1), std::invalid_argument);
}

TEST_F(DdsLayer, BadTopicNameThrowsDdsErrorNamingTheCallAndRule) {
  try {
    tdds::Topic<teleop_msgs_MasterState> t(pp_, "bad-name", teleop_msgs_MasterState_desc);
    FAIL() << "expected DdsError";
  } catch (const tdds::DdsError& e) {
    EXPECT_EQ(e.code(), DDS_RETCODE_BAD_PARAMETER);
    const std::string what = e.what();
    EXPECT_NE(what.find("dds_create_topic('bad-name'"), std::string::npos) << what;
    EXPECT_NE(what.find(dds_strretcode(DDS_RETCODE_BAD_PARAMETER)), std::string::npos) << what;
    EXPECT_NE(what.find("letters, digits"), std::string::npos) << what;
  }
}

TEST_F(DdsLayer, TopicNameRuleAgreesWithCyclone) {
  const char* names[] = {"a", "teleop/master_state", "/lead", "trail/", "_x", "A9_b/c", "9abc", "a-b", "a.b",
                         "a b", "a:b", "a*b", "a?b", "", "x~y", "x+y", "ü"};
  for (const char* n : names) {
    const dds_entity_t t = dds_create_topic(pp_.handle(), &teleop_msgs_MasterState_desc, n, nullptr, nullptr);
    EXPECT_EQ(t > 0, tdds::is_valid_topic_name(n)) << "name '" << n << "' -> " << t;
    if (t > 0) dds_delete(t);
  }
}

TEST_F(DdsLayer, DescriptorOfAnotherTypeIsRejected) {
  EXPECT_THROW((tdds::Topic<teleop_msgs_EnvEstimate>(pp_, "test/wrong", teleop_msgs_MasterState_desc)),
               std::invalid_argument);
}

TEST_F(DdsLayer, BoundedSequenceRoundTripAndOverLongSequenceRejected) {
  tdds::Topic<teleop_test_SeqSample> topic(pp_, "test/seq", teleop_test_SeqSample_desc);
  EXPECT_FALSE(topic.fixed_size());
  tdds::Writer<teleop_test_SeqSample> w(pp_, topic, tdds::Qos().reliable().keep_all());
  tdds::Reader<teleop_test_SeqSample> r(pp_, topic, reliable_all());
  ASSERT_TRUE(w.wait_for_match(1, 5s));

  double data[5] = {1.5, -2.5, 3.25, 4.0, 99.0};
  teleop_test_SeqSample in{};
  in.seq = 3;
  in.data._buffer = data;  // our storage: dds_write does not take ownership
  in.data._length = 4;
  in.data._maximum = 4;
  in.data._release = false;
  in.arr[0] = 7.0;
  in.arr[2] = -7.0;
  ASSERT_EQ(w.write(in, 42), DDS_RETCODE_OK);
  in.data._length = 5;  // above the bound of 4
  in.data._maximum = 5;
  EXPECT_EQ(w.write(in, 43), DDS_RETCODE_BAD_PARAMETER);

  teleop_test_SeqSample out{};
  dds_sample_info_t info{};
  ASSERT_TRUE(eventually([&] { return r.take_one(out, &info); }));
  EXPECT_EQ(info.source_timestamp, 42);
  ASSERT_EQ(out.data._length, 4u);
  ASSERT_NE(out.data._buffer, data);  // a copy, owned by `out`
  for (int i = 0; i < 4; ++i) EXPECT_EQ(out.data._buffer[i], data[i]);
  EXPECT_EQ(out.arr[0], 7.0);
  EXPECT_EQ(out.arr[2], -7.0);
  r.free_contents(out);
  EXPECT_FALSE(r.take_one(out));  // the over-long sample was never sent
}

TEST_F(DdsLayer, WriterRefusesUnboundedBlockingAndQosRejectsBadValues) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/blocking", teleop_msgs_MasterState_desc);
  EXPECT_THROW((tdds::Writer<teleop_msgs_MasterState>(pp_, topic, tdds::Qos().reliable(DDS_SECS(5)))),
               std::invalid_argument);
  EXPECT_THROW(tdds::Qos().reliable(DDS_INFINITY), std::invalid_argument);
  EXPECT_THROW(tdds::Qos().keep_last(0), std::invalid_argument);
  EXPECT_NO_THROW((tdds::Writer<teleop_msgs_MasterState>(pp_, topic, tdds::Qos().reliable(DDS_MSECS(100)))));
  EXPECT_NO_THROW((tdds::Writer<teleop_msgs_MasterState>(pp_, topic, tdds::Qos().best_effort())));
  dds_duration_t mbt = 0;
  EXPECT_TRUE(tdds::Qos().reliable(DDS_MSECS(3)).is_reliable(&mbt));
  EXPECT_EQ(mbt, DDS_MSECS(3));
  EXPECT_FALSE(tdds::Qos().best_effort().is_reliable());
}

TEST_F(DdsLayer, WaitForMatchTimesOutWithoutPeerAndPartitionsSeparate) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/match", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> wa(pp_, topic, tdds::Qos().reliable().partition("A"));
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(wa.wait_for_match(1, 200ms));
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 200ms);
  tdds::Reader<teleop_msgs_MasterState> rb(pp_, topic, tdds::Qos().reliable().partition("B"));
  EXPECT_FALSE(wa.wait_for_match(1, 300ms));
  EXPECT_EQ(rb.matched_count(), 0u);
  tdds::Reader<teleop_msgs_MasterState> ra(pp_, topic, tdds::Qos().reliable().partition("A"));
  EXPECT_TRUE(wa.wait_for_match(1, 5s));
  EXPECT_TRUE(ra.wait_for_match(1, 5s));
  EXPECT_EQ(wa.matched_count(), 1u);
}

TEST_F(DdsLayer, IgnoreLocalParticipantHidesOwnWriters) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/ignore_local", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic);
  tdds::Reader<teleop_msgs_MasterState> hidden(pp_, topic,
                                               tdds::Qos().reliable().ignore_local(DDS_IGNORELOCAL_PARTICIPANT));
  tdds::Reader<teleop_msgs_MasterState> seen(pp_, topic);
  ASSERT_TRUE(seen.wait_for_match(1, 5s));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(hidden.matched_count(), 0u);
  EXPECT_EQ(w.matched_count(), 1u);
}

TEST_F(DdsLayer, WaitsetWakesOnDataAndOnTrigger) {
  tdds::Topic<teleop_msgs_MasterState> topic(pp_, "test/waitset", teleop_msgs_MasterState_desc);
  tdds::Writer<teleop_msgs_MasterState> w(pp_, topic);
  tdds::Reader<teleop_msgs_MasterState> r(pp_, topic);
  ASSERT_TRUE(w.wait_for_match(1, 5s));
  // A reader triggers on every status in its mask (default: all, including subscription
  // matched): keep only DATA_AVAILABLE.
  ASSERT_EQ(dds_set_status_mask(r.handle(), DDS_DATA_AVAILABLE_STATUS), DDS_RETCODE_OK);
  tdds::Waitset ws(pp_);
  ws.attach(r.handle(), 17);
  EXPECT_EQ(ws.wait(DDS_MSECS(30)), 0u);  // nothing yet: timeout
  ASSERT_EQ(w.write(make_state(1), 1), DDS_RETCODE_OK);
  dds_attach_t ids[2] = {0, 0};
  ASSERT_EQ(ws.wait(DDS_SECS(5), ids, 2), 1u);
  EXPECT_EQ(ids[0], 17);
  teleop_msgs_MasterState out{};
  ASSERT_TRUE(r.take_one(out));
  std::thread waker([&] {
    std::this_thread::sleep_for(20ms);
    ws.set_trigger(true);
  });
  ASSERT_EQ(ws.wait(DDS_SECS(5), ids, 2), 1u);
  EXPECT_EQ(ids[0], tdds::Waitset::kTriggerId);
  waker.join();
  ws.set_trigger(false);
  EXPECT_EQ(ws.wait(DDS_MSECS(10)), 0u);
}

TEST(DdsErrors, MessageNamesCallCodeAndText) {
  const tdds::DdsError e(DDS_RETCODE_TIMEOUT, "dds_something");
  EXPECT_EQ(e.code(), DDS_RETCODE_TIMEOUT);
  EXPECT_EQ(e.call(), "dds_something");
  const std::string what = e.what();
  EXPECT_NE(what.find("dds_something"), std::string::npos);
  EXPECT_NE(what.find(dds_strretcode(DDS_RETCODE_TIMEOUT)), std::string::npos);
  EXPECT_NE(what.find(std::to_string(DDS_RETCODE_TIMEOUT)), std::string::npos);
  EXPECT_THROW(tdds::check(DDS_RETCODE_ERROR, "x"), tdds::DdsError);
  EXPECT_EQ(tdds::check(5, "x"), 5);
}

TEST(DdsErrors, InvalidDomainConfigThrowsNamingTheCall) {
  try {
    tdds::Domain bad(231, "<General><NoSuchElement>1</NoSuchElement></General>");
    FAIL() << "expected DdsError";
  } catch (const tdds::DdsError& e) {
    EXPECT_EQ(e.call(), "dds_create_domain(231)");
    EXPECT_LT(e.code(), 0);
  }
  tdds::Domain good(231, tdds::hermetic_config_xml());
  EXPECT_NO_THROW(tdds::Participant(231));
}
