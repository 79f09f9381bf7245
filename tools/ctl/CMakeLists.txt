# SPDX-License-Identifier: Apache-2.0
# cabsusp-ctl: the golden-vector runner, for the host and for the Cortex-M4 (qemu: on the
# reference image's memory map, cabsusp-ctl.elf, and on the STM32F4 image's, cabsusp-ctl-stm32f4.elf).
# cabsusp_csv_row: its strict CSV row reader, shared with tools/bench (ecu-cycles).
add_library(cabsusp_csv_row STATIC csv_row.c)
target_include_directories(cabsusp_csv_row PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(cabsusp_csv_row PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
if(CMAKE_CROSSCOMPILING)
  # cabsusp_add_qemu_executable comes from cmake/CabsuspQemu.cmake (via hal/target).
  cabsusp_add_qemu_executable(cabsusp-ctl SOURCES cabsusp_ctl.c)
  # cabsusp-ctl-stm32f4: the same program on the STM32F4 image's memory map and start-up,
  # for qemu's netduinoplus2 (tests/gates: ctl_bitexact_stm32f4_*).
  cabsusp_add_qemu_executable(cabsusp-ctl-stm32f4 SOURCES cabsusp_ctl.c MACHINE netduinoplus2)
  target_link_libraries(cabsusp-ctl-stm32f4 PRIVATE cabsusp_fw cabsusp_hal_scripted cabsusp_csv_row)
  target_compile_options(cabsusp-ctl-stm32f4 PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
else()
  add_executable(cabsusp-ctl cabsusp_ctl.c)
endif()
target_link_libraries(cabsusp-ctl PRIVATE cabsusp_fw cabsusp_hal_scripted cabsusp_csv_row)
target_compile_options(cabsusp-ctl PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
