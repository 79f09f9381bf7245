# SPDX-License-Identifier: Apache-2.0
# The controller library: pure C99, no float, no malloc. One source per module.
add_library(cabsusp_fw STATIC
  src/fx.c
  src/adc_cal.c
  src/biquad.c
  src/leaky_int.c
  src/vabs_est.c
  src/freq_gain.c
  src/bump_event.c
  src/ceiling.c
  src/sigcond.c
  src/skyhook.c
  src/endstop.c
  src/schedule.c
  src/config.c
  src/failsafe.c
  src/hsac.c
  src/ecu.c
)
target_include_directories(cabsusp_fw PUBLIC include ${PROJECT_SOURCE_DIR}/hal/include)
target_compile_options(cabsusp_fw PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
