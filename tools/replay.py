#!/usr/bin/env python3
"""occ replay: re-run the control nodes of a recorded run on its recorded inputs.

Plays the inputs of a log (motor state, teleop, obstacle announcements) with the real
lcm-logplayer into a fresh graph of the run's control nodes only (no simulator, no
bridge) in a private network namespace, records what the nodes publish, and compares it
with the logged outputs tick by tick. The nodes are deterministic functions of their
inputs, so set-points and commands must be identical; otherwise the first differing
tick, channel and field are reported.

The player has no back-pressure: after a stall it sends a burst. Each node therefore
runs with a deep subscription queue (--lcm-queue) so that it handles every input, and the
lockstep graphs' nodes wait for their tick's inputs (config/graphs/sim.yaml), so that the
order in which a burst reaches them does not change what they compute.

A recording that lost inputs cannot be reproduced: it is refused before anything is
replayed. lcm-logger drops messages on a busy machine (its one subscription's queue holds
30 messages, three ticks of a lockstep run); ./occ launch therefore also records the
channels a replay plays and compares with occ_record, whose queue holds seconds of them
(control.lcmlog beside run.lcmlog). That log is played and compared when present, for
the recorded run and for the replay's own recording; runs recorded before it have
inputs.lcmlog (the inputs only) or only run.lcmlog. --inputs names another log to play.

Every log it reads (the run's, the one it plays, the replay's own recording) is checked
whole first (tools/occlog.py check_log): a damaged one (truncated, a broken sync word, a
length running into the next event) stops it with an error naming the file, the event and
its byte offset, and no verdict.

Usage: ./occ replay RUN_DIR_OR_LOG [--inputs LOG] [--speed S] [--out DIR]
Exit: 0 identical, 1 different or a damaged log, 2 bad input, 3 the recording lost inputs
(record again).
"""
import argparse
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import yaml

sys.path.insert(0, str(Path(__file__).resolve().parent))
import occlog  # noqa: E402

INPUTS = ["OCC_MOTOR_STATE", "OCC_TELEOP", "OCC_OBSTACLE"]
OUTPUTS = ["OCC_WHEEL_STATE", "OCC_WHEEL_PLAN", "OCC_WHEEL_FF", "OCC_WHEEL_FB",
           "OCC_MOTOR_CMD", "OCC_FF_STATUS", "OCC_FB_STATUS"]
NOT_CONTROL = ("sim", "teleop", "motor_bridge", "can_emulator")
# Subscription queue of the replayed nodes: a burst after a stall of up to seconds.
REPLAY_QUEUE = 1000


# The binaries a replay may start: a run.json is data, so a crafted run folder must not be
# able to make the replay run any other program, or pass it a variable or a split word.
CONTROL_BINARIES = ("occ_drivetrain", "occ_planar_control", "occ_feedforward", "occ_feedback",
                    "occ_composed")
NODE_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")


def control_nodes(run_info, build):
    """The recorded run's control nodes, in start order: argv with argv[0] this build's binary.

    Raises ValueError naming a node whose binary is not a control node's, whose name is not a
    plain word, or one of whose arguments holds whitespace or '${'."""
    nodes = {}
    for name, argv in run_info["nodes"].items():
        binary = Path(argv[0]).name
        if name in NOT_CONTROL or binary in ("occ_sim", "occ_teleop", "occ_motor_bridge",
                                             "lcm-logger", "occ_record"):
            continue
        if binary not in CONTROL_BINARIES:
            raise ValueError(f"node {name!r}: {argv[0]!r} is not a control node's binary "
                             f"({', '.join(CONTROL_BINARIES)})")
        if not NODE_NAME.match(name):
            raise ValueError(f"node {name!r}: not a plain node name")
        for a in argv[1:]:
            if "${" in a or any(c.isspace() for c in a):
                raise ValueError(f"node {name!r}: argument {a!r} holds whitespace or '${{'")
        argv = [str((Path(build) / "bin" / binary).resolve())] + list(argv[1:])
        nodes[name] = argv if "--lcm-queue" in argv else argv + ["--lcm-queue", str(REPLAY_QUEUE)]
    return nodes


def write_graph(path, nodes, log, speed, logplayer):
    """The replay's graph, written with a YAML emitter (no value is spliced into YAML text)."""
    for word in (str(logplayer), str(log)):
        if "${" in word or any(c.isspace() for c in word):
            raise ValueError(f"{word!r} holds whitespace or '${{': not usable in a graph command")
    regexp = "^(" + "|".join(INPUTS) + ")$"
    graph = {"name": "replay", "record": True,
             "nodes": [{"name": name, "command": " ".join(argv)} for name, argv in nodes.items()]}
    graph["nodes"].append({
        "name": "logplayer",
        "command": f"{logplayer} --speed={speed} --regexp={regexp} {log}",
        "wait_ready": False,
        "check": False,  # a third-party binary: no --check
        # Recorded motor states must never reach a real robot: isolate like a simulator.
        "simulator": True,
        "ends_graph": True})
    path.write_text("# Written by occ replay.\n" + yaml.safe_dump(graph, sort_keys=False))


def lost_inputs(log, build):
    """What the recording lost of the inputs a replay plays, as text lines (none: complete).

    Motor-state ticks must be consecutive; a tick-clock teleop (one whose commands carry
    tick utimes) answers every tick from its first command to its last; announcements
    carry each sender's own consecutive counter."""
    ticks, teleops, obstacles = [], set(), {}
    for channel, _, msg in occlog.read_log(log, build, set(INPUTS)):
        if channel == "OCC_MOTOR_STATE":
            ticks.append((msg.seq, msg.utime))
        elif channel == "OCC_TELEOP":
            teleops.add(msg.utime)
        else:
            obstacles.setdefault(msg.source, []).append(msg.seq)
    lost = []
    seqs = [s for s, _ in ticks]
    gaps = [(a, b) for a, b in zip(seqs, seqs[1:]) if b != a + 1]
    if gaps:
        lost.append(f"OCC_MOTOR_STATE: {sum(b - a - 1 for a, b in gaps)} ticks missing, the first "
                    f"after seq {gaps[0][0]}")
    utimes = [u for _, u in ticks]
    if teleops and sum(u in teleops for u in utimes) > len(teleops) // 2:  # tick-clock teleop
        answered = [u for u in utimes if min(teleops) <= u <= max(teleops)]
        missing = [u for u in answered if u not in teleops]
        if missing:
            lost.append(f"OCC_TELEOP: the commands of {len(missing)} ticks missing, the first "
                        f"for utime {missing[0]}")
    for source, s in obstacles.items():
        if any(b != a + 1 for a, b in zip(s, s[1:])):
            lost.append(f"OCC_OBSTACLE: announcements of '{source}' missing (seqs {s})")
    return lost


def recording_of(run_dir, full_log):
    """The log to compare a run's outputs from: its control.lcmlog (occ_record, which keeps
    up on a busy machine) when present, else its full recording."""
    control = run_dir / "control.lcmlog"
    return control if control.is_file() else full_log


def by_seq(log, build):
    """({channel: {seq: message}} for the output channels, the first message per seq;
    {node: its last health_t})."""
    out, health = {c: {} for c in OUTPUTS}, {}
    for channel, _, msg in occlog.read_log(log, build, set(OUTPUTS) | {"OCC_HEALTH"}):
        if channel == "OCC_HEALTH":
            health[msg.node] = msg
        else:
            out[channel].setdefault(msg.seq, msg)
    return out, health


def first_difference(a, b):
    fa, fb = occlog.fields(a), occlog.fields(b)
    for key in fa:
        va, vb = fa[key], fb[key]
        if isinstance(va, (list, tuple)):
            for i, (x, y) in enumerate(zip(va, vb)):
                if x != y and not (isinstance(x, float) and math.isnan(x) and math.isnan(y)):
                    return f"{key}[{i}]: {x!r} != {y!r}"
        elif va != vb:
            return f"{key}: {va!r} != {vb!r}"
    return None


def compare(original, replayed):
    """Returns (ticks compared, ticks not in the replay's recording, first difference).

    Every message of every output channel of a tick is compared field by field. A tick
    whose messages are not all in the replay's recording is counted apart: a recorder
    on a busy machine can drop bursts of messages (the nodes did not: the original run's
    simulator saw every command), and a missing message says nothing about values."""
    compared, missing = 0, 0
    for seq in sorted(original["OCC_MOTOR_CMD"]):
        pairs = [(c, original[c][seq], replayed[c].get(seq)) for c in OUTPUTS if seq in original[c]]
        if any(b is None for _, _, b in pairs):
            missing += 1
            continue
        for channel, a, b in pairs:
            diff = first_difference(a, b)
            if diff:
                return compared, missing, (seq, channel, diff)
        compared += 1
    return compared, missing, None


def damaged(error):
    """A damaged or unreadable log (occlog.LogDamaged names the file, event and byte offset)
    fails the replay with exit 1, as a run that failed (README, exit codes): nothing is
    replayed from it, and no verdict is given on what could be read of it."""
    print(f"occ replay: error: {error}", file=sys.stderr)
    return 1


def check_logs(logs):
    """Raises occlog.LogDamaged (or OSError) for the first damaged log of `logs`."""
    for log in dict.fromkeys(logs):  # each once, in order
        occlog.check_log(log)


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="run folder (with run.json and run.lcmlog) or its run.lcmlog")
    p.add_argument("--inputs", help="log to play the inputs from (default: the run's log), e.g. "
                   "one recorded apart by lcm-logger --channel")
    p.add_argument("--speed", type=float, default=1.0, help="lcm-logplayer speed multiplier")
    p.add_argument("--out", help="folder for the replay's logs (default RUN/replay)")
    p.add_argument("--build", default="build/default", help="build folder")
    p.add_argument("--lcm-bin", required=True, help="folder of the lcm wheel's binaries")
    return p.parse_args()


def locate(args):
    """(run folder, its log, control nodes, log to compare, log to play), or the exit code
    of a refusal (its message printed)."""
    run = Path(args.run)
    run_dir = run.parent if run.is_file() else run
    log = run if run.is_file() else run / "run.lcmlog"
    info_file = run_dir / "run.json"
    if not log.is_file() or not info_file.is_file():
        print(f"occ replay: {run_dir} needs run.lcmlog and run.json (recorded by ./occ launch)",
              file=sys.stderr)
        return 2
    try:
        nodes = control_nodes(json.loads(info_file.read_text()), args.build)
    except (ValueError, KeyError, TypeError, IndexError) as e:
        print(f"occ replay: {info_file}: {e}", file=sys.stderr)
        return 2
    if not nodes:
        print(f"occ replay: {info_file} lists no control nodes", file=sys.stderr)
        return 2
    # ./occ launch records the replay's channels apart as well (control.lcmlog; before it,
    # the inputs only: inputs.lcmlog): that log keeps up where the full one drops messages
    # on a busy machine.
    control = recording_of(run_dir, log)
    apart = [f for f in (run_dir / "control.lcmlog", run_dir / "inputs.lcmlog") if f.is_file()]
    inputs = Path(args.inputs) if args.inputs else (apart[0] if apart else log)
    if not inputs.is_file():
        print(f"occ replay: no input log {inputs}", file=sys.stderr)
        return 2
    return run_dir, log, nodes, control, inputs


def verdict(control, out, nodes, build):
    """Compares the recorded outputs (`control`) with the replay's recording in `out` and
    prints the verdict; returns the exit code. Every log of the replay is checked first."""
    replay_logs = [f for f in (out / "run.lcmlog", out / "control.lcmlog") if f.is_file()]
    try:
        check_logs(replay_logs)
        original, _ = by_seq(control, build)
        replayed, nodes_health = by_seq(recording_of(out, out / "run.lcmlog"), build)
    except (OSError, ValueError) as e:
        return damaged(e)
    compared, missing, first = compare(original, replayed)
    print("[replay] the replayed nodes: " + "; ".join(
        f"{n} dropped {h.dropped} stale {h.stale} rejected {h.rejected}"
        for n, h in nodes_health.items() if n in nodes))
    if first:
        seq, channel, diff = first
        print(f"[replay] DIFFERENT at tick seq {seq}, channel {channel}, {diff} "
              f"({compared} ticks identical before it)")
        return 1
    total = compared + missing
    if total == 0 or missing > 0.05 * total:
        print(f"[replay] INCOMPLETE: {missing} of {total} ticks are not in the replay's recording "
              f"(replay slower with --speed, or on a quieter machine)")
        return 1
    counts = ", ".join(f"{c} {len(original[c])}" for c in OUTPUTS if original[c])
    print(f"[replay] identical: {compared} ticks, every output field equal ({counts}); "
          f"{missing} ticks not in the replay's recording, not compared")
    return 0


def main():
    args = parse_args()
    found = locate(args)
    if isinstance(found, int):
        return found
    run_dir, log, nodes, control, inputs = found
    # Every log the replay reads is checked whole before anything is played or printed:
    # lcm-logplayer stops quietly at damage, so a damaged input would replay as its prefix.
    try:
        check_logs([log, control, inputs])
        lost = lost_inputs(inputs, args.build)
    except (OSError, ValueError) as e:
        return damaged(e)
    if lost:
        print(f"occ replay: {inputs} lost inputs, so the run cannot be reproduced (a recorder "
              f"drops messages on a busy machine: record again):\n  "
              + "\n  ".join(lost), file=sys.stderr)
        return 3
    out = Path(args.out) if args.out else run_dir / "replay"
    out.mkdir(parents=True, exist_ok=True)
    graph = out / "replay_graph.yaml"
    try:
        write_graph(graph, nodes, inputs.resolve(), args.speed,
                    Path(args.lcm_bin) / "lcm-logplayer")
    except ValueError as e:
        print(f"occ replay: {e}", file=sys.stderr)
        return 2
    print(f"[replay] {len(nodes)} control nodes ({', '.join(nodes)}) on the inputs of {inputs}")
    launch = [str(Path(args.build) / "bin" / "occ_launch"), str(graph), "--run-dir", str(out),
              "--status-interval-s", "0"]
    rc = subprocess.run(launch, stdout=subprocess.DEVNULL).returncode
    if rc != 0:
        print(f"occ replay: the replay graph failed (exit {rc}); logs in {out}", file=sys.stderr)
        return 1
    return verdict(control, out, nodes, args.build)


if __name__ == "__main__":
    sys.exit(main())
