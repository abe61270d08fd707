#include "teleop/dds/error.hpp"

namespace teleop::dds {

DdsError::DdsError(dds_return_t rc, const std::string& call, const std::string& hint)
    : std::runtime_error(call + " failed: " + retcode_text(rc) + " (" + std::to_string(rc) + ")" +
                         (hint.empty() ? std::string() : "; " + hint)),
      code_(rc),
      call_(call) {}

std::string retcode_text(dds_return_t rc) {
  const char* s = dds_strretcode(rc);
  return s ? std::string(s) : std::string("unknown return code");
}

}  // namespace teleop::dds
