# SPDX-License-Identifier: Apache-2.0
# tools/bench/benchlib (the modules of tools/bench/run, `make bench`): its statistics, its
# Markdown and the document, and what it parses, on constructed input. Python unittest under
# the system python3 that runs tools/bench/run (standard library only). Plain tree only:
# pure Python, nothing the sanitizers or gcov instrument.
if(NOT CABSUSP_SANITIZE AND NOT CABSUSP_COVERAGE)
  find_program(PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  set(BENCH_ENV "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools/bench" "PYTHONDONTWRITEBYTECODE=1")
  foreach(name figures markdown parsers)
    add_test(NAME bench_${name}
             COMMAND ${PYTHON3} -B -m unittest -v test_${name}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(bench_${name} PROPERTIES
                         ENVIRONMENT "${BENCH_ENV}"
                         LABELS bench TIMEOUT 60)
  endforeach()
endif()
