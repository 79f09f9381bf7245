#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# gate_no_ldiv_detects: no_ldiv_reach.py on tests/gates/data/ldiv_reach.dis (its header
# says what it plants). From SysTick_Handler it must fail naming the tail-call path, the
# veneer paths (a helper's veneer by name, a long-branch veneer followed to its target)
# and the two address-taken paths behind blx r3, and not the helper only the vector table
# reaches; `ldr.w pc, [r3, #4]` and `mov pc, r2` must count as indirect branches, and the
# returns `ldr.w pc, [sp], #4` and `ldmia.w sp!, {..., pc}` must not; with two --root, a
# path from the second is found.
#   usage: no_ldiv_selftest.sh PYTHON GATES_DIR
set -u
py=$1
gates=$2
dis=$gates/data/ldiv_reach.dis
err=
run() { err=$("$py" "$gates/no_ldiv_reach.py" --disasm "$dis" "$@" 2>&1 >/dev/null); }
fail() { echo "gate_no_ldiv_detects: $1" >&2; echo "$err" >&2; exit 1; }
has() { echo "$err" | grep -q -- "$1" || fail "$2"; }

run; rc=$?
[ "$rc" = 1 ] || fail "from SysTick_Handler: exit status $rc, want 1"
has 'SysTick_Handler -> ecu_tick -> step_a -> div_helper -> __aeabi_uldivmod$' \
    "the tail-call path is not named"
has '__aeabi_ldivmod_veneer reachable: SysTick_Handler -> ecu_tick -> port_op -> __aeabi_ldivmod_veneer$' \
    "the helper's veneer (matched by name) is not named"
has 'SysTick_Handler -> ecu_tick -> step_b -> far_helper_veneer -> far_helper -> __udivdi3$' \
    "the path through the long-branch veneer is not named"
has 'SysTick_Handler -> ecu_tick -> table_op -> __moddi3$' \
    "the address-taken path behind blx r3 is not named"
echo "$err" | grep -q '__divmoddi4' && fail "a division reached only from the vector table is reported"

run --root dispatch --via dispatch; rc=$?
[ "$rc" = 1 ] || fail "ldr.w pc, [r3, #4]: exit status $rc, want 1"
has 'dispatch -> table_op -> __moddi3$' "ldr.w pc, [r3, #4] is not an indirect branch"

run --root jumper --via jumper; rc=$?
[ "$rc" = 1 ] || fail "mov pc, r2: exit status $rc, want 1"
has 'jumper -> table_op -> __moddi3$' "mov pc, r2 is not an indirect branch"

run --root step_b --via step_b; rc=$?
[ "$rc" = 1 ] || fail "step_b: exit status $rc, want 1"
echo "$err" | grep -q 'port_op\|table_op' && fail "ldr.w pc, [sp], #4 counted as an indirect branch"

run --root ret_only --via ret_only; rc=$?
[ "$rc" = 0 ] || fail "ldmia.w sp!, {r4, pc} counted as an indirect branch (exit $rc)"

run --root ret_only --root jumper --via ret_only --via jumper; rc=$?
[ "$rc" = 1 ] || fail "two roots: exit status $rc, want 1 (jumper's path)"
has 'jumper -> table_op -> __moddi3$' "a path from the second --root is not named"

run --via nowhere; rc=$?
[ "$rc" = 2 ] || fail "an unknown --via name: exit status $rc, want 2"
echo "gate_no_ldiv_detects: every planted path named, returns not taken as branches"
