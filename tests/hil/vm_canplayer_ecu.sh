#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_vm_canplayer_ecu: can-utils' canplayer plays a recorded log of SENSOR frames (N samples,
# 1 ms apart, written by hil_loop_log --sensors-only) into vcan0 inside tools/vcanvm while
# cabsusp-ecu --bus vcan0 answers; candump -L vcan0 captures the bus. On the host:
#  - the capture is candump log format and holds every SENSOR frame played and N/5
#    DAMPER_CMD + N/5 ECU_STATUS from the ECU;
#  - cabsusp-ecu stopped cleanly on SIGTERM (exit 0) and its statistics show N samples,
#    N/5 control steps and no rejection;
#  - cabsusp-replay --ecu on the capture: the in-process firmware reproduces every
#    DAMPER_CMD that the ECU on vcan0 sent, SEQ by SEQ (exit 0).
# usage: vm_canplayer_ecu.sh VCANVM CACHE CABSUSP_ECU CABSUSP_REPLAY LOOP_LOG [N]
set -u
vcanvm=$1 cache=$2 ecu=$3 replay=$4 looplog=$5 n=${6:-2000}
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "vm_canplayer_ecu: FAIL: $*"; exit 1; }
canplayer=$(command -v canplayer) && candump=$(command -v candump) ||
    fail "canplayer/candump not found: install can-utils"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$looplog" "$tmp/sensors.log" "$n" --sensors-only || fail "hil_loop_log"
"$vcanvm" --cache "$cache" --timeout 150 --native-ok \
    --file "$canplayer" --file "$candump" --file "$ecu" \
    --file "$tmp/sensors.log:sensors.log" \
    --file "$here/vm_canplayer_ecu_guest.sh:guest.sh" \
    --out dump.log:"$tmp/dump.log" --out ecu.txt:"$tmp/ecu.txt" \
    -- sh guest.sh
rc=$?
[ "$rc" -eq 0 ] || fail "vcanvm exited with $rc"
re='^\([0-9]+\.[0-9]{6}\) vcan0 [0-9A-F]{3}#([0-9A-F]{2})*$'
bad=$(grep -cvE "$re" "$tmp/dump.log")
[ "$bad" -eq 0 ] || fail "$bad lines of the capture are not candump log format"
sa=$(grep -c ' 110#' "$tmp/dump.log"); sb=$(grep -c ' 111#' "$tmp/dump.log")
cmd=$(grep -c ' 100#' "$tmp/dump.log"); st=$(grep -c ' 300#' "$tmp/dump.log")
[ "$sa" -eq "$n" ] && [ "$sb" -eq "$n" ] || fail "capture has $sa SENSOR_A, $sb SENSOR_B, want $n"
[ "$cmd" -eq $((n / 5)) ] && [ "$st" -eq $((n / 5)) ] ||
    fail "capture has $cmd DAMPER_CMD, $st ECU_STATUS, want $((n / 5)) each"
sed -E 's/^\([0-9.]+\) //' "$tmp/dump.log" | grep -E ' 11[01]#' > "$tmp/played.frames"
sed -E 's/^\([0-9.]+\) //' "$tmp/sensors.log" > "$tmp/sent.frames"
cmp -s "$tmp/played.frames" "$tmp/sent.frames" || fail "captured SENSOR frames differ from the log played"
grep -q "^samples $n control_steps $((n / 5)) " "$tmp/ecu.txt" || fail "ECU stats: $(cat "$tmp/ecu.txt")"
grep -q "^SENSOR_A .*dlc 0 crc 0 range 0 repeat 0 late 0" "$tmp/ecu.txt" || fail "ECU rejected frames"
"$replay" --log "$tmp/dump.log" --ecu > "$tmp/replay.txt"; rrc=$?
cat "$tmp/replay.txt"
[ "$rrc" -eq 0 ] || fail "cabsusp-replay --ecu on the capture: exit $rrc"
echo "vm_canplayer_ecu: OK: canplayer played $((2 * n)) SENSOR frames, cabsusp-ecu on vcan0 answered $cmd DAMPER_CMD, all reproduced in-process"
