#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# target_smoke.sh — gate_target_smoke: the bare-metal reference port runs.
# cabsusp-target-mps2.elf is cabsusp-target.elf's code (start-up, vector table, SysTick,
# ECU task, ADC/DAC layer) linked for qemu's mps2-an386 memory map. qemu runs it for
# about 2 s of wall time (-icount shift=0,sleep=off: virtual time follows the instruction
# count only, so a loaded host cannot bunch the ticks up); its monitor then reads the
# port's hal_target_board_t (main.c's s_board: ms, overruns, adc_overflows, diag_count, dac_code[2]) and checks:
#   - SysTick ran and the ECU published once per five ticks (control step at 200 Hz):
#     ms >= 200, |diag_count - ms/5| <= 1       (.data/.bss set up, vectors, SysTick)
#   - no tick overran and no ADC overflow was seen
#   - both DAC codes = 2048 = 1000 mA: on mps2 the example ADC reads as zero with no
#     conversion ever flagged, so every channel is stale and the fail-safe must put both
#     sides on the 1 A fallback, through driver_write_ma to the DAC registers.
#   target_smoke.sh QEMU_SYSTEM_ARM NM ELF
set -u
qemu=$1; nm=$2; elf=$3
out=$(sh "$(dirname "$0")/qemu_peek.sh" "$qemu" "$nm" "$elf" s_board 5 -M mps2-an386 -cpu cortex-m4)
rc=$?
if [ $rc != 0 ]; then echo "$out"; exit $rc; fi
set -- $out
set -- addr "$@"
ms=$(($2)); overruns=$(($3)); adcovf=$(($4)); diag=$(($5)); dac=$(($6))
dac_l=$((dac & 0xFFFF)); dac_r=$((dac >> 16))
echo "ms=$ms overruns=$overruns adc_overflows=$adcovf diag_count=$diag dac_code=$dac_l,$dac_r"
fail=0
[ "$ms" -ge 200 ] || { echo "SysTick: only $ms ticks"; fail=1; }
d=$((diag - ms / 5))
[ "$d" -ge -1 ] && [ "$d" -le 1 ] || { echo "control steps $diag for $ms ticks, want ms/5"; fail=1; }
[ "$overruns" = 0 ] || { echo "$overruns ticks overran"; fail=1; }
[ "$adcovf" = 0 ] || { echo "$adcovf ADC overflows"; fail=1; }
[ "$dac_l" = 2048 ] && [ "$dac_r" = 2048 ] || { echo "DAC codes $dac_l,$dac_r, want 2048 (1 A fail-safe)"; fail=1; }
[ $fail = 0 ] && echo "reference port: start-up, SysTick 1 kHz, 200 Hz control, fail-safe to the DAC: ok"
exit $fail
