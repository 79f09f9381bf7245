#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# qemu_peek.sh — run an unmodified Cortex-M image in qemu for about 2 s (-icount
# shift=0,sleep=off: virtual time follows the instruction count only, so a loaded host
# cannot bunch the ticks up), then read NWORDS 32-bit words of the static SYMBOL through
# qemu's monitor (xp) and print them, space separated (0x... each). The boot smoke tests
# of the ports (gate_target_smoke, hal_stm32f4_boot) decode them.
#   qemu_peek.sh QEMU_SYSTEM_ARM NM ELF SYMBOL NWORDS QEMU_MACHINE_ARGS...
# Exit 2: ELF not built or SYMBOL not in it; 1: fewer words than asked (qemu said nothing).
set -u
qemu=$1; nm=$2; elf=$3; symbol=$4; nwords=$5
shift 5
if [ ! -f "$elf" ]; then
    echo "$elf: not built (build the Cortex-M4 tree first, or set CABSUSP_M4_BUILD_DIR)"
    exit 2
fi
addr=$("$nm" "$elf" | awk -v s="$symbol" '$3 == s { print $1 }')
if [ -z "$addr" ]; then echo "no $symbol in $elf"; exit 2; fi
# xp prints "<address>: w0 w1 w2 w3" lines; keep the words of those lines.
out=$( (sleep 2; echo "xp /${nwords}wx 0x$addr"; sleep 0.3; echo quit) |
       timeout 30 "$qemu" "$@" -nographic -serial none \
           -monitor stdio -icount shift=0,sleep=off -kernel "$elf" 2>&1 | tr -d '\r' |
       grep -a -o '[0-9a-f]\{16\}: \(0x[0-9a-f]\{8\} *\)*' | sed 's/^[0-9a-f]*://' | tr '\n' ' ')
set -- $out
if [ $# -lt "$nwords" ]; then echo "no monitor output from qemu (got: $out)"; exit 1; fi
echo "$@"
