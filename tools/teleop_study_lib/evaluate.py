"""The metrics of one run folder (telemetry.csv + summary.json of teleop_sim), as a flat dict of
numbers and short texts; absent telemetry columns give nan ("n/a" in the tables)."""

import json
import math
import os
import re

import numpy as np

from plot_run_lib.run_data import RunData, RunDataError

from . import metrics as m
from .command_path import command_path_metrics
from .rate import rate_metrics
from .studies import CONTACT_Q

RANGE_SIGNALS = ("q_d", "q_m", "q_s", "e_ps", "tau_ext", "tau_ext_hat")
NAN = math.nan
EARLY_PEAK_S = (0.1, 10.0)  # s


def _status(code, summary):
    if code is None:
        return "not available"
    if code == 0:
        return "ok"
    if code == 3 and summary is not None:
        return "diverged" if summary.get("diverged") else "safe stop"
    return f"error (exit {code})"


def load_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(path):
        return None
    with open(path, "r", encoding="utf-8") as handle:
        return json.load(handle)


def _joint_series(run, name):
    """(t, [y_1..y_n]) of name_1..name_n over the telemetry's joints (RunData.joint_indices), or None."""
    found = [run.series(f"{name}_{j}") for j in run.joint_indices()]
    if any(f is None for f in found):
        return None
    return found[0][0], [f[1] for f in found]


def error_metrics(out, run, name, window_s):
    """||e||^2 (5.7) of e_pm or e_ps: final-window bounds, t_conv, transient peaks."""
    found = _joint_series(run, name)
    joints = run.joint_indices()
    keys = ("sq_min", "sq_max", "t_conv", *(f"t_conv_{j}" for j in joints), "sq_peak_0_3", "sq_peak_0_5",
            *(f"rms_{j}" for j in joints))
    if found is None:
        out.update({f"{name}_{k}": NAN for k in keys})
        return
    t, e = found
    sq = m.squared_norm(*e)
    out[f"{name}_sq_min"], out[f"{name}_sq_max"] = m.bounds(t, sq, window_s)
    out[f"{name}_t_conv"] = m.convergence_time(t, sq, window_s)
    out[f"{name}_sq_peak_0_3"] = m.peak_in(t, sq, 0.0, 3.0)
    out[f"{name}_sq_peak_0_5"] = m.peak_in(t, sq, 0.0, 5.0)
    for j, ej in zip(joints, e):  # per joint, as §4.5 reports them
        out[f"{name}_t_conv_{j}"] = m.convergence_time(t, ej ** 2, window_s)
    final = m.final_mask(t, window_s)
    for j, ej in zip(joints, e):
        out[f"{name}_rms_{j}"] = m.rms(ej, final)


def range_metrics(out, run, window_s):
    for name in RANGE_SIGNALS:
        for j in run.joint_indices():
            found = run.series(f"{name}_{j}")
            lo = hi = NAN
            if found is not None:
                lo, hi = m.value_range(found[1], m.final_mask(found[0], window_s))
            out[f"{name}{j}_min"], out[f"{name}{j}_max"] = lo, hi


def peak_metrics(out, run):
    for name in ("tau_m", "tau_s"):
        for j in run.joint_indices():
            found = run.series(f"{name}_{j}")
            if found is None or not np.isfinite(found[1]).any():
                for key in ("peak", "peak_t", "peak_early", "peak_t_early"):
                    out[f"{name}{j}_{key}"] = NAN
                continue
            t, y = found
            k = int(np.nanargmax(np.abs(y)))
            out[f"{name}{j}_peak"], out[f"{name}{j}_peak_t"] = float(abs(y[k])), float(t[k])
            # The transient peak §4.5 describes: after the t = 0 gravity step, within the first 10 s.
            early = np.flatnonzero((t >= EARLY_PEAK_S[0]) & (t <= EARLY_PEAK_S[1]) & np.isfinite(y))
            k = early[int(np.argmax(np.abs(y[early])))] if early.size else None
            out[f"{name}{j}_peak_early"] = NAN if k is None else float(abs(y[k]))
            out[f"{name}{j}_peak_t_early"] = NAN if k is None else float(t[k])
    for k in (1, 2, 3):
        found = run.series(f"theta_ext_hat_{k}")
        out[f"theta_ext_hat{k}_final"] = float(found[1][-1]) if found is not None and found[1].size else NAN


def delay_metrics(out, summary):
    for d in ("fwd", "bwd"):
        block = (summary or {}).get(f"delay_{d}", {})
        for key in ("requested_mean_s", "requested_max_s", "effective_mean_s", "effective_max_s"):
            value = block.get(key)
            out[f"delay_{d}_{key[:-2]}"] = float(value) if isinstance(value, (int, float)) else NAN


def contact_metrics(out, run, q_contact):
    """Free motion / contact split at the first tick with q_s_j >= q_contact_j on any joint;
    force tracking tau_ext - tau_fb (what the operator feels); E_m + E_s, the energy both sides'
    actuators delivered to the arms (<= 0 for a passive two-port: its maximum shows a violation)."""
    found = _joint_series(run, "e_ps")
    qs = _joint_series(run, "q_s")
    joints = run.joint_indices()
    out.update({k: NAN for k in ("contact_t", "e_ps_rms_free", "e_ps_rms_contact",
                                 *(f"force_rms_{j}" for j in joints), "energy_final", "energy_max")})
    if found is None or qs is None:
        return
    t, e = found
    touching = np.zeros(t.shape, bool)
    for qj, contact_j in zip(qs[1], q_contact):  # q_contact per joint (the study's foam boundary)
        touching |= qj >= contact_j
    first = np.flatnonzero(touching)
    norm = np.sqrt(m.squared_norm(*e))
    if first.size:
        out["contact_t"] = float(t[first[0]])
        free = t < out["contact_t"]
        out["e_ps_rms_free"] = m.rms(norm, free)
        out["e_ps_rms_contact"] = m.rms(norm, ~free)
    else:
        out["e_ps_rms_free"] = m.rms(norm)
    for j in joints:
        ext = run.series(f"tau_ext_{j}")
        fb = run.series(f"tau_fb_{j}") if run.has(f"tau_fb_{j}") else run.series(f"tau_fb{j}")
        if ext is not None and fb is not None:
            out[f"force_rms_{j}"] = m.rms(ext[1] - fb[1])
    em, es = run.series("E_m"), run.series("E_s")
    if em is not None and es is not None:
        energy = em[1] + es[1]
        finite = energy[np.isfinite(energy)]
        if finite.size:
            out["energy_final"], out["energy_max"] = float(finite[-1]), float(finite.max())


def side_faults(summary):
    """[(t, "side: message")] of the safe stops of both sides, earliest first."""
    out = []
    for side in ("master", "slave"):
        fault = ((summary.get("safety") or {}).get(side) or {}).get("fault")
        if isinstance(fault, dict) and isinstance(fault.get("t"), (int, float)):
            out.append((float(fault["t"]), f"{side}: {fault.get('message', '')}"))
    return sorted(out)


def failure_time(text, t_end):
    """The time in a divergence / fault message ("... at t = 0.079 s ..."), else the run's end."""
    found = re.search(r"at t = ([0-9.eE+-]+) s", text or "")
    return float(found.group(1)) if found else t_end


def evaluate(setting, run_dir, code):
    """Metrics of one setting (code: teleop_sim's exit status, None when not available)."""
    out = {"status": _status(code, None), "exit_code": "" if code is None else code,
           "t_end_s": NAN, "failure": "" if setting.available else "not available in this build"}
    if code is None:
        return out
    summary = load_summary(run_dir)
    out["status"] = _status(code, summary)
    if summary is not None:
        out["t_end_s"] = float(summary.get("t_end_s", NAN))
        out["failure"] = summary.get("divergence") or ""
        if not out["failure"]:
            faults = side_faults(summary)
            out["failure"] = faults[0][1] if faults else (summary.get("fault") or "")
    out["t_fail_s"] = failure_time(out["failure"], out["t_end_s"]) if out["status"] != "ok" else NAN
    try:
        run = RunData(run_dir)
    except RunDataError as err:
        out["failure"] = out["failure"] or str(err)
        return out
    error_metrics(out, run, "e_pm", setting.window_s)
    error_metrics(out, run, "e_ps", setting.window_s)
    range_metrics(out, run, setting.window_s)
    peak_metrics(out, run)
    delay_metrics(out, summary)
    if setting.case == "contact":
        contact_metrics(out, run, CONTACT_Q)
    if setting.study == "rate":
        rate_metrics(out, run, setting.window_s)
        out["rate_hz"] = float(summary.get("rate_hz", NAN)) if summary else NAN  # the rate teleop_sim really ran
    if setting.study == "command_path":
        command_path_metrics(out, summary)
    return out
