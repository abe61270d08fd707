"""The studies: the settings of each (chapter 4 cases, the §5.1 sweeps with the thesis's values
(digest §8), the §5.2 mismatch, the §5.3 200 s delay, the chapter-6 controllers on recorded delay
traces, the contact profile, the control rate, a torque arm's command path). Full durations
reproduce the thesis; --quick shortens every run."""

from .command_path import VARIANTS as COMMAND_PATH_VARIANTS
from .rate import RATES_HZ, TELEMETRY_HZ
from .settings import Setting

CASE1 = "config/case1_sine.yaml"
CASE2 = "config/case2_square.yaml"
MISMATCH = "config/mismatch_5pct.yaml"
DELAY200 = "config/delay200.yaml"

CONTROLLERS = ("arc", "wave", "hashemzadeh", "tdpa")  # controller.type (issue 7)
VARIANTS = CONTROLLERS + ("wave@linear",)  # wave variables on the linear plants J qddot + B qdot = tau (6.8), (6.9)
STUDIES = ("ch4", "ch5.1", "ch5.2", "ch5.3", "ch6", "contact", "rate", "command_path")

# (full duration, full final window) per study; K_hat needs ~300 s to reach 100 (digest §7).
FULL = {"ch4": (300.0, 20.0), "printed": (60.0, 20.0), "ch5.1": (120.0, 20.0), "ch5.2": (300.0, 20.0),
        "ch5.3": (600.0, 100.0), "ch6": (120.0, 20.0), "contact": (60.0, 20.0), "rate": (120.0, 20.0),
        "rate200": (600.0, 100.0), "command_path": (60.0, 20.0), "command_path200": (600.0, 100.0)}
QUICK = {"ch4": 6.0, "printed": 3.0, "ch5.1": 6.0, "ch5.2": 6.0, "ch5.3": 10.0, "ch6": 6.0, "contact": 6.0,
         "rate": 4.0, "rate200": 4.0, "command_path": 3.0, "command_path200": 4.0}

GAMMA_SWEEP = (0.5, 2.0, 200.0)                 # §5.1.1 (5.4)
K_SWEEP = (0.02, 0.1, 0.2, 0.5, 2.0)            # §5.1.2 (5.10)
KD_SWEEP = (0.2, 5.0, 10.0, 50.0)               # §5.1.3 (5.13)

CH6_CASES = {  # §6.1: Case 1 step operator torque, Case 2 sinusoid (the foam environment for all)
    "case1_step": (CASE1, ["human.kind=step", "human.amplitude=[1.0, 1.0]", "human.step_time_s=[1.0, 1.0]"]),
    "case2_sine": (CASE1, []),
}
CH6_TRACES = ("uniform", "smooth")  # per-sample uniform [0, 2] s and a smooth T(t) in [0, 2] s

# Contact profile: a 1 / 0.5 N m push at 1 s from rest (free motion), the foam boundary at q_s =
# 0.005 / 0.003 rad; the equilibrium (tau_hum - C)/K = 0.012 / 0.007 rad lies inside it. The estimate
# starts from Case 1's theta_ext_hat(0) = [2, 50, 0] (4.4); CONTACT_PRIOR0 starts it from 0 instead.
CONTACT_Q = (0.005, 0.003)  # rad
CONTACT_SETS = ["environment.contact.enabled=true", f"environment.contact.q_contact=[{CONTACT_Q[0]}, {CONTACT_Q[1]}]",
                "human.kind=step", "human.amplitude=[1.0, 0.5]", "human.step_time_s=[1.0, 1.0]"]
CONTACT_PRIOR0 = ["estimator.theta0=[0.0, 0.0, 0.0]"]
CONTACT_DELAYS = {  # label -> channel overrides (both directions)
    "const_0s": {"process": "constant", "value_s": "0.0"},
    "const_0.1s": {"process": "constant", "value_s": "0.1"},
    "const_0.5s": {"process": "constant", "value_s": "0.5"},
    "const_1s": {"process": "constant", "value_s": "1.0"},
    "uniform_0-2s": {"process": "uniform", "min_s": "0.0", "max_s": "2.0"},
    "smooth_0-1s": {"process": "smooth", "min_s": "0.0", "max_s": "1.0", "max_rate": "0.5"},
}

PRINTED = {  # digest C2-C5, C8: each printed form of the thesis as a Case 1 setting (C6: the observer)
    "printed_adaptive_law_C3": ["master.adaptive_law=printed", "slave.adaptive_law=printed"],
    "printed_estimator_sign_C4": ["estimator.sign=printed"],
    "printed_bounds_C5": ["estimator.min=[-10, -10, -10]", "estimator.max=[10, 10, 10]",
                          "estimator.theta0=[2.0, 10.0, 0.0]"],
    "printed_Zr_C8": ["slave.Z_r=20"],
    "printed_coriolis_C2": ["arm.coriolis=printed"],
    "observer_source_C6": ["estimator.source=observer"],  # a resolution, not a printed form: no tau_ext sensor
}


def channel_sets(overrides):
    return [f"channel.{d}.{k}={v}" for d in ("forward", "backward") for k, v in overrides.items()]


class Durations:
    """Run lengths: the study's full values, --quick's, or one --duration S for all."""

    def __init__(self, quick=False, duration=None):
        self.quick = quick
        self.duration = duration

    def of(self, kind):
        full, window = FULL[kind]
        if self.duration is not None:
            d = self.duration
        elif self.quick:
            d = QUICK[kind]
        else:
            return full, window
        return d, min(window, d / 3.0)


def ch4(dur):
    d, w = dur.of("ch4")
    out = [Setting("ch4", "case1_sine", CASE1, d, w, group="cases", value="Case 1 (sine)", case="case1",
                   thesis_key="ch4/case1"),
           Setting("ch4", "case2_square", CASE2, d, w, group="cases", value="Case 2 (square)", case="case2",
                   thesis_key="ch4/case2")]
    d, w = dur.of("printed")
    for name, sets in PRINTED.items():
        out.append(Setting("ch4", name, CASE1, d, w, sets=list(sets), group="printed", value=name, case="case1",
                           thesis_key=f"printed/{name}"))
    return out


def ch5_1(dur):
    d, w = dur.of("ch5.1")
    out = []
    for g in GAMMA_SWEEP:  # (5.4); K = 1, K_Delta = 5 (5.5), (5.6)
        out.append(Setting("ch5.1", f"gamma_{g:g}", CASE1, d, w, group="gamma", value=f"{g:g}", case="case1",
                           sets=[f"master.gamma=[{g}, {g}, {g}, {g}, {g}]", f"slave.gamma=[{g}, {g}, {g}, {g}, {g}]"],
                           thesis_key=f"ch5.1/gamma_{g:g}"))
    for k in K_SWEEP:  # (5.10); Gamma_m = Gamma_s = 40, K_Delta = 5 (5.11)
        sets = [f"{side}.{key}=[{k}, {k}]" for side in ("master", "slave") for key in ("K1", "K2")]
        sets += ["slave.gamma=[40, 40, 40, 40, 40]"]
        out.append(Setting("ch5.1", f"K_{k:g}", CASE1, d, w, group="K", value=f"{k:g}", case="case1", sets=sets,
                           thesis_key=f"ch5.1/K_{k:g}"))
    for kd in KD_SWEEP:  # (5.13); K = 1 (5.14); Gamma not stated: 4.4's 40 / 60
        sets = [f"{side}.Kd=[{kd}, {kd}]" for side in ("master", "slave")]
        out.append(Setting("ch5.1", f"Kd_{kd:g}", CASE1, d, w, group="Kd", value=f"{kd:g}", case="case1", sets=sets,
                           thesis_key=f"ch5.1/Kd_{kd:g}"))
    return out


def ch5_2(dur):
    d, w = dur.of("ch5.2")
    return [Setting("ch5.2", "true_theta", CASE1, d, w, group="mismatch", value="true theta (4.3)", case="case1"),
            Setting("ch5.2", "mismatch_5pct", MISMATCH, d, w, group="mismatch", value="theta' 5 % low (5.2)",
                    case="case1", thesis_key="ch5.2/mismatch")]


def ch5_3(dur):
    d, w = dur.of("ch5.3")
    uniform = {"process": "uniform", "min_s": "0.0", "max_s": "200.0"}
    return [
        Setting("ch5.3", "uniform_2s", CASE1, d, w, group="delay", value="per-sample uniform [0, 2] s", case="case1",
                delay="uniform_2"),
        Setting("ch5.3", "uniform_200s", DELAY200, d, w, sets=channel_sets(uniform), group="delay",
                value="per-sample uniform [0, 200] s", case="case1", delay="uniform_200",
                thesis_key="ch5.3/delay200"),
        Setting("ch5.3", "smooth_200s", DELAY200, d, w, group="delay", value="smooth T(t) in [0, 200] s, rate <= 0.5",
                case="case1", delay="smooth_200", thesis_key="ch5.3/delay200"),
    ]


def ch6(dur, trace_paths):
    """trace_paths: {trace label: (forward csv, backward csv)} recorded once for the study."""
    d, w = dur.of("ch6")
    out = []
    for case, (config, case_sets) in CH6_CASES.items():
        for trace in CH6_TRACES:
            fwd, bwd = trace_paths[trace]
            sets = list(case_sets) + [
                "channel.forward.process=trace", f"channel.forward.trace_path={fwd}",
                "channel.backward.process=trace", f"channel.backward.trace_path={bwd}"]
            for ctrl in CONTROLLERS:  # the same two-link plant for every controller
                out.append(Setting("ch6", f"{case}_{trace}_{ctrl}", config, d, w, sets=list(sets), group=case,
                                   value=ctrl, controller=ctrl, case=case, delay=trace))
            # §6.1 as the thesis ran it: wave variables on the linear plants (6.9)
            out.append(Setting("ch6", f"{case}_{trace}_wave_linear", config, d, w, sets=list(sets), group=case,
                               value="wave, linear plants (6.9)", controller="wave", arm_model="linear", case=case,
                               delay=trace, thesis_key=f"ch6/{case}_wave"))
    return out


def contact(dur):
    d, w = dur.of("contact")
    out = []
    for ctrl in CONTROLLERS:
        for label, overrides in CONTACT_DELAYS.items():
            out.append(Setting("contact", f"{ctrl}_{label}", CASE1, d, w,
                               sets=CONTACT_SETS + channel_sets(overrides), group=ctrl, value=label,
                               controller=ctrl, case="contact", delay=label))
    # Nothing learnt yet: the master feels no environment until the estimate arrives (a runaway risk).
    out.append(Setting("contact", "arc_prior0_const_0.5s", CASE1, d, w,
                       sets=CONTACT_SETS + CONTACT_PRIOR0 + channel_sets(CONTACT_DELAYS["const_0.5s"]), group="arc",
                       value="const_0.5s, theta_ext_hat(0) = 0", controller="arc", case="contact",
                       delay="const_0.5s_prior0"))
    return out


def rate(dur):
    """Case 1 and the 200 s-delay case (smooth T(t), config/delay200.yaml) at every rate of RATES_HZ."""
    out = []
    for case, config, kind, delay in (("case1", CASE1, "rate", "uniform_2"), ("delay200", DELAY200, "rate200", "smooth_200")):
        d, w = dur.of(kind)
        for hz in RATES_HZ:
            out.append(Setting("rate", f"{case}_{hz}hz", config, d, w, group=case, value=f"{hz / 1000:g} kHz",
                               case=case, delay=delay,
                               sets=[f"run.rate_hz={hz}", f"run.telemetry_rate_hz={TELEMETRY_HZ}"]))
    return out


def command_path(dur):
    """Case 1, Case 2 and the 200 s smooth delay with every command-path variant (command_path.py):
    the thesis's sgn laws as printed, under libfranka's rate bound and low pass, and with the boundary layer."""
    out = []
    for case, config, kind in (("case1", CASE1, "command_path"), ("case2", CASE2, "command_path"),
                               ("delay200", DELAY200, "command_path200")):
        d, w = dur.of(kind)
        for name, label, sets in COMMAND_PATH_VARIANTS:
            out.append(Setting("command_path", f"{case}_{name}", config, d, w, sets=list(sets), group=case,
                               value=label, case=case))
    return out
