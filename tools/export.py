#!/usr/bin/env python3
"""occ export: a recorded log as MCAP (Foxglove, PlotJuggler) or as CSV files.

Input: a run folder (its run.lcmlog) or an .lcmlog file. The whole log is checked first
(tools/occlog.py check_log): a damaged one (truncated, a broken sync word, a length running
into the next event) stops the export with an error naming the file, the event and its
byte offset (exit 1), and nothing is written.

--format mcap (default): one MCAP channel (topic) per LCM channel, named as the channel,
message encoding "json", schema encoding "jsonschema" with the type's JSON Schema
(tools/lcm_schema.py from lcmtypes/*.lcm: the build writes the same into
BUILD/lcmtypes/schemas; here they are generated with the messages' JSON, and a build's
that differs is reported as stale). log_time and publish_time are the log's event
time in ns. The JSON of a message holds every LCM field; per-wheel arrays of 4 (types
whose comment names the order FL, FR, RR, RL) also as NAME_wheels {"FL", "FR", "RR", "RL"};
NaN and infinities as null. Default output: RUN/run.mcap, or LOG with the suffix .mcap.

--format csv: a folder with one CHANNEL.csv per channel: a log_time_ns column, then the
fields flattened (per-wheel arrays as NAME_FL .. NAME_RL, other arrays NAME_0 ..; booleans
as 1/0). Default output: RUN/run_csv/, or LOG's name with _csv.

Channels that tools/occlog.py CHANNEL_TYPES does not know are skipped and counted.
Progress goes to stderr every 10 % on logs over 4 MiB.

Usage: ./occ export RUN_OR_LOG [--format mcap|csv] [--out PATH]
"""
import argparse
import csv
import json
import os
import shutil
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import lcm_schema  # noqa: E402
import occlog  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PROGRESS_MIN_BYTES = 4 << 20
PROGRESS_STEP = 10  # [%]


class ExportError(Exception):
    """An export that cannot be done; str() says why."""


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="./occ export",
        description="Exports every channel of a recorded log as MCAP (JSON messages with a "
        "JSON Schema per type, for Foxglove and PlotJuggler) or as one CSV file per channel. "
        "A damaged log stops the export (exit 1) before anything is written.",
        epilog="Foxglove layout: config/foxglove/occ.json. Exit status: 0 exported, 1 a "
        "damaged or unreadable log, 2 bad arguments.")
    ap.add_argument("input", type=Path, metavar="RUN_OR_LOG",
                    help="a run folder (its run.lcmlog is exported) or an .lcmlog file")
    ap.add_argument("--format", choices=("mcap", "csv"), default="mcap",
                    help="mcap (default): one .mcap file; csv: a folder of CHANNEL.csv")
    ap.add_argument("--out", type=Path, metavar="PATH",
                    help="output file (mcap) or folder (csv); default RUN/run.mcap or "
                    "RUN/run_csv, LOG.mcap or LOG_csv beside an .lcmlog file")
    ap.add_argument("--build", type=Path, default=ROOT / "build" / "default",
                    help="build folder with the generated message types (BUILD/lcmtypes)")
    return ap.parse_args(argv)


def log_and_out(args):
    """(log file, output path) of the arguments."""
    src = args.input
    if src.is_dir():
        log, base = src / "run.lcmlog", src / "run"
    else:
        log, base = src, src.with_suffix("")
    if not log.is_file():
        raise ExportError(f"{log}: no such log")
    if args.out is not None:
        return log, args.out
    return log, (base.with_name(base.name + ".mcap") if args.format == "mcap"
                 else base.with_name(base.name + "_csv"))


def load_types(build):
    """({type name: lcm_schema.Struct}, {type name: schema dict}): the structs of the
    sources' lcmtypes/*.lcm and their schemas, generated here: the messages' JSON is made
    from the same structs. The build's BUILD/lcmtypes/schemas hold the same schemas; one
    that differs (a build older than the sources) is reported."""
    structs = lcm_schema.parse_files(sorted((ROOT / "lcmtypes").glob("*.lcm")))
    schemas, stale = {}, []
    for name, struct in structs.items():
        schemas[name] = lcm_schema.schema(struct)
        built = Path(build) / "lcmtypes" / "schemas" / f"{name}.json"
        if built.is_file() and json.loads(built.read_text()) != schemas[name]:
            stale.append(name)
    if stale:
        print(f"occ export: warning: {build}/lcmtypes/schemas is older than lcmtypes/*.lcm "
              f"({', '.join(stale)}); using the sources' schemas", file=sys.stderr)
    return structs, schemas


class Progress:
    """Prints "[export] N %" to stderr every PROGRESS_STEP % of a long log's bytes."""

    def __init__(self, size):
        self.size, self.next = size, PROGRESS_STEP
        self.on = size >= PROGRESS_MIN_BYTES

    def at(self, offset):
        if not self.on:
            return
        percent = 100 * offset // self.size
        if percent >= self.next:
            print(f"[export] {percent} %", file=sys.stderr, flush=True)
            self.next = (percent // PROGRESS_STEP + 1) * PROGRESS_STEP


def messages(log, build, structs, skipped):
    """Yields (channel, timestamp_us, type name, decoded message) of every known channel of
    the log, in log order; counts the events of unknown channels in skipped{channel: n}."""
    occ = occlog.import_types(build)
    progress = Progress(os.path.getsize(log))
    for offset, channel, timestamp, data in occlog.events(log):
        progress.at(offset)
        name = occlog.CHANNEL_TYPES.get(channel)
        if name is None or name not in structs:
            skipped[channel] = skipped.get(channel, 0) + 1
            continue
        try:
            msg = getattr(occ, name).decode(data)
        except ValueError as e:
            raise ExportError(f"{log}: channel {channel} at byte offset {offset} is not "
                              f"{name}: {e}") from e
        yield channel, timestamp, name, msg


def write_mcap(log, out, build, structs, schemas):
    """Writes the MCAP file `out`; returns ({channel: messages}, {skipped channel: n})."""
    from mcap.writer import Writer
    counts, skipped, channel_ids, schema_ids = {}, {}, {}, {}
    with open(out, "wb") as stream:
        writer = Writer(stream)
        writer.start(profile="", library="occ export")
        writer.add_metadata("occ", {"source": str(log)})
        for channel, timestamp, name, msg in messages(log, build, structs, skipped):
            if channel not in channel_ids:
                if name not in schema_ids:
                    schema_ids[name] = writer.register_schema(
                        name=structs[name].full_name, encoding="jsonschema",
                        data=json.dumps(schemas[name]).encode())
                channel_ids[channel] = writer.register_channel(
                    topic=channel, message_encoding="json", schema_id=schema_ids[name])
            data = json.dumps(lcm_schema.to_json(structs[name], msg), allow_nan=False,
                              separators=(",", ":")).encode()
            time_ns = timestamp * 1000
            writer.add_message(channel_id=channel_ids[channel], log_time=time_ns,
                               publish_time=time_ns, data=data,
                               sequence=counts.get(channel, 0))
            counts[channel] = counts.get(channel, 0) + 1
        writer.finish()
    return counts, skipped


def csv_columns(struct):
    """[(column, field name, index or None)] of the struct's CSV file, after log_time_ns."""
    wheels = set(struct.wheel_fields())
    out = []
    for _, name, size, _ in struct.fields:
        if size is None:
            out.append((name, name, None))
        elif not isinstance(size, int):
            raise ExportError(f"{struct.name}.{name}: a variable-length array has no CSV "
                              "columns")
        else:
            labels = lcm_schema.WHEELS if name in wheels else range(size)
            out += [(f"{name}_{label}", name, i) for i, label in enumerate(labels)]
    return out


def csv_value(value):
    return int(value) if isinstance(value, bool) else value


def write_csv(log, out, build, structs):
    """Writes CHANNEL.csv files into the folder `out`; returns as write_mcap."""
    counts, skipped, files = {}, {}, {}
    out.mkdir(parents=True)
    try:
        for channel, timestamp, name, msg in messages(log, build, structs, skipped):
            if channel not in files:
                f = open(out / f"{channel}.csv", "w", newline="")
                columns = csv_columns(structs[name])
                files[channel] = (f, csv.writer(f), columns)
                files[channel][1].writerow(["log_time_ns"] + [c[0] for c in columns])
            _, writer, columns = files[channel]
            row = [getattr(msg, field) if i is None else getattr(msg, field)[i]
                   for _, field, i in columns]
            writer.writerow([timestamp * 1000] + [csv_value(v) for v in row])
            counts[channel] = counts.get(channel, 0) + 1
    finally:
        for f, _, _ in files.values():
            f.close()
    return counts, skipped


def staged(out, fmt):
    """A temporary path beside `out` to write to; raises ExportError if `out` is a folder
    that a CSV export would not replace (it holds more than .csv files) or a folder given
    for an MCAP file."""
    if fmt == "mcap" and out.is_dir():
        raise ExportError(f"{out}: is a folder (--out names the .mcap file)")
    if fmt == "csv" and out.exists():
        if not out.is_dir() or any(p.suffix != ".csv" for p in out.iterdir()):
            raise ExportError(f"{out}: exists and is not a folder of CSV files; not replaced")
    out.parent.mkdir(parents=True, exist_ok=True)
    return out.with_name(f".{out.name}.tmp-{os.getpid()}")


def export(args):
    """Checks the log, writes the output; returns (log, out, counts, skipped)."""
    log, out = log_and_out(args)
    occlog.check_log(log)
    structs, schemas = load_types(args.build)
    tmp = staged(out, args.format)
    try:
        if args.format == "mcap":
            counts, skipped = write_mcap(log, tmp, args.build, structs, schemas)
        else:
            counts, skipped = write_csv(log, tmp, args.build, structs)
        if out.is_dir():
            shutil.rmtree(out)
        os.replace(tmp, out)
    finally:
        if tmp.is_dir():
            shutil.rmtree(tmp)
        elif tmp.exists():
            tmp.unlink()
    return log, out, counts, skipped


def main(argv=None):
    args = parse_args(argv)
    try:
        log, out, counts, skipped = export(args)
    except (occlog.LogDamaged, ExportError, lcm_schema.LcmSyntaxError) as e:
        print(f"occ export: error: {e}", file=sys.stderr)
        return 1
    except OSError as e:
        print(f"occ export: error: {e}", file=sys.stderr)
        return 1
    total = sum(counts.values())
    print(f"[export] {out}: {total} messages on {len(counts)} channels from {log}")
    if skipped:
        listed = ", ".join(f"{c} ({n})" for c, n in sorted(skipped.items()))
        print(f"[export] skipped {sum(skipped.values())} messages of unknown channels: "
              f"{listed}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
