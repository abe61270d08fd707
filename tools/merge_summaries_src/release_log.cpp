#include "release_log.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "teleop/util/decimal_number.hpp"

namespace teleop::merge {

std::size_t ReleaseLog::released_by(const std::string& dir, double t) const {
  const std::vector<double>& v = dir == "fwd" ? fwd : bwd;
  return static_cast<std::size_t>(std::upper_bound(v.begin(), v.end(), t) - v.begin());
}

ReleaseLog read_release_log(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open " + path);
  ReleaseLog log;
  std::string line;
  int n = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> cols;
    std::stringstream ss(l);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
    if (!l.empty() && l.back() == ',') cols.emplace_back();
    return cols;
  };
  // Columns are found by name in the header, so columns added later (t_exp) do not matter.
  std::getline(f, line);
  ++n;
  const std::vector<std::string> header = split(line);
  const auto find = [&](const char* name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(path + ":1: delays.csv header has no '" + name + "' column");
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t i_dir = find("direction"), i_rel = find("release");
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    const std::vector<std::string> cols = split(line);
    if (cols.size() != header.size() || (cols[i_dir] != "fwd" && cols[i_dir] != "bwd"))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected " + std::to_string(header.size()) +
                               " columns with direction fwd or bwd");
    if (cols[i_rel].empty()) continue;  // lost
    double release = 0.0;  // the inputs' rule (decimal_number.hpp): std::stod read "1.5abc" as 1.5, and hex, inf, nan
    if (parse_decimal(cols[i_rel], release) != NumberText::kOk)
      throw std::runtime_error(path + ":" + std::to_string(n) + ": column " + std::to_string(i_rel + 1) +
                               " (release): expected a finite decimal number, got '" + visible_text(cols[i_rel]) + "'");
    (cols[i_dir] == "fwd" ? log.fwd : log.bwd).push_back(release);
  }
  std::sort(log.fwd.begin(), log.fwd.end());
  std::sort(log.bwd.begin(), log.bwd.end());
  return log;
}

}  // namespace teleop::merge
