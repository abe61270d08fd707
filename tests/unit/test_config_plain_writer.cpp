// to_yaml (config/config_loader.hpp) builds config.yaml's text without yaml-cpp's emitter for the
// usual configs; it must be the emitter's text byte for byte, for every shipped config and for
// values that send it back to the emitter (quotes, non-ASCII, empty lists, nulls).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "teleop/config/config_loader.hpp"
#include "unit_shared.hpp"

namespace {

using teleop::ExperimentConfig;
using teleop::load_experiment_config;
using teleop::to_yaml;
using teleop::to_yaml_emitter;

using teleop::test::kConfigDir;

void expect_same_text(const ExperimentConfig& c, const std::string& what) {
  const std::string text = to_yaml(c), emitted = to_yaml_emitter(c);
  EXPECT_EQ(text, emitted) << what;
  // and it loads back to the same config
  EXPECT_EQ(to_yaml(teleop::parse_experiment_config(text, c.source_file)), text) << what;
}

TEST(PlainYamlWriter, ShippedConfigsAreTheEmittersText) {
  for (const char* name : {"case1_sine.yaml", "case2_square.yaml", "mismatch_5pct.yaml", "delay200.yaml",
                           "bursty_loss.yaml", "panda_sine.yaml"})
    expect_same_text(load_experiment_config(kConfigDir + "/" + name), name);
}

TEST(PlainYamlWriter, OverriddenValuesAreTheEmittersText) {
  const std::vector<std::vector<std::string>> cases = {
      {"run.name=with space"},
      {"run.name='quote \" inside'"},
      {"run.name='back\\\\slash'"},
      {"run.name=caf\xc3\xa9"},
      {"run.name=null_like", "dds.topic_prefix=x"},
      {"arm.urdf_path=''", "run.name=x"},
      {"master.theta_hat0=[1, 2, 3, 4, 5]", "slave.theta_hat0=[0.5, 1e-3, 2, 3, 4]"},
      {"channel.forward.outage=[[1, 2], [3.5, 4.25]]"},
      {"channel.forward.outage=[]"},
      {"run.seed=18446744073709551615", "run.settle_threshold=1e-12", "environment.C=-1e+11"},
      {"controller.type=tdpa", "arm.model=linear"},
  };
  for (const auto& sets : cases) {
    std::string what;
    for (const auto& s : sets) what += s + " ";
    try {
      expect_same_text(load_experiment_config(kConfigDir + "/case1_sine.yaml", sets), what);
    } catch (const teleop::ConfigError& e) {
      ADD_FAILURE() << what << ": " << e.what();
    }
  }
}

TEST(PlainYamlWriter, DefaultConfigWithoutSourceIsTheEmittersText) {
  expect_same_text(ExperimentConfig{}, "ExperimentConfig{}");
}

}  // namespace
