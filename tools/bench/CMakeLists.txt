# SPDX-License-Identifier: Apache-2.0
# tools/bench — ecu-cycles.elf: Cortex-M4 instructions per ECU step under qemu -icount
# (tools/bench/ecu_cycles.c; tools/bench/run runs it for `make bench`). Cross build only.
# icount.c: SysTick as the instruction counter and the ADC rows reader of both programs.
cabsusp_add_qemu_executable(ecu-cycles SOURCES ecu_cycles.c icount.c
  LIBS cabsusp_fw cabsusp_hal_scripted cabsusp_csv_row)
target_include_directories(ecu-cycles PRIVATE ${PROJECT_SOURCE_DIR}/hal/target)
target_compile_options(ecu-cycles PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# mil-cycles.elf: Cortex-M4 instructions per frame and per tick of the STM32F4's
# MCU-in-the-loop path (tools/bench/mil_cycles.c; hal/stm32f4/README.md quotes it).
set(_f4 ${PROJECT_SOURCE_DIR}/hal/stm32f4)
cabsusp_add_qemu_executable(mil-cycles SOURCES mil_cycles.c icount.c ${_f4}/f4_can.c ${_f4}/f4_mil.c
  LIBS cabsusp_fw cabsusp_hal_host cabsusp_hal_can cabsusp_can cabsusp_csv_row)
target_include_directories(mil-cycles PRIVATE ${PROJECT_SOURCE_DIR}/hal/target ${_f4})
target_compile_options(mil-cycles PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
