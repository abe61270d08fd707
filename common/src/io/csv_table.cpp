#include "teleop/io/csv_table.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "teleop/util/decimal_number.hpp"
#include "teleop/util/format_number.hpp"

namespace teleop {
namespace {

std::string format_location(const std::string& file, int line, int column, const std::string& name) {
  std::string s = file;
  if (line > 0) s += ":" + std::to_string(line);
  if (column > 0) s += ": column " + std::to_string(column);
  if (column > 0 && !name.empty()) s += " (" + name + ")";
  return s;
}

std::string trim(const std::string& s) {
  const char* ws = " \t\r";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? "," : "") + names[i];
  return s;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// The config's rule for a number (decimal_number.hpp): the whole field, finite, decimal. "" when
// `field` is one, else what is wrong with it.
std::string number_problem(const std::string& field, double& out) {
  switch (parse_decimal(field, out)) {
    case NumberText::kOk: return "";
    case NumberText::kHexadecimal:
      return "expected a decimal number, got the hexadecimal '" + field + "' (write it in decimal)";
    case NumberText::kNonFinite:
    case NumberText::kNotANumber: break;
  }
  return "expected a finite number, got '" + visible_text(field) + "'";
}

}  // namespace

CsvError::CsvError(std::string file, int line, int column, const std::string& detail,
                   const std::string& column_name)
    : std::runtime_error(format_location(file, line, column, column_name) + ": " + detail),
      file_(std::move(file)),
      line_(line),
      column_(column) {}

std::size_t CsvTable::column_index(const std::string& name) const {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  throw std::out_of_range(path + ": no column named '" + name + "'");
}

std::vector<double> CsvTable::column(const std::string& name) const {
  const std::size_t c = column_index(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& r : rows) out.push_back(r[c]);
  return out;
}

CsvTable read_csv_table(const std::string& path, const std::vector<std::string>& expected_columns) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, 0, std::string("cannot open file (") + std::strerror(errno) + ")");
  // A regular file of at most the cap (not /dev/zero, not a FIFO), sized before it is read.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw CsvError(path, 0, 0, "not a regular file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw CsvError(path, 0, 0, "cannot read its size (" + ec.message() + ")");
  if (size > kMaxCsvBytes)
    throw CsvError(path, 0, 0, "is " + std::to_string(size) + " bytes, more than " + std::to_string(kMaxCsvBytes) +
                                   " bytes (256 MiB), the cap of a CSV input");
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw CsvError(path, 0, 0, "read error");
  text.resize(static_cast<std::size_t>(in.gcount()));
  return parse_csv_table(text, path, expected_columns);
}

CsvTable parse_csv_table(const std::string& text, const std::string& path,
                         const std::vector<std::string>& expected_columns) {
  if (text.size() > kMaxCsvBytes)
    throw CsvError(path, 0, 0, "is " + std::to_string(text.size()) + " bytes, more than " +
                                   std::to_string(kMaxCsvBytes) + " bytes (256 MiB), the cap of a CSV input");
  CsvTable table;
  table.path = path;
  table.header = expected_columns;
  bool have_header = false;
  int line_no = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    const std::string raw = text.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const auto fields = split_fields(line);
    if (!have_header) {
      if (fields != expected_columns)
        throw CsvError(path, line_no, 0,
                       "expected header '" + join(expected_columns) + "', got '" + line + "'");
      have_header = true;
      continue;
    }
    if (fields.size() != expected_columns.size())
      throw CsvError(path, line_no, 0,
                     "expected " + std::to_string(expected_columns.size()) + " columns (" +
                         join(expected_columns) + "), got " + std::to_string(fields.size()));
    std::vector<double> row(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c)
      if (const std::string problem = number_problem(fields[c], row[c]); !problem.empty())
        throw CsvError(path, line_no, static_cast<int>(c + 1), problem, expected_columns[c]);
    table.rows.push_back(std::move(row));
    table.row_line.push_back(line_no);
  }
  if (!have_header) throw CsvError(path, 0, 0, "empty file (expected header '" + join(expected_columns) + "')");
  if (table.rows.empty()) throw CsvError(path, 0, 0, "no data rows after the header");
  return table;
}

void require_strictly_increasing(const CsvTable& table, const std::string& name) {
  const std::size_t c = table.column_index(name);
  for (std::size_t i = 1; i < table.rows.size(); ++i)
    if (!(table.rows[i][c] > table.rows[i - 1][c]))
      throw CsvError(table.path, table.row_line[i], static_cast<int>(c + 1),
                     "must be strictly increasing (got " + num(table.rows[i][c]) + " after " +
                         num(table.rows[i - 1][c]) + " on line " +
                         std::to_string(table.row_line[i - 1]) + ")",
                     name);
}

void require_non_negative(const CsvTable& table, const std::string& name) {
  const std::size_t c = table.column_index(name);
  for (std::size_t i = 0; i < table.rows.size(); ++i)
    if (table.rows[i][c] < 0.0)
      throw CsvError(table.path, table.row_line[i], static_cast<int>(c + 1),
                     "must be >= 0 (got " + num(table.rows[i][c]) + ")", name);
}

void require_within(const CsvTable& table, double bound) {
  for (std::size_t i = 0; i < table.rows.size(); ++i)
    for (std::size_t c = 0; c < table.rows[i].size(); ++c)
      if (std::fabs(table.rows[i][c]) > bound)
        throw CsvError(table.path, table.row_line[i], static_cast<int>(c + 1),
                       "must be within +-" + format_number(bound) + " (got " + format_number(table.rows[i][c]) + ")",
                       table.header[c]);
}

}  // namespace teleop
