#include "direction_channel.hpp"

#include <cmath>
#include <stdexcept>

namespace teleop::shaper {

std::size_t in_flight_capacity(double rate_hz, double max_delay_s) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("in_flight_capacity: rate_hz must be finite and > 0");
  if (!(max_delay_s >= 0.0) || !std::isfinite(max_delay_s))
    throw std::invalid_argument("in_flight_capacity: max delay must be finite and >= 0");
  return static_cast<std::size_t>(std::ceil(rate_hz * (max_delay_s + 1.0))) + 256;
}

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
