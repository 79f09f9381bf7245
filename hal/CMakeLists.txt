# SPDX-License-Identifier: Apache-2.0
# hal.h is header-only; each port lives in its own folder.
add_library(cabsusp_hal INTERFACE)
target_include_directories(cabsusp_hal INTERFACE include)

# The scripted port: inputs set by the caller, outputs recorded. Used by the unit tests
# and by cabsusp-ctl (host and Cortex-M4 builds alike).
add_library(cabsusp_hal_scripted STATIC scripted/hal_scripted.c)
target_include_directories(cabsusp_hal_scripted PUBLIC scripted)
target_link_libraries(cabsusp_hal_scripted PUBLIC cabsusp_hal)
target_compile_options(cabsusp_hal_scripted PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# What the contract frames (can/) mean to the ECU: hal.h types <-> frame values, for
# every port that puts the ECU on CAN. Host and Cortex-M4 builds alike.
add_library(cabsusp_hal_can STATIC can/hal_can.c)
target_include_directories(cabsusp_hal_can PUBLIC can)
target_link_libraries(cabsusp_hal_can PUBLIC cabsusp_hal cabsusp_can)
target_compile_options(cabsusp_hal_can PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# The host port (HIL over CAN frames, hil/): SENSOR frames and ECU_CONFIG in, DAMPER_CMD /
# ECU_STATUS / ECU_CONFIG_ACK out; no firmware library (hal.h only). Host and Cortex-M4
# builds (the STM32F4's MCU-in-the-loop image runs it: hal/stm32f4/f4_mil.h).
add_library(cabsusp_hal_host STATIC host/hal_host.c)
target_include_directories(cabsusp_hal_host PUBLIC host)
target_link_libraries(cabsusp_hal_host PUBLIC cabsusp_hal cabsusp_hal_can)
target_compile_options(cabsusp_hal_host PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
