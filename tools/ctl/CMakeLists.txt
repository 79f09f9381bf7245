# cabsusp-ctl: the golden-vector runner, for the host and for the Cortex-M4 (qemu).
set(CTL_SOURCES cabsusp_ctl.c csv_row.c)
if(CMAKE_CROSSCOMPILING)
  # cabsusp_add_qemu_executable comes from cmake/CabsuspQemu.cmake (via hal/target).
  cabsusp_add_qemu_executable(cabsusp-ctl SOURCES ${CTL_SOURCES})
else()
  add_executable(cabsusp-ctl ${CTL_SOURCES})
endif()
target_link_libraries(cabsusp-ctl PRIVATE cabsusp_fw cabsusp_hal_scripted)
target_compile_options(cabsusp-ctl PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})
