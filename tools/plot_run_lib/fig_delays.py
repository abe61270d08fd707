"""delays: requested per-sample and effective delays of both directions (2.8), and the channel
shaper's release error (release - due) from shaper/delays.csv."""

import numpy as np

from .panels import Panel, Trace

US_PER_S = 1e6
SCATTER_LIMIT = 20000  # above this many samples the time plot shows per-bin median and max
TIME_BINS = 400
HIST_BINS = 100
DIRECTION_NAMES = {"fwd": "forward (master → slave)", "bwd": "backward (slave → master)"}


def _release_errors(shaper):
    """{direction: (due [s], release - due [us])} for the rows with finite due and release."""
    due = shaper["due"]
    error_us = (shaper["release"] - due) * US_PER_S
    finite = np.isfinite(due) & np.isfinite(error_us)
    result = {}
    for direction in sorted(set(shaper["direction"].tolist()), key=lambda d: (d != "fwd", d)):
        keep = finite & (shaper["direction"] == direction)
        if keep.any():
            result[direction] = (due[keep], error_us[keep])
    return result


def _binned(x, y, bins):
    """Bin centres, median and max of y over `bins` equal bins of x (empty bins dropped)."""
    edges = np.linspace(x.min(), x.max(), bins + 1)
    index = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
    order = np.argsort(index, kind="stable")
    groups = np.split(y[order], np.flatnonzero(np.diff(index[order])) + 1)
    used = np.unique(index)
    centres = 0.5 * (edges[used] + edges[used + 1])
    return centres, np.array([np.median(g) for g in groups]), np.array([g.max() for g in groups])


def _draw_release_vs_time(errors):
    def draw(ax):
        for k, (direction, (due, err)) in enumerate(errors.items()):
            color = f"C{k}"
            if due.size <= SCATTER_LIMIT:
                ax.plot(due, err, ".", markersize=2, color=color, label=direction)
            else:
                centres, median, worst = _binned(due, err, TIME_BINS)
                ax.plot(centres, median, color=color, linewidth=1.4, label=f"{direction}: bin median")
                ax.plot(centres, worst, color=color, linewidth=0.8, alpha=0.6, linestyle="--",
                        label=f"{direction}: bin max")
        ax.axhline(0.0, color="k", linewidth=0.8)
    return draw


def _draw_release_histogram(errors):
    def draw(ax):
        everything = np.concatenate([err for _, err in errors.values()])
        low = min(0.0, float(everything.min()))
        high = float(np.percentile(everything, 99.9))
        if high <= low:
            high = low + 1.0
        for k, (direction, (_, err)) in enumerate(errors.items()):
            beyond = int(np.count_nonzero(err > high))
            label = (f"{direction}: median {np.median(err):.0f}, p99 {np.percentile(err, 99):.0f}, "
                     f"max {err.max():.0f} µs (n={err.size})")
            if beyond:
                label += f", {beyond} beyond axis"
            ax.hist(err, bins=HIST_BINS, range=(low, high), histtype="step", linewidth=1.4,
                    color=f"C{k}", label=label)
        ax.set_xlim(low, high)
        ax.set_ylim(0.7, ax.get_ylim()[1] * 30.0)  # headroom (log scale) for the legend above the peak
    return draw


def delay_rows(shaper):
    rows = []
    for direction, symbol in (("fwd", "T_1"), ("bwd", "T_2")):
        rows.append([Panel(
            f"Delay, {DIRECTION_NAMES[direction]}", f"${symbol}$ [s]",
            # Effective >= requested (the sample in use ages after arrival): dots drawn on top.
            [Trace(f"delay_{direction}_eff", "effective delay (age of the sample in use)",
                   color="C3", linewidth=0.9, alpha=0.8),
             Trace(f"delay_{direction}_sample", "requested delay of the sample in use",
                   color="C0", linestyle="none", marker=".", markersize=1.5, alpha=0.7, zorder=3)])])
    if shaper is not None:
        errors = _release_errors(shaper)
        rows.append([
            Panel("Shaper release error vs due time", "release − due [µs]",
                  xlabel="due time [s]  (since experiment start)",
                  draw=_draw_release_vs_time(errors), available=lambda: bool(errors)),
            Panel("Shaper release error distribution", "samples", xlabel="release − due [µs]",
                  draw=_draw_release_histogram(errors), available=lambda: bool(errors), yscale="log",
                  legend_loc="upper right"),
        ])
    return rows
