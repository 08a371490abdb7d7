"""Reading OCC's LCM logs in Python: typed messages by channel, in log order.

The generated Python types live in the build tree (lcm_wrap_types writes them next to
the C++ headers); `import_types(build_dir)` puts them on sys.path.

The log is parsed here, not with the lcm bindings: lcm.EventLog.read_next_event returns
None, as at the end of the file, on a truncated last event, a broken sync word or a
length field that runs into the next event, so a damaged log would read as its intact
prefix. `events` and `check_log` raise LogDamaged at the first damage instead.
"""
import mmap
import os
import struct
import sys
from pathlib import Path

# One event of the lcm eventlog format: sync word, event number, timestamp [us], channel
# length, data length (big-endian), then the channel name and the data.
SYNC = 0xEDA1DA01
HEADER = struct.Struct(">Iqqii")
# The channel lengths lcm::LogFile and src/common/lcm_log.cc accept.
MAX_CHANNEL = 999


class LogDamaged(ValueError):
    """A log that is not a whole sequence of intact events; str() names the file, the
    event (0-based) and its byte offset, and the kind of damage."""

    def __init__(self, path, index, offset, what):
        super().__init__(f"{path}: event {index} at byte offset {offset}: {what}")
        self.path, self.index, self.offset, self.what = str(path), index, offset, what


def _short_payload(mm, prev, offset, index, path):
    """LogDamaged for the event before `offset` if its data length runs past the next
    event's sync word (with the next event number), else None. prev: (offset, data
    offset, event number, data length) of that event."""
    start, data, number, claimed = prev
    at = mm.find(HEADER.pack(SYNC, number + 1, 0, 0, 0)[:12], data, offset)
    if at < 0:
        return None
    return LogDamaged(path, index - 1, start,
                      f"short payload ({at - data} of {claimed} bytes): the next event's sync "
                      f"word is at byte offset {at}")


def _header(mm, size, offset, index, path, prev):
    """(event number, timestamp, channel length, data length) of the intact event at
    `offset`; raises LogDamaged. prev: see _short_payload (None for the first event)."""
    if size - offset < HEADER.size:
        raise LogDamaged(path, index, offset,
                         f"truncated event header ({size - offset} of {HEADER.size} bytes)")
    sync, number, timestamp, channel_len, data_len = HEADER.unpack_from(mm, offset)
    if sync != SYNC:
        short = _short_payload(mm, prev, offset, index, path) if prev else None
        raise short or LogDamaged(path, index, offset,
                                  f"bad sync word 0x{sync:08x} (expected 0x{SYNC:08x})")
    if not 0 < channel_len <= MAX_CHANNEL:
        raise LogDamaged(path, index, offset,
                         f"channel length {channel_len} out of range (1..{MAX_CHANNEL})")
    if data_len < 0:
        raise LogDamaged(path, index, offset, f"data length {data_len} out of range")
    have = size - offset - HEADER.size
    if have < channel_len:
        raise LogDamaged(path, index, offset,
                         f"truncated channel name ({have} of {channel_len} bytes)")
    if have - channel_len < data_len:
        raise LogDamaged(path, index, offset,
                         f"truncated payload ({have - channel_len} of {data_len} bytes)")
    return number, timestamp, channel_len, data_len


def _walk(path):
    """Yields (mmap, offset, timestamp, channel length, data length) of every event of
    `path`, in order; raises LogDamaged at the first damage (after the events before it)
    and OSError if the file cannot be read."""
    with open(path, "rb") as f:
        size = os.fstat(f.fileno()).st_size
        if size == 0:
            return
        with mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as mm:
            offset, index, prev = 0, 0, None
            while offset < size:
                number, timestamp, channel_len, data_len = _header(mm, size, offset, index,
                                                                   path, prev)
                yield mm, offset, timestamp, channel_len, data_len
                data = offset + HEADER.size + channel_len
                prev, offset, index = (offset, data, number, data_len), data + data_len, index + 1


def check_log(path):
    """Raises LogDamaged unless `path` is a whole sequence of intact events (an empty file
    is an empty log); returns the number of events. Streams through an mmap."""
    count = 0
    for _ in _walk(path):
        count += 1
    return count


def events(path):
    """Yields (byte offset, channel, timestamp_us, data bytes) for every event of `path`;
    raises LogDamaged at the first damage, after the events before it."""
    for mm, offset, timestamp, channel_len, data_len in _walk(path):
        start = offset + HEADER.size
        channel = mm[start:start + channel_len].decode("utf-8", "replace")
        yield offset, channel, timestamp, mm[start + channel_len:start + channel_len + data_len]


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

    Raises LogDamaged (a ValueError) naming the file, event and byte offset at the first
    damage, after the messages before it, and ValueError if a message is not its
    channel's type: a caller that prints a verdict reads the whole log first.
    """
    occ = import_types(build_dir)
    for offset, channel, timestamp, data in events(path):
        name = CHANNEL_TYPES.get(channel)
        if name is None or (channels is not None and channel not in channels):
            continue
        msg_type = getattr(occ, name)
        try:
            msg = msg_type.decode(data)
        except ValueError as e:
            raise ValueError(
                f"{path}: channel {channel} at byte offset {offset} is not {name}: {e}"
            ) from e
        yield channel, timestamp, msg


def fields(msg):
    """The message's fields as a dict of plain values (lists for arrays)."""
    return {slot: getattr(msg, slot) for slot in msg.__slots__}
