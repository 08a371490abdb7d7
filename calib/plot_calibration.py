"""Plots of a calibration report: measured against predicted current and speed per motor.

Usage: plot_calibration.py DIR   (DIR holds calibration_{electrical,mechanical}.csv)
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
    print(f"plots in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
