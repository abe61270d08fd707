#pragma once
// What a loop core knows about its delayed input stream (issue 6 §2): set by the node before a
// tick from what DDS tells it (the end-of-stream marker, the channel's writer going away); the
// in-process simulator's stream is always live. Pure data, no DDS.
#include <cstdint>

namespace teleop {

enum class InputStream : std::uint8_t {
  kLive,         ///< samples flow, or may still be in flight (a long delay is legitimate)
  kEnded,        ///< the sender's end-of-stream marker was delivered: nothing more will come
  kChannelLost,  ///< the channel itself (channel_shaper's writer) is gone: nothing in flight arrives
};

/// "live", "ended", "channel_lost".
inline const char* to_string(InputStream s) {
  switch (s) {
    case InputStream::kLive: return "live";
    case InputStream::kEnded: return "ended";
    case InputStream::kChannelLost: return "channel_lost";
  }
  return "unknown";
}

}  // namespace teleop
