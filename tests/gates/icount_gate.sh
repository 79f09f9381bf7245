# SPDX-License-Identifier: Apache-2.0
# icount_gate.sh — sourced by the gates of the Cortex-M4 instruction counters
# (ecu_cycles_test.sh, mil_cycles_test.sh): the run they share.
#   icount_gate_run NAME QEMU_M4_RUN ELF CSV
# runs ELF on CSV under the runner with QEMU_M4_ICOUNT=1 and prints its output; leaves the
# output in "$tmp.out" (files "$tmp".* are removed on exit) and the input's data rows in
# $rows. Exits 2 if ELF is not built, 1 if the run fails.
icount_gate_run() {
    if [ ! -f "$3" ]; then
        echo "$3: not built (build the Cortex-M4 tree first, or set CABSUSP_M4_BUILD_DIR)"
        exit 2
    fi
    tmp=${TMPDIR:-/tmp}/$1.$$
    trap 'rm -f "$tmp".*' EXIT
    rows=$(($(wc -l < "$4") - 1))
    QEMU_M4_ICOUNT=1 "$2" "$3" < "$4" > "$tmp.out"
    icount_status=$?
    cat "$tmp.out"
    [ "$icount_status" -eq 0 ] || { echo "FAIL: exit $icount_status"; exit 1; }
}
