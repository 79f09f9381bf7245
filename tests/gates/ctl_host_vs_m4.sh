#!/bin/sh
# ctl_host_vs_m4.sh — bit-exactness of cabsusp-ctl: the host build and the Cortex-M4 build
# (under qemu, tools/qemu-m4-run) on the same input and arguments must print byte-identical
# stdout, the same stderr and the same exit status.
#
#   ctl_host_vs_m4.sh HOST_CTL M4_CTL_ELF QEMU_M4_RUN INPUT_CSV WORK_DIR [ARGS...]
#
# Exit 0 identical; 1 different (a diff is printed); 2 bad usage or a missing program.
set -u
if [ $# -lt 5 ]; then
    echo "usage: ctl_host_vs_m4.sh HOST_CTL M4_CTL_ELF QEMU_M4_RUN INPUT_CSV WORK_DIR [ARGS...]" >&2
    exit 2
fi
host=$1; elf=$2; run=$3; input=$4; work=$5
shift 5
for f in "$host" "$elf" "$run" "$input"; do
    if [ ! -f "$f" ]; then
        echo "ctl_host_vs_m4.sh: $f: not found (is the Cortex-M4 tree built? CABSUSP_M4_BUILD_DIR)" >&2
        exit 2
    fi
done
mkdir -p "$work" || exit 2

"$host" "$@" < "$input" > "$work/host.out" 2> "$work/host.err"
hs=$?
"$run" "$elf" "$@" < "$input" > "$work/m4.out" 2> "$work/m4.err"
ms=$?

ok=0
if ! cmp -s "$work/host.out" "$work/m4.out"; then
    echo "stdout differs (host < > m4), args: $*"
    diff "$work/host.out" "$work/m4.out" | head -40
    ok=1
fi
if ! cmp -s "$work/host.err" "$work/m4.err"; then
    echo "stderr differs (host < > m4), args: $*"
    diff "$work/host.err" "$work/m4.err" | head -20
    ok=1
fi
if [ "$hs" != "$ms" ]; then
    echo "exit status differs: host $hs, m4 $ms"
    ok=1
fi
if [ $ok = 0 ]; then
    echo "identical: $(wc -l < "$work/host.out") lines, exit status $hs, args: $*"
fi
exit $ok
