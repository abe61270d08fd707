#pragma once
// DdsError: a failed Cyclone DDS C call, with its return code and dds_strretcode() text.
#include <dds/dds.h>

#include <stdexcept>
#include <string>

namespace teleop::dds {

class DdsError : public std::runtime_error {
 public:
  /// what(): "<call> failed: <text> (<rc>)", then "; <hint>" when a hint says what to do.
  DdsError(dds_return_t rc, const std::string& call, const std::string& hint = {});
  dds_return_t code() const { return code_; }
  const std::string& call() const { return call_; }

 private:
  dds_return_t code_;
  std::string call_;
};

/// Throw DdsError if rc < 0 (entity handles and return codes are both negative on failure).
inline dds_return_t check(dds_return_t rc, const std::string& call, const std::string& hint = {}) {
  if (rc < 0) throw DdsError(rc, call, hint);
  return rc;
}

/// Text of a return code, e.g. "Timeout" for DDS_RETCODE_TIMEOUT.
std::string retcode_text(dds_return_t rc);

}  // namespace teleop::dds
