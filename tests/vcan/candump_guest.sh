#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# Runs where SocketCAN exists (tools/vcanvm's VM or a vcan-capable host), in vcanvm's
# working directory: candump logs vcan0 and vcan1 while cangen sends N frames on each.
# Writes dump.log (candump -L) and sent.log (cangen -v, bytes dot-separated); the host
# script compares them.
n=${1:-500}
total=$((2 * n))
candump -L -r 4194304 -n "$total" -T 10000 vcan0 vcan1 > dump.log &
pid=$!
# Wait (up to 10 s) until candump's raw sockets are bound to both interfaces.
i=0
while [ "$i" -lt 100 ]; do
    [ "$(grep -cE '^ +vcan[01] .* raw$' /proc/net/can/rcvlist_all 2>/dev/null)" -ge 2 ] && break
    sleep 0.1
    i=$((i + 1))
done
[ "${VCANVM:-}" = vm ] || sleep 1   # a host may have other receivers on vcan0/vcan1
for i in vcan0 vcan1; do
    cangen "$i" -n "$n" -g 0 -p 100 -I i -L i -D i -v >> sent.log || exit 3
done
wait "$pid" || { echo "candump_guest: candump exited with $?"; exit 4; }
got=$(wc -l < dump.log)
echo "candump_guest: cangen sent $(wc -l < sent.log) frames, candump logged $got"
[ "$got" -eq "$total" ]
