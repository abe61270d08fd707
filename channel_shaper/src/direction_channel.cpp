#include "direction_channel.hpp"

#include <cmath>
#include <stdexcept>

namespace teleop::shaper {

dds::Qos raw_reader_qos() {
  dds::Qos q;
  q.reliable().keep_all().volatile_durability();
  return q;
}

dds::Qos delayed_writer_qos() {
  dds::Qos q;
  q.reliable(DDS_MSECS(10)).keep_last(500).volatile_durability();
  return q;
}

}  // namespace teleop::shaper
