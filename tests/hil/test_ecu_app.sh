#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_ecu_node_app: the cabsusp-ecu program. --help exits 0; bad usage exits 2; a bus that
# cannot be opened (here: no CAN in the kernel, or no such interface) exits 1 naming it;
# --bus inproc runs (with its note) until SIGTERM / SIGINT, then exits 0 after printing its
# statistics (per-stream counts, rejections by reason); --realtime likewise.
# usage: test_ecu_app.sh CABSUSP_ECU WORKDIR
set -u
ecu=$1 work=$2
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
"$ecu" --help > help.txt; rc=$?
[ "$rc" -eq 0 ] && grep -q -- '--realtime' help.txt || fail "--help: exit $rc"
"$ecu" 2> err.txt; rc=$?
[ "$rc" -eq 2 ] || fail "no --bus: exit $rc"
"$ecu" --bus 2> err.txt; rc=$?
[ "$rc" -eq 2 ] || fail "--bus without a value: exit $rc"
"$ecu" --bus inproc --bogus 2> err.txt; rc=$?
[ "$rc" -eq 2 ] || fail "unknown option: exit $rc"
"$ecu" --bus nosuchcan7 2> err.txt; rc=$?
[ "$rc" -eq 1 ] && grep -q 'nosuchcan7' err.txt || fail "bad bus: exit $rc: $(cat err.txt)"
for sig in TERM INT; do
    for mode in "" --realtime; do
        "$ecu" --bus inproc $mode > out.txt 2> err.txt &
        pid=$!
        sleep 0.5
        kill -"$sig" "$pid"
        wait "$pid"; rc=$?
        [ "$rc" -eq 0 ] || fail "SIG$sig $mode: exit $rc"
        grep -q 'note: --bus inproc' err.txt || fail "no inproc note"
        grep -q '^cabsusp-ecu: stopped (signal)' out.txt || fail "SIG$sig: $(cat out.txt)"
        grep -q '^SENSOR_A .*rejected: dlc 0 crc 0 range 0 repeat 0 late 0' out.txt || fail "stats"
        grep -q '^other .*unknown_id 0' out.txt || fail "stats (other)"
        if [ -n "$mode" ]; then
            # 0.3 s on the real-time clock: a few hundred ticks, all stale (no plant)
            grep -qE '^samples [1-9][0-9]+ control_steps [1-9]' out.txt || fail "realtime ticks: $(cat out.txt)"
        fi
    done
done
echo "OK: cabsusp-ecu --help/usage/bus failure exit 0/2/1; SIGTERM/SIGINT stop it with its statistics"
