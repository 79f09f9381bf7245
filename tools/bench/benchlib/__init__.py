# SPDX-License-Identifier: Apache-2.0
"""benchlib: tools/bench/run's modules (commands, figures, Markdown, the document, the CLI, one per section)."""
