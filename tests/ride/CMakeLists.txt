# SPDX-License-Identifier: Apache-2.0
# Ride metrics (tools/ride/): the ISO 2631-1 weightings against the standard's
# Table 3, the evaluation values against closed forms, trace files, the ride-metrics
# CLI, (with the plant built) real plant traces, and (with the HIL built) the ride
# report and the closed-loop physics. Python unittest in the pinned venv.
if(NOT DEFINED CABSUSP_VENV)
  set(CABSUSP_VENV ${PROJECT_SOURCE_DIR}/build/venv CACHE PATH
      "Python virtual environment with tools/deps/requirements.txt installed")
endif()
set(RIDE_ENV "PYTHONPATH=${PROJECT_SOURCE_DIR}/tools" "CABSUSP_VENV=${CABSUSP_VENV}"
             "PYTHONDONTWRITEBYTECODE=1")

function(add_ride_test name)
  add_test(NAME ride_${name}
           COMMAND ${CABSUSP_VENV}/bin/python -B -m unittest -v test_${name}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set(env ${RIDE_ENV} ${ARGN})
  set_tests_properties(ride_${name} PROPERTIES ENVIRONMENT "${env}"
                       LABELS ride TIMEOUT 120)
endfunction()

add_ride_test(iso2631)
add_ride_test(metrics)
add_ride_test(tracefile)
add_ride_test(seeds)   # the --road-seeds parser, the aggregation, the calibration table
# ride-tune's Optuna search on a synthetic objective, the Pareto front, the ECU_CONFIG
# frame, its bad input; with the HIL built (plain tree only: Python orchestration of the
# same binaries, about a minute) a tiny search end to end, the frame against the C codec's
# encoder and fed to the firmware (cabsusp-replay --ecu)
if(TARGET cabsusp-hil AND TARGET cabsusp-replay AND TARGET hil_codec_tool
   AND NOT CABSUSP_SANITIZE AND NOT CABSUSP_COVERAGE)
  add_ride_test(tune "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>"
                "CABSUSP_REPLAY=$<TARGET_FILE:cabsusp-replay>"
                "CABSUSP_CODEC_TOOL=$<TARGET_FILE:hil_codec_tool>")
  set_tests_properties(ride_tune PROPERTIES TIMEOUT 300)
else()
  add_ride_test(tune)
endif()
if(TARGET cabsusp-plant)
  add_ride_test(plant "CABSUSP_PLANT=$<TARGET_FILE:cabsusp-plant>")
endif()
# The closed loop: the ride-report tool's contract and the physics claims on
# lab-3.5hz (test_physics.py says which hold with the model and which do not).
if(TARGET cabsusp-hil)
  add_ride_test(report "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>")
  # 100-200 s on 2 shared cores, each case a ride-report process (numpy, scipy, matplotlib);
  # the gcov tree's Debug binaries ran past 300 s beside other work: the timeout guards a
  # hang, not the speed
  set_tests_properties(ride_report PROPERTIES TIMEOUT 600)
  add_ride_test(physics "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>")
  # 4-13 s in the plain and sanitizer trees; the gcov tree's Debug binaries take 72 s
  # alone at load 3 and ran past 120 s beside a build on 2 cores: the timeout guards a
  # hang, not the speed
  set_tests_properties(ride_physics PROPERTIES TIMEOUT 300)
  # The model's calibration (plant/MODEL.md "Route calibration"): stock on route over 10
  # road seeds, two runs at a time (about 1-2 min on 2 cores). Plain build only: under the
  # sanitizers or gcov the same physics runs several times slower and checks no new code.
  if(NOT CABSUSP_SANITIZE AND NOT CABSUSP_COVERAGE)
    add_ride_test(calibration "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>")
    set_tests_properties(ride_calibration PROPERTIES TIMEOUT 600)
    # The product's claim (docs/CONTROLLER.md): hsac against stock and no-jerk on route
    # over 10 road seeds (30 runs, about 5 min on 2 cores) and the lab resonance cut.
    add_ride_test(acceptance "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>")
    set_tests_properties(ride_acceptance PROPERTIES TIMEOUT 1800)
    # The bump events (docs/CONTROLLER.md "Bumps"): 56 bumps and route-events, stock and
    # hsac, and the open-loop plant at 11 fixed currents per bump, about 40 s on 2 cores.
    add_ride_test(bumps "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>"
                  "CABSUSP_PLANT=$<TARGET_FILE:cabsusp-plant>")
    set_tests_properties(ride_bumps PROPERTIES TIMEOUT 900)
    # tools/ride-sweep on a LocalCluster of 2 workers: results equal to single runs,
    # resume, a worker killed mid-sweep, retry, bad sweep files (about 1-2 min on 2 cores;
    # Python orchestration of the same binary: nothing an instrumented build adds)
    add_ride_test(sweep "CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>")
    set_tests_properties(ride_sweep PROPERTIES TIMEOUT 400)
  endif()
endif()
