"""Declarative panels (traces of telemetry columns or a custom drawing) laid out in rows and saved
as one figure; panels without data are dropped so absent columns never leave empty axes."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

matplotlib.rcParams.update({
    "agg.path.chunksize": 20000,  # long traces (600 s x 100 Hz) render without Agg overflow
    "path.simplify": True,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
})

TIME_LABEL = "t [s]  (since experiment start)"


def moving_mean(t, y, seconds):
    """Centred moving mean of y over about `seconds` (sample count from the median step); NaNs ignored."""
    if y.size < 3:
        return y
    step = float(np.nanmedian(np.diff(t)))
    width = int(round(seconds / step)) if step > 0 else 1
    if width < 2:
        return y
    finite = np.isfinite(y)
    sums = np.convolve(np.where(finite, y, 0.0), np.ones(width), mode="same")
    counts = np.convolve(finite.astype(float), np.ones(width), mode="same")
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(counts > 0, sums / counts, np.nan)


CORNERS = {  # legend location -> region of the axes (x0, x1, y0, y1) it would cover, axes units
    "upper right": (0.55, 1.0, 0.6, 1.0), "upper left": (0.0, 0.45, 0.6, 1.0),
    "lower right": (0.55, 1.0, 0.0, 0.4), "lower left": (0.0, 0.45, 0.0, 0.4),
}


def quiet_corner(ax, max_points=2000):
    """The corner holding the fewest (decimated) line and patch vertices: loc="best" is costly on
    long traces, and constrained layout evaluates it several times."""
    ax.autoscale_view()
    display_to_axes = ax.transAxes.inverted()
    clouds = []
    for line in ax.get_lines():
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        xy = xy[:: max(1, len(xy) // max_points)]
        clouds.append((line.get_transform() + display_to_axes).transform(xy))
    for patch in ax.patches:
        xy = patch.get_path().vertices
        xy = xy[:: max(1, len(xy) // max_points)]
        clouds.append((patch.get_transform() + display_to_axes).transform(xy))
    if not clouds:
        return "upper right"
    points = np.concatenate(clouds)
    points = points[np.isfinite(points).all(axis=1)]

    def crowd(region):
        x0, x1, y0, y1 = region
        inside = (points[:, 0] >= x0) & (points[:, 0] <= x1) & (points[:, 1] >= y0) & (points[:, 1] <= y1)
        return int(np.count_nonzero(inside))

    return min(CORNERS, key=lambda loc: crowd(CORNERS[loc]))


class Trace:
    """One line: telemetry column `column`; label is a string or f(t, y) -> string; with
    smooth=seconds the line is the column's moving mean (for chattering signals)."""

    def __init__(self, column, label, smooth=None, **style):
        self.column = column
        self.label = label
        self.smooth = smooth
        self.style = {"linewidth": 1.0, **style}

    def data(self, run, window=None):
        found = run.series(self.column)
        if found is None:
            return None
        t, y = found
        if window is not None:
            keep = (t >= window[0]) & (t <= window[1])
            t, y = t[keep], y[keep]
        if not np.isfinite(y).any():
            return None
        if self.smooth:
            y = moving_mean(t, y, self.smooth)
        return t, y


class Panel:
    """Axes with a title and labelled axes, showing traces (or drawn by `draw(ax)` when given,
    in which case `available()` tells whether there is anything to draw)."""

    def __init__(self, title, ylabel, traces=(), xlabel=TIME_LABEL, window=None, hlines=(),
                 draw=None, available=None, yscale=None, legend_loc=None):
        self.title = title
        self.ylabel = ylabel
        self.xlabel = xlabel
        self.traces = list(traces)
        self.window = window
        self.hlines = list(hlines)  # (y, label, style) reference lines, e.g. true parameter values
        self.custom_draw = draw
        self.custom_available = available
        self.yscale = yscale
        self.legend_loc = legend_loc  # inside the axes at this location; None: automatic

    def is_available(self, run):
        if self.custom_draw is not None:
            return bool(self.custom_available())
        # Query every trace (not any(), which stops early) so each absent column gets recorded.
        found = [trace.data(run, self.window) is not None for trace in self.traces]
        return any(found)

    def draw(self, ax, run, legend_outside=True):
        if self.custom_draw is not None:
            self.custom_draw(ax)
        else:
            for trace in self.traces:
                found = trace.data(run, self.window)
                if found is None:
                    continue
                t, y = found
                label = trace.label(t, y) if callable(trace.label) else trace.label
                ax.plot(t, y, label=label, **trace.style)
            for y, label, style in self.hlines:
                ax.axhline(y, label=label, **{"linestyle": "--", "linewidth": 1.2, "color": "k", **style})
            if self.window is not None:
                ax.set_xlim(*self.window)
        if self.yscale:
            ax.set_yscale(self.yscale)
        ax.set_title(self.title)
        ax.set_xlabel(self.xlabel)
        ax.set_ylabel(self.ylabel)
        handles, _ = ax.get_legend_handles_labels()
        if handles and self.legend_loc:
            ax.legend(loc=self.legend_loc, fontsize=8, framealpha=0.85)
        elif handles and legend_outside:
            # Right of the axes: never hides data (used when the panel has its row to itself).
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, framealpha=0.9,
                      markerscale=6)
        elif handles:
            ax.legend(loc=quiet_corner(ax), fontsize=8, framealpha=0.85, markerscale=3)


def render_figure(run, rows, title, path, row_height=3.0, width=14.0):
    """Draws the available panels of `rows` (a list of lists of Panel) into one figure saved at
    `path`. Returns False (writing nothing) when no panel has data."""
    rows = [[panel for panel in row if panel.is_available(run)] for row in rows]
    rows = [row for row in rows if row]
    if not rows:
        return False
    columns = 1
    for row in rows:
        columns = columns * len(row) // math.gcd(columns, len(row))
    fig = plt.figure(figsize=(width, row_height * len(rows) + 0.8), layout="constrained")
    grid = fig.add_gridspec(len(rows), columns)
    for r, row in enumerate(rows):
        span = columns // len(row)
        for c, panel in enumerate(row):
            panel.draw(fig.add_subplot(grid[r, c * span:(c + 1) * span]), run, legend_outside=len(row) == 1)
    fig.suptitle(title, fontsize=13)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return True
