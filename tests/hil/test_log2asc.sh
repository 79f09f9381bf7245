#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# hil_log2asc: can-utils' log2asc (usage: log2asc -I <infile> -O <outfile> <can-interfaces>)
# converts a candump log written by the C writer: exit status 0, one ASC event per frame,
# IDs, DLCs and data bytes as in the log, 29-bit IDs marked 'x', remote 'r', error frames;
# asc2log turns the ASC back into a log the C reader reads with the same frames.
# usage: test_log2asc.sh HIL_CODEC_TOOL WORKDIR
set -eu
tool=$1
dir=$2
command -v log2asc >/dev/null || { echo "log2asc not found (Debian package can-utils)"; exit 1; }
mkdir -p "$dir"
log=$dir/bus.log
asc=$dir/bus.asc

"$tool" encode "$log" <<'TABLE'
SENSOR_A 0 0 32768 65535
SENSOR_B 0 1 2 3
DAMPER_CMD 0 1000 2000 4 1 0 0 1
ECU_STATUS 65536 1310720 65536 196608 1 256 3 10
ECU_CONFIG 1 3 90000 100 1000 1000
ECU_CONFIG_ACK 1 0 3 90000 100 1000 1000
SENSOR_A 1 65535 65535 65535
SENSOR_B 1 4 5 6
RAW 1ABCDEF0 1 3 A1B2C3
RAW 123 2 0
RAW 80 4 8 0000000000000000
TABLE

log2asc -I "$log" -O "$asc" vcan0
frames=$(wc -l < "$log")
events=$(grep -cE '^ +[0-9]+\.[0-9]{6} 1 ' "$asc")
[ "$frames" -eq 11 ] || { echo "FAIL: $frames frames in the log"; exit 1; }
[ "$events" -eq "$frames" ] || { echo "FAIL: $events ASC events for $frames frames"; cat "$asc"; exit 1; }
head -2 "$asc" | grep -q '^base hex  timestamps absolute' || { echo "FAIL: ASC header"; exit 1; }

# Every data frame: same time offset, ID, DLC and bytes.
n=0
while read -r ts ifc frame; do
  id=${frame%%#*}
  data=${frame#*#}
  n=$((n + 1))
  sec=${ts#(}; sec=${sec%)}
  if [ $n -eq 1 ]; then t0=${sec%.*}; fi
  rel=$(( ${sec%.*} - t0 )).${sec#*.}
  case $data in
    R*) want="$rel 1  $id +Rx   r ${data#R}"; [ -n "${data#R}" ] || want="$rel 1  $id +Rx   r 0" ;;
    *)
      bytes=$(printf '%s' "$data" | sed 's/../& /g; s/ $//')
      len=$(( ${#data} / 2 ))
      case $id in
        2???????) want="$rel 1  ErrorFrame" ;;
        ????????) want="$rel 1  ${id}x +Rx   d $len $bytes" ;;
        *) want="$rel 1  $id +Rx   d $len $bytes" ;;
      esac ;;
  esac
  line=$(grep -E "^ +$rel 1 " "$asc" | sed 's/^ *//; s/ *$//')
  printf '%s\n' "$line" | grep -qE "^$want\$" || {
    echo "FAIL: frame $n '$ts $ifc $frame': ASC has '$line', expected /$want/"; exit 1; }
done < "$log"

# Back with can-utils' asc2log: the C reader reads what can-utils writes (it appends a
# direction flag " R"), and the frames are the ones the C writer wrote.
if command -v asc2log >/dev/null; then
  asc2log -I "$asc" -O "$dir/back.log" 2>/dev/null
  "$tool" frames "$log" > "$dir/frames.txt"
  "$tool" frames "$dir/back.log" > "$dir/back_frames.txt" || {
    echo "FAIL: the C reader refused asc2log's output"; exit 1; }
  cmp -s "$dir/frames.txt" "$dir/back_frames.txt" || {
    echo "FAIL: frames differ after log2asc | asc2log"; diff "$dir/frames.txt" "$dir/back_frames.txt"; exit 1; }
fi

# A malformed line makes log2asc fail too (it is not a silent skip).
printf '(1.000000) vcan0 123#0\n' > "$dir/bad.log"
if log2asc -I "$dir/bad.log" -O "$dir/bad.asc" vcan0 2>/dev/null; then
  echo "FAIL: log2asc accepted an odd hex line"; exit 1
fi
echo "PASS: log2asc converted $frames frames"
