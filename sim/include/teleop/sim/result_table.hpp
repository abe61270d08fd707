#pragma once
// A short human-readable table of a run summary (simulator or merged runtime summary).
#include <string>

#include <nlohmann/json.hpp>

namespace teleop {

std::string format_result_table(const nlohmann::json& summary);

}  // namespace teleop
