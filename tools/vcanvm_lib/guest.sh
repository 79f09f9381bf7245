#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# vcanvm guest init (PID 1).  Mounts, loads the CAN modules, brings up the vcan interfaces,
# runs /vcanvm/run.sh in /work, prints the result on the console and powers off.
export PATH=/work/bin:/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin
export HOME=/work TMPDIR=/tmp
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev 2>/dev/null
mkdir -p /dev/pts /dev/shm /tmp /run /work
mount -t devpts devpts /dev/pts 2>/dev/null
mount -t tmpfs tmpfs /dev/shm 2>/dev/null
chmod 1777 /tmp
dmesg -n 1 2>/dev/null
VCANVM_ID=unknown
[ -f /vcanvm/env ] && . /vcanvm/env
fail() {
    echo "VCANVM-SETUP-FAIL: $* id=$VCANVM_ID"
    echo "VCANVM-RESULT: FAIL rc=125 id=$VCANVM_ID"
    poweroff -f
    sleep 5
    exit 1
}
[ -f /vcanvm/run.sh ] || fail "no /vcanvm/run.sh in the initramfs (overlay missing)"
while read -r req mod; do
    [ -n "$mod" ] || continue
    if ! insmod "/lib/modules/vcanvm/$mod" 2>/tmp/insmod.err; then
        [ "$req" = "required" ] && fail "insmod $mod: $(cat /tmp/insmod.err)"
    fi
done < /lib/modules/vcanvm/order
ip link set dev lo up 2>/dev/null
hostname vcanvm
for i in $VCANVM_IFACES; do
    ip link add dev "$i" type vcan || fail "ip link add dev $i type vcan"
    echo "$VCANVM_TXQLEN" > "/sys/class/net/$i/tx_queue_len" || fail "txqueuelen $i"
    ip link set dev "$i" up || fail "ip link set dev $i up"
    [ "$(cat /sys/class/net/$i/tx_queue_len)" = "$VCANVM_TXQLEN" ] || fail "txqueuelen $i not set"
done
cd /work || fail "cd /work"
# Watchdog: should the host side die without killing qemu, the guest still powers off.
( sleep "${VCANVM_WATCHDOG:-3600}"; echo "VCANVM-WATCHDOG id=$VCANVM_ID"; poweroff -f ) &
echo "VCANVM-BEGIN id=$VCANVM_ID"
/bin/sh /vcanvm/run.sh </dev/null
rc=$?
echo "VCANVM-END rc=$rc id=$VCANVM_ID"
cd /work
n=0
if [ -f /vcanvm/outs ]; then
    while IFS= read -r g; do
        if [ -f "$g" ]; then
            echo "VCANVM-OUT-BEGIN $n id=$VCANVM_ID"
            gzip -c "$g" | base64
            echo "VCANVM-OUT-END $n id=$VCANVM_ID"
        elif [ -d "$g" ]; then
            echo "VCANVM-OUT-BEGIN $n tar id=$VCANVM_ID"
            tar -C "$g" -czf - . | base64
            echo "VCANVM-OUT-END $n id=$VCANVM_ID"
        else
            echo "VCANVM-OUT-MISSING $n id=$VCANVM_ID"
        fi
        n=$((n + 1))
    done < /vcanvm/outs
fi
if [ "$rc" -eq 0 ]; then
    echo "VCANVM-RESULT: PASS rc=0 id=$VCANVM_ID"
else
    echo "VCANVM-RESULT: FAIL rc=$rc id=$VCANVM_ID"
fi
sync
poweroff -f
sleep 5
