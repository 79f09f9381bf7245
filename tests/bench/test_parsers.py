# SPDX-License-Identifier: Apache-2.0
"""tests/bench/test_parsers.py — what benchlib reads: summary lines (key=value, cabsusp-plant,
cabsusp-hil, ecu-cycles, vcanvm's verdict, ride-report's run count), the command shown,
the --only and count options, and a section whose program is not built, on constructed
input with hand-counted answers."""
import argparse
import os
import tempfile
import types
import unittest

from benchlib import cli, command
from benchlib.command import MeasurementError
from benchlib.sections import loop, m4, matrix, measure_section, plant, vm


def ctx_for(tmp, build="/nonexistent/host", m4_dir="/nonexistent/m4"):
    args = types.SimpleNamespace(build=build, m4=m4_dir, runs=1, matrix_runs=1, sweep_runs=1,
                                 vm_runs=1, skip_vm=False, skip_matrix=False, vm_cache=None)
    return command.Ctx(args, tmp)


class KeyValues(unittest.TestCase):
    def test_pairs_and_numbers(self):
        kv = command.key_values("tool: ok a=1 b=2.5 c=x lockstep", "W")
        self.assertEqual(kv, {"a": "1", "b": "2.5", "c": "x"})
        self.assertEqual(command.number(kv, "b", "W"), 2.5)
        self.assertEqual(command.number(kv, "a", "W", int), 1)

    def test_bad_summary_named(self):
        with self.assertRaisesRegex(MeasurementError, r"^W: no key=value summary in 'done'$"):
            command.key_values("done", "W")
        kv = {"c": "x"}
        with self.assertRaisesRegex(MeasurementError, r"^W: c='x' is not a number$"):
            command.number(kv, "c", "W")
        with self.assertRaisesRegex(MeasurementError, r"^W: no d= in the summary line$"):
            command.number(kv, "d", "W")


class Shown(unittest.TestCase):
    def test_env_stdin_tmp_and_root_relative(self):
        ctx = ctx_for("/tmp/cabsusp-bench-abc")
        argv = [os.path.join(command.ROOT, "tools", "qemu-m4-run"), "/tmp/cabsusp-bench-abc/o",
                "two words"]
        self.assertEqual(ctx.show(argv, "tests/v.csv", {"A": "1"}),
                         "A=1 tools/qemu-m4-run $TMP/o 'two words' < tests/v.csv")
        self.assertEqual(ctx.vm_cache, "/nonexistent/host/vcanvm-cache")


class Summaries(unittest.TestCase):
    def test_plant(self):
        out = ("clipped_samples llv=0 rlv=0\nsim_s=60.000 wall_s=2.000 sim_per_wall=30.0 "
               "solver_steps=1200 rhs_evals=2500 jac_evals=30 restarts=2 integrator=erk "
               "trace=csv\n")
        r = plant.parse_plant(out, "W")
        self.assertEqual((r["sim_s"], r["sim_per_wall"], r["solver_steps"], r["restarts"]),
                         (60.0, 30.0, 1200, 2))
        self.assertIsInstance(r["rhs_evals"], int)

    def test_hil_last_ok_line_and_lockstep(self):
        line = ("cabsusp-hil: ok controller=hsac bus=inproc {} sim_s=60.000 wall_s=2.000 "
                "rtf=30.00 bump_stop_impacts=0 hsac ecu_rejected=0 ecu_deadline_misses=0 "
                "rtt_median_us=2.5 rtt_p99_us=4.0 ecu_build=x")
        first = line.format("lockstep").replace("rtf=30.00", "rtf=11.00")
        r = loop.parse_hil("log\n" + first + "\n" + line.format("lockstep") + "\n", "W")
        self.assertEqual((r["rtf"], r["rtt_median_us"], r["rtt_p99_us"], r["lockstep"]),
                         (30.0, 2.5, 4.0, True))   # the last summary line, not the first
        self.assertFalse(loop.parse_hil(line.format("realtime"), "W")["lockstep"])
        # a word only: not_lockstep is not lockstep
        self.assertFalse(loop.parse_hil(line.format("not_lockstep"), "W")["lockstep"])
        with self.assertRaisesRegex(MeasurementError, r"no 'cabsusp-hil: ok \.\.\.' summary"):
            loop.parse_hil("cabsusp-hil: FAILED sim_s=1\n", "W")

    def test_ecu_cycles(self):
        out = ("ecu-cycles: resolution_insn=40 samples=10 control_steps=2\n"
               "sample_step median=640 worst=680 mean=627.7\n"
               "control_step median=2160 worst=2600 mean=2155\n"
               "tick median=640 worst=3280 mean=1063.1\n")
        r = m4.parse_ecu_cycles(out, "W")
        self.assertEqual(r["head"], (40, 10, 2))
        self.assertEqual(r["control_step"], (2160, 2600, "2155"))
        with self.assertRaisesRegex(MeasurementError, r"^W: no line for tick$"):
            m4.parse_ecu_cycles(out.rsplit("tick", 1)[0], "W")
        with self.assertRaisesRegex(MeasurementError, r"^W: first line is not"):
            m4.parse_ecu_cycles("hello\n", "W")

    def test_vcanvm_verdict_vm_and_native(self):
        self.assertEqual(vm.vcanvm_verdict(
            "x\nVCANVM-RESULT: PASS rc=0 (tcg, boot 20.1 s, command 60.2 s, total 95.5 s)\n",
            "W"), ("tcg", 95.5))
        self.assertEqual(vm.vcanvm_verdict("VCANVM-RESULT: PASS rc=0 (native, total 3.0 s)",
                                           "W"), ("native", 3.0))
        with self.assertRaises(MeasurementError):
            vm.vcanvm_verdict("VCANVM-RESULT: PASS rc=0 id=7", "W")

    def test_matrix_count_checked_against_ride_report(self):
        with tempfile.TemporaryDirectory() as d:
            with open(os.path.join(d, "summary.csv"), "w", encoding="utf-8") as f:
                f.write("run,a\n1,x\n2,y\n3,z\n\n")
            self.assertEqual(matrix.matrix_run_count("ride-report: 3 runs in 9.0 s", d, "W"),
                             "3")
            self.assertEqual(matrix.matrix_run_count("ride-report: 4 runs in 9.0 s", d, "W"),
                             "3 / 4 (summary.csv rows / ride-report's count differ)")


class Options(unittest.TestCase):
    def test_only(self):
        self.assertEqual(cli.section_list(" plant, loop,"), ["plant", "loop"])
        with self.assertRaisesRegex(argparse.ArgumentTypeError,
                                    r"^unknown section foo \(sections: machine,m4,host,size,"
                                    r"plant,loop,vm,matrix,sweep\)$"):
            cli.section_list("plant,foo")

    def test_counts(self):
        runs = cli.positive_int("--runs")
        self.assertEqual(runs("3"), 3)
        for text, msg in (("0", "0 must be at least 1"), ("x", "'x' is not an integer")):
            with self.assertRaisesRegex(argparse.ArgumentTypeError, f"^{msg}$"):
                runs(text)


class NotBuilt(unittest.TestCase):
    def test_section_failure_becomes_its_body(self):
        with tempfile.TemporaryDirectory() as d:
            s = measure_section(ctx_for(d, m4_dir=d), "size")
        reason = f"{d}/hal/target/cabsusp-target.elf: cabsusp-target.elf not built (run make build)"
        self.assertEqual(s.title, "4. Flash, RAM, stack (Cortex-M4 image)")
        self.assertEqual(s.body, ["failed: " + reason])
        self.assertEqual(s.failures, ["size: " + reason])


if __name__ == "__main__":
    unittest.main()
