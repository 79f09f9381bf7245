#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""test_source_gates.py — gate_source_selftest: the two source gates on a planted tree.

standalone_refs.py must name FILE:LINE of every reference outside the repository and
nothing else; spdx_gate.py must name every source file without its SPDX line (or with the
wrong licence) and skip data files. The tree is a plain folder, so this also runs the
gates' walk (no git); gate_standalone and gate_spdx run them on the checkout through git.
"""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))


def run(script, root):
    p = subprocess.run([sys.executable, os.path.join(HERE, script), "--root", root],
                       capture_output=True, text=True)
    return p.returncode, p.stdout.splitlines()


def plant(root, files):
    for rel, text in files.items():
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)


class Standalone(unittest.TestCase):
    def test_hits_named_with_file_and_line(self):
        with tempfile.TemporaryDirectory() as root:
            plant(root, {
                "notes.md": "intro\nsee DESIGN.md §3 for it\n",
                "a/b.c": "/* x */\n/* the card: ../shared/x */\n/* The seed's lab */\n",
                "c.py": "# fixed in issue 4\n# DESIGN §7 says\n",
                "ok.txt": "median over the seeds\nlibFuzzer's seed corpus\nthe seed corpora\n"
                          "road seed 3\nMarcu (2009) Table 7.6\ntissue\n",
            })
            rc, out = run("standalone_refs.py", root)
            self.assertEqual(rc, 1)
            got = sorted(line.split(": ")[0] for line in out[:-1])
            self.assertEqual(got, ["a/b.c:2", "a/b.c:3", "c.py:1", "c.py:2", "notes.md:2"])

    def test_clean_tree_and_bad_root(self):
        with tempfile.TemporaryDirectory() as root:
            plant(root, {"README.md": "Marcu (2009) ch. 8; docs/design.md §5\n"})
            self.assertEqual(run("standalone_refs.py", root)[0], 0)
            self.assertEqual(run("standalone_refs.py", os.path.join(root, "none"))[0], 2)


class Spdx(unittest.TestCase):
    def test_missing_and_wrong_lines_named(self):
        with tempfile.TemporaryDirectory() as root:
            plant(root, {
                "a.c": "/* a.c */\nint a;\n",
                "b.py": "#!/usr/bin/env python3\n# SPDX-License-Identifier: Apache-2.0\n",
                "c.hpp": "// SPDX-License-Identifier: Apache-2.0\n",
                "CMakeLists.txt": "# SPDX-License-Identifier: Apache-2.0\nproject(x)\n",
                "tool": "#!/bin/sh\necho hi\n",
                "d.toml": "x = 1\n",
                "late.sh": "#!/bin/sh\n#\n#\n# SPDX-License-Identifier: Apache-2.0\n",
                "hil/codec/generated/cabsusp.c": "/* SPDX-License-Identifier: Apache-2.0 */\n",
                "hil/codec/generated/cabsusp.h": "/* SPDX-License-Identifier: MIT */\n",
                "fuzz/corpus/toml_params/p.toml": "x = 1\n",
                "fuzz/regressions/r": "#!not a script\n",
                "data.csv": "a,b\n",
                "notes.md": "text\n",
            })
            rc, out = run("spdx_gate.py", root)
            self.assertEqual(rc, 1)
            got = sorted(line.split(":")[0] for line in out[:-1])
            self.assertEqual(got, ["a.c", "d.toml", "hil/codec/generated/cabsusp.c",
                                   "late.sh", "tool"])
            self.assertIn("expected MIT", "\n".join(out))
            self.assertTrue(out[-1].startswith("spdx_gate: 9 source files, 5 without"))

    def test_clean_tree_and_bad_root(self):
        with tempfile.TemporaryDirectory() as root:
            plant(root, {"x.h": "/* SPDX-License-Identifier: Apache-2.0 */\n"})
            self.assertEqual(run("spdx_gate.py", root)[0], 0)
            self.assertEqual(run("spdx_gate.py", os.path.join(root, "none"))[0], 2)


if __name__ == "__main__":
    unittest.main()
