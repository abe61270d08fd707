#pragma once
// Which part of the other port's reported energy a passivity observer may count (TDPN's
// E_own^out(k) <= E_other^in(k - D(k)), passivity_controller.hpp) when one side of the two-port is
// restarted in a running experiment (--join). Each side's E^in is cumulative since its own start,
// so across a restart the two ports' sums no longer describe the same channel:
// - the joining side receives the survivor's E^in of the whole run, most of it already taken out
//   by its predecessor: counted in full, its observer would allow that energy out again;
// - the survivor's E^out is that of the whole run, and the joiner's E^in starts again from 0:
//   counted in full, its observer stays negative until the joiner has put in as much (tdpa: the
//   survivor's passivity controller cuts all output; a surviving slave stops following).
// An epoch is one incarnation of the two-port: from suspend() (the other side's end marker, or this
// side's join) the received energy counts as none and this side's output counts from there; from
// begin(rx) (the first sample of the new incarnation, system/peer_epoch.hpp) the received E^in
// counts from its value in that sample. The observer of an epoch is then
//   W = (E_other^in(received) - E_other^in(first sample)) - (E_own^out - E_own^out(suspend)),
// the TDPN condition of that incarnation alone: the old one's stored energy is given up (dissipated),
// never counted twice. Before any suspend() it is W = E_other^in - E_own^out exactly.
#include "teleop/control/passivity_controller.hpp"
#include "teleop/types.hpp"

namespace teleop {

class EnergyEpoch {
 public:
  using JVec = JointVec;
  explicit EnergyEpoch(int n) : in_base_(JVec::Zero(n)), out_base_(JVec::Zero(n)) {}

  /// The received energy stops counting; this side's output counts from own_out (J per joint).
  void suspend(const JVec& own_out) {
    counts_ = false;
    out_base_ = own_out;
  }
  /// The received energy counts again, from other_in: E_other^in in the epoch's first sample.
  void begin(const JVec& other_in) {
    counts_ = true;
    in_base_ = other_in;
  }
  /// W of the epoch (J per joint) from the received E_other^in and this side's E_own^out.
  JVec observe(const JVec& other_in_received, const JVec& own_out) const {
    const JVec out = own_out - out_base_;
    return counts_ ? PassivityController::observe(other_in_received - in_base_, out)
                   : PassivityController::observe(JVec::Zero(out.size()), out);
  }
  /// False between suspend() and begin(): no sample of the epoch has been used yet.
  bool counting() const { return counts_; }

 private:
  JVec in_base_, out_base_;
  bool counts_ = true;
};

}  // namespace teleop
