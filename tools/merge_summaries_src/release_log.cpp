#include "release_log.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>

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
  std::getline(f, line);
  ++n;
  if (line.rfind("direction,", 0) != 0) throw std::runtime_error(path + ":1: expected the delays.csv header");
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cols.push_back(c);
    if (line.back() == ',') cols.emplace_back();
    if (cols.size() != 7 || (cols[0] != "fwd" && cols[0] != "bwd"))
      throw std::runtime_error(path + ":" + std::to_string(n) + ": expected 7 columns starting with fwd or bwd");
    if (cols[5].empty()) continue;  // lost
    try {
      (cols[0] == "fwd" ? log.fwd : log.bwd).push_back(std::stod(cols[5]));
    } catch (const std::exception&) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": release '" + cols[5] + "' is not a number");
    }
  }
  std::sort(log.fwd.begin(), log.fwd.end());
  std::sort(log.bwd.begin(), log.bwd.end());
  return log;
}

}  // namespace teleop::merge
