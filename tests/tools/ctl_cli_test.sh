#!/bin/sh
# SPDX-License-Identifier: Apache-2.0
# cabsusp-ctl's command-line contract: bad options and malformed rows exit 2 with a
# message naming the option or "line N:", and the rows before a bad one stay printed; a
# stdout that cannot be written exits 1.
set -u
ctl=$1
fails=0
expect() {  # expect NAME WANT_STATUS WANT_STDERR_PATTERN WANT_STDOUT_ROWS -- ARGS (stdin from $input)
  name=$1 want=$2 pattern=$3 rows=$4
  shift 5
  printf '%b' "$input" | "$ctl" "$@" >out.$$ 2>err.$$
  got=$?
  n=$(($(wc -l <out.$$) - 1))
  if [ "$pattern" = "(none)" ]; then
    [ ! -s err.$$ ]; stderr_ok=$?
  else
    grep -q -- "$pattern" err.$$; stderr_ok=$?
  fi
  if [ "$got" -ne "$want" ] || [ "$stderr_ok" -ne 0 ] || [ "$n" -ne "$rows" ]; then
    echo "FAIL $name: status $got (want $want), stdout rows $n (want $rows), stderr: $(cat err.$$)"
    fails=$((fails + 1))
  else
    echo "ok   $name"
  fi
}
H="d_L_um,vrel_L_umps,vabs_L_umps,acc_L_umps2,d_R_um,vrel_R_umps,vabs_R_umps,acc_R_umps2\n"
A="llv,rlv,vrel_l,vrel_r,acc_l,acc_r\n"
input="$H""1,2,3,4,5,6,7,8\n"
expect good 0 '(none)' 1 -- --mode sa
expect unknown-option 2 'unknown option' -1 -- --frobnicate 1
expect bad-mode 2 '--mode: expected off, on, sa, nj or hsac' -1 -- --mode skyhook
expect bsky-low 2 '--bsky: expected an integer in \[1000, 1000000\]' -1 -- --bsky 999
expect bsky-text 2 '--bsky' -1 -- --bsky 5e4
expect vo-zero 2 '--vo' -1 -- --vo 0
expect on-ma-high 2 '--on-ma' -1 -- --on-ma 2001
expect missing-value 2 'missing value' -1 -- --mode
expect bad-input-kind 2 '--input' -1 -- --input volts
expect mode-twice 2 '--mode: given twice' -1 -- --mode off --mode on
expect bsky-twice 2 '--bsky: given twice' -1 -- --bsky 50000 --mode sa --bsky 60000
expect input-twice 2 '--input: given twice' -1 -- --input law --input law
expect vo-twice 2 '--vo: given twice' -1 -- --vo 10 --vo 10
expect on-ma-twice 2 '--on-ma: given twice' -1 -- --on-ma 100 --on-ma 200
input="1,2,3,4,5,6,7,8\n"
expect no-header 2 'line 1: expected header' 0 --
input="\0357\0273\0277$H""1,2,3,4,5,6,7,8\n"
expect bom 2 'line 1: a UTF-8 byte-order mark' 0 --
input="$H""1,2,3,4,5,6,7,8\n1,2,3\0000,5,6,7,8\n7,8,9,10,11,12,13,14\n"
expect nul 2 'line 3: NUL byte' 1 --
input=""
expect empty 2 'line 1: empty input' 0 --
input="$H""1,2,3,4,5,6,7,8\n1,2,3,4,5,6,7\n7,8,9,10,11,12,13,14\n"
expect short-row 2 'line 3: field 8: wrong number of fields' 1 --
input="$H""1,2,3,4,5,6,7,8\n1,2,3,4,5,6,7,8,9\n"
expect long-row 2 'line 3: field 9: wrong number of fields' 1 --
input="$H""1,2,3,4,5,6,7,8\n1,2,x,4,5,6,7,8\n"
expect not-integer 2 'line 3: field 3: not an integer' 1 --
input="$H""1,2,3,4,5,6,7,8\n1,2,,4,5,6,7,8\n"
expect empty-field 2 'line 3: field 3: not an integer' 1 --
input="$H""1,2,3,4,5,6,7,8\n1,2,3,4,5,6,7,2147483648\n"
expect int32-overflow 2 'line 3: field 8: out of range' 1 --
input="$H""1,2,3,4,5,6,7,8\r\n\n\n"
expect crlf-and-blank-at-end 0 '(none)' 1 --
input="$H""1,2,3,4,5,6,7,8\n\n1,2,3,4,5,6,7,8\n"
expect blank-in-the-middle 2 'line 3: empty row' 1 --
input="$A""32768,32768,32768,32768,32768,32768\n32768,32768,32768,32768,32768,65536\n"
expect adc-range 2 'line 3: field 6: out of range' 0 -- --input adc
input="$A""32768,32768,32768,32768,32768,32768\n32768,32768,32768,32768,32768,32768\n32768,32768,32768,32768,32768,32768\n32768,32768,32768,32768,32768,32768\n32768,32768,32768,32768,32768,32768\n-1,0,0,0,0,0\n"
expect adc-negative-after-a-step 2 'line 7: field 1: out of range' 1 -- --input adc
input="$H""$(printf '%0300d' 1),2,3,4,5,6,7,8\n"
expect line-too-long 2 'line 2: longer than' 0 --
# A stdout that cannot take the rows fails the run (exit 1), naming stdout and why: a
# device like /dev/full made here (we may be root: never the system's), a closed stdout.
input="$H""1,2,3,4,5,6,7,8\n"
stdout_fails() {  # stdout_fails NAME WANT_STDERR_PATTERN (stdout already redirected)
  got=$1 name=$2 pattern=$3
  if [ "$got" -ne 1 ] || ! grep -q -- "$pattern" err.$$ || [ "$(wc -l <err.$$)" -ne 1 ]; then
    echo "FAIL $name: status $got (want 1), stderr: $(cat err.$$)"
    fails=$((fails + 1))
  else
    echo "ok   $name"
  fi
}
if mknod full.$$ c 1 7 2>/dev/null; then
  printf '%b' "$input" | "$ctl" >full.$$ 2>err.$$
  stdout_fails $? stdout-full 'cabsusp-ctl: stdout: No space left on device'
  rm -f full.$$
else
  echo "skip stdout-full: mknod needs root"
fi
printf '%b' "$input" | "$ctl" >&- 2>err.$$
stdout_fails $? stdout-closed 'cabsusp-ctl: stdout: Bad file descriptor'
rm -f out.$$ err.$$
echo "$fails failed"
[ "$fails" -eq 0 ]
