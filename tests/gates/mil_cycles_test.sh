#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# mil_cycles_test.sh — gate_mil_cycles: the instruction counter of the STM32F4's
# MCU-in-the-loop path (tools/bench/mil_cycles.c) measures what it says. Under -icount
# shift=0 its calibration must find 40 instructions per SysTick count; every row of the
# input goes through the loop as two frames and one tick (the program exits 1 otherwise),
# one DAMPER_CMD per fifth sample; the sample figure's mean is the receive mean plus the
# tick mean (to rounding). Figures are printed, never judged (hal/stm32f4/README.md).
#   mil_cycles_test.sh QEMU_M4_RUN MIL_CYCLES_ELF ADC_CSV
set -u
run=$1; elf=$2; csv=$3
. "$(dirname "$0")/icount_gate.sh"
icount_gate_run mil_cycles_test "$run" "$elf" "$csv"
awk -v rows="$rows" '
  function field(line, key,   n, i, kv) {
    n = split(line, kv, /[ =]/)
    for (i = 1; i < n; i++) if (kv[i] == key) return kv[i + 1] + 0
    return -1
  }
  NR == 1 {
    res = field($0, "resolution_insn"); n = field($0, "samples")
    c = field($0, "control_steps"); d = field($0, "damper_cmds")
  }
  $1 == "receive" || $1 == "tick" || $1 == "idle_pass" || $1 == "sample" {
    med[$1] = field($0, "median"); worst[$1] = field($0, "worst"); mean[$1] = field($0, "mean")
  }
  END {
    bad = 0
    if (res != 40) { print "FAIL: resolution " res ", want 40 instructions per count"; bad = 1 }
    if (n != rows) { print "FAIL: " n " samples, input has " rows; bad = 1 }
    if (c != int(rows / 5) || d != c) { print "FAIL: " c " control steps, " d " DAMPER_CMDs, want " int(rows / 5); bad = 1 }
    if (length(med) != 4) { print "FAIL: missing a figure line"; bad = 1 }
    for (s in med) {
      if (!(med[s] > 0 && med[s] <= worst[s] && mean[s] <= worst[s])) {
        print "FAIL: " s ": median " med[s] " mean " mean[s] " worst " worst[s]; bad = 1
      }
    }
    m = mean["receive"] + mean["tick"]
    if (mean["sample"] < m - 0.2 || mean["sample"] > m + 0.2) {
      print "FAIL: sample mean " mean["sample"] " is not receive + tick " m; bad = 1
    }
    exit bad
  }' "$tmp.out" || exit 1
echo "mil-cycles: counter calibrated, every sample two frames and a tick: ok"
