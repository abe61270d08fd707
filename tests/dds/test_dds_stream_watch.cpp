// StreamWatch (the node's view of its input stream) and RawWriterLock (the shaper's per-stream
// writer lock): pure logic, no DDS traffic.
#include <gtest/gtest.h>

#include "raw_writer_lock.hpp"
#include "teleop/node/stream_watch.hpp"

namespace {

using teleop::InputStream;
using teleop::dds::WriterStatus;
using teleop::node::StreamWatch;
using teleop::runtime::WriterLock;
using teleop::shaper::RawWriterLock;

TEST(StreamWatch, OnlyTheLockedWritersLossCountsAndTheNextWriterBecomesTheChannel) {
  StreamWatch w;
  WriterLock lock;
  w.on_writer(WriterStatus{11, true}, -2.0, lock);  // the shaper matches
  w.on_writer(WriterStatus{22, true}, -1.0, lock);  // an intruder
  ASSERT_EQ(lock.accept(11), WriterLock::Result::kNewLock);  // the shaper's sample reached the checks
  EXPECT_TRUE(w.end_from_channel(11, lock));
  EXPECT_FALSE(w.end_from_channel(22, lock));
  w.on_writer(WriterStatus{22, false}, 3.0, lock);  // the intruder leaves: not a channel loss
  EXPECT_FALSE(w.take_lost());
  w.on_writer(WriterStatus{11, false}, 4.0, lock);
  EXPECT_TRUE(w.take_lost());
  EXPECT_FALSE(w.take_lost()) << "one loss is seen once";
  EXPECT_EQ(lock.locked(), WriterLock::kNone) << "the lost writer left the lock";
  w.on_writer(WriterStatus{33, true}, 6.0, lock);  // the restarted shaper
  ASSERT_EQ(lock.accept(33), WriterLock::Result::kNewLock);
  EXPECT_TRUE(w.end_from_channel(33, lock));
  EXPECT_FALSE(w.end_from_channel(11, lock));
  EXPECT_EQ(w.to_json()["last_channel_loss_seen_by_listener_t"], 4.0);
  EXPECT_EQ(w.to_json()["end_markers_from_other_writers"], 2);
}

// The audit's case: a second writer matched first and never sent a sample. It must not become
// the channel: the shaper's end marker and its loss count, and the idle writer's loss does not.
TEST(StreamWatch, AnIdleWriterThatMatchedFirstIsNotTheChannel) {
  StreamWatch w;
  WriterLock lock;
  w.on_writer(WriterStatus{22, true}, -3.0, lock);  // the idle writer
  w.on_writer(WriterStatus{11, true}, -2.0, lock);  // the shaper
  ASSERT_EQ(lock.accept(11), WriterLock::Result::kNewLock);
  EXPECT_TRUE(w.end_from_channel(11, lock)) << "the shaper's end marker is ignored";
  EXPECT_FALSE(w.end_from_channel(22, lock));
  w.on_writer(WriterStatus{11, false}, 1.4, lock);
  EXPECT_TRUE(w.take_lost()) << "the shaper's loss went unseen";
  w.on_writer(WriterStatus{33, true}, 2.0, lock);   // a restarted shaper, no sample yet
  w.on_writer(WriterStatus{22, false}, 5.5, lock);  // the idle writer leaves
  EXPECT_FALSE(w.take_lost()) << "the idle writer's loss is not the channel's";
}

// Before any sample reached the checks, the channel is lost when the last matched writer is; a
// marker from any writer ends the stream then (the safe direction).
TEST(StreamWatch, WithNoWriterLockedTheLastWritersLossIsTheChannels) {
  StreamWatch w;
  WriterLock lock;
  EXPECT_TRUE(w.end_from_channel(11, lock));
  w.on_writer(WriterStatus{11, true}, -2.0, lock);
  w.on_writer(WriterStatus{22, true}, -1.0, lock);
  w.on_writer(WriterStatus{22, false}, 1.0, lock);
  EXPECT_FALSE(w.take_lost()) << "a writer is still matched";
  w.on_writer(WriterStatus{11, false}, 2.0, lock);
  EXPECT_TRUE(w.take_lost());
  w.on_writer(WriterStatus{11, false}, 2.5, lock);  // not alive, then unmatched: one loss
  EXPECT_FALSE(w.take_lost());
}

TEST(StreamWatch, TransitionsAreRecordedOncePerChangeAndCountedByStatus) {
  StreamWatch w;
  EXPECT_FALSE(w.transition(0.5, InputStream::kLive, "already live"));
  EXPECT_TRUE(w.transition(1.0, InputStream::kChannelLost, "channel_shaper gone"));
  EXPECT_FALSE(w.transition(1.1, InputStream::kChannelLost, "again"));
  EXPECT_TRUE(w.transition(2.0, InputStream::kLive, "live samples resumed"));
  EXPECT_TRUE(w.transition(3.0, InputStream::kEnded, "master stream ended"));
  const auto j = w.to_json();
  EXPECT_EQ(j["transitions"], 3u);
  EXPECT_EQ(j["channel_losses"], 1u);
  EXPECT_EQ(j["resumes"], 1u);
  EXPECT_EQ(j["ends"], 1u);
  EXPECT_EQ(j["state_at_end"], "ended");
  ASSERT_EQ(j["events"].size(), 3u);
  EXPECT_EQ(j["events"][1]["t"], 2.0);
  EXPECT_EQ(j["events"][1]["to"], "live");
  EXPECT_EQ(j["events"][2]["reason"], "master stream ended");
}

TEST(RawWriterLock, LocksTheFirstWriterDropsOthersAndRelocksAfterTheEnd) {
  RawWriterLock l;
  EXPECT_TRUE(l.admit(7, 0.0));
  EXPECT_FALSE(l.admit(8, 0.1));
  EXPECT_FALSE(l.admit(8, 0.2));
  EXPECT_TRUE(l.admit(7, 0.3));
  EXPECT_EQ(l.foreign(), 2u);
  l.end(1.0, true);  // writer 7 lost: a marker synthesised
  EXPECT_EQ(l.locked(), 0u);
  EXPECT_TRUE(l.admit(8, 1.5)) << "after the end the next writer is locked";
  EXPECT_FALSE(l.admit(7, 1.6));
  l.end(2.0, false);
  const auto j = l.to_json();
  EXPECT_EQ(j["writers_locked"], 2u);
  EXPECT_EQ(j["restarts"], 1u);
  EXPECT_EQ(j["ends_synthesised"], 1u);
  EXPECT_EQ(j["ends_received"], 1u);
  ASSERT_EQ(j["events"].size(), 4u);
  EXPECT_EQ(j["events"][1]["what"], "end_synthesised");
  EXPECT_EQ(j["events"][1]["writer"], 7u);
  EXPECT_EQ(j["events"][2]["writer"], 8u);
}

}  // namespace
