#!/usr/bin/env python3
"""./occ drive's graph (config/graphs/drive.yaml) in a pseudo-terminal, as an operator uses it:
the launcher isolates the simulator graph in a network namespace and hands the terminal to
teleop. Keys: w (x4, 20 mm/s), 1 (announce concave 90), e (E-STOP), w (re-arm: must not
move), R (release), w, q (quit ends the graph). Judged from the run's recording: the robot
drives, the operator's announcement reaches the feedforward, the e-stop holds the robot
(standstill, kEstop on every drive) while the keyboard commands motion, the release lets it
drive again, and q ends the graph with exit 0.
Usage: drive_pty_test.py BUILD_DIR"""
import os
import pty
import select
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
import occlog  # noqa: E402

K_ESTOP = 1 << 10  # src/common/motor_status.h


def read_for(fd, seconds, out):
    end = time.time() + seconds
    while time.time() < end:
        r, _, _ = select.select([fd], [], [], 0.05)
        if r:
            try:
                out.append(os.read(fd, 4096).decode(errors="replace"))
            except OSError:
                break


def wait_for(fd, text, seconds, out):
    end = time.time() + seconds
    while time.time() < end and text not in "".join(out):
        read_for(fd, 0.1, out)
    return text in "".join(out)


def main():
    build = Path(sys.argv[1])
    run_dir = Path(tempfile.mkdtemp(prefix="occ-drive-"))
    master, slave = pty.openpty()
    p = subprocess.Popen([str(build / "bin" / "occ_launch"), "config/graphs/drive.yaml",
                          "--set", "TRACK=sim/tracks/flat.yaml", "--status-interval-s", "0",
                          "--run-dir", str(run_dir)],
                         stdin=slave, stdout=slave, stderr=slave, start_new_session=True)
    out, marks = [], {}
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("ok: " if ok else "FAIL: ") + what, flush=True)
        failures += 0 if ok else 1

    def key(k, settle_s):
        marks[k + str(len(marks))] = time.time()
        os.write(master, k.encode())
        read_for(master, settle_s, out)

    started = wait_for(master, "] sim: started pid", 30, out)
    check(started, "the graph starts and the simulator runs")
    if started:
        read_for(master, 1.0, out)
        for _ in range(4):
            key("w", 0.1)
        read_for(master, 2.0, out)
        t_announce = time.time()
        key("1", 0.5)
        t_estop = time.time()
        key("e", 1.0)
        key("w", 1.5)  # the keyboard re-armed: the e-stop must hold
        t_release = time.time()
        key("R", 0.2)
        key("w", 2.0)
        key("q", 0.5)
    try:
        rc = p.wait(timeout=20)
    except subprocess.TimeoutExpired:
        p.kill()
        rc = None
    read_for(master, 0.3, out)
    os.close(master)
    os.close(slave)
    text = "".join(out)
    check(rc == 0, f"q quits teleop and ends the graph with exit 0 (got {rc})")
    check("E-STOP sent" in text, "the terminal shows the e-stop")
    log = run_dir / "run.lcmlog"
    if not log.exists() or not started:
        print(text[-3000:])
        return 1
    judge(build, log, t_announce, t_estop, t_release, check)
    if failures:
        print(text[-3000:])
    return 1 if failures else 0


def judge(build, log, t_announce, t_estop, t_release, check):
    speeds, estop_ticks, ff_active = [], [], False
    estops, obstacles = [], []
    channels = {"OCC_SIM_TRUTH", "OCC_MOTOR_STATE", "OCC_ESTOP", "OCC_OBSTACLE", "OCC_FF_STATUS"}
    for channel, stamp, msg in occlog.read_log(log, build, channels=channels):
        t = stamp / 1e6
        if channel == "OCC_SIM_TRUTH":
            speeds.append((t, msg.speed_m_s))
        elif channel == "OCC_MOTOR_STATE":
            estop_ticks.append((t, all(s & K_ESTOP for s in msg.status)))
        elif channel == "OCC_ESTOP":
            estops.append((msg.source, msg.engaged))
        elif channel == "OCC_OBSTACLE":
            obstacles.append((msg.source, msg.kind, msg.gamma_deg))
        elif channel == "OCC_FF_STATUS" and t >= t_announce:
            ff_active = ff_active or msg.active

    def window(a, b):
        return [v for t, v in speeds if a <= t <= b]

    before = window(t_announce - 1.0, t_estop)
    held = window(t_estop + 0.5, t_release)
    after = window(t_release + 1.5, t_release + 2.2)
    check(before and min(before) > 0.015, f"drives at 20 mm/s before the e-stop "
          f"(min {1e3 * min(before or [0]):.1f} mm/s)")
    check(obstacles == [("operator", "concave", 90.0)], f"key 1 announced {obstacles}")
    check(ff_active, "the feedforward took the operator's announcement (active)")
    check(estops == [("keyboard", True), ("keyboard", False)], f"e-stop messages {estops}")
    check(held and max(abs(v) for v in held) < 1e-3,
          f"held while the keyboard commands motion: max {1e3 * max(map(abs, held or [1])):.2f} "
          f"mm/s from 0.5 s after the e-stop to the release, bound 1 mm/s")
    flagged = [f for t, f in estop_ticks if t_estop + 0.1 <= t <= t_release]
    check(flagged and all(flagged), f"kEstop on every drive of {len(flagged)} ticks")
    check(after and min(after) > 0.005, f"drives again after the release "
          f"(min {1e3 * min(after or [0]):.1f} mm/s)")


if __name__ == "__main__":
    sys.exit(main())
