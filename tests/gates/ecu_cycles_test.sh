#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# ecu_cycles_test.sh — gate_ecu_cycles: the Cortex-M4 instruction counter of `make bench`
# (tools/bench/ecu_cycles.c) measures what it says. Under -icount shift=0 its calibration
# must find the analytic 40 instructions per SysTick count (1 ns per instruction, 25 MHz
# SysTick on mps2-an386); it times every sample and every fifth-sample control step of
# the input; the ticks, timed in a pass of their own around ecu_tick(), average the
# sample step plus a fifth of the control step to within 20 instructions (the call and
# the reads); a bad row exits 2 naming its line. Figures are printed, never judged.
#   ecu_cycles_test.sh QEMU_M4_RUN ECU_CYCLES_ELF ADC_CSV
set -u
run=$1; elf=$2; csv=$3
. "$(dirname "$0")/icount_gate.sh"
icount_gate_run ecu_cycles_test "$run" "$elf" "$csv"
awk -v rows="$rows" '
  function field(line, key,   n, i, kv) {
    n = split(line, kv, /[ =]/)
    for (i = 1; i < n; i++) if (kv[i] == key) return kv[i + 1] + 0
    return -1
  }
  NR == 1 { res = field($0, "resolution_insn"); n = field($0, "samples"); c = field($0, "control_steps") }
  $1 == "sample_step" || $1 == "control_step" || $1 == "tick" {
    med[$1] = field($0, "median"); worst[$1] = field($0, "worst"); mean[$1] = field($0, "mean")
  }
  END {
    bad = 0
    if (res != 40) { print "FAIL: resolution " res ", want 40 instructions per count"; bad = 1 }
    if (n != rows) { print "FAIL: " n " samples timed, input has " rows; bad = 1 }
    if (c != int(rows / 5)) { print "FAIL: " c " control steps, want " int(rows / 5); bad = 1 }
    for (s in med) {
      if (!(med[s] > 0 && med[s] <= worst[s] && mean[s] <= worst[s])) {
        print "FAIL: " s ": median " med[s] " mean " mean[s] " worst " worst[s]; bad = 1
      }
    }
    if (length(med) != 3) { print "FAIL: missing a step line"; bad = 1 }
    share = mean["sample_step"] + mean["control_step"] * c / n
    if (mean["tick"] < share - 20 || mean["tick"] > share + 20) {
      print "FAIL: tick mean " mean["tick"] " is not sample + control share " share; bad = 1
    }
    if (worst["tick"] < worst["control_step"]) { print "FAIL: tick worst below control worst"; bad = 1 }
    exit bad
  }' "$tmp.out" || exit 1
printf 'llv,rlv,vrel_l,vrel_r,acc_l,acc_r\n1,2,3,4,5,6\n1,2,3,4,5\n' > "$tmp.bad"
QEMU_M4_ICOUNT=1 "$run" "$elf" < "$tmp.bad" > /dev/null 2> "$tmp.err"
st=$?
if [ "$st" -ne 2 ] || ! grep -q "^line 3: " "$tmp.err"; then
    echo "FAIL: a 5-field row: exit $st, stderr:"; cat "$tmp.err"; exit 1
fi
echo "PASS"
