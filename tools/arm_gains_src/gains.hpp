#pragma once
// The gain procedure of docs/arms/panda.md for the adaptive robust controller (3.12, 3.28) on any
// arm model, from a few stated design numbers. Pure computation on the model (no files).
#include <vector>

#include "teleop/model/arm_model.hpp"

namespace teleop::gains {

/// The stated design numbers.
struct Design {
  JointVec q0;              ///< nominal configuration (rad)
  double pole = 1.0;        ///< position pole K1 (1/s): e_dot = -K1 e (3.4)
  double tau_v = 0.1;       ///< velocity time constant (s): K2_j = M_jj(q0) / tau_v
  double disturbance = 3.0; ///< bound on |Delta_j| (N m); K_d = 5/3 of it (the thesis's 5 : 3, (4.4))
  double amplitude = 0.2;   ///< target amplitude of the nominal motion per joint (rad)
  double period = 20.0;     ///< period of the nominal motion and the operator's sine (s)
  double gamma_scale = 1.0; ///< Gamma_k = gamma_scale / max(rms(Y_b column k), floor)^2
  double rms_floor = 0.01;  ///< floor = rms_floor * the largest column RMS (columns the motion hardly excites)
  int samples = 200;        ///< points of one period of the nominal trajectory
};

/// The environment tau_ext = B qdot + K q + C per joint (2.7) and the integrator's step.
struct Environment {
  double B = 4.5, K = 100.0;
  double dt = 1e-3;         ///< RK4 step (1 / run.rate_hz)
  double C = -0.2;          ///< N m (4.2): only the start (rule 7) uses it
};

/// The start (rule 7): both arms at rest at q0, the slave on the foam. The estimator's theta_ext_hat(0)
/// is the least-squares fit of the slave's measured tau_ext_j(q0) = K q0_j + C over the joints with the
/// regressor [qdot_j, q_j, 1] = [0, q0_j, 1] (3.41): K and C where the q0_j differ, C alone where they
/// are all equal (K keeps the prior), B keeps the prior (unobservable at rest). The operator's hold
/// torque is the torque the master then displays at q0: it holds the target at rest at t = 0.
struct Start {
  double B0 = 0.0, K0 = 0.0, C0 = 0.0;  ///< the fitted theta_ext_hat(0) = [B, K, C]
  bool K_fitted = false;                 ///< false: all q0_j equal, K0 is the prior's
  std::vector<double> hold;              ///< offset_j = K0 q0_j + C0 (N m)
  /// The target's net torque at t = 0 with the prior instead: hold_j - (K_p q0_j + C_p) (N m), and the
  /// acceleration it gives the target, imbalance_j / M_jj(q0) (rad/s^2).
  std::vector<double> prior_imbalance, prior_accel;
};


struct JointGains {
  double M_jj = 0.0, M_jj_min = 0.0;  ///< M_jj(q0), and its smallest value along the nominal motion
  double K1 = 0.0, K2 = 0.0, Kd = 0.0;
  double operator_amplitude = 0.0;    ///< tau_hum amplitude for the target amplitude (N m)
  double B_over_M = 0.0, omega_K = 0.0;  ///< B / M_jj_min (1/s), sqrt(K / M_jj_min) (rad/s)
  double Kd_max = 0.0;                ///< kChatter M_jj_min / dt: the sgn term's velocity step per tick bound
  bool kd_limited = false;            ///< 5/3 of the disturbance bound was above Kd_max (Kd = Kd_max)
  double lambda_dt = 0.0;             ///< largest |eigenvalue| dt of M s^2 + B s + K
  bool stiff = false;                 ///< lambda_dt above the RK4 bound
};

struct Result {
  std::vector<JointGains> joints;
  std::vector<int> base_columns;      ///< the base parameters' columns of the full theta
  std::vector<double> column_rms, gamma;  ///< per base parameter
  std::vector<bool> floored;          ///< the column's RMS was below the floor
  double env_scale = 1.0;             ///< largest s <= 1 with (s B, s K) not stiff at any joint
  /// Largest eigenvalue of dt M^-1 Y_b Gamma Y_b^T along the nominal motion: the per-step gain of the
  /// explicit theta_hat update seen as a torque loop (3.17); the procedure wants it <= kAdaptStep.
  double adapt_step = 0.0;
  double gamma_scale_for_bound = 0.0;  ///< the gamma_scale that puts adapt_step at kAdaptStep
};

/// Stated bound on the velocity step K_d dt / M_jj of the switching term per tick (rad/s): a
/// larger one chatters (the wrist of the Panda at 1 kHz).
constexpr double kChatter = 0.05;

/// Stated bound on adapt_step (a tenth of the explicit Euler update's stability limit, 2).
constexpr double kAdaptStep = 0.1;

/// RK4's stability bound on |lambda h| (the real axis: 2.785; the imaginary axis: 2 sqrt 2).
constexpr double kRk4Bound = 2.785;

/// Runs the procedure. theta: the model's true parameters.
Result compute(const ArmModel& model, const ParamVec& theta, const Design& d, const Environment& env);

/// Rule 7 for the configuration q0, the true environment and the prior [B_p, K_p, C_p] (the config's
/// estimator.theta0); gains: compute()'s joints (for M_jj(q0)).
Start start(const JointVec& q0, const Environment& env, double B_p, double K_p, double C_p,
            const std::vector<JointGains>& gains);

}  // namespace teleop::gains
