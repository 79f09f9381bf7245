# SPDX-License-Identifier: Apache-2.0
# hal/stm32f4 — the STM32F405/F407 port (cross build only; README.md).
#
# Target: cabsusp-stm32f4  cabsusp-stm32f4.elf, .map, .bin, .hex: the flashable image
#         (f4_startup.c, hal/target's cabsusp_m4.ld with the F405/F407's 1 MiB flash,
#         SysTick 1 kHz, ADC1 + DMA2 + TIM2, DAC, IWDG, bxCAN1) linked with cabsusp_fw,
#         the CAN contract (cabsusp_can) and its ECU mapping (cabsusp_hal_can).
#         cabsusp-stm32f4-mil  the same with CABSUSP_F4_MIL, f4_mil.c and the host port
#         (cabsusp_hal_host): MCU-in-the-loop (README.md), its .elf, .map, .bin, .hex.
# The host tests (tests/stm32f4) compile f4_hal.c against a fake register file instead
# of f4_mmio.c.
set(_ld_src ${PROJECT_SOURCE_DIR}/hal/target/cabsusp_m4.ld)
file(READ ${_ld_src} _ld)
string(REPLACE "LENGTH = 512K" "LENGTH = 1024K" _ld_f4 "${_ld}")
if(_ld_f4 STREQUAL _ld)
  message(FATAL_ERROR "hal/stm32f4: ${_ld_src} has no \"LENGTH = 512K\" (the flash length) to set to 1024K")
endif()
# its symbols (cm4_stack_top, cm4_data_table, ...) become f4_: one name per program
# for the MISRA check, which reads both ports as one.
set(_ld_len "${_ld_f4}")
string(REPLACE "cm4_" "f4_" _ld_f4 "${_ld_len}")
if(_ld_f4 STREQUAL _ld_len)
  message(FATAL_ERROR "hal/stm32f4: ${_ld_src} has no cm4_ symbols to rename f4_")
endif()
set(_ld_f4_file ${CMAKE_CURRENT_BINARY_DIR}/cabsusp_stm32f4.ld)
file(WRITE ${_ld_f4_file}.tmp "${_ld_f4}")
configure_file(${_ld_f4_file}.tmp ${_ld_f4_file} COPYONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_ld_src})

# One image per call: NAME.elf, .map, .bin, .hex from the port's sources and SOURCES,
# linked with LIBS too, compiled with DEFINES.
function(cabsusp_stm32f4_image name)
  cmake_parse_arguments(I "" "" "SOURCES;LIBS;DEFINES" ${ARGN})
  add_executable(${name} f4_startup.c f4_hal.c f4_can.c f4_mmio.c main.c ${I_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE cabsusp_fw cabsusp_hal cabsusp_hal_can cabsusp_can ${I_LIBS})
  target_compile_definitions(${name} PRIVATE ${I_DEFINES})
  target_compile_options(${name} PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
  target_link_options(${name} PRIVATE
    -nostartfiles --specs=nano.specs -T${_ld_f4_file}
    -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map
    -Wl,--print-memory-usage)
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS ${_ld_f4_file})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}>
            $<TARGET_FILE_DIR:${name}>/${name}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${name}>
            $<TARGET_FILE_DIR:${name}>/${name}.hex
    COMMAND ${CMAKE_SIZE} -A $<TARGET_FILE:${name}>
    BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/${name}.bin
               ${CMAKE_CURRENT_BINARY_DIR}/${name}.hex
    VERBATIM)
endfunction()

cabsusp_stm32f4_image(cabsusp-stm32f4)
# MCU-in-the-loop (f4_mil.h): samples from SENSOR frames, DAMPER_CMD out, through the
# host port's frame logic (hal/host).
cabsusp_stm32f4_image(cabsusp-stm32f4-mil SOURCES f4_mil.c LIBS cabsusp_hal_host
  DEFINES CABSUSP_F4_MIL)
