#!/usr/bin/env python3
"""JSON Schemas (draft 2020-12) of OCC's LCM types, from lcmtypes/*.lcm, and the JSON form
of a decoded message that each schema describes.

The parser reads the subset of the LCM language OCC's types use: one `package`, structs of
primitive fields (int8_t .. int64_t, byte, float, double, string, boolean), fixed arrays
(`double velocity_rad_s[4]`) and arrays sized by an earlier field (`double v[n]`), and `//`
comments: the ones above a struct describe it, the one after a field (and its continuation
lines) describe that field.

JSON form of a message (what `to_json` builds and `schema` describes):
  - every LCM field under its own name; arrays as JSON arrays in LCM order;
  - a float or double that is NaN or infinite as null (JSON has no such numbers);
  - per-wheel arrays: where the struct's comment (or the field's) names the wheel order
    FL, FR, RR, RL, every array of 4 elements is also given as NAME_wheels, an object
    {"FL": .., "FR": .., "RR": .., "RL": ..} in that order, so that a plot can be labelled
    by wheel (`/OCC_MOTOR_STATE.velocity_rad_s_wheels.FL`) as well as by index.
Integers are written exactly (int64 beyond 2**53 loses precision in JavaScript readers;
OCC's microsecond times stay well below that).

At build time (lcmtypes/CMakeLists.txt):  python tools/lcm_schema.py --out DIR FILE.lcm...
writes DIR/<type>.json for every struct.
"""
import argparse
import json
import math
import re
import sys
from pathlib import Path

WHEELS = ("FL", "FR", "RR", "RL")
INTEGER_RANGES = {
    "int8_t": (-2**7, 2**7 - 1), "int16_t": (-2**15, 2**15 - 1),
    "int32_t": (-2**31, 2**31 - 1), "int64_t": (-2**63, 2**63 - 1), "byte": (0, 255),
}
FLOATS = ("float", "double")
FIELD = re.compile(r"^(\w+)\s+(\w+)\s*(?:\[\s*(\w+)\s*\])?\s*;\s*(?://\s*(.*))?$")


class LcmSyntaxError(ValueError):
    """A .lcm file this parser does not read; str() names the file and the line."""


class Struct:
    """One LCM struct: package, name, comment, fields [(type, name, size, comment)] with
    size None (scalar), an int (fixed array) or a field name (variable array), and
    wheels: the wheel names of its per-wheel arrays in index order, or ()."""

    def __init__(self, package, name, comment, fields):
        self.package, self.name, self.comment, self.fields = package, name, comment, fields
        self.wheels = WHEELS if _names_wheels(comment) else ()

    @property
    def full_name(self):
        return f"{self.package}.{self.name}" if self.package else self.name

    def wheel_fields(self):
        """Names of the fields given by wheel as well (NAME_wheels)."""
        return [name for type_, name, size, comment in self.fields
                if size == len(WHEELS) and (self.wheels or _names_wheels(comment))]


def _names_wheels(comment):
    """True if the comment names the four wheels in OCC's order FL, FR, RR, RL."""
    at = [comment.find(w) for w in WHEELS]
    return all(a >= 0 for a in at) and at == sorted(at)


def _field(match, path, number, fields):
    type_, name, size, comment = match.groups()
    if type_ not in INTEGER_RANGES and type_ not in FLOATS + ("string", "boolean"):
        raise LcmSyntaxError(f"{path}:{number}: type '{type_}' is not supported")
    if size is not None and size.isdigit():
        size = int(size)
    elif size is not None and size not in [f[1] for f in fields]:
        raise LcmSyntaxError(f"{path}:{number}: array size '{size}' is not an earlier field")
    return (type_, name, size, (comment or "").strip())


def parse(text, path="<lcm>"):
    """The structs of one .lcm file's text, in order."""
    package, structs, comment, current = "", [], [], None
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("//"):
            note = line[2:].strip()
            if current is not None and current[2]:
                last = current[2][-1]
                current[2][-1] = last[:3] + ((last[3] + " " + note).strip(),)
            elif current is None:
                comment.append(note)
        elif m := re.match(r"^package\s+(\w+)\s*;$", line):
            package = m.group(1)
        elif m := re.match(r"^struct\s+(\w+)\s*(\{)?$", line):
            current = [m.group(1), " ".join(comment), []]
        elif line == "{" and current is not None:
            continue
        elif line == "}" and current is not None:
            structs.append(Struct(package, current[0], current[1], current[2]))
            current, comment = None, []
        elif current is not None and (m := FIELD.match(line)):
            current[2].append(_field(m, path, number, current[2]))
        else:
            raise LcmSyntaxError(f"{path}:{number}: cannot read '{line}'")
    if current is not None:
        raise LcmSyntaxError(f"{path}: struct {current[0]} is not closed")
    return structs


def parse_files(paths):
    """{type name: Struct} of every struct in the .lcm files."""
    out = {}
    for path in paths:
        for struct in parse(Path(path).read_text(), path):
            out[struct.name] = struct
    return out


def _scalar_schema(type_):
    if type_ in INTEGER_RANGES:
        low, high = INTEGER_RANGES[type_]
        return {"type": "integer", "minimum": low, "maximum": high}
    if type_ in FLOATS:
        return {"type": ["number", "null"]}
    return {"type": type_}


def _field_schema(type_, size, comment):
    item = _scalar_schema(type_)
    if size is None:
        out = item
    else:
        out = {"type": "array", "items": item}
        if isinstance(size, int):
            out.update(minItems=size, maxItems=size)
    if comment:
        out = dict(out, description=comment)
    return out


def schema(struct):
    """The draft 2020-12 JSON Schema of the JSON form of `struct`'s messages."""
    props = {}
    for type_, name, size, comment in struct.fields:
        props[name] = _field_schema(type_, size, comment)
    for name in struct.wheel_fields():
        type_, _, _, comment = next(f for f in struct.fields if f[1] == name)
        item = _field_schema(type_, None, "")
        if f"{name}_wheels" in props:
            raise LcmSyntaxError(f"{struct.name}: field {name}_wheels collides with the "
                                 f"per-wheel form of {name}")
        props[f"{name}_wheels"] = {
            "type": "object", "description": f"{name} by wheel" + (f": {comment}" if comment
                                                                  else ""),
            "properties": {w: item for w in WHEELS}, "required": list(WHEELS),
            "additionalProperties": False}
    return {"$schema": "https://json-schema.org/draft/2020-12/schema",
            "title": struct.full_name, "description": struct.comment, "type": "object",
            "properties": props, "required": list(props), "additionalProperties": False}


def _plain(value, type_):
    if type_ in FLOATS and not math.isfinite(value):
        return None
    return value


def to_json(struct, msg):
    """The JSON form (a dict of plain values) of a decoded message of `struct`."""
    out = {}
    for type_, name, size, _ in struct.fields:
        value = getattr(msg, name)
        if size is None:
            out[name] = _plain(value, type_)
        else:
            out[name] = [_plain(v, type_) for v in value]
    for name in struct.wheel_fields():
        out[f"{name}_wheels"] = dict(zip(WHEELS, out[name]))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description="Writes OUT/<type>.json, the JSON Schema of "
                                 "every struct of the given .lcm files (see the module doc).")
    ap.add_argument("--out", required=True, type=Path, help="folder for the schemas")
    ap.add_argument("lcm", nargs="+", type=Path, help=".lcm files")
    args = ap.parse_args(argv)
    try:
        structs = parse_files(args.lcm)
    except LcmSyntaxError as e:
        print(f"lcm_schema: error: {e}", file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    for name, struct in structs.items():
        text = json.dumps(schema(struct), indent=2) + "\n"
        target = args.out / f"{name}.json"
        if not target.exists() or target.read_text() != text:
            target.write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
