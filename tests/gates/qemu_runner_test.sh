#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# qemu_runner_test.sh — gate_qemu_runner: the semihosted qemu image support works:
# qemu-hello.elf (tests/gates/qemu_hello.c, built by the Cortex-M4 tree) sees its .data
# and .bss initialised, its arguments (commas included), stdin, and its exit status
# comes back through tools/qemu-m4-run; an unknown --machine is refused (exit 2).
#   qemu_runner_test.sh QEMU_M4_RUN HELLO_ELF [MACHINE OBJDUMP]
# With MACHINE (gate_qemu_runner_stm32f4: netduinoplus2, qemu-hello-stm32f4.elf) the runs
# use --machine MACHINE, and OBJDUMP first checks that the image is on the STM32F4 map:
# the vector table at 0x08000000 in flash, .data run in SRAM (0x2000xxxx) but loaded in
# flash (0x080xxxxx). qemu writes only the load addresses, so data=42 then shows that
# f4_startup.c's reset handler copied .data to SRAM.
set -u
run=$1; elf=$2; machine=${3:-}; objdump=${4:-}
if [ ! -f "$elf" ]; then
    echo "$elf: not built (build the Cortex-M4 tree first, or set CABSUSP_M4_BUILD_DIR)"
    exit 2
fi
tmp=${TMPDIR:-/tmp}/qemu_runner_test.$$
trap 'rm -f "$tmp".*' EXIT
fail=0
if [ -n "$machine" ]; then
    set -- --machine "$machine"
    if [ -n "$objdump" ]; then
        # objdump -h: idx name size VMA LMA ...
        "$objdump" -h "$elf" > "$tmp.h" || exit 2
        vec=$(awk '$2 == ".isr_vector" { print $4 " " $5 }' "$tmp.h")
        dat=$(awk '$2 == ".data" { print $4 " " $5 }' "$tmp.h")
        [ "$vec" = "08000000 08000000" ] ||
            { echo "vector table at VMA LMA '$vec', want 08000000 08000000 (flash)"; fail=1; }
        case "$dat" in
            2000????\ 080?????) ;;
            *) echo ".data at VMA LMA '$dat', want SRAM 2000xxxx stored in flash 080xxxxx"; fail=1 ;;
        esac
    fi
else
    set --
fi
printf 'a,b\n1,2\n' > "$tmp.in"
cat > "$tmp.want" <<'WANT'
data=42 bss=0 argc=5
arg1=--mode
arg2=sa,x
arg3=--exit
arg4=3
1:a,b
2:1,2
lines=2
WANT
"$run" "$@" "$elf" --mode sa,x --exit 3 < "$tmp.in" > "$tmp.out"
st=$?
if ! cmp -s "$tmp.want" "$tmp.out"; then
    echo "output differs:"; diff "$tmp.want" "$tmp.out"; fail=1
fi
if [ $st != 3 ]; then echo "exit status $st, want 3"; fail=1; fi
"$run" "$@" "$elf" --exit 0 < /dev/null > "$tmp.out"
st=$?
if [ $st != 0 ] || ! grep -qx 'lines=0' "$tmp.out"; then
    echo "empty stdin: status $st, output:"; cat "$tmp.out"; fail=1
fi
"$run" "$@" "$elf" "a b" < /dev/null > /dev/null 2>&1
st=$?
if [ $st != 2 ]; then echo "argument with a space: status $st, want 2 (refused)"; fail=1; fi
"$run" --machine nosuch "$elf" < /dev/null > /dev/null 2> "$tmp.err"
st=$?
if [ $st != 2 ] || ! grep -q "machine 'nosuch'" "$tmp.err"; then
    echo "unknown machine: status $st, want 2 and a message naming it:"; cat "$tmp.err"; fail=1
fi
[ $fail = 0 ] && echo "qemu runner${machine:+ on $machine}: argv, stdin, stdout, .data/.bss and exit status pass through"
exit $fail
