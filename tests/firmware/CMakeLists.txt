# SPDX-License-Identifier: Apache-2.0
# One test per firmware module, mirroring firmware/src/ (tests/firmware/test_X.c tests
# firmware/src/X.c). The references in the tests are double precision, so link libm.
# add_fw_test(<module> [<extra library>...])
function(add_fw_test name)
  add_cmocka_test(fw_${name} SOURCES test_${name}.c LIBS cabsusp_fw m ${ARGN} LABELS firmware)
endfunction()

add_fw_test(fx)
add_fw_test(config)
add_fw_test(failsafe)
add_fw_test(skyhook)
add_fw_test(endstop)
add_fw_test(schedule)
add_fw_test(adc_cal)
add_fw_test(biquad)
add_fw_test(leaky_int)
add_fw_test(vabs_est)
add_fw_test(freq_gain)
add_fw_test(ceiling)
add_fw_test(bump_event)
add_fw_test(sigcond)
add_fw_test(hsac)
add_fw_test(ecu cabsusp_hal_scripted)
# The committed biquad_coeffs.h is what tools/gen/gen_biquad.py writes today (byte for byte).
add_test(NAME fw_biquad_coeffs_fresh
  COMMAND sh -c "\"$0\" \"$1\" --out \"$2\" && \"$3\" -E compare_files \"$2\" \"$4\""
          /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/gen/gen_biquad.py
          ${CMAKE_CURRENT_BINARY_DIR}/biquad_coeffs.fresh.h ${CMAKE_COMMAND}
          ${PROJECT_SOURCE_DIR}/firmware/include/biquad_coeffs.h)
set_tests_properties(fw_biquad_coeffs_fresh PROPERTIES LABELS firmware)
