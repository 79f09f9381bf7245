# SPDX-License-Identifier: Apache-2.0
"""Section 7, vm: cabsusp-hil run over vcan0 through tools/vcanvm (qemu TCG VM, or native)."""
import os
import re

from ..command import ROOT, MeasurementError, need_file, run_cmd
from ..figures import repeat, same_value, spread
from ..inputs import PARAMS, RUN_SECONDS
from ..markdown import Section, code, failed, table
from .loop import HIL_HEADER, LOCKSTEP_NOTE, describe_hil, hil_row, parse_hil

TITLE = "7. Closed loop over vcan0 (tools/vcanvm)"
TIMEOUT_VM_S = 1200            # one 60 s closed loop under TCG takes ~2 min
VCANVM_VERDICT = re.compile(r"VCANVM-RESULT: (PASS|FAIL) rc=(\d+) \((\w+)[^)]*?total ([\d.]+) s\)")


def vcanvm_verdict(err, where):
    """(accel, total_s) from vcanvm's verdict line on stderr: 'tcg', 'kvm' or 'native'."""
    m = VCANVM_VERDICT.search(err)
    if not m:
        raise MeasurementError(f"{where}: no 'VCANVM-RESULT: ... total N s)' verdict on stderr")
    return m.group(3), float(m.group(4))


def vm_argv(ctx, hil):
    """The tests' way (tests/hil/vm_inproc_vs_vcan.sh): the plant data under plant/ and
    CABSUSP_PLANT_DATA_DIR pointing at it, relative so that --native-ok works too."""
    return [os.path.join(ROOT, "tools", "vcanvm"), "--native-ok", "--cache", ctx.vm_cache,
            "--timeout", str(TIMEOUT_VM_S - 60), "--mem", "512",
            "--file", f"{hil}:bin/cabsusp-hil",
            "--file", os.path.join(ROOT, "plant", "params") + ":plant/params",
            "--file", os.path.join(ROOT, "plant", "scenarios") + ":plant/scenarios",
            "--env", "CABSUSP_PLANT_DATA_DIR=plant", "--",
            "cabsusp-hil", "run", "--scenario", "route", "--params", PARAMS,
            "--controller", "hsac", "--bus", "vcan0", "--duration", f"{RUN_SECONDS:g}",
            "--out", "out"]


def measure(ctx):
    if ctx.skip_vm:
        return Section(TITLE, ["skipped (--skip-vm)"])
    hil = need_file(os.path.join(ctx.build, "hil", "cabsusp-hil"), "cabsusp-hil")
    argv = vm_argv(ctx, hil)
    where = ctx.show(argv)

    def run_once():
        out, err, _ = run_cmd(ctx, argv, timeout_s=TIMEOUT_VM_S)
        res = parse_hil(out, where)
        res["accel"], res["vcanvm_total_s"] = vcanvm_verdict(err, where)
        return res

    try:
        runs = repeat("vm vcan0 route/hsac", ctx.vm_runs, run_once, describe_hil)
    except MeasurementError as e:
        row = ["vcan0", failed(str(e)), "", "", "", "", code(where)]
        return Section(TITLE, table(HIL_HEADER, [row]), [f"vm: {e}"])
    accel = same_value([r["accel"] for r in runs])
    where_label = ("vcan0, native (the host kernel has vcan)" if accel == "native"
                   else f"vcan0 in a qemu VM ({accel}), Debian's stock kernel")
    body = table(HIL_HEADER, [hil_row(runs, where_label, where)])
    body += ["", f"Runs: {ctx.vm_runs}; ran {'natively' if accel == 'native' else 'in the VM'} "
             f"(vcanvm's verdict: {accel}). Wall per run: cabsusp-hil's loop "
             f"{spread([r['wall_s'] for r in runs], 0)} s of vcanvm's total (boot, start-up, "
             f"run, power-off) {spread([r['vcanvm_total_s'] for r in runs], 0)} s. "
             + LOCKSTEP_NOTE
             + (" Under TCG the guest runs this code about 60× slower than the host: the "
                "figures are the guest's." if accel == "tcg" else "")]
    return Section(TITLE, body)
