"""positions: desired q_d, master q_m, slave q_s (and q_m as received at the slave), one panel per joint."""

from .panels import Panel, Trace

JOINTS = (1, 2)  # when the telemetry names no joint (run_data.joint_indices)


def position_rows(joints=JOINTS):
    rows = []
    for j in joints:
        rows.append([Panel(
            f"Joint {j} positions", f"$q_{j}$ [rad]",
            [Trace(f"q_d_{j}", r"$q_d$ (target impedance, 3.3)", color="k", linestyle="--", linewidth=1.3),
             Trace(f"q_m_{j}", r"$q_m$ (master)", color="C0"),
             Trace(f"q_m_rx_{j}", r"$q_m(t-T_1)$ (received at slave)", color="C1", linestyle=":",
                   linewidth=1.1),
             Trace(f"q_s_{j}", r"$q_s$ (slave)", color="C3", alpha=0.85)])])
    return rows
