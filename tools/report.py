#!/usr/bin/env python3
"""occ report: plots and summary tables from recorded runs, with or without a simulator.

For every RUN_DIR (a folder written by ./occ launch, with run.json and run.lcmlog) of a
simulator run (an occ_sim node with --track in run.json and OCC_SIM_TRUTH in the log):
  - the docs/DESIGN.md §8 measures, computed by occ_measure (the same C++ code the tests use);
  - torques.png: wheel torques of the four motors over time, edge windows shaded
    (like the thesis' Figures D.5-D.7), with the simulator's spring torques beside them;
  - ratio.png: measured rear/front wheel speed ratio over the leading wheel's travel,
    against the motor ratio q_m and the centre ratio q_c of the profile (Figures 3.3, D.8);
  - status.png: feedforward and feedback status over time.
Then summary.json and summary.md over all runs, with reductions against the run named
by --baseline (default "uncontrolled").

A run without a simulator (the robot graph, config/graphs/robot.yaml, on real or emulated
drives) has no ground truth: its measures come from the log alone (tools/robot_run.py), into
robot_summary.json in its folder and a section of summary.md: commanded vs measured wheel
speeds per motor, wheel torques from current and the front/rear fight per side, the
feedforward's and the feedback's status, CAN status and bus load, node health (drops,
restarts as counter resets), e-stops, and each announced edge placed on the leading wheels'
travel; robot_speeds.png and robot_torques.png. No slip, no spring torque, no reductions.

Every run's log is checked whole first (tools/occlog.py check_log): a damaged one (truncated,
a broken sync word, a length running into the next event) stops the report before anything
is measured or written, with an error naming the file, the event and its byte offset (exit 1).

Usage: ./occ report RUN_DIR... [--out DIR] [--baseline NAME]
"""
import argparse
import csv
import io
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import occlog  # noqa: E402
import robot_run  # noqa: E402


def check_logs(run_dirs):
    """Checks the log of every run before any is measured: occ_measure ends a log at its
    first damage, so a damaged one would be reported as its intact prefix. Prints the error
    (file, event, byte offset) and returns 1, exit 1 as a run that failed (README, exit
    codes); 0 when every log is whole."""
    for run_dir in run_dirs:
        try:
            occlog.check_log(run_dir / "run.lcmlog")
        except occlog.LogDamaged as e:
            print(f"occ report: error: {e}", file=sys.stderr)
            return 1
        except OSError as e:
            print(f"occ report: {run_dir}: {e}", file=sys.stderr)
            return 1
    return 0


def has_truth(run_dir):
    """True if the log holds the simulator's ground truth (OCC_SIM_TRUTH)."""
    return any(channel == "OCC_SIM_TRUTH" for _, channel, _, _ in
               occlog.events(run_dir / "run.lcmlog"))


def is_sim_run(run_info, run_dir):
    """A simulator run: an occ_sim node with --track, and its truth in the log."""
    sim = any(Path(a[0]).name == "occ_sim" and "--track" in a for a in run_info["nodes"].values())
    return sim and has_truth(run_dir)


def find_track(run_info):
    for argv in run_info["nodes"].values():
        if Path(argv[0]).name == "occ_sim" and "--track" in argv:
            return argv[argv.index("--track") + 1]
    raise ValueError("run.json has no occ_sim node with --track")


def measure(run_dir, track, build):
    out = run_dir / "measures.json"
    cmd = [str(Path(build) / "bin" / "occ_measure"), "--log", str(run_dir / "run.lcmlog"),
           "--track", track, "--out", str(out), "--series", str(run_dir / "series.csv")]
    subprocess.run(cmd, check=True)
    return json.loads(out.read_text())


def reference_command(run_info, build):
    """occ_compose_run --mode exact_position on the run's track and seed: the fight-free
    reference (the simulator alone following q_m in position from ground truth), printed with
    the judging limits of src/compose/removable.h. None if the run simulated another robot
    than config/robot.yaml (the reference would not be the same robot)."""
    sim = next(a for a in run_info["nodes"].values() if Path(a[0]).name == "occ_sim")
    opt = lambda name, default: sim[sim.index(name) + 1] if name in sim else default
    if Path(opt("--robot", "config/robot.yaml")).resolve() != Path("config/robot.yaml").resolve():
        return None
    return (str(Path(build) / "bin" / "occ_compose_run"), "--mode", "exact_position",
            "--track", opt("--track", ""), "--seed", opt("--seed", "1"))


def fight_free_reference(cmd):
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)


def removable(run, uncontrolled, floor, margin):
    """sim::RemovableReduction: 1 - (run - floor) / (uncontrolled - floor), None where the
    uncontrolled run rises less than the margin above the floor."""
    if uncontrolled - floor < margin:
        return None
    return 1.0 - (run - floor) / (uncontrolled - floor)


def removable_fields(e, b, ref, limits):
    """The removable measures of src/compose/removable.h (RemovablePeak, RemovableFight) of
    edge e against the baseline run's edge b and the fight-free reference's edge ref."""
    out = {"floor_nm": ref["common_nm"], "fight_floor_nm": ref["fight_nm"]}
    peak = removable(e["peak_torque_nm"], b["peak_torque_nm"], ref["common_nm"], limits["margin_nm"])
    why = None if peak is not None else "within margin"
    if peak is not None and b["abs_peak_torque_nm"] >= limits["current_limit_nm"] - limits["noise_nm"]:
        peak, why = None, "current limit"
    fight = removable(e["fight_torque_nm"], b["fight_torque_nm"], ref["fight_nm"], limits["margin_nm"])
    out["removable_reduction_percent"] = None if peak is None else 100.0 * peak
    out["removable_not_applicable"] = why
    out["removable_fight_reduction_percent"] = None if fight is None else 100.0 * fight
    out["removable_fight_not_applicable"] = None if fight is not None else "within margin"
    return out


def profile_ratios(track_file, build):
    import yaml
    spec = yaml.safe_load(Path(track_file).read_text())["spec"]
    out = subprocess.run([str(Path(build) / "bin" / "occ_kinematics"), "--profile", spec,
                          "--step-mm", "0.5", "--csv"], capture_output=True, text=True)
    if out.returncode != 0:
        return None
    rows = list(csv.DictReader(io.StringIO(out.stdout)))
    return ([float(r["s_front_mm"]) for r in rows], [float(r["q_motor"]) for r in rows],
            [float(r["q_centre"]) for r in rows])


def plot_run(name, run_dir, measures, track, build):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    d = np.genfromtxt(run_dir / "series.csv", delimiter=",", names=True)
    t = d["time_s"]
    wheels = ["fl", "fr", "rr", "rl"]
    fig, ax = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for w in wheels:
        ax[0].plot(t, d[f"torque_{w}_nm"], lw=0.8, label=w.upper())
        ax[1].plot(t, d[f"spring_{w}_nm"], lw=0.8, label=w.upper())
    top = ax[0].get_ylim()[1]
    for e in measures["edges"]:
        if e["measured"]:
            for a in ax:
                a.axvspan(e["window_begin_time_s"], e["window_end_time_s"], color="0.85", zorder=0)
            ax[0].text(e["window_begin_time_s"], top * 0.9, f"{e['kind']} {e['gamma_deg']:.0f}°",
                       fontsize=8)
    ax[0].set_ylabel("wheel torque from current [N m]")
    ax[1].set_ylabel("spring torque (truth) [N m]")
    ax[1].set_xlabel("time [s]")
    ax[0].legend(ncol=4, fontsize=8)
    ax[0].set_title(f"{name}: wheel torques, edge windows shaded")
    fig.tight_layout()
    fig.savefig(run_dir / "torques.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(10, 4))
    front = 0.5 * (d["speed_fl_m_s"] + d["speed_fr_m_s"])
    rear = 0.5 * (d["speed_rr_m_s"] + d["speed_rl_m_s"])
    moving = np.abs(front) > 1e-4
    ax.plot(d["s_front_m"][moving] * 1e3, rear[moving] / front[moving], lw=0.8,
            label="measured rear/front wheel speed")
    q = profile_ratios(track, build)
    if q:
        ax.plot(q[0], q[1], "--", label="q_motor (profile)")
        ax.plot(q[0], q[2], ":", label="q_centre (thesis)")
    ax.set_ylim(-0.5, 3.5)
    ax.set_xlabel("leading wheel travel s_front [mm]")
    ax.set_ylabel("rear / front ratio")
    ax.legend(fontsize=8)
    ax.set_title(f"{name}: speed ratio over travel")
    fig.tight_layout()
    fig.savefig(run_dir / "ratio.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
    ax[0].plot(t, d["ff_q_motor"], lw=0.8)
    ax[0].set_ylabel("feedforward q_motor")
    ax[1].plot(t, d["fb_correction_m_s"] * 1e3, lw=0.8)
    ax[1].set_ylabel("feedback correction [mm/s]")
    ax[1].set_xlabel("time [s]")
    ax[0].set_title(f"{name}: feedforward and feedback status (blank: node not in the run)")
    fig.tight_layout()
    fig.savefig(run_dir / "status.png", dpi=110)
    plt.close(fig)


def summarise(runs, baseline, references):
    base = runs.get(baseline)
    modes = {}
    for name, m in runs.items():
        edges = []
        for i, e in enumerate(m["edges"]):
            if not e["measured"]:
                continue
            out = {k: e[k] for k in ("kind", "gamma_deg", "peak_torque_nm", "abs_peak_torque_nm",
                                     "fight_torque_nm", "common_torque_nm",
                                     "spring_peak_torque_nm")}
            out["reduction_percent"] = None
            out["fight_reduction_percent"] = None
            if base and i < len(base["edges"]) and base["edges"][i]["measured"]:
                b = base["edges"][i]
                out["reduction_percent"] = 100.0 * (1.0 - e["peak_torque_nm"] / b["peak_torque_nm"])
                out["fight_reduction_percent"] = 100.0 * (
                    1.0 - e["fight_torque_nm"] / b["fight_torque_nm"])
                ref = references.get(name)
                if ref and i < len(ref["edges"]) and ref["edges"][i]:
                    out.update(removable_fields(e, b, ref["edges"][i], ref))
            edges.append(out)
        errors = [max(e["speed_error_front_percent"], e["speed_error_rear_percent"])
                  for e in m["edges"] if e["measured"]]
        modes[name] = {"edges": edges, "slip_percent": m["slip_percent"],
                       "speed_error_percent": max(errors) if errors else None,
                       "distance_m": m["distance_m"], "sim_time_s": m["sim_time_s"]}
    return {"baseline": baseline, "modes": modes}


def fmt(v, spec="{:.2f}"):
    return "-" if v is None else spec.format(v)


def removable_cells(e):
    def cell(value, why):
        if value is not None:
            return fmt(value, "{:.0f} %")
        return {"within margin": "n/a (m)", "current limit": "n/a (c)"}.get(why, "-")
    return (f"{fmt(e.get('floor_nm'))} "
            f"| {cell(e.get('removable_reduction_percent'), e.get('removable_not_applicable'))} "
            f"| {fmt(e.get('fight_floor_nm'))} "
            f"| {cell(e.get('removable_fight_reduction_percent'), e.get('removable_fight_not_applicable'))}")


def markdown(summary):
    lines = ["# OCC run summary", "",
             f"Reductions are against the run `{summary['baseline']}` (docs/DESIGN.md §8).", "",
             "Removable: above the fight-free reference's floor (src/compose/removable.h); n/a "
             "where the baseline run rises less than the margin above it (m) or reaches the "
             "current limit (c).", "",
             "| run | edge | peak [N m] | abs peak [N m] | reduction | fight [N m] | fight red. "
             "| common [N m] | spring peak [N m] | floor [N m] | removable red. | fight floor [N m] "
             "| removable fight red. |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for name, m in summary["modes"].items():
        for e in m["edges"]:
            lines.append(f"| {name} | {e['kind']} {e['gamma_deg']:.0f}° | {fmt(e['peak_torque_nm'])} "
                         f"| {fmt(e['abs_peak_torque_nm'])} | {fmt(e['reduction_percent'], '{:.0f} %')} "
                         f"| {fmt(e['fight_torque_nm'])} | {fmt(e['fight_reduction_percent'], '{:.0f} %')} "
                         f"| {fmt(e['common_torque_nm'])} | {fmt(e['spring_peak_torque_nm'])} "
                         f"| {removable_cells(e)} |")
    lines += ["", "| run | slip | speed error (max over edges, pairs) |", "|---|---|---|"]
    for name, m in summary["modes"].items():
        lines.append(f"| {name} | {fmt(m['slip_percent'], '{:.3f} %')} "
                     f"| {fmt(m['speed_error_percent'], '{:.1f} %')} |")
    return "\n".join(lines) + "\n"


def report_sim_run(run_dir, info, args, runs, references, by_track):
    """The simulator run's measures (occ_measure), its fight-free reference and plots."""
    track = find_track(info)
    runs[run_dir.name] = measure(run_dir, track, args.build)
    cmd = reference_command(info, args.build)
    if cmd and cmd not in by_track:
        by_track[cmd] = fight_free_reference(cmd)
    references[run_dir.name] = by_track.get(cmd)
    if not args.no_plots:
        plot_run(run_dir.name, run_dir, runs[run_dir.name], track, args.build)


def report_robot_run(run_dir, info, args, robots):
    """A run without a simulator: tools/robot_run.py's measures (robot_summary.json)."""
    s = robot_run.measure(run_dir, info, args.build)
    if not args.no_plots:
        robot_run.plot(run_dir.name, run_dir, s)
    s.pop("_ticks")
    robots[run_dir.name] = s


def robot_brief(s):
    """A robot run's line in summary.json: its key figures; the rest in robot_summary.json."""
    motors = s["speed"]["motors"]
    return {"robot_summary": "robot_summary.json",
            "steady_error_percent": [m["steady_error_percent"] for m in motors],
            "rms_error_mm_s": [m["rms_error_mm_s"] for m in motors],
            "fight_max_nm": {k: v["max_nm"] for k, v in s["torque"]["fight"].items()},
            "estop_episodes": len(s["estop"]["episodes"]),
            "announcements": len(s["announcements"]),
            "restarts": {n: h["restarts"] for n, h in s["health"].items()}}


def write_summary(out, runs, robots, args, references):
    summary = summarise(runs, args.baseline, references)
    summary["robot_runs"] = {name: robot_brief(s) for name, s in robots.items()}
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    md = markdown(summary) if runs or not robots else "# OCC run summary\n"
    for name, s in robots.items():
        md += "\n" + robot_run.markdown(name, s)
    (out / "summary.md").write_text(md)
    print(md)
    print(f"[report] {out / 'summary.md'}, {out / 'summary.json'}; plots in each run folder")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="Runs without a simulator get the robot-run measures "
                                       "(robot_summary.json; see the module docstring).")
    p.add_argument("runs", nargs="+", help="run folders")
    p.add_argument("--out", help="folder for summary.md/json (default: the runs' parent)")
    p.add_argument("--baseline", default="uncontrolled", help="run name reductions refer to")
    p.add_argument("--build", default="build/default")
    p.add_argument("--no-plots", action="store_true")
    args = p.parse_args()
    if check_logs([Path(r) for r in args.runs]):
        return 1
    runs, references, by_track, robots = {}, {}, {}, {}
    for r in args.runs:
        run_dir = Path(r)
        try:
            info = json.loads((run_dir / "run.json").read_text())
            if is_sim_run(info, run_dir):
                report_sim_run(run_dir, info, args, runs, references, by_track)
            else:
                report_robot_run(run_dir, info, args, robots)
        except (OSError, ValueError, KeyError, StopIteration,
                subprocess.CalledProcessError) as e:
            print(f"occ report: {run_dir}: {e}", file=sys.stderr)
            return 1
    out = Path(args.out) if args.out else Path(args.runs[0]).resolve().parent
    out.mkdir(parents=True, exist_ok=True)
    write_summary(out, runs, robots, args, references)
    return 0


if __name__ == "__main__":
    sys.exit(main())
