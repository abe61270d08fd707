#include "direction_channel.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace teleop::shaper {

dds::Qos raw_reader_qos(int keep_last) {
  if (keep_last < 0 || keep_last > kMaxRawKeepLast)
    throw std::invalid_argument("raw reader KEEP_LAST depth " + std::to_string(keep_last) + " out of [0, " +
                                std::to_string(kMaxRawKeepLast) + "] (0: KEEP_ALL)");
  dds::Qos q;
  q.reliable().volatile_durability();
  if (keep_last == 0)
    q.keep_all();
  else
    q.keep_last(keep_last);
  return q;
}

std::string raw_history_name(int keep_last) {
  return keep_last == 0 ? std::string("keep_all") : "keep_last " + std::to_string(keep_last);
}

dds::Qos delayed_writer_qos() {
  dds::Qos q;
  q.reliable(DDS_MSECS(10)).keep_last(500).volatile_durability();
  return q;
}

}  // namespace teleop::shaper
