# SPDX-License-Identifier: Apache-2.0
"""tests/bench/test_markdown.py — benchlib.markdown (tables, a tool's Markdown with a command
column, two runs merged, headings demoted) and benchlib.document (the document's text from
measured and pending sections, its atomic write), against hand-written expected text."""
import os
import tempfile
import unittest

from benchlib import document, markdown
from benchlib.markdown import Section

INTRO = ("Figures are measurements, never pass/fail: timed figures are medians with their "
         "min–max; counts are deterministic and checked by a second run. Each row names its "
         "command (from the repository root; `$TMP` is a temporary directory).")


class Table(unittest.TestCase):
    def test_header_rule_rows_and_pipe_escaped(self):
        self.assertEqual(markdown.table(["a", "b"], [[1, "x|y"], ["", 2.5]]),
                         ["| a | b |", "|---|---|", "| 1 | x\\|y |", "|  | 2.5 |"])

    def test_cells(self):
        self.assertEqual(markdown.code("ls -l"), "`ls -l`")
        self.assertEqual(markdown.failed("no file"), "failed: no file")


class ToolMarkdown(unittest.TestCase):
    def test_command_column_on_every_table_only(self):
        lines = ["### t", "", "| a | b |", "|--:|---|", "| 1 | 2 |", "", "text",
                 "| c |", "|---|", "| 3 |"]
        self.assertEqual(markdown.add_command_column(lines, "`cmd`"),
                         ["### t", "", "| a | b | command |", "|--:|---|---|",
                          "| 1 | 2 | `cmd` |", "", "text",
                          "| c | command |", "|---|---|", "| 3 | `cmd` |"])

    def test_same_runs_give_the_first(self):
        a = "# h\n| a | 1 |"
        self.assertEqual(markdown.merge_runs(a, a), ["# h", "| a | 1 |"])

    def test_differing_cell_shows_both(self):
        self.assertEqual(markdown.merge_runs("| a | 1 |\nnote", "| a | 2 |\nnote"),
                         ["| a | 1 / 2 (runs differ) |", "note"])

    def test_differing_text_line_shows_both(self):
        self.assertEqual(markdown.merge_runs("x", "y"), ["x", "y (second run)"])

    def test_different_shapes_show_both_whole(self):
        self.assertEqual(markdown.merge_runs("a\nb", "a"),
                         ["a", "b", "", "Second run (differs):", "", "a"])

    def test_headings_demoted_outside_fences(self):
        lines = ["# A", "```", "# comment", "```", "## B", "text #"]
        self.assertEqual(markdown.demote_headings(lines),
                         ["## A", "```", "# comment", "```", "### B", "text #"])


class Document(unittest.TestCase):
    def test_measured_then_pending_sections(self):
        text = document.document("tools/bench/run --only m4", [Section("T", ["| x |", ""])],
                                 ["machine", "size"])
        self.assertEqual(text, "\n".join([
            "# cabsusp benchmarks", "",
            "Written by `tools/bench/run --only m4`. " + INTRO, "",
            "## T", "", "| x |", "", "",
            "## 1. Machine", "",
            "(not measured yet, or the bench run stopped before this section)", "",
            "## 4. Flash, RAM, stack (Cortex-M4 image)", "",
            "(not measured yet, or the bench run stopped before this section)"]) + "\n")

    def test_ends_in_one_newline(self):
        text = document.document("r", [Section("T", ["a", "", ""])], [])
        self.assertTrue(text.endswith("## T\n\na\n"))

    def test_write_replaces_the_whole_file_and_leaves_no_part(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "BENCHMARKS.md")
            with open(path, "w", encoding="utf-8") as f:
                f.write("old text\nmore old text\n")
            document.write_out(path, "new\n")
            with open(path, encoding="utf-8") as f:
                self.assertEqual(f.read(), "new\n")
            self.assertEqual(os.listdir(d), ["BENCHMARKS.md"])

    def test_no_path_writes_nothing(self):
        with tempfile.TemporaryDirectory() as d:
            cwd = os.getcwd()
            os.chdir(d)
            try:
                document.write_out(None, "x")
                document.write_out("", "x")
            finally:
                os.chdir(cwd)
            self.assertEqual(os.listdir(d), [])


if __name__ == "__main__":
    unittest.main()
