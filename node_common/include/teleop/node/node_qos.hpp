#pragma once
// QoS of the nodes' endpoints. No writer ever blocks the control loop: reliable writers have a
// max_blocking_time of 0 (a full history returns TIMEOUT at once, counted as a send error) and
// keep-last histories (which drop the oldest unacknowledged sample instead of blocking).
#include "teleop/dds/qos.hpp"

namespace teleop::node {

/// Raw data topics (node -> channel_shaper, whose reader is reliable KEEP_ALL): reliable, keep
/// the last 500 samples (0.5 s at 1 kHz) for retransmission, volatile.
dds::Qos raw_writer_qos();
/// Delayed data topics (channel_shaper -> node): reliable, keep-last 256, volatile. The listener
/// takes every sample at arrival, so the depth only matters if the listener is held up.
dds::Qos delayed_reader_qos();
/// Arm commands (node -> driver) and states (driver -> node): reliable, keep-last; the state is
/// transient-local so a node that joins late still gets the driver's latest (initial) state.
dds::Qos arm_command_writer_qos();
dds::Qos arm_command_reader_qos();
dds::Qos arm_state_writer_qos();
dds::Qos arm_state_reader_qos();

}  // namespace teleop::node
