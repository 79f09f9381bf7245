#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# ctl_host_vs_m4.sh — bit-exactness of cabsusp-ctl: the host build and the Cortex-M4 build
# (under qemu, tools/qemu-m4-run) on the same input and arguments must print byte-identical
# stdout, the same stderr and the same exit status. The same check for any other target
# build run under an emulator (the big-endian PowerPC build under qemu-ppc-static; the
# STM32F4 build, cabsusp-ctl-stm32f4.elf, with QEMU_M4_MACHINE=netduinoplus2 for
# tools/qemu-m4-run): CTL_TARGET names it in the messages (default m4).
#
#   [CTL_TARGET=name] ctl_host_vs_m4.sh HOST_CTL M4_CTL_ELF QEMU_M4_RUN INPUT_CSV WORK_DIR [ARGS...]
#
# Exit 0 identical; 1 different (a diff is printed); 2 bad usage or a missing program.
set -u
if [ $# -lt 5 ]; then
    echo "usage: ctl_host_vs_m4.sh HOST_CTL M4_CTL_ELF QEMU_M4_RUN INPUT_CSV WORK_DIR [ARGS...]" >&2
    exit 2
fi
host=$1; elf=$2; run=$3; input=$4; work=$5
target=${CTL_TARGET:-m4}
shift 5
for f in "$host" "$elf" "$run" "$input"; do
    if [ ! -f "$f" ]; then
        echo "ctl_host_vs_m4.sh: $f: not found (is the $target build there? Cortex-M4: CABSUSP_M4_BUILD_DIR)" >&2
        exit 2
    fi
done
mkdir -p "$work" || exit 2

"$host" "$@" < "$input" > "$work/host.out" 2> "$work/host.err"
hs=$?
"$run" "$elf" "$@" < "$input" > "$work/$target.out" 2> "$work/$target.err"
ms=$?

ok=0
if ! cmp -s "$work/host.out" "$work/$target.out"; then
    echo "stdout differs (host < > $target), args: $*"
    diff "$work/host.out" "$work/$target.out" | head -40
    ok=1
fi
if ! cmp -s "$work/host.err" "$work/$target.err"; then
    echo "stderr differs (host < > $target), args: $*"
    diff "$work/host.err" "$work/$target.err" | head -20
    ok=1
fi
if [ "$hs" != "$ms" ]; then
    echo "exit status differs: host $hs, $target $ms"
    ok=1
fi
if [ $ok = 0 ]; then
    echo "identical: $(wc -l < "$work/host.out") lines, exit status $hs, args: $*"
fi
exit $ok
