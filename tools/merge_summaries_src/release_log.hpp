#pragma once
// The release times of channel_shaper's delays.csv (`direction,seq,send_stamp,arrival,due,release,
// requested_delay`; lost samples have an empty release), per direction, sorted.
#include <cstddef>
#include <string>
#include <vector>

namespace teleop::merge {

struct ReleaseLog {
  std::vector<double> fwd, bwd;  ///< release times (s since the start), ascending
  /// Number of releases of `dir` ("fwd"/"bwd") at or before t.
  std::size_t released_by(const std::string& dir, double t) const;
};

/// Reads `path`; throws std::runtime_error naming the file and line on a malformed line.
ReleaseLog read_release_log(const std::string& path);

}  // namespace teleop::merge
