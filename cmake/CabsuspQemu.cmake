# SPDX-License-Identifier: Apache-2.0
# CabsuspQemu.cmake — semihosted Cortex-M4 test programs for qemu (mps2-an386).
#
# cabsusp_add_qemu_executable(<target> SOURCES <src>... [LIBS <lib>...])
#   Builds <target>.elf (and <target>.map beside it) for the Cortex-M4 build: an ordinary
#   newlib C program (main(argc, argv), stdio, exit status) linked with
#   --specs=rdimon.specs and hal/target/qemu/mps2_an386.ld. Run it with
#     tools/qemu-m4-run <target>.elf [ARGS...] < input > output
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
  cmake_parse_arguments(Q "" "" "SOURCES;LIBS" ${ARGN})
  # Resolved here, not at include time: the caller may be in any directory.
  get_filename_component(ld
    ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/../hal/target/qemu/mps2_an386.ld ABSOLUTE)
  if(NOT CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): Cortex-M4 build only")
  endif()
  if(NOT Q_SOURCES)
    message(FATAL_ERROR "cabsusp_add_qemu_executable(${target}): no SOURCES")
  endif()
  add_executable(${target} ${Q_SOURCES})
  if(Q_LIBS)
    target_link_libraries(${target} PRIVATE ${Q_LIBS})
  endif()
  target_link_options(${target} PRIVATE
    --specs=rdimon.specs
    -T${ld}
    -Wl,-Map=$<TARGET_FILE_DIR:${target}>/${target}.map)
  set_target_properties(${target} PROPERTIES
    SUFFIX .elf
    LINK_DEPENDS ${ld})
endfunction()
