# SPDX-License-Identifier: Apache-2.0
# tests/reliability — what every program does with bad input, one ctest per class of
# defect (README "Bad input"): absurd TOML files, a duration past the scenario's end,
# output kept when a run fails, comparing nothing, a SEQ wrap over a gap, timestamps,
# signals, foreign logs and conflicting options, outputs that are not regular files, write
# errors and a stdout that cannot be written. tests/reliability/test_reliability.py
# runs the built programs end to end; the unit tests of the same classes sit beside the
# code they test (tests/plant/test_toml_reader.cpp, tests/hil/test_host_port.c, ...).
if(TARGET cabsusp-hil)
  set(REL_PY "${CABSUSP_VENV}/bin/python")
  foreach(case toml_limits duration_past_end output_kept replay_vacuous config_refused seq_wrap
               timestamps duration_zero signals candump_kinds bad_timestamp_message
               log_directory duplicate_options impossible_events out_parent replay_streams
               special_outputs write_error stdout_errors)
    add_test(NAME reliability_${case}
             COMMAND ${REL_PY} -B ${CMAKE_CURRENT_SOURCE_DIR}/test_reliability.py ${case}
                     --plant $<TARGET_FILE:cabsusp-plant> --hil $<TARGET_FILE:cabsusp-hil>
                     --ecu $<TARGET_FILE:cabsusp-ecu> --replay $<TARGET_FILE:cabsusp-replay>
                     --ctl $<TARGET_FILE:cabsusp-ctl> --loop-log $<TARGET_FILE:hil_loop_log>
                     --root ${PROJECT_SOURCE_DIR}
                     --workdir ${CMAKE_CURRENT_BINARY_DIR}/work)
    set_tests_properties(reliability_${case} PROPERTIES LABELS reliability TIMEOUT 300
                         ENVIRONMENT "CABSUSP_VENV=${CABSUSP_VENV}")
  endforeach()
endif()
