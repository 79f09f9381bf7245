#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# vcan_vm_echo's command: 1000 frames on vcan0 and vcan1 with flow control; in the VM also a
# burst of 1000 on vcan1 with its transmit queue cut back to vcan's default of 10 frames (not
# done natively: it would change the host's vcan1). On the one-CPU VM vcan transmits
# synchronously, so the burst has so far seen no ENOBUFS (vcan_echo prints the retry count);
# it proves that a full burst with a short queue loses nothing.
set -e
vcan_echo 1000 vcan0 vcan1
if [ "${VCANVM:-}" = vm ]; then
    ip link set dev vcan1 qlen 10
    vcan_echo -b 1000 vcan1
    ip link set dev vcan1 qlen 1000
fi
