#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# qemu_runner_test.sh — gate_qemu_runner: the semihosted qemu image support works:
# qemu-hello.elf (tests/gates/qemu_hello.c, built by the Cortex-M4 tree) sees its .data
# and .bss initialised, its arguments (commas included), stdin, and its exit status
# comes back through tools/qemu-m4-run.
#   qemu_runner_test.sh QEMU_M4_RUN HELLO_ELF
set -u
run=$1; elf=$2
if [ ! -f "$elf" ]; then
    echo "$elf: not built (build the Cortex-M4 tree first, or set CABSUSP_M4_BUILD_DIR)"
    exit 2
fi
tmp=${TMPDIR:-/tmp}/qemu_runner_test.$$
trap 'rm -f "$tmp".*' EXIT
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
"$run" "$elf" --mode sa,x --exit 3 < "$tmp.in" > "$tmp.out"
st=$?
fail=0
if ! cmp -s "$tmp.want" "$tmp.out"; then
    echo "output differs:"; diff "$tmp.want" "$tmp.out"; fail=1
fi
if [ $st != 3 ]; then echo "exit status $st, want 3"; fail=1; fi
"$run" "$elf" --exit 0 < /dev/null > "$tmp.out"
st=$?
if [ $st != 0 ] || ! grep -qx 'lines=0' "$tmp.out"; then
    echo "empty stdin: status $st, output:"; cat "$tmp.out"; fail=1
fi
"$run" "$elf" "a b" < /dev/null > /dev/null 2>&1
st=$?
if [ $st != 2 ]; then echo "argument with a space: status $st, want 2 (refused)"; fail=1; fi
[ $fail = 0 ] && echo "qemu runner: argv, stdin, stdout, .data/.bss and exit status pass through"
exit $fail
