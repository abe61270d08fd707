#pragma once
// Energy bookkeeping of one power port of the delayed two-port (time-domain passivity: Ryu, Kwon,
// Hannaford, IEEE TRA 2004; TDPN: Ryu, Artigas, Preusche, Mechatronics 2010). The port effort e is
// the force the arm exerts on the network (power e qdot > 0 flows into the network); it is held
// over the control period, so the period's work is exactly e . (q(k+1) - q(k)). Each joint's work
// goes to E^in when positive and to E^out when negative, so E^in - E^out is the port's energy.
#include <cmath>
#include <stdexcept>

#include "teleop/types.hpp"

namespace teleop {

class PortEnergy {
 public:
  using JVec = JointVec;
  /// n joints, both energies zero.
  explicit PortEnergy(int n) : in_(JVec::Zero(n)), out_(JVec::Zero(n)) {}

  /// Adds one period's work e_j dq_j per joint (e held over the period, dq its displacement).
  void add_work(const JVec& e, const JVec& dq) {
    for (int j = 0; j < in_.size(); ++j) {
      const double w = e(j) * dq(j);
      if (!std::isfinite(w)) throw std::logic_error("PortEnergy: non-finite work (effort or displacement)");
      if (w > 0.0)
        in_(j) += w;
      else
        out_(j) -= w;
    }
  }

  const JVec& in() const { return in_; }    ///< E^in: energy put into the network so far, per joint (J)
  const JVec& out() const { return out_; }  ///< E^out: energy taken out of the network so far, per joint (J)

 private:
  JVec in_, out_;
};

}  // namespace teleop
