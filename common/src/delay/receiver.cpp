#include "teleop/delay/receiver.hpp"

namespace teleop {

const char* to_string(ReceiverPolicy p) {
  switch (p) {
    case ReceiverPolicy::kNewestByStamp: return "newest";
    case ReceiverPolicy::kLatestArrival: return "latest_arrival";
  }
  return "unknown";
}

}  // namespace teleop
