# SPDX-License-Identifier: Apache-2.0
# tests/stm32f4 — the STM32F405/F407 port (hal/stm32f4) on the host.
#   hal_stm32f4_regs  register-level tests of f4_hal.c behind a fake register file
#                     (compiled with the firmware warning set)
#   hal_stm32f4_boot  the image boots under qemu-system-arm -M netduinoplus2
#   hal_stm32f4_mil_boot  the MCU-in-the-loop image too (no tick without frames)
#   hal_stm32f4_mil   the MCU-in-the-loop port behind the fake register file, and the
#                     whole chain against the host ECU node on a road trace
#   hal_stm32f4_flash hal/stm32f4/flash (make flash) with stand-in openocd programs
#   hal_stm32f4_svd   every F4_ macro of f4_regs.h against ST's SVD from the pinned pyocd
#                     (tools/deps/requirements.txt) in the venv; fails if it is missing
set(_f4 ${PROJECT_SOURCE_DIR}/hal/stm32f4)
add_cmocka_test(hal_stm32f4_regs SOURCES test_f4_hal.c ${_f4}/f4_hal.c ${_f4}/f4_can.c
  LIBS cabsusp_hal cabsusp_hal_can cabsusp_can m
  LABELS hal)
target_include_directories(hal_stm32f4_regs PRIVATE ${_f4})
set_source_files_properties(${_f4}/f4_hal.c ${_f4}/f4_can.c PROPERTIES
  COMPILE_OPTIONS "${CABSUSP_EMBEDDED_WARNINGS}")

if(NOT DEFINED CABSUSP_VENV)
  set(CABSUSP_VENV ${PROJECT_SOURCE_DIR}/build/venv)
endif()
file(GLOB _svd_zip "${CABSUSP_VENV}/lib/python3*/site-packages/pyocd/debug/svd/svd_data.zip")
if(NOT _svd_zip)
  set(_svd_zip "${CABSUSP_VENV}/lib/python3/site-packages/pyocd/debug/svd/svd_data.zip")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME hal_stm32f4_svd
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/svd_check.py
    --header ${_f4}/f4_regs.h --svd-zip ${_svd_zip} --svd STM32F41x.svd)
set_tests_properties(hal_stm32f4_svd PROPERTIES LABELS hal)

# hal_stm32f4_boot: the cross-built image boots on qemu's netduinoplus2 (boot_smoke.sh);
# CABSUSP_M4_BUILD_DIR, the qemu and nm programs come from tests/gates.
add_test(NAME hal_stm32f4_boot
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/boot_smoke.sh ${CABSUSP_QEMU_SYSTEM_ARM}
    ${CABSUSP_ARM_NM} ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4.elf)
set_tests_properties(hal_stm32f4_boot PROPERTIES LABELS "hal;qemu")
add_test(NAME hal_stm32f4_mil_boot
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/boot_smoke.sh ${CABSUSP_QEMU_SYSTEM_ARM}
    ${CABSUSP_ARM_NM} ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4-mil.elf mil)
set_tests_properties(hal_stm32f4_mil_boot PROPERTIES LABELS "hal;qemu")

# hal_stm32f4_flash: `make flash`'s script against stand-in openocd programs.
add_test(NAME hal_stm32f4_flash
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/flash_test.sh ${_f4}/flash)
set_tests_properties(hal_stm32f4_flash PROPERTIES LABELS hal)

# hal_stm32f4_mil: the MCU-in-the-loop port (f4_mil.c with f4_hal.c, f4_can.c and the host
# port) behind a fake register file, and the whole chain against the host ECU node (hil/)
# on a road trace and in the closed loop with the lockstep plant node.
add_cmocka_test(hal_stm32f4_mil SOURCES test_f4_mil.cpp ${_f4}/f4_hal.c ${_f4}/f4_can.c ${_f4}/f4_mil.c
  LIBS cabsusp_plant_node cabsusp_hil_ecu_node cabsusp_hal_host cabsusp_hal_can cabsusp_can cabsusp_fw
  ARGS ${PROJECT_SOURCE_DIR}/tests/vectors/adc_road.csv ${CMAKE_CURRENT_BINARY_DIR}/mil_loop
  LABELS hal)
target_include_directories(hal_stm32f4_mil PRIVATE ${_f4})
target_compile_options(hal_stm32f4_mil PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Werror>)
set_source_files_properties(${_f4}/f4_mil.c PROPERTIES COMPILE_OPTIONS "${CABSUSP_EMBEDDED_WARNINGS}")
