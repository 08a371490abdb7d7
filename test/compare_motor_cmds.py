"""Compares the motor commands (OCC_MOTOR_CMD) of two recorded runs tick by tick, by seq.

Usage: compare_motor_cmds.py BUILD_DIR LOG_A LOG_B
Exit 0 iff every tick recorded in both logs carries the same command (all fields, exact)
and the recorder dropped few ticks (a tick missing from one log is counted apart).
"""
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tools"))
import occlog  # noqa: E402

MAX_UNMATCHED_FRACTION = 0.01  # recorder drops (docs/DESIGN.md: the recorder hears every channel)


def commands(path, build_dir):
    out = {}
    for _, _, msg in occlog.read_log(path, build_dir, channels={"OCC_MOTOR_CMD"}):
        # A tick can carry a hold command and then the cascade's; keep them in order.
        out.setdefault(msg.seq, []).append(
            (msg.utime, tuple(msg.velocity_rad_s), bool(msg.enable)))
    return out


def main():
    build_dir, log_a, log_b = sys.argv[1:4]
    a, b = commands(log_a, build_dir), commands(log_b, build_dir)
    both = sorted(set(a) & set(b))
    unmatched = len(set(a) ^ set(b))
    differ = [s for s in both if a[s] != b[s]]
    print(f"{len(a)} ticks in {log_a}, {len(b)} in {log_b}: {len(both)} in both, "
          f"{len(differ)} different, {unmatched} recorded in one log only")
    for s in differ[:5]:
        print(f"  seq {s}:\n    {a[s]}\n    {b[s]}")
    if not both:
        print("FAIL: no common ticks")
        return 1
    if differ:
        print("FAIL: the motor commands differ")
        return 1
    if unmatched > MAX_UNMATCHED_FRACTION * max(len(a), len(b)):
        print("FAIL: too many ticks recorded in one log only")
        return 1
    moving = sum(1 for s in both if any(abs(v) > 1e-6 for v in a[s][-1][1]))
    print(f"identical ({moving} ticks with the motors commanded to turn)")
    return 0 if moving > 0 else 1


if __name__ == "__main__":
    sys.exit(main())
