#include "teleop/model/serial_chain.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <cassert>
#include <cmath>
#include <limits>
#include <random>

namespace teleop {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using LinkRegressor = Eigen::Matrix<double, 6, kLinkInertialParams>;

Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

// Rotation by angle q about the unit axis a (Rodrigues).
Mat3 rotation(const Vec3& a, double q) {
  double s, c;
  ::sincos(q, &s, &c);
  const Mat3 A = skew(a);
  return Mat3::Identity() + s * A + (1.0 - c) * A * A;
}

// Motion vector of the parent frame -> joint frame (R, p: pose of the joint frame in the parent).
Spatial motion_to_child(const Mat3& R, const Vec3& p, const Spatial& m) {
  Spatial out;
  out.head<3>() = R.transpose() * m.head<3>();
  out.tail<3>() = R.transpose() * (m.tail<3>() + m.head<3>().cross(p));
  return out;
}

// Force vector of the joint frame -> parent frame (the transpose of motion_to_child).
Spatial force_to_parent(const Mat3& R, const Vec3& p, const Spatial& f) {
  Spatial out;
  out.tail<3>() = R * f.tail<3>();
  out.head<3>() = R * f.head<3>() + p.cross(out.tail<3>());
  return out;
}

// v x m (motion cross product) and v x* f (force cross product), Featherstone (2.31), (2.32).
Spatial cross_motion(const Spatial& v, const Spatial& m) {
  Spatial out;
  out.head<3>() = v.head<3>().cross(m.head<3>());
  out.tail<3>() = v.head<3>().cross(m.tail<3>()) + v.tail<3>().cross(m.head<3>());
  return out;
}
Spatial cross_force(const Spatial& v, const Spatial& f) {
  Spatial out;
  out.head<3>() = v.head<3>().cross(f.head<3>()) + v.tail<3>().cross(f.tail<3>());
  out.tail<3>() = v.head<3>().cross(f.tail<3>());
  return out;
}

// I(pi_i) x for the spatial inertia about the frame origin: n = Ibar w + h x u, f = m u + w x h.
Spatial apply_inertia(const ParamVec& pi, int i, const Spatial& x) {
  const int o = kLinkInertialParams * i;
  const double m = pi(o);
  const Vec3 h(pi(o + 1), pi(o + 2), pi(o + 3));
  Mat3 I;
  I << pi(o + 4), pi(o + 5), pi(o + 6), pi(o + 5), pi(o + 7), pi(o + 8), pi(o + 6), pi(o + 8), pi(o + 9);
  const Vec3 w = x.head<3>(), u = x.tail<3>();
  Spatial out;
  out.head<3>() = I * w + h.cross(u);
  out.tail<3>() = m * u + w.cross(h);
  return out;
}

// K(x): the 6 x 10 matrix with I(pi_i) x = K(x) pi_i.
LinkRegressor inertia_regressor(const Spatial& x) {
  const Vec3 w = x.head<3>(), u = x.tail<3>();
  LinkRegressor K = LinkRegressor::Zero();
  K.block<3, 3>(0, 1) = -skew(u);
  K.block<3, 6>(0, 4) << w.x(), w.y(), w.z(), 0.0, 0.0, 0.0,  //
      0.0, w.x(), 0.0, w.y(), w.z(), 0.0,                     //
      0.0, 0.0, w.x(), 0.0, w.y(), w.z();
  K.block<3, 1>(3, 0) = u;
  K.block<3, 3>(3, 1) = skew(w);
  return K;
}

void set_configuration(const SerialChain& chain, ChainData& d, const JointVec& q) {
  assert(q.size() == chain.n);
  for (int i = 0; i < chain.n; ++i) d.R[i] = chain.R0[i] * rotation(chain.axis[i], q(i));
}

// Forward pass of the two-velocity recursion (Niemeyer & Slotine 1991): body velocity v_i (qdot),
// reference velocity v_o,i (qdot_o) and reference acceleration a_o,i (qddot_o; -g at the base).
void forward_pass(const SerialChain& chain, ChainData& d, const JointVec& qdot, const JointVec& qdot_o,
                  const JointVec& qddot_o, bool with_gravity) {
  assert(qdot.size() == chain.n && qdot_o.size() == chain.n && qddot_o.size() == chain.n);
  Spatial v = Spatial::Zero(), v_o = Spatial::Zero(), a_o = Spatial::Zero();
  if (with_gravity) a_o.tail<3>() = -chain.gravity;
  for (int i = 0; i < chain.n; ++i) {
    Spatial s = Spatial::Zero();
    s.head<3>() = chain.axis[i];
    v = motion_to_child(d.R[i], chain.p0[i], v) + s * qdot(i);
    v_o = motion_to_child(d.R[i], chain.p0[i], v_o) + s * qdot_o(i);
    a_o = motion_to_child(d.R[i], chain.p0[i], a_o) + s * qddot_o(i) + cross_motion(v, s * qdot_o(i));
    d.v[i] = v;
    d.v_o[i] = v_o;
    d.a_o[i] = a_o;
  }
}

// One recursion with pi: f_i = I a_o + B(I, v) v_o, B = (v x* I + I v x + (I v) xbar) / 2, skew and
// B v = v x* I v (the Christoffel-consistent body term, Echeandia & Wensing 2021); tau_i = s_i' f_i.
void inverse_pass(const SerialChain& chain, ChainData& d, const JointVec& qdot, const JointVec& qdot_o,
                  const JointVec& qddot_o, const ParamVec& pi, bool with_gravity, JointVec& tau) {
  forward_pass(chain, d, qdot, qdot_o, qddot_o, with_gravity);
  for (int i = 0; i < chain.n; ++i) {
    const Spatial& v = d.v[i];
    const Spatial& v_o = d.v_o[i];
    d.f[i] = apply_inertia(pi, i, d.a_o[i]) +
             0.5 * (cross_force(v, apply_inertia(pi, i, v_o)) - apply_inertia(pi, i, cross_motion(v, v_o)) +
                    cross_force(v_o, apply_inertia(pi, i, v)));
  }
  tau.resize(chain.n);
  for (int i = chain.n - 1; i >= 0; --i) {
    tau(i) = chain.axis[i].dot(d.f[i].head<3>());
    if (i > 0) d.f[i - 1] += force_to_parent(d.R[i], chain.p0[i], d.f[i]);
  }
}

}  // namespace

ChainData::ChainData(const SerialChain& chain) : ldlt(chain.n) {  // sized here: no move of an unfactored LDLT
  const int n = chain.n;
  zero = JointVec::Zero(n);
  unit = JointVec::Zero(n);
  tau = JointVec::Zero(n);
  g = JointVec::Zero(n);
  qddot = JointVec::Zero(n);
  rhs = JointVec::Zero(n);
  M = JointMat::Zero(n, n);
  C = JointMat::Zero(n, n);
  Y = RegressorMat::Zero(n, chain.params());
  for (int i = 0; i < kMaxJoints; ++i) {
    R[i].setIdentity();
    v[i].setZero();
    v_o[i].setZero();
    a_o[i].setZero();
    f[i].setZero();
  }
  A.setZero();
  F.setZero();
}

const RegressorMat& chain_regressor(const SerialChain& chain, ChainData& d, const JointVec& q,
                                    const JointVec& qdot, const JointVec& qdot_o, const JointVec& qddot_o) {
  set_configuration(chain, d, q);
  forward_pass(chain, d, qdot, qdot_o, qddot_o, true);
  const int n = chain.n;
  d.Y.setZero(n, chain.params());
  for (int i = 0; i < n; ++i) {
    const Spatial& v = d.v[i];
    const Spatial& v_o = d.v_o[i];
    // f_i = A_i pi_i: the force of inverse_pass, linear in link i's 10 parameters.
    LinkRegressor Kv = inertia_regressor(v), Kvo = inertia_regressor(v_o);
    d.A = inertia_regressor(d.a_o[i]) - 0.5 * inertia_regressor(cross_motion(v, v_o));
    for (int c = 0; c < kLinkInertialParams; ++c)
      d.A.col(c) += 0.5 * (cross_force(v, Kvo.col(c)) + cross_force(v_o, Kv.col(c)));
    // tau_j gets s_j' (^jX_i)' f_i for every joint j <= i (backward pass, Y is block upper triangular).
    LinkRegressor& F = d.F;
    F = d.A;
    for (int j = i; j >= 0; --j) {
      d.Y.block<1, kLinkInertialParams>(j, kLinkInertialParams * i) = chain.axis[j].transpose() * F.topRows<3>();
      if (j > 0)
        for (int c = 0; c < kLinkInertialParams; ++c) F.col(c) = force_to_parent(d.R[j], chain.p0[j], F.col(c));
    }
  }
  return d.Y;
}

const JointVec& chain_inverse_dynamics(const SerialChain& chain, ChainData& d, const JointVec& q,
                                       const JointVec& qdot, const JointVec& qdot_o, const JointVec& qddot_o,
                                       const ParamVec& pi) {
  assert(pi.size() == chain.params());
  set_configuration(chain, d, q);
  inverse_pass(chain, d, qdot, qdot_o, qddot_o, pi, true, d.tau);
  return d.tau;
}

const JointMat& chain_inertia(const SerialChain& chain, ChainData& d, const JointVec& q, const ParamVec& pi) {
  set_configuration(chain, d, q);
  for (int k = 0; k < chain.n; ++k) {  // M e_k: unit acceleration, no velocity, no gravity
    d.unit.setZero();
    d.unit(k) = 1.0;
    inverse_pass(chain, d, d.zero, d.zero, d.unit, pi, false, d.rhs);
    d.M.col(k) = d.rhs;
  }
  d.M = 0.5 * (d.M + d.M.transpose()).eval();  // symmetric up to rounding (Property 1)
  return d.M;
}

const JointMat& chain_coriolis(const SerialChain& chain, ChainData& d, const JointVec& q, const JointVec& qdot,
                               const ParamVec& pi) {
  set_configuration(chain, d, q);
  for (int k = 0; k < chain.n; ++k) {  // C(q, qdot) e_k: reference velocity e_k, no acceleration, no gravity
    d.unit.setZero();
    d.unit(k) = 1.0;
    inverse_pass(chain, d, qdot, d.unit, d.zero, pi, false, d.rhs);
    d.C.col(k) = d.rhs;
  }
  return d.C;
}

const JointVec& chain_gravity(const SerialChain& chain, ChainData& d, const JointVec& q, const ParamVec& pi) {
  set_configuration(chain, d, q);
  inverse_pass(chain, d, d.zero, d.zero, d.zero, pi, true, d.g);
  return d.g;
}

const JointVec& chain_forward_dynamics(const SerialChain& chain, ChainData& d, const JointVec& q,
                                       const JointVec& qdot, const JointVec& tau, const ParamVec& pi,
                                       bool with_gravity) {
  chain_inertia(chain, d, q, pi);
  inverse_pass(chain, d, qdot, qdot, d.zero, pi, with_gravity, d.rhs);  // C qdot (+ G)
  d.rhs = tau - d.rhs;
  d.ldlt.compute(d.M);
  // M SPD (Property 1); isPositive() alone passes a zero pivot (a joint that moves no mass).
  if (d.ldlt.info() != Eigen::Success || !(d.ldlt.vectorD().minCoeff() > 0.0)) {
    d.qddot.setConstant(chain.n, std::numeric_limits<double>::quiet_NaN());  // not a silent 0: a fault
    return d.qddot;
  }
  d.qddot = d.ldlt.solve(d.rhs);
  return d.qddot;
}

void chain_sample_range(const SerialChain& chain, JointVec& lo, JointVec& hi) {
  lo.resize(chain.n);
  hi.resize(chain.n);
  for (int j = 0; j < chain.n; ++j) {
    lo(j) = std::isfinite(chain.q_min(j)) ? chain.q_min(j) : -M_PI;
    hi(j) = std::isfinite(chain.q_max(j)) ? chain.q_max(j) : M_PI;
  }
}

std::vector<JointVec> chain_sample_configurations(const SerialChain& chain, int count) {
  JointVec lo, hi;
  chain_sample_range(chain, lo, hi);
  std::vector<JointVec> qs{0.5 * (lo + hi)};
  std::mt19937_64 rng(20261215);  // the seed of base_parameters.hpp
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int s = 1; s < count; ++s) {
    JointVec q(chain.n);
    for (int j = 0; j < chain.n; ++j) q(j) = lo(j) + (hi(j) - lo(j)) * unit(rng);
    qs.push_back(q);
  }
  return qs;
}

SingularInertia chain_singular_inertia(const SerialChain& chain, const ParamVec& pi) {
  ChainData d(chain);
  for (const JointVec& q : chain_sample_configurations(chain)) {
    const Eigen::SelfAdjointEigenSolver<JointMat> eig(chain_inertia(chain, d, q, pi));
    const auto& lambda = eig.eigenvalues();  // ascending
    if (eig.info() == Eigen::Success && lambda(0) > 1e-10 * lambda(chain.n - 1)) continue;
    SingularInertia out;
    if (eig.info() == Eigen::Success) eig.eigenvectors().col(0).cwiseAbs().maxCoeff(&out.joint);
    else out.joint = 0;  // M not finite: no null direction to name
    out.q = q;
    return out;
  }
  return {};
}

}  // namespace teleop
