"""The rate study (issue 9, "Higher rates"): what the control rate buys. Case 1 and the 200 s-delay
case at 1, 2, 4 and 10 kHz, telemetry at 100 Hz for all. Per run: the drift of the arm parameter
estimates over the final window, ||theta_hat(T) - theta_hat(T - window)||, their distance from the
true theta at the end, ||theta_hat(T) - theta||, for the master (theta_m_hat) and the slave
(theta_s_hat), and the tracking error RMS ||e_ps|| over the final window. The true theta is the
estimate at t = 0: both cases start from it (theta_hat0: null, digest 8). The drift comes from the
sgn(delta) term of the adaptive law (3.12): its chattering amplitude shrinks with the step."""

import csv
import math
import os

import numpy as np

from . import metrics as m

RATES_HZ = (1000, 2000, 4000, 10000)
TELEMETRY_HZ = 100  # the same rows at every rate
SIDES = ("m", "s")
NAN = math.nan
METRICS = [f"theta_{s}_{k}" for s in SIDES for k in ("drift", "error", "drift_rel")] + ["e_ps_rms_norm"]


def _theta(run, side):
    """(t, rows x P) of theta_<side>_hat_1..P, or None."""
    cols = []
    k = 1
    while run.has(f"theta_{side}_hat_{k}"):
        cols.append(run.series(f"theta_{side}_hat_{k}"))
        k += 1
    if not cols:
        return None
    return cols[0][0], np.column_stack([c[1] for c in cols])


def rate_metrics(out, run, window_s):
    """Adds the METRICS of one run to `out` (nan when a column is absent)."""
    out.update({k: NAN for k in METRICS})
    for side in SIDES:
        found = _theta(run, side)
        if found is None:
            continue
        t, th = found
        finite = np.isfinite(th).all(axis=1)
        if not finite.any():
            continue
        t, th = t[finite], th[finite]
        end = th[-1]
        k0 = int(np.searchsorted(t, t[-1] - window_s))
        true = th[0]  # theta_hat0: null starts the estimate at the true theta
        out[f"theta_{side}_drift"] = float(np.linalg.norm(end - th[k0]))
        out[f"theta_{side}_error"] = float(np.linalg.norm(end - true))
        norm_true = float(np.linalg.norm(true))
        out[f"theta_{side}_drift_rel"] = out[f"theta_{side}_drift"] / norm_true if norm_true > 0 else NAN
    e = [run.series(f"e_ps_{j}") for j in run.joint_indices()]  # the telemetry's joints
    if all(ej is not None for ej in e):
        out["e_ps_rms_norm"] = m.rms(np.sqrt(m.squared_norm(*(ej[1] for ej in e))), m.final_mask(e[0][0], window_s))


def rate_figure(study_dir, path):
    """Drift, distance from the true theta and e_ps RMS against the rate (log axes), one line per
    case; read from metrics.csv. Returns True if written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = []
    with open(os.path.join(study_dir, "metrics.csv"), newline="", encoding="utf-8") as handle:
        rows = [r for r in csv.DictReader(handle) if r.get("status") == "ok"]
    if not rows:
        return False
    panels = [("theta_m_drift", r"$\Vert\hat\theta_m(T) - \hat\theta_m(T - w)\Vert$", "master estimate drift, final window"),
              ("theta_s_drift", r"$\Vert\hat\theta_s(T) - \hat\theta_s(T - w)\Vert$", "slave estimate drift, final window"),
              ("theta_m_error", r"$\Vert\hat\theta_m(T) - \theta\Vert$", "master estimate against the true theta"),
              ("e_ps_rms_norm", r"RMS $\Vert e_{ps}\Vert$ [rad]", "tracking, final window")]
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for ax, (key, ylabel, title) in zip(axes.flat, panels):
        for case in sorted({r["case"] for r in rows}):
            pts = sorted((float(r["rate_hz"]), float(r[key])) for r in rows if r["case"] == case and r[key] not in ("", "nan"))
            pts = [(x, y) for x, y in pts if math.isfinite(y) and y > 0]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=case)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xticks(RATES_HZ)
        ax.set_xticklabels([f"{r / 1000:g} kHz" for r in RATES_HZ])
        ax.set_title(title, fontsize=10)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("What the control rate buys: estimate drift and tracking against the rate")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True
