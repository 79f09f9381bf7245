# SPDX-License-Identifier: Apache-2.0
# hal/target — the bare-metal Cortex-M4 reference port (cross build only).
#
# Targets:
#   cabsusp-target  cabsusp-target.elf + cabsusp-target.map: the flashable image
#                   (startup_cm4.c, cabsusp_m4.ld, SysTick 1 kHz, ADC/DAC register layer)
#                   linked with cabsusp_fw.
#   cabsusp-target-mps2  the same sources linked for qemu's mps2-an386 memory map (flash
#                   region moved to its SSRAM1 at 0x0; SRAM stays at 0x20000000): a test
#                   image only, for gate_target_smoke (start-up, SysTick, ECU, port).
#   qemu-hello      qemu-hello.elf: semihosted stdin/argv/exit-status fixture of the qemu
#                   test-image support (tests/gates: gate_qemu_runner).
# And the function cabsusp_add_qemu_executable() (cmake/CabsuspQemu.cmake) for tools/ctl.
include(${PROJECT_SOURCE_DIR}/cmake/CabsuspQemu.cmake)

set(CABSUSP_TARGET_LD ${CMAKE_CURRENT_SOURCE_DIR}/cabsusp_m4.ld)

add_executable(cabsusp-target startup_cm4.c hal_target.c main.c)
target_include_directories(cabsusp-target PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cabsusp-target PRIVATE cabsusp_fw cabsusp_hal)
target_compile_options(cabsusp-target PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
# Own start-up (no crt0), newlib-nano only for what gcc may call (memcpy/memset), and
# no syscalls at all: anything that needs stdio or semihosting fails to link.
target_link_options(cabsusp-target PRIVATE
  -nostartfiles --specs=nano.specs
  -T${CABSUSP_TARGET_LD}
  -Wl,-Map=$<TARGET_FILE_DIR:cabsusp-target>/cabsusp-target.map
  -Wl,--print-memory-usage)
set_target_properties(cabsusp-target PROPERTIES
  SUFFIX .elf
  LINK_DEPENDS ${CABSUSP_TARGET_LD})

# Test image: identical code, flash origin 0x08000000 -> 0x00000000 (mps2 SSRAM1).
file(READ ${CABSUSP_TARGET_LD} _ld)
string(REPLACE "ORIGIN = 0x08000000" "ORIGIN = 0x00000000" _ld_mps2 "${_ld}")
if(_ld_mps2 STREQUAL _ld)
  message(FATAL_ERROR "hal/target: cannot derive the mps2 test linker script")
endif()
set(_ld_mps2_file ${CMAKE_CURRENT_BINARY_DIR}/cabsusp_m4_mps2.ld)
file(WRITE ${_ld_mps2_file}.tmp "${_ld_mps2}")
configure_file(${_ld_mps2_file}.tmp ${_ld_mps2_file} COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CABSUSP_TARGET_LD})
add_executable(cabsusp-target-mps2 startup_cm4.c hal_target.c main.c)
target_include_directories(cabsusp-target-mps2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cabsusp-target-mps2 PRIVATE cabsusp_fw cabsusp_hal)
target_compile_options(cabsusp-target-mps2 PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
target_link_options(cabsusp-target-mps2 PRIVATE
  -nostartfiles --specs=nano.specs -T${_ld_mps2_file})
set_target_properties(cabsusp-target-mps2 PROPERTIES
  SUFFIX .elf
  LINK_DEPENDS ${_ld_mps2_file})

cabsusp_add_qemu_executable(qemu-hello SOURCES ${PROJECT_SOURCE_DIR}/tests/gates/qemu_hello.c)
