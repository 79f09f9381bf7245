#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# vcan_vm_status: tools/vcanvm reports what happened inside the VM through its exit status:
# the command's own status (0, 1 from `false`, 7, 127 for a missing command), 124 on timeout,
# 125 on a setup failure (a missing --file, detected before booting; an interface the init
# cannot create; a missing --out file); the command's output comes through on stdout and the
# verdict line on stderr.
# usage: vm_status.sh VCANVM CACHE
set -u
vcanvm=$1
cache=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

expect() {  # expect WANT_RC DESCRIPTION -- vcanvm args
    want=$1
    what=$2
    shift 3
    "$vcanvm" --cache "$cache" "$@" > "$tmp/out" 2> "$tmp/err"
    rc=$?
    if [ "$rc" -eq "$want" ]; then
        echo "ok: $what: exit $rc"
    else
        echo "FAILED: $what: exit $rc, wanted $want"
        sed 's/^/  stdout| /' "$tmp/out"
        sed 's/^/  stderr| /' "$tmp/err"
        fails=$((fails + 1))
    fi
}

expect 7 "command exits 7" -- --timeout 100 -- sh -c 'echo to-stdout; echo to-stderr >&2; exit 7'
if ! grep -qx 'to-stdout' "$tmp/out" || ! grep -qx 'to-stderr' "$tmp/out"; then
    echo "FAILED: the command's output did not come through on stdout"; fails=$((fails + 1))
fi
if ! grep -q 'VCANVM-RESULT: FAIL rc=7' "$tmp/err"; then
    echo "FAILED: no 'VCANVM-RESULT: FAIL rc=7' verdict on stderr"; fails=$((fails + 1))
fi
expect 1 "false" -- --timeout 100 -- false
expect 127 "missing command" -- --timeout 100 -- no-such-command
expect 124 "timeout" -- --timeout 10 -- sleep 600
grep -q 'TIMEOUT after 10 s' "$tmp/err" || { echo "FAILED: no TIMEOUT message"; fails=$((fails + 1)); }
expect 125 "missing --file" -- --file /nonexistent/file -- true
grep -q 'setup failure' "$tmp/err" || { echo "FAILED: no setup failure message"; fails=$((fails + 1)); }
expect 125 "setup failure inside the VM (ip link add dev lo type vcan)" -- --timeout 100 --ifaces lo -- true
grep -q 'VM setup failed: ip link add dev lo type vcan' "$tmp/err" || { echo "FAILED: no in-VM setup failure message"; fails=$((fails + 1)); }
expect 125 "--out of a file the command did not write" -- --timeout 100 --out nothing.txt:"$tmp/x" -- true
expect 0 "--env and --out round trip" -- --timeout 100 --env GREETING='a b' \
    --out /work/o.bin:"$tmp/o.bin" --out d:"$tmp/d" \
    -- sh -c 'printf "%s\n" "$GREETING"; printf "\000\001\377$GREETING" > o.bin; mkdir -p d/s; echo deep > d/s/x.txt'
printf '\000\001\377a b' > "$tmp/want.bin"
cmp -s "$tmp/o.bin" "$tmp/want.bin" || { echo "FAILED: --out bytes differ"; fails=$((fails + 1)); }
[ "$(cat "$tmp/d/s/x.txt" 2>/dev/null)" = deep ] || { echo "FAILED: --out of a directory"; fails=$((fails + 1)); }
grep -qx 'a b' "$tmp/out" || { echo "FAILED: --env value not seen"; fails=$((fails + 1)); }
[ "$fails" -eq 0 ] && echo "vm_status: all OK"
[ "$fails" -eq 0 ]
