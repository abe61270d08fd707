// validate(): range and consistency rules of ExperimentConfig (config/README.md lists them).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config_schema.hpp"
#include "config_text.hpp"
#include "teleop/config/arm_size.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "teleop/delay/delay_line.hpp"
#include "teleop/util/topic_name_rule.hpp"

namespace teleop {
namespace {

using config_detail::format_number;
namespace limits = config_limits;

std::string last_segment(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string indexed(const std::string& key, std::size_t i) {
  return last_segment(key) + "[" + std::to_string(i) + "]";
}

/// Position of the first byte that is a control character or not part of valid UTF-8 (no
/// overlong forms, no surrogates), npos if none.
std::size_t invalid_text_at(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < 0x20 || b == 0x7f) return i;
    if (b < 0x80) {
      ++i;
      continue;
    }
    const int n = (b & 0xe0) == 0xc0 ? 2 : (b & 0xf0) == 0xe0 ? 3 : (b & 0xf8) == 0xf0 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return i;
    std::uint32_t cp = b & (0x7f >> n);
    for (int k = 1; k < n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xc0) != 0x80) return i;
      cp = (cp << 6) | (c & 0x3f);
    }
    const std::uint32_t min_cp[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_cp[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff) || (cp >= 0x80 && cp < 0xa0)) return i;
    i += n;
  }
  return std::string::npos;
}

/// A schema visitor's key path: section() keeps the dotted path of the key being visited.
class KeyPathWalker {
 public:
  template <class Body>
  void section(const char* key, Body&& body) {
    const std::string saved = path_;
    path_ = child(key);
    body();
    path_ = saved;
  }

 protected:
  std::string child(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

 private:
  std::string path_;
};

/// Every list sized by the arm has its length: n per joint, P per parameter (arm_size.hpp).
/// The loader sizes them; this catches configs built in code.
class SizeCheck : public KeyPathWalker {
 public:
  SizeCheck(const std::string& file, const ArmConfig& arm, ControllerType type)
      : file_(file),
        params_used_(adapts_arm_params(type)),
        linear_(arm.model == ArmModelKind::kLinear),
        n_(static_cast<std::size_t>(arm_joint_count(arm))),
        p_(static_cast<std::size_t>(arm_param_count(arm))),
        target_p_(static_cast<std::size_t>(arm_target_param_count(arm))),
        target_what_(arm.model == ArmModelKind::kChain ? "10 standard parameters per link, 10 n" : "per arm parameter, P") {}

  template <class T>
  void field(const char*, const T&) {}
  template <std::size_t N>
  void list(const char*, const std::array<double, N>&, config_detail::Shape) {}  // fixed length
  void list(const char* key, const std::vector<double>& v, config_detail::Shape shape) {
    const bool linear_only =
        shape == config_detail::Shape::kJointsOfArm || shape == config_detail::Shape::kLinearJoints;
    if (linear_only && !linear_) return;  // arm.J / arm.damping: used by the linear plant only
    if (shape == config_detail::Shape::kParams) {
      if (params_used_) need(key, v.size(), p_, "per arm parameter, P");
    } else {
      need(key, v.size(), n_, "per joint, n");
    }
  }
  void optional_list(const char* key, bool is_set, const std::vector<double>& v, config_detail::Shape shape) {
    if (!is_set || !params_used_) return;
    if (shape == config_detail::Shape::kTargetParams) need(key, v.size(), target_p_, target_what_);
    else need(key, v.size(), p_, "per arm parameter, P");
  }
  void windows(const char*, const std::vector<OutageWindow>&) {}
  template <class E, std::size_t N>
  void enumeration(const char*, const E&, const config_detail::EnumName<E> (&)[N]) {}

 private:
  void need(const char* key, std::size_t got, std::size_t want, const char* what) const {
    if (got == 0 && want == 0)
      throw ConfigError(file_, child(key), "the arm has no joints (arm.J is empty)");
    if (got != want)
      throw ConfigError(file_, child(key), "has " + std::to_string(got) + " values, expected " +
                                               std::to_string(want) + " (" + what + " = " + std::to_string(want) +
                                               " for this arm)");
  }
  const std::string& file_;
  bool params_used_;
  bool linear_;
  std::size_t n_, p_, target_p_;
  const char* target_what_;
};

/// Schema visitor: every number of the config must be finite (a config built in code may not be).
class FiniteCheck : public KeyPathWalker {
 public:
  explicit FiniteCheck(const std::string& file) : file_(file) {}

  void field(const char* key, double v) { check(key, v, ""); }
  // Strings: valid UTF-8 without control characters, so to_yaml writes them back unchanged.
  void field(const char* key, const std::string& v) {
    if (const std::size_t at = invalid_text_at(v); at != std::string::npos)
      throw ConfigError(file_, child(key), "must be UTF-8 text without control characters (byte " +
                                               std::to_string(at) + " is not)");
  }
  template <class T>
  void field(const char*, const T&) {}  // integers, bools cannot be non-finite
  template <class List>
  void list(const char* key, const List& v, config_detail::Shape) {
    for (std::size_t i = 0; i < v.size(); ++i) check(key, v[i], indexed(key, i) + "=");
  }
  void optional_list(const char* key, bool is_set, const std::vector<double>& v, config_detail::Shape) {
    if (is_set) list(key, v, config_detail::Shape::kList);
  }
  void windows(const char* key, const std::vector<OutageWindow>& w) {
    for (std::size_t i = 0; i < w.size(); ++i)
      if (!std::isfinite(w[i].start_s) || !std::isfinite(w[i].end_s))
        throw ConfigError(file_, child(key), "must be finite (got " + indexed(key, i) + "=[" +
                                                 format_number(w[i].start_s) + ", " + format_number(w[i].end_s) + "])");
  }
  template <class E, std::size_t N>
  void enumeration(const char*, const E&, const config_detail::EnumName<E> (&)[N]) {}

 private:
  // Finite, and |v| <= kMaxMagnitude (no quantity of the experiment comes near it; products of
  // larger values overflow).
  void check(const char* key, double v, const std::string& name) const {
    if (!std::isfinite(v)) throw ConfigError(file_, child(key), "must be finite (got " + name + format_number(v) + ")");
    if (std::fabs(v) > limits::kMaxMagnitude)
      throw ConfigError(file_, child(key), "must be within +-" + format_number(limits::kMaxMagnitude) + " (got " +
                                               name + format_number(v) + ")");
  }
  const std::string& file_;
};

/// Range rules; each failure names the full key path.
class Checks {
 public:
  explicit Checks(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& detail) const {
    throw ConfigError(file_, key, detail);
  }

  void greater(const std::string& key, double v, double lo) const {
    if (!(v > lo)) fail(key, "must be > " + format_number(lo) + " (got " + format_number(v) + ")");
  }
  void at_least(const std::string& key, double v, double lo) const {
    if (!(v >= lo)) fail(key, "must be >= " + format_number(lo) + " (got " + format_number(v) + ")");
  }
  void at_most(const std::string& key, double v, double hi) const {
    if (!(v <= hi)) fail(key, "must be <= " + format_number(hi) + " (got " + format_number(v) + ")");
  }
  void within(const std::string& key, double v, double lo, double hi) const {
    if (!(v >= lo && v <= hi))
      fail(key, "must be in [" + format_number(lo) + ", " + format_number(hi) + "] (got " + format_number(v) + ")");
  }
  template <class List>
  void greater(const std::string& key, const List& v, double lo) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(v[i] > lo))
        fail(key, "must be > " + format_number(lo) + " element-wise (got " + indexed(key, i) + "=" +
                      format_number(v[i]) + ")");
  }
  template <class List>
  void at_least(const std::string& key, const List& v, double lo) const {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!(v[i] >= lo))
        fail(key, "must be >= " + format_number(lo) + " element-wise (got " + indexed(key, i) + "=" +
                      format_number(v[i]) + ")");
  }
  /// Every period >= 2 / rate_hz: two samples per period at least (Nyquist).
  template <class List>
  void at_least_nyquist(const std::string& key, const List& period, double rate_hz) const {
    const double lo = 2.0 / rate_hz;
    for (std::size_t i = 0; i < period.size(); ++i)
      if (period[i] < lo)
        fail(key, "must be >= 2/run.rate_hz = " + format_number(lo) + " s, two samples per period (got " +
                      indexed(key, i) + "=" + format_number(period[i]) + ")");
  }
  /// min <= max element-wise; the error names min_key.
  template <class List>  // lo and hi have one length (checked by SizeCheck)
  void ordered(const std::string& min_key, const List& lo, const std::string& max_key, const List& hi) const {
    for (std::size_t i = 0; i < lo.size(); ++i)
      if (lo[i] > hi[i])
        fail(min_key, "must be <= " + max_key + " element-wise (got " + indexed(min_key, i) + "=" +
                          format_number(lo[i]) + " > " + indexed(max_key, i) + "=" + format_number(hi[i]) + ")");
  }
  /// lo <= x <= hi element-wise. A value below lo fails `below_key`, above hi fails `above_key`;
  /// `claim` is the rule ("must contain ..."), `x_name` names x in the message.
  template <class List>  // x, lo and hi have one length (checked by SizeCheck)
  void inside(const std::string& below_key, const std::string& above_key, const std::string& claim,
              const std::string& x_name, const List& x, const std::string& min_key, const List& lo,
              const std::string& max_key, const List& hi) const {
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::string xi = x_name + "[" + std::to_string(i) + "]=" + format_number(x[i]);
      if (x[i] < lo[i])
        fail(below_key, claim + " (got " + xi + " < " + indexed(min_key, i) + "=" + format_number(lo[i]) + ")");
      if (x[i] > hi[i])
        fail(above_key, claim + " (got " + xi + " > " + indexed(max_key, i) + "=" + format_number(hi[i]) + ")");
    }
  }

 private:
  std::string file_;
};

/// Products and ratios of decimal values (60 s * 1000 Hz, 1000 Hz / 100 Hz) miss a whole number by a few
/// ulps, ~1e-16 relative; 1e-12 leaves room for that and still refuses half a period of a 1e9-tick run.
constexpr double kWholeTolerance = 1e-12;

/// x is a whole number within a relative kWholeTolerance.
bool is_whole(double x) { return std::fabs(x - std::round(x)) <= kWholeTolerance * std::max(1.0, std::fabs(x)); }

/// The run's tick count, duration_s * rate_hz, is a whole number of at least one period: the loops run
/// llround(duration_s * rate_hz) ticks and would round it (0.0004 s at 1 kHz: 0 ticks).
void check_whole_periods(const Checks& c, const RunConfig& r) {
  const double period = 1.0 / r.rate_hz;
  if (r.duration_s < period * (1.0 - kWholeTolerance))
    c.fail("run.duration_s", "must be at least one period 1/run.rate_hz = " + format_number(period) + " s (got " +
                                 format_number(r.duration_s) + ")");
  const double ticks = r.duration_s * r.rate_hz;
  if (!is_whole(ticks))
    c.fail("run.duration_s", "must be a whole number of periods: run.duration_s * run.rate_hz = " +
                                 format_number(r.duration_s) + " * " + format_number(r.rate_hz) + " = " +
                                 format_number(ticks) + " ticks");
}

/// rate_hz / telemetry_rate_hz is the logging decimation, a whole number of ticks (700 Hz at 1 kHz
/// would log every tick, 1000 Hz, while config.yaml says 700).
void check_decimation(const Checks& c, const RunConfig& r) {
  const double ratio = r.rate_hz / r.telemetry_rate_hz;
  if (!is_whole(ratio))
    c.fail("run.telemetry_rate_hz", "must divide run.rate_hz: run.rate_hz / run.telemetry_rate_hz = " +
                                        format_number(r.rate_hz) + " / " + format_number(r.telemetry_rate_hz) +
                                        " = " + format_number(ratio) + " is not a whole number of ticks");
}

void check_run(const Checks& c, const RunConfig& r) {
  if (r.name.empty()) c.fail("run.name", "must not be empty");
  c.within("run.rate_hz", r.rate_hz, limits::kMinRateHz, limits::kMaxRateHz);
  c.greater("run.duration_s", r.duration_s, 0.0);
  c.at_most("run.duration_s", r.duration_s, limits::kMaxDurationS);
  if (r.duration_s * r.rate_hz > limits::kMaxTicks)  // periods per run
    c.fail("run.duration_s", "gives " + format_number(r.duration_s * r.rate_hz) + " ticks at run.rate_hz = " +
                                 format_number(r.rate_hz) + ", more than " + format_number(limits::kMaxTicks));
  check_whole_periods(c, r);
  c.greater("run.telemetry_rate_hz", r.telemetry_rate_hz, 0.0);
  if (r.telemetry_rate_hz > r.rate_hz)
    c.fail("run.telemetry_rate_hz", "must be <= run.rate_hz (got " + format_number(r.telemetry_rate_hz) +
                                        " > " + format_number(r.rate_hz) + ")");
  if (r.rate_hz / r.telemetry_rate_hz > limits::kMaxTicks)  // the decimation fits a tick count
    c.fail("run.telemetry_rate_hz", "must be >= run.rate_hz / " + format_number(limits::kMaxTicks) + " = " +
                                        format_number(r.rate_hz / limits::kMaxTicks) + " (got " +
                                        format_number(r.telemetry_rate_hz) + ")");
  check_decimation(c, r);
  c.greater("run.window_s", r.window_s, 0.0);
  if (r.window_s < (1.0 - kWholeTolerance) / r.rate_hz)  // the final window [duration - window, duration) holds a tick
    c.fail("run.window_s", "must be at least one period 1/run.rate_hz = " + format_number(1.0 / r.rate_hz) +
                               " s, else the summary's final window holds no tick (got " + format_number(r.window_s) +
                               ")");
  if (r.window_s > r.duration_s)
    c.fail("run.window_s", "must be <= run.duration_s (got " + format_number(r.window_s) + " > " +
                               format_number(r.duration_s) + "); the final window lies inside the run");
  c.greater("run.settle_threshold", r.settle_threshold, 0.0);
  c.greater("run.divergence_bound", r.divergence_bound, 0.0);
}

void check_arm(const Checks& c, const ArmConfig& a, ControllerType type) {  // (4.3)
  c.greater("arm.m1", a.m1, 0.0);
  c.greater("arm.m2", a.m2, 0.0);
  c.greater("arm.l1", a.l1, 0.0);
  c.greater("arm.l2", a.l2, 0.0);
  c.at_least("arm.g", a.g, 0.0);
  c.greater("arm.J", a.J, 0.0);
  c.at_least("arm.damping", a.damping, 0.0);
  // The parameter lists of a two-link arm hold the 5 of (4.3); the laws adapt the model's base
  // parameters, which are 5 only while gravity is in the regressor (th4, th5 appear only in G(q)).
  if (a.model != ArmModelKind::kTwoLink || !adapts_arm_params(type)) return;
  const int P_b = two_link_base_param_count(a.g, a.coriolis);
  if (P_b != arm_param_count(a))
    c.fail("arm.g", "must be > 0 with arm.model two_link and controller.type " +
                        std::string(type == ControllerType::kArc ? "arc" : "hashemzadeh") + ": at g = " +
                        format_number(a.g) + " the gravity parameters th4, th5 of (4.3) leave the regressor, so the "
                        "arm has " + std::to_string(P_b) + " base parameters, not the " +
                        std::to_string(arm_param_count(a)) + " that gamma, theta_hat0 and projection hold "
                        "(wave and tdpa run with g = 0)");
}

void check_controller(const Checks& c, const ControllerConfig& k, const ArmConfig& arm) {  // issue 7
  c.greater("controller.wave.b", k.wave.b, 0.0);
  c.at_least("controller.wave.slave_kv", k.wave.slave_kv, 0.0);
  c.greater("controller.hashemzadeh.K", k.hashemzadeh.K, 0.0);
  c.at_least("controller.hashemzadeh.K_delta", k.hashemzadeh.K_delta, 0.0);
  c.greater("controller.hashemzadeh.gamma_m", k.hashemzadeh.gamma_m, 0.0);
  c.greater("controller.hashemzadeh.gamma_s", k.hashemzadeh.gamma_s, 0.0);
  c.at_least("controller.hashemzadeh.boundary_layer", k.hashemzadeh.boundary_layer, 0.0);
  c.greater("controller.hashemzadeh.eps_min", k.hashemzadeh.eps_min, 0.0);
  c.at_least("controller.tdpa.kp", k.tdpa.kp, 0.0);
  c.at_least("controller.tdpa.kd", k.tdpa.kd, 0.0);
  c.at_least("controller.tdpa.master_damping", k.tdpa.master_damping, 0.0);
  c.at_least("controller.tdpa.alpha_max", k.tdpa.alpha_max, 0.0);
  // arc and hashemzadeh adapt a rigid arm's (base) parameters through its regressor (4.3, 3.10).
  const bool needs_rigid = k.type == ControllerType::kArc || k.type == ControllerType::kHashemzadeh;
  if (needs_rigid && arm.model == ArmModelKind::kLinear)
    c.fail("controller.type", std::string(k.type == ControllerType::kArc ? "arc" : "hashemzadeh") +
                                  " adapts a rigid arm's parameters (4.3) and needs arm.model two_link or urdf "
                                  "(got linear; wave and tdpa run on any)");
}

const char* controller_name(ControllerType t) { return config_detail::enum_name(t, config_detail::kControllerNames); }

/// v holds its default d: equal, or every element the value of a uniform default (broadcast to n or P).
bool is_default_list(const std::vector<double>& v, const std::vector<double>& d) {
  if (v == d) return true;
  if (d.empty() || !std::all_of(d.begin(), d.end(), [&](double x) { return x == d[0]; })) return false;
  return std::all_of(v.begin(), v.end(), [&](double x) { return x == d[0]; });
}

/// Keys of arc's controllers (master, slave, target, estimator) that another controller.type does not
/// read: a value other than the default would be ignored silently, so it is refused. Allowed: the gains
/// K1, K2, Kd, gamma and estimator.theta0, which the shipped configs set for arc (the Panda's tuning,
/// Case 2's theta_ext_hat(0) = 0) and the controller comparisons keep while changing controller.type;
/// theta_hat0 with hashemzadeh, whose start it is too.
class UnusedKeys {
 public:
  UnusedKeys(const Checks& c, ControllerType type) : c_(c), type_(type) {}

  void side(const std::string& side, const ArmControllerConfig& a, const ArmControllerConfig& d) const {
    // K1, K2, Kd and gamma are not checked: an arm's config holds arc's tuned gains (panda_sine.yaml),
    // and the controller comparisons run that config with another controller.type.
    if (a.adaptive_law != d.adaptive_law)
      refuse(side + ".adaptive_law", std::string("'") + config_detail::enum_name(a.adaptive_law, config_detail::kAdaptiveLawNames) + "'");
    if (a.update_order != d.update_order)
      refuse(side + ".update_order", std::string("'") + config_detail::enum_name(a.update_order, config_detail::kUpdateOrderNames) + "'");
    number(side + ".boundary_layer", a.boundary_layer, d.boundary_layer,
           type_ == ControllerType::kHashemzadeh ? "; hashemzadeh's is controller.hashemzadeh.boundary_layer" : "");
    if (a.projection.enabled)
      refuse(side + ".projection.enabled", "true",
             "; its estimates are not projected, so nothing would keep them inside the box");
    if (a.theta_hat0_set && type_ != ControllerType::kHashemzadeh)
      refuse(side + ".theta_hat0", format_numbers(a.theta_hat0), "; it adapts no arm parameters", "arc and hashemzadeh");
  }

  void number(const std::string& key, double v, double d, const std::string& why = "") const {
    if (v != d) refuse(key, format_number(v), why);
  }
  void list(const std::string& key, const std::vector<double>& v, const std::vector<double>& d,
            const std::string& why = "") const {
    if (!is_default_list(v, d)) refuse(key, format_numbers(v), why);
  }
  template <std::size_t N>
  void list(const std::string& key, const std::array<double, N>& v, const std::array<double, N>& d) const {
    if (v != d) refuse(key, format_numbers(std::vector<double>(v.begin(), v.end())));
  }
  void refuse(const std::string& key, const std::string& got, const std::string& why = "",
              const std::string& readers = "arc") const {
    c_.fail(key, std::string("is not used by controller.type ") + controller_name(type_) + why + " (only " + readers +
                     " read" + (readers == "arc" ? "s" : "") + " it; got " + got +
                     "): leave it at its default, or use controller.type " + readers.substr(0, readers.find(' ')));
  }

 private:
  const Checks& c_;
  ControllerType type_;
};

void check_unused_controller_keys(const Checks& c, const ExperimentConfig& cfg) {
  if (cfg.controller.type == ControllerType::kArc) return;
  const ExperimentConfig d;
  const UnusedKeys u(c, cfg.controller.type);
  u.side("master", cfg.master, d.master);
  u.side("slave", cfg.slave, d.slave);
  u.number("slave.Z_r", cfg.slave.Z_r, d.slave.Z_r, "; its slave has no reference filter H_r");
  if (cfg.target.theta_set) u.refuse("target.theta", format_numbers(cfg.target.theta), "; it has no target model");
  const EstimatorConfig& e = cfg.estimator;
  const EstimatorConfig& ed = d.estimator;
  const std::string no_estimator = "; it has no environment estimator";
  u.number("estimator.nu", e.nu, ed.nu, no_estimator);
  u.number("estimator.alpha", e.alpha, ed.alpha, no_estimator);
  u.number("estimator.beta_max", e.beta_max, ed.beta_max, no_estimator);
  u.number("estimator.gamma0", e.gamma0, ed.gamma0, no_estimator);
  u.list("estimator.min", e.min, ed.min);
  u.list("estimator.max", e.max, ed.max);
  if (e.sign != ed.sign) u.refuse("estimator.sign", "'printed'", no_estimator);
  if (e.source != ed.source) u.refuse("estimator.source", "'observer'", no_estimator);
  u.number("estimator.observer_gain", e.observer_gain, ed.observer_gain, no_estimator);
}

void check_human(const Checks& c, const HumanInputConfig& h, double duration_s) {  // tau_hum (4.2)
  c.greater("human.period_s", h.period_s, 0.0);
  if (h.kind == HumanInputConfig::Kind::kStep)
    for (std::size_t i = 0; i < h.step_time_s.size(); ++i)
      if (h.step_time_s[i] >= duration_s)
        c.fail("human.step_time_s", "must be < run.duration_s with human.kind step, or the step never happens (got " +
                                        indexed("step_time_s", i) + "=" + format_number(h.step_time_s[i]) +
                                        " >= " + format_number(duration_s) + ")");
  if (h.kind != HumanInputConfig::Kind::kCsv) return;
  const std::string key = "human.csv_path";
  if (h.csv_t.empty()) c.fail(key, "human.kind is csv but no samples are loaded (csv_t is empty)");
  if (h.csv_tau.size() != h.csv_t.size())
    c.fail(key, "csv_t has " + std::to_string(h.csv_t.size()) + " samples but csv_tau has " +
                    std::to_string(h.csv_tau.size()));
  for (std::size_t i = 0; i < h.csv_t.size(); ++i) {
    if (h.csv_tau[i].size() != h.period_s.size())
      c.fail(key, "sample " + std::to_string(i) + " has " + std::to_string(h.csv_tau[i].size()) +
                      " torques, expected one per joint (" + std::to_string(h.period_s.size()) + ")");
    if (!std::isfinite(h.csv_t[i]) ||
        !std::all_of(h.csv_tau[i].begin(), h.csv_tau[i].end(), [](double x) { return std::isfinite(x); }))
      c.fail(key, "sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(h.csv_t[i] > h.csv_t[i - 1]))
      c.fail(key, "csv_t must be strictly increasing (csv_t[" + std::to_string(i) + "]=" +
                      format_number(h.csv_t[i]) + " after " + format_number(h.csv_t[i - 1]) + ")");
  }
}

void check_environment(const Checks& c, const EnvironmentConfig& e) {  // (2.7)
  c.at_least("environment.B", e.B, 0.0);
  c.at_least("environment.K", e.K, 0.0);
}

// The chain's M_d(q) with target.theta (its 10 n standard parameters) positive definite at the
// load-time sample configurations (serial_chain.hpp), as the arm's own M is (load_urdf_chain).
void check_chain_target(const Checks& c, const TargetConfig& t, const ArmConfig& arm) {
  const SerialChain& chain = arm_chain(arm);
  ParamVec pi(static_cast<Eigen::Index>(t.theta.size()));
  for (std::size_t k = 0; k < t.theta.size(); ++k) pi(static_cast<Eigen::Index>(k)) = t.theta[k];
  const SingularInertia s = chain_singular_inertia(chain, pi);
  if (s.joint < 0) return;
  c.fail("target.theta", "must give a positive-definite target inertia M_d (2.10): with these standard "
                         "parameters M_d(q) is not positive definite at q = " + format_numbers(s.q) + " (joint " +
                         std::to_string(s.joint + 1) + " '" + chain.joint_names[static_cast<std::size_t>(s.joint)] +
                         "' moves no mass; " + arm.urdf_path + ")");
}

void check_target(const Checks& c, const TargetConfig& t, const ArmConfig& arm, ControllerType type) {
  if (!t.theta_set) return;
  if (arm.model == ArmModelKind::kChain && adapts_arm_params(type))  // sized by SizeCheck; wave, tdpa: unused
    return check_chain_target(c, t, arm);
  if (arm.model != ArmModelKind::kTwoLink) return;
  // M_d(q) of (2.10) with this theta: det = th1 th3 - th3^2 - th2^2 cos^2 q2, M_d22 = th3.
  const auto& th = t.theta;
  if (!(th[2] > 0.0 && th[0] * th[2] - th[2] * th[2] - th[1] * th[1] > 0.0))
    c.fail("target.theta", "must give a positive-definite target inertia M_d (2.10) for every q: need "
                           "theta[2] > 0 and theta[0]*theta[2] - theta[2]^2 - theta[1]^2 > 0");
}

void check_controller(const Checks& c, const std::string& side, const ArmControllerConfig& a,
                      const ArmConfig& arm) {  // (3.12) / (3.28)
  c.greater(side + ".K1", a.K1, 0.0);
  c.greater(side + ".K2", a.K2, 0.0);
  c.at_least(side + ".Kd", a.Kd, 0.0);
  c.greater(side + ".gamma", a.gamma, 0.0);
  c.at_least(side + ".boundary_layer", a.boundary_layer, 0.0);
  if (!a.projection.enabled || a.projection.min.size() != a.projection.max.size()) return;  // sized: SizeCheck
  const std::string min_key = side + ".projection.min", max_key = side + ".projection.max";
  c.ordered(min_key, a.projection.min, max_key, a.projection.max);
  if (a.theta_hat0_set && a.theta_hat0.size() == a.projection.min.size())
    c.inside(min_key, max_key, "must contain the initial estimate " + side + ".theta_hat0", "theta_hat0",
             a.theta_hat0, min_key, a.projection.min, max_key, a.projection.max);
  else if (!a.theta_hat0_set) {  // starts from the true (base) parameters, as initial_theta_hat does
    const ParamList theta = arm_true_params(arm);
    if (theta.size() != a.projection.min.size()) return;  // sized: SizeCheck
    const std::string what = arm.model == ArmModelKind::kChain
                                 ? "the true base parameters theta_b of " + arm.urdf_path
                                 : std::string("the true theta of (4.3)");
    c.inside(min_key, max_key, "must contain " + what + " (the initial estimate: theta_hat0 is not set)",
             arm.model == ArmModelKind::kChain ? "theta_b" : "theta", theta, min_key, a.projection.min, max_key,
             a.projection.max);
  }
}

void check_estimator(const Checks& c, const EstimatorConfig& e) {  // (3.38)-(3.44), digest C5
  c.at_least("estimator.nu", e.nu, 0.0);
  c.at_least("estimator.alpha", e.alpha, 0.0);
  c.greater("estimator.beta_max", e.beta_max, 0.0);
  c.greater("estimator.gamma0", e.gamma0, 0.0);
  if (e.gamma0 > e.beta_max)
    c.fail("estimator.gamma0", "must be <= estimator.beta_max (got " + format_number(e.gamma0) + " > " +
                                   format_number(e.beta_max) + ")");
  c.ordered("estimator.min", e.min, "estimator.max", e.max);
  c.inside("estimator.theta0", "estimator.theta0", "must lie inside [estimator.min, estimator.max]", "theta0",
           e.theta0, "estimator.min", e.min, "estimator.max", e.max);
  c.greater("estimator.observer_gain", e.observer_gain, 0.0);
}

/// The estimator's Euler step (3.43), Gamma += dt (nu Gamma - sum_j Gamma Y_j Y_j^T Gamma / (1 + alpha Y_j^T
/// Gamma Y_j)), n terms at dt = 1 / run.rate_hz: each removes less than dt / alpha of Gamma in its own
/// metric, whatever the regressor Y_j, so Gamma stays positive definite if n dt / alpha <= 1.
void check_estimator_rate(const Checks& c, const EstimatorConfig& e, double rate_hz, int n) {
  const double lo = static_cast<double>(n) / rate_hz;
  if (!(e.alpha >= lo))
    c.fail("estimator.alpha", "must be >= n / run.rate_hz = " + std::to_string(n) + " / " + format_number(rate_hz) +
                                  " = " + format_number(lo) + " (n = the arm's joints): with a smaller alpha one "
                                  "estimator period can make Gamma_ext indefinite (3.43: each joint's normalised term "
                                  "dt Gamma Y Y^T Gamma / (1 + alpha Y^T Gamma Y) removes up to dt / alpha of Gamma) "
                                  "(got " + format_number(e.alpha) + ")");
}

void check_probability(const Checks& c, const std::string& key, double p, bool one_allowed, const char* why) {
  if (!(p >= 0.0 && (one_allowed ? p <= 1.0 : p < 1.0)))
    c.fail(key, std::string("must be in [0, ") + (one_allowed ? "1]" : "1)") + why + " (got " + format_number(p) + ")");
}

/// The Gilbert-Elliott chain and the outage windows (checked whatever loss_model is).
void check_loss_model(const Checks& c, const std::string& dir, const DelayProcessConfig& d) {
  const std::string ge = dir + ".ge.";
  check_probability(c, ge + "p_good_to_bad", d.ge.p_good_to_bad, true, "");
  check_probability(c, ge + "p_bad_to_good", d.ge.p_bad_to_good, true, "");
  if (!(d.ge.p_bad_to_good > 0.0))
    c.fail(ge + "p_bad_to_good", "must be > 0, or the bad state never ends (got " + format_number(d.ge.p_bad_to_good) + ")");
  check_probability(c, ge + "loss_good", d.ge.loss_good, false, ": the good state must let samples through");
  check_probability(c, ge + "loss_bad", d.ge.loss_bad, true, "");
  const std::string key = dir + ".outage";
  for (std::size_t i = 0; i < d.outage.size(); ++i) {
    const OutageWindow& w = d.outage[i];
    const std::string at = "window [" + std::to_string(i) + "] = [" + format_number(w.start_s) + ", " +
                           format_number(w.end_s) + ")";
    if (!(w.start_s >= 0.0)) c.fail(key, at + ": start_s must be >= 0");
    if (!(w.start_s < w.end_s)) c.fail(key, at + ": start_s must be < end_s");
    if (i > 0 && w.start_s < d.outage[i - 1].end_s)
      c.fail(key, at + ": windows must be in time order and must not overlap (window [" + std::to_string(i - 1) +
                      "] ends at " + format_number(d.outage[i - 1].end_s) + ")");
  }
  // The keys of the other loss model would be ignored: refused unless at their defaults.
  const GilbertElliottParams ge_default;
  if (d.loss_model == LossModelKind::kGilbertElliott && d.loss != 0.0)
    c.fail(dir + ".loss", "is not used with " + dir + ".loss_model gilbert_elliott (got " + format_number(d.loss) +
                              "): its losses come from " + dir + ".ge; set loss 0, or loss_model bernoulli");
  if (d.loss_model == LossModelKind::kBernoulli) {
    const std::pair<const char*, double> keys[] = {{"p_good_to_bad", d.ge.p_good_to_bad - ge_default.p_good_to_bad},
                                                   {"p_bad_to_good", d.ge.p_bad_to_good - ge_default.p_bad_to_good},
                                                   {"loss_good", d.ge.loss_good - ge_default.loss_good},
                                                   {"loss_bad", d.ge.loss_bad - ge_default.loss_bad}};
    for (const auto& [name, diff] : keys)
      if (diff != 0.0)
        c.fail(ge + name, "is not used with " + dir + ".loss_model bernoulli (its losses come from " + dir +
                             ".loss): leave " + dir + ".ge at its defaults, or set loss_model gilbert_elliott");
  }
}

/// The largest delay the process of `d` can give (DelayProcess::max_delay without building it).
double max_delay_of(const DelayProcessConfig& d) {
  using Kind = DelayProcessConfig::Kind;
  switch (d.kind) {
    case Kind::kConstant: return d.value_s;
    case Kind::kTrace: {
      double m = 0.0;
      for (double v : d.trace_delay) m = std::max(m, v);
      return m;
    }
    default: return d.max_s;
  }
}

/// Derived bounds of one direction at run.rate_hz: the samples its delay line must hold
/// (delay_line_capacity) against the memory cap, and redraws per tick.
void check_delay_load(const Checks& c, const std::string& dir, const DelayProcessConfig& d, double rate_hz) {
  using Kind = DelayProcessConfig::Kind;
  const std::string bound_key = dir + (d.kind == Kind::kConstant ? ".value_s"
                                       : d.kind == Kind::kTrace  ? ".trace_path"
                                                                 : ".max_s");
  const double max_delay = max_delay_of(d);
  const double samples = delay_line_samples(rate_hz, max_delay);
  if (samples > static_cast<double>(kMaxDelayLineSamples))
    c.fail(bound_key, "a delay of up to " + format_number(max_delay) + " s at run.rate_hz = " +
                          format_number(rate_hz) + " needs a delay line of " + format_number(samples) +
                          " samples, more than the memory cap of " + std::to_string(kMaxDelayLineSamples) +
                          " (about " + format_number(std::ceil(kMaxDelayLineSamples / rate_hz)) + " s at this rate)");
  const double dt = 1.0 / rate_hz;
  if (d.kind == Kind::kPiecewise && d.hold_s < dt)  // a redraw per sample at most
    c.fail(dir + ".hold_s", "must be >= one period 1/run.rate_hz = " + format_number(dt) + " s (got " +
                                format_number(d.hold_s) + "); use process: uniform for a new delay per sample");
  if (d.kind == Kind::kSmooth && d.max_s > d.min_s && d.max_s - d.min_s < d.max_rate * dt)
    c.fail(dir + ".max_s", "max_s - min_s (" + format_number(d.max_s - d.min_s) +
                               " s) must be 0 or >= max_rate/run.rate_hz = " + format_number(d.max_rate * dt) +
                               " s, else the smooth process redraws many times per period");
}

void check_delay(const Checks& c, const std::string& dir, const DelayProcessConfig& d) {  // (2.8)
  c.at_least(dir + ".value_s", d.value_s, 0.0);
  c.at_least(dir + ".min_s", d.min_s, 0.0);
  c.at_least(dir + ".max_s", d.max_s, 0.0);
  if (d.min_s > d.max_s)
    c.fail(dir + ".min_s", "must be <= " + dir + ".max_s (got " + format_number(d.min_s) + " > " +
                               format_number(d.max_s) + ")");
  c.greater(dir + ".hold_s", d.hold_s, 0.0);
  if (!(d.max_rate > 0.0 && d.max_rate < 1.0))
    c.fail(dir + ".max_rate", "must be in (0, 1) so the order of samples is kept (got " +
                                  format_number(d.max_rate) + ")");
  if (!(d.loss >= 0.0 && d.loss < 1.0))
    c.fail(dir + ".loss", "must be in [0, 1) (got " + format_number(d.loss) + ")");
  check_loss_model(c, dir, d);
  if (d.kind != DelayProcessConfig::Kind::kTrace) return;
  const std::string key = dir + ".trace_path";
  if (d.trace_t.empty()) c.fail(key, "the process is trace but no samples are loaded (trace_t is empty)");
  if (d.trace_delay.size() != d.trace_t.size())
    c.fail(key, "trace_t has " + std::to_string(d.trace_t.size()) + " samples but trace_delay has " +
                    std::to_string(d.trace_delay.size()));
  for (std::size_t i = 0; i < d.trace_t.size(); ++i) {
    if (!std::isfinite(d.trace_t[i]) || !std::isfinite(d.trace_delay[i]))
      c.fail(key, "sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(d.trace_t[i] > d.trace_t[i - 1]))
      c.fail(key, "trace_t must be strictly increasing (trace_t[" + std::to_string(i) + "]=" +
                      format_number(d.trace_t[i]) + " after " + format_number(d.trace_t[i - 1]) + ")");
    if (d.trace_delay[i] < 0.0)
      c.fail(key, "delays must be >= 0 (got trace_delay[" + std::to_string(i) + "]=" +
                      format_number(d.trace_delay[i]) + ")");
  }
}

/// Settings of one direction that the run can never reach: a delay no sample outlives, an outage
/// after the end, a trace whose samples all lie outside the run (it would act as one held delay).
/// A delay longer than the run is fine while some sample can arrive (delay200: 0-200 s in 600 s).
void check_delay_in_run(const Checks& c, const std::string& dir, const DelayProcessConfig& d, double duration_s) {
  using Kind = DelayProcessConfig::Kind;
  const std::string run = "run.duration_s = " + format_number(duration_s) + " s";
  if (d.kind == Kind::kTrace && !d.trace_t.empty()) {
    const double t0 = d.trace_t.front(), t1 = d.trace_t.back();
    if (t0 >= duration_s || t1 < 0.0)
      c.fail(dir + ".trace_path", "the trace's times [" + format_number(t0) + ", " + format_number(t1) +
                                      "] s lie entirely outside the run [0, " + run +
                                      "): the run would see one held delay of " +
                                      format_number(t0 >= duration_s ? d.trace_delay.front() : d.trace_delay.back()) +
                                      " s; give a trace that covers the run, or process: constant");
  }
  double min_delay = d.min_s;
  std::string min_key = dir + ".min_s";
  if (d.kind == Kind::kConstant) {
    min_delay = d.value_s;
    min_key = dir + ".value_s";
  } else if (d.kind == Kind::kTrace) {
    min_delay = d.trace_delay.empty() ? 0.0 : *std::min_element(d.trace_delay.begin(), d.trace_delay.end());
    min_key = dir + ".trace_path";
  }
  if (min_delay >= duration_s)
    c.fail(min_key, "every delay is at least " + format_number(min_delay) + " s, not shorter than the run (" + run +
                        "): no sample sent on " + dir + " would ever arrive");
  for (std::size_t i = 0; i < d.outage.size(); ++i)
    if (d.outage[i].start_s >= duration_s)
      c.fail(dir + ".outage", "window [" + std::to_string(i) + "] = [" + format_number(d.outage[i].start_s) + ", " +
                                  format_number(d.outage[i].end_s) + ") starts at or after the end of the run (" + run +
                                  "): it would have no effect");
}

void check_limits(const Checks& c, const std::string& side, const ArmLimitsConfig& l,
                  const ArmControllerConfig& a, double rate_hz) {  // issue 6 §1
  const std::string k = "safety." + side;
  c.greater(k + ".tau_max", l.tau_max, 0.0);
  c.greater(k + ".tau_rate_max", l.tau_rate_max, 0.0);
  if (!(l.tau_cutoff_hz == 0.0 || (l.tau_cutoff_hz > 0.0 && l.tau_cutoff_hz <= rate_hz / 2.0)))
    c.fail(k + ".tau_cutoff_hz", "must be 0 (no filter) or in (0, run.rate_hz / 2 = " + format_number(rate_hz / 2.0) +
                                     "] Hz (got " + format_number(l.tau_cutoff_hz) + ")");
  c.greater(k + ".qdot_max", l.qdot_max, 0.0);
  c.greater(k + ".tau_interaction_max", l.tau_interaction_max, 0.0);
  c.ordered(k + ".q_min", l.q_min, k + ".q_max", l.q_max);
  for (std::size_t i = 0; i < l.q_min.size(); ++i)
    if (!(l.q_min[i] < l.q_max[i]))
      c.fail(k + ".q_min", "must be < " + k + ".q_max element-wise (got " + indexed("q_min", i) + "=" +
                               format_number(l.q_min[i]) + ", " + indexed("q_max", i) + "=" +
                               format_number(l.q_max[i]) + ")");
  c.inside(k + ".q_min", k + ".q_max", "must contain the initial position " + side + ".q0", "q0", a.q0,
           k + ".q_min", l.q_min, k + ".q_max", l.q_max);
  for (std::size_t i = 0; i < a.qdot0.size(); ++i)
    if (!(std::abs(a.qdot0[i]) < l.qdot_max[i]))
      c.fail(k + ".qdot_max", "must exceed |" + side + ".qdot0| element-wise (got " + indexed("qdot0", i) + "=" +
                                  format_number(a.qdot0[i]) + ")");
}

// hold_damped's tau = -driver_damping qdot within safety.<side>.tau_max up to qdot_max: a driver's
// safe action that would saturate inside the velocity limit is a damping no arm can apply.
void check_driver_damping(const Checks& c, const std::string& side, const SafetyConfig& s) {
  if (s.driver_safe_action != DriverSafeAction::kHoldDamped) return;
  const ArmLimitsConfig& l = side == "master" ? s.master : s.slave;
  const std::size_t n = std::min({s.driver_damping.size(), l.qdot_max.size(), l.tau_max.size()});
  for (std::size_t i = 0; i < n; ++i)
    if (!(s.driver_damping[i] * l.qdot_max[i] <= l.tau_max[i]))
      c.fail("safety.driver_damping",
             "times safety." + side + ".qdot_max must be <= safety." + side + ".tau_max element-wise: hold_damped "
             "would command more than the arm's torque bound inside its velocity limit (got " +
                 indexed("driver_damping", i) + " * " + indexed("qdot_max", i) + " = " +
                 format_number(s.driver_damping[i]) + " * " + format_number(l.qdot_max[i]) + " = " +
                 format_number(s.driver_damping[i] * l.qdot_max[i]) + " N m > " + indexed("tau_max", i) + " = " +
                 format_number(l.tau_max[i]) + ")");
}

/// Joint j of the URDF, for a message: "joint 1 'panda_joint1' in /abs/panda.urdf".
std::string urdf_joint(const SerialChain& chain, const ArmConfig& arm, int j) {
  return "joint " + std::to_string(j + 1) + " '" + chain.joint_names[static_cast<std::size_t>(j)] + "' in " +
         arm.urdf_path;
}

// A urdf arm's limits and start inside the URDF's own <limit> (effort, velocity, lower/upper): the
// config may narrow them, never widen them; a continuous joint or an absent effort/velocity (+inf,
// urdf_chain.hpp) bounds nothing.
void check_urdf_limits(const Checks& c, const std::string& side, const ArmLimitsConfig& l,
                       const ArmControllerConfig& a, const ArmConfig& arm) {
  const SerialChain& chain = arm_chain(arm);
  const std::string k = "safety." + side;
  for (int j = 0; j < chain.n; ++j) {
    const auto i = static_cast<std::size_t>(j);
    const double lower = chain.q_min(j), upper = chain.q_max(j);
    if (a.q0[i] < lower || a.q0[i] > upper)
      c.fail(side + ".q0", "must lie inside the URDF's joint range (got " + indexed("q0", i) + "=" +
                               format_number(a.q0[i]) + " outside [lower " + format_number(lower) + ", upper " +
                               format_number(upper) + "] of " + urdf_joint(chain, arm, j) + ")");
    if (l.tau_max[i] > chain.tau_max(j))
      c.fail(k + ".tau_max", "must be <= the URDF's effort limit (got " + indexed("tau_max", i) + "=" +
                                 format_number(l.tau_max[i]) + " > effort " + format_number(chain.tau_max(j)) +
                                 " N m of " + urdf_joint(chain, arm, j) + ")");
    if (l.qdot_max[i] > chain.qdot_max(j))
      c.fail(k + ".qdot_max", "must be <= the URDF's velocity limit (got " + indexed("qdot_max", i) + "=" +
                                  format_number(l.qdot_max[i]) + " > velocity " + format_number(chain.qdot_max(j)) +
                                  " rad/s of " + urdf_joint(chain, arm, j) + ")");
    if (l.q_min[i] < lower)
      c.fail(k + ".q_min", "must be >= the URDF's lower limit (got " + indexed("q_min", i) + "=" +
                               format_number(l.q_min[i]) + " < lower " + format_number(lower) + " rad of " +
                               urdf_joint(chain, arm, j) + ")");
    if (l.q_max[i] > upper)
      c.fail(k + ".q_max", "must be <= the URDF's upper limit (got " + indexed("q_max", i) + "=" +
                               format_number(l.q_max[i]) + " > upper " + format_number(upper) + " rad of " +
                               urdf_joint(chain, arm, j) + ")");
  }
}

void check_safety(const Checks& c, const ExperimentConfig& cfg) {
  const SafetyConfig& s = cfg.safety;
  check_limits(c, "master", s.master, cfg.master, cfg.run.rate_hz);
  check_limits(c, "slave", s.slave, cfg.slave, cfg.run.rate_hz);
  if (cfg.arm.model == ArmModelKind::kChain) {
    check_urdf_limits(c, "master", s.master, cfg.master, cfg.arm);
    check_urdf_limits(c, "slave", s.slave, cfg.slave, cfg.arm);
  }
  c.at_least("safety.jump_margin_rad", s.jump_margin_rad, 0.0);
  c.at_least("safety.start_tolerance_rad", s.start_tolerance_rad, 0.0);
  c.at_least("safety.hold_kp", s.hold_kp, 0.0);
  c.at_least("safety.hold_kd", s.hold_kd, 0.0);
  c.at_least("safety.ramp_s", s.ramp_s, 0.0);
  c.greater("safety.reference_gap_s", s.reference_gap_s, 0.0);
  if (s.fault_log_ticks < 1 || s.fault_log_ticks > 100000)
    c.fail("safety.fault_log_ticks", "must be in 1..100000 (got " + std::to_string(s.fault_log_ticks) + ")");
  if (s.driver_deadline_periods < 1 || s.driver_deadline_periods > 100000)
    c.fail("safety.driver_deadline_periods",
           "must be in 1..100000 (got " + std::to_string(s.driver_deadline_periods) + ")");
  c.at_least("safety.driver_damping", s.driver_damping, 0.0);
  check_driver_damping(c, "master", s);
  check_driver_damping(c, "slave", s);
}

void check_dds(const Checks& c, const DdsConfig& d) {
  // 0..232 with Cyclone's default ports; 233..252 need config/cyclonedds/high_domains.xml (its ports).
  if (d.domain < 0 || d.domain > 252)
    c.fail("dds.domain", "must be a DDS domain id in 0..252 (got " + std::to_string(d.domain) +
                             "; above 232 also add config/cyclonedds/high_domains.xml to CYCLONEDDS_URI)");
  // The runtime's own rule (dds::topic_name), so every prefix accepted here is one Cyclone accepts.
  if (const std::string problem = topic_prefix_problem(d.topic_prefix); !problem.empty())
    c.fail("dds.topic_prefix", problem + " (got '" + d.topic_prefix + "')");
}

void check_security(const Checks& c, const SecurityConfig& s, const DdsConfig& d) {
  if (!s.enabled) return;
  if (s.dir.empty()) c.fail("security.dir", "required when security.enabled is true (the folder make_security.sh wrote)");
  // DDS Security's governance and permissions name domain ids 0..230 (Cyclone 0.10 refuses more).
  if (d.domain > 230)
    c.fail("dds.domain", "must be <= 230 with security.enabled (DDS Security's domain ids; got " +
                             std::to_string(d.domain) + ")");
}

}  // namespace

void validate(const ExperimentConfig& cfg) {
  const std::string file = cfg.source_file.empty() ? "<config>" : cfg.source_file;
  SizeCheck sizes(file, cfg.arm, cfg.controller.type);  // first: the checks below index lists of one length
  config_detail::visit_experiment(sizes, cfg);
  FiniteCheck finite(file);
  config_detail::visit_experiment(finite, cfg);
  const Checks c(file);
  check_run(c, cfg.run);
  check_arm(c, cfg.arm, cfg.controller.type);
  check_controller(c, cfg.controller, cfg.arm);
  check_unused_controller_keys(c, cfg);  // before the side checks: a projection box arc alone would use
  c.greater("disturbance.period_s", cfg.disturbance.period_s, 0.0);  // (4.4)
  check_human(c, cfg.human, cfg.run.duration_s);
  // A period shorter than two samples cannot be represented at run.rate_hz (Nyquist).
  c.at_least_nyquist("disturbance.period_s", cfg.disturbance.period_s, cfg.run.rate_hz);
  c.at_least_nyquist("human.period_s", cfg.human.period_s, cfg.run.rate_hz);
  check_environment(c, cfg.environment);
  check_target(c, cfg.target, cfg.arm, cfg.controller.type);
  check_controller(c, "master", cfg.master, cfg.arm);
  check_controller(c, "slave", cfg.slave, cfg.arm);
  c.greater("slave.Z_r", cfg.slave.Z_r, 0.0);  // H_r = 1/(Z_r s + 1)^2, digest C8
  check_estimator(c, cfg.estimator);
  if (cfg.controller.type == ControllerType::kArc)  // only arc's slave runs the estimator
    check_estimator_rate(c, cfg.estimator, cfg.run.rate_hz, arm_joint_count(cfg.arm));
  check_delay(c, "channel.forward", cfg.channel.forward);
  check_delay(c, "channel.backward", cfg.channel.backward);
  check_safety(c, cfg);
  check_delay_load(c, "channel.forward", cfg.channel.forward, cfg.run.rate_hz);
  check_delay_load(c, "channel.backward", cfg.channel.backward, cfg.run.rate_hz);
  check_delay_in_run(c, "channel.forward", cfg.channel.forward, cfg.run.duration_s);
  check_delay_in_run(c, "channel.backward", cfg.channel.backward, cfg.run.duration_s);
  check_dds(c, cfg.dds);
  check_security(c, cfg.security, cfg.dds);
}

}  // namespace teleop
