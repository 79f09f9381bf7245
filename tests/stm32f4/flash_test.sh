#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# flash_test.sh — hal_stm32f4_flash: hal/stm32f4/flash against stand-in openocd programs
# (no probe on a test machine): the openocd command line it runs, exit 1 with a clear
# message when openocd finds no ST-Link, exit 2 without openocd or without an image.
#   flash_test.sh FLASH_SCRIPT
set -u
flash=$1
t=$(mktemp -d); trap 'rm -rf "$t"' EXIT
: > "$t/img.elf"
printf '#!/bin/sh\necho "$@" > %s/args\nexit 0\n' "$t" > "$t/ok"
printf '#!/bin/sh\necho "Error: open failed" >&2\nexit 1\n' > "$t/noprobe"
chmod +x "$t/ok" "$t/noprobe"
fail=0
OPENOCD=$t/ok sh "$flash" "$t/img.elf" > "$t/out" 2>&1; rc=$?
[ $rc = 0 ] || { echo "flashed: exit $rc, want 0"; fail=1; }
grep -q -- "-f interface/stlink.cfg -f target/stm32f4x.cfg -c program {$t/img.elf} verify reset exit" "$t/args" ||
    { echo "openocd arguments: $(cat "$t/args")"; fail=1; }
OPENOCD=$t/noprobe sh "$flash" "$t/img.elf" > "$t/out" 2>&1; rc=$?
[ $rc = 1 ] && grep -q "no ST-Link probe found" "$t/out" ||
    { echo "no probe: exit $rc, output: $(cat "$t/out")"; fail=1; }
OPENOCD=$t/absent sh "$flash" "$t/img.elf" > "$t/out" 2>&1; rc=$?
[ $rc = 2 ] && grep -q "not found" "$t/out" ||
    { echo "no openocd: exit $rc, output: $(cat "$t/out")"; fail=1; }
OPENOCD=$t/ok sh "$flash" "$t/missing.elf" > "$t/out" 2>&1; rc=$?
[ $rc = 2 ] && grep -q "no such image" "$t/out" ||
    { echo "no image: exit $rc, output: $(cat "$t/out")"; fail=1; }
[ $fail = 0 ] && echo "hal/stm32f4/flash: openocd command, no probe, no openocd, no image: ok"
exit $fail
