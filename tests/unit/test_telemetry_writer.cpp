// TelemetryWriter (report/telemetry.hpp): the background formatting writes the same bytes as the
// inline one, across many blocks and for any n, P; a failed write is reported by close().
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "scratch_dir.hpp"
#include "teleop/report/telemetry.hpp"
#include "unit_shared.hpp"

namespace {

using teleop::TelemetryRecord;
using teleop::TelemetrySide;
using teleop::TelemetryWriter;
namespace fs = std::filesystem;

using teleop::test::read_file;

// Row k: every column a different value (some NaN, some tiny, some negative).
TelemetryRecord row(int n, int p, int k) {
  TelemetryRecord r(n, p);
  r.t = 0.01 * k;
  double x = 1.0 + k;
  for (auto* v : {&r.q_d, &r.q_m, &r.e_pm, &r.tau_hum, &r.tau_m, &r.q_s, &r.q_m_rx, &r.e_ps, &r.tau_s, &r.tau_ext,
                  &r.tau_ext_hat, &r.qdot_m, &r.qdot_s, &r.tau_fb})
    for (int i = 0; i < n; ++i) (*v)[i] = (x *= -1.37) * 1e-7;
  for (int i = 0; i < p; ++i) r.theta_m_hat[i] = r.theta_s_hat[i] = std::sin(k + i) * 1e3;
  r.theta_ext_hat = {1.0 / (k + 1), 2.0, k % 7 == 0 ? TelemetryRecord::kNaN : -3.0};
  r.delay_fwd_sample = 0.5 + 1e-9 * k;
  r.E_m = -k * 1e-5;
  return r;
}

void write_rows(const fs::path& path, TelemetryWriter::Formatting f, int n, int p, int rows) {
  TelemetryWriter w(path.string(), TelemetrySide::kBoth, n, p, f);
  for (int k = 0; k < rows; ++k) {
    const TelemetryRecord r = row(n, p, k);
    w.write(r);
  }
  EXPECT_EQ(w.rows(), static_cast<std::uint64_t>(rows));
  w.close();
}

TEST(TelemetryWriter, BackgroundFormattingWritesTheInlineBytes) {
  const teleop::test::ScratchDir scratch("telemetry_writer");
  const fs::path& dir = scratch.path();
  for (const auto& [n, p, rows] : {std::tuple{2, 5, 3000}, std::tuple{7, 70, 1500}, std::tuple{1, 1, 1}, std::tuple{2, 5, 0}}) {
    write_rows(dir / "inline.csv", TelemetryWriter::Formatting::kInline, n, p, rows);
    write_rows(dir / "background.csv", TelemetryWriter::Formatting::kBackground, n, p, rows);
    const std::string a = read_file(dir / "inline.csv"), b = read_file(dir / "background.csv");
    EXPECT_EQ(a, b) << "n = " << n << ", P = " << p;
    std::size_t lines = 0;
    for (char c : a) lines += c == '\n';
    EXPECT_EQ(lines, static_cast<std::size_t>(rows) + 1) << "n = " << n;
  }
}

// The file is the header (columns()) and, per row, printf's "%.9g" of values() ("nan" for NaN),
// comma-separated: built here with snprintf, for both formattings and enough rows for many flushes.
TEST(TelemetryWriter, FileIsTheHeaderAndPrintfG9OfEveryValue) {
  const teleop::test::ScratchDir scratch("telemetry_printf");
  const fs::path& dir = scratch.path();
  for (const auto& [n, p, rows] : {std::tuple{2, 5, 2500}, std::tuple{7, 70, 400}}) {
    std::string expected;
    const auto names = TelemetryWriter::columns(TelemetrySide::kBoth, n, p);
    for (std::size_t i = 0; i < names.size(); ++i) expected += (i ? "," : "") + names[i];
    expected += "\n";
    for (int k = 0; k < rows; ++k) {
      const auto values = TelemetryWriter::values(row(n, p, k), TelemetrySide::kBoth);
      for (std::size_t i = 0; i < values.size(); ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.9g", values[i]);
        expected += (i ? "," : "") + std::string(std::isnan(values[i]) ? "nan" : buf);
      }
      expected += "\n";
    }
    for (auto f : {TelemetryWriter::Formatting::kInline, TelemetryWriter::Formatting::kBackground}) {
      write_rows(dir / "t.csv", f, n, p, rows);
      EXPECT_EQ(read_file(dir / "t.csv"), expected) << "n = " << n << ", P = " << p;
    }
    EXPECT_GT(expected.size(), 2u << 16) << "fewer bytes than the writer's buffer holds";
  }
}

TEST(TelemetryWriter, CloseReportsAFullDisk) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  for (auto f : {TelemetryWriter::Formatting::kInline, TelemetryWriter::Formatting::kBackground}) {
    TelemetryWriter w("/dev/full", TelemetrySide::kBoth, 2, 5, f);
    for (int k = 0; k < 2000; ++k) w.write(row(2, 5, k));
    try {
      w.close();
      ADD_FAILURE() << "close() did not report the failed write";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
    }
    EXPECT_THROW(w.write(row(2, 5, 0)), std::logic_error);  // no row after close()
  }
}

}  // namespace

namespace {
// pack_side (the fault log's per-tick gather) and assign_values write and read the values in the
// order of columns(side), the same values as values(): every field distinct, for two n, P.
TEST(TelemetryWriter, PackSideIsValuesInColumnOrderAndAssignValuesInvertsIt) {
  for (const auto& [n, p] : {std::pair<int, int>{2, 5}, {2, 3}, {7, 10}}) {
    TelemetryRecord r = row(n, p, 3);
    r.theta_ext_rx = {7.0, 8.0, 9.0};
    r.delay_fwd_eff = 0.25;
    r.delay_bwd_sample = 0.125;
    r.delay_bwd_eff = 0.0625;
    r.E_s = 4.5;
    for (const TelemetrySide side : {TelemetrySide::kMaster, TelemetrySide::kSlave}) {
      const std::vector<double> expect = TelemetryWriter::values(r, side);
      ASSERT_EQ(expect.size(), TelemetryWriter::columns(side, n, p).size());
      std::vector<double> got(expect.size() + 1, -1.0);
      EXPECT_EQ(TelemetryWriter::pack_side(r, side, got.data()), expect.size());
      EXPECT_EQ(got.back(), -1.0);  // nothing past the side's columns
      for (std::size_t i = 0; i < expect.size(); ++i)
        EXPECT_TRUE(got[i] == expect[i] || (std::isnan(got[i]) && std::isnan(expect[i]))) << "column " << i;
      TelemetryRecord back(n, p);
      EXPECT_EQ(TelemetryWriter::assign_values(back, side, got.data(), expect.size()), expect.size());
      const std::vector<double> again = TelemetryWriter::values(back, side);
      for (std::size_t i = 0; i < expect.size(); ++i)
        EXPECT_TRUE(again[i] == expect[i] || (std::isnan(again[i]) && std::isnan(expect[i]))) << "column " << i;
    }
    double out[8];
    EXPECT_THROW(TelemetryWriter::pack_side(r, TelemetrySide::kBoth, out), std::invalid_argument);
  }
}
}  // namespace
