#!/usr/bin/env bash
# Inside a private network namespace: occ_record and lcm-logger record the same burst of
# motor states (50 000 messages at 50 kHz, a lockstep graph's rate of messages, while the
# machine may be busy); occ_record must have every message, each seq once, in order.
# lcm-logger's count is printed beside it (its 30-message queue drops some under load).
# Usage: record_burst_test.sh BUILD_DIR LCM_BIN_DIR PYTHON
set -uo pipefail
build=$1 lcm_bin=$2 python=$3
n=50000
url="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$build/bin/occ_record" --lcm-url "$url" --channel "OCC_MOTOR_STATE" "$tmp/record.lcmlog" \
  2> "$tmp/record.err" &
recorder=$!
"$lcm_bin/lcm-logger" -q -f --lcm-url="$url" "$tmp/logger.lcmlog" &
logger=$!
sleep 0.5
"$build/bin/occ_lcm_exchange" --lcm-url "$url" send --seq 1 --count-up --repeat $n \
  --interval-us 20 || { echo "FAIL: the publisher failed"; exit 1; }
sleep 1
kill -INT $recorder $logger
wait $recorder; rc=$?
wait $logger
[ $rc -eq 0 ] || { echo "FAIL: occ_record exited $rc"; cat "$tmp/record.err"; exit 1; }
"$python" - "$tmp/record.lcmlog" "$tmp/logger.lcmlog" $n <<'PY'
import sys
import lcm
record, logger, n = sys.argv[1], sys.argv[2], int(sys.argv[3])

def seqs(path):
    # motor_state_t starts with its 8-byte fingerprint, then int64 utime and int64 seq.
    return [int.from_bytes(e.data[16:24], "big", signed=True) for e in lcm.EventLog(path, "r")]

got, logged = seqs(record), seqs(logger)
print(f"{n} published: occ_record recorded {len(got)}, lcm-logger {len(logged)}")
if got != list(range(1, n + 1)):
    missing = sorted(set(range(1, n + 1)) - set(got))
    print(f"FAIL: occ_record lost {len(missing)} (first {missing[:5]}) or reordered")
    sys.exit(1)
PY
