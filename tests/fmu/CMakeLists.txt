# SPDX-License-Identifier: Apache-2.0
# The controller FMUs (fmu/README.md), label fmu:
#   fmu_badcalls          bad FMI 2/3 calls: error status, a logged reason, no crash
#                         (also in the ASan/UBSan build)
#   fmu_validate_<fmu>    `fmpy validate` on every FMU
#   fmu_golden_<fmu>      fmpy over the golden ADC vectors == cabsusp-ctl --input adc,
#                         every mode; the source FMUs compiled by `fmpy compile` first
add_cmocka_test(fmu_badcalls SOURCES test_fmu_badcalls.c
  LIBS cabsusp_fmu_fmi2 cabsusp_fmu_fmi3
  ARGS ${CABSUSP_FMU_DIR}/stage/fmi3/resources/
  LABELS fmu)
add_dependencies(fmu_badcalls fmu)

# fmpy loads the FMU into a Python without the sanitizer runtime: the fmpy tests run in
# the plain and coverage builds only.
if(CABSUSP_SANITIZE)
  message(STATUS "FMU: fmpy tests not registered in the sanitizer build (fmu_badcalls is)")
  return()
endif()
set(_py ${CABSUSP_VENV}/bin/python)
foreach(fmu cabsusp_ecu-fmi2 cabsusp_ecu-fmi2-source cabsusp_ecu-fmi3 cabsusp_ecu-fmi3-source)
  add_test(NAME fmu_validate_${fmu}
           COMMAND ${CABSUSP_VENV}/bin/fmpy validate ${CABSUSP_FMU_DIR}/${fmu}.fmu)
  set(_compile)
  if(fmu MATCHES "-source$")
    set(_compile --compile)
  endif()
  add_test(NAME fmu_golden_${fmu}
           COMMAND ${_py} -B ${CMAKE_CURRENT_SOURCE_DIR}/fmu_golden.py
                   --fmu ${CABSUSP_FMU_DIR}/${fmu}.fmu --ctl $<TARGET_FILE:cabsusp-ctl>
                   --vectors ${PROJECT_SOURCE_DIR}/tests/vectors/adc_road.csv
                   --work ${CMAKE_CURRENT_BINARY_DIR}/${fmu} ${_compile})
  set_tests_properties(fmu_validate_${fmu} fmu_golden_${fmu} PROPERTIES LABELS fmu)
endforeach()
