#!/usr/bin/env python3
"""Lists C++ functions longer than a limit (default 80 lines), longest first.

A function is a brace block that opens after a parameter list `)` (with optional
qualifiers such as `const`, `override`, `noexcept` or a trailing return / initializer
list) at namespace or class scope; its length counts the lines from its signature's
first line to the closing brace. Lambdas inside a function count toward it. The scan
strips comments, string and character literals first, so braces inside them do not
count. It is a text scan, not a compiler: macros that open blocks would confuse it
(OCC has none).

usage: tools/function_lengths.py [--limit N] DIR_OR_FILE...
exit status: 0 when no function exceeds the limit, 1 otherwise.
"""
import argparse
import pathlib
import re
import sys

SOURCES = (".cc", ".h", ".cpp", ".hpp")


def strip(text):
    """Replaces comments and literals by spaces, keeping the line breaks."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (j + 1 - i))
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


# What may stand between a parameter list's ')' and the body's '{'.
TAIL = re.compile(r"\)\s*(const|override|final|noexcept|mutable|->[^{;]*|\s|:[^;{}]*"
                  r"(\([^;{}]*\)|\{[^;{}]*\})?)*$", re.S)


def functions(path):
    text = strip(path.read_text(encoding="utf-8", errors="replace"))
    stack = []  # (kind, start_line)
    line = 1
    last_stmt = 0  # index just after the last ';', '{' or '}' at this scope
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            head = text[last_stmt:i]
            in_function = any(kind == "function" for kind, *_ in stack)
            kind = "block"
            if not in_function and TAIL.search(head.rstrip()) and "(" in head:
                first = last_stmt + len(head) - len(head.lstrip())
                kind = "function"
                stack.append((kind, text.count("\n", 0, first) + 1, head.strip()))
            else:
                stack.append((kind, line, ""))
            last_stmt = i + 1
        elif c == "}":
            if stack:
                kind, start, head = stack.pop()
                if kind == "function":
                    name = re.sub(r"\s+", " ", head.split("(")[0]).split(" ")[-1]
                    yield name, start, line
            last_stmt = i + 1
        elif c == ";":
            last_stmt = i + 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--limit", type=int, default=80, help="longest allowed (lines)")
    ap.add_argument("paths", nargs="+", help="folders or files to scan")
    args = ap.parse_args()
    rows = []
    for p in map(pathlib.Path, args.paths):
        if not p.exists():
            sys.exit(f"function_lengths: {p}: no such file or folder")
        files = [p] if p.is_file() else sorted(f for f in p.rglob("*") if f.suffix in SOURCES)
        for f in files:
            for name, start, end in functions(f):
                rows.append((end - start + 1, f"{f}:{start}-{end}", name))
    long = sorted((r for r in rows if r[0] > args.limit), reverse=True)
    for n, where, name in long:
        print(f"{n:5d}  {where}  {name}")
    print(f"{len(long)} of {len(rows)} functions longer than {args.limit} lines")
    return 1 if long else 0


if __name__ == "__main__":
    sys.exit(main())
