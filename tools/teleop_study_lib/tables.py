"""metrics.csv (every metric of every setting) and table.md (the thesis's form: ||e||^2 bounds
over the final window and the convergence time, the thesis's value beside ours)."""

import csv
import math
import os

import yaml

from .metrics import CONV_FACTOR
from .studies import CONTACT_Q

LABELS = ("study", "setting", "group", "value", "controller", "case", "delay", "duration_s", "window_s")
FIRST = ("status", "exit_code", "t_end_s", "failure")
HERE = os.path.dirname(os.path.realpath(__file__))


def load_thesis_values(path=os.path.join(HERE, "thesis_values.yaml")):
    with open(path, "r", encoding="utf-8") as handle:
        return yaml.safe_load(handle)


def fmt(x, digits=3):
    if isinstance(x, str):
        return x or "-"
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "n/a"
    if x == 0 or 1e-3 <= abs(x) < 1e4:
        return f"{x:.{digits + 1}g}"
    return f"{x:.{digits - 1}e}"


def fmt_bounds(lo, hi):
    return "n/a" if (isinstance(lo, float) and math.isnan(lo)) else f"[{fmt(lo)}, {fmt(hi)}]"


def row_labels(setting):
    return {"study": setting.study, "setting": setting.name, "group": setting.group, "value": setting.value,
            "controller": setting.controller, "case": setting.case, "delay": setting.delay,
            "duration_s": setting.duration_s, "window_s": setting.window_s}


def write_metrics_csv(path, rows):
    """rows: list of (setting, metrics dict). Floats are written with repr (exact, deterministic)."""
    keys = []
    for _, metrics in rows:
        keys += [k for k in metrics if k not in keys and k not in FIRST]
    header = list(LABELS) + list(FIRST) + sorted(keys)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        for setting, metrics in rows:
            merged = {**row_labels(setting), **metrics}
            writer.writerow([repr(v) if isinstance(v, float) else v for v in (merged.get(k, "") for k in header)])


def thesis_cell(thesis, metric):
    entry = (thesis or {}).get(metric)
    if not entry:
        return "-"
    if "bounds" in entry:
        return f"[{fmt(entry['bounds'][0])}, {fmt(entry['bounds'][1])}]"
    return f"-> {fmt(entry['value'])}"


def ours_for(entry_metric, entry, metrics):
    """Our value for a thesis entry: bounds columns <m>_min/_max (or _sq_min/_sq_max), else <m>."""
    if entry_metric in ("e_pm_sq", "e_ps_sq"):
        return fmt_bounds(metrics.get(f"{entry_metric}_min", math.nan), metrics.get(f"{entry_metric}_max", math.nan))
    if entry_metric == "t_conv":
        return f"e_pm {fmt(metrics.get('e_pm_t_conv', math.nan))}, e_ps {fmt(metrics.get('e_ps_t_conv', math.nan))}"
    if f"{entry_metric}_min" in metrics:
        return fmt_bounds(metrics[f"{entry_metric}_min"], metrics[f"{entry_metric}_max"])
    return fmt(metrics.get(entry_metric, math.nan))


DEFINITIONS = f"""\
Definitions (tools/teleop_study_lib/metrics.py):
- ||e||^2 = e_joint1^2 + e_joint2^2 (5.7), of e_pm = q_m - q_d (3.2) and e_ps = q_s - q_m(t - T1) (3.21),
  from the telemetry (100 Hz unless the config says otherwise).
- bounds: [min, max] of ||e||^2 over the final window (the last `window_s` seconds of the run).
- t_conv: the earliest time after which ||e||^2 stays at or below {CONV_FACTOR:g} x the final window's
  maximum until the end (the end of the last excursion above twice the final band); the thesis never
  defines its "converges time". "n/a": the run ended early (diverged or safe stop) or the column is absent.
- thesis: the value the thesis reports for the same setting ("-> x": "converges to x"), from
  tools/teleop_study_lib/thesis_values.yaml (section, figure, page there and in the last table).
"""


def markdown_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c).replace("|", "\\|") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def main_rows(rows, thesis_values):
    out = []
    for setting, m in rows:
        th = thesis_values.get(setting.thesis_key, {})
        status = m["status"] if m["status"] == "ok" else f"{m['status']} at t = {fmt(m.get('t_fail_s'))} s"
        if not setting.available:
            status = "not available in this build"
        out.append([setting.value or setting.name, setting.controller, setting.delay or "-", status,
                    fmt_bounds(m.get("e_pm_sq_min", math.nan), m.get("e_pm_sq_max", math.nan)),
                    thesis_cell(th, "e_pm_sq"), fmt(m.get("e_pm_t_conv", math.nan)),
                    fmt_bounds(m.get("e_ps_sq_min", math.nan), m.get("e_ps_sq_max", math.nan)),
                    thesis_cell(th, "e_ps_sq"), fmt(m.get("e_ps_t_conv", math.nan)), thesis_cell(th, "t_conv")])
    return out


EXTRA_COLUMNS = {  # study -> (title, [(header, metric)]) of a second table
    "ch5.1": ("Transient peaks (§5.1.3 judges the oscillation in the first 3-5 s)",
              [("peak ||e_pm||^2, 0-5 s", "e_pm_sq_peak_0_5"), ("peak ||e_ps||^2, 0-3 s", "e_ps_sq_peak_0_3")]),
    "ch5.3": ("Requested and effective delays (digest §9: the effective delay is the age of the sample in use)",
              [("T1 requested mean [s]", "delay_fwd_requested_mean"), ("T1 requested max [s]", "delay_fwd_requested_max"),
               ("T1 effective mean [s]", "delay_fwd_effective_mean"), ("T1 effective max [s]", "delay_fwd_effective_max"),
               ("T2 effective mean [s]", "delay_bwd_effective_mean")]),
    "ch6": ("e_ps per joint over the final window (§6.1 reports ranges of e_ps)",
            [("e_ps1 range [rad]", "e_ps1"), ("e_ps2 range [rad]", "e_ps2"), ("tau_m1 peak [N m]", "tau_m1_peak"),
             ("tau_s1 peak [N m]", "tau_s1_peak")]),
    "contact": (f"Contact profile: free motion, then the foam boundary at q_s = {CONTACT_Q} rad",
                [("first contact [s]", "contact_t"), ("RMS ||e_ps|| free [rad]", "e_ps_rms_free"),
                 ("RMS ||e_ps|| contact [rad]", "e_ps_rms_contact"),
                 ("RMS tau_ext - tau_fb j1 [N m]", "force_rms_1"), ("j2 [N m]", "force_rms_2"),
                 ("E_m + E_s final [J]", "energy_final"), ("E_m + E_s max [J] (> 0: not passive)", "energy_max"),
                 ("t_conv e_ps [s]", "e_ps_t_conv")]),
    "rate": ("What the rate buys: estimate drift over the final window w, distance from the true theta at the end, "
             "tracking (theta_hat(0) = theta: theta_hat0 null)",
             [("||th_m(T) - th_m(T-w)||", "theta_m_drift"),
              ("||th_s(T) - th_s(T-w)||", "theta_s_drift"), ("||th_m(T) - th||", "theta_m_error"),
              ("||th_s(T) - th||", "theta_s_error"), ("RMS ||e_ps|| final [rad]", "e_ps_rms_norm")]),
    "command_path": ("The commands: the largest change a tick (max over the joints of tau_rate_seen_max, N m/s) and "
                     "the ticks whose change exceeded tau_rate_max (1000 N m/s; with limit_rate the ticks it bounded)",
                     [("tau rate peak m [N m/s]", "tau_rate_peak_m"), ("s [N m/s]", "tau_rate_peak_s"),
                      ("ticks over the bound m [%]", "rate_over_pct_m"), ("s [%]", "rate_over_pct_s"),
                      ("RMS e_ps j1 [rad]", "e_ps_rms_1"), ("j2 [rad]", "e_ps_rms_2"),
                      ("RMS e_pm j1 [rad]", "e_pm_rms_1"), ("j2 [rad]", "e_pm_rms_2")]),
}


def extra_cell(m, metric):
    if f"{metric}_min" in m:
        return fmt_bounds(m[f"{metric}_min"], m[f"{metric}_max"])
    return fmt(m.get(metric, math.nan))


def write_table_md(path, study, rows, thesis_values, command):
    parts = [f"# Study {study}", "", f"Generated by `{command}`; do not edit.", "", DEFINITIONS]
    groups = []
    for setting, _ in rows:
        if setting.group not in groups:
            groups.append(setting.group)
    header = ["setting", "controller", "delay", "status", "||e_pm||^2 bounds", "thesis", "t_conv e_pm [s]",
              "||e_ps||^2 bounds", "thesis", "t_conv e_ps [s]", "thesis t_conv [s]"]
    for group in groups:
        sub = [(s, m) for s, m in rows if s.group == group]
        parts += [f"## {group}", "", markdown_table(header, main_rows(sub, thesis_values)), ""]
        if study in EXTRA_COLUMNS:
            title, cols = EXTRA_COLUMNS[study]
            parts += [f"{title}:", "", markdown_table(["setting"] + [c for c, _ in cols],
                                                      [[s.value or s.name] + [extra_cell(m, k) for _, k in cols]
                                                       for s, m in sub]), ""]
    reported = []
    for setting, m in rows:
        for metric, entry in (thesis_values.get(setting.thesis_key) or {}).items():
            reported.append([setting.name, metric, thesis_cell({metric: entry}, metric), ours_for(metric, entry, m),
                             entry.get("ref", "")])
    if reported:
        parts += ["## Every value the thesis reports for these settings", "",
                  markdown_table(["setting", "metric", "thesis", "ours", "reference"], reported), ""]
    failures = [(s.name, m["failure"]) for s, m in rows if m.get("failure")]
    if failures:
        parts += ["## Runs that ended early or did not run", ""] + [f"- {n}: {f}" for n, f in failures] + [""]
    with open(path, "w", encoding="utf-8") as handle:
        handle.write("\n".join(parts))
