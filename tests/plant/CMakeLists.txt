# SPDX-License-Identifier: Apache-2.0
# tests/plant — cmocka tests of plant/ (C++), one executable per source module or concern.
# cs_sensor_cal.h is included directly by the sensor-chain test (the single calibration source).

set(PLANT_TEST_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/../../firmware/include)

foreach(t statics modes integrator freqresp mr_damper sensor_chain scenario files bumpstop
          road_tractor road_profile road_cab road_files toml_reader trace_format vector_kernels)
  add_cmocka_test(plant_${t} SOURCES test_${t}.cpp LIBS cabsusp_plant LABELS plant)
  target_include_directories(plant_${t} PRIVATE ${PLANT_TEST_INCLUDES})
endforeach()

add_cmocka_test(plant_cli SOURCES test_cli.cpp ARGS $<TARGET_FILE:cabsusp-plant> LABELS plant)
target_include_directories(plant_cli PRIVATE ${PLANT_TEST_INCLUDES})
target_link_libraries(plant_cli PRIVATE cabsusp_plant)
add_dependencies(plant_cli cabsusp-plant)

# The measured left/right coherence of long road tracks (cabsusp-plant road, scipy): Python
# unittest in the pinned venv, as tests/ride.
if(NOT DEFINED CABSUSP_VENV)
  set(CABSUSP_VENV ${PROJECT_SOURCE_DIR}/build/venv CACHE PATH
      "Python virtual environment with tools/deps/requirements.txt installed")
endif()
add_test(NAME plant_road_coherence
         COMMAND ${CABSUSP_VENV}/bin/python -B -m unittest -v test_road_coherence
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(plant_road_coherence PROPERTIES
                     ENVIRONMENT "CABSUSP_PLANT=$<TARGET_FILE:cabsusp-plant>;PYTHONDONTWRITEBYTECODE=1"
                     LABELS plant TIMEOUT 300)

# The fast path (--integrator erk) against CVODE at rtol 1e-10 on every scenario family:
# plant traces and ride metrics, closed-loop metrics (plant/MODEL.md "Integration").
# A sweep of long runs: plain tree only (under gcov it took 460 s and checks no new code;
# test_cli and test_mr_damper exercise the ERKStep path in every build).
if(TARGET cabsusp-hil AND NOT CABSUSP_SANITIZE AND NOT CABSUSP_COVERAGE)
  add_test(NAME plant_integrator_accuracy
           COMMAND ${CABSUSP_VENV}/bin/python -B -m unittest -v test_integrator_accuracy
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(plant_integrator_accuracy PROPERTIES
                       ENVIRONMENT "CABSUSP_PLANT=$<TARGET_FILE:cabsusp-plant>;CABSUSP_HIL=$<TARGET_FILE:cabsusp-hil>;PYTHONDONTWRITEBYTECODE=1"
                       LABELS plant TIMEOUT 600)
endif()
