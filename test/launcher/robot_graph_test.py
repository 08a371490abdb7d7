"""The robot's own graphs on two hosts, with emulated drives, killed node by node.

Run by robot_graph_test.sh, which makes the two network namespaces (BASE, ROBOT) joined by
a veth pair. On ROBOT: occ_can_emulator (four CiA 402 drives, the physics plant on a flat
plate) on the local bus "local:BUS", and occ_launch config/graphs/robot.yaml with
CAN_INTERFACE=local:BUS, so the real motor bridge drives the emulated drives. On BASE:
occ_launch config/graphs/base_station.yaml with TELEOP=mission.

  1. straight_0p2m: the robot drives 0.2 m at 20 mm/s and stops. Checked: distance within 1 %, and
     each motor's measured speed within 1 % of its command over the steady part.
  2. drive_on: while the robot drives at 20 mm/s, each node is killed with SIGKILL in turn, five
     rounds. Per kill: respawn time (kill -> the launcher's "started pid"), stop time (kill
     -> every drive below 5 rad/s, from the emulator's EVENT lines) and resume time (-> every
     drive above 10 rad/s again). Checked: respawn <= 500 ms; stop <= 100 ms for every node
     whose death stops the motor commands or the bus (all but teleop: a lost teleop link is
     ramped out by planar control, by design); driving resumes after each. The stop is a
     standstill (< 5 rad/s motor, 0.6 mm/s rim): the command to stop plus the drives'
     braking of the robot's physics.
  3. estop: while driving on, ./occ estop from the base station. Checked: the bridge's ticks
     show the e-stop on all four drives within one tick of its arrival (the standstill time,
     the drives' quick-stop ramp, is printed); the drives stay stopped, with the base station
     still commanding, through a restart of the robot graph and a SIGKILL of the respawned
     bridge (the latch file), and through a release by another source (refused); the
     holder's release drives again; the recordings hold the three e-stop messages and the
     bridge's "E-STOP" health.

Times are CLOCK_MONOTONIC here and in the emulator. Prints one line per kill, a table of
medians, and "ASSERT <name> PASS|FAIL: <measured, bound>" per check; exit 0 iff all pass.
Usage: robot_graph_test.py BUILD_DIR TMP BASE_NS ROBOT_NS BUS
"""
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import occlog  # noqa: E402

ROUNDS = 5
RESPAWN_BOUND_S = 0.5
STOP_BOUND_S = 0.1
RESUME_LIMIT_S = 10.0
ROBOT_NODES = ["motor_bridge", "drivetrain", "feedforward", "feedback"]
BASE_NODES = ["planar_control", "teleop"]
# Losing teleop is not losing commands: planar control ramps to zero after its timeout.
RAMPS_OUT = {"teleop"}


def now():
    return time.monotonic()


WALL = time.time() - time.monotonic()  # the recordings are stamped with the wall clock
REPORT = []  # what say() printed, for the results file


def say(line):
    print(line, flush=True)
    REPORT.append(line)


def write_results(path):
    """docs/results/robot_graph.md: this run's figures, as printed."""
    import platform

    text = ["# The robot graph on two hosts, killed node by node, e-stopped", "",
            "Printed by `OCC_ROBOT_GRAPH_RESULTS=docs/results/robot_graph.md "
            "test/launcher/robot_graph_test.sh` (ctest `robot_graph_on_two_hosts_survives_kills`; "
            "what it runs and checks: its docstring, docs/DESIGN.md §5). Times in ms from the "
            "SIGKILL: respawn = the launcher's \"started pid\", ready = its \"ready after\", "
            "stopped = every motor below 5 rad/s (0.6 mm/s at the rim), moving again = every "
            "motor above 10 rad/s. Teleop's loss is ramped out by planar control, not a stop of "
            "the commands, so its stop has no bound. Then the e-stop (phase 3): the tick that "
            "shows it counted from the first tick `occ_estop` saw after sending (+1 = within one "
            "tick), held through a restart of the robot graph and a SIGKILL of the bridge, a "
            "foreign release refused, the holder's release.", "",
            f"Machine: {platform.machine()}, {os.cpu_count()} cores, "
            f"{time.strftime('%Y-%m-%d')}.", "", "```"] + REPORT + ["```", ""]
    Path(path).write_text("\n".join(text))


class Output:
    """A process's output file, read as it grows."""

    def __init__(self, path):
        self.path = Path(path)
        self.offset = 0
        self.lines = []

    def poll(self):
        if not self.path.exists():
            return []
        with open(self.path, "rb") as f:
            f.seek(self.offset)
            data = f.read()
        end = data.rfind(b"\n") + 1
        self.offset += end
        new = data[:end].decode(errors="replace").splitlines()
        self.lines += new
        return new

    def wait_for(self, text, timeout_s, since=0):
        """Monotonic time at which a line containing `text` (after line `since`) was seen."""
        deadline = now() + timeout_s
        while now() < deadline:
            self.poll()
            for line in self.lines[since:]:
                if text in line:
                    return now(), line
            time.sleep(0.002)
        return None, None


class Emulator:
    """EVENT <us> <drive> <what> lines of occ_can_emulator, parsed as they come."""

    def __init__(self, path):
        self.out = Output(path)
        self.events = []  # (seconds, drive, what), in order

    def poll(self):
        for line in self.out.poll():
            parts = line.split()
            if len(parts) >= 4 and parts[0] == "EVENT":
                self.events.append((int(parts[1]) / 1e6, int(parts[2]), " ".join(parts[3:])))

    def all_reach(self, what, after_s):
        """When every drive first reached `what` (stopped/moving) after `after_s`, or None."""
        self.poll()
        first = {}
        for t, drive, event in reversed(self.events):
            if t < after_s:
                break
            if event == what:
                first[drive] = t  # reversed: the earliest one wins
        return max(first.values()) if len(first) == 4 else None

    def moving(self):
        self.poll()
        state = {}
        for _, drive, event in reversed(self.events):
            if event in ("moving", "stopped") and drive not in state:
                state[drive] = event
            if len(state) == 4:
                break
        return len(state) == 4 and all(v == "moving" for v in state.values())


def node_pid(launcher_out, name, after_line=0):
    for line in reversed(launcher_out.lines[after_line:]):
        if f"] {name}: started pid " in line:
            return int(line.split("started pid ")[1].split()[0])
    return None


def drive_check(build, log, checks):
    """Phase 1 from the robot's recording: distance and speed following."""
    import yaml

    robot = yaml.safe_load(open("config/robot.yaml"))
    r = robot["geometry"]["wheel_radius_m"]
    gear = robot["gear_ratio"]
    sign = robot["motor_sign"]
    states, cmds = [], {}
    for channel, _, msg in occlog.read_log(log, build, channels={"OCC_MOTOR_STATE", "OCC_MOTOR_CMD"}):
        if channel == "OCC_MOTOR_STATE":
            states.append((msg.utime, list(msg.position_rad), list(msg.velocity_rad_s)))
        elif channel == "OCC_MOTOR_CMD":
            cmds[msg.seq] = (msg.utime, list(msg.velocity_rad_s), msg.enable)
    if not states:
        checks.append(("drive.recorded", False, "no OCC_MOTOR_STATE in " + str(log)))
        return
    start = [p for p in states[0][1]]
    end = [p for p in states[-1][1]]
    dist = [(end[i] - start[i]) * sign[i] / gear * r for i in range(4)]
    d = statistics.mean(dist)
    checks.append(("drive.distance", abs(d - 0.2) <= 0.002,
                   f"{1e3 * d:.2f} mm (wheels {', '.join(f'{1e3 * x:.2f}' for x in dist)}), "
                   f"bound 200 mm +- 1 %"))
    # The steady part: the commands at their plateau (within 0.1 % of their largest value).
    peak = max(abs(c[1][0]) for c in cmds.values())
    steady = sorted(s for s, c in cmds.items() if abs(abs(c[1][0]) - peak) <= 1e-3 * peak)
    if len(steady) < 100:
        checks.append(("drive.steady", False, f"only {len(steady)} ticks at the plateau"))
        return
    lo, hi = cmds[steady[0]][0] + 500000, cmds[steady[-1]][0]  # 0.5 s to settle
    measured = [[v[i] for u, _, v in states if lo <= u <= hi] for i in range(4)]
    commanded = [[c[1][i] for c in cmds.values() if lo <= c[0] <= hi] for i in range(4)]
    worst = 0.0
    for i in range(4):
        m, c = statistics.mean(measured[i]), statistics.mean(commanded[i])
        worst = max(worst, abs(m - c) / abs(c))
    n = len(measured[0])
    checks.append(("drive.speeds", n > 50 and worst <= 0.01,
                   f"worst motor {100 * worst:.3f} % off its command over {n} ticks, bound 1 %"))


def kill_round(name, out, emu, results):
    """Kills `name`; returns a dict of its times (None where it did not happen)."""
    out.poll()
    mark = len(out.lines)
    pid = node_pid(out, name)
    if pid is None:
        return {"node": name, "error": "no pid"}
    t_kill = now()
    subprocess.run(["kill", "-KILL", str(pid)], check=False)
    t_started, _ = out.wait_for(f"] {name}: started pid ", 5.0, since=mark)
    t_ready, _ = out.wait_for(f"] {name}: ready after ", 10.0, since=mark)
    res = {"node": name, "respawn": t_started and t_started - t_kill,
           "ready": t_ready and t_ready - t_kill, "ready_wall": t_ready and t_ready + WALL}
    deadline = t_kill + RESUME_LIMIT_S
    stop = resume = None
    while now() < deadline:
        time.sleep(0.02)
        if stop is None:
            stop = emu.all_reach("stopped", t_kill)
        if stop is not None:
            resume = emu.all_reach("moving", stop)
            if resume is not None:
                break
    res["stop"] = stop and stop - t_kill
    res["resume"] = resume and resume - t_kill
    results.append(res)
    fmt = lambda v: "  -   " if v is None else f"{1e3 * v:6.0f}"  # noqa: E731
    say(f"kill {name:15s} respawn {fmt(res['respawn'])} ms  ready {fmt(res['ready'])} ms  "
        f"stopped {fmt(res['stop'])} ms  moving again {fmt(res['resume'])} ms")
    # Let it run steadily before the next kill (the next node's stop must be its own); a
    # round then lasts longer than max_restart_delay_s (5 s), so each restart is a first.
    time.sleep(1.0)
    return res


def main():
    build, tmp, base_ns, robot_ns, bus = sys.argv[1:6]
    tmp = Path(tmp)
    binary = Path(build) / "bin"
    checks = []
    procs = []

    def spawn(ns, argv, log):
        f = open(tmp / log, "wb")
        p = subprocess.Popen(["ip", "netns", "exec", ns] + argv, stdout=f, stderr=subprocess.STDOUT)
        procs.append(p)
        return p

    # The emulated drives stand for hardware with processors of their own: real-time
    # priority where the machine allows it, so that a busy host does not stall them.
    rt = ["chrt", "-f", "40"] if subprocess.run(["chrt", "-f", "40", "true"]).returncode == 0 else []
    spawn(robot_ns, rt + [str(binary / "occ_can_emulator"), "--interface", f"local:{bus}",
                     "--plant", "physics", "--robot", "config/robot.yaml",
                     # A drive checks its heartbeat consumer every millisecond, not at the
                     # VM-friendly 100 Hz default.
                     "--timer-hz", "1000"], "emu.log")
    emu = Emulator(tmp / "emu.log")
    robots = []

    def launch_robot(run):
        """occ_launch robot.yaml in the robot's namespace, its run folder TMP/run."""
        robots.append(spawn(robot_ns, [
            str(binary / "occ_launch"), "config/graphs/robot.yaml",
            "--set", f"CAN_INTERFACE=local:{bus}", "--set", f"ESTOP_LATCH={tmp / 'estop.latch'}",
            "--status-interval-s", "0", "--run-dir", str(tmp / run)], run + ".out"))
        return Output(tmp / (run + ".out"))

    def relaunch_robot():
        """Stops the robot graph as its operator would (SIGTERM) and starts it again."""
        robots[-1].terminate()
        robots[-1].wait(timeout=15)
        return launch_robot("robot2")

    robot_out = launch_robot("robot")
    t, _ = robot_out.wait_for("motor_bridge: ready after", 30.0)
    checks.append(("robot.ready", t is not None, "the motor bridge reports all drives enabled"))

    def base(mission, run):
        p = spawn(base_ns, [str(binary / "occ_launch"), "config/graphs/base_station.yaml",
                            "--set", "TELEOP=mission", "--set", f"MISSION={mission}",
                            "--status-interval-s", "0", "--no-record",
                            "--run-dir", str(tmp / run)], run + ".out")
        return p, Output(tmp / (run + ".out"))

    kills = []
    try:
        if t is not None:
            # Phase 1: 0.2 m and stop; the first mission's teleop exit ends it.
            b, b_out = base("config/missions/straight_0p2m.yaml", "base1")
            t_end, _ = b_out.wait_for("] teleop: exited with status", 30.0)
            (tmp / "first_drive_end").write_text(str(int(time.time() * 1e6)))
            b.terminate()
            b.wait(timeout=10)
            checks.append(("drive.mission_ran", t_end is not None, "straight_0p2m played"))
            time.sleep(0.5)
            # Phase 2: kills while driving on.
            b, b_out = base("config/missions/drive_on.yaml", "base2")
            deadline = now() + 20
            while now() < deadline and not emu.moving():
                time.sleep(0.05)
            checks.append(("kill.driving", emu.moving(), "all four drives moving before the kills"))
            results = []
            for _ in range(ROUNDS):
                for name in ROBOT_NODES + BASE_NODES:
                    kill_round(name, robot_out if name in ROBOT_NODES else b_out, emu, results)
            judge(results, checks)
            kills = results
            estop_phase(binary, base_ns, emu, tmp, relaunch_robot, checks)
            b.terminate()
            b.wait(timeout=10)
    finally:
        for robot in robots:
            robot.terminate()
            try:
                robot.wait(timeout=15)
            except subprocess.TimeoutExpired:
                robot.kill()
        for p in procs:
            if p.poll() is None:
                p.terminate()
        for p in procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
    if (tmp / "robot" / "run.lcmlog").exists():
        # Phase 1 is the part of the recording before the first kill; the log has it all,
        # so the check takes the first mission's window from the commands' plateau.
        drive_check(build, split_first_drive(build, tmp), checks)
    if (tmp / "robot2" / "run.lcmlog").exists():
        estop_record_check(build, [tmp / run / "run.lcmlog" for run in ("robot", "robot2")], checks)
    if kills and (tmp / "robot" / "control.lcmlog").exists():
        epoch_check(build, tmp / "robot" / "control.lcmlog", kills, checks)
    failed = 0
    for name, ok, detail in checks:
        say(f"ASSERT {name} {'PASS' if ok else 'FAIL'}: {detail}")
        failed += not ok
    if os.environ.get("OCC_ROBOT_GRAPH_RESULTS"):
        write_results(os.environ["OCC_ROBOT_GRAPH_RESULTS"])
    return 1 if failed else 0


def estop(binary, ns, *args):
    """Runs occ_estop on the base station: (exit code, ticks after the first one seen, ms)."""
    import re
    import yaml

    url = yaml.safe_load(open("config/graphs/robot.yaml"))["lcm_url"]
    p = subprocess.run(["ip", "netns", "exec", ns, str(binary / "occ_estop"), "--lcm-url", url]
                       + list(args), capture_output=True, text=True, timeout=10)
    m = re.search(r"\(\+(\d+) ticks, ([0-9.]+) ms", p.stdout + p.stderr)
    return p.returncode, m and int(m.group(1)), m and float(m.group(2))


def moved_since(emu, t):
    emu.poll()
    return any(when >= t and what == "moving" for when, _, what in emu.events)


def estop_phase(binary, base_ns, emu, tmp, relaunch_robot, checks):
    """Phase 3: e-stop; latched through a restart of the robot graph, a SIGKILL of the
    bridge and a foreign release; released by its holder. The base station drives on."""
    deadline = now() + 10
    while now() < deadline and not emu.moving():
        time.sleep(0.05)
    t0 = now()
    rc, ticks, ms = estop(binary, base_ns)
    stop = None
    while now() < t0 + 2 and stop is None:
        stop = emu.all_reach("stopped", t0)
        time.sleep(0.01)
    say(f"\ne-stop: shown by the bridge's tick +{ticks} ({ms} ms after sending), standstill "
        f"{'-' if stop is None else f'{1e3 * (stop - t0):.0f}'} ms after it (quick-stop ramp)")
    checks.append(("estop.one_tick", rc == 0 and ticks is not None and ticks <= 1,
                   f"exit {rc}, shown from tick +{ticks} after the first tick seen, bound +1"))
    checks.append(("estop.standstill", stop is not None, "every drive stopped after the e-stop"))
    out = relaunch_robot()
    t_ready, _ = out.wait_for("] motor_bridge: ready after ", 30.0)
    time.sleep(1.0)
    out.poll()
    mark = len(out.lines)
    subprocess.run(["kill", "-KILL", str(node_pid(out, "motor_bridge"))], check=False)
    t_again, _ = out.wait_for("] motor_bridge: ready after ", 5.0, since=mark)
    time.sleep(1.5)
    latch = (tmp / "estop.latch").exists()
    checks.append(("estop.latched_through_restarts", t_ready is not None and t_again is not None
                   and not moved_since(emu, t0) and latch,
                   f"graph restarted: {t_ready is not None}, bridge respawned: "
                   f"{t_again is not None}, moved since the e-stop: {moved_since(emu, t0)}, "
                   f"latch file: {latch}"))
    rc_other, _, _ = estop(binary, base_ns, "--release", "--source", "keyboard", "--wait-s", "0.5")
    time.sleep(0.5)
    checks.append(("estop.foreign_release_refused", rc_other == 1 and not moved_since(emu, t0),
                   f"exit {rc_other} (1 = not shown), moved: {moved_since(emu, t0)}"))
    t_rel = now()
    rc_rel, ticks_rel, _ = estop(binary, base_ns, "--release")
    resume = None
    while now() < t_rel + RESUME_LIMIT_S and resume is None:
        resume = emu.all_reach("moving", t_rel)
        time.sleep(0.02)
    say(f"e-stop released: shown from tick +{ticks_rel}, moving again "
        f"{'-' if resume is None else f'{1e3 * (resume - t_rel):.0f}'} ms after the release")
    out.wait_for("] motor_bridge: e-stop released", 2.0)
    shown = [line for line in out.lines if "] motor_bridge: E-STOP by cli" in line
             or "] motor_bridge: e-stop released" in line]
    checks.append(("estop.launcher_shows", len(shown) >= 2 and "E-STOP by cli" in shown[0]
                   and "released" in shown[-1], f"the launcher's events: {shown}"))
    checks.append(("estop.released", rc_rel == 0 and resume is not None
                   and not (tmp / "estop.latch").exists(),
                   f"exit {rc_rel}, moving again: {resume is not None}, latch file left: "
                   f"{(tmp / 'estop.latch').exists()}"))


def estop_record_check(build, logs, checks):
    """The recordings hold the operator's e-stop messages and the bridge's E-STOP health."""
    msgs, health = [], 0
    for log in logs:
        for channel, _, msg in occlog.read_log(log, build, channels={"OCC_ESTOP", "OCC_HEALTH"}):
            if channel == "OCC_ESTOP":
                msgs.append((msg.source, msg.engaged))
            elif msg.node == "motor_bridge" and msg.state.startswith("E-STOP by cli"):
                health += 1
    expected = [("cli", True), ("keyboard", False), ("cli", False)]
    checks.append(("estop.recorded", msgs == expected and health > 0,
                   f"OCC_ESTOP messages {msgs}, {health} E-STOP health messages"))


def split_first_drive(build, tmp):
    """The recording up to the end of the first mission, as its own log."""
    import lcm

    src = lcm.EventLog(str(tmp / "robot" / "run.lcmlog"), "r")
    dst = lcm.EventLog(str(tmp / "first_drive.lcmlog"), "w", overwrite=True)
    marks = (tmp / "first_drive_end").read_text().split() if (tmp / "first_drive_end").exists() else []
    end_us = int(marks[0]) if marks else None
    for e in src:
        if end_us is not None and e.timestamp > end_us:
            break
        dst.write_event(e.timestamp, e.channel, e.data)
    dst.close()
    return tmp / "first_drive.lcmlog"


def epoch_check(build, log, kills, checks):
    """After a respawned bridge (its seq starts again from 0) or drivetrain, every stage
    answers the new ticks: the fraction of motor ticks from 0.1 s to 0.6 s after the node
    is ready (the next kill comes later) that have a feedforward and a feedback set-point
    of the same seq, recorded within 50 ms of the tick."""
    windows = [(k["node"], k["ready_wall"] + 0.1, k["ready_wall"] + 0.6) for k in kills
               if k["node"] in ("motor_bridge", "drivetrain") and k.get("ready_wall")]
    ticks = {w: {} for w in windows}
    answers = {w: {"OCC_WHEEL_FF": {}, "OCC_WHEEL_FB": {}} for w in windows}
    channels = {"OCC_MOTOR_STATE", "OCC_WHEEL_FF", "OCC_WHEEL_FB"}
    for channel, stamp_us, msg in occlog.read_log(log, build, channels=channels):
        t = stamp_us / 1e6
        for w in windows:
            if w[1] - 0.05 <= t <= w[2] + 0.05:
                if channel == "OCC_MOTOR_STATE" and w[1] <= t <= w[2]:
                    ticks[w][msg.seq] = t
                elif channel != "OCC_MOTOR_STATE":
                    answers[w][channel][msg.seq] = t
    for node in ("motor_bridge", "drivetrain"):
        fractions, first_seqs = [], []
        for w in windows:
            if w[0] != node:
                continue
            tk = ticks[w]
            ok = sum(1 for seq, t in tk.items()
                     if all(abs(answers[w][ch].get(seq, -1e9) - t) <= 0.05 for ch in answers[w]))
            fractions.append(ok / len(tk) if tk else 0.0)
            first_seqs.append(min(tk) if tk else -1)
        worst = min(fractions) if fractions else 0.0
        checks.append((f"epoch.{node}", len(fractions) == ROUNDS and worst >= 0.95,
                       f"after each respawn, {100 * worst:.1f} % or more of the motor ticks of "
                       f"the next 0.5 s answered by feedforward and feedback (first tick seqs "
                       f"{first_seqs}), bound 95 %"))


def judge(results, checks):
    say("\nnode             kills  respawn ms (median, max)  stopped ms (median, max)  "
          "moving again ms (median)")
    for name in ROBOT_NODES + BASE_NODES:
        rs = [r for r in results if r["node"] == name]
        def col(key):
            v = [r.get(key) for r in rs]
            ok = [x for x in v if x is not None]
            return v, ok
        rv, rok = col("respawn")
        sv, sok = col("stop")
        mv, mok = col("resume")
        med = lambda xs: 1e3 * statistics.median(xs) if xs else math.nan  # noqa: E731
        mx = lambda xs: 1e3 * max(xs) if xs else math.nan  # noqa: E731
        say(f"{name:16s} {len(rs):5d}  {med(rok):10.0f} {mx(rok):8.0f}      "
              f"{med(sok):10.0f} {mx(sok):8.0f}        {med(mok):10.0f}")
        checks.append((f"kill.{name}.respawn", len(rok) == len(rs) == ROUNDS and
                       max(rok) <= RESPAWN_BOUND_S,
                       f"max {mx(rok):.0f} ms over {len(rok)} of {len(rs)} kills, bound 500 ms"))
        if name not in RAMPS_OUT:
            checks.append((f"kill.{name}.stop", len(sok) == len(rs) and max(sok) <= STOP_BOUND_S,
                           f"max {mx(sok):.0f} ms over {len(sok)} of {len(rs)} kills, bound 100 ms"))
        checks.append((f"kill.{name}.resume", len(mok) == len(rs),
                       f"driving again after {len(mok)} of {len(rs)} kills, median {med(mok):.0f} ms"))


if __name__ == "__main__":
    sys.exit(main())
