"""./occ report on a run of the robot graph, without a simulator.

Run inside a private network namespace (test/netns_run.sh): occ_can_emulator (four CiA 402
drives, the physics plant on a flat plate) on a local bus, the robot graph
(config/graphs/robot.yaml, the real motor bridge on that bus, recording) and the base
station (TELEOP=mission, straight_0p2m). While it drives: one e-stop and its release
(occ_estop), then one announcement (occ_announce, concave 90 deg at 0.05 m). Then
tools/report.py on the robot's run folder, once with --no-plots and once with plots.

Checked: exit 0; robot_summary.json holds the four motors' speed error, each within 1 % of
its command on the steady part (the bound of robot_graph_test.py's drive check); one
e-stop episode by "cli"; one announcement located at the leading wheels' travel at its
time + 0.05 m (recomputed here from the log, within 2 mm); health of motor_bridge,
drivetrain, feedforward and feedback; no simulator-only measure (no slip); the plots.
Prints "ASSERT <name> PASS|FAIL: <detail>" per check; exit 0 iff all pass.
Usage: report_robot_run_test.py BUILD_DIR   (OCC_KEEP_TMP=1 keeps the run's files)
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import occlog  # noqa: E402

PYTHON = str(ROOT / ".venv" / "bin" / "python")


def wait_for(path, text, timeout_s):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if path.exists() and text in path.read_text(errors="replace"):
            return True
        time.sleep(0.05)
    return False


def drive(binary, tmp, url):
    """Runs the drive; returns (the robot's run folder, the operators' exit codes)."""
    procs, codes = [], {}

    def spawn(argv, log):
        p = subprocess.Popen(argv, stdout=open(tmp / log, "wb"), stderr=subprocess.STDOUT)
        procs.append(p)
        return p

    # The emulated drives stand for hardware with processors of their own: real-time
    # priority where the machine allows it (as robot_graph_test.py).
    rt = ["chrt", "-f", "40"] if subprocess.run(["chrt", "-f", "40", "true"]).returncode == 0 else []
    try:
        spawn(rt + [str(binary / "occ_can_emulator"), "--interface", "local:report", "--plant",
               "physics", "--robot", "config/robot.yaml", "--timer-hz", "1000"], "emu.log")
        robot = spawn([str(binary / "occ_launch"), "config/graphs/robot.yaml",
                       "--set", "CAN_INTERFACE=local:report",
                       "--set", f"ESTOP_LATCH={tmp / 'estop.latch'}",
                       "--status-interval-s", "0", "--run-dir", str(tmp / "robot")], "robot.out")
        if not wait_for(tmp / "robot.out", "motor_bridge: ready after", 30.0):
            raise RuntimeError("the motor bridge did not get ready")
        time.sleep(1.0)  # feedforward and feedback start after the bridge
        base = spawn([str(binary / "occ_launch"), "config/graphs/base_station.yaml",
                      "--set", "TELEOP=mission", "--set", "MISSION=config/missions/straight_0p2m.yaml",
                      "--no-record", "--status-interval-s", "0", "--run-dir", str(tmp / "base")],
                     "base.out")
        time.sleep(3.0)  # 0.5 s hold, the ramp, then steady driving
        run = lambda *a: subprocess.run([str(binary / a[0]), "--lcm-url", url] + list(a[1:]),
                                        capture_output=True, text=True, timeout=15).returncode
        codes["estop"] = run("occ_estop")
        time.sleep(1.0)
        codes["release"] = run("occ_estop", "--release")
        time.sleep(2.5)  # driving steadily again
        codes["announce"] = run("occ_announce", "--kind", "concave", "--gamma-deg", "90",
                                "--distance-m", "0.05")
        if not wait_for(tmp / "base.out", "] teleop: exited with status", 40.0):
            raise RuntimeError("the mission did not end")
        time.sleep(0.5)
        for p in (base, robot):
            p.terminate()
            p.wait(timeout=20)
    finally:
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
    return tmp / "robot", codes


def expected_edge(build, log):
    """The leading (front) wheels' travel at the announcement's arrival + its distance,
    from the last motor state before it (wheel travel as robot_graph_test.py computes it)."""
    import yaml
    robot = yaml.safe_load(open("config/robot.yaml"))
    r, gear, sign = robot["geometry"]["wheel_radius_m"], robot["gear_ratio"], robot["motor_sign"]
    first = last = None
    for channel, _, msg in occlog.read_log(log, build, channels={"OCC_MOTOR_STATE", "OCC_OBSTACLE"}):
        if channel == "OCC_MOTOR_STATE":
            last = list(msg.position_rad)
            first = first or last
        elif last is not None:
            travel = sum((last[i] - first[i]) * sign[i] / gear * r for i in (0, 1)) / 2
            return travel + msg.distance_m
    return None


def keys(value):
    """Every key of a JSON value, nested."""
    if isinstance(value, dict):
        return [k for k, v in value.items() for k in [k] + keys(v)]
    if isinstance(value, list):
        return [k for v in value for k in keys(v)]
    return []


def judge(build, run_dir, codes, checks):
    out = run_dir / "robot_summary.json"
    if not out.exists():
        checks.append(("summary.written", False, f"no {out}"))
        return
    s = json.loads(out.read_text())
    motors = s.get("speed", {}).get("motors", [])
    steady = [m.get("steady_error_percent") for m in motors]
    checks.append(("speed.steady", len(motors) == 4 and all(v is not None and abs(v) <= 1.0
                                                             for v in steady),
                   f"steady mean error per motor {steady} %, bound 1 %"))
    episodes = s.get("estop", {}).get("episodes", [])
    checks.append(("estop.episode", codes.get("estop") == 0 and codes.get("release") == 0 and
                   len(episodes) == 1 and episodes[0].get("source") == "cli"
                   and episodes[0].get("released_s") is not None,
                   f"occ_estop exits {codes.get('estop')}/{codes.get('release')}, "
                   f"episodes {episodes}"))
    edges = s.get("announcements", [])
    want = expected_edge(build, run_dir / "run.lcmlog")
    got = edges[0].get("edge_travel_m") if len(edges) == 1 else None
    checks.append(("edge.located", codes.get("announce") == 0 and got is not None and
                   want is not None and abs(got - want) <= 0.002,
                   f"occ_announce exit {codes.get('announce')}, {len(edges)} announcements, "
                   f"edge at {got} m, expected {want} m (+- 2 mm)"))
    health = s.get("health", {})
    nodes = ["motor_bridge", "drivetrain", "feedforward", "feedback"]
    checks.append(("health.nodes", all(n in health for n in nodes),
                   f"health of {sorted(health)}"))
    sim = [k for k in keys(s) if "slip" in k or "spring" in k or "truth" in k]
    checks.append(("no_sim_measures", not sim,
                   f"simulator-only keys in robot_summary.json: {sim or 'none'}"))


def main():
    build = sys.argv[1]
    binary = Path(build) / "bin"
    os.chdir(ROOT)
    import yaml
    url = yaml.safe_load(open("config/graphs/robot.yaml"))["lcm_url"]
    tmp = Path(tempfile.mkdtemp())
    checks = []
    t0 = time.monotonic()
    try:
        run_dir, codes = drive(binary, tmp, url)
        report = [PYTHON, "tools/report.py", "--build", build, str(run_dir)]
        p = subprocess.run(report[:4] + ["--no-plots"] + report[4:], capture_output=True,
                           text=True, timeout=120)
        print(p.stdout + p.stderr)
        checks.append(("report.exit", p.returncode == 0, f"exit {p.returncode} (--no-plots)"))
        judge(build, run_dir, codes, checks)
        p = subprocess.run(report, capture_output=True, text=True, timeout=120)
        plots = sorted(f.name for f in run_dir.glob("*.png"))
        checks.append(("report.plots", p.returncode == 0 and "robot_speeds.png" in plots
                       and "robot_torques.png" in plots, f"exit {p.returncode}, plots {plots}"))
    except (RuntimeError, subprocess.SubprocessError) as e:
        checks.append(("drive", False, str(e)))
        for f in ("robot.out", "base.out"):
            print(f"--- {f} ---\n" + (tmp / f).read_text(errors="replace")[-3000:])
    finally:
        if os.environ.get("OCC_KEEP_TMP"):
            print(f"kept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    failed = 0
    for name, ok, detail in checks:
        print(f"ASSERT {name} {'PASS' if ok else 'FAIL'}: {detail}")
        failed += not ok
    print(f"{time.monotonic() - t0:.1f} s")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
