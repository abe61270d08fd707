#include "teleop/report/telemetry.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fcntl.h>
#include <unistd.h>

#include "row_blocks.hpp"
#include "teleop/io/format_g9.hpp"
#include "teleop/report/pack_side.hpp"
#include "teleop/report/packed_values.hpp"
#include "teleop/util/bounded_copy.hpp"

namespace teleop {

namespace {

bool has_master(TelemetrySide s) { return s != TelemetrySide::kSlave; }
bool has_slave(TelemetrySide s) { return s != TelemetrySide::kMaster; }

// Visits (name, value) of every column of `side` in order; the single place columns are defined.
// The master's columns (and t) come from m, the slave's from s (the same row, or the two loop
// cores' rows in the simulator). R is TelemetryRecord or const TelemetryRecord: f may write the values.
template <class R, class F>
void for_each_column(R& m, R& s, TelemetrySide side, F&& f) {
  // f(name, index, value): index 0 for scalars, 1-based for array elements. No allocation here.
  auto arr = [&](const char* name, auto& a) {
    for (int i = 0; i < static_cast<int>(a.size()); ++i) f(name, i + 1, a[i]);
  };
  f("t", 0, m.t);
  if (has_master(side)) arr("q_d", m.q_d);
  if (has_master(side)) arr("q_m", m.q_m);
  if (has_slave(side)) arr("q_s", s.q_s);
  if (has_slave(side)) arr("q_m_rx", s.q_m_rx);
  if (has_master(side)) arr("e_pm", m.e_pm);
  if (has_slave(side)) arr("e_ps", s.e_ps);
  if (has_master(side)) arr("tau_hum", m.tau_hum);
  if (has_master(side)) arr("tau_m", m.tau_m);
  if (has_slave(side)) {
    arr("tau_s", s.tau_s);
    arr("tau_ext", s.tau_ext);
    arr("tau_ext_hat", s.tau_ext_hat);
    arr("theta_ext_hat", s.theta_ext_hat);
  }
  if (has_master(side)) arr("theta_ext_rx", m.theta_ext_rx);
  if (has_master(side)) arr("theta_m_hat", m.theta_m_hat);
  if (has_slave(side)) arr("theta_s_hat", s.theta_s_hat);
  if (has_slave(side)) {
    f("delay_fwd_sample", 0, s.delay_fwd_sample);
    f("delay_fwd_eff", 0, s.delay_fwd_eff);
  }
  if (has_master(side)) {
    f("delay_bwd_sample", 0, m.delay_bwd_sample);
    f("delay_bwd_eff", 0, m.delay_bwd_eff);
  }
  // issue 7: velocities, the rendered environment torque and the actuators' energy, for every controller
  if (has_master(side)) arr("qdot_m", m.qdot_m);
  if (has_slave(side)) arr("qdot_s", s.qdot_s);
  if (has_master(side)) arr("tau_fb", m.tau_fb);
  if (has_master(side)) f("E_m", 0, m.E_m);
  if (has_slave(side)) f("E_s", 0, s.E_s);
}

}  // namespace

TelemetryRecord::TelemetryRecord(int n, int p)
    : q_d(J::Constant(n, kNaN)),
      q_m(J::Constant(n, kNaN)),
      e_pm(J::Constant(n, kNaN)),
      tau_hum(J::Constant(n, kNaN)),
      tau_m(J::Constant(n, kNaN)),
      theta_m_hat(ParamVec::Constant(p, kNaN)),
      qdot_m(J::Constant(n, kNaN)),
      tau_fb(J::Constant(n, kNaN)),
      q_s(J::Constant(n, kNaN)),
      q_m_rx(J::Constant(n, kNaN)),
      e_ps(J::Constant(n, kNaN)),
      tau_s(J::Constant(n, kNaN)),
      tau_ext(J::Constant(n, kNaN)),
      tau_ext_hat(J::Constant(n, kNaN)),
      theta_s_hat(ParamVec::Constant(p, kNaN)),
      qdot_s(J::Constant(n, kNaN)) {}

void take_slave_columns(TelemetryRecord& dst, const TelemetryRecord& s) {
  assign_bounded(dst.q_s, s.q_s);
  assign_bounded(dst.q_m_rx, s.q_m_rx);
  assign_bounded(dst.e_ps, s.e_ps);
  assign_bounded(dst.tau_s, s.tau_s);
  assign_bounded(dst.tau_ext, s.tau_ext);
  assign_bounded(dst.tau_ext_hat, s.tau_ext_hat);
  dst.theta_ext_hat = s.theta_ext_hat;
  assign_bounded(dst.theta_s_hat, s.theta_s_hat);
  dst.delay_fwd_sample = s.delay_fwd_sample;
  dst.delay_fwd_eff = s.delay_fwd_eff;
  assign_bounded(dst.qdot_s, s.qdot_s);
  dst.E_s = s.E_s;
}

// Every field once: t and the master's in take_master_columns, the slave's in take_slave_columns.
// RecordLayout is the struct member by member: a field added to TelemetryRecord stops the build
// here until it is copied too.
namespace {
struct RecordLayout {
  double t;
  JointVec q_d, q_m, e_pm, tau_hum, tau_m;
  std::array<double, 3> theta_ext_rx;
  ParamVec theta_m_hat;
  double delay_bwd_sample, delay_bwd_eff;
  JointVec qdot_m, tau_fb;
  double E_m;
  JointVec q_s, q_m_rx, e_ps, tau_s, tau_ext, tau_ext_hat;
  std::array<double, 3> theta_ext_hat;
  ParamVec theta_s_hat;
  double delay_fwd_sample, delay_fwd_eff;
  JointVec qdot_s;
  double E_s;
};
}  // namespace
static_assert(sizeof(TelemetryRecord) == sizeof(RecordLayout),
              "TelemetryRecord gained or lost a field: update take_master_columns or take_slave_columns");

void take_master_columns(TelemetryRecord& dst, const TelemetryRecord& m) {
  dst.t = m.t;
  assign_bounded(dst.q_d, m.q_d);
  assign_bounded(dst.q_m, m.q_m);
  assign_bounded(dst.e_pm, m.e_pm);
  assign_bounded(dst.tau_hum, m.tau_hum);
  assign_bounded(dst.tau_m, m.tau_m);
  dst.theta_ext_rx = m.theta_ext_rx;
  assign_bounded(dst.theta_m_hat, m.theta_m_hat);
  dst.delay_bwd_sample = m.delay_bwd_sample;
  dst.delay_bwd_eff = m.delay_bwd_eff;
  assign_bounded(dst.qdot_m, m.qdot_m);
  assign_bounded(dst.tau_fb, m.tau_fb);
  dst.E_m = m.E_m;
}

void take_columns(TelemetryRecord& dst, const TelemetryRecord& src, TelemetrySide side) {
  if (has_master(side)) take_master_columns(dst, src);
  else dst.t = src.t;
  if (has_slave(side)) take_slave_columns(dst, src);
}

TelemetryRecord& TelemetryRecord::operator=(const TelemetryRecord& o) {
  if (this == &o) return *this;
  take_master_columns(*this, o);
  take_slave_columns(*this, o);
  return *this;
}

std::vector<std::string> TelemetryWriter::columns(TelemetrySide side, int n, int p) {
  std::vector<std::string> names;
  const TelemetryRecord nan_row(n, p);
  for_each_column(nan_row, nan_row, side, [&](const char* n, int i, double) {
    names.push_back(i ? std::string(n) + "_" + std::to_string(i) : std::string(n));
  });
  return names;
}

std::vector<double> TelemetryWriter::values(const TelemetryRecord& r, TelemetrySide side) {
  std::vector<double> v;
  for_each_column(r, r, side, [&](const char*, int, double x) { v.push_back(x); });
  return v;
}

std::size_t TelemetryWriter::values(const TelemetryRecord& r, TelemetrySide side, double* out, std::size_t max) {
  std::size_t i = 0;
  for_each_column(r, r, side, [&](const char*, int, double x) {
    if (i < max) out[i] = x;
    ++i;
  });
  return i;
}

std::size_t TelemetryWriter::pack_side(const TelemetryRecord& r, TelemetrySide side, double* out) {
  return static_cast<std::size_t>(pack_side_of(r, side, out) - out);
}

std::size_t TelemetryWriter::assign_values(TelemetryRecord& r, TelemetrySide side, const double* values,
                                           std::size_t count) {
  std::size_t i = 0;
  for_each_column(r, r, side, [&](const char*, int, double& x) {
    if (i < count) x = values[i];
    ++i;
  });
  return i;
}

TelemetryWriter::TelemetryWriter(const std::string& path, TelemetrySide side, int n, int p, Formatting formatting)
    : side_(side), path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw std::runtime_error("cannot open telemetry file " + path + ": " + std::strerror(errno));
  const auto names = columns(side, n, p);
  columns_ = names.size();
  buffer_capacity_ = std::max(kBufferBytes, 2 * columns_ * kMaxNumberChars);  // room for a row, always
  buffer_.reset(new char[buffer_capacity_]);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) append(",", 1);
    append(names[i].data(), names[i].size());
  }
  append("\n", 1);
  row_.resize(columns_);
  if (formatting == Formatting::kBackground)
    blocks_ = std::make_unique<report_detail::RowBlocks>(
        columns_, [this](const double* values, std::size_t rows) { format_rows(values, rows); });
}

TelemetryWriter::~TelemetryWriter() {
  try {
    close();
  } catch (const std::exception&) {  // the owner that wants the error calls close() itself
  }
}

void TelemetryWriter::close() {
  if (fd_ < 0) return;
  std::string error;
  try {
    if (blocks_) blocks_->finish();
  } catch (const std::exception& e) {
    error = e.what();
  }
  blocks_.reset();
  flush();
  if (::close(fd_) != 0 && write_errno_ == 0) write_errno_ = errno;
  fd_ = -1;
  if (error.empty() && write_errno_ != 0)
    error = "cannot write telemetry file " + path_ + ": " + std::strerror(write_errno_);
  if (!error.empty()) throw std::runtime_error(error);
}

void TelemetryWriter::append(const char* text, std::size_t size) {
  while (size > 0) {
    if (buffer_used_ == buffer_capacity_) flush();
    const std::size_t n = std::min(size, buffer_capacity_ - buffer_used_);
    std::memcpy(buffer_.get() + buffer_used_, text, n);
    buffer_used_ += n;
    text += n;
    size -= n;
  }
}

void TelemetryWriter::flush() {
  const char* p = buffer_.get();
  std::size_t left = buffer_used_;
  buffer_used_ = 0;
  while (left > 0 && write_errno_ == 0) {  // after a failure the rows are dropped: close() reports it
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      write_errno_ = n < 0 ? errno : EIO;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void TelemetryWriter::write(const TelemetryRecord& r) { write(r, r); }

void TelemetryWriter::gather(const TelemetryRecord& master, const TelemetryRecord& slave, double* row) const {
  std::size_t i = 0;
  for_each_column(master, slave, side_, [&](const char*, int, double v) {
    if (i == columns_)  // a row with more columns than the header
      throw std::logic_error("telemetry row for " + path_ + " has more columns than its header");
    row[i++] = v;
  });
  if (i != columns_)
    throw std::logic_error("telemetry row for " + path_ + " has " + std::to_string(i) + " columns, its header " +
                           std::to_string(columns_));
}

void TelemetryWriter::write(const TelemetryRecord& master, const TelemetryRecord& slave) {
  if (fd_ < 0) throw std::logic_error("telemetry file " + path_ + " written after close()");
  if (blocks_) {
    gather(master, slave, blocks_->next_row());
  } else {
    gather(master, slave, row_.data());
    format_rows(row_.data(), 1);
  }
  ++rows_;
}

void TelemetryWriter::format_rows(const double* values, std::size_t rows) {
  const std::size_t row_chars = columns_ * kMaxNumberChars;  // at most, with format_g9's 24 bytes of room
  for (std::size_t r = 0; r < rows; ++r) {
    if (buffer_capacity_ - buffer_used_ < row_chars) flush();
    char* const start = buffer_.get() + buffer_used_;
    char* p = start;
    for (std::size_t c = 0; c < columns_; ++c) {
      const double v = *values++;
      if (std::isnan(v)) {
        std::memcpy(p, "nan,", 4);
        p += 4;
      } else {
        p = format_g9(p, v);  // printf's %.9g
        *p++ = ',';
      }
    }
    p[-1] = '\n';  // every row has the column t
    buffer_used_ += static_cast<std::size_t>(p - start);
  }
}

}  // namespace teleop
