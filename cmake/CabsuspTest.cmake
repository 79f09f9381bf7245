# SPDX-License-Identifier: Apache-2.0
# add_cmocka_test(<name> SOURCES <src>... [LIBS <lib>...] [ARGS <arg>...] [LABELS <label>...])
# Builds one cmocka test executable and registers it with CTest under <name>.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)

function(add_cmocka_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;ARGS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE PkgConfig::CMOCKA ${T_LIBS})
  # Tests are host programs: M_PI and friends from the C library are welcome there.
  target_compile_definitions(${name} PRIVATE _DEFAULT_SOURCE)
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
