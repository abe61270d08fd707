#include "merge.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace teleop::merge {

namespace {

using nlohmann::json;

const json& need(const json& j, const std::string& key, const std::string& what) {
  if (!j.is_object() || !j.contains(key)) throw std::runtime_error(what + " summary has no '" + key + "'");
  return j.at(key);
}

std::int64_t count(const json& j, const std::string& key, const std::string& what) {
  const json& v = need(j, key, what);
  if (!v.is_number_integer()) throw std::runtime_error(what + " summary: '" + key + "' is not an integer count");
  return v.get<std::int64_t>();
}

const char* kMasterKeys[] = {"e_pm_rms", "e_pm_max_abs", "e_pm_settle_s", "q_d_range",
                             "theta_m_final", "theta_ext_rx_final", "tau_m_peak"};
const char* kSlaveKeys[] = {"e_ps_rms", "e_ps_max_abs", "e_ps_settle_s", "q_s_range",
                            "theta_ext_final", "theta_s_final", "tau_s_peak"};
const char* kProcessKeys[] = {"stopped_by", "steps", "steps_planned", "t_end_s", "wall_s", "realtime_factor",
                              "process_wall_s", "arm", "timing", "messages", "start", "telemetry", "arm_link"};

json process_section(const json& node) {
  json s = json::object();
  for (const char* k : kProcessKeys)
    if (node.contains(k)) s[k] = node[k];
  return s;
}

// delay_<dir> of the merged summary: requested, lost and the loss model from the shaper, effective
// from the receiver.
json delay_section(const json& receiver_delay, const json& shaper_dir) {
  json d = receiver_delay;
  const json& req = need(shaper_dir, "requested_delay_s", "shaper direction");
  d["requested_mean_s"] = req.value("mean", json());
  d["requested_max_s"] = req.value("max", json());
  d["lost"] = need(shaper_dir, "lost", "shaper direction");
  for (const char* k : {"loss_model", "lost_in_outage", "bad_state_fraction"})  // as the simulator reports them
    if (shaper_dir.contains(k)) d[k] = shaper_dir[k];
  d["overflow"] = shaper_dir.value("overflow", json());
  d["in_flight_at_end"] = shaper_dir.value("in_flight_at_end", json());
  d["release_error_us"] = shaper_dir.value("release_error_us", json());
  return d;
}

}  // namespace

json check_counts(const std::string& dir, const json& sender, const json& receiver, const json& shaper,
                  const ReleaseLog* releases, double margin_s) {
  const json& sm = need(sender, "messages", dir + " sender");
  const json& rm = need(receiver, "messages", dir + " receiver");
  const json& sh = need(shaper, dir, "shaper");
  const std::int64_t sent = count(sm, "sent", dir + " sender messages");
  const std::int64_t received = count(sh, "received", "shaper " + dir);
  const std::int64_t released = count(sh, "released", "shaper " + dir);
  const std::int64_t lost = count(sh, "lost", "shaper " + dir);
  const std::int64_t overflow = count(sh, "overflow", "shaper " + dir);
  const std::int64_t in_flight = count(sh, "in_flight_at_end", "shaper " + dir);
  const std::int64_t malformed = count(sh, "malformed", "shaper " + dir);
  const std::int64_t process_errors = count(sh, "process_errors", "shaper " + dir);
  // Received, then dropped for a t_exp it cannot key (not finite, or ahead of its clock).
  const std::int64_t bad_time = count(need(sh, "dropped", "shaper " + dir), "bad_time", "shaper " + dir + " dropped");
  const std::int64_t delivered = count(rm, "arrived", dir + " receiver messages");
  json c = {{"sent", sent},
            {"received_by_shaper", received},
            {"not_received_by_shaper", sent - received},
            {"released", released},
            {"lost", lost},
            {"overflow", overflow},
            {"in_flight_at_end", in_flight},
            {"malformed", malformed},
            {"process_errors", process_errors},
            {"bad_time", bad_time},
            {"delivered", delivered},
            {"released_after_receiver_closed", released - delivered},
            {"dropped_stale", count(rm, "dropped_stale", dir + " receiver messages") +
                                  count(rm, "dropped_duplicate", dir + " receiver messages")},
            {"dropped_invalid", count(rm, "dropped_invalid", dir + " receiver messages")}};
  // After an interrupt the shaper may stop listening before the sender's last ticks: samples
  // sent (nominal time t_exp = k dt) after its raw reader closed, less a margin, cannot have
  // been received. In a normal run the shaper closes after the end (grace) and none may miss.
  std::int64_t may_miss = 0;
  const json sh_closed = sh.value("reader_closed_t_s", json());
  const json t_end = sender.value("t_end_s", json()), rate = sender.value("rate_hz", json());
  if (sh_closed.is_number() && t_end.is_number() && rate.is_number()) {
    const double from = sh_closed.get<double>() - margin_s;
    may_miss = std::max<std::int64_t>(
        0, static_cast<std::int64_t>(std::ceil((t_end.get<double>() - from) * rate.get<double>())));
    c["sent_after_shaper_closed_max"] = may_miss;
  }
  const bool shaper_got_all = received <= sent && sent - received <= may_miss;
  const bool shaper_balance =
      received == released + lost + overflow + in_flight + malformed + process_errors + bad_time;
  bool delivered_ok = delivered >= 0 && delivered <= released;
  const json closed = receiver.contains("start") ? receiver["start"].value("reader_closed_t_s", json()) : json();
  if (releases && closed.is_number()) {
    const auto must = static_cast<std::int64_t>(releases->released_by(dir, closed.get<double>() - margin_s));
    c["released_before_close_minus_margin"] = must;
    c["margin_s"] = margin_s;
    delivered_ok = delivered_ok && delivered >= must;
  }
  c["shaper_got_all"] = shaper_got_all;
  c["shaper_balance"] = shaper_balance;
  c["delivered_ok"] = delivered_ok;
  c["ok"] = shaper_got_all && shaper_balance && delivered_ok;
  return c;
}

json check_steps(const std::string& side, const json& node, bool interrupted) {
  json c = {{"steps", node.value("steps", json())},
            {"steps_planned", node.value("steps_planned", json())},
            {"stopped_by", node.value("stopped_by", json())}};
  const json& steps = c["steps"];
  const json& planned = c["steps_planned"];
  if (!planned.is_number_integer()) {  // an older summary: nothing to check against
    c["ok"] = true;
    return c;
  }
  if (!steps.is_number_integer()) throw std::runtime_error(side + " summary: 'steps' is not an integer count");
  const std::string by = c["stopped_by"].is_string() ? c["stopped_by"].get<std::string>() : "";
  const bool complete = steps.get<std::int64_t>() >= planned.get<std::int64_t>();
  c["complete"] = complete;
  c["ok"] = complete || by == "diverged" || (interrupted && (by == "SIGINT" || by == "SIGTERM"));
  return c;
}

namespace {
// The common start of each summary ("master start_at_ns 123"), or "" when it carries none.
std::string start_of(const json& summary, const char* what, bool node, std::int64_t& ns) {
  const json v = node ? (summary.contains("start") && summary["start"].is_object()
                             ? summary["start"].value("start_at_ns", json()) : json())
                      : summary.value("start_ns", json());
  if (!v.is_number_integer()) return "";
  ns = v.get<std::int64_t>();
  return std::string(what) + (node ? " start.start_at_ns " : " start_ns ") + std::to_string(ns);
}

// Refuses summaries of different runs: the three must carry the same common start (and the
// launcher's, when given).
void check_same_run(const MergeInputs& in) {
  struct Start {
    std::string text;
    std::int64_t ns = 0;
  };
  Start st[3];
  st[0].text = start_of(in.master, "master", true, st[0].ns);
  st[1].text = start_of(in.slave, "slave", true, st[1].ns);
  st[2].text = start_of(in.shaper, "shaper", false, st[2].ns);
  std::string all, missing;
  bool differ = false;
  const Start* first = nullptr;
  const char* names[] = {"master", "slave", "shaper"};
  for (int i = 0; i < 3; ++i) {
    if (st[i].text.empty()) {
      missing += std::string(missing.empty() ? "" : ", ") + names[i];
      continue;
    }
    all += (all.empty() ? "" : ", ") + st[i].text;
    if (first && first->ns != st[i].ns) differ = true;
    if (!first) first = &st[i];
  }
  if (differ)
    throw MismatchedInputs("the summaries are of different runs (" + all +
                           "): give the master, slave and shaper summaries of one run");
  if (in.start_at_ns > 0) {
    if (!missing.empty())
      throw MismatchedInputs("--start-at-ns " + std::to_string(in.start_at_ns) + ": the " + missing +
                             " summary carries no common start to compare");
    if (first->ns != in.start_at_ns)
      throw MismatchedInputs("the summaries are of another run (" + all + ") than --start-at-ns " +
                             std::to_string(in.start_at_ns) + " (this run's start)");
  }
}
}  // namespace

json merge_summaries(const MergeInputs& in) {
  const json& m = in.master;
  const json& s = in.slave;
  const json& sh = in.shaper;
  check_same_run(in);
  json out = json::object();
  out["name"] = m.value("name", std::string("run"));
  out["config"] = m.value("config", std::string());
  for (const char* k : {"duration_s", "rate_hz", "seed", "window_s"}) out[k] = need(m, k, "master");
  if (s.value("duration_s", 0.0) != m.value("duration_s", 0.0) || s.value("rate_hz", 0.0) != m.value("rate_hz", 0.0))
    out["warning"] = "master and slave ran different duration_s / rate_hz";
  for (const char* k : kMasterKeys) out[k] = need(m, k, "master");
  for (const char* k : kSlaveKeys) out[k] = need(s, k, "slave");
  out["theta_ext_true"] = s.contains("theta_ext_true") ? s["theta_ext_true"] : m.value("theta_ext_true", json());
  out["delay_fwd"] = delay_section(need(s, "delay_fwd", "slave"), need(sh, "fwd", "shaper"));
  out["delay_bwd"] = delay_section(need(m, "delay_bwd", "master"), need(sh, "bwd", "shaper"));

  const bool diverged = need(m, "diverged", "master").get<bool>() || need(s, "diverged", "slave").get<bool>();
  out["diverged"] = diverged;
  std::string why;
  if (m.contains("divergence")) why += "master: " + m["divergence"].get<std::string>();
  if (s.contains("divergence")) why += std::string(why.empty() ? "" : "; ") + "slave: " + s["divergence"].get<std::string>();
  if (!why.empty()) out["divergence"] = why;
  // Safety (issue 6): each node's "safety" section side by side, as the simulator writes them, and
  // the first fault ("master: ..." / "slave: ...").
  const json none;
  const json& msafe = m.contains("safety") ? m["safety"] : none;
  const json& ssafe = s.contains("safety") ? s["safety"] : none;
  out["safety"] = {{"master", msafe}, {"slave", ssafe}};
  auto fault_of = [](const json& safety) -> std::string {
    if (!safety.is_object() || !safety.value("faulted", false)) return "";
    const json& f = safety.contains("fault") ? safety["fault"] : json();
    return f.is_object() ? f.value("message", std::string("fault")) : std::string("fault");
  };
  const std::string mf = fault_of(msafe), sf = fault_of(ssafe);
  out["faulted"] = diverged || !mf.empty() || !sf.empty();
  out["fault"] = !mf.empty()  ? json("master: " + mf)
                 : !sf.empty() ? json("slave: " + sf)
                 : diverged    ? json(why)
                               : json(nullptr);

  const double wall = std::max(m.value("wall_s", 0.0), s.value("wall_s", 0.0));
  const double t_end = std::min(m.value("t_end_s", 0.0), s.value("t_end_s", 0.0));
  out["t_end_s"] = t_end;
  out["steps"] = std::min(m.value("steps", std::int64_t{0}), s.value("steps", std::int64_t{0}));
  out["wall_s"] = wall;
  out["realtime_factor"] = wall > 0.0 ? json(t_end / wall) : json(nullptr);
  if (in.launch_wall_s >= 0.0) out["launch_wall_s"] = in.launch_wall_s;

  const json ms = need(m, "start", "master"), ss = need(s, "start", "slave");
  const json mt = ms.value("first_tick_realtime_ns", json()), st = ss.value("first_tick_realtime_ns", json());
  out["start_skew_us"] = (mt.is_number_integer() && st.is_number_integer() && mt.get<std::int64_t>() > 0 &&
                          st.get<std::int64_t>() > 0)
                             ? json(1e-3 * std::fabs(static_cast<double>(mt.get<std::int64_t>() - st.get<std::int64_t>())))
                             : json(nullptr);

  out["master"] = process_section(m);
  out["slave"] = process_section(s);
  out["shaper"] = {{"fwd", need(sh, "fwd", "shaper")},
                   {"bwd", need(sh, "bwd", "shaper")},
                   {"process", sh.value("process", json())},
                   {"exit_reason", sh.value("exit_reason", json())},
                   {"csv", sh.value("csv", json())}};
  const json fwd = check_counts("fwd", m, s, sh, in.releases);
  const json bwd = check_counts("bwd", s, m, sh, in.releases);
  const json steps = {{"master", check_steps("master", m, in.interrupted)},
                      {"slave", check_steps("slave", s, in.interrupted)}};
  out["counts_check"] = {{"fwd", fwd},
                         {"bwd", bwd},
                         {"steps", steps},
                         {"ok", fwd["ok"].get<bool>() && bwd["ok"].get<bool>() && steps["master"]["ok"].get<bool>() &&
                                    steps["slave"]["ok"].get<bool>()}};
  if (!in.exit_codes.empty()) {
    json codes = json::object();
    bool all_zero = true;
    for (const auto& [name, code] : in.exit_codes) {
      codes[name] = code;
      all_zero = all_zero && code == 0;
    }
    out["exit_codes"] = codes;
    out["all_exited_ok"] = all_zero;
  }
  if (!in.hosts.is_null()) out["hosts"] = in.hosts;
  json missing = json::array();
  if (in.exit_codes.empty()) missing.push_back("exit_codes");
  if (in.launch_wall_s < 0.0) missing.push_back("launch_wall_s");
  out["missing"] = missing;
  return out;
}

std::string format_runtime_lines(const json& j) {
  std::string out;
  char b[512];
  auto num = [](const json& v, const char* key) {
    return v.is_object() && v.contains(key) && v[key].is_number() ? v[key].get<double>() : std::nan("");
  };
  for (const char* side : {"master", "slave"}) {
    const json& t = j[side].value("timing", json::object());
    std::snprintf(b, sizeof b,
                  "  %-24s period median %.0f us p99 %.0f p99.9 %.0f max %.0f; lateness median %.0f us; "
                  "overruns %.0f, late %.0f, stalls>10ms %.0f; cpu %.1f %%\n",
                  (std::string(side) + " loop").c_str(), num(t["period_us"], "median"), num(t["period_us"], "p99"),
                  num(t["period_us"], "p99_9"), num(t["period_us"], "max"), num(t["lateness_us"], "median"),
                  num(t, "overruns"), num(t, "late_wakeups"), num(t, "stalls_over_10ms"), num(t, "cpu_percent"));
    out += b;
  }
  for (const char* dir : {"fwd", "bwd"}) {
    const json& r = j["shaper"][dir].value("release_error_us", json::object());
    std::snprintf(b, sizeof b, "  %-24s median %.0f us, p99 %.0f us, max %.0f us\n",
                  (std::string("shaper release err ") + dir).c_str(), num(r, "median"), num(r, "p99"), num(r, "max"));
    out += b;
  }
  std::snprintf(b, sizeof b, "  %-24s %.0f us\n", "start skew (first ticks)", num(j, "start_skew_us"));
  out += b;
  if (j.contains("hosts") && j["hosts"].contains("hosts") && j["hosts"]["hosts"].is_object()) {
    for (const auto& [name, h] : j["hosts"]["hosts"].items()) {
      std::string roles;
      for (const auto& r : h.value("roles", json::array())) roles += (roles.empty() ? "" : "+") + r.get<std::string>();
      std::snprintf(b, sizeof b, "  %-24s %+.3f ms +- %.3f (round trip %.3f ms)\n",
                    ("clock " + name + " (" + roles + ")").substr(0, 24).c_str(), num(h, "offset_ms"),
                    num(h, "uncertainty_ms"), num(h, "rtt_ms"));
      out += b;
    }
  }
  for (const char* dir : {"fwd", "bwd"}) {
    const json& c = j["counts_check"][dir];
    std::snprintf(b, sizeof b,
                  "  %-24s sent %.0f = shaper %.0f; released %.0f + lost %.0f + in flight %.0f; delivered %.0f "
                  "(+%.0f after close): %s\n",
                  (std::string("messages ") + dir).c_str(), num(c, "sent"), num(c, "received_by_shaper"),
                  num(c, "released"), num(c, "lost"), num(c, "in_flight_at_end"), num(c, "delivered"),
                  num(c, "released_after_receiver_closed"), c.value("ok", false) ? "ok" : "MISMATCH");
    out += b;
  }
  const json& steps = j["counts_check"].value("steps", json::object());
  for (const char* side : {"master", "slave"}) {
    if (!steps.contains(side) || !steps[side]["steps_planned"].is_number_integer()) continue;
    const json& c = steps[side];
    const std::string by = c["stopped_by"].is_string() ? c["stopped_by"].get<std::string>() : "?";
    std::snprintf(b, sizeof b, "  %-24s %.0f of %.0f planned (stopped_by %s): %s\n", (std::string("steps ") + side).c_str(),
                  num(c, "steps"), num(c, "steps_planned"), by.c_str(),
                  !c.value("ok", false) ? "SHORT" : c.value("complete", false) ? "ok" : "short, accepted");
    out += b;
  }
  return out;
}

}  // namespace teleop::merge
