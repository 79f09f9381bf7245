# SPDX-License-Identifier: Apache-2.0
# tools/bench — ecu-cycles.elf: Cortex-M4 instructions per ECU step under qemu -icount
# (tools/bench/ecu_cycles.c; tools/bench/run runs it for `make bench`). Cross build only.
cabsusp_add_qemu_executable(ecu-cycles SOURCES ecu_cycles.c
  LIBS cabsusp_fw cabsusp_hal_scripted cabsusp_csv_row)
target_include_directories(ecu-cycles PRIVATE ${PROJECT_SOURCE_DIR}/hal/target)
target_compile_options(ecu-cycles PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
