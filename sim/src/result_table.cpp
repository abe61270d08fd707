#include "teleop/sim/result_table.hpp"

#include <cstdio>

namespace teleop {

namespace {
// null: "never" for times (a settling time that was never reached), "n/a" for anything else.
std::string num(const nlohmann::json& v, const char* fmt = "%.4g", const char* null_text = "n/a") {
  if (v.is_null()) return null_text;
  if (!v.is_number()) return "-";
  char b[64];
  std::snprintf(b, sizeof b, fmt, v.get<double>());
  return b;
}
std::string arr(const nlohmann::json& j, const char* key, const char* fmt = "%.4g", const char* null_text = "n/a") {
  if (!j.contains(key) || !j[key].is_array()) return "-";
  std::string s = "[";
  for (std::size_t i = 0; i < j[key].size(); ++i) s += (i ? ", " : "") + num(j[key][i], fmt, null_text);
  return s + "]";
}
std::string range(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_array()) return "-";
  std::string s;
  for (std::size_t i = 0; i < j[key].size(); ++i)
    s += (i ? "  " : "") + std::string("j") + std::to_string(i + 1) + " [" + num(j[key][i][0]) + ", " +
         num(j[key][i][1]) + "]";
  return s;
}
std::string delay(const nlohmann::json& j, const char* key) {
  if (!j.contains(key)) return "-";
  const auto& d = j[key];
  char b[256];
  std::snprintf(b, sizeof b, "requested mean %s s (max %s)  effective mean %s s (max %s)  lost %s  stale %s",
                num(d.value("requested_mean_s", nlohmann::json())).c_str(),
                num(d.value("requested_max_s", nlohmann::json())).c_str(),
                num(d.value("effective_mean_s", nlohmann::json())).c_str(),
                num(d.value("effective_max_s", nlohmann::json())).c_str(),
                num(d.value("lost", nlohmann::json()), "%.0f").c_str(),
                num(d.value("dropped_stale", nlohmann::json()), "%.0f").c_str());
  std::string out = b;
  // The loss model when it is not the default independent one, and outage losses when there were any.
  if (d.value("loss_model", std::string()) == "gilbert_elliott")
    out += "  (gilbert_elliott, bad state " + num(d.value("bad_state_fraction", nlohmann::json()), "%.3f") + ")";
  if (d.value("lost_in_outage", 0.0) > 0.0) out += "  in outage " + num(d["lost_in_outage"], "%.0f");
  return out;
}
}  // namespace

std::string format_result_table(const nlohmann::json& s) {
  std::string out;
  auto row = [&](const char* k, const std::string& v) {
    char b[512];
    std::snprintf(b, sizeof b, "  %-24s %s\n", k, v.c_str());
    out += b;
  };
  const std::string win = num(s.value("window_s", nlohmann::json()), "%.0f");
  out += "== " + s.value("name", std::string("run")) + ": " + num(s.value("duration_s", nlohmann::json()), "%.1f") +
         " s at " + num(s.value("rate_hz", nlohmann::json()), "%.0f") + " Hz, seed " +
         num(s.value("seed", nlohmann::json()), "%.0f") + " ==\n";
  row(("e_pm rms (last " + win + " s)").c_str(), arr(s, "e_pm_rms", "%.2e") + " rad");
  row("e_pm max |e|", arr(s, "e_pm_max_abs", "%.2e") + " rad");
  row("e_pm settles at", arr(s, "e_pm_settle_s", "%.2f", "never") + " s");
  row(("e_ps rms (last " + win + " s)").c_str(), arr(s, "e_ps_rms", "%.2e") + " rad");
  row("e_ps max |e|", arr(s, "e_ps_max_abs", "%.2e") + " rad");
  row("e_ps settles at", arr(s, "e_ps_settle_s", "%.2f", "never") + " s");
  row("q_d range (final)", range(s, "q_d_range") + " rad");
  row("theta_ext_hat final", arr(s, "theta_ext_final") + "  (true " + arr(s, "theta_ext_true") + ")");
  row("theta_m_hat final", arr(s, "theta_m_final"));
  row("theta_s_hat final", arr(s, "theta_s_final"));
  row("tau_m / tau_s peak", arr(s, "tau_m_peak", "%.3g") + " / " + arr(s, "tau_s_peak", "%.3g") + " N m");
  row("forward delay (q_m)", delay(s, "delay_fwd"));
  row("backward delay (theta)", delay(s, "delay_bwd"));
  if (s.contains("wall_s"))
    row("wall time", num(s["wall_s"], "%.3f") + " s (" + num(s.value("realtime_factor", nlohmann::json()), "%.0f") +
                         "x real time)");
  // Safety keys (issue 6): {"safety": {"master": {...}, "slave": {...}}}, as the simulator writes them.
  const nlohmann::json none;
  const auto& safety = s.contains("safety") && s["safety"].is_object() ? s["safety"] : none;
  auto side = [&](const char* name) -> const nlohmann::json& {
    return safety.contains(name) && safety[name].is_object() ? safety[name] : none;
  };
  if (!side("master").is_null() && !side("slave").is_null()) {
    const auto &m = side("master"), &sl = side("slave");
    row("saturated ticks m / s", arr(m, "saturated_ticks", "%.0f") + " / " + arr(sl, "saturated_ticks", "%.0f"));
    if (m.contains("tau_rate_seen_max") && sl.contains("tau_rate_seen_max")) {  // the commands' rate (libfranka's limitRate)
      auto limited = [](const nlohmann::json& x) { return x.value("limit_rate", false) ? "limited" : "counted"; };
      row("tau rate peak m / s", arr(m, "tau_rate_seen_max", "%.3g") + " / " + arr(sl, "tau_rate_seen_max", "%.3g") +
                                     " N m/s");
      row("over tau_rate_max m / s", arr(m, "rate_over_ticks", "%.0f") + " ticks, " + limited(m) + " / " +
                                         arr(sl, "rate_over_ticks", "%.0f") + " ticks, " + limited(sl));
    }
    if (m.contains("tau_interaction_seen_max") && sl.contains("tau_interaction_seen_max"))  // libfranka's collision thresholds
      row("tau_hum / tau_ext peak", arr(m, "tau_interaction_seen_max", "%.3g") + " / " +
                                        arr(sl, "tau_interaction_seen_max", "%.3g") + " N m (bounds " +
                                        arr(m, "tau_interaction_max", "%.3g") + " / " +
                                        arr(sl, "tau_interaction_max", "%.3g") + ")");
    row("safe mode m / s", num(m.value("safe_mode_s", nlohmann::json()), "%.3f") + " s (" +
                               num(m.value("transitions_total", nlohmann::json()), "%.0f") + " transitions) / " +
                               num(sl.value("safe_mode_s", nlohmann::json()), "%.3f") + " s (" +
                               num(sl.value("transitions_total", nlohmann::json()), "%.0f") + " transitions)");
  }
  row("diverged", s.value("diverged", false) ? "YES: " + s.value("divergence", std::string()) : "no");
  if (s.value("faulted", false) && s.contains("fault") && s["fault"].is_string())
    row("fault", s["fault"].get<std::string>());
  return out;
}

}  // namespace teleop
