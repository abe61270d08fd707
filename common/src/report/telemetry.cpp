#include "teleop/report/telemetry.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace teleop {

namespace {

bool has_master(TelemetrySide s) { return s != TelemetrySide::kSlave; }
bool has_slave(TelemetrySide s) { return s != TelemetrySide::kMaster; }

// Visits (name, value) of every column of `side` in order; the single place columns are defined.
template <class F>
void for_each_column(const TelemetryRecord& r, TelemetrySide side, F&& f) {
  // f(name, index, value): index 0 for scalars, 1-based for array elements. No allocation here.
  auto arr = [&](const char* name, const auto& a) {
    for (int i = 0; i < static_cast<int>(a.size()); ++i) f(name, i + 1, a[i]);
  };
  f("t", 0, r.t);
  if (has_master(side)) arr("q_d", r.q_d);
  if (has_master(side)) arr("q_m", r.q_m);
  if (has_slave(side)) arr("q_s", r.q_s);
  if (has_slave(side)) arr("q_m_rx", r.q_m_rx);
  if (has_master(side)) arr("e_pm", r.e_pm);
  if (has_slave(side)) arr("e_ps", r.e_ps);
  if (has_master(side)) arr("tau_hum", r.tau_hum);
  if (has_master(side)) arr("tau_m", r.tau_m);
  if (has_slave(side)) {
    arr("tau_s", r.tau_s);
    arr("tau_ext", r.tau_ext);
    arr("tau_ext_hat", r.tau_ext_hat);
    arr("theta_ext_hat", r.theta_ext_hat);
  }
  if (has_master(side)) arr("theta_ext_rx", r.theta_ext_rx);
  if (has_master(side)) arr("theta_m_hat", r.theta_m_hat);
  if (has_slave(side)) arr("theta_s_hat", r.theta_s_hat);
  if (has_slave(side)) {
    f("delay_fwd_sample", 0, r.delay_fwd_sample);
    f("delay_fwd_eff", 0, r.delay_fwd_eff);
  }
  if (has_master(side)) {
    f("delay_bwd_sample", 0, r.delay_bwd_sample);
    f("delay_bwd_eff", 0, r.delay_bwd_eff);
  }
  // issue 7: velocities, the rendered environment torque and the actuators' energy, for every controller
  if (has_master(side)) arr("qdot_m", r.qdot_m);
  if (has_slave(side)) arr("qdot_s", r.qdot_s);
  if (has_master(side)) arr("tau_fb", r.tau_fb);
  if (has_master(side)) f("E_m", 0, r.E_m);
  if (has_slave(side)) f("E_s", 0, r.E_s);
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
  dst.q_s = s.q_s;
  dst.q_m_rx = s.q_m_rx;
  dst.e_ps = s.e_ps;
  dst.tau_s = s.tau_s;
  dst.tau_ext = s.tau_ext;
  dst.tau_ext_hat = s.tau_ext_hat;
  dst.theta_ext_hat = s.theta_ext_hat;
  dst.theta_s_hat = s.theta_s_hat;
  dst.delay_fwd_sample = s.delay_fwd_sample;
  dst.delay_fwd_eff = s.delay_fwd_eff;
  dst.qdot_s = s.qdot_s;
  dst.E_s = s.E_s;
}

std::vector<std::string> TelemetryWriter::columns(TelemetrySide side, int n, int p) {
  std::vector<std::string> names;
  for_each_column(TelemetryRecord(n, p), side, [&](const char* n, int i, double) {
    names.push_back(i ? std::string(n) + "_" + std::to_string(i) : std::string(n));
  });
  return names;
}

std::vector<double> TelemetryWriter::values(const TelemetryRecord& r, TelemetrySide side) {
  std::vector<double> v;
  for_each_column(r, side, [&](const char*, int, double x) { v.push_back(x); });
  return v;
}

TelemetryWriter::TelemetryWriter(const std::string& path, TelemetrySide side, int n, int p) : side_(side), path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot open telemetry file " + path + ": " + std::strerror(errno));
  const auto names = columns(side, n, p);
  for (std::size_t i = 0; i < names.size(); ++i) std::fprintf(f_, "%s%s", i ? "," : "", names[i].c_str());
  std::fputc('\n', f_);
}

TelemetryWriter::~TelemetryWriter() {
  if (f_) std::fclose(f_);
}

void TelemetryWriter::write(const TelemetryRecord& r) {
  bool first = true;
  for_each_column(r, side_, [&](const char*, int, double v) {
    if (!first) std::fputc(',', f_);
    first = false;
    if (std::isnan(v)) std::fputs("nan", f_);
    else std::fprintf(f_, "%.9g", v);
  });
  std::fputc('\n', f_);
  ++rows_;
}

}  // namespace teleop
