// validate(): range and consistency rules of ExperimentConfig (config/README.md lists them).
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "config_schema.hpp"
#include "config_text.hpp"
#include "teleop/config/config_loader.hpp"

namespace teleop {
namespace {

using config_detail::format_double;

std::string last_segment(const std::string& key) {
  const auto dot = key.rfind('.');
  return dot == std::string::npos ? key : key.substr(dot + 1);
}

std::string indexed(const std::string& key, std::size_t i) {
  return last_segment(key) + "[" + std::to_string(i) + "]";
}

/// Schema visitor: every number of the config must be finite (a config built in code may not be).
class FiniteCheck {
 public:
  explicit FiniteCheck(const std::string& file) : file_(file) {}

  template <class Body>
  void section(const char* key, Body&& body) {
    const std::string saved = path_;
    path_ = child(key);
    body();
    path_ = saved;
  }
  void field(const char* key, double v) {
    if (!std::isfinite(v)) throw ConfigError(file_, child(key), "must be finite (got " + format_double(v) + ")");
  }
  template <class T>
  void field(const char*, const T&) {}  // strings, integers, bools cannot be non-finite
  template <std::size_t N>
  void list(const char* key, const std::array<double, N>& v, config_detail::Shape) {
    for (std::size_t i = 0; i < N; ++i)
      if (!std::isfinite(v[i]))
        throw ConfigError(file_, child(key),
                          "must be finite (got " + indexed(key, i) + "=" + format_double(v[i]) + ")");
  }
  template <std::size_t N>
  void optional_list(const char* key, bool is_set, const std::array<double, N>& v) {
    if (is_set) list(key, v, config_detail::Shape::kList);
  }
  template <class E, std::size_t N>
  void enumeration(const char*, const E&, const config_detail::EnumName<E> (&)[N]) {}

 private:
  std::string child(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file_;
  std::string path_;
};

/// Range rules; each failure names the full key path.
class Checks {
 public:
  explicit Checks(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& detail) const {
    throw ConfigError(file_, key, detail);
  }

  void greater(const std::string& key, double v, double lo) const {
    if (!(v > lo)) fail(key, "must be > " + format_double(lo) + " (got " + format_double(v) + ")");
  }
  void at_least(const std::string& key, double v, double lo) const {
    if (!(v >= lo)) fail(key, "must be >= " + format_double(lo) + " (got " + format_double(v) + ")");
  }
  template <std::size_t N>
  void greater(const std::string& key, const std::array<double, N>& v, double lo) const {
    for (std::size_t i = 0; i < N; ++i)
      if (!(v[i] > lo))
        fail(key, "must be > " + format_double(lo) + " element-wise (got " + indexed(key, i) + "=" +
                      format_double(v[i]) + ")");
  }
  template <std::size_t N>
  void at_least(const std::string& key, const std::array<double, N>& v, double lo) const {
    for (std::size_t i = 0; i < N; ++i)
      if (!(v[i] >= lo))
        fail(key, "must be >= " + format_double(lo) + " element-wise (got " + indexed(key, i) + "=" +
                      format_double(v[i]) + ")");
  }
  /// min <= max element-wise; the error names min_key.
  template <std::size_t N>
  void ordered(const std::string& min_key, const std::array<double, N>& lo, const std::string& max_key,
               const std::array<double, N>& hi) const {
    for (std::size_t i = 0; i < N; ++i)
      if (lo[i] > hi[i])
        fail(min_key, "must be <= " + max_key + " element-wise (got " + indexed(min_key, i) + "=" +
                          format_double(lo[i]) + " > " + indexed(max_key, i) + "=" + format_double(hi[i]) + ")");
  }
  /// lo <= x <= hi element-wise. A value below lo fails `below_key`, above hi fails `above_key`;
  /// `claim` is the rule ("must contain ..."), `x_name` names x in the message.
  template <std::size_t N>
  void inside(const std::string& below_key, const std::string& above_key, const std::string& claim,
              const std::string& x_name, const std::array<double, N>& x, const std::string& min_key,
              const std::array<double, N>& lo, const std::string& max_key, const std::array<double, N>& hi) const {
    for (std::size_t i = 0; i < N; ++i) {
      const std::string xi = x_name + "[" + std::to_string(i) + "]=" + format_double(x[i]);
      if (x[i] < lo[i])
        fail(below_key, claim + " (got " + xi + " < " + indexed(min_key, i) + "=" + format_double(lo[i]) + ")");
      if (x[i] > hi[i])
        fail(above_key, claim + " (got " + xi + " > " + indexed(max_key, i) + "=" + format_double(hi[i]) + ")");
    }
  }

 private:
  std::string file_;
};

/// theta of the point-mass two-link arm (4.3): [l2^2 m2 + l1^2 (m1+m2), l1 l2 m2, l2^2 m2, l2 m2, l1 (m1+m2)].
ArmParamArray true_theta(const ArmConfig& a) {
  return {a.l2 * a.l2 * a.m2 + a.l1 * a.l1 * (a.m1 + a.m2), a.l1 * a.l2 * a.m2, a.l2 * a.l2 * a.m2,
          a.l2 * a.m2, a.l1 * (a.m1 + a.m2)};
}

void check_run(const Checks& c, const RunConfig& r) {
  if (r.name.empty()) c.fail("run.name", "must not be empty");
  c.greater("run.duration_s", r.duration_s, 0.0);
  c.greater("run.rate_hz", r.rate_hz, 0.0);
  c.greater("run.telemetry_rate_hz", r.telemetry_rate_hz, 0.0);
  if (r.telemetry_rate_hz > r.rate_hz)
    c.fail("run.telemetry_rate_hz", "must be <= run.rate_hz (got " + format_double(r.telemetry_rate_hz) +
                                        " > " + format_double(r.rate_hz) + ")");
  c.greater("run.window_s", r.window_s, 0.0);
  c.greater("run.settle_threshold", r.settle_threshold, 0.0);
  c.greater("run.divergence_bound", r.divergence_bound, 0.0);
}

void check_arm(const Checks& c, const ArmConfig& a) {  // (4.3)
  c.greater("arm.m1", a.m1, 0.0);
  c.greater("arm.m2", a.m2, 0.0);
  c.greater("arm.l1", a.l1, 0.0);
  c.greater("arm.l2", a.l2, 0.0);
  c.at_least("arm.g", a.g, 0.0);
}

void check_human(const Checks& c, const HumanInputConfig& h) {  // tau_hum (4.2)
  c.greater("human.period_s", h.period_s, 0.0);
  if (h.kind != HumanInputConfig::Kind::kCsv) return;
  const std::string key = "human.csv_path";
  if (h.csv_t.empty()) c.fail(key, "human.kind is csv but no samples are loaded (csv_t is empty)");
  if (h.csv_tau.size() != h.csv_t.size())
    c.fail(key, "csv_t has " + std::to_string(h.csv_t.size()) + " samples but csv_tau has " +
                    std::to_string(h.csv_tau.size()));
  for (std::size_t i = 0; i < h.csv_t.size(); ++i) {
    if (!std::isfinite(h.csv_t[i]) || !std::isfinite(h.csv_tau[i][0]) || !std::isfinite(h.csv_tau[i][1]))
      c.fail(key, "sample " + std::to_string(i) + " is not finite");
    if (i > 0 && !(h.csv_t[i] > h.csv_t[i - 1]))
      c.fail(key, "csv_t must be strictly increasing (csv_t[" + std::to_string(i) + "]=" +
                      format_double(h.csv_t[i]) + " after " + format_double(h.csv_t[i - 1]) + ")");
  }
}

void check_environment(const Checks& c, const EnvironmentConfig& e) {  // (2.7)
  c.at_least("environment.B", e.B, 0.0);
  c.at_least("environment.K", e.K, 0.0);
}

void check_target(const Checks& c, const TargetConfig& t) {
  if (!t.theta_set) return;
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
  if (!a.projection.enabled) return;
  const std::string min_key = side + ".projection.min", max_key = side + ".projection.max";
  c.ordered(min_key, a.projection.min, max_key, a.projection.max);
  if (a.theta_hat0_set)
    c.inside(min_key, max_key, "must contain the initial estimate " + side + ".theta_hat0", "theta_hat0",
             a.theta_hat0, min_key, a.projection.min, max_key, a.projection.max);
  else  // the estimate starts from the true theta
    c.inside(min_key, max_key, "must contain the true theta of (4.3) (the initial estimate: theta_hat0 is not set)",
             "theta", true_theta(arm), min_key, a.projection.min, max_key, a.projection.max);
}

void check_estimator(const Checks& c, const EstimatorConfig& e) {  // (3.38)-(3.44), digest C5
  c.at_least("estimator.nu", e.nu, 0.0);
  c.at_least("estimator.alpha", e.alpha, 0.0);
  c.greater("estimator.beta_max", e.beta_max, 0.0);
  c.greater("estimator.gamma0", e.gamma0, 0.0);
  if (e.gamma0 > e.beta_max)
    c.fail("estimator.gamma0", "must be <= estimator.beta_max (got " + format_double(e.gamma0) + " > " +
                                   format_double(e.beta_max) + ")");
  c.ordered("estimator.min", e.min, "estimator.max", e.max);
  c.inside("estimator.theta0", "estimator.theta0", "must lie inside [estimator.min, estimator.max]", "theta0",
           e.theta0, "estimator.min", e.min, "estimator.max", e.max);
  c.greater("estimator.observer_gain", e.observer_gain, 0.0);
}

void check_delay(const Checks& c, const std::string& dir, const DelayProcessConfig& d) {  // (2.8)
  c.at_least(dir + ".value_s", d.value_s, 0.0);
  c.at_least(dir + ".min_s", d.min_s, 0.0);
  c.at_least(dir + ".max_s", d.max_s, 0.0);
  if (d.min_s > d.max_s)
    c.fail(dir + ".min_s", "must be <= " + dir + ".max_s (got " + format_double(d.min_s) + " > " +
                               format_double(d.max_s) + ")");
  c.greater(dir + ".hold_s", d.hold_s, 0.0);
  if (!(d.max_rate > 0.0 && d.max_rate < 1.0))
    c.fail(dir + ".max_rate", "must be in (0, 1) so the order of samples is kept (got " +
                                  format_double(d.max_rate) + ")");
  if (!(d.loss >= 0.0 && d.loss < 1.0))
    c.fail(dir + ".loss", "must be in [0, 1) (got " + format_double(d.loss) + ")");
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
                      format_double(d.trace_t[i]) + " after " + format_double(d.trace_t[i - 1]) + ")");
    if (d.trace_delay[i] < 0.0)
      c.fail(key, "delays must be >= 0 (got trace_delay[" + std::to_string(i) + "]=" +
                      format_double(d.trace_delay[i]) + ")");
  }
}

void check_dds(const Checks& c, const DdsConfig& d) {
  // 0..232 with Cyclone's default ports; 233..252 need config/cyclonedds/high_domains.xml (its ports).
  if (d.domain < 0 || d.domain > 252)
    c.fail("dds.domain", "must be a DDS domain id in 0..252 (got " + std::to_string(d.domain) +
                             "; above 232 also add config/cyclonedds/high_domains.xml to CYCLONEDDS_URI)");
  if (d.topic_prefix.empty()) c.fail("dds.topic_prefix", "must not be empty");
  for (char ch : d.topic_prefix)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
          ch == '/'))
      c.fail("dds.topic_prefix", "may contain only letters, digits, '_' and '/' (got '" + d.topic_prefix + "')");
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
  FiniteCheck finite(file);
  config_detail::visit_experiment(finite, cfg);
  const Checks c(file);
  check_run(c, cfg.run);
  check_arm(c, cfg.arm);
  c.greater("disturbance.period_s", cfg.disturbance.period_s, 0.0);  // (4.4)
  check_human(c, cfg.human);
  check_environment(c, cfg.environment);
  check_target(c, cfg.target);
  check_controller(c, "master", cfg.master, cfg.arm);
  check_controller(c, "slave", cfg.slave, cfg.arm);
  c.greater("slave.Z_r", cfg.slave.Z_r, 0.0);  // H_r = 1/(Z_r s + 1)^2, digest C8
  check_estimator(c, cfg.estimator);
  check_delay(c, "channel.forward", cfg.channel.forward);
  check_delay(c, "channel.backward", cfg.channel.backward);
  check_dds(c, cfg.dds);
  check_security(c, cfg.security, cfg.dds);
}

}  // namespace teleop
