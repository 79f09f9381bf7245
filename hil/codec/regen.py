#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Regenerate the cantools C codec from hil/cabsusp.dbc, reproducibly.

Usage: <venv>/bin/python hil/codec/regen.py [OUTDIR]   (default: hil/codec/generated)

Runs `cantools generate_c_source --no-floating-point-numbers` exactly as the command
line does, with one change: cantools stamps the output with time.ctime(); here that
stamp is a constant, so the same DBC and the same cantools version give the same bytes
(the ctest `hil_codec_fresh` regenerates into a temporary folder and compares).
"""
import pathlib
import sys
import time

import cantools

HERE = pathlib.Path(__file__).resolve().parent
DBC = HERE.parent / "cabsusp.dbc"


def main() -> int:
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "generated"
    out.mkdir(parents=True, exist_ok=True)
    time.ctime = lambda *args: "(from hil/cabsusp.dbc by hil/codec/regen.py)"
    sys.argv = ["cantools", "generate_c_source", "--no-floating-point-numbers",
                "--database-name", "cabsusp", "-o", str(out), str(DBC)]
    cantools._main()  # pylint: disable=protected-access
    # The generated files carry cantools' MIT notice; line 1 says so in SPDX form (gate_spdx).
    for name in ("cabsusp.c", "cabsusp.h"):
        path = out / name
        path.write_bytes(b"/* SPDX-License-Identifier: MIT */\n" + path.read_bytes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
