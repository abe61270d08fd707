#include "teleop/node/node_qos.hpp"

namespace teleop::node {

dds::Qos raw_writer_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(500).volatile_durability();
  return q;
}

dds::Qos delayed_reader_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(256).volatile_durability();
  return q;
}

dds::Qos arm_command_writer_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(16).volatile_durability();
  return q;
}

dds::Qos arm_command_reader_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(64).volatile_durability();
  return q;
}

dds::Qos arm_state_writer_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(1).transient_local();
  return q;
}

dds::Qos arm_state_reader_qos() {
  dds::Qos q;
  q.reliable(0).keep_last(64).transient_local();
  return q;
}

}  // namespace teleop::node
