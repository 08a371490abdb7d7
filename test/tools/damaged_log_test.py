#!/usr/bin/env python3
"""./occ report and ./occ replay stop at a damaged log: a truncated payload, a truncated
event header, a broken sync word in the middle, a short payload (a data length running
into the next event), and a channel or data length out of range. Each exits 1 with an
error naming the file, the event and its byte offset, and prints no report and no
"identical" verdict on the intact prefix. Also: tools/occlog.py check_log passes the
intact log and reads it as the lcm bindings do.

In ctest as damaged_log_stops_report_and_replay (test/tools/CMakeLists.txt):
  .venv/bin/python test/tools/damaged_log_test.py BUILD
BUILD gives the generated Python message types (BUILD/lcmtypes). No node is started: the
replay of an intact run runs a stand-in occ_launch that copies a log as the replay's
recording (to check that a damaged recording of the replay gets no verdict either).
"""
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import occlog  # noqa: E402

TICKS = 20
STUB_LAUNCH = """#!/bin/sh
# Stand-in for occ_launch GRAPH --run-dir OUT ...: the replay's recording is a given log.
cp "$OCC_TEST_REPLAY_LOG" "$3/run.lcmlog"
touch "$3/launched"
"""


def write_log(path, build):
    """A small log of real OCC messages, 20 ticks of a control graph's channels."""
    import lcm
    occ = occlog.import_types(build)
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for seq in range(TICKS):
        utime = 1_000_000 + 10_000 * seq
        state = occ.motor_state_t()
        state.utime, state.seq, state.velocity_rad_s = utime, seq, [0.1 * seq] * 4
        log.write_event(utime, "OCC_MOTOR_STATE", state.encode())
        wheel = occ.wheel_state_t()
        wheel.utime, wheel.seq, wheel.valid = utime, seq, [True] * 4
        log.write_event(utime, "OCC_WHEEL_STATE", wheel.encode())
        plan = occ.wheel_speeds_t()
        plan.utime, plan.seq, plan.stage, plan.enable = utime, seq, "plan", True
        log.write_event(utime, "OCC_WHEEL_PLAN", plan.encode())
        cmd = occ.motor_cmd_t()
        cmd.utime, cmd.seq, cmd.velocity_rad_s, cmd.enable = utime, seq, [0.2 * seq] * 4, True
        log.write_event(utime, "OCC_MOTOR_CMD", cmd.encode())
        if seq % 5 == 0:
            health = occ.health_t()
            health.utime, health.node, health.state = utime, "drivetrain", "running"
            log.write_event(utime, "OCC_HEALTH", health.encode())
    log.close()


def offsets(data):
    """[(offset, channel length, data length)] of the events of an intact log."""
    out, at = [], 0
    while at < len(data):
        _, _, _, channel_len, data_len = occlog.HEADER.unpack_from(data, at)
        out.append((at, channel_len, data_len))
        at += occlog.HEADER.size + channel_len + data_len
    return out


def damages(data):
    """{name: (damaged bytes, event index, byte offset, what the error must say)}."""
    events = offsets(data)
    k = len(events) // 2  # an event in the middle of the log
    at, channel_len, data_len = events[k]
    payload = at + occlog.HEADER.size + channel_len

    def patched(where, fmt, value):
        b = bytearray(data)
        struct.pack_into(fmt, b, where, value)
        return bytes(b)

    return {
        "truncated_payload": (data[:payload + data_len // 2], k, at,
                              f"truncated payload ({data_len // 2} of {data_len} bytes)"),
        "truncated_header": (data[:at + 12], k, at, "truncated event header (12 of 28 bytes)"),
        "broken_sync_word": (patched(at, ">I", 0x12A1DA01), k, at,
                             "bad sync word 0x12a1da01 (expected 0xeda1da01)"),
        "short_payload": (patched(at + 24, ">i", data_len + 20), k, at,
                          f"short payload ({data_len} of {data_len + 20} bytes)"),
        "channel_length": (patched(at + 20, ">i", 5000), k, at, "channel length 5000 out of range"),
        "negative_data_length": (patched(at + 24, ">i", -1), k, at, "data length -1 out of range"),
    }


def check_intact(log, build):
    """check_log passes the intact log and agrees with the lcm bindings, event by event."""
    import lcm
    assert occlog.check_log(log) == TICKS * 4 + TICKS // 5, occlog.check_log(log)
    theirs = [(e.channel, e.timestamp, e.data) for e in lcm.EventLog(str(log), "r")]
    ours = [(c, t, d) for _, c, t, d in occlog.events(log)]
    assert ours == theirs, "occlog.events reads the intact log otherwise than lcm.EventLog"
    assert len(list(occlog.read_log(log, build))) == len(theirs)
    empty = log.parent / "empty.lcmlog"
    empty.write_bytes(b"")
    assert occlog.check_log(empty) == 0
    print(f"ok: check_log passes the intact log ({len(theirs)} events) and an empty one")


def run_folder(path, log_bytes, control_bytes=None):
    shutil.rmtree(path, ignore_errors=True)
    path.mkdir(parents=True)
    (path / "run.json").write_text(json.dumps({"nodes": {
        "sim": ["occ_sim", "--track", "sim/tracks/concave_135.yaml"],
        "drivetrain": ["occ_drivetrain", "--config", "config/drivetrain.yaml"]}}))
    (path / "run.lcmlog").write_bytes(log_bytes)
    if control_bytes is not None:
        (path / "control.lcmlog").write_bytes(control_bytes)
    return path


def tool(name, *args, env=None):
    """Runs tools/NAME.py as ./occ NAME does; returns (exit code, stdout + stderr)."""
    p = subprocess.run([sys.executable, str(ROOT / "tools" / f"{name}.py"), *map(str, args)],
                       capture_output=True, text=True, cwd=ROOT, env=env)
    return p.returncode, p.stdout + p.stderr


def expect_stopped(name, rc, out, damaged, index, offset, what):
    where = f"{damaged}: event {index} at byte offset {offset}: {what}"
    assert rc == 1, f"{name}: exit {rc}, expected 1:\n{out}"
    assert "error: " + where in out, f"{name}: '{where}' not named:\n{out}"
    for verdict in ("identical", "# OCC run summary", "[report]", "DIFFERENT", "INCOMPLETE"):
        assert verdict not in out, f"{name}: printed '{verdict}' on a damaged log:\n{out}"
    print(f"ok: {name}: {out.strip().splitlines()[-1]}")


def check_report(tmp, build, intact, name, damage):
    """./occ report RUN... with the second run's log damaged: nothing measured or written."""
    data, index, offset, what = damage
    first = run_folder(tmp / "report" / "first", intact)
    second = run_folder(tmp / "report" / "second", data)
    rc, out = tool("report", "--build", build, first, second)
    expect_stopped(f"report, {name}", rc, out, second / "run.lcmlog", index, offset, what)
    written = [p.name for p in (tmp / "report").rglob("*") if p.is_file()
               and p.name not in ("run.json", "run.lcmlog")]
    assert not written, f"report, {name}: wrote {written} before stopping"


def check_replay_inputs(tmp, fake, intact, name, damage):
    """./occ replay RUN with a damaged log among the run's: nothing replayed."""
    data, index, offset, what = damage
    cases = [("run.lcmlog", data, None)]  # played and compared
    if name in ("broken_sync_word", "truncated_payload"):
        cases += [("control.lcmlog", intact, data),  # played and compared
                  ("run.lcmlog", data, intact)]  # neither played nor compared: refused too
    for damaged, run_log, control_log in cases:
        run = run_folder(tmp / "replay", run_log, control_log)
        rc, out = tool("replay", "--build", fake, "--lcm-bin", "/nonexistent", run)
        expect_stopped(f"replay, {name} in {damaged}", rc, out, run / damaged, index, offset, what)
        assert not (run / "replay").exists(), f"replay, {name}: a replay was started"


def fake_build(tmp, build):
    """A build folder with BUILD's message types and the stand-in occ_launch: a replay that
    should not start runs no node, even if the check were lost."""
    fake = tmp / "fake_build"
    (fake / "bin").mkdir(parents=True)
    (fake / "lcmtypes").symlink_to(Path(build).resolve() / "lcmtypes")
    launch = fake / "bin" / "occ_launch"
    launch.write_text(STUB_LAUNCH)
    launch.chmod(0o755)
    return fake


def check_replay_recording(tmp, fake, intact, damage):
    """./occ replay of an intact run whose replay recorded a damaged log: no verdict (and,
    with an intact recording, the stand-in launcher's replay is judged identical)."""
    given = tmp / "given.lcmlog"
    env = dict(os.environ, OCC_TEST_REPLAY_LOG=str(given))
    run = run_folder(tmp / "replay", intact)
    given.write_bytes(intact)
    rc, out = tool("replay", "--build", fake, "--lcm-bin", "/nonexistent", run, env=env)
    assert rc == 0 and "identical: 20 ticks" in out, f"intact replay: exit {rc}:\n{out}"
    print(f"ok: replay of an intact recording: {out.strip().splitlines()[-1]}")
    data, index, offset, what = damage
    run = run_folder(tmp / "replay", intact)
    given.write_bytes(data)
    rc, out = tool("replay", "--build", fake, "--lcm-bin", "/nonexistent", run, env=env)
    assert (run / "replay" / "launched").exists(), "the stand-in replay did not run"
    expect_stopped("replay, damaged recording of the replay", rc, out,
                   run / "replay" / "run.lcmlog", index, offset, what)


def main():
    build = sys.argv[1]
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        log = tmp / "intact.lcmlog"
        write_log(log, build)
        check_intact(log, build)
        intact = log.read_bytes()
        fake = fake_build(tmp, build)
        all_damages = damages(intact)
        for name, (data, index, offset, what) in all_damages.items():
            bad = tmp / f"{name}.lcmlog"
            bad.write_bytes(data)
            for read in (occlog.check_log, lambda p: list(occlog.read_log(p, build))):
                try:
                    read(bad)
                    raise AssertionError(f"{name}: read without an error")
                except occlog.LogDamaged as e:
                    assert (e.index, e.offset) == (index, offset) and what in str(e), str(e)
            check_report(tmp, build, intact, name, all_damages[name])
            check_replay_inputs(tmp, fake, intact, name, all_damages[name])
        check_replay_recording(tmp, fake, intact, all_damages["short_payload"])
    print("ok: every damaged log stopped ./occ report and ./occ replay")
    return 0


if __name__ == "__main__":
    sys.exit(main())
