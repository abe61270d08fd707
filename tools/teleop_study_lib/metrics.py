"""Metric functions of the studies, pure numpy on (t, y) arrays (no files): ||e||^2 (5.7), its
bounds over the final window, the convergence time, RMS values and the contact metrics.

Convergence time (the thesis never defines its "converges time"; this is ours):
  t_conv = the earliest time after which ||e||^2 stays at or below CONV_FACTOR times the upper
  bound of ||e||^2 over the final window, to the end of the run; i.e. the end of the last
  excursion above twice the final band. It is scale-free (a run that settles to 1e-11 and one
  that settles to 1e-3 are judged against their own final band) and never later than the start
  of the final window."""

import math

import numpy as np

CONV_FACTOR = 2.0


def squared_norm(*joints):
    """||e||^2 = e_joint1^2 + ... + e_jointn^2 (5.7), one array per joint."""
    return sum(np.asarray(e, float) ** 2 for e in joints)


def final_mask(t, window_s):
    """True on the samples of the last window_s seconds of t (t_end - window_s <= t)."""
    t = np.asarray(t, float)
    if t.size == 0:
        return np.zeros(0, bool)
    return t >= t[-1] - window_s - 1e-12


def bounds(t, y, window_s):
    """(min, max) of the finite y over the final window; (nan, nan) when there is none."""
    y = np.asarray(y, float)[final_mask(t, window_s)]
    y = y[np.isfinite(y)]
    if y.size == 0:
        return math.nan, math.nan
    return float(y.min()), float(y.max())


def time_to_stay_below(t, y, level):
    """The earliest t_c with y <= level for every sample at or after t_c (t[0] when always);
    nan when the last sample is above level or is not finite."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    if t.size == 0:
        return math.nan
    above = ~(y <= level)  # nan counts as above
    if above[-1]:
        return math.nan
    idx = np.flatnonzero(above)
    return float(t[0]) if idx.size == 0 else float(t[idx[-1] + 1])


def convergence_time(t, y, window_s, factor=CONV_FACTOR):
    """t_conv of the module docstring: time to stay within factor x the final window's maximum."""
    _, upper = bounds(t, y, window_s)
    if not math.isfinite(upper):
        return math.nan
    return time_to_stay_below(t, y, factor * upper)


def rms(y, mask=None):
    """Root mean square of the finite y (within mask); nan when empty."""
    y = np.asarray(y, float)
    if mask is not None:
        y = y[mask]
    y = y[np.isfinite(y)]
    return float(np.sqrt(np.mean(y ** 2))) if y.size else math.nan


def peak_in(t, y, t0, t1):
    """max of the finite y with t0 <= t <= t1; nan when empty."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    keep = (t >= t0) & (t <= t1) & np.isfinite(y)
    return float(y[keep].max()) if keep.any() else math.nan


def value_range(y, mask=None):
    """(min, max) of the finite y (within mask)."""
    y = np.asarray(y, float)
    if mask is not None:
        y = y[mask]
    y = y[np.isfinite(y)]
    return (float(y.min()), float(y.max())) if y.size else (math.nan, math.nan)


def first_time_above(t, y, level):
    """First t with |y| > level or y not finite; nan when never."""
    t = np.asarray(t, float)
    y = np.asarray(y, float)
    bad = ~(np.abs(y) <= level)
    idx = np.flatnonzero(bad)
    return float(t[idx[0]]) if idx.size else math.nan
