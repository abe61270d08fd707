#pragma once
// The one definition of a valid DDS topic name and topic prefix: dds::topic_name (the runtime, before
// Cyclone DDS sees the name) and the config's dds.topic_prefix check (validate) both use it, so a
// prefix that --check-config accepts is one every run accepts.
#include <string>

namespace teleop {

/// Cyclone DDS 0.10.2 accepts topic names made of letters, digits, '_' and '/', not starting with a
/// digit ('-', '.', ':', ' ', '*', '?' are rejected with BAD_PARAMETER), and not empty.
inline bool is_valid_dds_topic_name(const std::string& name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '/';
    if (!ok) return false;
  }
  return true;
}

/// What is wrong with a topic prefix (the topics are prefix/suffix), or "" if nothing: the names must
/// pass is_valid_dds_topic_name, and the prefix's '/'-separated path segments must not be empty (no
/// leading, trailing or doubled '/': "/a", "a/", "a//b").
inline std::string topic_prefix_problem(const std::string& prefix) {
  if (prefix.empty()) return "must not be empty";
  if (!is_valid_dds_topic_name(prefix + "/x"))
    return "must give topic names Cyclone DDS accepts: only letters, digits, '_' and '/', not starting with a digit";
  if (prefix.front() == '/' || prefix.back() == '/' || prefix.find("//") != std::string::npos)
    return "must not have an empty path segment (no leading, trailing or doubled '/')";
  return "";
}

}  // namespace teleop
