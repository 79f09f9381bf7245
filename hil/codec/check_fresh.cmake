# SPDX-License-Identifier: Apache-2.0
# cmake -DPYTHON=<venv python> -DSRC=<repo> -DOUT=<temp dir> -P check_fresh.cmake
# Regenerates the files made from hil/cabsusp.dbc (the cantools codec and the mode list)
# into OUT and compares them byte for byte with the committed hil/codec/generated/ and
# firmware/include/cs_modes.h. Fails naming the stale file.
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${PYTHON}" "${SRC}/hil/codec/regen.py" "${OUT}"
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "regen.py failed (${rc})")
endif()
foreach(f hil/codec/generated/cabsusp.c hil/codec/generated/cabsusp.h
          firmware/include/cs_modes.h)
  get_filename_component(name "${f}" NAME)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                  "${OUT}/${name}" "${SRC}/${f}" RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${f} is stale: run "
                        "${PYTHON} hil/codec/regen.py and commit the result")
  endif()
endforeach()
message(STATUS "hil/codec/generated and firmware/include/cs_modes.h are fresh")
