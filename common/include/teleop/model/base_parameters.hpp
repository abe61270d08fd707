#pragma once
// Base parameters of a model linear in theta (Gautier 1990): the independent columns of the
// regressor stacked over random states, by QR with column pivoting, and the regrouping of the
// others onto them. Y theta == Y_b theta_b for every state, with theta_b = reduce(theta).
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "teleop/model/serial_chain.hpp"
#include "teleop/types.hpp"

namespace teleop {

struct BaseParameters {
  std::vector<int> columns;    // independent columns of the full regressor, ascending
  std::vector<int> others;     // the remaining columns, ascending
  Eigen::MatrixXd K;           // columns.size() x others.size(): theta_b = theta[columns] + K theta[others]
  int size() const { return static_cast<int>(columns.size()); }
  /// theta_b from the full theta (length P).
  ParamVec reduce(const ParamVec& theta) const;
  /// Y_b = Y[:, columns]; no allocation (Y_b has the capacity of a RegressorMat).
  void select(const RegressorMat& Y, RegressorMat& Y_b) const;
};

/// How the stacked regressor is sampled and ranked.
struct BaseParameterOptions {
  std::uint64_t seed = 20261215;  // std::mt19937_64 seed of the random states
  int samples = 200;              // random states stacked (each adds n rows)
  double tolerance = 1e-10;       // |R_kk| <= tolerance * |R_00|: column k is dependent
};

/// Fills Y (n x P) at one state (q, qdot, qdot_o, qddot_o).
using RegressorFn = std::function<void(const JointVec& q, const JointVec& qdot, const JointVec& qdot_o,
                                       const JointVec& qddot_o, RegressorMat& Y)>;

/// Any model: n joints, P parameters, states drawn with q in [q_lo, q_hi] (per joint, finite),
/// velocities and accelerations in [-2, 2].
BaseParameters compute_base_parameters(int n, int P, const JointVec& q_lo, const JointVec& q_hi,
                                       const RegressorFn& regressor, const BaseParameterOptions& options = {});

/// A serial chain (q within its limits, [-pi, pi] for continuous joints).
BaseParameters chain_base_parameters(const SerialChain& chain, const BaseParameterOptions& options = {});

}  // namespace teleop
