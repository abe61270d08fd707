"""The command-path study: what a torque-controlled arm's command path does to the thesis's
controllers. libfranka bounds each torque command's change to kMaxTorqueRate = 1000 N m/s (1 N m a
1 ms tick, franka::limitRate) and low-passes it at 100 Hz (franka::lowpassFilter); the safety
layer does the same on request (safety.<side>.limit_rate, tau_rate_max, tau_cutoff_hz:
common/include/teleop/control/torque_limiter.hpp). The sgn terms of (3.12) and (3.28) step the
command by 10-40 N m a tick; the boundary layer sat(delta / phi) (digest 10) is the mitigation.

Per run, from summary.json's safety.<side> (side m: the master, s: the slave): the largest command
change seen, max over the joints of tau_rate_seen_max (N m/s, of the commands as written), and the
share of ticks whose change exceeded tau_rate_max, max over the joints of rate_over_ticks / steps
(in %; with limit_rate these are the ticks the bound moved)."""

import math

SIDES = {"m": "master", "s": "slave"}
NAN = math.nan

LIMIT_RATE = ["safety.master.limit_rate=true", "safety.slave.limit_rate=true"]    # at tau_rate_max, 1000 N m/s
CUTOFF_100HZ = ["safety.master.tau_cutoff_hz=100", "safety.slave.tau_cutoff_hz=100"]  # libfranka's default
BOUNDARY_LAYER = ["master.boundary_layer=0.05", "slave.boundary_layer=0.05"]      # sat(delta / 0.05), digest 10
VARIANTS = (  # (name, label in the table, --set items)
    ("as_printed", "sgn, no bound (as printed)", []),
    ("limit_rate", "sgn, limit_rate 1000 N m/s", LIMIT_RATE),
    ("cutoff_100hz", "sgn, low pass 100 Hz", CUTOFF_100HZ),
    ("libfranka", "sgn, limit_rate + low pass (libfranka's defaults)", LIMIT_RATE + CUTOFF_100HZ),
    ("bl_0.05", "sat(delta / 0.05), no bound", BOUNDARY_LAYER),
    ("bl_0.05_libfranka", "sat(delta / 0.05), limit_rate + low pass", BOUNDARY_LAYER + LIMIT_RATE + CUTOFF_100HZ),
)
METRICS = [f"{k}_{s}" for s in SIDES for k in ("tau_rate_peak", "rate_over_pct", "tau_rate_max")]


def _max_of(values):
    """The largest of a list of numbers; nan when it is not one or holds none."""
    if not isinstance(values, list) or not values:
        return NAN
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return NAN
    return float(max(values))


def command_path_metrics(out, summary):
    """Adds METRICS from one run's summary.json (a dict, or None: all nan)."""
    out.update({k: NAN for k in METRICS})
    steps = (summary or {}).get("steps")
    for s, side in SIDES.items():
        block = ((summary or {}).get("safety") or {}).get(side)
        if not isinstance(block, dict):
            continue
        out[f"tau_rate_peak_{s}"] = _max_of(block.get("tau_rate_seen_max"))
        out[f"tau_rate_max_{s}"] = _max_of(block.get("tau_rate_max"))
        over = _max_of(block.get("rate_over_ticks"))
        if isinstance(steps, int) and steps > 0 and math.isfinite(over):
            out[f"rate_over_pct_{s}"] = 100.0 * over / steps
