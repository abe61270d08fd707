"""torques: master side (tau_hum, tau_m of 3.12) and slave side (tau_s of 3.28, tau_ext of 2.7 and
its estimate tau_ext_hat of 3.41), per joint."""

from .panels import Panel, Trace

JOINTS = (1, 2)  # when the telemetry names no joint (run_data.joint_indices)
SMOOTH_S = 0.5  # the sgn terms of 3.12 / 3.28 chatter; the moving mean shows the mean control effort


def torque_rows(joints=JOINTS):
    rows = []
    for j in joints:
        master = Panel(
            f"Joint {j}, master side", "torque [N m]",
            [Trace(f"tau_m_{j}", r"$\tau_m$ (master control)", color="C0", linewidth=0.7, alpha=0.5),
             Trace(f"tau_m_{j}", rf"$\tau_m$, {SMOOTH_S:g} s moving mean", smooth=SMOOTH_S, color="navy",
                   linewidth=1.3),
             Trace(f"tau_hum_{j}", r"$\tau_{hum}$ (operator)", color="C2", linewidth=1.5)])
        slave = Panel(
            f"Joint {j}, slave side", "torque [N m]",
            [Trace(f"tau_s_{j}", r"$\tau_s$ (slave control)", color="C3", linewidth=0.7, alpha=0.45),
             Trace(f"tau_s_{j}", rf"$\tau_s$, {SMOOTH_S:g} s moving mean", smooth=SMOOTH_S, color="darkred",
                   linewidth=1.3),
             Trace(f"tau_ext_{j}", r"$\tau_{ext}$ (environment)", color="k", linewidth=1.3),
             Trace(f"tau_ext_hat_{j}", r"$\hat\tau_{ext}$ (estimate)", color="C1", linestyle="--",
                   linewidth=1.3)])
        rows.append([master, slave])
    return rows
