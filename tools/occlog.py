"""Reading OCC's LCM logs in Python: typed messages by channel, in log order.

The generated Python types live in the build tree (lcm_wrap_types writes them next to
the C++ headers); `import_types(build_dir)` puts them on sys.path.
"""
import sys
from pathlib import Path

# Channel -> type name (docs/DESIGN.md §3); one definition for every tool.
CHANNEL_TYPES = {
    "OCC_TELEOP": "teleop_t",
    "OCC_OBSTACLE": "obstacle_t",
    "OCC_MOTOR_STATE": "motor_state_t",
    "OCC_MOTOR_CMD": "motor_cmd_t",
    "OCC_WHEEL_STATE": "wheel_state_t",
    "OCC_WHEEL_PLAN": "wheel_speeds_t",
    "OCC_WHEEL_FF": "wheel_speeds_t",
    "OCC_WHEEL_FB": "wheel_speeds_t",
    "OCC_FF_STATUS": "feedforward_status_t",
    "OCC_FB_STATUS": "feedback_status_t",
    "OCC_HEALTH": "health_t",
    "OCC_SIM_TRUTH": "sim_truth_t",
    "OCC_CAN_STATUS": "can_status_t",
    "OCC_ESTOP": "estop_t",
}


def import_types(build_dir):
    """Returns the generated `occ` package from BUILD/lcmtypes."""
    path = str(Path(build_dir).resolve() / "lcmtypes")
    if path not in sys.path:
        sys.path.insert(0, path)
    import occ  # noqa: E402  (generated at build time)
    return occ


def read_log(path, build_dir, channels=None):
    """Yields (channel, timestamp_us, message) for every known channel in `path`.

    Raises ValueError naming the file and byte offset if the log is corrupt.
    """
    import lcm

    occ = import_types(build_dir)
    log = lcm.EventLog(str(path), "r")
    while True:
        offset = log.tell()
        try:
            event = log.read_next_event()
        except Exception as e:  # the lcm bindings raise plain IOError/ValueError
            raise ValueError(f"{path}: corrupt log at byte offset {offset}: {e}") from e
        if event is None:
            break
        name = CHANNEL_TYPES.get(event.channel)
        if name is None or (channels is not None and event.channel not in channels):
            continue
        msg_type = getattr(occ, name)
        try:
            msg = msg_type.decode(event.data)
        except ValueError as e:
            raise ValueError(
                f"{path}: channel {event.channel} at byte offset {offset} is not {name}: {e}"
            ) from e
        yield event.channel, event.timestamp, msg


def fields(msg):
    """The message's fields as a dict of plain values (lists for arrays)."""
    return {slot: getattr(msg, slot) for slot in msg.__slots__}
