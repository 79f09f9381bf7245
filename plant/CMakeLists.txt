# SPDX-License-Identifier: Apache-2.0
# plant/ — the cab and its suspension (C++17, Eigen, SUNDIALS CVODE and ARKODE, toml++). Knows nothing
# of CAN. Library cabsusp_plant (used by the tests and the HIL node) and program cabsusp-plant.

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)

# SUNDIALS 6.x (Debian 12: 6.4.1). Its CMake package if it is there, else the libraries.
find_package(SUNDIALS 6 QUIET)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::cvode_shared AND TARGET SUNDIALS::arkode_shared)
  set(CABSUSP_SUNDIALS_LIBS SUNDIALS::cvode_shared SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared
      SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
else()
  find_path(CABSUSP_CVODE_INCLUDE_DIR cvode/cvode.h REQUIRED)
  set(CABSUSP_SUNDIALS_LIBS)
  foreach(lib sundials_cvode sundials_arkode sundials_nvecserial sundials_sunmatrixdense sundials_sunlinsoldense)
    find_library(CABSUSP_LIB_${lib} ${lib} REQUIRED)
    list(APPEND CABSUSP_SUNDIALS_LIBS ${CABSUSP_LIB_${lib}})
  endforeach()
endif()

set(CABSUSP_PLANT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)

# The signals that stop a run cleanly (stop_signals.hpp): shared by every program that
# writes files, cabsusp-ecu too, which needs nothing else of the plant.
add_library(cabsusp_stop_signals STATIC src/stop_signals.cpp)
target_compile_features(cabsusp_stop_signals PUBLIC cxx_std_17)
target_include_directories(cabsusp_stop_signals PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(cabsusp_stop_signals PRIVATE ${CABSUSP_PLANT_WARNINGS} -Werror)

# The grammar of the programs' real-valued options (number_text.hpp): the HIL's ECU side
# takes it too, without the rest of the plant.
add_library(cabsusp_number_text STATIC src/number_text.cpp)
target_compile_features(cabsusp_number_text PUBLIC cxx_std_17)
target_include_directories(cabsusp_number_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(cabsusp_number_text PRIVATE ${CABSUSP_PLANT_WARNINGS} -Werror)

add_library(cabsusp_plant STATIC
  src/cvode_solver.cpp
  src/model.cpp
  src/modal.cpp
  src/output_file.cpp
  src/params.cpp
  src/road.cpp
  src/scenario_inputs.cpp
  src/scenario_load.cpp
  src/sensor_chain.cpp
  src/simulation.cpp
  src/toml_reader.cpp
  src/tractor.cpp
  src/trace.cpp)
add_library(cabsusp::plant ALIAS cabsusp_plant)
target_compile_features(cabsusp_plant PUBLIC cxx_std_17)
target_include_directories(cabsusp_plant
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
          ${CMAKE_CURRENT_SOURCE_DIR}/../firmware/include)   # cs_sensor_cal.h, the one source
if(CABSUSP_CVODE_INCLUDE_DIR)
  target_include_directories(cabsusp_plant SYSTEM PUBLIC ${CABSUSP_CVODE_INCLUDE_DIR})
endif()
target_link_libraries(cabsusp_plant
  PUBLIC Eigen3::Eigen ${CABSUSP_SUNDIALS_LIBS} cabsusp_stop_signals cabsusp_number_text
  PRIVATE tomlplusplus::tomlplusplus)
target_compile_definitions(cabsusp_plant PRIVATE
  CABSUSP_PLANT_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(cabsusp_plant PRIVATE ${CABSUSP_PLANT_WARNINGS})
set_source_files_properties(src/trace.cpp PROPERTIES COMPILE_OPTIONS -Werror)
# The vector kernels give the library's results, and the tractor's mat_vec loops Eigen's
# unfused kernel's (plant/MODEL.md), only with each product rounded on its own: no fused
# multiply-add (GCC contracts a*x + b*y into one where the target has FMA).
set_source_files_properties(src/cvode_solver.cpp src/tractor.cpp PROPERTIES COMPILE_OPTIONS
  $<$<CXX_COMPILER_ID:GNU,Clang>:-ffp-contract=off>)

add_executable(cabsusp-plant app/cabsusp_plant.cpp)
target_link_libraries(cabsusp-plant PRIVATE cabsusp_plant)
target_compile_options(cabsusp-plant PRIVATE ${CABSUSP_PLANT_WARNINGS})
