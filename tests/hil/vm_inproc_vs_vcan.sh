#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_vm_inproc_vs_vcan: the same lockstep run over inproc on the host and over vcan0 in the
# vcanvm guest gives a byte-identical bus.log and an identical trace.csv, twice in the guest:
#   hil    cabsusp-hil run --bus vcan0 (both nodes in one process, two SocketCAN sockets)
#   plant  cabsusp-ecu --bus vcan0 and cabsusp-plant hil --bus vcan0 (two processes)
# The plant's parameter and scenario files go into the VM with --file, the outputs come back
# with --out.
# usage: vm_inproc_vs_vcan.sh VCANVM CACHE CABSUSP-HIL CABSUSP-PLANT CABSUSP-ECU PLANT-DATA-DIR
#                             WORKDIR [SCENARIO CONTROLLER SECONDS]
set -u
vcanvm=$1 cache=$2 hil=$3 plant=$4 ecu=$5 data=$6 work=$7
scenario=${8:-random-15hz} controller=${9:-hsac} seconds=${10:-2}
rm -rf "$work" && mkdir -p "$work" || exit 1
opts="--scenario $scenario --controller $controller --duration $seconds"

CABSUSP_PLANT_DATA_DIR=$data "$hil" run $opts --bus inproc --out "$work/inproc" || {
    echo "vm_inproc_vs_vcan: the inproc run failed"; exit 1; }
"$vcanvm" --cache "$cache" --timeout 250 --mem 512 --native-ok \
    --file "$hil":/work/bin/cabsusp-hil --file "$plant":/work/bin/cabsusp-plant \
    --file "$ecu":/work/bin/cabsusp-ecu --file "$data/params":plant/params \
    --file "$data/scenarios":plant/scenarios --env CABSUSP_PLANT_DATA_DIR=/work/plant \
    --out out:"$work/vcan" -- sh -c "
        mkdir -p out && cabsusp-hil run $opts --bus vcan0 --out out/hil || exit 1
        cabsusp-ecu --bus vcan0 --quiet & e=\$!
        sleep 1
        cabsusp-plant hil $opts --bus vcan0 --out out/plant; r=\$?
        kill \$e; wait \$e; exit \$r"
rc=$?
if [ "$rc" -ne 0 ]; then
    echo "vm_inproc_vs_vcan: the vcan0 runs in the VM exited with $rc"
    exit 1
fi
ok=0
for run in hil plant; do
    for f in bus.log trace.csv; do
        if cmp "$work/inproc/$f" "$work/vcan/$run/$f"; then
            echo "vm_inproc_vs_vcan: $run: $f identical to inproc ($(wc -l < "$work/inproc/$f") lines)"
        else
            echo "vm_inproc_vs_vcan: $run: $f differs between inproc and vcan0:"
            diff "$work/inproc/$f" "$work/vcan/$run/$f" | head -6
            ok=1
        fi
    done
done
exit $ok
