// StreamWatch (the node's view of its input stream) and RawWriterLock (the shaper's per-stream
// writer lock): pure logic, no DDS traffic.
#include <gtest/gtest.h>

#include "raw_writer_lock.hpp"
#include "teleop/node/stream_watch.hpp"

namespace {

using teleop::InputStream;
using teleop::dds::WriterStatus;
using teleop::node::StreamWatch;
using teleop::shaper::RawWriterLock;

TEST(StreamWatch, OnlyTheChannelWritersLossCountsAndTheNextWriterBecomesTheChannel) {
  StreamWatch w;
  w.on_writer(WriterStatus{11, true}, -2.0);  // the shaper matches first
  w.on_writer(WriterStatus{22, true}, -1.0);  // an intruder
  EXPECT_TRUE(w.from_channel(11));
  EXPECT_FALSE(w.from_channel(22));
  w.on_writer(WriterStatus{22, false}, 3.0);  // the intruder leaves: not a channel loss
  EXPECT_FALSE(w.take_lost());
  w.on_writer(WriterStatus{11, false}, 4.0);
  EXPECT_TRUE(w.take_lost());
  EXPECT_FALSE(w.take_lost()) << "one loss is seen once";
  w.on_writer(WriterStatus{33, true}, 6.0);  // the restarted shaper
  EXPECT_TRUE(w.from_channel(33));
  EXPECT_FALSE(w.from_channel(11));
  EXPECT_EQ(w.to_json()["last_channel_loss_seen_by_listener_t"], 4.0);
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
