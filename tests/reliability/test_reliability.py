#!/usr/bin/env python3
"""reliability_*: what the programs do with bad input, one case per class of defect.

usage: test_reliability.py CASE --plant EXE --hil EXE --ecu EXE --replay EXE --ctl EXE
                           --loop-log EXE --root SRC --workdir DIR

Each case runs the built programs as a user would, on inputs of its class made here
(several per class, not only the one that was reported), and asserts the exit status
(0 ok, 1 the run failed, 2 bad usage or bad input), the message (FILE:KEY or FILE:LINE and
what is wrong) and what happened to the files already there. README.md "Bad input" has
the table these cases check.
"""
import argparse
import os
import shutil
import subprocess
import sys

ARGS = None


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def run(argv, expect=None, timeout=120, **kw):
    """Run argv; check its exit status if expect is given. Returns the CompletedProcess."""
    r = subprocess.run([str(a) for a in argv], capture_output=True, text=True, timeout=timeout,
                       check=False, **kw)
    tail = (r.stdout + r.stderr).strip().splitlines()[-6:]
    print("$ " + " ".join(str(a) for a in argv) + f"  -> {r.returncode}\n  " + "\n  ".join(tail))
    if expect is not None:
        check(r.returncode == expect, f"{argv[0]}: exit {r.returncode}, want {expect}")
    return r


def expect_bad(argv, *what):
    """Exit 2, no crash, every string of what on stderr."""
    r = run(argv, expect=2)
    for w in what:
        check(w in r.stderr, f"stderr does not say {w!r}:\n{r.stderr}")
    return r


def work(name):
    d = os.path.join(ARGS.workdir, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def write(path, text):
    with open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    return path


def dotted(n, stem="x"):
    return ".".join(f"{stem}{i}" for i in range(n))


# ---- 1. TOML files of absurd size or depth ----------------------------------------------

def case_toml_limits():
    """A table header or dotted key of tens of thousands of parts crashed toml++ (stack
    overflow): every loader, in every program, refuses absurd files with FILE:LINE, exit 2,
    and writes nothing."""
    d = work("toml_limits")
    files = {
        "header-40000": ("[" + dotted(40000) + "]\n", "1: key nested deeper than 32 levels"),
        "aot-20000": ("# x\n[[" + dotted(20000) + "]]\n", "2: key nested deeper than 32 levels"),
        "dotted-40000": ("name = \"x\"\n" + dotted(40000) + " = 1\n", "2: key nested deeper"),
        "dotted-33": ("name = \"x\"\n" + dotted(33) + " = 1\n", "2: key nested deeper than 32"),
        "inline-33": ("a = {" + dotted(32) + " = 1}\n", "1: key nested deeper than 32"),
        "nested-arrays": ("a = " + "[" * 40 + "]" * 40 + "\n", "1: arrays and inline tables nested"),
        "line-5000": ("name = \"" + "n" * 5000 + "\"\n", "1: line longer than 4096 bytes"),
        "keys-20000": ("".join(f"k{i} = {i}\n" for i in range(20000)), "10001: more than 10000 keys"),
        "size-2MiB": (("#" + "c" * 70 + "\n") * 30000, "larger than 1048576 bytes"),
    }
    for name, (text, what) in files.items():
        path = write(os.path.join(d, name + ".toml"), text)
        out = os.path.join(d, "never.csv")
        where = path if "larger" in what else path + ":"
        for argv in ([ARGS.plant, "run", "--scenario", path, "--out", out],
                     [ARGS.plant, "run", "--params", path, "--scenario", "still", "--out", out],
                     [ARGS.plant, "modes", "--params", path],
                     [ARGS.hil, "run", "--scenario", path, "--out", os.path.join(d, "hil")],
                     [ARGS.hil, "run", "--params", path, "--scenario", "still", "--out",
                      os.path.join(d, "hil")],
                     [ARGS.plant, "hil", "--bus", "vcan0", "--scenario", path]):
            expect_bad(argv, where, what)
        check(not os.path.exists(out) and not os.path.exists(os.path.join(d, "hil")),
              f"{name}: a refused run wrote files")
    # The tractor file of a road scenario goes through the same reader.
    tractor = os.path.join(d, "header-40000.toml")
    with open(os.path.join(ARGS.root, "plant", "scenarios", "road-bump-35mph.toml")) as f:
        road = f.read().replace('tractor = "tractor-class8"', f'tractor = "{tractor}"')
    path = write(os.path.join(d, "road.toml"), road)
    expect_bad([ARGS.plant, "run", "--scenario", path, "--out", os.path.join(d, "x.csv")],
               path + ":input.tractor: bad tractor file: " + tractor + ":1: key nested deeper")
    print("ok: absurd TOML files refused by every loader and program, FILE:LINE, exit 2")


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    for opt in ("plant", "hil", "ecu", "replay", "ctl", "loop-log", "root", "workdir"):
        ap.add_argument("--" + opt, required=True)
    ARGS = ap.parse_args()
    os.makedirs(ARGS.workdir, exist_ok=True)
    # Data files by name from the source tree, whatever the working directory.
    os.environ["CABSUSP_PLANT_DATA_DIR"] = os.path.join(ARGS.root, "plant")
    globals()["case_" + ARGS.case]()


if __name__ == "__main__":
    main()
