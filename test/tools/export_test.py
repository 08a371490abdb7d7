#!/usr/bin/env python3
"""./occ export (tools/export.py): a log of every channel of tools/occlog.py CHANNEL_TYPES,
with varied field values (extreme integers, NaN and infinities, non-ASCII text) and an
unknown channel, exported to MCAP and read back with the mcap package's reader: every
message of a known channel is there, in the log's order, with the event time as log_time
and publish_time, on a topic named as its channel; every field equals the LCM decode
(doubles exactly; NaN and infinities as null), per-wheel arrays also by wheel name; every
message's JSON fits its channel's JSON Schema, which equals the one the build generates
(tools/lcm_schema.py). The CSV export has one file per channel with a row per message and
the same values. A log truncated mid-payload stops both exports (exit 1) with an error
naming the file, the event and its byte offset, and nothing is written. Every path that
the Foxglove layout config/foxglove/occ.json plots is a field of the exported JSON.

In ctest as export_writes_mcap_and_csv (test/tools/CMakeLists.txt):
  .venv/bin/python test/tools/export_test.py BUILD
BUILD gives the generated Python message types (BUILD/lcmtypes). Exits 77 (skipped) only
if the mcap package cannot be imported (requirements.txt pins it).
"""
import csv
import json
import math
import random
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tools"))
import occlog  # noqa: E402

# Types whose comment gives the wheel order FL, FR, RR, RL: their arrays of 4 are by wheel.
PER_WHEEL = {"motor_state_t", "motor_cmd_t", "wheel_state_t", "wheel_speeds_t",
             "sim_truth_t", "can_status_t"}
WHEELS = ("FL", "FR", "RR", "RL")
TICKS = 30
SPECIAL = [math.nan, math.inf, -math.inf, 0.1, -0.0, 5e-324, 1.7976931348623157e308]


def value_like(example, rng, name):
    """A varied value of the Python type LCM gives for a field whose default is `example`."""
    if isinstance(example, bool):
        return rng.random() < 0.5
    if isinstance(example, int):
        bits = {"leader": 7, "direction": 7, "statusword": 15}.get(name, 31)
        if name in ("utime", "seq", "error_frames", "tx_errors", "received", "revises_seq"):
            bits = 63
        return rng.choice([-2**bits, 2**bits - 1, rng.randint(-2**bits, 2**bits - 1)])
    if isinstance(example, float):
        return rng.choice(SPECIAL) if rng.random() < 0.2 else rng.uniform(-1e3, 1e3)
    if isinstance(example, str):
        return rng.choice(["", "running", "héllo °C \"quoted\", comma", "x" * 40])
    raise AssertionError(f"{name}: no value for {example!r}")


def fill(msg, rng):
    for slot in msg.__slots__:
        default = getattr(msg, slot)
        if isinstance(default, list):
            setattr(msg, slot, [value_like(d, rng, slot) for d in default])
        else:
            setattr(msg, slot, value_like(default, rng, slot))
    return msg


def write_log(path, build):
    """[(channel, timestamp_us, encoded data)] of the log written to `path`: every known
    channel per tick (some ticks share a timestamp), and an unknown channel."""
    import lcm
    occ = occlog.import_types(build)
    rng = random.Random(7)
    log = lcm.EventLog(str(path), "w", overwrite=True)
    written, timestamp = [], 1_700_000_000_000_000
    for tick in range(TICKS):
        for channel, name in occlog.CHANNEL_TYPES.items():
            timestamp += rng.choice([0, 1, 137])
            data = fill(getattr(occ, name)(), rng).encode()
            log.write_event(timestamp, channel, data)
            written.append((channel, timestamp, data))
        if tick % 10 == 0:
            log.write_event(timestamp, "SOMEONE_ELSE", b"\x00\x01")
    log.close()
    return written


def plain(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def expected_json(name, msg):
    out = {}
    for slot in msg.__slots__:
        value = getattr(msg, slot)
        out[slot] = [plain(v) for v in value] if isinstance(value, (list, tuple)) \
            else plain(value)
    for slot in msg.__slots__:
        if name in PER_WHEEL and isinstance(out[slot], list) and len(out[slot]) == 4:
            out[f"{slot}_wheels"] = dict(zip(WHEELS, out[slot]))
    return out


def fits(value, schema, where):
    """Asserts that `value` fits `schema` (the subset of JSON Schema lcm_schema emits)."""
    kinds = schema["type"] if isinstance(schema["type"], list) else [schema["type"]]
    kind = {bool: "boolean", int: "integer", float: "number", str: "string", list: "array",
            dict: "object", type(None): "null"}[type(value)]
    assert kind in kinds or (kind == "integer" and "number" in kinds), \
        f"{where}: {value!r} is not {kinds}"
    if kind == "integer":
        assert schema.get("minimum", value) <= value <= schema.get("maximum", value), where
    if kind == "array":
        assert schema.get("minItems", 0) <= len(value) <= schema.get("maxItems", len(value))
        for i, item in enumerate(value):
            fits(item, schema["items"], f"{where}[{i}]")
    if kind == "object":
        assert set(value) == set(schema["properties"]) == set(schema["required"]), \
            f"{where}: keys {sorted(value)} against {sorted(schema['properties'])}"
        assert schema["additionalProperties"] is False, where
        for key, item in value.items():
            fits(item, schema["properties"][key], f"{where}.{key}")


def export(build, *args):
    p = subprocess.run([sys.executable, str(ROOT / "tools" / "export.py"), "--build",
                        str(build), *map(str, args)], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def built_schemas(tmp):
    """The schemas the build writes (lcmtypes/CMakeLists.txt's command)."""
    out = tmp / "schemas"
    subprocess.run([sys.executable, str(ROOT / "tools" / "lcm_schema.py"), "--out", str(out),
                    *sorted(map(str, (ROOT / "lcmtypes").glob("*.lcm")))], check=True)
    return {p.stem: json.loads(p.read_text()) for p in out.glob("*.json")}


def check_mcap(path, written, build, schemas):
    from mcap.reader import make_reader
    occ = occlog.import_types(build)
    with open(path, "rb") as f:
        reader = make_reader(f)
        got = list(reader.iter_messages(log_time_order=True))  # sorted by log_time
        summary = reader.get_summary()
    want = [w for w in written if w[0] in occlog.CHANNEL_TYPES]
    assert len(got) == len(want), f"{len(got)} messages in the MCAP, {len(want)} in the log"
    per_channel = {summary.channels[i].topic: n
                   for i, n in summary.statistics.channel_message_counts.items()}
    assert per_channel == {c: sum(w[0] == c for w in want) for c in occlog.CHANNEL_TYPES}, \
        f"the MCAP's statistics count {per_channel}"
    for i, ((schema, channel, message), (name, timestamp, data)) in enumerate(zip(got, want)):
        type_name = occlog.CHANNEL_TYPES[name]
        where = f"message {i} ({name})"
        assert channel.topic == name and channel.message_encoding == "json", where
        assert schema.name == f"occ.{type_name}" and schema.encoding == "jsonschema", where
        assert message.log_time == message.publish_time == timestamp * 1000, where
        body = json.loads(message.data)
        assert body == expected_json(type_name, getattr(occ, type_name).decode(data)), where
        assert json.loads(schema.data) == schemas[type_name], f"{where}: schema differs"
        fits(body, schemas[type_name], where)
    print(f"ok: MCAP read back: {len(got)} messages on "
          f"{len({c.topic for _, c, _ in got})} topics, in order, every field equal")


def csv_cell(value):
    if isinstance(value, bool):
        return str(int(value))
    return repr(value) if isinstance(value, float) else str(value)


def check_csv(folder, written, build):
    occ = occlog.import_types(build)
    files = sorted(p.stem for p in folder.iterdir())
    assert files == sorted(occlog.CHANNEL_TYPES), f"CSV files: {files}"
    for channel, type_name in occlog.CHANNEL_TYPES.items():
        with open(folder / f"{channel}.csv", newline="") as f:
            rows = list(csv.reader(f))
        mine = [w for w in written if w[0] == channel]
        assert len(rows) == 1 + len(mine), f"{channel}: {len(rows) - 1} rows, {len(mine)}"
        for row, (_, timestamp, data) in zip(rows[1:], mine):
            msg = getattr(occ, type_name).decode(data)
            cells = [str(timestamp * 1000)]
            for slot in msg.__slots__:
                value = getattr(msg, slot)
                cells += [csv_cell(v) for v in value] if isinstance(value, (list, tuple)) \
                    else [csv_cell(value)]
            assert row == cells, f"{channel}: {row} != {cells}"
    print(f"ok: CSV: {len(files)} files, a row per message, every value equal")


def check_damaged(tmp, build, intact):
    """A log truncated in the middle of an event's payload: exit 1, nothing written."""
    offsets, at = [], 0
    while at < len(intact):
        _, _, _, channel_len, data_len = occlog.HEADER.unpack_from(intact, at)
        offsets.append((at, channel_len, data_len))
        at += occlog.HEADER.size + channel_len + data_len
    k = len(offsets) // 2
    at, channel_len, data_len = offsets[k]
    folder = tmp / "damaged"
    folder.mkdir()
    log = folder / "run.lcmlog"
    log.write_bytes(intact[:at + occlog.HEADER.size + channel_len + data_len // 2])
    for fmt in ("mcap", "csv"):
        for target in (folder, log):
            rc, out, err = export(build, target, "--format", fmt)
            where = f"{log}: event {k} at byte offset {at}: truncated payload"
            assert rc == 1, f"{fmt} {target}: exit {rc}\n{out}{err}"
            assert f"error: {where}" in err, f"{fmt}: '{where}' not named:\n{err}"
            left = sorted(p.name for p in folder.iterdir())
            assert left == ["run.lcmlog"], f"{fmt}: wrote {left} from a damaged log"
    print(f"ok: damaged log: {err.strip()}")


def leaves(node):
    return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])


def check_layout(schemas):
    """config/foxglove/occ.json: every panel placed once, and every plotted path a field
    of its topic's JSON (as the schemas describe it)."""
    layout = json.loads((ROOT / "config" / "foxglove" / "occ.json").read_text())
    placed = leaves(layout["layout"])
    assert sorted(placed) == sorted(layout["configById"]), "layout and panels differ"
    paths = [p["value"] for c in layout["configById"].values() for p in c.get("paths", [])]
    paths += [c["topicPath"] for c in layout["configById"].values() if "topicPath" in c]
    for path in paths:
        m = re.fullmatch(r'(\w+)(\{node=="\w+"\})?((?:\.\w+)*)', path)
        assert m and m.group(1) in occlog.CHANNEL_TYPES, f"layout: {path}: no such topic"
        schema = schemas[occlog.CHANNEL_TYPES[m.group(1)]]
        for key in filter(None, m.group(3).split(".")):
            assert key in schema.get("properties", {}), f"layout: {path}: no field {key}"
            schema = schema["properties"][key]
    print(f"ok: the Foxglove layout's {len(paths)} paths are fields of the export")


def main():
    try:
        import mcap  # noqa: F401
    except ImportError:
        print("SKIP: the mcap package is not installed (./occ setup)")
        return 77
    build = Path(sys.argv[1])
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        run = tmp / "run"
        run.mkdir()
        written = write_log(run / "run.lcmlog", build)
        schemas = built_schemas(tmp)
        check_layout(schemas)
        rc, out, err = export(build, run)
        assert rc == 0, f"export: exit {rc}\n{out}{err}"
        assert "skipped 3 messages of unknown channels: SOMEONE_ELSE (3)" in out, out
        print(f"ok: {out.strip()}")
        check_mcap(run / "run.mcap", written, build, schemas)
        rc, out, err = export(build, run / "run.lcmlog", "--format", "csv", "--out",
                              tmp / "csv")
        assert rc == 0, f"export --format csv: exit {rc}\n{out}{err}"
        check_csv(tmp / "csv", written, build)
        check_damaged(tmp, build, (run / "run.lcmlog").read_bytes())
    print("ok: export writes MCAP and CSV equal to the log, and refuses a damaged one")
    return 0


if __name__ == "__main__":
    sys.exit(main())
