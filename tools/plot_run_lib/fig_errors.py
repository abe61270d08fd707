"""tracking_errors: e_pm = q_m - q_d (3.2) and e_ps = q_s - q_m(t - T1) (3.21) per joint, over the whole
run and zoomed on its final part (with the RMS there)."""

import numpy as np

from .panels import Panel, Trace

JOINTS = (1, 2)  # when the telemetry names no joint (run_data.joint_indices)


def final_window(t_start, t_end, window_s=None):
    """The run's final window (run.window_s of its config, as the summary uses) when given and
    inside the run; otherwise the last 10 % of the run, but at least min(5 s, half the run)."""
    duration = max(t_end - t_start, 0.0)
    try:
        window_s = float(window_s) if window_s is not None else None
    except (TypeError, ValueError):
        window_s = None
    if window_s is not None and 0.0 < window_s <= duration:
        return t_end - window_s, t_end
    length = max(0.1 * duration, min(5.0, 0.5 * duration))
    return t_end - length, t_end


def _with_rms(name):
    def label(_t, y):
        finite = y[np.isfinite(y)]
        rms = float(np.sqrt(np.mean(finite ** 2))) if finite.size else float("nan")
        return f"{name}, RMS {rms:.2e} rad"
    return label


def error_rows(t_start, t_end, window_s=None, joints=JOINTS):
    window = final_window(t_start, t_end, window_s)
    rows = []
    for j in joints:
        full = Panel(
            f"Joint {j} tracking errors, whole run", "error [rad]",
            [Trace(f"e_pm_{j}", r"$e_{pm} = q_m - q_d$", color="C0"),
             Trace(f"e_ps_{j}", r"$e_{ps} = q_s - q_m(t-T_1)$", color="C3", alpha=0.85)])
        zoom = Panel(
            f"Joint {j} tracking errors, final {window[1] - window[0]:.3g} s", "error [rad]",
            [Trace(f"e_pm_{j}", _with_rms(r"$e_{pm}$"), color="C0"),
             Trace(f"e_ps_{j}", _with_rms(r"$e_{ps}$"), color="C3", alpha=0.85)],
            window=window)
        rows.append([full, zoom])
    return rows
