#!/usr/bin/env python3
"""Checks a recorded cascade run (cascade_sim_test.sh) against the issue's criteria.

Bounds come from the spec, not from the run: distance within 1 %, heading within 5 %,
plan zero within the teleop stale timeout 0.5 s (config/planar_control.yaml, the stop ramp
ends by it), drivetrain hold 20 ms (config/drivetrain.yaml) plus one 2 ms tick."""
import csv
import math
import sys

TICK_S = 0.002
TELEOP_TIMEOUT_S = 0.5
STOP_DECEL_M_S2 = 0.2  # planar_control.yaml stop_linear_decel_m_s2
SETPOINT_TIMEOUT_S = 0.020
DRIVE_SPEED_M_S = 0.02
REST_SPEED_M_S = 1e-4  # "at rest" in the reports: 0.5 % of the drive speed


def load(path):
    with open(path) as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def check_mission(d):
    truth = load(f"{d}/truth.csv")
    cmd = load(f"{d}/cmd.csv")
    if len(truth) < 1000:
        fail(f"only {len(truth)} truth samples")
    first, last = truth[0], truth[-1]
    dist = math.hypot(last["plane_x_m"] - first["plane_x_m"], last["plane_y_m"] - first["plane_y_m"])
    heading = last["yaw_rad"] - first["yaw_rad"]
    dist_err = (dist - 0.300) / 0.300
    head_err = (heading - math.pi / 2) / (math.pi / 2)
    print(f"distance {dist * 1e3:.2f} mm (error {100 * dist_err:+.2f} %), "
          f"heading {math.degrees(heading):.2f} deg (error {100 * head_err:+.2f} %)")
    ok = True
    if abs(dist_err) > 0.01:
        print("FAIL: distance not within 1 % of 300 mm")
        ok = False
    if abs(head_err) > 0.05:
        print("FAIL: heading not within 5 % of 90 deg")
        ok = False
    # At rest when the mission ends: over the last 0.5 s of simulated time the pose does
    # not move (judged from the pose: the truth's yaw_rate field can hold a small value
    # while the yaw itself stands still) and every motor target is zero.
    t_end = last["utime"]
    tail = [r for r in truth if r["utime"] >= t_end - 500000]
    moved = math.hypot(tail[-1]["plane_x_m"] - tail[0]["plane_x_m"],
                       tail[-1]["plane_y_m"] - tail[0]["plane_y_m"])
    turned = abs(tail[-1]["yaw_rad"] - tail[0]["yaw_rad"])
    vmax = max(abs(r["speed_m_s"]) for r in tail)
    cmax = max(max(abs(r[f"v{i}"]) for i in range(4)) for r in cmd if r["utime"] >= t_end - 500000)
    print(f"last 0.5 s: moved {moved * 1e3:.4f} mm, turned {math.degrees(turned):.4f} deg, "
          f"|speed| <= {vmax * 1e3:.4f} mm/s, |motor cmd| <= {cmax:.4f} rad/s")
    # 0.1 mm and 0.05 deg in 0.5 s: under 0.2 mm/s and 0.1 deg/s, against 20 mm/s and
    # 11.5 deg/s while moving.
    if moved > 1e-4 or turned > math.radians(0.05) or vmax > 1e-3 or cmax != 0.0:
        print("FAIL: robot not at rest at the end of the mission")
        ok = False
    if not ok:
        sys.exit(1)


def mean(xs):
    return sum(xs) / len(xs)


def check_speed_output(d):
    """Thesis Table 3.1 No.1: on an even surface the robot's absolute speed v_x agrees with
    the output speeds v_f, v_b (the encoders' rim speeds). Steady windows of each segment
    (2 s after the speed change to 1 s before the next), against the command and each other.
    Bound 1 %: the simulator's slip on a flat plate is far below it (< 0.5 % on the whole
    reference track, issue 4)."""
    truth = load(f"{d}/truth.csv")
    wheel = load(f"{d}/wheel.csv")
    t0 = truth[0]["utime"]
    ok = True
    for v_cmd, a, b in ((0.02, 2.0, 9.0), (0.01, 12.0, 19.0)):
        win = lambda r: a <= (r["utime"] - t0) / 1e6 <= b
        vx = mean([r["speed_m_s"] for r in truth if win(r)])
        vf = mean([(r["s0"] + r["s1"]) / 2 for r in wheel if win(r)])
        vb = mean([(r["s2"] + r["s3"]) / 2 for r in wheel if win(r)])
        print(f"command {v_cmd * 1e3:.1f} mm/s: v_x {vx * 1e3:.3f}, v_f {vf * 1e3:.3f}, "
              f"v_b {vb * 1e3:.3f} mm/s")
        for name, v in (("v_x vs command", vx / v_cmd), ("v_f vs v_x", vf / vx),
                        ("v_b vs v_x", vb / vx)):
            if abs(v - 1.0) > 0.01:
                print(f"FAIL: {name} off by {100 * (v - 1):+.2f} %")
                ok = False
    if not ok:
        sys.exit(1)


def check_teleop_dies(d):
    teleop = load(f"{d}/teleop.csv")
    plan = load(f"{d}/plan.csv")
    truth = load(f"{d}/truth.csv")
    last_cmd = max(r["utime"] for r in teleop)  # tick-clock stamps (--clock ticks)
    end = max(r["utime"] for r in truth)
    if end - last_cmd < 1e6 * (TELEOP_TIMEOUT_S + 0.5):
        fail(f"the teleop outlived the run (last command {(end - last_cmd) / 1e6:.3f} s before "
             f"its end): killed too late to judge the stop")
    # Planar control stamps arrival with the newest tick, in lockstep the tick the last
    # command answers. The stop ramp ends by the stale timeout: it starts once the command's
    # age plus the ramp time from the current speed reaches the timeout.
    ramp_s = DRIVE_SPEED_M_S / STOP_DECEL_M_S2
    bound = last_cmd + 1e6 * TELEOP_TIMEOUT_S
    after = [r for r in plan if r["utime"] > last_cmd]
    zero = [r for r in after if all(r[f"s{i}"] == 0.0 for i in range(4))]
    if not zero:
        fail("plan never went to zero after the teleop died")
    t_zero = zero[0]["utime"]
    ramp_start = last_cmd + 1e6 * (TELEOP_TIMEOUT_S - ramp_s)
    moving_before = [r for r in after if r["utime"] <= ramp_start
                     and r["s0"] < DRIVE_SPEED_M_S - 1e-12]
    print(f"teleop last command at {last_cmd / 1e6:.3f} s; plan zero after "
          f"{(t_zero - last_cmd) / 1e3:.1f} ms (bound: the stale timeout "
          f"{TELEOP_TIMEOUT_S * 1e3:.0f} ms; the ramp of {ramp_s * 1e3:.0f} ms need not start "
          f"before {(ramp_start - last_cmd) / 1e3:.0f} ms)")
    if moving_before:
        fail(f"plan slowed before the stop ramp had to start ({len(moving_before)} ticks)")
    if t_zero > bound:
        fail("plan did not reach zero within the stale timeout of the last command")
    moved_after = [r for r in after if r["utime"] > t_zero
                   and any(r[f"s{i}"] != 0.0 for i in range(4))]
    if moved_after:
        fail(f"plan not zero after it reached zero ({len(moved_after)} ticks)")
    # When the simulated robot comes to rest (ground truth): the first sample from which on
    # |speed| stays within REST_SPEED_M_S, with the motion that is left after it.
    tail = [r for r in truth if r["utime"] >= last_cmd]
    i_rest = len(tail)
    while i_rest > 0 and abs(tail[i_rest - 1]["speed_m_s"]) <= REST_SPEED_M_S:
        i_rest -= 1
    if i_rest == len(tail):
        fail("robot never at rest after the teleop died")
    rest, end = tail[i_rest], tail[-1]
    moved = math.hypot(end["plane_x_m"] - rest["plane_x_m"], end["plane_y_m"] - rest["plane_y_m"])
    turned = abs(end["yaw_rad"] - rest["yaw_rad"])
    print(f"robot at rest (|speed| <= {REST_SPEED_M_S * 1e3:.1f} mm/s from then on, ground truth) "
          f"{(rest['utime'] - last_cmd) / 1e3:.1f} ms after the last command, "
          f"{(rest['utime'] - t_zero) / 1e3:.1f} ms after the zero plan; then moved "
          f"{moved * 1e3:.4f} mm, turned {math.degrees(turned):.4f} deg by the end of the run "
          f"({(end['utime'] - rest['utime']) / 1e3:.0f} ms later)")
    rest = [r for r in truth if r["utime"] >= t_zero + 300000]
    if not rest:
        fail("run too short after the stop")
    vmax = max(abs(r["speed_m_s"]) for r in rest)
    print(f"robot speed 0.3 s after the zero plan: <= {vmax * 1e3:.3f} mm/s")
    if vmax > 1e-3:
        fail("robot not at rest")


def check_planar_dies(d):
    plan = load(f"{d}/plan.csv")
    cmd = load(f"{d}/cmd.csv")
    last_plan = max(r["utime"] for r in plan)
    holds = [r for r in cmd if r["utime"] > last_plan and r["enable"] == 0.0]
    if not holds:
        fail("drivetrain never held after planar control died")
    first = holds[0]
    delay_ms = (first["utime"] - last_plan) / 1e3
    bound_ms = 1e3 * (SETPOINT_TIMEOUT_S + TICK_S)
    print(f"last plan at {last_plan / 1e6:.3f} s; first hold command {delay_ms:.1f} ms later "
          f"(bound {bound_ms:.1f} ms), motor targets {[first[f'v{i}'] for i in range(4)]}")
    if not (1e3 * SETPOINT_TIMEOUT_S < delay_ms <= bound_ms + 1e-6):
        fail("hold not within (20 ms, 20 ms + one tick]")
    if any(first[f"v{i}"] != 0.0 for i in range(4)):
        fail("hold command is not zero")
    later = [r for r in cmd if r["utime"] > first["utime"]]
    if any(r["enable"] != 0.0 or any(r[f"v{i}"] != 0.0 for i in range(4)) for r in later):
        fail("a non-zero command followed the hold")


def main():
    scenario, d = sys.argv[1], sys.argv[2]
    {"mission": check_mission, "speed_output": check_speed_output,
     "teleop_dies": check_teleop_dies,
     "planar_dies": check_planar_dies}[scenario](d)
    print("PASS", scenario)


if __name__ == "__main__":
    main()
