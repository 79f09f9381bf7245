#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_vm_socketcan's command inside tools/vcanvm: vcan0's transmit queue cut to vcan's
# default of 10 frames for the burst (VM only: natively it would change the host's vcan0).
set -e
if [ "${VCANVM:-}" = vm ]; then
    ip link set dev vcan0 qlen 10
fi
hil_vm_socketcan_guest "${1:-20000}"
