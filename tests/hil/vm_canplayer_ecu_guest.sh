#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_vm_canplayer_ecu's command inside tools/vcanvm: candump -L logs vcan0 while
# cabsusp-ecu --bus vcan0 runs and can-utils' canplayer plays sensors.log into vcan0;
# then SIGTERM stops the ECU (it prints its statistics) and candump.
# Writes dump.log (candump -L) and ecu.txt (cabsusp-ecu's stdout+stderr).
# A large receive buffer (root in the guest may force it): under TCG on a loaded host
# candump can fall behind canplayer for a moment and the kernel would drop frames.
candump -r 8388608 -L vcan0 > dump.log &
cpid=$!
cabsusp-ecu --bus vcan0 > ecu.txt 2>&1 &
epid=$!
# wait (up to 10 s) until both raw sockets are bound to vcan0
i=0
while [ "$i" -lt 100 ]; do
    [ "$(grep -cE '^ +vcan0 .* raw$' /proc/net/can/rcvlist_all 2>/dev/null)" -ge 2 ] && break
    sleep 0.1
    i=$((i + 1))
done
[ "${VCANVM:-}" = vm ] || sleep 1
canplayer -I sensors.log || { echo "canplayer failed: $?"; exit 3; }
sleep 1
kill -TERM "$epid"
wait "$epid"; erc=$?
kill -TERM "$cpid"
wait "$cpid"
echo "cabsusp-ecu exited with $erc"
cat ecu.txt
[ "$erc" -eq 0 ]
