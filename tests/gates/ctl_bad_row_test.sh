#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# ctl_bad_row_test.sh — ctl_bad_row_reached: the host cabsusp-ctl gets as far as the
# malformed row of law_bad_row.csv (the header and its two good rows on stdout, then
# "line 4: field 3: ..." on stderr, exit 2). The ctl_bitexact_*_bad_row cases only compare
# the targets with the host, so a fixture that stopped earlier (at its header) would pass
# them unseen.
#   ctl_bad_row_test.sh CTL CSV
set -u
ctl=$1; csv=$2
err=$(mktemp)
trap 'rm -f "$err"' EXIT
out=$("$ctl" <"$csv" 2>"$err"); rc=$?
printf '%s\n' "$out"; cat "$err"
fail=0
[ "$rc" = 2 ] || { echo "exit status $rc, want 2"; fail=1; }
[ "$(printf '%s\n' "$out" | wc -l)" = 3 ] || { echo "want the header and two rows on stdout"; fail=1; }
grep -q '^line 4: field 3: ' "$err" || { echo "want the error to name line 4, field 3"; fail=1; }
exit $fail
