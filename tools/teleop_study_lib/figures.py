"""Study figures: runs overlaid (one line per setting) per quantity; one figure per file, named
after its content. Telemetry is read with plot_run_lib's RunData, the style is plot_run's."""

import os

import numpy as np

from plot_run_lib import panels  # noqa: F401  (selects the Agg backend and the shared rcParams)
from plot_run_lib.panels import TIME_LABEL
from plot_run_lib.run_data import RunData, RunDataError

import matplotlib.pyplot as plt  # noqa: E402

from . import metrics as m
from .rate import rate_figure
from .studies import CONTACT_Q

DPI = 90


def load_runs(study_dir, settings, codes):
    runs = []
    for s in settings:
        if s.name not in codes:
            continue
        try:
            runs.append((s, RunData(os.path.join(study_dir, s.name))))
        except RunDataError:
            continue
    return runs


def column(name):
    return lambda run: run.series(name)


def sq_norm(name):
    def get(run):
        found = [run.series(f"{name}_{j}") for j in run.joint_indices()]  # the telemetry's joints
        return None if any(f is None for f in found) else (found[0][0], m.squared_norm(*(f[1] for f in found)))
    return get


def first_seconds(getter, seconds):
    """The getter's (t, y) restricted to t <= seconds (the transient the thesis's figures show)."""
    def get(run):
        found = getter(run)
        if found is None:
            return None
        keep = found[0] <= seconds
        return found[0][keep], found[1][keep]
    return get


def energy(run):
    a, b = run.series("E_m"), run.series("E_s")
    return None if a is None or b is None else (a[0], a[1] + b[1])


def overlay(runs, label_of, panels_spec, title, path, ncols=1):
    """panels_spec: [(panel title, y label, getter(run) -> (t, y) or None, yscale or None)]. Writes
    nothing and returns False when no panel has data."""
    drawn = []
    for spec in panels_spec:
        lines = [(label_of(s), spec[2](r)) for s, r in runs]
        lines = [(lab, d) for lab, d in lines if d is not None and np.isfinite(d[1]).any()]
        if lines:
            drawn.append((spec, lines))
    if not drawn:
        return False
    nrows = (len(drawn) + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(9.0 if ncols == 1 else 7.0 * ncols, 2.8 * nrows + 0.8), squeeze=False)
    height = 2.8 * nrows + 0.8
    fig.subplots_adjust(left=0.11 if ncols == 1 else 0.07, right=0.98, bottom=0.5 / height, top=1 - 0.75 / height,
                        hspace=0.6, wspace=0.22)  # fixed margins: a layout engine costs seconds per figure
    for ax in axes.flat[len(drawn):]:
        ax.set_visible(False)
    for ax, ((ptitle, ylabel, _, yscale), lines) in zip(axes.flat, drawn):
        for k, (lab, (t, y)) in enumerate(lines):
            if yscale == "log":
                y = np.where(y > 0, y, np.nan)
            ax.plot(t, y, label=lab, linewidth=0.9, color=f"C{k % 10}")
        if yscale:
            ax.set_yscale(yscale)
        ax.set_title(ptitle)
        ax.set_xlabel(TIME_LABEL)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7, loc=panels.quiet_corner(ax), framealpha=0.85)
    fig.suptitle(title, fontsize=12)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return True


ERR_PANELS = [(r"$\Vert e_{pm}\Vert^2 = e_{pm,1}^2 + e_{pm,2}^2$ (5.7), $e_{pm} = q_m - q_d$",
               r"$\Vert e_{pm}\Vert^2$ [rad$^2$]", sq_norm("e_pm"), "log"),
              (r"$\Vert e_{ps}\Vert^2 = e_{ps,1}^2 + e_{ps,2}^2$ (5.7), $e_{ps} = q_s - q_m(t - T_1)$",
               r"$\Vert e_{ps}\Vert^2$ [rad$^2$]", sq_norm("e_ps"), "log")]


def joint_panels(signals):
    out = []
    for name, tex, unit in signals:
        for j in (1, 2):
            out.append((f"{tex}, joint {j}", f"{tex} [{unit}]", column(f"{name}_{j}"), None))
    return out


def study_figures(study, study_dir, settings, codes, fig_dir):
    """Writes the study's figures into fig_dir; returns their paths."""
    os.makedirs(fig_dir, exist_ok=True)
    written = []
    runs = load_runs(study_dir, settings, codes)

    def emit(stem, selected, label_of, spec, title, ncols=1):
        path = os.path.join(fig_dir, f"{stem}.png")
        if selected and overlay(selected, label_of, spec, title, path, ncols):
            written.append(path)

    if study == "rate":  # metric against the rate, not an overlay in time
        path = os.path.join(fig_dir, "rate_drift_tracking.png")
        if rate_figure(study_dir, path):
            written.append(path)
    elif study == "ch4":
        emit("ch4_cases_tracking_errors", [r for r in runs if r[0].group == "cases"], lambda s: s.value, ERR_PANELS,
             "Chapter 4: Case 1 and Case 2, squared tracking errors")
        emit("ch4_printed_forms_e_ps", [r for r in runs if r[0].group == "printed"] +
             [r for r in runs if r[0].name == "case1_sine"], lambda s: s.value, ERR_PANELS[1:],
             "Case 1 with the printed forms of the thesis (digest C2-C8)")
    elif study == "ch5.1":
        names = {"gamma": r"$\Gamma_i$", "K": r"$K_{i1} = K_{i2}$", "Kd": r"$K_{\Delta i}$"}
        spec = []
        for title, ylabel, getter, scale in ERR_PANELS:  # whole run | first 10 s, side by side
            spec += [(title, ylabel, getter, scale), (f"{title}, first 10 s", ylabel, first_seconds(getter, 10.0), scale)]
        for group, tex in names.items():
            emit(f"ch5.1_{group}_sweep_tracking_errors", [r for r in runs if r[0].group == group],
                 lambda s, tex=tex: f"{tex} = {s.value}", spec, f"§5.1 sweep of {tex}: squared tracking errors", ncols=2)
    elif study == "ch5.2":
        emit("ch5.2_mismatch_tracking_errors", runs, lambda s: s.value, ERR_PANELS,
             "§5.2: true parameters against the 5 % mismatch")
    elif study == "ch5.3":
        emit("ch5.3_delay200_tracking_errors", runs, lambda s: s.value, ERR_PANELS +
             [("Effective forward delay (age of the q_m sample in use)", r"$T_{1,eff}$ [s]", column("delay_fwd_eff"), None)],
             "§5.3: maximum delay 200 s, per-sample and smooth delay processes")
    elif study == "ch6":
        groups = sorted({(s.case, s.delay) for s, _ in runs})
        spec = joint_panels([("e_ps", "$e_{ps}$", "rad"), ("q_m", "$q_m$", "rad"), ("q_s", "$q_s$", "rad"),
                             ("tau_m", r"$\tau_m$", "N m"), ("tau_s", r"$\tau_s$", "N m")])
        for case, delay in groups:
            emit(f"ch6_{case}_{delay}_controllers", [r for r in runs if (r[0].case, r[0].delay) == (case, delay)],
                 lambda s: s.value or s.controller, spec, f"Chapter 6, {case}, delay trace '{delay}': controllers overlaid", ncols=2)
    elif study == "command_path":  # per case: the variants overlaid
        for case in sorted({s.case for s, _ in runs}):
            emit(f"command_path_{case}_tracking_errors", [r for r in runs if r[0].case == case], lambda s: s.value,
                 ERR_PANELS, f"The command path, {case}: libfranka's rate bound and low pass, the boundary layer")
    elif study == "contact":
        spec = [(f"Slave position, joint 1 (foam from {CONTACT_Q[0]} rad)", "$q_{s,1}$ [rad]", column("q_s_1"), None),
                ("Environment torque, joint 1", r"$\tau_{ext,1}$ [N m]", column("tau_ext_1"), None),
                ("Torque the operator feels, joint 1", r"$\tau_{fb,1}$ [N m]", column("tau_fb_1"), None),
                (r"$\Vert e_{ps}\Vert^2$", r"$\Vert e_{ps}\Vert^2$ [rad$^2$]", sq_norm("e_ps"), "log"),
                ("Energy the actuators delivered, both sides (<= 0: passive)", "$E_m + E_s$ [J]", energy, None)]
        for ctrl in sorted({s.controller for s, _ in runs}):
            selected = [r for r in runs if r[0].controller == ctrl and not r[0].delay.endswith("_prior0")]
            emit(f"contact_{ctrl}_profile", selected, lambda s: s.delay, spec,
                 f"Contact profile, controller {ctrl}: free motion then the foam wall, several delays", ncols=1)
    return written
