#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# boot_smoke.sh — hal_stm32f4_boot: the STM32F4 image boots on qemu's netduinoplus2
# (an STM32F405: the same core, flash and SRAM map and SysTick; qemu 7.2 models ADC1
# (stm32f2xx-adc at 0x40012000) and TIM2 but not DMA, so no scan ever reaches adc_dma[],
# and leaves RCC, DAC, GPIO and IWDG unimplemented, reading 0). qemu runs the unmodified
# cabsusp-stm32f4.elf for about 2 s (-icount: virtual time from the instruction count);
# its monitor then reads the first nine words of main.c's s_f4_board in f4_hal_board_t's
# field order (checked by test_board_layout in test_f4_hal.c): ms, overruns,
# adc_overruns, adc_torn, diag_count, sysclk_hz, clock, timeouts, dac_code[2]; and checks:
#   - the clock set-up timed out cleanly: HSE and PLL ready flags never came (timeouts = 2),
#     the core stays on the 16 MHz HSI (clock = 2, sysclk_hz = 16000000) and boot went on
#   - SysTick ran the ECU, one control step per five ticks: ms >= 200, |diag - ms/5| <= 1
#   - no DMA scan ever completed, so every input is stale and the fail-safe put both
#     sides on the 1 A fallback: dac_code = 2048 each (1000 mA through driver_write_ma)
#   - qemu has no bxCAN (CAN1 reads 0): the CAN set-up timed out waiting for INAK and the
#     boot went on: can.state = F4_CAN_INIT_TIMEOUT (2), can.timeouts = 1 (words 24, 25:
#     f4_hal_board_t.can at byte 96, checked by test_board_layout too)
# qemu's SysTick counts its own 168 MHz clock, not the 16 MHz the port set up, so the
# tick rate here is not the board's (a board proves 1 kHz; README.md).
# With "mil" (hal_stm32f4_mil_boot, the cabsusp-stm32f4-mil.elf MCU-in-the-loop image):
# the same boot, clock and CAN checks, SysTick counting ms with no overrun, and, as no
# SENSOR frame can come without bxCAN, no ECU tick (diag_count = 0: the ECU ticks on the
# frames' arrival, never on SysTick) and both DACs at 0 (this build never drives them).
#   boot_smoke.sh QEMU_SYSTEM_ARM NM ELF [mil]
set -u
qemu=$1; nm=$2; elf=$3; mode=${4:-}
out=$(sh "$(dirname "$0")/../gates/qemu_peek.sh" "$qemu" "$nm" "$elf" s_f4_board 26 -M netduinoplus2)
rc=$?
if [ $rc != 0 ]; then echo "$out"; exit $rc; fi
set -- $out
ms=$(($1)); overruns=$(($2)); adcovr=$(($3)); torn=$(($4)); diag=$(($5))
hz=$(($6)); clock=$(($7)); timeouts=$(($8)); dac=$(($9))
shift 24
can_state=$(($1)); can_timeouts=$(($2))
dac_l=$((dac & 0xFFFF)); dac_r=$((dac >> 16))
echo "ms=$ms overruns=$overruns adc_overruns=$adcovr adc_torn=$torn diag_count=$diag" \
     "sysclk_hz=$hz clock=$clock timeouts=$timeouts dac_code=$dac_l,$dac_r" \
     "can_state=$can_state can_timeouts=$can_timeouts"
fail=0
[ "$timeouts" = 2 ] && [ "$clock" = 2 ] && [ "$hz" = 16000000 ] ||
    { echo "clock set-up: want HSE and PLL timed out, HSI 16 MHz"; fail=1; }
[ "$ms" -ge 200 ] || { echo "SysTick: only $ms ticks"; fail=1; }
[ "$overruns" = 0 ] || { echo "$overruns ticks overran"; fail=1; }
if [ "$mode" = mil ]; then
    [ "$diag" = 0 ] || { echo "$diag control steps without a SENSOR frame, want 0"; fail=1; }
    [ "$dac_l" = 0 ] && [ "$dac_r" = 0 ] ||
        { echo "DAC codes $dac_l,$dac_r, want 0 (MCU-in-the-loop never drives them)"; fail=1; }
else
    d=$((diag - ms / 5))
    [ "$d" -ge -1 ] && [ "$d" -le 1 ] || { echo "control steps $diag for $ms ticks, want ms/5"; fail=1; }
    [ "$dac_l" = 2048 ] && [ "$dac_r" = 2048 ] ||
        { echo "DAC codes $dac_l,$dac_r, want 2048 (1 A fail-safe on stale inputs)"; fail=1; }
fi
[ "$can_state" = 2 ] && [ "$can_timeouts" = 1 ] ||
    { echo "CAN set-up: state $can_state, timeouts $can_timeouts; want 2 (init timeout), 1"; fail=1; }
if [ $fail = 0 ] && [ "$mode" = mil ]; then
    echo "stm32f4 MCU-in-the-loop image on netduinoplus2: boot, clock timeouts, SysTick, no tick without frames, DACs at 0, CAN init timeout: ok"
elif [ $fail = 0 ]; then
    echo "stm32f4 image on netduinoplus2: boot, clock timeouts, SysTick, 200 Hz control, fail-safe, CAN init timeout: ok"
fi
exit $fail
