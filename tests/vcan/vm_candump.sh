#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# vcan_vm_candump: can-utils inside tools/vcanvm. cangen sends N frames on vcan0 and vcan1,
# candump -L logs them; both logs come back to the host with --out, and the host checks
# that the candump log has exactly the frames cangen sent, in order, in candump log format
# (6 fractional digits).
# usage: vm_candump.sh VCANVM CACHE [N]
set -u
vcanvm=$1
cache=$2
n=${3:-500}
here=$(cd "$(dirname "$0")" && pwd)
cangen=$(command -v cangen) && candump=$(command -v candump) || {
    echo "vm_candump: cangen/candump not found: install can-utils (tools/deps/install)"
    exit 1
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$vcanvm" --cache "$cache" --timeout 100 --native-ok \
    --file "$cangen" --file "$candump" --file "$here/candump_guest.sh:candump_guest.sh" \
    --out dump.log:"$tmp/dump.log" --out sent.log:"$tmp/sent.log" \
    -- sh candump_guest.sh "$n"
rc=$?
if [ "$rc" -ne 0 ]; then
    echo "vm_candump: vcanvm exited with $rc"
    exit "$rc"
fi
bad=$(grep -cvE '^\([0-9]+\.[0-9]{6}\) vcan[01] [0-9A-F]{3}#([0-9A-F]{2})*$' "$tmp/dump.log")
if [ "$bad" -ne 0 ]; then
    echo "vm_candump: $bad lines of dump.log are not candump log format, e.g.:"
    grep -vE '^\([0-9]+\.[0-9]{6}\) vcan[01] [0-9A-F]{3}#([0-9A-F]{2})*$' "$tmp/dump.log" | head -3
    exit 1
fi
sed -E 's/^\([0-9.]+\) //' "$tmp/dump.log" > "$tmp/dump.frames"
sed -E 's/^ +//; s/ +/ /; s/\.//g' "$tmp/sent.log" > "$tmp/sent.frames"
lines=$(wc -l < "$tmp/dump.frames")
if [ "$lines" -ne $((2 * n)) ] || ! cmp -s "$tmp/dump.frames" "$tmp/sent.frames"; then
    echo "vm_candump: candump's log ($lines lines) differs from what cangen sent:"
    diff "$tmp/sent.frames" "$tmp/dump.frames" | head -10
    exit 1
fi
echo "vm_candump: OK: $lines frames logged by candump match cangen's, e.g. $(sed -n 2p "$tmp/dump.log")"
