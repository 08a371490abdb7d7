"""Plots of a calibration report: measured against predicted current and speed per motor,
and the feedback's fight model (fight torque against the follower's mismatched travel).

Usage: plot_calibration.py DIR   (DIR holds calibration_{electrical,mechanical,fight}.csv;
                                  the plots of the files present are drawn)
"""
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NAMES = ["FL", "FR", "RR", "RL"]


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = Path(argv[1])
    if (out / "calibration_electrical.csv").exists():
        plot_motors(out)
    if (out / "calibration_fight.csv").exists():
        plot_fight(out)
    print(f"plots in {out}")
    return 0


def plot_fight(out):
    f = np.genfromtxt(out / "calibration_fight.csv", delimiter=",", names=True)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for side, name in enumerate(["left (FL/RL)", "right (FR/RR)"]):
        d = f[f["side"] == side]
        ax = axes[side]
        ax.plot(d["travel_m"] * 1e3, d["torque_nm"], ".", ms=1, label="measured")
        ax.plot(d["travel_m"] * 1e3, d["torque_pred_nm"], ".", ms=1, label="G x + c")
        ax.set_title(name)
        ax.set_xlabel("follower travel beyond the profile's [mm]")
        ax.set_ylabel("fight torque [N m]")
    axes[0].legend(markerscale=8)
    fig.tight_layout()
    fig.savefig(out / "calibration_fight.png", dpi=90)
    plt.close(fig)


def plot_motors(out):
    e = np.genfromtxt(out / "calibration_electrical.csv", delimiter=",", names=True)
    m = np.genfromtxt(out / "calibration_mechanical.csv", delimiter=",", names=True)
    for what, meas, pred, unit in [("current", "current_a", "current_pred_a", "A"),
                                   ("speed", "speed_rad_s", "speed_pred_rad_s", "rad/s")]:
        fig, axes = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
        for i, ax in enumerate(axes):
            d = e[e["motor"] == i]
            ax.plot(d["t_s"], d[meas], ".", ms=1, label="measured")
            ax.plot(d["t_s"], d[pred], ".", ms=1, label="predicted (electrical model)")
            ax.set_ylabel(f"{NAMES[i]} [{unit}]")
        axes[0].legend(loc="upper right", markerscale=8)
        axes[-1].set_xlabel("time [s]")
        fig.tight_layout()
        fig.savefig(out / f"calibration_{what}.png", dpi=90)
        plt.close(fig)
    fig, axes = plt.subplots(2, 2, figsize=(10, 7))
    for i, ax in enumerate(axes.flat):
        d = m[m["motor"] == i]
        ax.plot(d["speed_rad_s"], d["current_a"], ".", ms=2, label="window mean")
        ax.plot(d["speed_rad_s"], d["current_pred_a"], ".", ms=2, label="friction model")
        ax.set_title(NAMES[i])
        ax.set_xlabel("speed [rad/s]")
        ax.set_ylabel("current [A]")
    axes[0, 0].legend()
    fig.tight_layout()
    fig.savefig(out / "calibration_friction.png", dpi=90)
    plt.close(fig)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
