#pragma once
// The raw readers' history QoS (channel_shaper --raw-keep-last): KEEP_ALL over UDP, KEEP_LAST N
// where Cyclone's shared memory should carry the raw hops (direction_channel.hpp raw_reader_qos).
#include <string>

namespace teleop::shaper {

/// The largest --raw-keep-last: iceoryx 2.0's subscriber queue capacity (MAX_SUBSCRIBER_QUEUE_CAPACITY,
/// 256); Cyclone 0.10 keeps a deeper KEEP_LAST reader off shared memory.
constexpr int kMaxRawKeepLast = 256;
/// "keep_all" (0) or "keep_last N", as the summary and the start line report it.
std::string raw_history_name(int keep_last);

}  // namespace teleop::shaper
