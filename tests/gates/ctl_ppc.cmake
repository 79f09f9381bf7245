# SPDX-License-Identifier: Apache-2.0
# ctl_ppc.cmake — the big-endian check (included by tests/gates/CMakeLists.txt): cabsusp-ctl
# built for 32-bit big-endian PowerPC (powerpc-linux-gnu-gcc, static, the class of CPU of
# a MicroAutoBox II) and run under qemu-ppc-static must print the same bytes as the host
# build on every case of ctl_cases.cmake (ctl_bigendian_<name>, labels qemu;bigendian).
# Both programs come from `make deps`; without them each test is skipped with the reason.
include(${PROJECT_SOURCE_DIR}/cmake/CabsuspSources.cmake)
find_program(CABSUSP_PPC_GCC powerpc-linux-gnu-gcc)
find_program(CABSUSP_QEMU_PPC qemu-ppc-static)

if(CABSUSP_PPC_GCC AND CABSUSP_QEMU_PPC AND TARGET cabsusp-ctl)
  set(_ppc_sources)
  set(_ppc_includes)
  foreach(t cabsusp_fw cabsusp_hal cabsusp_hal_scripted cabsusp_csv_row cabsusp-ctl)
    get_target_property(_type ${t} TYPE)
    if(NOT _type STREQUAL "INTERFACE_LIBRARY")
      cabsusp_target_sources_abs(${t} _s)
      list(APPEND _ppc_sources ${_s})
    endif()
    get_target_property(_inc ${t} INTERFACE_INCLUDE_DIRECTORIES)
    if(_inc)
      foreach(d IN LISTS _inc)
        list(APPEND _ppc_includes -I${d})
      endforeach()
    endif()
  endforeach()
  list(REMOVE_DUPLICATES _ppc_includes)
  set(CABSUSP_CTL_PPC ${CMAKE_CURRENT_BINARY_DIR}/cabsusp-ctl.ppc)
  add_custom_command(OUTPUT ${CABSUSP_CTL_PPC}
    COMMAND ${CABSUSP_PPC_GCC} -std=c99 -O2 -static ${CABSUSP_EMBEDDED_WARNINGS}
            ${_ppc_includes} ${_ppc_sources} -o ${CABSUSP_CTL_PPC}
    DEPENDS ${_ppc_sources}
    COMMENT "cabsusp-ctl for big-endian PowerPC (powerpc-linux-gnu-gcc)")
  add_custom_target(cabsusp-ctl-ppc ALL DEPENDS ${CABSUSP_CTL_PPC})
else()
  set(CABSUSP_CTL_PPC "")
  message(STATUS "ctl_bigendian_*: skipped at run time: powerpc-linux-gnu-gcc or "
                 "qemu-ppc-static not found (make deps installs both)")
endif()

# cabsusp_add_ctl_ppc_test(<name> INPUT <csv> [ARGS <arg>...]), called by
# cabsusp_add_ctl_bitexact_test for each case.
function(cabsusp_add_ctl_ppc_test name)
  cmake_parse_arguments(B "" "INPUT" "ARGS" ${ARGN})
  if(CABSUSP_CTL_PPC)
    add_test(NAME ctl_bigendian_${name}
      COMMAND ${CMAKE_COMMAND} -E env CTL_TARGET=ppc
        sh ${CMAKE_CURRENT_SOURCE_DIR}/ctl_host_vs_m4.sh
        $<TARGET_FILE:cabsusp-ctl> ${CABSUSP_CTL_PPC} ${CABSUSP_QEMU_PPC} ${B_INPUT}
        ${CMAKE_CURRENT_BINARY_DIR}/ctl_bigendian/${name} ${B_ARGS})
  else()
    add_test(NAME ctl_bigendian_${name}
      COMMAND sh -c "echo 'skipped: powerpc-linux-gnu-gcc or qemu-ppc-static not found (make deps installs gcc-powerpc-linux-gnu and qemu-user-static)'; exit 77")
    set_tests_properties(ctl_bigendian_${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  set_tests_properties(ctl_bigendian_${name} PROPERTIES LABELS "qemu;bigendian")
endfunction()
