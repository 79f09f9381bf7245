# SPDX-License-Identifier: Apache-2.0
# tests/gates — checks on the Cortex-M4 build and on the sources (host build, ctest).
#
#   gate_no_float     the Cortex-M4 image and libcabsusp_fw.a use no soft-float helper;
#                     firmware/ and hal/ have no float/double token (tests/gates/no_float.py)
#   gate_no_float_stm32f4  the same for the STM32F4 image (with the CAN contract linked in)
#   gate_no_float_stm32f4_mil  the same for its MCU-in-the-loop image (with hal/host)
#   gate_misra        cppcheck + MISRA C:2012 addon over firmware/, hal/ and can/ (but the
#                     adopted code of the register, can/generated/), zero findings outside
#                     the register firmware/MISRA.md (tests/gates/misra_gate.py)
#   gate_qemu_runner  the semihosted qemu image support and tools/qemu-m4-run (mps2-an386)
#   gate_qemu_runner_stm32f4  the same on netduinoplus2 with qemu-hello-stm32f4.elf (the
#                     STM32F4 map and start-up: .data copied from flash by f4_startup.c)
#   gate_target_smoke the reference port (start-up, SysTick, ECU, ADC/DAC) runs in qemu
#   gate_ecu_cycles   the Cortex-M4 instruction counter of `make bench` (ecu-cycles.elf)
#   gate_mil_cycles   the same for the STM32F4 MCU-in-the-loop path (mil-cycles.elf)
#   gate_no_ldiv      no 64-bit division helper (__aeabi_uldivmod/__aeabi_ldivmod, libgcc's
#                     __udivdi3 ..., or a veneer of one) is reachable from SysTick_Handler
#                     (through ecu_tick) in the Cortex-M4 image (call-graph walk over its
#                     disassembly, tests/gates/no_ldiv_reach.py); gate_no_ldiv_detects:
#                     the walk finds and names such paths in a fixture disassembly
#   gate_no_ldiv_stm32f4  the same walk on the STM32F4 image from f4_systick_handler
#                     through ecu_tick and ecu_config_poll (its CAN receive, which links
#                     one, runs in the background loop: hal/stm32f4/README.md)
#   gate_no_ldiv_stm32f4_mil  the same on the MCU-in-the-loop image from ecu_tick,
#                     ecu_config_poll (which its background loop runs after the frame
#                     receive) and f4_systick_handler (ms and watchdog)
#   ctl_bitexact_*    cabsusp_add_ctl_bitexact_test(): host cabsusp-ctl vs cabsusp-ctl.elf
#                     (reference image's memory map, qemu mps2-an386)
#   ctl_bitexact_stm32f4_*  the same cases: host cabsusp-ctl vs cabsusp-ctl-stm32f4.elf, the
#                     firmware library of the STM32F4 image on its memory map and start-up
#                     (f4_startup.c, flash 0x08000000, SRAM 0x20000000) under qemu's
#                     netduinoplus2 (STM32F405): hal/stm32f4/README.md says what this proves
#   ctl_bigendian_*   the same cases: host cabsusp-ctl vs a big-endian PowerPC build under
#                     qemu-ppc-static (ctl_ppc.cmake)
#
# Source checks that need no build, label docs (cheap; they run in every tree):
#   gate_standalone   no reference to a document outside the repository, named
#                     FILE:LINE (standalone_refs.py lists the forms it looks for)
#   gate_spdx         every source file carries its SPDX-License-Identifier line
#                     (spdx_gate.py, docs/design.md §12)
#   gate_doc_contracts  every public function of the firmware, HAL, codec and candump
#                     headers has its contract: @brief, @param per parameter, @return
#                     (doc_contracts.py; FILE:LINE: function: what is missing)
#   gate_source_selftest  the three checkers on a planted tree (test_source_gates.py)
#
# The Cortex-M4 tree is built separately (its own toolchain); these tests read it from
# CABSUSP_M4_BUILD_DIR and fail, not skip, if it is not there.
set(CABSUSP_M4_BUILD_DIR ${CMAKE_SOURCE_DIR}/build/m4 CACHE PATH
    "Cortex-M4 build tree (cmake/arm-none-eabi.cmake) that the gates inspect")
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_program(CABSUSP_ARM_NM arm-none-eabi-nm REQUIRED)
find_program(CABSUSP_ARM_OBJDUMP arm-none-eabi-objdump REQUIRED)
find_program(CABSUSP_CPPCHECK cppcheck REQUIRED)
find_program(CABSUSP_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)

set(CABSUSP_QEMU_M4_RUN ${CMAKE_SOURCE_DIR}/tools/qemu-m4-run)
set(_gates ${CMAKE_CURRENT_SOURCE_DIR})

add_test(NAME gate_no_float
  COMMAND Python3::Interpreter ${_gates}/no_float.py
    --nm ${CABSUSP_ARM_NM}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/target/cabsusp-target.elf
    --lib ${CABSUSP_M4_BUILD_DIR}/firmware/libcabsusp_fw.a
    --src ${CMAKE_SOURCE_DIR}/firmware
    --src ${CMAKE_SOURCE_DIR}/hal)

add_test(NAME gate_no_float_stm32f4
  COMMAND Python3::Interpreter ${_gates}/no_float.py
    --nm ${CABSUSP_ARM_NM}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4.elf
    --src ${CMAKE_SOURCE_DIR}/hal/stm32f4)

add_test(NAME gate_no_float_stm32f4_mil
  COMMAND Python3::Interpreter ${_gates}/no_float.py
    --nm ${CABSUSP_ARM_NM}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4-mil.elf
    --src ${CMAKE_SOURCE_DIR}/hal/stm32f4)

add_test(NAME gate_misra
  COMMAND Python3::Interpreter ${_gates}/misra_gate.py
    --root ${CMAKE_SOURCE_DIR}
    --work ${CMAKE_CURRENT_BINARY_DIR}/cppcheck
    --cppcheck ${CABSUSP_CPPCHECK})

add_test(NAME gate_qemu_runner
  COMMAND sh ${_gates}/qemu_runner_test.sh ${CABSUSP_QEMU_M4_RUN}
    ${CABSUSP_M4_BUILD_DIR}/hal/target/qemu-hello.elf)
add_test(NAME gate_qemu_runner_stm32f4
  COMMAND sh ${_gates}/qemu_runner_test.sh ${CABSUSP_QEMU_M4_RUN}
    ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/qemu-hello-stm32f4.elf
    netduinoplus2 ${CABSUSP_ARM_OBJDUMP})
# a fault on that map spins (f4_startup.c): bound each run (see ctl_bitexact_stm32f4_*)
set_tests_properties(gate_qemu_runner_stm32f4 PROPERTIES ENVIRONMENT QEMU_M4_TIMEOUT=60)

add_test(NAME gate_target_smoke
  COMMAND sh ${_gates}/target_smoke.sh ${CABSUSP_QEMU_SYSTEM_ARM} ${CABSUSP_ARM_NM}
    ${CABSUSP_M4_BUILD_DIR}/hal/target/cabsusp-target-mps2.elf)

add_test(NAME gate_ecu_cycles
  COMMAND sh ${_gates}/ecu_cycles_test.sh ${CABSUSP_QEMU_M4_RUN}
    ${CABSUSP_M4_BUILD_DIR}/tools/bench/ecu-cycles.elf
    ${CMAKE_SOURCE_DIR}/tests/vectors/adc_road.csv)

# From the tick interrupt through ecu_tick; its calls through the HAL port's pointers go
# to every function whose address the image stores (found by the script).
add_test(NAME gate_no_ldiv
  COMMAND Python3::Interpreter ${_gates}/no_ldiv_reach.py
    --objdump ${CABSUSP_ARM_OBJDUMP}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/target/cabsusp-target.elf
    --root SysTick_Handler --via ecu_tick)

add_test(NAME gate_no_ldiv_stm32f4
  COMMAND Python3::Interpreter ${_gates}/no_ldiv_reach.py
    --objdump ${CABSUSP_ARM_OBJDUMP}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4.elf
    --root f4_systick_handler --via ecu_tick --via ecu_config_poll)

# MCU-in-the-loop image: the ECU ticks in the background loop, after the frame receive
# (which links the division); its tick path is ecu_tick and ecu_config_poll with the
# port's ops, and the SysTick handler keeps ms and the watchdog.
add_test(NAME gate_no_ldiv_stm32f4_mil
  COMMAND Python3::Interpreter ${_gates}/no_ldiv_reach.py
    --objdump ${CABSUSP_ARM_OBJDUMP}
    --elf ${CABSUSP_M4_BUILD_DIR}/hal/stm32f4/cabsusp-stm32f4-mil.elf
    --root f4_systick_handler --root ecu_tick --root ecu_config_poll
    --via f4_mil_alive --via f4_mil_adc_read --via f4_mil_diag_publish --via f4_mil_send)

add_test(NAME gate_no_ldiv_detects
  COMMAND sh ${_gates}/no_ldiv_selftest.sh $<TARGET_FILE:Python3::Interpreter> ${_gates})

set_tests_properties(gate_no_float gate_no_float_stm32f4 gate_no_float_stm32f4_mil gate_misra
  gate_qemu_runner gate_qemu_runner_stm32f4 gate_target_smoke gate_no_ldiv gate_no_ldiv_stm32f4
  gate_no_ldiv_stm32f4_mil gate_no_ldiv_detects PROPERTIES LABELS gates)
add_test(NAME gate_mil_cycles
  COMMAND sh ${_gates}/mil_cycles_test.sh ${CABSUSP_QEMU_M4_RUN}
    ${CABSUSP_M4_BUILD_DIR}/tools/bench/mil-cycles.elf
    ${CMAKE_SOURCE_DIR}/tests/vectors/adc_road.csv)

set_tests_properties(gate_ecu_cycles gate_mil_cycles PROPERTIES LABELS "gates;qemu")

# cabsusp_add_ctl_bitexact_test(<name> INPUT <csv> [ARGS <arg>...])
#   Registers ctl_bitexact_<name>: host cabsusp-ctl and the Cortex-M4 cabsusp-ctl.elf
#   (${CABSUSP_M4_BUILD_DIR}/tools/ctl/cabsusp-ctl.elf under tools/qemu-m4-run) on the same
#   input and arguments; stdout must be byte-identical, stderr and exit status equal.
#   And ctl_bitexact_stm32f4_<name>: the same comparison with cabsusp-ctl-stm32f4.elf under
#   tools/qemu-m4-run --machine netduinoplus2 (QEMU_M4_MACHINE). QEMU_M4_TIMEOUT bounds a
#   hang: on that map a fault ends in f4_startup.c's handler, which spins for a watchdog
#   that nothing starts (a run takes under 1 s; the bound is not a speed target).
#   And ctl_bigendian_<name> (ctl_ppc.cmake).
function(cabsusp_add_ctl_bitexact_test name)
  cmake_parse_arguments(B "" "INPUT" "ARGS" ${ARGN})
  if(NOT B_INPUT)
    message(FATAL_ERROR "cabsusp_add_ctl_bitexact_test(${name}): INPUT <csv> is required")
  endif()
  add_test(NAME ctl_bitexact_${name}
    COMMAND sh ${_gates}/ctl_host_vs_m4.sh
      $<TARGET_FILE:cabsusp-ctl>
      ${CABSUSP_M4_BUILD_DIR}/tools/ctl/cabsusp-ctl.elf
      ${CABSUSP_QEMU_M4_RUN}
      ${B_INPUT}
      ${CMAKE_CURRENT_BINARY_DIR}/ctl_bitexact/${name}
      ${B_ARGS})
  set_tests_properties(ctl_bitexact_${name} PROPERTIES LABELS "gates;qemu")
  add_test(NAME ctl_bitexact_stm32f4_${name}
    COMMAND ${CMAKE_COMMAND} -E env CTL_TARGET=stm32f4 QEMU_M4_MACHINE=netduinoplus2
      QEMU_M4_TIMEOUT=60
      sh ${_gates}/ctl_host_vs_m4.sh
      $<TARGET_FILE:cabsusp-ctl>
      ${CABSUSP_M4_BUILD_DIR}/tools/ctl/cabsusp-ctl-stm32f4.elf
      ${CABSUSP_QEMU_M4_RUN}
      ${B_INPUT}
      ${CMAKE_CURRENT_BINARY_DIR}/ctl_bitexact_stm32f4/${name}
      ${B_ARGS})
  set_tests_properties(ctl_bitexact_stm32f4_${name} PROPERTIES LABELS "gates;qemu")
  cabsusp_add_ctl_ppc_test(${name} INPUT ${B_INPUT} ARGS ${B_ARGS})
endfunction()
include(${CMAKE_CURRENT_SOURCE_DIR}/ctl_ppc.cmake)

# The cases: the golden vectors of tools/ctl, both input kinds, every mode.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ctl_cases.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/ctl_cases.cmake)
endif()

add_test(NAME gate_standalone
  COMMAND Python3::Interpreter ${_gates}/standalone_refs.py --root ${CMAKE_SOURCE_DIR})
add_test(NAME gate_spdx
  COMMAND Python3::Interpreter ${_gates}/spdx_gate.py --root ${CMAKE_SOURCE_DIR})
add_test(NAME gate_doc_contracts
  COMMAND Python3::Interpreter ${_gates}/doc_contracts.py --root ${CMAKE_SOURCE_DIR})
add_test(NAME gate_source_selftest
  COMMAND Python3::Interpreter ${_gates}/test_source_gates.py)
set_tests_properties(gate_standalone gate_spdx gate_source_selftest PROPERTIES LABELS docs)
# A source check like the two above (cheap, no build), and a gate of the firmware's
# standard: both labels.
set_tests_properties(gate_doc_contracts PROPERTIES LABELS "gates;docs")
