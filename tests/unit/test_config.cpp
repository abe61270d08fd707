// Tests of the strict YAML loader (config_loader.hpp), the shipped configs and the CSV reader.
#include <gtest/gtest.h>

#include <algorithm>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "teleop/config/arm_size.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/config/config_loader.hpp"
#include "expect_config_error.hpp"
#include "teleop/io/csv_table.hpp"
#include "scratch_dir.hpp"
#include "unit_shared.hpp"

namespace teleop {
namespace {

/// This thread's CPU time in s (CLOCK_THREAD_CPUTIME_ID): what a computation costs, whatever the load.
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
using teleop::test::kConfigDir;
using teleop::test::ScratchDir;  // a fresh directory per test, removed afterwards
using teleop::test::kTwoLinkJoints;  // the defaults' and case1's arm
using teleop::test::kTwoLinkParams;

void expect_array_eq(const char* what, const double* a, const double* b, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) EXPECT_DOUBLE_EQ(a[i], b[i]) << what << "[" << i << "]";
}
template <std::size_t N>
void expect_array_eq(const char* what, const std::array<double, N>& a, const std::array<double, N>& b) {
  expect_array_eq(what, a.data(), b.data(), N);
}
void expect_array_eq(const char* what, const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size()) << what;
  expect_array_eq(what, a.data(), b.data(), a.size());
}

// ---------------------------------------------------------------------------------------------
// Defaults: the digest's values (sections 2-9), written here from the digest, not the code.

void expect_digest_defaults(const ExperimentConfig& c) {
  EXPECT_DOUBLE_EQ(c.run.rate_hz, 1000.0);  // 1 kHz (digest 8)
  EXPECT_DOUBLE_EQ(c.arm.m1, 4.0);          // (4.3)
  EXPECT_DOUBLE_EQ(c.arm.m2, 0.5);
  EXPECT_DOUBLE_EQ(c.arm.l1, 0.5);
  EXPECT_DOUBLE_EQ(c.arm.l2, 0.5);
  EXPECT_DOUBLE_EQ(c.arm.g, 9.81);
  EXPECT_EQ(c.arm.coriolis, CoriolisForm::kChristoffel);  // digest C2
  // Delta = 3 sin(4 pi t / 3): amplitude 3, angular frequency 4 pi / 3 (4.4).
  for (int j = 0; j < kTwoLinkJoints; ++j) {
    EXPECT_DOUBLE_EQ(c.disturbance.amplitude[j], 3.0);
    EXPECT_NEAR(2.0 * kPi / c.disturbance.period_s[j], 4.0 * kPi / 3.0, 1e-12);
    EXPECT_DOUBLE_EQ(c.disturbance.phase_rad[j], 0.0);
  }
  // tau_hum = [sin(0.1 pi t), sin(pi t / 5)] (4.2).
  EXPECT_EQ(c.human.kind, HumanInputConfig::Kind::kSine);
  EXPECT_DOUBLE_EQ(c.human.amplitude[0], 1.0);
  EXPECT_DOUBLE_EQ(c.human.amplitude[1], 1.0);
  EXPECT_NEAR(2.0 * kPi / c.human.period_s[0], 0.1 * kPi, 1e-12);
  EXPECT_NEAR(2.0 * kPi / c.human.period_s[1], kPi / 5.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.human.offset[0], 0.0);
  EXPECT_DOUBLE_EQ(c.human.offset[1], 0.0);
  // Foam (4.2).
  EXPECT_DOUBLE_EQ(c.environment.B, 4.5);
  EXPECT_DOUBLE_EQ(c.environment.K, 100.0);
  EXPECT_DOUBLE_EQ(c.environment.C, -0.2);
  EXPECT_FALSE(c.target.theta_set);  // nominal arm, G_d = 0 (digest 5)
  // Gains (4.4, digest 8).
  for (const ArmControllerConfig* a : {static_cast<const ArmControllerConfig*>(&c.master),
                                       static_cast<const ArmControllerConfig*>(&c.slave)}) {
    for (int j = 0; j < kTwoLinkJoints; ++j) {
      EXPECT_DOUBLE_EQ(a->K1[j], 1.0);
      EXPECT_DOUBLE_EQ(a->K2[j], 1.0);
      EXPECT_DOUBLE_EQ(a->Kd[j], 5.0);
      EXPECT_DOUBLE_EQ(a->q0[j], 0.0);
      EXPECT_DOUBLE_EQ(a->qdot0[j], 0.0);
    }
    EXPECT_FALSE(a->theta_hat0_set);  // start from the true theta (digest 8)
    EXPECT_EQ(a->adaptive_law, AdaptiveLawSign::kResolved);  // digest C3
    EXPECT_EQ(a->update_order, UpdateOrder::kUpdateFirst);   // digest 5
    EXPECT_DOUBLE_EQ(a->boundary_layer, 0.0);
    EXPECT_FALSE(a->projection.enabled);
  }
  for (int i = 0; i < kTwoLinkParams; ++i) {
    EXPECT_DOUBLE_EQ(c.master.gamma[i], 40.0);
    EXPECT_DOUBLE_EQ(c.slave.gamma[i], 60.0);
  }
  EXPECT_DOUBLE_EQ(c.slave.Z_r, 0.05);  // digest C8
  // Estimator (4.4, digest C4-C6).
  EXPECT_DOUBLE_EQ(c.estimator.nu, 0.02);
  EXPECT_DOUBLE_EQ(c.estimator.alpha, 0.1);
  EXPECT_DOUBLE_EQ(c.estimator.beta_max, 5000.0);
  EXPECT_DOUBLE_EQ(c.estimator.gamma0, 100.0);
  expect_array_eq("theta0", c.estimator.theta0, EnvParamArray{2.0, 50.0, 0.0});
  expect_array_eq("min", c.estimator.min, EnvParamArray{0.0, 0.0, -10.0});
  expect_array_eq("max", c.estimator.max, EnvParamArray{20.0, 200.0, 10.0});
  EXPECT_EQ(c.estimator.sign, EstimatorSign::kResolved);
  EXPECT_EQ(c.estimator.source, MeasurementSource::kSensor);
  // Channel: random delays in [0, 2] s, newest-by-stamp receiver (4.4, digest 9).
  EXPECT_EQ(c.channel.policy, ReceiverPolicy::kNewestByStamp);
  for (const DelayProcessConfig* d : {&c.channel.forward, &c.channel.backward}) {
    EXPECT_EQ(d->kind, DelayProcessConfig::Kind::kUniform);
    EXPECT_DOUBLE_EQ(d->min_s, 0.0);
    EXPECT_DOUBLE_EQ(d->max_s, 2.0);
    EXPECT_DOUBLE_EQ(d->loss, 0.0);
  }
}

TEST(ConfigDefaults, StructDefaultsAreTheDigestValues) {
  const ExperimentConfig c;
  expect_digest_defaults(c);
  EXPECT_NO_THROW(validate(c));
}

TEST(ConfigDefaults, EmptyMapGivesTheDigestValues) {
  const ExperimentConfig c = parse_experiment_config("{}\n", "empty.yaml");
  expect_digest_defaults(c);
  EXPECT_EQ(c.source_file, "empty.yaml");
}

TEST(ConfigDefaults, EmptySectionsKeepDefaults) {
  expect_digest_defaults(parse_experiment_config("run:\narm: {}\nmaster:\n", "sections.yaml"));
}

TEST(ConfigDefaults, DefaultArmGivesTheDigestTheta) {
  // The digest's theta = [1.25, 0.125, 0.125, 0.25, 2.25] must lie in projection bounds built
  // tightly around it, and must fall outside when any one bound is moved past it.
  const ParamList theta{1.25, 0.125, 0.125, 0.25, 2.25};
  ExperimentConfig c;
  c.master.projection.enabled = true;
  for (int i = 0; i < kTwoLinkParams; ++i) {
    c.master.projection.min[i] = theta[i] - 1e-9;
    c.master.projection.max[i] = theta[i] + 1e-9;
  }
  EXPECT_NO_THROW(validate(c));
  for (int i = 0; i < kTwoLinkParams; ++i) {
    ExperimentConfig low = c, high = c;
    low.master.projection.max[i] = theta[i] - 1e-6;
    high.master.projection.min[i] = theta[i] + 1e-6;
    low.master.projection.min[i] = theta[i] - 1.0;
    high.master.projection.max[i] = theta[i] + 1.0;
    EXPECT_EQ(expect_config_error([&] { validate(low); }).key_path(), "master.projection.max") << i;
    EXPECT_EQ(expect_config_error([&] { validate(high); }).key_path(), "master.projection.min") << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Shipped configs.

/// Every key path (maps only; lists are leaves) of a YAML tree.
void collect_keys(const YAML::Node& n, const std::string& prefix, std::set<std::string>& out) {
  if (!n.IsMap()) return;
  for (const auto& kv : n) {
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    out.insert(key);
    collect_keys(kv.second, key, out);
  }
}

class ShippedConfig : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedConfig, LoadsAndListsEveryKey) {
  const std::string path = kConfigDir + "/" + GetParam();
  ExperimentConfig c;
  ASSERT_NO_THROW(c = load_experiment_config(path));
  EXPECT_EQ(c.run.name + ".yaml", GetParam());
  // The file is written fully: its keys are exactly the keys the loader knows (as dumped).
  std::set<std::string> file_keys, all_keys;
  collect_keys(YAML::LoadFile(path), "", file_keys);
  collect_keys(YAML::Load(to_yaml(ExperimentConfig{})), "", all_keys);
  EXPECT_EQ(file_keys, all_keys);
  // The shared physics of all studies is the thesis's (only the study's knobs differ).
  EXPECT_DOUBLE_EQ(c.environment.K, 100.0);
  EXPECT_DOUBLE_EQ(c.arm.m1, 4.0);
  EXPECT_DOUBLE_EQ(c.slave.Z_r, 0.05);
}

INSTANTIATE_TEST_SUITE_P(All, ShippedConfig,
                         ::testing::Values("case1_sine.yaml", "case2_square.yaml", "mismatch_5pct.yaml",
                                           "delay200.yaml", "bursty_loss.yaml"));

TEST(ShippedConfigs, Case1IsTheDefaultExperiment) {
  ExperimentConfig c = load_experiment_config(kConfigDir + "/case1_sine.yaml");
  expect_digest_defaults(c);
  EXPECT_DOUBLE_EQ(c.run.duration_s, 60.0);
}

TEST(ShippedConfigs, Case2IsSquareFromZeroEstimate) {
  const ExperimentConfig c = load_experiment_config(kConfigDir + "/case2_square.yaml");
  EXPECT_EQ(c.human.kind, HumanInputConfig::Kind::kSquare);
  EXPECT_DOUBLE_EQ(c.human.amplitude[0], 1.0);
  EXPECT_DOUBLE_EQ(c.human.period_s[0], 20.0);
  EXPECT_DOUBLE_EQ(c.human.period_s[1], 10.0);
  expect_array_eq("theta0", c.estimator.theta0, EnvParamArray{0.0, 0.0, 0.0});
}

TEST(ShippedConfigs, MismatchStartsFivePercentLow) {
  const ExperimentConfig c = load_experiment_config(kConfigDir + "/mismatch_5pct.yaml");
  const ParamList theta{1.25, 0.125, 0.125, 0.25, 2.25};  // (4.3)
  for (const ArmControllerConfig* a : {static_cast<const ArmControllerConfig*>(&c.master),
                                       static_cast<const ArmControllerConfig*>(&c.slave)}) {
    ASSERT_TRUE(a->theta_hat0_set);
    for (int i = 0; i < kTwoLinkParams; ++i)  // the thesis rounds 0.11875 to 0.1188
      EXPECT_NEAR(a->theta_hat0[i], 0.95 * theta[i], 1e-4) << i;
  }
}

TEST(ShippedConfigs, BurstyLossIsCase1WithGilbertElliottLossAndOneOutage) {
  const ExperimentConfig c = load_experiment_config(kConfigDir + "/bursty_loss.yaml");
  const ExperimentConfig case1 = load_experiment_config(kConfigDir + "/case1_sine.yaml");
  for (const DelayProcessConfig* d : {&c.channel.forward, &c.channel.backward}) {
    EXPECT_EQ(d->loss_model, LossModelKind::kGilbertElliott);
    const double pi_b = d->ge.p_good_to_bad / (d->ge.p_good_to_bad + d->ge.p_bad_to_good);
    EXPECT_NEAR(pi_b * d->ge.loss_bad + (1.0 - pi_b) * d->ge.loss_good, 0.2, 1e-12);  // 20 % average loss
    EXPECT_NEAR(1.0 / d->ge.p_bad_to_good, 50.0, 1e-9);                                // mean burst, samples
    ASSERT_EQ(d->outage.size(), 1u);
    EXPECT_DOUBLE_EQ(d->outage[0].end_s - d->outage[0].start_s, 2.0);
    EXPECT_LT(d->outage[0].end_s, c.run.duration_s);
  }
  ExperimentConfig same = c;  // everything else is Case 1
  same.run.name = case1.run.name;
  same.source_file = case1.source_file;
  same.channel.forward = case1.channel.forward;
  same.channel.backward = case1.channel.backward;
  EXPECT_EQ(to_yaml(same), to_yaml(case1));
}

TEST(ShippedConfigs, Delay200UsesOrderKeepingLongDelays) {
  const ExperimentConfig c = load_experiment_config(kConfigDir + "/delay200.yaml");
  for (const DelayProcessConfig* d : {&c.channel.forward, &c.channel.backward}) {
    EXPECT_EQ(d->kind, DelayProcessConfig::Kind::kSmooth);
    EXPECT_DOUBLE_EQ(d->min_s, 0.0);
    EXPECT_DOUBLE_EQ(d->max_s, 200.0);
    EXPECT_DOUBLE_EQ(d->max_rate, 0.5);
  }
  EXPECT_GE(c.run.duration_s, 3 * 200.0);  // several maximum delays
}

// ---------------------------------------------------------------------------------------------
// Errors: each names the file and the full key path.

struct BadCase {
  const char* yaml;
  const char* key_path;
  const char* message_part;  // a fragment the message must contain ("" = none)
};
// A case in its test's name (CTest's name is the printed parameter) instead of the default dump of
// the struct's bytes, whose pointers change with every build: one line, runs of blanks and newlines
// as one space, bytes outside printable ASCII as \xNN.
std::string one_line(const char* text) {
  std::string out;
  for (const char* p = text; *p; ++p) {
    const unsigned char ch = static_cast<unsigned char>(*p == '\n' ? ' ' : *p);
    if (ch == ' ' && (out.empty() || out.back() == ' ')) continue;
    if (ch < 0x20 || ch > 0x7e) {
      static const char* const kHex = "0123456789ABCDEF";
      out += {'\\', 'x', kHex[ch >> 4], kHex[ch & 15]};
    } else {
      out += static_cast<char>(ch);
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}
// The key and the YAML: unique per case.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.key_path << ", yaml: " << one_line(c.yaml); }

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, IsRejectedNamingFileAndKey) {
  ScratchDir dir;
  const BadCase& bc = GetParam();
  const std::string path = dir.write("bad_config.yaml", bc.yaml);
  const ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  const std::string what = e.what();
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.key_path(), bc.key_path) << what;
  EXPECT_NE(what.find("bad_config.yaml"), std::string::npos) << what;
  EXPECT_NE(what.find(std::string(bc.key_path) + ": "), std::string::npos) << what;
  EXPECT_NE(what.find(bc.message_part), std::string::npos) << what;
  EXPECT_GT(e.line(), 0) << what;  // every key here comes from the file
}

INSTANTIATE_TEST_SUITE_P(
    UnknownKeys, BadConfig,
    ::testing::Values(BadCase{"runn: {}\n", "runn", "did you mean 'run'"},
                      BadCase{"run:\n  rate: 5\n", "run.rate", "unknown key"},
                      BadCase{"channel:\n  forward:\n    lost: 0.1\n", "channel.forward.lost", "did you mean 'loss'"},
                      BadCase{"master:\n  projection:\n    enable: true\n", "master.projection.enable",
                              "did you mean 'enabled'"},
                      BadCase{"slave:\n  Zr: 0.1\n", "slave.Zr", "unknown key"},
                      BadCase{"master:\n  Z_r: 0.1\n", "master.Z_r", "unknown key"},  // slave only
                      BadCase{"run: {seed: 1}\nrun: {seed: 2}\n", "run", "duplicate key"}));

INSTANTIATE_TEST_SUITE_P(
    WrongTypes, BadConfig,
    ::testing::Values(BadCase{"run:\n  rate_hz: fast\n", "run.rate_hz", "expected a number"},
                      BadCase{"run:\n  duration_s: \"60\"\n", "run.duration_s", "string"},
                      BadCase{"arm:\n  m1: [1, 2]\n", "arm.m1", "expected a number"},
                      BadCase{"master:\n  K1: [1, 2, 3]\n", "master.K1", "list of 2"},
                      BadCase{"slave:\n  gamma: [1, 2]\n", "slave.gamma", "list of 5"},
                      BadCase{"estimator:\n  theta0: 5\n", "estimator.theta0", "list of 3"},
                      BadCase{"target:\n  theta: [1, 2, 3, 4]\n", "target.theta", "list of 5"},
                      BadCase{"master:\n  theta_hat0: 1.0\n", "master.theta_hat0", "list of 5"},
                      BadCase{"disturbance:\n  amplitude: [1, x]\n", "disturbance.amplitude", "element [1]"},
                      BadCase{"arm:\n  l1: .nan\n", "arm.l1", "finite"},
                      BadCase{"run:\n  duration_s: -.inf\n", "run.duration_s", "finite"},
                      BadCase{"human:\n  offset: [0, 1e999]\n", "human.offset", "finite"},
                      BadCase{"environment:\n  contact:\n    enabled: maybe\n", "environment.contact.enabled",
                              "true or false"},
                      BadCase{"arm:\n  coriolis: christofel\n", "arm.coriolis", "did you mean 'christoffel'"},
                      BadCase{"channel:\n  policy: oldest\n", "channel.policy", "newest|latest_arrival"},
                      BadCase{"channel:\n  backward:\n    process: gaussian\n", "channel.backward.process",
                              "must be one of"},
                      BadCase{"run: 5\n", "run", "expected a section"},
                      BadCase{"run:\n  seed: 1.5\n", "run.seed", "integer"},
                      BadCase{"run:\n  seed: -3\n", "run.seed", ">= 0"},
                      BadCase{"dds:\n  domain: zero\n", "dds.domain", "integer"},
                      BadCase{"run:\n  name: [a, b]\n", "run.name", "expected a string"}));

INSTANTIATE_TEST_SUITE_P(
    OutOfRange, BadConfig,
    ::testing::Values(
        BadCase{"master:\n  K1: [1, 0]\n", "master.K1", "K1[1]=0"},
        BadCase{"slave:\n  K2: -1\n", "slave.K2", "must be > 0"},
        BadCase{"master:\n  Kd: [5, -0.5]\n", "master.Kd", "must be >= 0"},
        BadCase{"master:\n  gamma: 0\n", "master.gamma", "must be > 0"},
        BadCase{"slave:\n  Z_r: 0\n", "slave.Z_r", "must be > 0"},
        BadCase{"run:\n  rate_hz: 0\n", "run.rate_hz", "must be in [1, 100000]"},
        BadCase{"run:\n  duration_s: -1\n", "run.duration_s", "must be > 0"},
        BadCase{"run:\n  telemetry_rate_hz: 0\n", "run.telemetry_rate_hz", "must be > 0"},
        BadCase{"run:\n  telemetry_rate_hz: 2000\n", "run.telemetry_rate_hz", "<= run.rate_hz"},
        BadCase{"run:\n  window_s: 0\n", "run.window_s", "must be > 0"},
        BadCase{"arm:\n  m1: 0\n", "arm.m1", "must be > 0"},
        BadCase{"arm:\n  m2: -0.5\n", "arm.m2", "must be > 0"},
        BadCase{"arm:\n  l1: 0\n", "arm.l1", "must be > 0"},
        BadCase{"arm:\n  l2: -1\n", "arm.l2", "must be > 0"},
        BadCase{"channel:\n  forward:\n    min_s: 3\n    max_s: 2\n", "channel.forward.min_s", "<= channel.forward.max_s"},
        BadCase{"channel:\n  backward:\n    value_s: -1\n", "channel.backward.value_s", ">= 0"},
        BadCase{"channel:\n  forward:\n    min_s: -1\n", "channel.forward.min_s", ">= 0"},
        BadCase{"channel:\n  forward:\n    max_rate: 1\n", "channel.forward.max_rate", "(0, 1)"},
        BadCase{"channel:\n  backward:\n    max_rate: 0\n", "channel.backward.max_rate", "(0, 1)"},
        BadCase{"channel:\n  forward:\n    hold_s: 0\n", "channel.forward.hold_s", "must be > 0"},
        BadCase{"channel:\n  forward:\n    loss: 1\n", "channel.forward.loss", "[0, 1)"},
        BadCase{"channel:\n  backward:\n    loss: -0.1\n", "channel.backward.loss", "[0, 1)"},
        BadCase{"channel:\n  forward:\n    loss_model: gilbert\n", "channel.forward.loss_model",
                "bernoulli|gilbert_elliott"},
        BadCase{"channel:\n  forward:\n    ge: {p_good_to_bad: 1.5}\n", "channel.forward.ge.p_good_to_bad", "[0, 1]"},
        BadCase{"channel:\n  backward:\n    ge: {p_bad_to_good: 0}\n", "channel.backward.ge.p_bad_to_good",
                "never ends"},
        BadCase{"channel:\n  forward:\n    ge: {loss_good: 1}\n", "channel.forward.ge.loss_good", "[0, 1)"},
        BadCase{"channel:\n  forward:\n    ge: {loss_bad: -0.5}\n", "channel.forward.ge.loss_bad", "[0, 1]"},
        BadCase{"channel:\n  forward:\n    outage: [[5, 4]]\n", "channel.forward.outage",
                "window [0] = [5, 4): start_s must be < end_s"},
        BadCase{"channel:\n  forward:\n    outage: [[1, 3], [2, 4]]\n", "channel.forward.outage",
                "window [1] = [2, 4): windows must be in time order and must not overlap"},
        BadCase{"channel:\n  backward:\n    outage: [[-1, 2]]\n", "channel.backward.outage", "start_s must be >= 0"},
        BadCase{"channel:\n  forward:\n    outage: [[1, 2, 3]]\n", "channel.forward.outage",
                "element [0]: expected a pair [start_s, end_s], got a list of 3"},
        BadCase{"channel:\n  forward:\n    outage: [1, 2]\n", "channel.forward.outage", "expected a pair"},
        BadCase{"channel:\n  forward:\n    outage: 5\n", "channel.forward.outage", "expected a list of"},
        BadCase{"channel:\n  forward:\n    outage: [[1, .inf]]\n", "channel.forward.outage", "finite"},
        BadCase{"estimator:\n  nu: -0.1\n", "estimator.nu", ">= 0"},
        BadCase{"estimator:\n  alpha: -1\n", "estimator.alpha", ">= 0"},
        BadCase{"estimator:\n  beta_max: 0\n", "estimator.beta_max", "must be > 0"},
        BadCase{"estimator:\n  gamma0: 0\n", "estimator.gamma0", "must be > 0"},
        BadCase{"estimator:\n  gamma0: 6000\n", "estimator.gamma0", "<= estimator.beta_max"},
        BadCase{"estimator:\n  min: [0, 300, -10]\n", "estimator.min",
                "must be <= estimator.max element-wise (got min[1]=300 > max[1]=200)"},
        BadCase{"estimator:\n  theta0: [2, 250, 0]\n", "estimator.theta0", "theta0[1]=250 > max[1]=200"},
        BadCase{"master:\n  projection:\n    enabled: true\n    min: [0, 0, 0, 0, 0]\n    max: [2, 1, -1, 1, 3]\n",
                "master.projection.min", "min[2]=0 > max[2]=-1"},
        BadCase{"master:\n  theta_hat0: [1, 0.1, 0.1, 0.2, 2]\n  projection:\n    enabled: true\n"
                "    min: [0, 0, 0, 0, 0]\n    max: [2, 1, 1, 0.1, 3]\n",
                "master.projection.max", "theta_hat0[3]=0.2"},
        BadCase{"slave:\n  projection:\n    enabled: true\n    min: [1.3, 0, 0, 0, 0]\n    max: [2, 1, 1, 1, 3]\n",
                "slave.projection.min", "true theta"},
        BadCase{"master:\n  boundary_layer: -0.01\n", "master.boundary_layer", ">= 0"},
        BadCase{"controller:\n  hashemzadeh:\n    eps_min: 0\n", "controller.hashemzadeh.eps_min", "must be > 0"},
        BadCase{"dds:\n  domain: 253\n", "dds.domain", "0..252"},
        BadCase{"dds:\n  domain: -1\n", "dds.domain", "0..252"},
        BadCase{"disturbance:\n  period_s: [1.5, 0]\n", "disturbance.period_s", "must be > 0"},
        BadCase{"target:\n  theta: [0.1, 0.5, 0.125, 0.25, 2.25]\n", "target.theta", "positive-definite"}));

// Derived bounds and caps (config_limits.hpp, delay_line.hpp): the run stays finite in time and memory.
INSTANTIATE_TEST_SUITE_P(
    Caps, BadConfig,
    ::testing::Values(
        BadCase{"run:\n  rate_hz: 0.5\n", "run.rate_hz", "must be in [1, 100000] (got 0.5)"},  // was SIGFPE
        BadCase{"run:\n  rate_hz: 1e9\n", "run.rate_hz", "must be in [1, 100000]"},             // was bad_alloc
        BadCase{"run:\n  duration_s: 2e6\n", "run.duration_s", "must be <= 1e+06 (got 2e+06)"},
        BadCase{"run:\n  duration_s: 1e300\n", "run.duration_s", "within +-1e+12"},
        BadCase{"run:\n  rate_hz: 100000\n  duration_s: 20000\n  window_s: 1\n", "run.duration_s",
                "gives 2e+09 ticks at run.rate_hz = 100000, more than 1e+09"},
        BadCase{"run:\n  duration_s: 10\n  window_s: 20\n", "run.window_s", "must be <= run.duration_s (got 20 > 10)"},
        BadCase{"channel:\n  forward:\n    max_s: 1e5\n", "channel.forward.max_s", "memory cap of 4000000"},
        BadCase{"channel:\n  backward:\n    process: constant\n    value_s: 5000\n", "channel.backward.value_s",
                "delay line of 5001256 samples"},
        BadCase{"run:\n  rate_hz: 100000\n  duration_s: 60\nchannel:\n  forward:\n    max_s: 100\n",
                "channel.forward.max_s", "about 40 s at this rate"},
        BadCase{"channel:\n  forward:\n    process: piecewise\n    hold_s: 1e-9\n", "channel.forward.hold_s",
                "must be >= one period"},
        BadCase{"channel:\n  forward:\n    process: smooth\n    min_s: 0\n    max_s: 1e-12\n", "channel.forward.max_s",
                "redraws many times per period"},
        BadCase{"human:\n  amplitude: [1, 1e13]\n", "human.amplitude", "amplitude[1]=1e+13"},
        BadCase{"run:\n  telemetry_rate_hz: 1e-300\n", "run.telemetry_rate_hz", "must be >= run.rate_hz / 1e+09"},
        BadCase{"disturbance:\n  period_s: [1.5, 1e-300]\n", "disturbance.period_s",
                "must be >= 2/run.rate_hz = 0.002 s, two samples per period (got period_s[1]=1e-300)"},
        BadCase{"human:\n  period_s: 0.001\n", "human.period_s", "two samples per period"},
        // Found by fuzz_config: a name that is not UTF-8 did not survive config.yaml (to_yaml).
        BadCase{"run:\n  name: mismatch_5p\x97\x97\n", "run.name", "UTF-8 text without control characters (byte 11 is not)"},
        BadCase{"run:\n  name: \"a\\tb\"\n", "run.name", "without control characters (byte 1 is not)"},
        BadCase{"run:\n  seed: 18446744073709551616\n", "run.seed", "64-bit"}));

// Audit fixes: inputs that passed every check and then crashed, were clamped, or were silently ignored.
INSTANTIATE_TEST_SUITE_P(
    ArmModelSizes, BadConfig,
    ::testing::Values(
        // g = 0: the two-link regressor loses th4, th5 (3 base parameters); the run crashed in AdaptiveRobustLaw.
        BadCase{"arm:\n  g: 0\n", "arm.g", "the arm has 3 base parameters, not the 5 that gamma, theta_hat0"},
        BadCase{"controller:\n  type: hashemzadeh\narm:\n  g: 0\n", "arm.g", "controller.type hashemzadeh"}));

// Keys of a controller (or loss model) not in use, set off their defaults, were read and ignored.
INSTANTIATE_TEST_SUITE_P(
    UnusedKeys, BadConfig,
    ::testing::Values(
        BadCase{"controller:\n  type: hashemzadeh\nmaster:\n  projection:\n    enabled: true\n    min: 0\n    max: 10\n",
                "master.projection.enabled", "is not used by controller.type hashemzadeh; its estimates are not projected"},
        BadCase{"controller:\n  type: wave\nslave:\n  projection:\n    enabled: true\n", "slave.projection.enabled",
                "controller.type wave"},
        BadCase{"controller:\n  type: hashemzadeh\nslave:\n  adaptive_law: printed\n", "slave.adaptive_law", "hashemzadeh"},
        BadCase{"controller:\n  type: hashemzadeh\nmaster:\n  boundary_layer: 0.01\n", "master.boundary_layer",
                "hashemzadeh's is controller.hashemzadeh.boundary_layer"},
        BadCase{"controller:\n  type: hashemzadeh\nmaster:\n  update_order: torque_first\n", "master.update_order", "hashemzadeh"},
        BadCase{"controller:\n  type: hashemzadeh\nestimator:\n  gamma0: 1000\n", "estimator.gamma0",
                "no environment estimator"},
        BadCase{"controller:\n  type: hashemzadeh\ntarget:\n  theta: [1.5, 0.2, 0.15, 0.3, 2.0]\n", "target.theta",
                "no target model"},
        BadCase{"controller:\n  type: wave\nslave:\n  Z_r: 0.1\n", "slave.Z_r", "no reference filter"},
        BadCase{"controller:\n  type: wave\nestimator:\n  source: observer\n", "estimator.source", "wave"},
        BadCase{"controller:\n  type: tdpa\nmaster:\n  theta_hat0: [1, 0.1, 0.1, 0.2, 2]\n", "master.theta_hat0",
                "only arc and hashemzadeh read it"},
        BadCase{"channel:\n  forward:\n    loss_model: gilbert_elliott\n    loss: 0.5\n", "channel.forward.loss",
                "is not used with channel.forward.loss_model gilbert_elliott (got 0.5)"},
        BadCase{"channel:\n  backward:\n    ge: {loss_bad: 0.5}\n", "channel.backward.ge.loss_bad",
                "is not used with channel.backward.loss_model bernoulli"}));

// The topic prefix: the runtime's rule (Cyclone's), and no empty path segment.
INSTANTIATE_TEST_SUITE_P(
    TopicPrefix, BadConfig,
    ::testing::Values(
        BadCase{"dds:\n  topic_prefix: 9abc\n", "dds.topic_prefix", "not starting with a digit (got '9abc')"},
        BadCase{"dds:\n  topic_prefix: a-b\n", "dds.topic_prefix", "only letters, digits, '_' and '/'"},
        BadCase{"dds:\n  topic_prefix: /\n", "dds.topic_prefix", "empty path segment"},
        BadCase{"dds:\n  topic_prefix: abc/\n", "dds.topic_prefix", "empty path segment (no leading, trailing or doubled '/') (got 'abc/')"},
        BadCase{"dds:\n  topic_prefix: /abc\n", "dds.topic_prefix", "empty path segment"},
        BadCase{"dds:\n  topic_prefix: a//b\n", "dds.topic_prefix", "empty path segment"},
        BadCase{"dds:\n  topic_prefix: \"\"\n", "dds.topic_prefix", "must not be empty"}));

// The estimator's Euler step keeps Gamma_ext positive definite only for alpha >= n / rate_hz.
INSTANTIATE_TEST_SUITE_P(
    EstimatorRate, BadConfig,
    ::testing::Values(
        BadCase{"estimator:\n  alpha: 0\n  gamma0: 1000\n", "estimator.alpha",
                "must be >= n / run.rate_hz = 2 / 1000 = 0.002 (n = the arm's joints): with a smaller alpha one "
                "estimator period can make Gamma_ext indefinite"},
        BadCase{"estimator:\n  alpha: 0.0019\n", "estimator.alpha", "(got 0.0019)"},
        BadCase{"run:\n  rate_hz: 10\n  duration_s: 1\n  window_s: 1\n  telemetry_rate_hz: 10\nestimator:\n  alpha: 0.1\n",
                "estimator.alpha",
                "2 / 10 = 0.2"}));

// Settings the run can never reach.
INSTANTIATE_TEST_SUITE_P(
    NoEffect, BadConfig,
    ::testing::Values(
        BadCase{"run:\n  duration_s: 1\n  window_s: 1\nchannel:\n  forward: {process: constant, value_s: 50}\n",
                "channel.forward.value_s",
                "every delay is at least 50 s, not shorter than the run (run.duration_s = 1 s): no sample sent on "
                "channel.forward would ever arrive"},
        BadCase{"run:\n  duration_s: 1\n  window_s: 1\nchannel:\n  backward: {process: smooth, min_s: 1, max_s: 3}\n",
                "channel.backward.min_s", "at least 1 s"},
        BadCase{"run:\n  duration_s: 1\n  window_s: 1\nchannel:\n  forward:\n    outage: [[0.2, 0.5], [100, 200]]\n",
                "channel.forward.outage",
                "window [1] = [100, 200) starts at or after the end of the run (run.duration_s = 1 s): it would have no effect"},
        BadCase{"run:\n  duration_s: 1\n  window_s: 1\nhuman:\n  kind: step\n  step_time_s: [0.5, 1e9]\n", "human.step_time_s",
                "must be < run.duration_s with human.kind step, or the step never happens (got step_time_s[1]=1e+09 >= 1)"}));

// YAML the docs do not have: hexadecimal numbers, tags, YAML 1.1 booleans.
INSTANTIATE_TEST_SUITE_P(
    Syntax, BadConfig,
    ::testing::Values(
        BadCase{"arm:\n  g: 0x1p3\n", "arm.g", "expected a decimal number, got the hexadecimal '0x1p3'"},
        BadCase{"master:\n  K1: [1, -0X2]\n", "master.K1", "element [1]: expected a decimal number"},
        BadCase{"run:\n  seed: !!int \"5\"\n", "run.seed", "YAML tags are not supported (got !!int)"},
        BadCase{"run:\n  seed: !custom 1\n", "run.seed", "YAML tags are not supported (got !custom)"},
        BadCase{"master:\n  K1: [1, !!float 2]\n", "master.K1", "(got !!float)"},
        BadCase{"run: !!map\n  seed: 1\n", "run", "YAML tags"},
        BadCase{"environment:\n  contact:\n    enabled: yes\n", "environment.contact.enabled", "expected true or false, got 'yes'"},
        BadCase{"master:\n  projection:\n    enabled: on\n", "master.projection.enabled", "got 'on'"},
        BadCase{"controller:\n  wave:\n    gravity_compensation: off\n", "controller.wave.gravity_compensation", "got 'off'"},
        BadCase{"security:\n  enabled: True\n", "security.enabled", "got 'True'"}));

TEST(ConfigAudit, GravityFreeArmRunsWithTheControllersThatAdaptNothing) {
  for (const char* type : {"wave", "tdpa"})
    EXPECT_NO_THROW(parse_experiment_config("arm: {g: 0}\ncontroller: {type: " + std::string(type) + "}\n", "g0.yaml"))
        << type;
  EXPECT_NO_THROW(parse_experiment_config("arm: {g: 0.001}\n", "small_g.yaml"));
}

TEST(ConfigAudit, UrdfProjectionBoxMustContainTheTrueBaseParameters) {
  const std::string panda = kConfigDir + "/panda_sine.yaml";
  ExperimentConfig c;
  ASSERT_NO_THROW(c = load_experiment_config(panda));
  // A box of zeros: the estimates were clamped to 0 from the first step (exit 0).
  const ConfigError e = expect_config_error([&] {
    load_experiment_config(panda, {"master.projection.enabled=true", "master.projection.min=0", "master.projection.max=0"});
  });
  EXPECT_NE(std::string(e.what()).find("must contain the true base parameters theta_b of "), std::string::npos) << e.what();
  EXPECT_TRUE(e.key_path() == "master.projection.min" || e.key_path() == "master.projection.max") << e.what();
  // A box around theta_b is accepted; moving one bound past it is refused, naming that bound.
  const ParamList theta_b = arm_true_params(c.arm);
  ASSERT_EQ(theta_b.size(), c.master.gamma.size());
  c.master.projection.enabled = true;
  c.master.projection.min = c.master.projection.max = theta_b;
  for (std::size_t i = 0; i < theta_b.size(); ++i) {
    c.master.projection.min[i] -= 1e-6 * (1.0 + std::fabs(theta_b[i]));
    c.master.projection.max[i] += 1e-6 * (1.0 + std::fabs(theta_b[i]));
  }
  EXPECT_NO_THROW(validate(c));
  ExperimentConfig high = c;
  high.master.projection.min[3] = theta_b[3] + 1.0;
  high.master.projection.max[3] = theta_b[3] + 2.0;
  EXPECT_EQ(expect_config_error([&] { validate(high); }).key_path(), "master.projection.min");
}

TEST(ConfigAudit, LongDelaysPassWhileSomeSampleCanArrive) {
  // delay200: 0-200 s; a 50 s upper bound in a 1 s run still lets the short delays through.
  EXPECT_NO_THROW(parse_experiment_config(
      "run: {duration_s: 1, window_s: 1}\nchannel:\n  forward: {process: uniform, min_s: 0.5, max_s: 50}\n", "long.yaml"));
  EXPECT_NO_THROW(parse_experiment_config(
      "run: {duration_s: 1, window_s: 1}\nchannel:\n  forward: {process: constant, value_s: 0.999}\n"
      "  backward: {outage: [[0.5, 100]]}\nhuman: {kind: step, step_time_s: 0.999}\n",
      "edge.yaml"));
}

TEST(ConfigAudit, ComparisonsKeepArcsGainsAndTheEstimatorStart) {
  // hashemzadeh starts from theta_hat0; theta0 (Case 2) and arc's gains (the Panda's) are kept by the
  // controller comparisons, which change only controller.type.
  EXPECT_NO_THROW(parse_experiment_config(
      "controller: {type: hashemzadeh}\nmaster: {theta_hat0: [1, 0.1, 0.1, 0.2, 2], K1: 2}\nestimator: {theta0: [0, 0, 0]}\n",
      "hz.yaml"));
  for (const char* type : {"controller.type=wave", "controller.type=hashemzadeh", "controller.type=tdpa"})
    EXPECT_NO_THROW(load_experiment_config(kConfigDir + "/panda_sine.yaml", {type})) << type;
}

TEST(ConfigAudit, DelayTraceEntirelyOutsideTheRunIsRefused) {
  ScratchDir dir;
  dir.write("late.csv", "t,delay\n100,0.3\n200,0.4\n");
  dir.write("early.csv", "t,delay\n-5,0.3\n-1,0.4\n");
  dir.write("inside.csv", "t,delay\n0.5,0.3\n200,0.4\n");
  const std::string run = "run: {duration_s: 1, window_s: 1}\n";
  const std::string late = dir.write("late.yaml", run + "channel:\n  forward: {process: trace, trace_path: late.csv}\n");
  ConfigError e = expect_config_error([&] { load_experiment_config(late); });
  EXPECT_EQ(e.key_path(), "channel.forward.trace_path") << e.what();
  EXPECT_NE(std::string(e.what()).find("the trace's times [100, 200] s lie entirely outside the run [0, run.duration_s "
                                       "= 1 s): the run would see one held delay of 0.3 s"),
            std::string::npos)
      << e.what();
  const std::string early = dir.write("early.yaml", run + "channel:\n  backward: {process: trace, trace_path: early.csv}\n");
  e = expect_config_error([&] { load_experiment_config(early); });
  EXPECT_EQ(e.key_path(), "channel.backward.trace_path") << e.what();
  EXPECT_NE(std::string(e.what()).find("held delay of 0.4 s"), std::string::npos) << e.what();
  const std::string inside = dir.write("inside.yaml", run + "channel:\n  forward: {process: trace, trace_path: inside.csv}\n");
  EXPECT_NO_THROW(load_experiment_config(inside));
}

TEST(ConfigAudit, AliasesCannotExpandPastTheNodeCap) {
  // 7 levels of 10 aliases: 10^7 nodes from ~330 bytes (1.27 GB before the cap); 12 levels: bad_alloc.
  for (int levels : {7, 12}) {
    std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
    for (int i = 1; i <= levels; ++i) {
      const std::string p = "*a" + std::to_string(i - 1);
      text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [" + p;
      for (int k = 1; k < 10; ++k) text += ", " + p;
      text += "]\n";
    }
    const double t0 = thread_cpu_s();
    const ConfigError e = expect_config_error([&] { parse_experiment_config(text, "bomb.yaml"); });
    EXPECT_LT(thread_cpu_s() - t0, 2.0);
    EXPECT_NE(std::string(e.what()).find("YAML nodes from " + std::to_string(text.size()) +
                                         " bytes of text (at most 2 per byte + 16): anchors and aliases"),
              std::string::npos)
        << e.what();
    // The same as a --set value.
    std::string flow = "[&x [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]";
    std::string prev = "*x";
    for (int i = 0; i < levels; ++i) {
      const std::string anchor = "y" + std::to_string(i);
      std::string item = "&" + anchor + " [" + prev;
      for (int k = 1; k < 10; ++k) item += ", " + prev;
      flow += ", " + item + "]";
      prev = "*" + anchor;
    }
    flow += "]";
    const ConfigError o = expect_config_error([&] { parse_experiment_config("{}\n", "o.yaml", {"run.name=" + flow}); });
    EXPECT_EQ(o.key_path(), "run.name") << o.what();
    EXPECT_NE(std::string(o.what()).find("anchors and aliases"), std::string::npos) << o.what();
  }
  // Aliases within the cap are YAML like any other: the slave takes the master's gains.
  const ExperimentConfig c = parse_experiment_config("master: &gains {K1: 2, K2: 3}\nslave: *gains\n", "alias.yaml");
  EXPECT_DOUBLE_EQ(c.slave.K1[1], 2.0);
  EXPECT_DOUBLE_EQ(c.slave.K2[0], 3.0);
}

// The loops run llround(duration_s * rate_hz) ticks and log every llround(rate_hz / telemetry_rate_hz)th:
// what they would round is refused (it ran 0 ticks for 0.0004 s, logged 1000 Hz for 700 Hz).
INSTANTIATE_TEST_SUITE_P(
    WholeTicks, BadConfig,
    ::testing::Values(
        BadCase{"run:\n  duration_s: 0.0004\n  window_s: 0.0001\n", "run.duration_s",
                "must be at least one period 1/run.rate_hz = 0.001 s (got 0.0004)"},
        BadCase{"run:\n  duration_s: 1.2345\n  window_s: 1\n", "run.duration_s",
                "must be a whole number of periods: run.duration_s * run.rate_hz = 1.2345 * 1000 = 1234.5 ticks"},
        BadCase{"run:\n  rate_hz: 3\n  duration_s: 1.5\n  window_s: 1\n", "run.duration_s", "= 1.5 * 3 = 4.5 ticks"},
        BadCase{"run:\n  duration_s: 999999.9995\n  window_s: 1\n", "run.duration_s",  // 1e9 - 0.5 ticks
                "whole number of periods"},
        BadCase{"run:\n  duration_s: 1\n  window_s: 0.0005\n", "run.window_s",
                "must be at least one period 1/run.rate_hz = 0.001 s, else the summary's final window holds no tick "
                "(got 0.0005)"},
        BadCase{"run:\n  telemetry_rate_hz: 700\n", "run.telemetry_rate_hz",
                "must divide run.rate_hz: run.rate_hz / run.telemetry_rate_hz = 1000 / 700 = 1.42857"},
        BadCase{"run:\n  rate_hz: 1000\n  telemetry_rate_hz: 300\n", "run.telemetry_rate_hz", "1000 / 300 = 3.33333"}));

TEST(ConfigRun, WholeNumbersOfTicksPass) {
  struct Run {
    double rate_hz, duration_s, window_s, telemetry_rate_hz;
  };
  for (const Run& r : {Run{1000, 60, 20, 100}, Run{1000, 0.1, 0.001, 1000}, Run{1000, 0.001, 0.001, 1},
                       Run{3, 1.0 / 3, 1.0 / 3, 1}, Run{3, 7, 1.0 / 3, 0.3}, Run{10000, 0.3, 0.0001, 0.1},
                       Run{1000, 1e6, 20, 100}, Run{7, 3, 3.0 / 7, 7}}) {
    ExperimentConfig c;
    c.estimator.alpha = 1.0;  // >= n / rate_hz = 2/3 at 3 Hz (one estimator period keeps Gamma_ext definite)
    c.run.rate_hz = r.rate_hz;
    c.run.duration_s = r.duration_s;
    c.run.window_s = r.window_s;
    c.run.telemetry_rate_hz = r.telemetry_rate_hz;
    EXPECT_NO_THROW(validate(c)) << r.rate_hz << " Hz, " << r.duration_s << " s, window " << r.window_s
                                 << " s, telemetry " << r.telemetry_rate_hz << " Hz";
  }
}

/// Runs `f` (which must throw ConfigError) and returns its message.
std::string config_error_text(const std::function<void()>& f) { return expect_config_error(f).what(); }

TEST(ConfigText, EmptyOrCommentOnlyTextIsAnError) {
  for (const std::string text : {"", "\n\n", "# only a comment\n  # and another\n", "---\n", "%YAML 1.2\n---\n"}) {
    const ConfigError e = expect_config_error([&] { parse_experiment_config(text, "empty.yaml"); });
    EXPECT_EQ(e.key_path(), "");
    EXPECT_NE(std::string(e.what()).find("empty.yaml: is empty"), std::string::npos) << e.what();
  }
  ScratchDir dir;  // from a file too, and --set values cannot stand in for the file's content
  const std::string path = dir.write("empty.yaml", "# nothing\n");
  EXPECT_NE(config_error_text([&] { load_experiment_config(path, {"run.seed=3"}); }).find("is empty"),
            std::string::npos);
}

TEST(ConfigText, OneDocumentOnly) {
  ConfigError e = expect_config_error([] { parse_experiment_config("run: {seed: 1}\n---\nrun: {seed: 2}\n", "two.yaml"); });
  EXPECT_EQ(e.line(), 2) << e.what();
  EXPECT_NE(std::string(e.what()).find("more than one YAML document"), std::string::npos) << e.what();
  e = expect_config_error([] { parse_experiment_config("run: {seed: 1}\n...\narm: {m1: 4}\n", "end.yaml"); });
  EXPECT_EQ(e.line(), 3) << e.what();
  e = expect_config_error([] { parse_experiment_config("---\n---\nrun: {seed: 2}\n", "markers.yaml"); });
  EXPECT_EQ(e.line(), 2) << e.what();
  // One marked document, a trailing end marker, and "---" inside a string or a block scalar are fine.
  EXPECT_EQ(parse_experiment_config("%YAML 1.2\n---\nrun: {seed: 3}\n...\n", "one.yaml").run.seed, 3u);
  EXPECT_EQ(parse_experiment_config("run:\n  name: \"a\n  --- b\"\n", "q.yaml").run.name, "a --- b");
  // A block scalar holding "---" is one document: yaml-cpp reads it, and the schema refuses the
  // newline in a name (a control character), naming the key.
  e = expect_config_error([] { parse_experiment_config("run:\n  name: |\n    x\n    ---\n", "b.yaml"); });
  EXPECT_EQ(e.key_path(), "run.name") << e.what();
  EXPECT_NE(std::string(e.what()).find("control characters"), std::string::npos) << e.what();
}

TEST(ConfigText, SizeCapIsCheckedBeforeParsing) {
  std::string big = "run: {seed: 1}\n";
  while (big.size() <= config_limits::kMaxConfigBytes) big += "# padding padding padding padding padding\n";
  const ConfigError e = expect_config_error([&] { parse_experiment_config(big, "big.yaml"); });
  EXPECT_NE(std::string(e.what()).find("more than the 1048576 bytes (1 MiB)"), std::string::npos) << e.what();
  // A 50 MB file is refused at once, naming its real size (only the cap + 1 bytes are read).
  ScratchDir dir;
  const std::string path = (dir.path() / "huge.yaml").string();
  {
    std::ofstream f(path);
    const std::string line(1023, 'a');
    for (int i = 0; i < 50 * 1024; ++i) f << "k" << i << ": " << line << "\n";
  }
  const double t0 = thread_cpu_s();  // CPU time, not wall: other jobs on the machine do not count
  const std::string what = config_error_text([&] { load_experiment_config(path); });
  EXPECT_LT(thread_cpu_s() - t0, 2.0);
  EXPECT_NE(what.find("is " + std::to_string(fs::file_size(path)) + " bytes"), std::string::npos) << what;
}

TEST(ConfigText, NestingCapCountsBlocksListsAndBrackets) {
  const auto nested_flow = [](int depth) { return "run:\n  name: " + std::string(depth, '[') + std::string(depth, ']') + "\n"; };
  ConfigError e = expect_config_error([&] { parse_experiment_config(nested_flow(40), "flow.yaml"); });
  EXPECT_EQ(e.line(), 2) << e.what();
  EXPECT_NE(std::string(e.what()).find("nests deeper than 32 levels"), std::string::npos) << e.what();
  // Under the cap the text reaches the schema, which names the key.
  EXPECT_EQ(expect_config_error([&] { parse_experiment_config(nested_flow(20), "flow.yaml"); }).key_path(), "run.name");
  std::string block = "run:\n";
  for (int d = 1; d <= 40; ++d) block += std::string(2 * d, ' ') + "k" + std::to_string(d) + ":\n";
  EXPECT_NE(config_error_text([&] { parse_experiment_config(block, "block.yaml"); }).find("nests deeper"), std::string::npos);
  std::string dashes = "run:\n  name:\n";
  for (int d = 0; d < 40; ++d) dashes += "- ";
  EXPECT_NE(config_error_text([&] { parse_experiment_config(dashes + "x\n", "seq.yaml"); }).find("nests deeper"),
            std::string::npos);
  // A block scalar's own indentation is text, not nesting.
  std::string text = "run:\n  name: |\n";
  for (int d = 1; d <= 40; ++d) text += std::string(4 + d, ' ') + "x\n";
  const ConfigError scalar = expect_config_error([&] { parse_experiment_config(text, "scalar.yaml"); });
  EXPECT_NE(std::string(scalar.what()).find("run.name: must be UTF-8 text without control characters"),
            std::string::npos)
      << scalar.what();  // past the nesting cap, refused by the schema for its newlines
}

/// `bytes` of distinct keys in one section, then a repeat of key7; returns the seconds the
/// loader takes to refuse it and checks the error names the repeat.
double time_to_refuse_duplicate(std::size_t bytes) {
  std::string text = "run:\n";
  int n = 0;
  while (text.size() < bytes) text += "  key" + std::to_string(n++) + ": 1\n";
  text += "  key7: 2\n";
  const double t0 = thread_cpu_s();
  const ConfigError e = expect_config_error([&] { parse_experiment_config(text, "keys.yaml"); });
  const double s = thread_cpu_s() - t0;
  EXPECT_EQ(e.key_path(), "run.key7");
  EXPECT_EQ(e.line(), n + 2);
  EXPECT_NE(std::string(e.what()).find("duplicate key (first given on line 9)"), std::string::npos) << e.what();
  return s;
}

TEST(ConfigText, ManyKeysLoadInLinearTime) {
  // The duplicate and unknown-key checks use hash sets: 4x the keys cost 8-9x the time here, not 4x
  // (measured 8.1-9.0x: yaml-cpp's node tree grows to tens of MB, and this guest's page faults,
  // 15 % of the profile, count in the thread's CPU time), while a pairwise check, as before, costs
  // 16x on top. The bound lies between (it was 8x + 50 ms, which a CI run under load exceeded at
  // 8.9x). This thread's CPU time, best of three, so that other jobs preempting it do not count.
  double quarter = 1e9, full = 1e9;
  for (int i = 0; i < 3; ++i) {
    quarter = std::min(quarter, time_to_refuse_duplicate(config_limits::kMaxConfigBytes / 4 - 64));
    full = std::min(full, time_to_refuse_duplicate(config_limits::kMaxConfigBytes - 64));
  }
  std::printf("1/4 MiB: %.4f s, 1 MiB: %.4f s CPU (%.1fx)\n", quarter, full, full / quarter);
  EXPECT_LT(full, 12.0 * quarter + 0.05) << "1/4 MiB: " << quarter << " s, 1 MiB: " << full << " s";
}

TEST(ConfigText, OverrideValuesAreCappedToo) {
  const std::string path = kConfigDir + "/case1_sine.yaml";
  ConfigError e = expect_config_error([&] { load_experiment_config(path, {"run.name=" + std::string(40, '[')}); });
  EXPECT_EQ(e.key_path(), "run.name");
  EXPECT_NE(std::string(e.what()).find("the value nests deeper"), std::string::npos) << e.what();
  e = expect_config_error(
      [&] { load_experiment_config(path, {"run.name=" + std::string(config_limits::kMaxConfigBytes + 1, 'x')}); });
  EXPECT_NE(std::string(e.what()).find("the value is 1048577 bytes"), std::string::npos);
  e = expect_config_error([&] { load_experiment_config(path, {"run.seed=1\n---\n2"}); });
  EXPECT_NE(std::string(e.what()).find("more than one YAML document"), std::string::npos) << e.what();
  EXPECT_EQ(load_experiment_config(path, {"human.csv_path="}).human.csv_path, "");  // an empty value stays allowed
}

TEST(ConfigText, FullSeedRangeAndExtraChecksNameTheLine) {
  EXPECT_EQ(parse_experiment_config("run: {seed: 18446744073709551615}\n", "s.yaml").run.seed,
            18446744073709551615ull);
  ScratchDir dir;
  const std::string path = dir.write("fast.yaml", "run:\n  name: x\n  rate_hz: 50000\n");
  const auto node_rate = [](const ExperimentConfig& c) { check_rate_at_most(c, 10000.0, "a node's control loop"); };
  EXPECT_NO_THROW(load_experiment_config(path));  // the simulator may run at 50 kHz
  ConfigError e = expect_config_error([&] { load_experiment_config(path, {}, node_rate); });
  EXPECT_EQ(e.line(), 3) << e.what();
  EXPECT_NE(std::string(e.what()).find("run.rate_hz: must be <= 10000 Hz for a node's control loop (got 50000)"),
            std::string::npos)
      << e.what();
  e = expect_config_error([&] { load_experiment_config(kConfigDir + "/case1_sine.yaml", {"run.rate_hz=20000"}, node_rate); });
  EXPECT_NE(std::string(e.what()).find("(from --set run.rate_hz=20000)"), std::string::npos) << e.what();
}

TEST(ConfigErrors, RangeErrorPointsAtTheLine) {
  ScratchDir dir;
  const std::string path = dir.write("lines.yaml", "run:\n  seed: 3\nestimator:\n  nu: 0.02\n  min: [0, 300, -10]\n");
  const ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(std::string(e.what()).find("lines.yaml:5: estimator.min: "), std::string::npos) << e.what();
}

TEST(ConfigErrors, MissingFile) {
  ScratchDir dir;
  const std::string path = (dir.path() / "absent.yaml").string();
  const ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  EXPECT_EQ(e.file(), path);
  EXPECT_NE(std::string(e.what()).find("absent.yaml"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
}

TEST(ConfigErrors, SyntaxErrorNamesTheLine) {
  ScratchDir dir;
  const std::string path = dir.write("syntax.yaml", "run:\n  seed: 1\n  name: [a, b\narm:\n  m1: 4\n");
  const ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  EXPECT_GE(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("syntax.yaml:" + std::to_string(e.line()) + ": YAML syntax error"),
            std::string::npos)
      << e.what();
  const ConfigError e2 = expect_config_error([&] { parse_experiment_config("run:\n  a: 1\n b: 2\n", "s.yaml"); });
  EXPECT_EQ(e2.line(), 3) << e2.what();
}

TEST(ConfigErrors, TopLevelMustBeAMap) {
  const ConfigError e = expect_config_error([] { parse_experiment_config("- 1\n- 2\n", "list.yaml"); });
  EXPECT_NE(std::string(e.what()).find("list.yaml"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("top level"), std::string::npos);
}

TEST(ConfigErrors, ValidateOnACodeBuiltConfig) {
  ExperimentConfig c;
  c.arm.g = std::nan("");
  ConfigError e = expect_config_error([&] { validate(c); });
  EXPECT_EQ(e.key_path(), "arm.g");
  EXPECT_EQ(e.file(), "<config>");
  c = ExperimentConfig{};
  c.source_file = "built.yaml";
  c.slave.gamma[4] = -1.0;
  e = expect_config_error([&] { validate(c); });
  EXPECT_EQ(e.key_path(), "slave.gamma");
  EXPECT_NE(std::string(e.what()).find("built.yaml: slave.gamma: "), std::string::npos) << e.what();
  c = ExperimentConfig{};
  c.channel.backward.kind = DelayProcessConfig::Kind::kTrace;  // no samples filled in
  EXPECT_EQ(expect_config_error([&] { validate(c); }).key_path(), "channel.backward.trace_path");
  c.channel.backward.trace_t = {0.0, 1.0};
  c.channel.backward.trace_delay = {0.5, -0.1};
  EXPECT_EQ(expect_config_error([&] { validate(c); }).key_path(), "channel.backward.trace_path");
  c.channel.backward.trace_delay = {0.5, 0.1};
  EXPECT_NO_THROW(validate(c));
}

// ---------------------------------------------------------------------------------------------
// Overrides.

TEST(ConfigOverrides, SetValuesParsedAsYaml) {
  const ExperimentConfig c = load_experiment_config(
      kConfigDir + "/case1_sine.yaml",
      {"master.K1=[2,2]", "run.seed=7", "slave.Kd=0.5", "run.name=my run", "channel.forward.process=constant",
       "estimator.theta0=[1, 2, 3]", "run.seed=8"});
  expect_array_eq("K1", c.master.K1, JointList{2.0, 2.0});
  expect_array_eq("Kd", c.slave.Kd, JointList{0.5, 0.5});  // scalar: both joints
  EXPECT_EQ(c.run.seed, 8u);                                // the later override wins
  EXPECT_EQ(c.run.name, "my run");
  EXPECT_EQ(c.channel.forward.kind, DelayProcessConfig::Kind::kConstant);
  expect_array_eq("theta0", c.estimator.theta0, EnvParamArray{1.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(c.master.K2[0], 1.0);  // untouched keys keep the file's values
}

TEST(ConfigOverrides, NullUnsetsAnOptionalList) {
  const ExperimentConfig c =
      load_experiment_config(kConfigDir + "/mismatch_5pct.yaml", {"master.theta_hat0=null"});
  EXPECT_FALSE(c.master.theta_hat0_set);
  EXPECT_TRUE(c.slave.theta_hat0_set);
}

TEST(ConfigOverrides, CreatesSectionsMissingFromTheFile) {
  const ExperimentConfig c = parse_experiment_config("run: {seed: 2}\n", "small.yaml",
                                                     {"dds.domain=5", "environment.contact.enabled=true"});
  EXPECT_EQ(c.dds.domain, 5);
  EXPECT_TRUE(c.environment.contact_enabled);
  EXPECT_EQ(c.run.seed, 2u);
}

void expect_same(const ExperimentConfig& a, const ExperimentConfig& b);  // below (round trip)

// A map value merges into the section key by key (recursively): the file's other keys stay. It used to
// replace the section, so the file's constant 0.5 s with 10 % loss became the default uniform 0-2 s.
TEST(ConfigOverrides, MapValueMergesIntoTheSection) {
  const std::string file =
      "run: {duration_s: 10, window_s: 5}\n"
      "channel:\n  forward: {process: constant, value_s: 0.5, hold_s: 0.7, loss_model: gilbert_elliott,\n"
      "            ge: {p_good_to_bad: 0.02, p_bad_to_good: 0.3}}\n";
  const ExperimentConfig c = parse_experiment_config(
      file, "ovr.yaml", {"channel.forward={value_s: 0.2, ge: {loss_bad: 0.5}}", "run={seed: 3}"});
  EXPECT_EQ(c.channel.forward.kind, DelayProcessConfig::Kind::kConstant);
  EXPECT_DOUBLE_EQ(c.channel.forward.value_s, 0.2);
  EXPECT_DOUBLE_EQ(c.channel.forward.hold_s, 0.7);  // (not loss: gilbert_elliott refuses one)
  EXPECT_DOUBLE_EQ(c.channel.forward.ge.p_good_to_bad, 0.02);  // recursively: ge keeps its other keys
  EXPECT_DOUBLE_EQ(c.channel.forward.ge.p_bad_to_good, 0.3);
  EXPECT_DOUBLE_EQ(c.channel.forward.ge.loss_bad, 0.5);
  EXPECT_EQ(c.run.seed, 3u);
  EXPECT_DOUBLE_EQ(c.run.duration_s, 10.0);
  // The same as one --set per key.
  expect_same(c, parse_experiment_config(file, "ovr.yaml",
                                         {"channel.forward.value_s=0.2", "channel.forward.ge.loss_bad=0.5",
                                          "run.seed=3"}));
  // Any other value replaces: null empties the section (its keys take their defaults).
  const ExperimentConfig d = parse_experiment_config(file, "ovr.yaml", {"channel.forward=null"});
  EXPECT_EQ(d.channel.forward.kind, ExperimentConfig{}.channel.forward.kind);
  EXPECT_DOUBLE_EQ(d.channel.forward.hold_s, 1.0);
}

// After a merge, an error in a key the file set names the file's line, not the override; a key the
// override set blames it; a relative path the file set resolves against the file's folder.
TEST(ConfigOverrides, MergedSectionsBlameWhoSetTheKey) {
  ScratchDir dir;
  const std::string path = dir.write("cfg/exp.yaml", "human:\n  csv_path: data/h.csv\nchannel:\n  forward:\n    loss: 1\n");
  ConfigError e = expect_config_error([&] { load_experiment_config(path, {"channel.forward={value_s: 0.2}"}); });
  EXPECT_EQ(e.key_path(), "channel.forward.loss") << e.what();
  EXPECT_EQ(e.line(), 5) << e.what();
  EXPECT_EQ(std::string(e.what()).find("--set"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"channel.forward={loss: 0.5, value_s: -1}"}); });
  EXPECT_EQ(e.key_path(), "channel.forward.value_s") << e.what();
  EXPECT_NE(std::string(e.what()).find("(from --set channel.forward={loss: 0.5, value_s: -1})"), std::string::npos)
      << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"channel.forward={loss: 0.5, loss: 0.2}"}); });
  EXPECT_NE(std::string(e.what()).find("duplicate key"), std::string::npos) << e.what();
  dir.write("cfg/data/h.csv", "t,tau1,tau2\n0,1,2\n");
  const ExperimentConfig c = load_experiment_config(path, {"channel.forward.loss=0", "human={kind: csv}"});
  EXPECT_EQ(c.human.csv_t, (std::vector<double>{0.0}));
  EXPECT_TRUE(fs::equivalent(c.human.csv_path, dir.path() / "cfg/data/h.csv"));
}

TEST(ConfigOverrides, UnknownKeysAreErrorsNamingTheKey) {
  const std::string path = kConfigDir + "/case1_sine.yaml";
  ConfigError e = expect_config_error([&] { load_experiment_config(path, {"master.K3=1"}); });
  EXPECT_EQ(e.key_path(), "master.K3");
  EXPECT_NE(std::string(e.what()).find("--set master.K3=1"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("case1_sine.yaml"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"mastr.K1=1"}); });
  EXPECT_EQ(e.key_path(), "mastr");
  EXPECT_NE(std::string(e.what()).find("did you mean 'master'"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"run.seed.x=1"}); });
  EXPECT_EQ(e.key_path(), "run.seed");
}

TEST(ConfigOverrides, BadOverridesAreErrors) {
  const std::string path = kConfigDir + "/case1_sine.yaml";
  ConfigError e = expect_config_error([&] { load_experiment_config(path, {"master.K1=[0, 1]"}); });
  EXPECT_EQ(e.key_path(), "master.K1");
  EXPECT_NE(std::string(e.what()).find("--set master.K1=[0, 1]"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"run.seed=abc"}); });
  EXPECT_EQ(e.key_path(), "run.seed");
  e = expect_config_error([&] { load_experiment_config(path, {"run.seed"}); });
  EXPECT_NE(std::string(e.what()).find("key.path=value"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"master..K1=1"}); });
  EXPECT_NE(std::string(e.what()).find("master..K1"), std::string::npos) << e.what();
  e = expect_config_error([&] { load_experiment_config(path, {"master.K1=[1, 2"}); });
  EXPECT_EQ(e.key_path(), "master.K1");
  EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
}

// ---------------------------------------------------------------------------------------------
// Round trip through to_yaml.

/// Field-by-field comparison, written from experiment_config.hpp (independent of the loader's schema).
void expect_same(const ExperimentConfig& a, const ExperimentConfig& b) {
  EXPECT_EQ(a.run.name, b.run.name);
  EXPECT_EQ(a.run.duration_s, b.run.duration_s);
  EXPECT_EQ(a.run.rate_hz, b.run.rate_hz);
  EXPECT_EQ(a.run.seed, b.run.seed);
  EXPECT_EQ(a.run.telemetry_rate_hz, b.run.telemetry_rate_hz);
  EXPECT_EQ(a.run.window_s, b.run.window_s);
  EXPECT_EQ(a.run.settle_threshold, b.run.settle_threshold);
  EXPECT_EQ(a.run.divergence_bound, b.run.divergence_bound);
  EXPECT_EQ(a.arm.m1, b.arm.m1);
  EXPECT_EQ(a.arm.m2, b.arm.m2);
  EXPECT_EQ(a.arm.l1, b.arm.l1);
  EXPECT_EQ(a.arm.l2, b.arm.l2);
  EXPECT_EQ(a.arm.g, b.arm.g);
  EXPECT_EQ(a.arm.coriolis, b.arm.coriolis);
  EXPECT_EQ(a.disturbance.amplitude, b.disturbance.amplitude);
  EXPECT_EQ(a.disturbance.period_s, b.disturbance.period_s);
  EXPECT_EQ(a.disturbance.phase_rad, b.disturbance.phase_rad);
  EXPECT_EQ(a.human.kind, b.human.kind);
  EXPECT_EQ(a.human.amplitude, b.human.amplitude);
  EXPECT_EQ(a.human.period_s, b.human.period_s);
  EXPECT_EQ(a.human.offset, b.human.offset);
  EXPECT_EQ(a.human.step_time_s, b.human.step_time_s);
  EXPECT_EQ(a.human.csv_path, b.human.csv_path);
  EXPECT_EQ(a.human.csv_t, b.human.csv_t);
  EXPECT_EQ(a.human.csv_tau, b.human.csv_tau);
  EXPECT_EQ(a.environment.B, b.environment.B);
  EXPECT_EQ(a.environment.K, b.environment.K);
  EXPECT_EQ(a.environment.C, b.environment.C);
  EXPECT_EQ(a.environment.contact_enabled, b.environment.contact_enabled);
  EXPECT_EQ(a.environment.q_contact, b.environment.q_contact);
  EXPECT_EQ(a.target.theta_set, b.target.theta_set);
  if (a.target.theta_set) {
    EXPECT_EQ(a.target.theta, b.target.theta);
  }
  const ArmControllerConfig* sides_a[] = {&a.master, &a.slave};
  const ArmControllerConfig* sides_b[] = {&b.master, &b.slave};
  for (int s = 0; s < 2; ++s) {
    const ArmControllerConfig& x = *sides_a[s];
    const ArmControllerConfig& y = *sides_b[s];
    SCOPED_TRACE(s == 0 ? "master" : "slave");
    EXPECT_EQ(x.K1, y.K1);
    EXPECT_EQ(x.K2, y.K2);
    EXPECT_EQ(x.Kd, y.Kd);
    EXPECT_EQ(x.gamma, y.gamma);
    EXPECT_EQ(x.theta_hat0_set, y.theta_hat0_set);
    if (x.theta_hat0_set) {
      EXPECT_EQ(x.theta_hat0, y.theta_hat0);
    }
    EXPECT_EQ(x.adaptive_law, y.adaptive_law);
    EXPECT_EQ(x.update_order, y.update_order);
    EXPECT_EQ(x.boundary_layer, y.boundary_layer);
    EXPECT_EQ(x.projection.enabled, y.projection.enabled);
    EXPECT_EQ(x.projection.min, y.projection.min);
    EXPECT_EQ(x.projection.max, y.projection.max);
    EXPECT_EQ(x.q0, y.q0);
    EXPECT_EQ(x.qdot0, y.qdot0);
  }
  EXPECT_EQ(a.slave.Z_r, b.slave.Z_r);
  EXPECT_EQ(a.estimator.nu, b.estimator.nu);
  EXPECT_EQ(a.estimator.alpha, b.estimator.alpha);
  EXPECT_EQ(a.estimator.beta_max, b.estimator.beta_max);
  EXPECT_EQ(a.estimator.gamma0, b.estimator.gamma0);
  EXPECT_EQ(a.estimator.theta0, b.estimator.theta0);
  EXPECT_EQ(a.estimator.min, b.estimator.min);
  EXPECT_EQ(a.estimator.max, b.estimator.max);
  EXPECT_EQ(a.estimator.sign, b.estimator.sign);
  EXPECT_EQ(a.estimator.source, b.estimator.source);
  EXPECT_EQ(a.estimator.observer_gain, b.estimator.observer_gain);
  EXPECT_EQ(a.channel.policy, b.channel.policy);
  const DelayProcessConfig* dirs_a[] = {&a.channel.forward, &a.channel.backward};
  const DelayProcessConfig* dirs_b[] = {&b.channel.forward, &b.channel.backward};
  for (int d = 0; d < 2; ++d) {
    const DelayProcessConfig& x = *dirs_a[d];
    const DelayProcessConfig& y = *dirs_b[d];
    SCOPED_TRACE(d == 0 ? "forward" : "backward");
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.value_s, y.value_s);
    EXPECT_EQ(x.min_s, y.min_s);
    EXPECT_EQ(x.max_s, y.max_s);
    EXPECT_EQ(x.hold_s, y.hold_s);
    EXPECT_EQ(x.max_rate, y.max_rate);
    EXPECT_EQ(x.trace_path, y.trace_path);
    EXPECT_EQ(x.trace_t, y.trace_t);
    EXPECT_EQ(x.trace_delay, y.trace_delay);
    EXPECT_EQ(x.loss, y.loss);
    EXPECT_EQ(x.loss_model, y.loss_model);
    EXPECT_EQ(x.ge.p_good_to_bad, y.ge.p_good_to_bad);
    EXPECT_EQ(x.ge.p_bad_to_good, y.ge.p_bad_to_good);
    EXPECT_EQ(x.ge.loss_good, y.ge.loss_good);
    EXPECT_EQ(x.ge.loss_bad, y.ge.loss_bad);
    ASSERT_EQ(x.outage.size(), y.outage.size());
    for (std::size_t i = 0; i < x.outage.size(); ++i) {
      EXPECT_EQ(x.outage[i].start_s, y.outage[i].start_s) << i;
      EXPECT_EQ(x.outage[i].end_s, y.outage[i].end_s) << i;
    }
  }
  EXPECT_EQ(a.dds.domain, b.dds.domain);
  EXPECT_EQ(a.dds.topic_prefix, b.dds.topic_prefix);
  EXPECT_EQ(a.security.enabled, b.security.enabled);
  EXPECT_EQ(a.security.dir, b.security.dir);
}

/// Every field moved off its default (to awkward values: many digits, tiny, large).
ExperimentConfig everything_changed() {
  ExperimentConfig c;
  c.source_file = "changed.yaml";
  c.run = {"name: with \"quotes\" # and a hash", 12.5, 2000.0, 18446744073709551615ull, 250.0, 3.25, 1e-7, 5e5};
  c.arm.m1 = 3.3;
  c.arm.m2 = 0.1 + 0.2;  // 0.30000000000000004
  c.arm.l1 = 0.7;
  c.arm.l2 = 1.0 / 3.0;
  c.arm.g = 0.5;  // > 0: at g = 0 arc would adapt 3 base parameters, not 5 (refused)
  c.arm.coriolis = CoriolisForm::kPrinted;
  c.disturbance = {{1.0, 2.0}, {0.7, 0.9}, {-1.5, 3.14159}};
  c.human.kind = HumanInputConfig::Kind::kStep;
  c.human.amplitude = {0.5, -0.25};
  c.human.period_s = {7.0, 9.0};
  c.human.offset = {0.125, -0.125};
  c.human.step_time_s = {2.0, 4.0};
  c.human.csv_path = "/nonexistent/unused.csv";  // not read: kind is step
  c.environment = {1.5, 30.0, 0.4, true, {0.01, -0.02}};
  c.target.theta_set = true;
  c.target.theta = {1.5, 0.2, 0.15, 0.3, 2.0};
  for (ArmControllerConfig* a : {static_cast<ArmControllerConfig*>(&c.master), static_cast<ArmControllerConfig*>(&c.slave)}) {
    a->K1 = {2.0, 3.0};
    a->K2 = {0.02, 0.5};
    a->Kd = {0.0, 50.0};
    a->gamma = {0.5, 2.0, 200.0, 1e-3, 7.0};
    a->theta_hat0_set = true;
    a->theta_hat0 = {1.1875, 0.1188, 0.1188, 0.2375, 2.1375};
    a->adaptive_law = AdaptiveLawSign::kPrinted;
    a->update_order = UpdateOrder::kTorqueFirst;
    a->boundary_layer = 0.002;
    a->projection = {true, {1.0, 0.0, 0.0, 0.1, 2.0}, {1.5, 0.2, 0.2, 0.3, 2.5}};
    a->q0 = {0.1, -0.2};
    a->qdot0 = {-0.3, 0.4};
  }
  c.slave.K1 = {4.0, 5.0};  // the two sides differ
  c.slave.Z_r = 0.2;
  c.estimator = {0.0, 0.25, 100.0, 50.0, {1.0, 2.0, 3.0}, {-1.0, -2.0, -3.0}, {4.0, 5.0, 6.0},
                 EstimatorSign::kPrinted, MeasurementSource::kObserver, 12.0};
  c.channel.policy = ReceiverPolicy::kLatestArrival;
  c.channel.forward.kind = DelayProcessConfig::Kind::kPiecewise;
  c.channel.forward.value_s = 0.25;
  c.channel.forward.min_s = 0.5;
  c.channel.forward.max_s = 3.5;
  c.channel.forward.hold_s = 0.75;
  c.channel.forward.max_rate = 0.9;
  c.channel.forward.trace_path = "/nonexistent/unused_trace.csv";
  c.channel.forward.loss = 0.0;  // gilbert_elliott: loss must stay 0 (backward's 0.999 moves it)
  c.channel.forward.loss_model = LossModelKind::kGilbertElliott;
  c.channel.forward.ge = {0.1 + 0.2, 1.0 / 3.0, 1e-9, 1.0};
  c.channel.forward.outage = {{0.0, 1e-3}, {1e-3, 2.5}, {1.0 / 3.0 + 10.0, 1e5}};
  c.channel.backward.kind = DelayProcessConfig::Kind::kConstant;
  c.channel.backward.value_s = 1.75;
  c.channel.backward.min_s = 1.0;
  c.channel.backward.max_s = 1.0;
  c.channel.backward.hold_s = 9.0;
  c.channel.backward.max_rate = 0.01;
  c.channel.backward.trace_path = "/nonexistent/unused_trace2.csv";
  c.channel.backward.loss = 0.999;
  // loss_model stays bernoulli: ge stays at its defaults (forward's moves every ge field).
  c.dds = {252, "lab/teleop_2"};
  c.security = {false, "/nonexistent/unused_security"};  // enabled: see test_config_security.cpp
  return c;
}

TEST(ConfigRoundTrip, EveryFieldSurvives) {
  const ExperimentConfig c = everything_changed();
  ASSERT_NO_THROW(validate(c));
  const std::string text = to_yaml(c);
  ExperimentConfig back;
  ASSERT_NO_THROW(back = parse_experiment_config(text, c.source_file)) << text;
  expect_same(c, back);
  EXPECT_EQ(to_yaml(back), text);  // a fixed point
  // And the test is able to see a difference.
  ExperimentConfig d = everything_changed();
  d.slave.qdot0[1] += 1e-12;
  EXPECT_NE(to_yaml(d), text);
}

TEST(ConfigRoundTrip, DefaultsAndShippedConfigs) {
  expect_same(ExperimentConfig{}, parse_experiment_config(to_yaml(ExperimentConfig{}), "d.yaml"));
  for (const char* name :
       {"case1_sine.yaml", "case2_square.yaml", "mismatch_5pct.yaml", "delay200.yaml", "bursty_loss.yaml"}) {
    SCOPED_TRACE(name);
    const ExperimentConfig c = load_experiment_config(kConfigDir + "/" + name);
    expect_same(c, parse_experiment_config(to_yaml(c), c.source_file));
  }
}

// ---------------------------------------------------------------------------------------------
// CSV inputs.

const char* kCsvConfig =
    "human:\n  kind: csv\n  csv_path: data/human.csv\n"
    "channel:\n  forward:\n    process: trace\n    trace_path: data/trace.csv\n";

TEST(ConfigCsv, RelativePathsResolveAgainstTheYamlDirectory) {
  ScratchDir dir;
  dir.write("cfg/data/human.csv", "# recorded torques\nt,tau1,tau2\n0,0.5,-0.5\n\n0.5, 1.0 ,2e-1\r\n2,3,4\n");
  dir.write("cfg/data/trace.csv", "t,delay\n0,0.1\n10,1.5\n");
  const std::string path = dir.write("cfg/exp.yaml", kCsvConfig);
  const ExperimentConfig c = load_experiment_config(path);
  EXPECT_EQ(c.human.csv_t, (std::vector<double>{0.0, 0.5, 2.0}));
  ASSERT_EQ(c.human.csv_tau.size(), 3u);
  EXPECT_EQ(c.human.csv_tau[1], (JointList{1.0, 0.2}));
  EXPECT_EQ(c.human.csv_tau[2], (JointList{3.0, 4.0}));
  EXPECT_EQ(c.channel.forward.trace_t, (std::vector<double>{0.0, 10.0}));
  EXPECT_EQ(c.channel.forward.trace_delay, (std::vector<double>{0.1, 1.5}));
  EXPECT_TRUE(fs::path(c.human.csv_path).is_absolute());
  EXPECT_TRUE(fs::equivalent(c.human.csv_path, dir.path() / "cfg/data/human.csv"));
  // The dumped config names the files absolutely, so it loads from anywhere (e.g. a run directory).
  const std::string saved = dir.write("elsewhere/effective.yaml", to_yaml(c));
  expect_same(c, load_experiment_config(saved));
}

TEST(ConfigCsv, OverriddenPathsResolveAgainstTheWorkingDirectory) {
  ScratchDir dir;
  dir.write("work/h.csv", "t,tau1,tau2\n0,1,2\n");
  const std::string path = dir.write("cfg/exp.yaml", "human:\n  kind: csv\n");
  const fs::path old_cwd = fs::current_path();
  fs::current_path(dir.path() / "work");
  ExperimentConfig c;
  EXPECT_NO_THROW(c = load_experiment_config(path, {"human.csv_path=h.csv"}));
  fs::current_path(old_cwd);
  EXPECT_EQ(c.human.csv_t, (std::vector<double>{0.0}));
}

struct BadCsvCase {
  const char* human_csv;
  const char* trace_csv;
  const char* key_path;
  const char* csv_name;
  int line;
  const char* message_part;
};
void PrintTo(const BadCsvCase& c, std::ostream* os) {
  *os << c.csv_name << ":" << c.line << " (" << one_line(c.message_part) << ")";
}

class BadCsv : public ::testing::TestWithParam<BadCsvCase> {};

TEST_P(BadCsv, ErrorNamesYamlKeyCsvFileAndLine) {
  ScratchDir dir;
  const BadCsvCase& bc = GetParam();
  dir.write("cfg/data/human.csv", bc.human_csv);
  dir.write("cfg/data/trace.csv", bc.trace_csv);
  const std::string path = dir.write("cfg/exp.yaml", kCsvConfig);
  const ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  const std::string what = e.what();
  EXPECT_EQ(e.key_path(), bc.key_path) << what;
  EXPECT_NE(what.find("exp.yaml"), std::string::npos) << what;
  const std::string location = std::string(bc.csv_name) + (bc.line > 0 ? ":" + std::to_string(bc.line) : "");
  EXPECT_NE(what.find(location), std::string::npos) << what;
  EXPECT_NE(what.find(bc.message_part), std::string::npos) << what;
}

const char* kGoodHuman = "t,tau1,tau2\n0,0,0\n1,1,1\n";
const char* kGoodTrace = "t,delay\n0,0.5\n";

INSTANTIATE_TEST_SUITE_P(
    All, BadCsv,
    ::testing::Values(
        BadCsvCase{"t,tau1,tau2\n0,0,0\n1,abc,1\n", kGoodTrace, "human.csv_path", "human.csv", 3, "column 2 (tau1)"},
        BadCsvCase{"t,tau1,tau2\n0,0,0\n1,1\n", kGoodTrace, "human.csv_path", "human.csv", 3, "expected 3 columns"},
        BadCsvCase{"t,tau1,tau2\n0,0,0\n1,1,1,1\n", kGoodTrace, "human.csv_path", "human.csv", 3, "got 4"},
        BadCsvCase{"t,tau1,tau2\n0,0,0\n1,1,1\n1,2,2\n", kGoodTrace, "human.csv_path", "human.csv", 4,
                   "strictly increasing"},
        BadCsvCase{"t,tau1,tau2\n0,nan,0\n", kGoodTrace, "human.csv_path", "human.csv", 2, "finite number"},
        BadCsvCase{"time,tau1,tau2\n0,0,0\n", kGoodTrace, "human.csv_path", "human.csv", 1, "expected header"},
        BadCsvCase{"t,tau1,tau2\n", kGoodTrace, "human.csv_path", "human.csv", 0, "no data rows"},
        BadCsvCase{kGoodHuman, "t,delay\n0,0.5\n1,-0.25\n", "channel.forward.trace_path", "trace.csv", 3,
                   "column 2 (delay): must be >= 0"},
        BadCsvCase{kGoodHuman, "t,delay\n0,0.5\n2,1\n1,1\n", "channel.forward.trace_path", "trace.csv", 4,
                   "column 1 (t): must be strictly increasing"},
        BadCsvCase{kGoodHuman, "t,delay\n0,x\n", "channel.forward.trace_path", "trace.csv", 2, "column 2"},
        BadCsvCase{"t,tau1,tau2\n0,0,0\n1,0x1p3,0\n", kGoodTrace, "human.csv_path", "human.csv", 3,
                   "column 2 (tau1): expected a decimal number, got the hexadecimal '0x1p3'"},
        BadCsvCase{kGoodHuman, "t,delay\n0,0.5\n0x10,0.5\n", "channel.forward.trace_path", "trace.csv", 3,
                   "column 1 (t): expected a decimal number, got the hexadecimal '0x10'"},
        // The YAML's cap of every number (+-1e12) holds for the CSV values too (1e13 was a DIVERGED run).
        BadCsvCase{"t,tau1,tau2\n0,1e13,0\n1,1e13,0\n", kGoodTrace, "human.csv_path", "human.csv", 2,
                   "column 2 (tau1): must be within +-1e+12 (got 1e+13)"},
        BadCsvCase{"t,tau1,tau2\n-1e300,0,0\n0,0,0\n", kGoodTrace, "human.csv_path", "human.csv", 2,
                   "column 1 (t): must be within +-1e+12 (got -1e+300)"},
        BadCsvCase{kGoodHuman, "t,delay\n0,0.5\n2e12,0.5\n", "channel.forward.trace_path", "trace.csv", 3,
                   "column 1 (t): must be within +-1e+12 (got 2e+12)"}));

// The CSV readers take a number as the config's YAML does (decimal_number.hpp): each text below is
// refused by both or by neither. strtod alone read 0x1p3 as 8 in a CSV field.
TEST(CsvTable, ANumberIsWhatTheConfigTakesForOne) {
  struct Text {
    const char* text;
    bool number;
  };
  for (const Text& x : {Text{"0x1p3", false}, Text{"-0X10", false}, Text{"+0x1", false}, Text{"inf", false},
                        Text{"-Infinity", false}, Text{"nan", false}, Text{"NaN", false}, Text{"nan(1)", false},
                        Text{".inf", false}, Text{"1e400", false}, Text{"1_000", false}, Text{"0b101", false},
                        Text{"0o17", false}, Text{"1.5abc", false}, Text{"1e", false}, Text{"+1.5", true},
                        Text{"1.", true}, Text{".5", true}, Text{"+.5", true}, Text{"1E+1", true}, Text{"1e-3", true}}) {
    SCOPED_TRACE(x.text);
    bool yaml_ok = true, csv_ok = true;
    try {
      parse_experiment_config(std::string("arm:\n  g: ") + x.text + "\n", "g.yaml");
    } catch (const ConfigError& e) {
      yaml_ok = false;
      EXPECT_EQ(e.key_path(), "arm.g") << e.what();
    }
    try {
      parse_csv_table(std::string("t,delay\n0,") + x.text + "\n", "trace.csv", {"t", "delay"});
    } catch (const CsvError& e) {
      csv_ok = false;
      EXPECT_NE(std::string(e.what()).find("trace.csv:2: column 2 (delay): expected a "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(std::string("'") + x.text + "'"), std::string::npos) << e.what();
    }
    EXPECT_EQ(yaml_ok, x.number);
    EXPECT_EQ(csv_ok, x.number);
  }
  // The config's own words for a hexadecimal number.
  try {
    parse_csv_table("t,delay\n0,0.5\n1,0x1p3\n", "trace.csv", {"t", "delay"});
    FAIL() << "0x1p3 read as a number";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 2);
    EXPECT_NE(std::string(e.what()).find(
                  "trace.csv:3: column 2 (delay): expected a decimal number, got the hexadecimal '0x1p3' (write it in decimal)"),
              std::string::npos)
        << e.what();
  }
}

// strtod skips leading whitespace of any kind; a field is trimmed of spaces, tabs and CR only, so
// a vertical tab or a form feed before a number is a character that does not belong in it,
// quoted visibly in the message.
TEST(CsvTable, WhitespaceOtherThanSpacesAndTabsAroundAFieldIsRefused) {
  const CsvTable ok = parse_csv_table("t,delay\n 0 ,\t0.5\r\n", "trace.csv", {"t", "delay"});
  EXPECT_EQ(ok.rows, (std::vector<std::vector<double>>{{0.0, 0.5}}));
  struct Field {
    const char* text;
    const char* shown;
  };
  for (const Field& f : {Field{"\v0.5", "\\x0b0.5"}, Field{"\f0.5", "\\x0c0.5"}}) {
    SCOPED_TRACE(f.shown);
    try {
      const CsvTable t = parse_csv_table(std::string("t,delay\n0,") + f.text + "\n", "trace.csv", {"t", "delay"});
      FAIL() << "read as " << t.rows[0][1];
    } catch (const CsvError& e) {
      EXPECT_EQ(e.line(), 2);
      EXPECT_EQ(e.column(), 2);
      EXPECT_NE(std::string(e.what()).find(std::string("trace.csv:2: column 2 (delay): expected a finite number, got '") +
                                           f.shown + "'"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(ConfigCsv, MissingCsvFileOrPath) {
  ScratchDir dir;
  const std::string path = dir.write("exp.yaml", "human:\n  kind: csv\n  csv_path: nothere.csv\n");
  ConfigError e = expect_config_error([&] { load_experiment_config(path); });
  EXPECT_EQ(e.key_path(), "human.csv_path");
  EXPECT_NE(std::string(e.what()).find("nothere.csv"), std::string::npos) << e.what();
  const std::string path2 = dir.write("exp2.yaml", "channel:\n  backward:\n    process: trace\n");
  e = expect_config_error([&] { load_experiment_config(path2); });
  EXPECT_EQ(e.key_path(), "channel.backward.trace_path");
  EXPECT_NE(std::string(e.what()).find("exp2.yaml"), std::string::npos) << e.what();
}

TEST(CsvTable, ReadsColumnsAndReportsLines) {
  ScratchDir dir;
  const std::string path = dir.write("tab.csv", "\n# comment\n a , b \n1,2\n# mid\n3,4\n");
  const CsvTable t = read_csv_table(path, {"a", "b"});
  EXPECT_EQ(t.column("a"), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(t.column("b"), (std::vector<double>{2.0, 4.0}));
  EXPECT_EQ(t.row_line, (std::vector<int>{4, 6}));
  EXPECT_NO_THROW(require_strictly_increasing(t, "a"));
  EXPECT_THROW(t.column("c"), std::out_of_range);
  try {
    read_csv_table(dir.write("bad.csv", "a,b\n1,2\n3,\n"), {"a", "b"});
    FAIL() << "expected CsvError";
  } catch (const CsvError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.column(), 2);
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: column 2 (b)"), std::string::npos) << e.what();
  }
}

// The driver's hold_damped action, -driver_damping qdot, must fit the arm's torque bound inside its
// velocity limit on both sides (a damping of 1000 on a 3 rad/s, 100 N m joint would command 3000 N m).
TEST(ConfigSafety, DriverDampingThatSaturatesInsideTheVelocityLimitIsRefused) {
  ExperimentConfig c;
  c.safety.driver_damping = {100.0 / 3.0, 50.0 / 3.0};  // exactly tau_max at qdot_max: accepted
  EXPECT_NO_THROW(validate(c));
  c.safety.driver_damping = {1000.0, 1.0};
  const ConfigError e = expect_config_error([&] { validate(c); });
  EXPECT_EQ(e.key_path(), "safety.driver_damping");
  EXPECT_NE(std::string(e.what()).find("driver_damping[0] * qdot_max[0] = 1000 * 3 = 3000 N m > tau_max[0] = 100"),
            std::string::npos)
      << e.what();
  c.safety.driver_damping = {5.0, 1.0};
  c.safety.slave.tau_max = {100.0, 2.0};  // the slave's bound: 1 * 3 > 2
  EXPECT_NE(std::string(expect_config_error([&] { validate(c); }).what()).find("safety.slave.tau_max"),
            std::string::npos);
  c.safety.driver_safe_action = DriverSafeAction::kZeroTorque;  // no damping is applied
  EXPECT_NO_THROW(validate(c));
}

// The commands' rate bound (libfranka's limitRate) must be positive: 0 would allow no motion at all,
// a negative one nothing; the error names the key and the joint.
TEST(Config, ARateBoundThatIsNotPositiveIsRefused) {
  for (const char* bad : {"safety.slave.tau_rate_max=[1000, 0]", "safety.master.tau_rate_max=-5"}) {
    const ConfigError e = expect_config_error([&] {
      load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml", {bad});
    });
    const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
    EXPECT_EQ(e.key_path(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be > 0"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                         {"safety.slave.limit_rate=true", "safety.slave.tau_rate_max=250"}));
}

// The interaction torque's bound (libfranka's collision thresholds): positive per joint, a
// uniform value broadcast to the arm's joints.
TEST(Config, AnInteractionTorqueBoundThatIsNotPositiveIsRefused) {
  for (const char* bad : {"safety.slave.tau_interaction_max=[100, 0]", "safety.master.tau_interaction_max=-1",
                          "safety.slave.tau_interaction_max=[100, .nan]"}) {
    const ConfigError e = expect_config_error([&] {
      load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml", {bad});
    });
    const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
    EXPECT_EQ(e.key_path(), key) << e.what();
  }
  const ExperimentConfig c = load_experiment_config(std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml",
                                                    {"safety.master.tau_interaction_max=20"});
  EXPECT_EQ(c.safety.master.tau_interaction_max, (JointList{20.0, 20.0}));
  EXPECT_EQ(c.safety.slave.tau_interaction_max, (JointList{100.0, 50.0}));  // the file's
}

// The commands' low pass (libfranka's cutoff_frequency): 0 is off, else a cutoff up to the
// Nyquist frequency of run.rate_hz; the error gives the bound for this rate.
TEST(Config, ATorqueCutoffOutsideZeroToNyquistIsRefused) {
  const std::string file = std::string(TELEOP_SOURCE_DIR) + "/config/case1_sine.yaml";
  for (const char* bad : {"safety.master.tau_cutoff_hz=-1", "safety.slave.tau_cutoff_hz=501"}) {
    const ConfigError e = expect_config_error([&] { load_experiment_config(file, {bad}); });
    EXPECT_EQ(e.key_path(), std::string(bad).substr(0, std::string(bad).find('='))) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be 0 (no filter) or in (0, run.rate_hz / 2 = 500] Hz"),
              std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(load_experiment_config(file, {"safety.slave.tau_cutoff_hz=500"}));
  EXPECT_NO_THROW(load_experiment_config(file, {"safety.slave.tau_cutoff_hz=501", "run.rate_hz=2000"}));
}

}  // namespace
}  // namespace teleop
