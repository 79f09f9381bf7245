# SPDX-License-Identifier: Apache-2.0
# hil/: the nodes and tools around the CAN contract (can/: the DBC, its codec, the
# E2E layer and the receiver, library cabsusp_can): candump/ the log format, the
# transports, the ECU and plant nodes and their programs.
set(CABSUSP_VENV "${PROJECT_SOURCE_DIR}/build/venv" CACHE PATH
    "Python virtual environment with the pinned cantools and python-can")

add_library(cabsusp_candump STATIC candump/cs_candump.c)
target_include_directories(cabsusp_candump PUBLIC candump)
target_link_libraries(cabsusp_candump PUBLIC cabsusp_can)
target_compile_options(cabsusp_candump PRIVATE ${CABSUSP_EMBEDDED_WARNINGS})

# ---- The ECU's build options on a command line (hil/node/ecu_build.cpp): shared by the
# plant node's parser (cabsusp-hil run), cabsusp-ecu and cabsusp-replay --ecu.
add_library(cabsusp_hil_ecu_build STATIC node/ecu_build.cpp)
target_include_directories(cabsusp_hil_ecu_build PUBLIC include)
target_link_libraries(cabsusp_hil_ecu_build PUBLIC cabsusp_can cabsusp_fw cabsusp_number_text)
target_compile_options(cabsusp_hil_ecu_build PRIVATE -Wall -Wextra -Werror -Wpedantic -Wshadow)

# ---- The plant node: the CAN-free plant library on a Transport (hil/node/plant_node.cpp), the
# controller configurations it runs (controllers.cpp) and its command line (plant_cli.cpp).
add_library(cabsusp_plant_node STATIC
  node/controllers.cpp
  node/plant_node.cpp
  node/plant_cli.cpp)
target_include_directories(cabsusp_plant_node PUBLIC include)
target_link_libraries(cabsusp_plant_node
  PUBLIC cabsusp_plant cabsusp_can cabsusp_candump cabsusp_hil_ecu_build)
target_compile_options(cabsusp_plant_node PRIVATE -Wall -Wextra -Werror -Wpedantic -Wshadow)

# ---- Transports, the ECU node and its programs ----------------------------------------
# cabsusp_hil_transport: InprocBus, SocketCAN, FaultyTransport (include/cabsusp/hil/).
# cabsusp_hil_ecu_node:  EcuNode, the firmware behind hal/host on a Transport.
set(CABSUSP_HIL_CXX_WARNINGS -Wall -Wextra -Werror)
find_package(Threads REQUIRED)
add_library(cabsusp_hil_transport STATIC
  transport/inproc.cpp
  transport/socketcan.cpp
  transport/faulty_transport.cpp)
target_include_directories(cabsusp_hil_transport PUBLIC include transport)
target_link_libraries(cabsusp_hil_transport PUBLIC cabsusp_can Threads::Threads)
target_compile_options(cabsusp_hil_transport PRIVATE ${CABSUSP_HIL_CXX_WARNINGS})

add_library(cabsusp_hil_ecu_node STATIC node/ecu_node.cpp)
target_link_libraries(cabsusp_hil_ecu_node
  PUBLIC cabsusp_hil_transport cabsusp_hal_host cabsusp_fw cabsusp_hil_ecu_build)
target_compile_options(cabsusp_hil_ecu_node PRIVATE ${CABSUSP_HIL_CXX_WARNINGS})

add_executable(cabsusp-ecu apps/cabsusp_ecu.cpp)
target_link_libraries(cabsusp-ecu PRIVATE cabsusp_hil_ecu_node cabsusp_stop_signals)
target_compile_options(cabsusp-ecu PRIVATE ${CABSUSP_HIL_CXX_WARNINGS})

add_executable(cabsusp-replay apps/cabsusp_replay.cpp)
target_link_libraries(cabsusp-replay PRIVATE cabsusp_hil_ecu_node cabsusp_candump cabsusp_stop_signals)
target_compile_options(cabsusp-replay PRIVATE ${CABSUSP_HIL_CXX_WARNINGS})

# ---- The plant node's programs: cabsusp-hil (both nodes, one process) and `cabsusp-plant hil`.
add_executable(cabsusp-hil apps/cabsusp_hil.cpp)
target_link_libraries(cabsusp-hil PRIVATE cabsusp_plant_node cabsusp_hil_ecu_node)
target_compile_options(cabsusp-hil PRIVATE -Wall -Wextra -Werror -Wpedantic -Wshadow)
# plant/app/cabsusp_plant.cpp owns the cabsusp-plant CLI; its `hil` subcommand is added here, so
# the plant library and plant/ stay free of CAN (without hil/ the program has no `hil`).
target_sources(cabsusp-plant PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps/plant_hil.cpp)
target_link_libraries(cabsusp-plant PRIVATE cabsusp_plant_node cabsusp_hil_transport)
target_compile_definitions(cabsusp-plant PRIVATE CABSUSP_PLANT_WITH_HIL)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/apps/plant_hil.cpp
  TARGET_DIRECTORY cabsusp-plant PROPERTIES COMPILE_OPTIONS "-Werror")
