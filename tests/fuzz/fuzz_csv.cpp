// libFuzzer target: the CSV reader (csv_table.cpp) with the two layouts the loader reads, the
// checks the loader applies (t strictly increasing, delays >= 0) and, for a delay trace that
// passes them, the trace delay process that replays it. Only CsvError may come out.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "teleop/delay/delay_process.hpp"
#include "teleop/io/csv_table.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool human = data[0] & 1;  // first byte: which layout
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  const std::vector<std::string> columns = human ? std::vector<std::string>{"t", "tau1", "tau2"}
                                                 : std::vector<std::string>{"t", "delay"};
  try {
    const teleop::CsvTable table = teleop::parse_csv_table(text, "fuzz.csv", columns);
    if (table.rows.empty() || table.rows.size() != table.row_line.size()) std::abort();
    for (const auto& row : table.rows) {
      if (row.size() != columns.size()) std::abort();
      for (double v : row)
        if (!std::isfinite(v)) std::abort();  // the reader promises finite values
    }
    teleop::require_strictly_increasing(table, "t");
    if (human) return 0;
    teleop::require_non_negative(table, "delay");
    teleop::DelayProcessConfig cfg;
    cfg.kind = teleop::DelayProcessConfig::Kind::kTrace;
    cfg.trace_t = table.column("t");
    cfg.trace_delay = table.column("delay");
    const auto process = teleop::make_delay_process(cfg, 1);
    const double t0 = cfg.trace_t.front(), t1 = cfg.trace_t.back();
    for (int i = 0; i <= 16; ++i) {  // T(t) inside [0, max_delay] everywhere, also past the ends
      const double t = t0 - 1.0 + (t1 - t0 + 2.0) * i / 16.0;
      if (!std::isfinite(t)) break;
      const double d = process->delay_at(t);
      if (!(d >= 0.0 && d <= process->max_delay())) std::abort();
    }
  } catch (const teleop::CsvError&) {
    // refused with a message
  }
  return 0;
}
