# SPDX-License-Identifier: Apache-2.0
# cmake -DPYTHON=<venv python> -DSRC=<repo> -DOUT=<temp dir> -P check_fresh.cmake
# Regenerates the cantools codec from hil/cabsusp.dbc into OUT and compares it byte for
# byte with the committed hil/codec/generated/. Fails naming the stale file.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${PYTHON}" "${SRC}/hil/codec/regen.py" "${OUT}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "regen.py failed (${rc})")
endif()
foreach(f cabsusp.c cabsusp.h)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                  "${OUT}/${f}" "${SRC}/hil/codec/generated/${f}" RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "hil/codec/generated/${f} is stale: run "
                        "${PYTHON} hil/codec/regen.py and commit the result")
  endif()
endforeach()
message(STATUS "hil/codec/generated is fresh")
