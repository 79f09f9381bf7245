# SPDX-License-Identifier: Apache-2.0
# SocketCAN proof tests. They run through tools/vcanvm: in a qemu VM booting Debian's stock
# kernel where the host kernel has no CAN (this machine), natively where it has vcan
# (--native-ok). They are not skipped: a missing qemu or kernel is a test failure.
# vcan_vm_cache is the fixture that fetches the kernel (a ~71 MB linux-image package, once per
# cache) and builds the base image; the others share its cache and hold RESOURCE_LOCK vcanvm,
# so only one VM (qemu TCG is CPU-heavy) runs at a time.
set(VCANVM ${PROJECT_SOURCE_DIR}/tools/vcanvm)
set(VCANVM_CACHE ${CMAKE_BINARY_DIR}/vcanvm-cache)

add_executable(vcan_echo vcan_echo.c)
target_compile_options(vcan_echo PRIVATE -Wall -Wextra -Wpedantic -Werror)

add_test(NAME vcan_vm_cache COMMAND ${VCANVM} --cache ${VCANVM_CACHE} --native-ok --prepare)
set_tests_properties(vcan_vm_cache PROPERTIES
  LABELS vm TIMEOUT 600 RESOURCE_LOCK vcanvm FIXTURES_SETUP vcanvm)

# 1000 frames on vcan0 and vcan1 with flow control, then (in the VM) a burst of 1000 on vcan1
# with the transmit queue cut back to vcan's default of 10 (see echo_guest.sh).
add_test(NAME vcan_vm_echo
         COMMAND ${VCANVM} --cache ${VCANVM_CACHE} --timeout 100 --native-ok
                 --file $<TARGET_FILE:vcan_echo>
                 --file ${CMAKE_CURRENT_SOURCE_DIR}/echo_guest.sh:echo_guest.sh
                 -- sh echo_guest.sh)
add_test(NAME vcan_vm_candump
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vm_candump.sh ${VCANVM} ${VCANVM_CACHE} 500)
add_test(NAME vcan_vm_status
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vm_status.sh ${VCANVM} ${VCANVM_CACHE})
set_tests_properties(vcan_vm_echo vcan_vm_candump PROPERTIES
  LABELS vm TIMEOUT 120 RESOURCE_LOCK vcanvm FIXTURES_REQUIRED vcanvm)
set_tests_properties(vcan_vm_status PROPERTIES
  LABELS vm TIMEOUT 240 RESOURCE_LOCK vcanvm FIXTURES_REQUIRED vcanvm)
