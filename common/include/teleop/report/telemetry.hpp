#pragma once
// One telemetry row of the closed loop and its CSV columns (shared by teleop_sim and the nodes).
// Joint and parameter indices in column names are 1-based, as in the thesis.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "teleop/types.hpp"

namespace teleop {

/// Per-joint columns have n entries (the arm model's joints), theta columns P (its params()); both
/// fixed at construction, in capacity-bounded vectors, so copying a row never allocates.
struct TelemetryRecord {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  using J = JointVec;
  TelemetryRecord() = default;
  /// Every column NaN: n per-joint entries, P entries per theta.
  TelemetryRecord(int n, int p);
  /// Field by field with assign_bounded (util/bounded_copy.hpp): rows are copied every tick.
  TelemetryRecord(const TelemetryRecord& o) { *this = o; }
  TelemetryRecord& operator=(const TelemetryRecord& o);
  int joints() const { return static_cast<int>(q_m.size()); }
  int params() const { return static_cast<int>(theta_m_hat.size()); }
  double t = kNaN;
  // master side
  J q_d, q_m, e_pm, tau_hum, tau_m;
  std::array<double, 3> theta_ext_rx{kNaN, kNaN, kNaN};
  ParamVec theta_m_hat;
  double delay_bwd_sample = kNaN, delay_bwd_eff = kNaN;
  J qdot_m;
  J tau_fb;           ///< the environment torque the operator is made to feel (each controller says which)
  double E_m = kNaN;  ///< energy the master's actuators have delivered to the arm, integral of tau . qdot (J)
  // slave side
  J q_s, q_m_rx, e_ps, tau_s, tau_ext, tau_ext_hat;
  std::array<double, 3> theta_ext_hat{kNaN, kNaN, kNaN};
  ParamVec theta_s_hat;
  double delay_fwd_sample = kNaN, delay_fwd_eff = kNaN;
  J qdot_s;
  double E_s = kNaN;  ///< energy the slave's actuators have delivered to the arm (J); E_m + E_s <= 0 when passive
};

/// Copy the slave side's columns of `slave` into `dst` (the simulator joins both sides' rows).
void take_slave_columns(TelemetryRecord& dst, const TelemetryRecord& slave);
/// Copy t and the master side's columns of `master` into `dst`.
void take_master_columns(TelemetryRecord& dst, const TelemetryRecord& master);

/// Which columns a writer emits.
enum class TelemetrySide { kMaster, kSlave, kBoth };

/// Copy the columns a writer of `side` emits (kBoth: the whole row).
void take_columns(TelemetryRecord& dst, const TelemetryRecord& src, TelemetrySide side);

namespace report_detail {
class RowBlocks;
}

/// Streams decimated rows to a CSV file. The file is opened (and its header written) at construction.
class TelemetryWriter {
 public:
  /// kInline: write() formats the row and hands it to stdio. kBackground: write() copies the row's
  /// values, and a thread of the writer formats and writes them (the simulator: its loop does not
  /// wait for the text); the file's bytes are the same.
  enum class Formatting { kInline, kBackground };
  /// n joints, P parameters: the columns name_1..name_n and theta_*_1..theta_*_P.
  TelemetryWriter(const std::string& path, TelemetrySide side, int n, int p, Formatting formatting = Formatting::kInline);
  /// close(), with a write error ignored (call close() to see it).
  ~TelemetryWriter();
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;

  void write(const TelemetryRecord& r);
  /// One row with the master's columns (and t) from `master`, the slave's from `slave`: the
  /// simulator writes its two loop cores' rows by reference, without joining them.
  void write(const TelemetryRecord& master, const TelemetryRecord& slave);
  /// Writes every row, closes the file; throws std::runtime_error naming the file if a write
  /// failed (a full disk). No write() after it. Idempotent.
  void close();
  /// Column names in order, for this side (header of the file).
  static std::vector<std::string> columns(TelemetrySide side, int n, int p);
  /// The row's values in the order of columns(side) (for reports such as the fault log).
  static std::vector<double> values(const TelemetryRecord& r, TelemetrySide side);
  /// The same into out[0, max) without allocating; returns the row's number of values (those past
  /// max are not written).
  static std::size_t values(const TelemetryRecord& r, TelemetrySide side, double* out, std::size_t max);
  /// values(r, side, out, max) for one side (kMaster or kSlave) of a row whose every per-joint vector
  /// has r.joints() entries and both theta vectors r.params(), without the per-value checks: for a
  /// row a tick. out holds columns(side, n, p).size() values; returns how many were written.
  static std::size_t pack_side(const TelemetryRecord& r, TelemetrySide side, double* out);
  /// The inverse: the columns of `side` of r (sized n, P beforehand) from values[0, count) in the
  /// order of columns(side); returns the row's number of values (those past count are left).
  static std::size_t assign_values(TelemetryRecord& r, TelemetrySide side, const double* values, std::size_t count);
  std::uint64_t rows() const { return rows_; }

 private:
  static constexpr std::size_t kMaxNumberChars = 32;  // "-1.23456789e-308," is 16; format_g9 needs 24
  /// The file's buffer: one write(2) each time it fills (a 60 s Case 1: ~60 writes of 3.7 MB).
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 16;
  void gather(const TelemetryRecord& master, const TelemetryRecord& slave, double* row) const;
  void format_rows(const double* values, std::size_t rows);  // text of the rows, to the buffer
  void append(const char* text, std::size_t size);  // to the buffer, through flush()
  void flush();  // the buffer to the file; the first error is kept for close()
  int fd_ = -1;
  int write_errno_ = 0;  // of the first failed write, 0 if none
  std::size_t columns_ = 0;
  std::unique_ptr<char[]> buffer_;  // not zero-filled: pages are touched as they are written
  std::size_t buffer_capacity_ = 0, buffer_used_ = 0;
  std::vector<double> row_;   // kInline: the row's values
  std::unique_ptr<report_detail::RowBlocks> blocks_;  // kBackground
  TelemetrySide side_;
  std::uint64_t rows_ = 0;
  std::string path_;
};

}  // namespace teleop
