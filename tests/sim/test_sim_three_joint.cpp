// Telemetry, reports, link samples and the safety supervisor's fault log for an arm of n = 3
// joints and P = 6 parameters (issue 8): every per-joint column comes in n, every theta column in
// P, and nothing assumes the thesis's two joints. (The loop cores and the simulator take n from
// the experiment config's arm model; a 3-entry ExperimentConfig needs the config lists sized by
// the model, which the config helper brings.)
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "teleop/plant/arm_driver.hpp"
#include "teleop/report/side_report.hpp"
#include "teleop/report/telemetry.hpp"
#include "teleop/system/link_sample.hpp"
#include "teleop/system/safety_supervisor.hpp"

namespace teleop {
namespace {

constexpr int kN = 3, kP = 6;

int count_prefix(const std::vector<std::string>& cols, const std::string& name) {
  int c = 0;
  for (const auto& s : cols)
    if (s.rfind(name + "_", 0) == 0 && s.size() > name.size() + 1 && std::isdigit(static_cast<unsigned char>(s[name.size() + 1])) &&
        s.find('_', name.size() + 1) == std::string::npos)
      ++c;
  return c;
}

TEST(ThreeJoint, TelemetryColumnsComeInNPerJointAndPPerTheta) {
  const auto cols = TelemetryWriter::columns(TelemetrySide::kBoth, kN, kP);
  for (const char* j : {"q_d", "q_m", "e_pm", "tau_hum", "tau_m", "qdot_m", "tau_fb", "q_s", "q_m_rx", "e_ps", "tau_s",
                        "tau_ext", "tau_ext_hat", "qdot_s"})
    EXPECT_EQ(count_prefix(cols, j), kN) << j;
  EXPECT_EQ(count_prefix(cols, "theta_m_hat"), kP);
  EXPECT_EQ(count_prefix(cols, "theta_s_hat"), kP);
  EXPECT_EQ(count_prefix(cols, "theta_ext_hat"), kEnvParams);  // [B, K, C] whatever n is
  const auto two = TelemetryWriter::columns(TelemetrySide::kBoth, 2, 5);
  EXPECT_EQ(cols.size() - two.size(), 14u * (kN - 2) + 2u * (kP - 5));  // 14 per-joint names, 2 thetas
}

TEST(ThreeJoint, ARowHasOneValuePerColumnAndStartsAllNaN) {
  TelemetryRecord r(kN, kP);
  EXPECT_EQ(r.joints(), kN);
  EXPECT_EQ(r.params(), kP);
  for (double v : TelemetryWriter::values(r, TelemetrySide::kBoth)) EXPECT_TRUE(std::isnan(v));
  r.t = 0.5;
  r.q_m = JointVec::LinSpaced(kN, 1.0, 3.0);
  const teleop::test::ScratchDir dir("teleop_three_joint");
  const std::string path = dir.file("telemetry.csv");
  {
    TelemetryWriter w(path, TelemetrySide::kMaster, kN, kP);
    w.write(r);
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  const auto commas = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(commas(header), commas(row));
  EXPECT_EQ(static_cast<std::size_t>(commas(header)) + 1, TelemetryWriter::columns(TelemetrySide::kMaster, kN, kP).size());
  EXPECT_NE(header.find("q_m_3"), std::string::npos);
  EXPECT_EQ(header.find("q_m_4"), std::string::npos);
  EXPECT_NE(row.find(",1,2,3,"), std::string::npos);  // q_m after q_d's three NaN
}

TEST(ThreeJoint, SamplesAndStatesAreSizedByN) {
  const ArmState s(kN);
  EXPECT_EQ(s.joints(), kN);
  EXPECT_EQ(s.in_contact.size(), kN);
  EXPECT_TRUE(s.in_contact.all());
  const ForwardSample f(kN);
  const BackwardSample b(kN);
  for (const JointVec* v : {&f.q, &f.qdot, &f.w, &f.energy, &b.q, &b.qdot, &b.w, &b.effort, &b.energy}) {
    EXPECT_EQ(v->size(), kN);
    EXPECT_EQ(v->squaredNorm(), 0.0);
  }
}

TEST(ThreeJoint, ReportsHaveOneEntryPerJoint) {
  RunConfig run;
  run.duration_s = 1.0;
  run.window_s = 1.0;
  MasterReport m(run, kN);
  TelemetryRecord r(kN, kP);
  r.t = 0.0;
  r.e_pm = JointVec::Constant(kN, 0.0);
  r.e_pm(2) = -4.0;  // the third joint's error is the only one, and the peak torque too
  r.tau_m = JointVec::Zero(kN);
  r.tau_m(2) = 7.0;
  r.q_d = JointVec::Zero(kN);
  m.observe(r, 1e-3);
  const auto j = m.to_json(r);
  ASSERT_EQ(j["e_pm_max_abs"].size(), static_cast<std::size_t>(kN));
  EXPECT_DOUBLE_EQ(j["e_pm_max_abs"][2].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(j["e_pm_max_abs"][0].get<double>(), 0.0);
  ASSERT_EQ(j["tau_m_peak"].size(), static_cast<std::size_t>(kN));
  EXPECT_DOUBLE_EQ(j["tau_m_peak"][2].get<double>(), 7.0);
  EXPECT_EQ(j["theta_m_final"].size(), static_cast<std::size_t>(kP));
}

TEST(ThreeJoint, FaultLogColumnsAndRowsFollowN) {
  SafetySupervisor s(4, TelemetrySide::kSlave, 1e-3, kN, kP);
  ArmState a(kN);
  a.qdot = JointVec::LinSpaced(kN, 0.1, 0.3);
  TelemetryRecord r(kN, kP);
  for (int k = 0; k < 3; ++k) {
    r.t = k * 1e-3;
    if (k == 2) {
      JointVec bad = JointVec::Zero(kN);
      bad(2) = std::nan("");
      EXPECT_TRUE(s.check_finite_bound(r.t, "tau_s", bad, 1e6));
    }
    s.end_tick(r, a, JointVec::Constant(kN, 1.5));
  }
  ASSERT_TRUE(s.faulted());
  const auto j = s.to_json();
  EXPECT_EQ(j["fault"]["joint"].get<int>(), 3);
  const auto& cols = j["fault_log"]["columns"];
  std::vector<std::string> names;
  for (const auto& c : cols) names.push_back(c.get<std::string>());
  EXPECT_EQ(count_prefix(names, "qdot"), kN);
  EXPECT_EQ(count_prefix(names, "tau_applied"), kN);
  EXPECT_EQ(count_prefix(names, "q_s"), kN);
  for (const auto& row : j["fault_log"]["rows"]) EXPECT_EQ(row.size(), cols.size());
}

}  // namespace
}  // namespace teleop
