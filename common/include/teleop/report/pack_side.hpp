#pragma once
// One side's telemetry columns of a row, packed in the order of TelemetryWriter::columns(side):
// the fault log's per-tick gather (SafetySupervisor) and TelemetryWriter::pack_side. Inline, so
// the log's row is packed without a call; N and P fixed at compile time where the caller knows them.
#include <stdexcept>

#include "teleop/report/packed_values.hpp"
#include "teleop/report/telemetry.hpp"

namespace teleop {

/// One side's columns (S = kMaster or kSlave, fixed at compile time: the fault log knows its side).
/// N > 0: r has N joints, P > 0: P parameters (else r.joints(), r.params()); every per-joint
/// vector of the side has r.joints() entries and its theta r.params(). Returns out + the count.
template <int N, int P, TelemetrySide S>
inline double* pack_side_s(const TelemetryRecord& r, double* out) {
  // for_each_column's order of one side's columns, written out (the fault log packs a row a tick):
  // 330 instructions per closed-loop step fewer than visiting for_each_column (callgrind, session 10);
  // each vector by its own call with n and P fixed (the two-link row: every copy unrolled), 2 x 69
  // fewer again (session 11). TelemetryWriter.PackSideIsValuesInColumnOrderAndAssignValuesInvertsIt
  // keeps the two orders equal.
  static_assert(S != TelemetrySide::kBoth, "pack_side_s: one side");
  const int n = N > 0 ? N : r.joints(), p = P > 0 ? P : r.params();
  double* d = out;
  *d++ = r.t;
  if constexpr (S == TelemetrySide::kMaster) {
    d = pack_values<N>(d, r.q_d, n);
    d = pack_values<N>(d, r.q_m, n);
    d = pack_values<N>(d, r.e_pm, n);
    d = pack_values<N>(d, r.tau_hum, n);
    d = pack_values<N>(d, r.tau_m, n);
    d = pack_values<3>(d, r.theta_ext_rx, 3);
    d = pack_values<P>(d, r.theta_m_hat, p);
    *d++ = r.delay_bwd_sample;
    *d++ = r.delay_bwd_eff;
    d = pack_values<N>(d, r.qdot_m, n);
    d = pack_values<N>(d, r.tau_fb, n);
    *d++ = r.E_m;
  } else {
    d = pack_values<N>(d, r.q_s, n);
    d = pack_values<N>(d, r.q_m_rx, n);
    d = pack_values<N>(d, r.e_ps, n);
    d = pack_values<N>(d, r.tau_s, n);
    d = pack_values<N>(d, r.tau_ext, n);
    d = pack_values<N>(d, r.tau_ext_hat, n);
    d = pack_values<3>(d, r.theta_ext_hat, 3);
    d = pack_values<P>(d, r.theta_s_hat, p);
    *d++ = r.delay_fwd_sample;
    *d++ = r.delay_fwd_eff;
    d = pack_values<N>(d, r.qdot_s, n);
    *d++ = r.E_s;
  }
  return d;
}

/// pack_side_s with the side at run time (kBoth: std::invalid_argument).
template <int N, int P>
inline double* pack_side_n(const TelemetryRecord& r, TelemetrySide side, double* out) {
  if (side == TelemetrySide::kMaster) return pack_side_s<N, P, TelemetrySide::kMaster>(r, out);
  if (side == TelemetrySide::kSlave) return pack_side_s<N, P, TelemetrySide::kSlave>(r, out);
  throw std::invalid_argument("TelemetryWriter::pack_side: one side, not both");
}

/// pack_side_n with N and P picked from the row: (2, 5) the two-link arm, (2, run time), run time.
inline double* pack_side_of(const TelemetryRecord& r, TelemetrySide side, double* out) {
  if (r.joints() == 2) return r.params() == 5 ? pack_side_n<2, 5>(r, side, out) : pack_side_n<2, 0>(r, side, out);
  return pack_side_n<0, 0>(r, side, out);
}

}  // namespace teleop
