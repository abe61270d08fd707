"""estimates: environment parameters theta_ext_hat = [B, K, C] (2.7, 3.38-3.44) at the slave and as
received at the master, with the true values dashed; arm parameter estimates theta_m_hat (3.17),
theta_s_hat."""

from .panels import Panel, Trace

THETA_EXT = (("B", "damping B", "N m s/rad"), ("K", "stiffness K", "N m/rad"), ("C", "offset C", "N m"))
ARM_PARAMETERS = 5
ARM_UNITS = r"[kg m$^2$] ($\theta_{1..3}$), [kg m] ($\theta_{4,5}$)"


def estimate_rows(theta_ext_true):
    environment = []
    for k, (symbol, name, unit) in enumerate(THETA_EXT, start=1):
        hlines = []
        if theta_ext_true is not None:
            hlines.append((theta_ext_true[k - 1], f"true {symbol} = {theta_ext_true[k - 1]:g}", {}))
        environment.append(Panel(
            f"Environment {name}", f"{symbol} [{unit}]",
            [Trace(f"theta_ext_hat_{k}", rf"$\hat{{{symbol}}}$ at slave", color="C3", linewidth=1.4),
             Trace(f"theta_ext_rx_{k}", rf"$\hat{{{symbol}}}$ received at master", color="C0",
                   linestyle="--", linewidth=1.2, drawstyle="steps-post")],
            hlines=hlines))
    arms = []
    for side, name in (("m", "master"), ("s", "slave")):
        arms.append(Panel(
            rf"{name.capitalize()} arm parameter estimates $\hat\theta_{side}$", ARM_UNITS,
            [Trace(f"theta_{side}_hat_{i}", rf"$\hat\theta_{{{side},{i}}}$", color=f"C{i - 1}")
             for i in range(1, ARM_PARAMETERS + 1)]))
    return [environment, arms]
