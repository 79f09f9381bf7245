# SPDX-License-Identifier: Apache-2.0
"""benchlib: the modules of tools/bench/run (see tools/bench/README.md, "Modules")."""
