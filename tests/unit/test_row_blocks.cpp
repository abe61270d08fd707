// RowBlocks (common/src/report/row_blocks.hpp, the telemetry writer's hand-off): every row reaches
// the consumer once and in order, the consumer is woken about once per kWakeBlocks blocks, a slow
// consumer makes the producer wait (never drop), and the consumer's exception comes back from finish().
#include <gtest/gtest.h>

#include <chrono>
#include <cstddef>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../../common/src/report/row_blocks.hpp"

namespace {

using teleop::report_detail::RowBlocks;

struct Handoff {
  std::vector<double> seen;  // every value the consumer got, in order
  std::size_t blocks = 0;
  std::uint64_t wakeups = 0, producer_waits = 0;
};

// rows rows of `columns` values, value i = i; the consumer sleeps `pause` per block.
Handoff hand_rows(std::size_t columns, std::size_t rows, std::chrono::microseconds pause) {
  Handoff r;
  RowBlocks blocks(columns, [&](const double* v, std::size_t n) {
    r.seen.insert(r.seen.end(), v, v + n * columns);
    ++r.blocks;
    if (pause.count() > 0) std::this_thread::sleep_for(pause);
  });
  double x = 0.0;
  for (std::size_t k = 0; k < rows; ++k) {
    double* row = blocks.next_row();
    for (std::size_t c = 0; c < columns; ++c) row[c] = x++;
  }
  blocks.finish();
  r.wakeups = blocks.wakeups();
  r.producer_waits = blocks.producer_waits();
  return r;
}

TEST(RowBlocks, EveryRowOnceInOrderAndFewWakeups) {
  for (std::size_t columns : {1u, 51u, 250u, 2000u})
    for (std::size_t rows : {0u, 1u, 19u, 20u, 21u, 3000u}) {
      const Handoff r = hand_rows(columns, rows, std::chrono::microseconds(0));
      ASSERT_EQ(r.seen.size(), rows * columns) << columns << " columns, " << rows << " rows";
      for (std::size_t i = 0; i < r.seen.size(); ++i) ASSERT_EQ(r.seen[i], static_cast<double>(i));
      EXPECT_LE(r.wakeups, r.blocks / RowBlocks::kWakeBlocks + r.producer_waits + 1)
          << columns << " columns, " << rows << " rows, " << r.blocks << " blocks";
      EXPECT_LE(r.blocks, rows);  // whole rows per block, none empty
    }
}

TEST(RowBlocks, SlowConsumerMakesTheProducerWaitWithoutLosingRows) {
  const std::size_t columns = 51, rows = 20 * 40;  // 40 blocks of 20 rows, 5x kMaxBlocks
  const Handoff r = hand_rows(columns, rows, std::chrono::microseconds(2000));
  ASSERT_EQ(r.seen.size(), rows * columns);
  for (std::size_t i = 0; i < r.seen.size(); ++i) ASSERT_EQ(r.seen[i], static_cast<double>(i));
  EXPECT_GT(r.producer_waits, 0u);  // 40 blocks and 8 of them: the producer ran out
  EXPECT_LE(r.wakeups, r.blocks / RowBlocks::kWakeBlocks + r.producer_waits + 1);
}

TEST(RowBlocks, ConsumerExceptionComesBackFromFinish) {
  RowBlocks blocks(4, [](const double*, std::size_t) { throw std::runtime_error("disk on fire"); });
  for (int k = 0; k < 5000; ++k) blocks.next_row()[0] = k;  // the producer never blocks for good
  try {
    blocks.finish();
    ADD_FAILURE() << "finish() did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "disk on fire");
  }
  EXPECT_NO_THROW(blocks.finish());  // idempotent
}

}  // namespace
