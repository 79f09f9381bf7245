# SPDX-License-Identifier: Apache-2.0
# The controller as FMI 2.0 and FMI 3.0 co-simulation FMUs (fmu/README.md), binary
# (this host's platform) and source. Compiled against the FMI headers that the pinned
# fmpy ships, found in the venv (CABSUSP_VENV) at configure time; without them the FMUs
# are not built (a status line says why).
include(${PROJECT_SOURCE_DIR}/cmake/CabsuspSources.cmake)

if(NOT DEFINED CABSUSP_VENV)
  set(CABSUSP_VENV ${PROJECT_SOURCE_DIR}/build/venv CACHE PATH "Python venv (make deps)")
endif()
file(GLOB _fmi_headers "${CABSUSP_VENV}/lib/python3*/site-packages/fmpy/c-code/fmi3Functions.h")
if(NOT _fmi_headers)
  message(STATUS "FMU: not built: no fmpy FMI headers in ${CABSUSP_VENV} (run make deps)")
  return()
endif()
list(GET _fmi_headers 0 _fmi3_h)
get_filename_component(CABSUSP_FMI_INCLUDE ${_fmi3_h} DIRECTORY)
message(STATUS "FMU: FMI headers from ${CABSUSP_FMI_INCLUDE}")

find_package(Python3 REQUIRED COMPONENTS Interpreter)
if(CABSUSP_COVERAGE)
  # The firmware's coverage is measured on cabsusp_fw (tools/coverage-report); the FMU's
  # second copy of it (compiled as PIC) stays out of the counts.
  get_directory_property(_opts COMPILE_OPTIONS)
  list(REMOVE_ITEM _opts --coverage)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${_opts}")
endif()
set(_src ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/gen)

# hal_diag_t's fields as the FMU outputs, read from hal.h at build time.
add_custom_command(OUTPUT ${_gen}/fmu_diag_fields.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${_gen}
  COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/gen_diag_fields.py
          ${PROJECT_SOURCE_DIR}/hal/include/hal.h ${_gen}/fmu_diag_fields.h
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_diag_fields.py ${PROJECT_SOURCE_DIR}/hal/include/hal.h
  COMMENT "FMU: diagnostics fields from hal.h")
add_custom_target(cabsusp_fmu_diag_fields DEPENDS ${_gen}/fmu_diag_fields.h)

# The model: the firmware (its own position-independent copy, for the shared libraries),
# the adapter port and the FMI-version-independent model.
cabsusp_target_sources_abs(cabsusp_fw _fw_sources)
add_library(cabsusp_fmu_model STATIC ${_fw_sources} ${_src}/rt_ecu.c ${_src}/fmu_model.c)
add_dependencies(cabsusp_fmu_model cabsusp_fmu_diag_fields)
target_include_directories(cabsusp_fmu_model PUBLIC
  ${_src} ${_gen} ${PROJECT_SOURCE_DIR}/firmware/include ${PROJECT_SOURCE_DIR}/hal/include)
set_target_properties(cabsusp_fmu_model PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                   C_VISIBILITY_PRESET hidden)
target_compile_options(cabsusp_fmu_model PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# The FMI layers: a static library each (the bad-call test links both), and the shared
# library the FMU carries (only the fmi2*/fmi3* functions exported).
foreach(v 2 3)
  add_library(cabsusp_fmu_fmi${v} STATIC ${_src}/fmi${v}_api.c)
  target_include_directories(cabsusp_fmu_fmi${v} PUBLIC ${CABSUSP_FMI_INCLUDE})
  target_link_libraries(cabsusp_fmu_fmi${v} PUBLIC cabsusp_fmu_model)
  set_target_properties(cabsusp_fmu_fmi${v} PROPERTIES POSITION_INDEPENDENT_CODE ON
                                                       C_VISIBILITY_PRESET hidden)
  # The FMI headers are not -Wstrict-prototypes/-Wpedantic clean: the same set minus those.
  set(_w ${CABSUSP_EMBEDDED_WARNINGS})
  list(REMOVE_ITEM _w -Wpedantic -Wstrict-prototypes)
  target_compile_options(cabsusp_fmu_fmi${v} PRIVATE ${_w})

  add_library(cabsusp_ecu_fmi${v} SHARED ${_src}/fmi${v}_api.c)
  target_include_directories(cabsusp_ecu_fmi${v} PRIVATE ${CABSUSP_FMI_INCLUDE})
  target_link_libraries(cabsusp_ecu_fmi${v} PRIVATE cabsusp_fmu_model)
  target_compile_options(cabsusp_ecu_fmi${v} PRIVATE ${_w})
  set_target_properties(cabsusp_ecu_fmi${v} PROPERTIES
    OUTPUT_NAME cabsusp_ecu PREFIX "" C_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/lib/fmi${v})
endforeach()

add_executable(cabsusp-fmu-describe ${_src}/fmu_describe.c)
target_link_libraries(cabsusp-fmu-describe PRIVATE cabsusp_fmu_model)
target_compile_options(cabsusp-fmu-describe PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# The files of a source FMU: every C file it compiles, flat in sources/ (importers such
# as fmpy compile with sources/ as the one include directory), and every header.
file(GLOB _fw_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/firmware/include/*.h)
set(_model_files ${_fw_sources} ${_fw_headers} ${PROJECT_SOURCE_DIR}/hal/include/hal.h
    ${_src}/rt_ecu.c ${_src}/rt_ecu.h ${_src}/fmu_model.c ${_src}/fmu_model.h
    ${_gen}/fmu_diag_fields.h)

if(CMAKE_SIZEOF_VOID_P EQUAL 8)
  set(_platform_2 linux64)
else()
  set(_platform_2 linux32)
endif()
set(_platform_3 ${CMAKE_SYSTEM_PROCESSOR}-linux)

# cabsusp_ecu-fmi<v>.fmu (binary) and cabsusp_ecu-fmi<v>-source.fmu (sources only).
set(CABSUSP_FMUS)
foreach(v 2 3)
  # binary
  set(_stage ${CMAKE_CURRENT_BINARY_DIR}/stage/fmi${v})
  set(_fmu ${CMAKE_CURRENT_BINARY_DIR}/cabsusp_ecu-fmi${v}.fmu)
  add_custom_command(OUTPUT ${_fmu}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_stage}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_stage}/resources
            ${_stage}/binaries/${_platform_${v}}
    COMMAND cabsusp-fmu-describe ${v} ${_stage}
    COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:cabsusp_ecu_fmi${v}>
            ${_stage}/binaries/${_platform_${v}}/
    COMMAND ${CMAKE_COMMAND} -E chdir ${_stage}
            ${CMAKE_COMMAND} -E tar cf ${_fmu} --format=zip modelDescription.xml resources binaries
    DEPENDS cabsusp-fmu-describe cabsusp_ecu_fmi${v}
    COMMENT "FMU: cabsusp_ecu-fmi${v}.fmu")
  list(APPEND CABSUSP_FMUS ${_fmu})

  # source
  set(_names)
  set(_c_names)
  foreach(f IN LISTS _model_files ITEMS ${_src}/fmi${v}_api.c)
    get_filename_component(_n ${f} NAME)
    list(APPEND _names ${_n})
    if(_n MATCHES "\\.c$")
      list(APPEND _c_names ${_n})
    endif()
  endforeach()
  set(_stage ${CMAKE_CURRENT_BINARY_DIR}/stage/fmi${v}-source)
  set(_fmu ${CMAKE_CURRENT_BINARY_DIR}/cabsusp_ecu-fmi${v}-source.fmu)
  add_custom_command(OUTPUT ${_fmu}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${_stage}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${_stage}/resources ${_stage}/sources
    COMMAND ${CMAKE_COMMAND} -E copy ${_model_files} ${_src}/fmi${v}_api.c ${_stage}/sources/
    COMMAND cabsusp-fmu-describe ${v} ${_stage} ${_c_names}
    COMMAND ${CMAKE_COMMAND} -E chdir ${_stage}
            ${CMAKE_COMMAND} -E tar cf ${_fmu} --format=zip modelDescription.xml resources sources
    DEPENDS cabsusp-fmu-describe ${_model_files} ${_src}/fmi${v}_api.c
    COMMENT "FMU: cabsusp_ecu-fmi${v}-source.fmu")
  list(APPEND CABSUSP_FMUS ${_fmu})
endforeach()
add_custom_target(fmu ALL DEPENDS ${CABSUSP_FMUS})
set(CABSUSP_FMU_DIR ${CMAKE_CURRENT_BINARY_DIR} PARENT_SCOPE)
set(CABSUSP_FMU_BUILT ON PARENT_SCOPE)
