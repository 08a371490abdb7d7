"""The measures of a run without a simulator (the robot graph on real or emulated drives).

Everything comes from the recording, read with occlog.read_log; times are the log's
receive stamps, in seconds from the first motor state (the messages' own utime fields mix
wall clock and, for OCC_CAN_STATUS, the bridge's monotonic clock). No ground truth: no
slip, no spring torque, no edge window from a track. tools/report.py calls `measure`,
`markdown` and `plot`.
"""
import json
import statistics
from pathlib import Path

import occlog

K_ESTOP = 1 << 10  # src/common/motor_status.h kEstop
USABLE_BAD = (1 << 1) | (1 << 2) | (1 << 8)  # kFault, kHeartbeatLost, kNoData
K_ENABLED = 1 << 0
MOTORS = ["FL", "FR", "RR", "RL"]
STEADY_SETTLE_S = 0.5  # as robot_graph_test.py's drive check: 0.5 s to settle
PLATEAU_TOL = 1e-3  # a command within 0.1 % of its plateau is at it (ibid.)
HEALTH_GAP_S = 0.5  # health is published at 10 Hz: a longer silence is counted


def robot_constants(info):
    """Wheel radius, gear ratio, motor signs and the torque gain k_t x gear x efficiency
    (drivetrain::ModelFromRobot) from the robot file the run's nodes were given."""
    import yaml
    path = "config/robot.yaml"
    for argv in info["nodes"].values():
        if "--robot" in argv:
            path = argv[argv.index("--robot") + 1]
            break
    robot = yaml.safe_load(Path(path).read_text())
    gear = robot["gear_ratio"]
    return {"robot_file": path, "wheel_radius_m": robot["geometry"]["wheel_radius_m"],
            "gear_ratio": gear, "motor_sign": robot["motor_sign"],
            "torque_gain_nm_a": robot["motor"]["torque_constant_nm_a"] * gear
            * robot["gear_efficiency"]}


def read(run_dir, build):
    """The log's messages by channel: lists of (time [s], message)."""
    by = {ch: [] for ch in occlog.CHANNEL_TYPES}
    for channel, stamp, msg in occlog.read_log(run_dir / "run.lcmlog", build):
        by[channel].append((stamp / 1e6, msg))
    t0 = by["OCC_MOTOR_STATE"][0][0] if by["OCC_MOTOR_STATE"] else 0.0
    return {ch: [(t - t0, m) for t, m in v] for ch, v in by.items()}


def ticks(log, c):
    """Per motor-state tick: time, wheel travel [m] and rim speed [m/s] (positive =
    forward), wheel torque from current [N m] (wheel_state_t.torque_nm's relation), status,
    and the command that applies to it: the OCC_MOTOR_CMD of seq k answers tick k and is
    applied at tick k+1 (matched by seq, received within 0.1 s: seq restarts with the bridge)."""
    cmds = {}
    for t, m in log["OCC_MOTOR_CMD"]:
        cmds.setdefault(m.seq, []).append((t, m))
    r, g, sign, gain = (c["wheel_radius_m"], c["gear_ratio"], c["motor_sign"],
                        c["torque_gain_nm_a"])
    out, first = [], None
    for t, m in log["OCC_MOTOR_STATE"]:
        first = first or list(m.position_rad)
        cmd = next((x for tc, x in cmds.get(m.seq - 1, []) if abs(tc - t) < 0.1), None)
        out.append({
            "t": t, "status": list(m.status),
            "travel": [(m.position_rad[i] - first[i]) * sign[i] / g * r for i in range(4)],
            "speed": [m.velocity_rad_s[i] * sign[i] / g * r for i in range(4)],
            "torque": [sign[i] * m.current_a[i] * gain for i in range(4)],
            "cmd": None if cmd is None else [cmd.velocity_rad_s[i] * sign[i] / g * r
                                             for i in range(4)],
            "enable": cmd is not None and cmd.enable})
    return out


def usable(k, i):
    s = k["status"][i]
    return bool(s & K_ENABLED) and not s & (USABLE_BAD | K_ESTOP)


def plateaus(tk):
    """Per motor the most frequent non-zero enabled command (rounded to 0.1 %): the cruise."""
    out = []
    for i in range(4):
        values = [k["cmd"][i] for k in tk if k["enable"] and k["cmd"][i] != 0.0]
        if not values:
            out.append(None)
            continue
        rounded = [round(v, 6) for v in values]
        out.append(statistics.mode(rounded))
    return out


def steady_mask(tk, plateau):
    """Ticks at the cruise: every motor commanded within 0.1 % of its plateau, usable and
    not e-stopped, for at least STEADY_SETTLE_S since that last began."""
    mask, since = [], None
    for k in tk:
        at = k["enable"] and all(p is not None and abs(k["cmd"][i] - p) <= PLATEAU_TOL * abs(p)
                                 and usable(k, i) for i, p in enumerate(plateau))
        since = (since if since is not None else k["t"]) if at else None
        mask.append(at and k["t"] - since >= STEADY_SETTLE_S)
    return mask


def speed_measures(tk):
    """Commanded vs measured rim speed per motor: RMS and max error over the ticks with an
    enabled non-zero command on a usable, not e-stopped drive; and on the steady part the
    mean measured speed against the mean command (robot_graph_test.py's drive check)."""
    plateau = plateaus(tk)
    mask = steady_mask(tk, plateau)
    motors = []
    for i in range(4):
        err = [k["speed"][i] - k["cmd"][i] for k in tk
               if k["enable"] and k["cmd"][i] != 0.0 and usable(k, i)]
        st = [k for k, s in zip(tk, mask) if s]
        steady = None
        if st:
            c = statistics.mean(k["cmd"][i] for k in st)
            steady = 100.0 * (statistics.mean(k["speed"][i] for k in st) - c) / abs(c)
        motors.append({
            "motor": MOTORS[i], "ticks": len(err),
            "rms_error_mm_s": 1e3 * (sum(e * e for e in err) / len(err)) ** 0.5 if err else None,
            "max_error_mm_s": 1e3 * max(abs(e) for e in err) if err else None,
            "plateau_mm_s": None if plateau[i] is None else 1e3 * plateau[i],
            "steady_ticks": len(st), "steady_error_percent": steady})
    skipped = sum(1 for k in tk if k["enable"] and any(not usable(k, i) for i in range(4)))
    return {"motors": motors, "enabled_ticks_not_usable": skipped,
            "distance_m": [tk[-1]["travel"][i] for i in range(4)] if tk else None}


def fight_of(values):
    """max |f| and that minus its median: the part of the run that rises above its own
    typical level (docs/DESIGN.md §8's edge fight takes the median over the 50 mm before an
    edge window; a run without a track has no window, so the whole moving run is its own
    baseline)."""
    a = [abs(v) for v in values]
    if not a:
        return {"max_nm": None, "median_nm": None, "above_median_nm": None}
    return {"max_nm": max(a), "median_nm": statistics.median(a),
            "above_median_nm": max(a) - statistics.median(a)}


def torque_measures(tk):
    """Wheel torques from current per motor, and the front/rear fight of docs/DESIGN.md §8:
    f = (tau_front - tau_rear) / 2, the part of the torques the front and the rear fight
    over, per side (left FL/RL, right FR/RR: per side max(|tau_F|, |tau_R|) = |c| + |f|)
    and for the pairs (a pair's torque is the mean of its two wheels, as
    sim/physics/measures.cc FrontMinusRear), over the ticks where the robot is commanded."""
    moving = [k for k in tk if k["enable"] and k["cmd"] and any(k["cmd"])]
    motors = []
    for i in range(4):
        v = [k["torque"][i] for k in moving]
        motors.append({"motor": MOTORS[i], "mean_nm": statistics.mean(v) if v else None,
                       "abs_peak_nm": max(abs(x) for x in v) if v else None})
    fight = {
        "left": fight_of([0.5 * (k["torque"][0] - k["torque"][3]) for k in moving]),
        "right": fight_of([0.5 * (k["torque"][1] - k["torque"][2]) for k in moving]),
        "pairs": fight_of([0.5 * (0.5 * (k["torque"][0] + k["torque"][1])
                                  - 0.5 * (k["torque"][2] + k["torque"][3])) for k in moving])}
    return {"motors": motors, "fight": fight, "ticks": len(moving)}


def period(msgs):
    """Median interval between messages [s] (0 for fewer than two)."""
    d = [b[0] - a[0] for a, b in zip(msgs, msgs[1:])]
    return statistics.median(d) if d else 0.0


def seen(values):
    """The distinct values in the order first seen."""
    return list(dict.fromkeys(values))


def ff_measures(msgs):
    p = period(msgs)
    active = [(t, m) for t, m in msgs if m.active]
    changes = sum(1 for a, b in zip(active, active[1:]) if a[1].phase != b[1].phase)
    return {"ticks": len(msgs), "modes": seen(m.mode for _, m in msgs),
            "active_s": len(active) * p, "phases": seen(m.phase for _, m in msgs),
            "phase_changes_while_active": changes,
            "first_active_s": active[0][0] if active else None,
            "max_abs_cam_error_mm": 1e3 * max((abs(m.cam_error_m) for _, m in active),
                                              default=0.0),
            "q_motor_range": [min((m.q_motor for _, m in active), default=None),
                              max((m.q_motor for _, m in active), default=None)]}


def fb_measures(msgs):
    p = period(msgs)
    active = [m for _, m in msgs if m.active]
    corr = [m.correction_m_s for m in active]
    return {"ticks": len(msgs), "modes": seen(m.mode for _, m in msgs),
            "active_s": len(active) * p,
            "max_abs_torque_diff_nm": max((abs(m.torque_diff_nm) for m in active), default=None),
            "max_abs_correction_mm_s": 1e3 * max(map(abs, corr)) if corr else None,
            "rms_correction_mm_s": 1e3 * (sum(x * x for x in corr) / len(corr)) ** 0.5
            if corr else None}


def can_measures(msgs):
    """OCC_CAN_STATUS: bus load, bus states seen, error counters (maxima; -1 = the interface
    cannot tell), EMCY codes and the per-drive supervision counters (their last values)."""
    if not msgs:
        return None
    ms = [m for _, m in msgs]
    last = ms[-1]
    loads = [m.bus_load_percent for m in ms]
    return {
        "messages": len(ms), "interfaces": seen(m.interface for m in ms),
        "bus_states": seen(m.bus_state for m in ms),
        "bus_load_percent": {"mean": statistics.mean(loads), "max": max(loads),
                             "worst_case_max": max(m.bus_load_worst_percent for m in ms)},
        "tx_error_count_max": max(m.tx_error_count for m in ms),
        "rx_error_count_max": max(m.rx_error_count for m in ms),
        "error_frames": last.error_frames - ms[0].error_frames,
        "bus_off_count": last.bus_off_count, "tx_dropped": last.tx_dropped,
        "tx_errors": last.tx_errors,
        "drives": [{"motor": MOTORS[i],
                    "emcy_codes": [f"0x{c:04x}" for c in seen(m.emcy_code[i] for m in ms) if c],
                    "emcy_count": last.emcy_count[i], "fault_resets": last.fault_resets[i],
                    "heartbeat_losses": last.heartbeat_losses[i],
                    "heartbeat_not_ok_reports": sum(1 for m in ms if not m.heartbeat_ok[i]),
                    "restarts": last.restarts[i], "phases": seen(m.drive_phase[i] for m in ms)}
                   for i in range(4)]}


def incarnations(msgs):
    """A node's health messages split where its counters start again: a new process counts
    `received` from 0, so a decrease marks a restart (the launcher prints its restarts on
    its own output, not into the run folder)."""
    runs = [[]]
    for t, m in msgs:
        if runs[-1] and m.received < runs[-1][-1][1].received:
            runs.append([])
        runs[-1].append((t, m))
    return runs


def health_measures(msgs):
    """Per node: counters summed over its incarnations (each one's maximum), non-ready
    time, state texts seen, restarts (counter resets) and silences (> HEALTH_GAP_S)."""
    nodes = {}
    for t, m in msgs:
        nodes.setdefault(m.node, []).append((t, m))
    out = {}
    for name, hs in nodes.items():
        runs = incarnations(hs)
        total = lambda f: sum(max(getattr(m, f) for _, m in r) for r in runs)  # noqa: E731
        p = period(hs)
        out[name] = {
            "reports": len(hs), "first_s": hs[0][0], "last_s": hs[-1][0],
            "received": total("received"), "dropped": total("dropped"),
            "rejected": total("rejected"), "stale": total("stale"),
            "not_ready_s": p * sum(1 for _, m in hs if not m.ready),
            "states": seen(m.state for _, m in hs),
            "max_step_time_us": max(m.max_step_time_us for _, m in hs),
            "restarts": len(runs) - 1,
            "silences": sum(1 for a, b in zip(hs, hs[1:]) if b[0] - a[0] > HEALTH_GAP_S)}
    return out


def intervals(times_flags):
    """[(begin, end)] of the runs of True in [(t, flag)]."""
    out, begin, last = [], None, None
    for t, flag in times_flags:
        if flag and begin is None:
            begin = t
        if not flag and begin is not None:
            out.append((begin, last))
            begin = None
        last = t
    if begin is not None:
        out.append((begin, last))
    return out


def estop_measures(msgs, tk):
    """OCC_ESTOP messages, paired into episodes (an engage and the release by its source),
    and the intervals of ticks in which every drive holds kEstop."""
    episodes, open_by = [], {}
    for t, m in msgs:
        if m.engaged and m.source not in open_by:
            open_by[m.source] = {"source": m.source, "reason": m.reason, "engaged_s": t,
                                 "released_s": None}
            episodes.append(open_by[m.source])
        elif not m.engaged and m.source in open_by:
            open_by.pop(m.source)["released_s"] = t
    held = intervals([(k["t"], all(s & K_ESTOP for s in k["status"])) for k in tk])
    for e in episodes:
        shown = next((b for b, _ in held if b >= e["engaged_s"]), None)
        e["all_drives_stopped_after_s"] = None if shown is None else shown - e["engaged_s"]
    return {"messages": [{"t_s": t, "source": m.source, "engaged": m.engaged,
                          "reason": m.reason} for t, m in msgs],
            "episodes": episodes,
            "all_drives_estop": [{"begin_s": b, "end_s": e} for b, e in held],
            "all_drives_estop_ticks": sum(1 for k in tk if all(s & K_ESTOP for s in k["status"]))}


def lead_travel(k, direction):
    """The leading pair's mean wheel travel: the front pair driving forward, the rear
    backward."""
    pair = (0, 1) if direction >= 0 else (2, 3)
    return 0.5 * (k["travel"][pair[0]] + k["travel"][pair[1]])


def announcements(msgs, tk):
    """Each OCC_OBSTACLE placed on the leading wheels' travel: the travel at its arrival
    (the last tick before it) plus its distance in its direction; and when the leading
    wheels got there."""
    out = []
    for t, m in msgs:
        before = [k for k in tk if k["t"] <= t]
        a = {"t_s": t, "kind": m.kind, "gamma_deg": m.gamma_deg, "size_m": m.size_m,
             "distance_m": m.distance_m, "direction": m.direction, "source": m.source,
             "revises": m.revises, "travel_at_announcement_m": None, "edge_travel_m": None,
             "reached_s": None}
        if before and m.kind != "cancel":
            s = lead_travel(before[-1], m.direction)
            edge = s + m.direction * m.distance_m
            a["travel_at_announcement_m"], a["edge_travel_m"] = s, edge
            a["reached_s"] = next((k["t"] for k in tk if k["t"] > t and
                                   m.direction * (lead_travel(k, m.direction) - edge) >= 0), None)
        out.append(a)
    return out


def measure(run_dir, info, build):
    """robot_summary.json of the run (written into its folder) as a dict; with the ticks
    for the plots under the key "_ticks" (not written)."""
    c = robot_constants(info)
    log = read(run_dir, build)
    tk = ticks(log, c)
    summary = {
        "kind": "robot run (no simulator: no ground truth, no slip)",
        "graph": info.get("graph"), "robot": c,
        "duration_s": tk[-1]["t"] if tk else 0.0, "ticks": len(tk),
        "motor_state_seq_restarts": sum(1 for a, b in zip(log["OCC_MOTOR_STATE"],
                                                          log["OCC_MOTOR_STATE"][1:])
                                        if b[1].seq < a[1].seq),
        "speed": speed_measures(tk), "torque": torque_measures(tk),
        "feedforward": ff_measures(log["OCC_FF_STATUS"]),
        "feedback": fb_measures(log["OCC_FB_STATUS"]),
        "can": can_measures(log["OCC_CAN_STATUS"]),
        "health": health_measures(log["OCC_HEALTH"]),
        "estop": estop_measures(log["OCC_ESTOP"], tk),
        "announcements": announcements(log["OCC_OBSTACLE"], tk)}
    (run_dir / "robot_summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    summary["_ticks"] = tk
    return summary


def fmt(v, spec="{:.2f}"):
    return "-" if v is None else spec.format(v)


def markdown_motion(name, s):
    lines = [f"## Robot run `{name}`", "",
             f"{s['kind']}; graph `{s['graph']}`, {s['ticks']} ticks over "
             f"{s['duration_s']:.1f} s; torques from current with the gain "
             f"{s['robot']['torque_gain_nm_a']:.3f} N m/A of `{s['robot']['robot_file']}`.", "",
             "Speed error: measured minus commanded rim speed over the ticks with an enabled "
             "non-zero command on usable, not e-stopped drives; steady: the mean over the "
             "cruise, 0.5 s after it began. Fight: (front - rear) / 2 (docs/DESIGN.md §8).", "",
             "| motor | RMS error [mm/s] | max error [mm/s] | cruise [mm/s] | steady error "
             "| steady ticks | distance [mm] | mean torque [N m] | abs peak torque [N m] |",
             "|---|---|---|---|---|---|---|---|---|"]
    for i, m in enumerate(s["speed"]["motors"]):
        t = s["torque"]["motors"][i]
        d = s["speed"]["distance_m"]
        lines.append(f"| {m['motor']} | {fmt(m['rms_error_mm_s'])} | {fmt(m['max_error_mm_s'])} "
                     f"| {fmt(m['plateau_mm_s'])} | {fmt(m['steady_error_percent'], '{:.3f} %')} "
                     f"| {m['steady_ticks']} | {fmt(d and 1e3 * d[i], '{:.1f}')} "
                     f"| {fmt(t['mean_nm'], '{:.3f}')} | {fmt(t['abs_peak_nm'], '{:.3f}')} |")
    f = s["torque"]["fight"]
    lines += ["", "| fight | max [N m] | median [N m] | max above median [N m] |",
              "|---|---|---|---|"]
    for side in ("left", "right", "pairs"):
        lines.append(f"| {side} | {fmt(f[side]['max_nm'], '{:.3f}')} "
                     f"| {fmt(f[side]['median_nm'], '{:.3f}')} "
                     f"| {fmt(f[side]['above_median_nm'], '{:.3f}')} |")
    ff, fb = s["feedforward"], s["feedback"]
    lines += ["", f"Feedforward ({', '.join(ff['modes']) or '-'}): active {ff['active_s']:.2f} s, "
              f"phases {', '.join(ff['phases']) or '-'} ({ff['phase_changes_while_active']} "
              f"changes while active), q_motor {fmt(ff['q_motor_range'][0], '{:.3f}')}.."
              f"{fmt(ff['q_motor_range'][1], '{:.3f}')}, max |cam error| "
              f"{ff['max_abs_cam_error_mm']:.1f} mm.",
              f"Feedback ({', '.join(fb['modes']) or '-'}): active {fb['active_s']:.2f} s, max "
              f"|torque diff| {fmt(fb['max_abs_torque_diff_nm'], '{:.3f}')} N m, correction max "
              f"{fmt(fb['max_abs_correction_mm_s'])} mm/s, RMS {fmt(fb['rms_correction_mm_s'])} mm/s."]
    return lines


def markdown_supervision(s):
    can = s["can"]
    lines = [""]
    if can:
        load = can["bus_load_percent"]
        lines.append(f"CAN ({', '.join(can['interfaces'])}): bus states {', '.join(can['bus_states'])}; "
                     f"load mean {load['mean']:.1f} %, max {load['max']:.1f} % (worst-case "
                     f"stuffing {load['worst_case_max']:.1f} %); tx/rx error counters max "
                     f"{can['tx_error_count_max']}/{can['rx_error_count_max']}, error frames "
                     f"{can['error_frames']}, bus-off {can['bus_off_count']}, tx dropped "
                     f"{can['tx_dropped']}, tx errors {can['tx_errors']}.")
        for d in can["drives"]:
            lines.append(f"- {d['motor']}: EMCY {', '.join(d['emcy_codes']) or 'none'} "
                         f"({d['emcy_count']}), fault resets {d['fault_resets']}, heartbeat "
                         f"losses {d['heartbeat_losses']}, restarts {d['restarts']}, phases "
                         f"{', '.join(d['phases'])}")
    else:
        lines.append("CAN: no OCC_CAN_STATUS in the log.")
    lines += ["", "Restarts: a node's health counters starting again (a new process); "
              f"silences: health gaps over {HEALTH_GAP_S} s. The motor state's seq started "
              f"again {s['motor_state_seq_restarts']} times.", "",
              "| node | received | dropped | rejected | stale | not ready [s] | restarts "
              "| silences | max step [us] | states |", "|---|---|---|---|---|---|---|---|---|---|"]
    for name, h in s["health"].items():
        lines.append(f"| {name} | {h['received']} | {h['dropped']} | {h['rejected']} | {h['stale']} "
                     f"| {h['not_ready_s']:.1f} | {h['restarts']} | {h['silences']} "
                     f"| {h['max_step_time_us']:.0f} | {'; '.join(h['states'][:6])} |")
    return lines


def markdown_events(s):
    e = s["estop"]
    lines = ["", f"E-stops: {len(e['episodes'])} episode(s), every drive in e-stop on "
             f"{e['all_drives_estop_ticks']} ticks."]
    for ep in e["episodes"]:
        lines.append(f"- by {ep['source']} ({ep['reason']}) at {ep['engaged_s']:.2f} s, every "
                     f"drive shown stopped {fmt(ep['all_drives_stopped_after_s'], '{:.3f}')} s "
                     f"later, released {fmt(ep['released_s'])} s")
    lines += ["", f"Announcements: {len(s['announcements'])}."]
    for a in s["announcements"]:
        lines.append(f"- {a['t_s']:.2f} s, {a['source']}: {a['kind']} {a['gamma_deg']:.0f}° at "
                     f"{a['distance_m'] * 1e3:.0f} mm: edge at travel "
                     f"{fmt(a['edge_travel_m'], '{:.4f}')} m (leading wheels at "
                     f"{fmt(a['travel_at_announcement_m'], '{:.4f}')} m), reached "
                     f"{fmt(a['reached_s'])} s")
    return lines


def markdown(name, s):
    return "\n".join(markdown_motion(name, s) + markdown_supervision(s)
                     + markdown_events(s)) + "\n"


def shade(ax, s):
    """E-stop intervals shaded, announcements' arrival and edge reaching as lines."""
    for iv in s["estop"]["all_drives_estop"]:
        ax.axvspan(iv["begin_s"], iv["end_s"], color="0.85", zorder=0)
    for a in s["announcements"]:
        ax.axvline(a["t_s"], color="0.4", ls=":", lw=0.8)
        if a["reached_s"] is not None:
            ax.axvline(a["reached_s"], color="0.4", ls="--", lw=0.8)


def plot(name, run_dir, s):
    """robot_speeds.png (commanded vs measured rim speed per motor) and robot_torques.png
    (wheel torques from current, the fight per side); e-stops shaded, announcements dotted,
    the edge reached dashed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    tk = [k for k in s["_ticks"] if k["cmd"] is not None]
    t = [k["t"] for k in tk]
    fig, ax = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    for i, a in enumerate(ax):
        a.plot(t, [1e3 * k["cmd"][i] * k["enable"] for k in tk], lw=0.8, label="commanded")
        a.plot(t, [1e3 * k["speed"][i] for k in tk], lw=0.8, label="measured")
        a.set_ylabel(f"{MOTORS[i]} [mm/s]")
        shade(a, s)
    ax[0].legend(ncol=2, fontsize=8)
    ax[0].set_title(f"{name}: commanded vs measured rim speed (e-stops shaded)")
    ax[-1].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(run_dir / "robot_speeds.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for i in range(4):
        ax[0].plot(t, [k["torque"][i] for k in tk], lw=0.8, label=MOTORS[i])
    ax[1].plot(t, [0.5 * (k["torque"][0] - k["torque"][3]) for k in tk], lw=0.8, label="left")
    ax[1].plot(t, [0.5 * (k["torque"][1] - k["torque"][2]) for k in tk], lw=0.8, label="right")
    for a in ax:
        shade(a, s)
    ax[0].set_ylabel("wheel torque from current [N m]")
    ax[1].set_ylabel("fight (front - rear) / 2 [N m]")
    ax[1].set_xlabel("time [s]")
    ax[0].legend(ncol=4, fontsize=8)
    ax[1].legend(ncol=2, fontsize=8)
    ax[0].set_title(f"{name}: wheel torques and the front/rear fight per side")
    fig.tight_layout()
    fig.savefig(run_dir / "robot_torques.png", dpi=110)
    plt.close(fig)
