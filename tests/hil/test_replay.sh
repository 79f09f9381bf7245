#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# cabsusp-replay tests (no CAN needed: '--bus inproc' and '--map IF=inproc' replay into an
# in-process bus with no listener).
# usage: test_replay.sh malformed|fast|ecu REPLAY LOOP_LOG WORKDIR
#        test_replay.sh hilrun REPLAY CABSUSP_HIL WORKDIR PLANT_DIR
set -u
what=$1 replay=$2 looplog=$3 work=$4
case $work in /*) ;; *) work=$(pwd)/$work ;; esac
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }

case $what in
malformed)
    printf '(1700000000.000000) vcan0 110#0080FF7F34122AB6\n\n(1700000000.001000) vcan0 110#00X0\n' > bad.log
    "$replay" --log bad.log --fast --bus inproc 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "malformed line: exit $rc, want 2"
    grep -q '^bad.log:3: ' err.txt || fail "no 'bad.log:3: ' on stderr: $(cat err.txt)"
    "$replay" --log bad.log --ecu 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] && grep -q '^bad.log:3: ' err.txt || fail "--ecu: malformed line: exit $rc"
    printf '(1700000000.5) vcan0 110#00\n' > ts.log
    "$replay" --log ts.log --fast --bus inproc 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] && grep -q '^ts.log:1: bad timestamp' err.txt || fail "bad timestamp: $rc $(cat err.txt)"
    "$replay" --log nosuch.log --bus inproc 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "missing file: exit $rc"
    "$replay" 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "no --log: exit $rc"
    "$replay" --log ts.log --only 1G 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "bad --only: exit $rc"
    "$replay" --log ts.log --map vcan0 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "bad --map: exit $rc"
    "$replay" --log ts.log --ecu --bus vcan0 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "--ecu with --bus: exit $rc"
    "$replay" --frobnicate 2> err.txt; rc=$?
    [ "$rc" -eq 2 ] || fail "unknown option: exit $rc"
    # --max-gap is a plain decimal, as every real-valued option (hil/README.md)
    printf '(1700000000.000000) vcan0 110#00\n(1700000000.001000) vcan0 110#01\n' > two.log
    for v in ' 1' '1 ' '+1' '1e1' '0x1' '.5' '1.' inf nan 0 ''; do
        "$replay" --log two.log --fast --bus inproc --max-gap "$v" 2> err.txt; rc=$?
        [ "$rc" -eq 2 ] && grep -q -- "--max-gap: a number of seconds in (0, 86400], got '$v'" err.txt ||
            fail "--max-gap '$v': exit $rc $(cat err.txt)"
    done
    for v in 0.5 10 86400; do
        "$replay" --log two.log --fast --bus inproc --max-gap "$v" > out.txt 2> err.txt ||
            fail "--max-gap $v: $(cat err.txt)"
    done
    # an option given last without its value is named
    for o in --log --bus --map --only --max-gap --kf; do
        "$replay" "$o" 2> err.txt; rc=$?
        [ "$rc" -eq 2 ] && grep -q -- "option $o needs a value" err.txt || fail "$o without a value: exit $rc"
    done
    "$replay" --help > help.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q -- '--ecu' help.txt || fail "--help: exit $rc"
    echo "OK: malformed input and bad usage exit 2 with FILE:LINE"
    ;;
fast)
    # 5 frames over 2 s, two interfaces, upper and lower case hex, an error frame
    cat > small.log <<'LOG'
(1700000000.000000) vcan0 110#0080FF7F34122AB6
(1700000000.500000) vcan0 111#0102030405060708
(1700000001.000000) vcan1 1ABCDEF0#
(1700000001.500000) vcan0 110#deadbeef
(1700000002.000000) vcan0 20000004#0000000000000000
LOG
    "$replay" --log small.log --fast --bus inproc > out.txt; rc=$?
    [ "$rc" -eq 0 ] || fail "--fast: exit $rc"
    grep -q '^cabsusp-replay: 5 frames replayed in 0\.[0-4]' out.txt || fail "--fast: $(cat out.txt)"
    "$replay" --log small.log --fast --bus inproc --only 110 > out.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q '^cabsusp-replay: 2 frames' out.txt || fail "--only 110: $(cat out.txt)"
    "$replay" --log small.log --fast --bus inproc --only 0x111,1abcdef0 > out.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q '^cabsusp-replay: 2 frames' out.txt || fail "--only list: $(cat out.txt)"
    # --map renames the interface column; without it vcan0 is opened, which fails here
    # (no CAN in this kernel) with exit 1 and the interface named, before anything is sent
    "$replay" --log small.log --fast --map vcan0=inproc --map vcan1=inproc > out.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q '^cabsusp-replay: 5 frames' out.txt || fail "--map: $rc $(cat out.txt)"
    if ! grep -q ' vcan0' /proc/net/dev 2>/dev/null; then
        "$replay" --log small.log --fast --map vcan1=inproc 2> err.txt; rc=$?
        [ "$rc" -eq 1 ] && grep -q 'vcan0' err.txt || fail "no vcan0: exit $rc $(cat err.txt)"
    fi
    # paced: 0.3 s of log takes at least 0.3 s, and not much more
    cat > paced.log <<'LOG'
(1700000000.000000) vcan0 110#00
(1700000000.100000) vcan0 110#01
(1700000000.200000) vcan0 110#02
(1700000000.300000) vcan0 110#03
LOG
    "$replay" --log paced.log --bus inproc > out.txt; rc=$?
    [ "$rc" -eq 0 ] || fail "paced: exit $rc"
    wall=$(sed -n 's/^cabsusp-replay: 4 frames replayed in \([0-9.]*\) s.*paced.*/\1/p' out.txt)
    [ -n "$wall" ] || fail "paced: $(cat out.txt)"
    awk -v w="$wall" 'BEGIN { exit !(w >= 0.3 && w < 1.3) }' || fail "paced: 0.3 s log took $wall s"
    # a long gap and time going backwards: warned about, and how they are waited said only
    # where something waits (paced), not with --fast or --ecu
    cat > gaps.log <<'LOG'
(1700000000.000000) vcan0 110#00
(1700000000.300000) vcan0 110#01
(1700000000.200000) vcan0 110#02
LOG
    "$replay" --log gaps.log --bus inproc --max-gap 0.1 > out.txt 2> err.txt || fail "gaps paced: $(cat err.txt)"
    grep -q '^gaps.log:2: warning: a gap of 0.300000 s .*--max-gap 0.1 s (waited as that)$' err.txt &&
        grep -q '^gaps.log:3: warning: time goes backwards by 0.100000 s (not waited)$' err.txt ||
        fail "paced warnings: $(cat err.txt)"
    for mode in --fast --ecu; do
        if [ "$mode" = --fast ]; then
            "$replay" --log gaps.log --bus inproc --fast --max-gap 0.1 > out.txt 2> err.txt
        else
            "$replay" --log gaps.log --ecu --max-gap 0.1 > out.txt 2> err.txt
        fi
        grep -q '^gaps.log:2: warning: a gap of 0.300000 s .*--max-gap 0.1 s$' err.txt &&
            grep -q '^gaps.log:3: warning: time goes backwards by 0.100000 s$' err.txt ||
            fail "$mode warnings: $(cat err.txt)"
        ! grep -q 'waited' err.txt || fail "$mode: a warning says how it waited: $(cat err.txt)"
    done
    echo "OK: --fast, --only, --map, paced replay ($wall s for 0.3 s of log), gap warnings"
    ;;
ecu)
    "$looplog" loop.log 3000 --config-at 1234 || fail "hil_loop_log"
    lines=$(wc -l < loop.log)
    "$replay" --log loop.log --ecu > out.txt; rc=$?
    cat out.txt
    [ "$rc" -eq 0 ] || fail "--ecu on its own loop's log: exit $rc"
    grep -q '600 DAMPER_CMD produced, 600 recorded (0 unreadable): 600 compared, 0 differ.*identical' out.txt \
        || fail "--ecu summary"
    # one recorded command changed by 1 mA: exactly that difference, exit 1
    "$looplog" tampered.log 3000 --config-at 1234 --tamper 300 || fail "hil_loop_log --tamper"
    "$replay" --log tampered.log --ecu > out.txt; rc=$?
    cat out.txt
    [ "$rc" -eq 1 ] || fail "--ecu on a tampered log: exit $rc, want 1"
    [ "$(grep -c '^SEQ ' out.txt)" -eq 1 ] || fail "want exactly one difference"
    grep -q '^SEQ [0-9]*: recorded L [0-9]* mA .* produced L [0-9]* mA' out.txt || fail "difference line"
    grep -q '1 differ' out.txt || fail "summary"
    # without the config the firmware runs another mode from sample 1234: differences
    grep -v ' 200#' loop.log > noconfig.log
    "$replay" --log noconfig.log --ecu --quiet > out.txt 2> err.txt; rc=$?
    [ "$rc" -eq 1 ] || fail "--ecu without the ECU_CONFIG: exit $rc, want 1"
    ! grep -q 'built with' err.txt || fail "build hint for a log that lost its ECU_CONFIG: $(cat err.txt)"
    # a log cut just before its last DAMPER_CMD: the command answering the last frame would
    # be recorded after the log's end: no difference, and no hint at the build
    cut=$(grep -n ' 100#' loop.log | tail -n 1 | cut -d: -f1)
    head -n $((cut - 1)) loop.log > cut.log
    "$replay" --log cut.log --ecu > out.txt 2> err.txt; rc=$?
    [ "$rc" -eq 0 ] || fail "--ecu on a log cut at line $((cut - 1)): exit $rc, want 0: $(tail -n 1 out.txt)"
    grep -q "^SEQ [0-9]*: produced .*(after line $((cut - 1))), not recorded (after the log's end)$" out.txt &&
        grep -q ' 599 compared, 0 differ, 0 not produced, 1 not recorded (1 after the log.s end): identical' out.txt ||
        fail "cut log: $(grep -v '^  ' out.txt)"
    [ ! -s err.txt ] || fail "cut log: stderr: $(cat err.txt)"
    # every line twice: the copies are not produced (the firmware rejects a repeated
    # sample); the hint names the duplicated frames, not the build
    awk '{ print; print }' loop.log > twice.log
    "$replay" --log twice.log --ecu > out.txt 2> err.txt; rc=$?
    [ "$rc" -eq 1 ] && grep -q '600 recorded DAMPER_CMDs are byte for byte the one before: the log holds duplicated frames' err.txt ||
        fail "duplicated lines: exit $rc: $(cat err.txt)"
    ! grep -q 'built with' err.txt || fail "duplicated lines: a hint at the build: $(cat err.txt)"
    echo "OK: --ecu reproduces all 600 DAMPER_CMD of a $lines-line loop log; a 1 mA change and a missing ECU_CONFIG are found; a cut log is identical; duplicated frames are named"
    ;;
hilrun)
    # the colleague's closed loop: cabsusp-hil run writes bus.log; --ecu must reproduce it
    # (LOOP_LOG is the cabsusp-hil program here, $5 the plant folder)
    hil=$looplog plant=$5
    for c in hsac nj; do
        "$hil" run --scenario "$plant/scenarios/road-bump-35mph.toml" \
            --params "$plant/params/table-3.2.toml" --controller "$c" --duration 3 \
            --out "run_$c" > run.txt || fail "cabsusp-hil run --controller $c: $(cat run.txt)"
        grep -q ' ecu_build=default$' run.txt || fail "summary without ecu_build=default: $(cat run.txt)"
        "$replay" --log "run_$c/bus.log" --ecu > out.txt; rc=$?
        cat out.txt
        [ "$rc" -eq 0 ] || fail "--ecu on cabsusp-hil's bus.log ($c): exit $rc"
        grep -q ' 600 DAMPER_CMD produced, 600 recorded (0 unreadable): 600 compared, 0 differ.*identical' out.txt ||
            fail "--ecu summary ($c)"
    done
    # a run with build settings: its summary names them; replayed with the same options
    # identical, without them (the default build) the commands differ and a hint says why
    "$hil" run --scenario "$plant/scenarios/road-bump-35mph.toml" \
        --params "$plant/params/table-3.2.toml" --controller hsac --duration 3 --kf 1400 \
        --schedule-scale 1.5 --out run_kf > run.txt || fail "cabsusp-hil run --kf 1400: $(cat run.txt)"
    grep -q ' ecu_build=kf:1400,schedule-scale:1.5$' run.txt || fail "summary ecu_build: $(cat run.txt)"
    "$replay" --log run_kf/bus.log --ecu --kf 1400 --schedule-scale 1.5 > out.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q ' 600 compared, 0 differ.*identical' out.txt ||
        fail "--ecu --kf 1400 --schedule-scale 1.5: exit $rc: $(tail -1 out.txt)"
    "$replay" --log run_kf/bus.log --ecu > out.txt 2> err.txt; rc=$?
    [ "$rc" -eq 1 ] && grep -q ' 600 compared, [1-9][0-9]* differ.*DIFFERENT' out.txt ||
        fail "--ecu without the build: exit $rc, want 1 with differences: $(tail -1 out.txt)"
    grep -q 'built with the defaults.*ecu_build=.*--kf, --endstop-zone-mm, --schedule-scale' err.txt ||
        fail "no hint at the build settings: $(cat err.txt)"
    "$replay" --log run_kf/bus.log --ecu --schedule-scale 1.5 > out.txt 2> err.txt; rc=$?
    [ "$rc" -eq 1 ] && grep -q 'built with --schedule-scale 1.5;' err.txt ||
        fail "--ecu --schedule-scale 1.5 without --kf: exit $rc: $(cat err.txt)"
    # the smallest scale and an odd zone: the summary prints them as plain decimals, which
    # the replay takes back (the options' grammar has no exponent) and replays identically
    "$hil" run --scenario "$plant/scenarios/road-bump-35mph.toml" \
        --params "$plant/params/table-3.2.toml" --controller hsac --duration 1 \
        --schedule-scale 0.0000152587890625 --endstop-zone-mm 14.125 --out run_small > run.txt ||
        fail "cabsusp-hil run --schedule-scale 1/65536: $(cat run.txt)"
    grep -q ' ecu_build=endstop-zone-mm:14.125,schedule-scale:0.0000152587890625$' run.txt ||
        fail "summary ecu_build of 1/65536: $(cat run.txt)"
    "$replay" --log run_small/bus.log --ecu --endstop-zone-mm 14.125 \
        --schedule-scale 0.0000152587890625 > out.txt; rc=$?
    [ "$rc" -eq 0 ] && grep -q ' 0 differ.*identical' out.txt ||
        fail "--ecu with the summary's 1/65536: exit $rc: $(tail -1 out.txt)"
    # a real-time run: its ECU ticked on its own clock, so its log is not expected to replay
    # identically; a replay that differs says so and does not blame the build
    "$hil" run --scenario "$plant/scenarios/road-bump-35mph.toml" \
        --params "$plant/params/table-3.2.toml" --duration 1 --realtime --out run_rt > run.txt ||
        fail "cabsusp-hil run --realtime: $(cat run.txt)"
    "$replay" --log run_rt/bus.log --ecu > out.txt 2> err.txt; rc=$?
    if [ "$rc" -eq 1 ]; then
        grep -q 'recorded DAMPER_CMDs do not answer the fifth sample after the one before.*a real-time log .* is not expected to replay identically' err.txt ||
            fail "--ecu on a real-time log: no timing hint: $(cat err.txt)"
        ! grep -q 'built with' err.txt || fail "--ecu on a real-time log: a hint at the build: $(cat err.txt)"
    else
        [ "$rc" -eq 0 ] || fail "--ecu on a real-time log: exit $rc: $(cat err.txt)"
    fi
    echo "OK: cabsusp-replay --ecu reproduces every DAMPER_CMD of cabsusp-hil run (hsac, nj;"
    echo "    hsac with --kf 1400 --schedule-scale 1.5 given the same options, not without)"
    ;;
*) echo "usage: test_replay.sh malformed|fast|ecu|hilrun REPLAY LOOP_LOG|HIL WORKDIR [PLANT]"; exit 2 ;;
esac
