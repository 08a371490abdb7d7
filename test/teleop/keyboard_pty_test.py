#!/usr/bin/env python3
"""occ_teleop --source keyboard in a pseudo-terminal: keys arm and drive, q quits with exit
0, and the terminal mode is restored both after q and after SIGTERM.
Usage: keyboard_pty_test.py OCC_TELEOP"""
import os
import pty
import select
import signal
import subprocess
import sys
import termios
import time


def read_for(fd, seconds):
    out = b""
    end = time.time() + seconds
    while time.time() < end:
        r, _, _ = select.select([fd], [], [], 0.05)
        if r:
            try:
                out += os.read(fd, 4096)
            except OSError:
                break
    return out.decode(errors="replace")


def run(binary, finish):
    master, slave = pty.openpty()
    before = termios.tcgetattr(slave)
    p = subprocess.Popen([binary, "--source", "keyboard", "--lcm-url", "memq://"],
                         stdin=slave, stdout=slave, stderr=slave, start_new_session=True)
    out = read_for(master, 1.0)
    raw = termios.tcgetattr(slave)
    os.write(master, b"ww")
    out += read_for(master, 0.5)
    finish(p, master)
    rc = p.wait(timeout=5)
    out += read_for(master, 0.3)
    after = termios.tcgetattr(slave)
    os.close(master)
    os.close(slave)
    return rc, out, before, raw, after


def main():
    binary = sys.argv[1]
    failures = 0

    def check(ok, what):
        nonlocal failures
        print(("ok: " if ok else "FAIL: ") + what)
        failures += 0 if ok else 1

    rc, out, before, raw, after = run(binary, lambda p, m: os.write(m, b"q"))
    check(raw[3] & termios.ECHO == 0 and raw[3] & termios.ICANON == 0,
          "raw mode while running (no echo, no line buffering)")
    check("v +0.010 m/s" in out and "ARMED" in out, "two 'w' presses -> v +0.010 m/s, armed")
    check(rc == 0, f"q quits with exit 0 (got {rc})")
    check(after == before, "terminal mode restored after q")

    rc, out, before, raw, after = run(binary, lambda p, m: p.send_signal(signal.SIGTERM))
    check(rc == 0, f"SIGTERM exits cleanly (got {rc})")
    check(after == before, "terminal mode restored after SIGTERM")
    print("PASS" if failures == 0 else f"FAIL ({failures})")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
