#include "teleop/model/base_parameters.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <random>

#include "teleop/model/model_error.hpp"

namespace teleop {

ParamVec BaseParameters::reduce(const ParamVec& theta) const {
  ParamVec out(size());
  for (int r = 0; r < size(); ++r) {
    double x = theta(columns[r]);
    for (std::size_t k = 0; k < others.size(); ++k) x += K(r, static_cast<Eigen::Index>(k)) * theta(others[k]);
    out(r) = x;
  }
  return out;
}

void BaseParameters::select(const RegressorMat& Y, RegressorMat& Y_b) const {
  Y_b.resize(Y.rows(), size());
  for (int r = 0; r < size(); ++r) Y_b.col(r) = Y.col(columns[r]);
}

BaseParameters compute_base_parameters(int n, int P, const JointVec& q_lo, const JointVec& q_hi,
                                       const RegressorFn& regressor, const BaseParameterOptions& options) {
  if (options.samples < 1) throw ModelError("base parameters: samples must be >= 1");
  // W: the regressor stacked over random states (Gautier 1990).
  Eigen::MatrixXd W(static_cast<Eigen::Index>(n) * options.samples, P);
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0), rate(-2.0, 2.0);
  JointVec q(n), qdot(n), qdot_o(n), qddot_o(n);
  RegressorMat Y(n, P);
  for (int s = 0; s < options.samples; ++s) {
    for (int j = 0; j < n; ++j) {
      q(j) = q_lo(j) + (q_hi(j) - q_lo(j)) * unit(rng);
      qdot(j) = rate(rng);
      qdot_o(j) = rate(rng);
      qddot_o(j) = rate(rng);
    }
    regressor(q, qdot, qdot_o, qddot_o, Y);
    W.middleRows(static_cast<Eigen::Index>(n) * s, n) = Y;
  }
  // Rank from the pivoted R's diagonal, relative to its largest entry.
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(W);
  const Eigen::MatrixXd R = qr.matrixR().triangularView<Eigen::Upper>();
  const double r00 = std::abs(R(0, 0));
  int rank = 0;
  while (rank < std::min<Eigen::Index>(W.rows(), P) && std::abs(R(rank, rank)) > options.tolerance * r00) ++rank;
  if (rank == 0) throw ModelError("base parameters: the regressor is zero at every sampled state");

  BaseParameters b;
  const auto& perm = qr.colsPermutation().indices();
  for (int k = 0; k < rank; ++k) b.columns.push_back(perm(k));
  std::sort(b.columns.begin(), b.columns.end());
  for (int c = 0; c < P; ++c)
    if (!std::binary_search(b.columns.begin(), b.columns.end(), c)) b.others.push_back(c);
  // W_others = W_base K: each dependent column regrouped onto the base columns.
  Eigen::MatrixXd W_b(W.rows(), rank), W_o(W.rows(), static_cast<Eigen::Index>(b.others.size()));
  for (int r = 0; r < rank; ++r) W_b.col(r) = W.col(b.columns[r]);
  for (std::size_t k = 0; k < b.others.size(); ++k) W_o.col(static_cast<Eigen::Index>(k)) = W.col(b.others[k]);
  // No dependent column (every parameter is a base one): K is rank x 0, no solve. Eigen's solve
  // of a zero-column right-hand side forms a block at an offset from its null data (UBSan: the
  // config loader's fuzz target reached it through arm.g's base-parameter count).
  if (b.others.empty()) b.K = Eigen::MatrixXd(rank, 0);
  else b.K = W_b.colPivHouseholderQr().solve(W_o);
  // Clean rounding: regrouping coefficients are combinations of the chain's constants.
  for (Eigen::Index r = 0; r < b.K.rows(); ++r)
    for (Eigen::Index c = 0; c < b.K.cols(); ++c)
      if (std::abs(b.K(r, c)) < 1e-12) b.K(r, c) = 0.0;
  return b;
}

BaseParameters chain_base_parameters(const SerialChain& chain, const BaseParameterOptions& options) {
  JointVec lo, hi;
  chain_sample_range(chain, lo, hi);
  ChainData data(chain);
  auto fn = [&](const JointVec& q, const JointVec& qdot, const JointVec& qdot_o, const JointVec& qddot_o,
                RegressorMat& Y) { Y = chain_regressor(chain, data, q, qdot, qdot_o, qddot_o); };
  return compute_base_parameters(chain.n, chain.params(), lo, hi, fn, options);
}

}  // namespace teleop
