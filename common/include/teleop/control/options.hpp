#pragma once
// The selectable variants of the control laws (every contradiction of the digest kept selectable).

namespace teleop {

/// Sign of the arm-parameter adaptive law (digest C3): resolved is +Gamma Y^T delta (thesis sign of Y, (3.10)).
enum class AdaptiveLawSign { kResolved, kPrinted };
/// Sign of the estimator's s (digest C4): resolved is s = -sum Y eps / (1 + alpha Y^T Gamma Y).
enum class EstimatorSign { kResolved, kPrinted };
/// Where the estimator's tau_ext measurement comes from (digest C6).
enum class MeasurementSource { kSensor, kObserver };
/// Order of estimate update and torque computation (digest section 5).
enum class UpdateOrder { kUpdateFirst, kTorqueFirst };

}  // namespace teleop
