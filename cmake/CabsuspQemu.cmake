# SPDX-License-Identifier: Apache-2.0
# CabsuspQemu.cmake — semihosted Cortex-M4 test programs for qemu (mps2-an386, netduinoplus2).
#
# cabsusp_add_qemu_executable(<target> SOURCES <src>... [LIBS <lib>...] [MACHINE <m>])
#   Builds <target>.elf (and <target>.map beside it) for the Cortex-M4 build: an ordinary
#   newlib C program (main(argc, argv), stdio, exit status) linked with
#   --specs=rdimon.specs and the machine's linker script:
#     mps2-an386 (default)  hal/target/qemu/mps2_an386.ld: everything in its 4 MiB SSRAM1,
#                           rdimon's start-up only
#     netduinoplus2         hal/stm32f4/qemu/netduinoplus2.ld: the STM32F4 image's memory
#                           map (flash 0x08000000, SRAM 0x20000000) and start-up: the
#                           port's objects (cabsusp_stm32f4_port: f4_startup.c's vector
#                           table and reset handler) are linked in, then rdimon's start-up
#   Run it with
#     tools/qemu-m4-run [--machine <m>] <target>.elf [ARGS...] < input > output
#   Only in the cross build (CMAKE_CROSSCOMPILING); included by hal/target/CMakeLists.txt,
#   which the top-level CMakeLists.txt adds before tools/ctl, so the function is defined
#   there (CMake functions are global once defined).
#
# Example (tools/ctl/CMakeLists.txt):
#   if(CMAKE_CROSSCOMPILING)
#     cabsusp_add_qemu_executable(cabsusp-ctl SOURCES ctl.c LIBS cabsusp_fw)
#   else()
#     add_executable(cabsusp-ctl ctl.c)
#     target_link_libraries(cabsusp-ctl PRIVATE cabsusp_fw)
#   endif()

include_guard(GLOBAL)

function(cabsusp_add_qemu_executable target)
  cmake_parse_arguments(Q "" "MACHINE" "SOURCES;LIBS" ${ARGN})
  if(NOT CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): Cortex-M4 build only")
  endif()
  if(NOT Q_SOURCES)
    message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): no SOURCES")
  endif()
  # Resolved here, not at include time: the caller may be in any directory.
  get_filename_component(root ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/.. ABSOLUTE)
  add_executable(${target} ${Q_SOURCES})
  if(NOT Q_MACHINE OR Q_MACHINE STREQUAL "mps2-an386")
    set(ld ${root}/hal/target/qemu/mps2_an386.ld)
  elseif(Q_MACHINE STREQUAL "netduinoplus2")
    if(NOT TARGET cabsusp_stm32f4_port)
      message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): MACHINE netduinoplus2 "
                          "needs hal/stm32f4 (cabsusp_stm32f4_port) added first")
    endif()
    set(ld ${root}/hal/stm32f4/qemu/netduinoplus2.ld)
    target_link_libraries(${target} PRIVATE cabsusp_stm32f4_port)
    # the script INCLUDEs the image's MEMORY block, written there (hal/stm32f4)
    target_link_options(${target} PRIVATE -L${CMAKE_BINARY_DIR}/hal/stm32f4)
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS
      ${CMAKE_BINARY_DIR}/hal/stm32f4/cabsusp_stm32f4_memory.ld)
  else()
    message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): MACHINE ${Q_MACHINE}: "
                        "known are mps2-an386 and netduinoplus2")
  endif()
  if(Q_LIBS)
    target_link_libraries(${target} PRIVATE ${Q_LIBS})
  endif()
  target_link_options(${target} PRIVATE
    --specs=rdimon.specs
    -T${ld}
    -Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map)
  set_target_properties(${target} PROPERTIES SUFFIX .elf)
  set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS ${ld})
endfunction()
