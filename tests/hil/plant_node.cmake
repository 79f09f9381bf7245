# SPDX-License-Identifier: Apache-2.0
# tests/hil/plant_node.cmake — the plant node and the closed-loop programs (hil/README.md).
add_cmocka_test(hil_plant_node SOURCES test_plant_node.cpp LIBS cabsusp_plant_node cabsusp_hil_ecu_node
                LABELS hil)
target_include_directories(hil_plant_node PRIVATE ${PROJECT_SOURCE_DIR}/tests/plant)
target_compile_options(hil_plant_node PRIVATE -Wall -Wextra -Werror)

# End to end: cabsusp-hil run (EcuNode + PlantNode over inproc) and cabsusp-plant hil.
foreach(case deterministic protocol stock decode sigint usage check build scenario replay_ecu realtime)
  add_test(NAME hil_run_${case}
           COMMAND ${HIL_PY} ${CMAKE_CURRENT_SOURCE_DIR}/test_hil_run.py ${case}
                   --hil $<TARGET_FILE:cabsusp-hil> --plant $<TARGET_FILE:cabsusp-plant>
                   --replay $<TARGET_FILE:cabsusp-replay> --ecu $<TARGET_FILE:cabsusp-ecu>
                   --dbc ${PROJECT_SOURCE_DIR}/can/cabsusp.dbc
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/hil_run)
  set_tests_properties(hil_run_${case} PROPERTIES LABELS hil TIMEOUT 120)
endforeach()

# The same run over inproc (host) and vcan0 (tools/vcanvm guest; cabsusp-hil, then cabsusp-ecu +
# cabsusp-plant hil as two processes): byte-identical bus.log and trace.csv. Uses the
# vcan_vm_cache fixture of tests/vcan (kernel and base image).
add_test(NAME hil_vm_inproc_vs_vcan
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vm_inproc_vs_vcan.sh ${PROJECT_SOURCE_DIR}/tools/vcanvm
                 ${CMAKE_BINARY_DIR}/vcanvm-cache $<TARGET_FILE:cabsusp-hil>
                 $<TARGET_FILE:cabsusp-plant> $<TARGET_FILE:cabsusp-ecu> ${PROJECT_SOURCE_DIR}/plant
                 ${CMAKE_CURRENT_BINARY_DIR}/vm_inproc_vs_vcan)
set_tests_properties(hil_vm_inproc_vs_vcan PROPERTIES
  LABELS "vm;hil" TIMEOUT 300 RESOURCE_LOCK vcanvm FIXTURES_REQUIRED vcanvm)
