#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# gate_no_ldiv_detects: no_ldiv_reach.py fails on tests/gates/data/ldiv_reach.dis, a
# disassembly in which ecu_tick reaches a 64-bit division directly (through a tail call)
# and through a HAL port operation, and names both paths and nothing else.
#   usage: no_ldiv_selftest.sh PYTHON GATES_DIR
set -u
py=$1
gates=$2
err=$("$py" "$gates/no_ldiv_reach.py" --disasm "$gates/data/ldiv_reach.dis" \
      --indirect port_op 2>&1 >/dev/null)
rc=$?
fail() { echo "gate_no_ldiv_detects: $1" >&2; echo "$err" >&2; exit 1; }
[ "$rc" = 1 ] || fail "exit status $rc, want 1"
echo "$err" | grep -q 'ecu_tick -> step_a -> div_helper -> __aeabi_uldivmod$' \
    || fail "the tail-call path is not named"
echo "$err" | grep -q 'ecu_tick -> port_op -> __aeabi_ldivmod$' \
    || fail "the indirect-call path is not named"
echo "$err" | grep -q '__divmoddi4' && fail "an unreachable division is reported"
echo "gate_no_ldiv_detects: both paths named, exit 1"
