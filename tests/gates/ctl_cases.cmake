# SPDX-License-Identifier: Apache-2.0
# ctl_cases.cmake — the host-vs-Cortex-M4 bit-exactness cases of cabsusp-ctl (included by
# tests/gates/CMakeLists.txt; each case runs on the reference image's map, the STM32F4
# image's and big-endian PowerPC: cabsusp_add_ctl_bitexact_test). Inputs: the golden vectors in tests/vectors (both input
# kinds), every mode and Marcu's (2009) parameter sets, and the error paths (a malformed row
# and a bad option: same rows printed, same message, same exit status 2).
if(NOT TARGET cabsusp-ctl)
  message(STATUS "ctl_bitexact_*: not registered, no cabsusp-ctl target in this build")
  return()
endif()
set(_vec ${CMAKE_SOURCE_DIR}/tests/vectors)

foreach(run "off;50000;100" "on;50000;100" "sa;50000;100" "sa;90000;100" "nj;50000;10"
            "nj;50000;100" "nj;90000;1000" "hsac;50000;100" "hsac;90000;100")
  list(GET run 0 mode)
  list(GET run 1 bsky)
  list(GET run 2 vo)
  cabsusp_add_ctl_bitexact_test(law_${mode}_${bsky}_${vo} INPUT ${_vec}/law_road.csv
    ARGS --input law --mode ${mode} --bsky ${bsky} --vo ${vo})
  cabsusp_add_ctl_bitexact_test(adc_${mode}_${bsky}_${vo} INPUT ${_vec}/adc_road.csv
    ARGS --input adc --mode ${mode} --bsky ${bsky} --vo ${vo})
endforeach()
cabsusp_add_ctl_bitexact_test(law_on_1500 INPUT ${_vec}/law_road.csv ARGS --mode on --on-ma 1500)
cabsusp_add_ctl_bitexact_test(law_defaults INPUT ${_vec}/law_road.csv)
cabsusp_add_ctl_bitexact_test(adc_defaults INPUT ${_vec}/adc_road.csv ARGS --input adc)
cabsusp_add_ctl_bitexact_test(bad_row INPUT ${CMAKE_CURRENT_SOURCE_DIR}/data/law_bad_row.csv)
# ... and the host gets as far as its malformed row (ctl_bad_row_test.sh says why).
add_test(NAME ctl_bad_row_reached
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/ctl_bad_row_test.sh $<TARGET_FILE:cabsusp-ctl>
    ${CMAKE_CURRENT_SOURCE_DIR}/data/law_bad_row.csv)
set_tests_properties(ctl_bad_row_reached PROPERTIES LABELS gates)
cabsusp_add_ctl_bitexact_test(bad_option INPUT ${_vec}/law_road.csv ARGS --mode xx)
