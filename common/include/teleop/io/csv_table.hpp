#pragma once
// A small reader for numeric CSV files with a fixed header (human input `t,tau1,tau2`,
// delay traces `t,delay`, ...). Errors name the file, the line and the column.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleop {

/// A CSV problem at file:line (1-based; 0 = the whole file), column (1-based; 0 = the whole line).
/// what() reads like `h.csv:5: column 2 (tau1): expected a finite number, got 'abc'`.
class CsvError : public std::runtime_error {
 public:
  CsvError(std::string file, int line, int column, const std::string& detail,
           const std::string& column_name = "");
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }

 private:
  std::string file_;
  int line_, column_;
};

/// A numeric table: one row per data line, every value finite.
struct CsvTable {
  std::string path;
  std::vector<std::string> header;          ///< the column names, as expected
  std::vector<std::vector<double>> rows;    ///< rows[i][c]
  std::vector<int> row_line;                ///< 1-based file line of rows[i]

  std::size_t column_index(const std::string& name) const;  ///< throws std::out_of_range
  std::vector<double> column(const std::string& name) const;
};

/// Reads `path`: the first non-blank, non-comment line must be exactly the expected header
/// (names separated by commas, spaces around names ignored); every further line must hold
/// exactly one finite decimal number per column, as the config's YAML numbers (decimal_number.hpp:
/// no hexadecimal, inf or nan; spaces and tabs around a field are ignored, other whitespace is
/// not). Blank lines and lines starting with '#' are skipped; CRLF line ends are accepted. At least one data row is required. Throws CsvError.
/// Files larger than kMaxCsvBytes are refused before they are parsed.
CsvTable read_csv_table(const std::string& path, const std::vector<std::string>& expected_columns);

/// As read_csv_table, from the text of a file; `path` names it in errors.
CsvTable parse_csv_table(const std::string& text, const std::string& path,
                         const std::vector<std::string>& expected_columns);

/// Size cap of a CSV input (human input, delay trace): 256 MiB, about 10 million rows.
constexpr std::size_t kMaxCsvBytes = std::size_t{256} << 20;

/// Throws CsvError (naming the line and column) unless column `name` strictly increases.
void require_strictly_increasing(const CsvTable& table, const std::string& name);
/// Throws CsvError (naming the line and column) unless every value of column `name` is >= 0.
void require_non_negative(const CsvTable& table, const std::string& name);
/// Throws CsvError (naming the line and column) unless every value of every column is within +-bound.
void require_within(const CsvTable& table, double bound);

}  // namespace teleop
