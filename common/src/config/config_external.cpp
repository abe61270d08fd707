#include "config_external.hpp"

#include <filesystem>

#include "teleop/config/arm_size.hpp"
#include "teleop/config/config_limits.hpp"
#include "teleop/config/security_files.hpp"
#include "teleop/io/csv_table.hpp"
#include "teleop/model/urdf_chain.hpp"

namespace teleop::config_detail {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& path, const std::string& key, const ParseContext& ctx) {
  const fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  const fs::path base = ctx.override_for(key) ? fs::path() : fs::path(ctx.source()).parent_path();
  return fs::absolute(base / p).lexically_normal().string();
}

// human.csv_path: header t,tau1..taun (n joints); t strictly increasing (tau_hum, 4.1).
void load_human_csv(HumanInputConfig& h, int joints, const ParseContext& ctx) {
  const std::string key = "human.csv_path";
  if (!h.csv_path.empty()) h.csv_path = resolve(h.csv_path, key, ctx);
  if (h.kind != HumanInputConfig::Kind::kCsv) return;
  if (h.csv_path.empty()) ctx.fail(key, "required when human.kind is csv");
  try {
    std::vector<std::string> header{"t"};
    for (int j = 1; j <= joints; ++j) header.push_back("tau" + std::to_string(j));
    const CsvTable table = read_csv_table(h.csv_path, header);
    require_within(table, config_limits::kMaxMagnitude);  // the cap of every number of the YAML
    require_strictly_increasing(table, "t");
    h.csv_t.clear();
    h.csv_tau.clear();
    for (const auto& row : table.rows) {
      h.csv_t.push_back(row[0]);
      h.csv_tau.emplace_back(row.begin() + 1, row.begin() + 1 + joints);
    }
  } catch (const CsvError& e) {
    ctx.fail(key, e.what());
  }
}

// channel.<dir>.trace_path: header t,delay; t strictly increasing, delay >= 0 (2.8).
void load_trace_csv(DelayProcessConfig& d, const std::string& key, const ParseContext& ctx) {
  if (!d.trace_path.empty()) d.trace_path = resolve(d.trace_path, key, ctx);
  if (d.kind != DelayProcessConfig::Kind::kTrace) return;
  if (d.trace_path.empty()) ctx.fail(key, "required when the process is trace");
  try {
    const CsvTable table = read_csv_table(d.trace_path, {"t", "delay"});
    require_within(table, config_limits::kMaxMagnitude);
    require_strictly_increasing(table, "t");
    require_non_negative(table, "delay");
    d.trace_t = table.column("t");
    d.trace_delay = table.column("delay");
  } catch (const CsvError& e) {
    ctx.fail(key, e.what());
  }
}

// security.dir: the folder of make_security.sh; every process needs its shared files.
void check_security_dir(SecurityConfig& s, const ParseContext& ctx) {
  const std::string key = "security.dir";
  auto fail = [&](const std::string& detail) { ctx.rethrow_located(ConfigError(ctx.source(), key, detail)); };
  if (!s.dir.empty()) s.dir = resolve(s.dir, key, ctx);
  if (!s.enabled) return;
  if (s.dir.empty()) fail("required when security.enabled is true (the folder make_security.sh wrote)");
  std::error_code ec;
  if (!fs::is_directory(s.dir, ec)) fail("no such folder: " + s.dir);
  for (const std::string& name : shared_security_file_names())
    if (!fs::is_regular_file(fs::path(s.dir) / name, ec))
      fail("missing " + (fs::path(s.dir) / name).string() + " (run launch_scripts/make_security.sh)");
}

}  // namespace

// arm.urdf_path (model urdf): the chain base_link -> tip_link must load (urdf_chain.hpp).
void check_urdf_arm(ArmConfig& a, const ParseContext& ctx) {
  if (!a.urdf_path.empty()) a.urdf_path = resolve(a.urdf_path, "arm.urdf_path", ctx);
  if (a.model != ArmModelKind::kChain) return;
  if (a.urdf_path.empty()) ctx.fail("arm.urdf_path", "required when arm.model is urdf");
  if (a.base_link.empty()) ctx.fail("arm.base_link", "required when arm.model is urdf");
  if (a.tip_link.empty()) ctx.fail("arm.tip_link", "required when arm.model is urdf");
  try {
    (void)load_urdf_chain(a.urdf_path, a.base_link, a.tip_link);
  } catch (const ModelError& e) {
    ctx.fail("arm.urdf_path", e.what());
  }
}

void load_external_data(ExperimentConfig& cfg, const ParseContext& ctx) {  // arm.urdf_path: at the arm section's end
  load_human_csv(cfg.human, arm_joint_count(cfg.arm), ctx);
  load_trace_csv(cfg.channel.forward, "channel.forward.trace_path", ctx);
  load_trace_csv(cfg.channel.backward, "channel.backward.trace_path", ctx);
  check_security_dir(cfg.security, ctx);
}

}  // namespace teleop::config_detail
