#!/usr/bin/env bash
# qsmf-sim's command line: results, files written, and clear errors with exit status 2 (1 for a
# broken budget).
set -uo pipefail
sim=$1 out=$2
rm -rf "$out" && mkdir -p "$out"
fail=0
expect() {  # expect STATUS REGEX -- command...
  local want=$1 re=$2; shift 3
  local got
  got=$("$@" 2>&1); local rc=$?
  if [[ $rc -ne $want ]]; then echo "FAIL (exit $rc, wanted $want): $*"; echo "$got" | head -5; fail=1; return; fi
  if ! grep -Eq -- "$re" <<<"$got"; then echo "FAIL (no /$re/): $*"; echo "$got" | head -5; fail=1; return; fi
  echo "ok: $*"
}
expect 0 'scenario NAME' -- "$sim" --help
expect 2 "^qsmf-sim: unknown option '--frobnicate' \(see --help\)$" -- "$sim" --frobnicate
expect 2 "^qsmf-sim: --out needs a value \(see --help\)$" -- "$sim" --out
expect 2 "no scenario 'nosuch' in .*known:.*ultrasonic-0cm" -- "$sim" --scenario nosuch
# Every missing option of --input in one message (issue 15). --F is not one: without it (and
# without a truth column) F and alpha are tuned from the input (issue 10).
expect 2 "^qsmf-sim: --input needs --T \(the sample period in seconds\) \(see --help\)$" -- "$sim" --input x.csv
expect 2 "^qsmf-sim: --input needs --T \(the sample period in seconds\) \(see --help\)$" -- "$sim" --input x.csv --F 10
expect 2 "^qsmf-sim: --input needs --T \(the sample period in seconds\) \(see --help\)$" -- "$sim" --input x.csv --truth-column v
expect 2 "cannot open input CSV" -- "$sim" --input x.csv --T 0.001
expect 2 "cannot open input CSV" -- "$sim" --input "$out/missing.csv" --T 0.001 --F 10
printf 'signal = set 1; hold 1\nT = abc\n' >"$out/bad.ini"
expect 2 "bad.ini:2: T: 'abc' is not a number" -- "$sim" --scenario "$out/bad.ini" --out "$out"
expect 0 'ultrasonic-0cm .*no echo reads 0 cm' -- "$sim" --list
expect 0 '^qsmf +F=200 alpha=4' -- "$sim" --quiet --scenario step --out "$out/step"
[[ -s $out/step/table.csv && -s $out/step/step.trace.csv && -s $out/step/meta.csv ]] || { echo "FAIL: step outputs missing"; fail=1; }
grep -q '^step,qsmf,' "$out/step/table.csv" || { echo "FAIL: table.csv has no qsmf row"; fail=1; }
# A user CSV with and without a truth column.
awk 'BEGIN { print "t,reading,true"; for (k = 0; k < 2000; ++k) { t = k * 0.001; x = (t >= 0.5) ? 2 : 0;
  n = (k % 97 == 0) ? 5 : 0; printf "%.3f,%.6f,%.6f\n", t, x + n, x } }' >"$out/user.csv"
expect 0 '^qsmf +F=400' -- "$sim" --quiet --input "$out/user.csv" --column reading --truth-column true --T 0.001 --F 400 --out "$out/user"
# Without a truth column and without --F, F and alpha come from the input alone (qsmf-tune).
expect 0 'F = [0-9.e+]+ \(qsmf-tune, from the input alone\)' -- "$sim" --quiet --input "$out/user.csv" --column reading --T 0.001 --out "$out/user2"
# The headline row is the tuner's choice then (no separate qsmf-tuned row).
grep -q '^user,qsmf,' "$out/user2/table.csv" || { echo "FAIL: table.csv has no qsmf row"; fail=1; }
grep -q '^user,qsmf-tuned,' "$out/user2/table.csv" && { echo "FAIL: a qsmf-tuned row beside the tuned qsmf"; fail=1; }
head -41 "$out/user.csv" >"$out/short.csv"  # 40 samples: below the tuner's floor of 50
expect 2 'no --F, and the input cannot be tuned: too few samples' -- "$sim" --quiet --input "$out/short.csv" --column reading --T 0.001 --out "$out/user4"
expect 0 '^median-3' -- "$sim" --quiet --input "$out/user.csv" --column reading --T 0.001 --F 400 --out "$out/user3"
grep -q '^user,qsmf-tuned,' "$out/user3/table.csv" || { echo "FAIL: with --F, no qsmf-tuned row"; fail=1; }
expect 2 "no column named 'nope'" -- "$sim" --input "$out/user.csv" --column nope --T 0.001 --F 1
# A NUL or control byte in a recording is refused naming file, line, column and the byte, escaped
# (issue 15: the cell "2<NUL>3" was read as 2 and scored).
printf 'a,b\n1,0\n2\0003,0\n4,0\n' >"$out/nul.csv"
expect 2 '^qsmf-sim: .*/nul\.csv:3:2: column .a.: control character \\x00 in .2\\x003.$' -- "$sim" --quiet --input "$out/nul.csv" --column a --T 0.01 --F 10 --out "$out/nul"
printf 'a,b\n1,0\n2,\033[31m\n' >"$out/esc.csv"
expect 2 '^qsmf-sim: .*/esc\.csv:3:3: column .b.: control character \\x1b in .\\x1b\[31m.$' -- "$sim" --quiet --input "$out/esc.csv" --column a --T 0.01 --F 10 --out "$out/esc"
printf 'a,b\r\n1,0\r\n2,0\r\n3,0\r\n' >"$out/crlf.csv"
expect 0 '^qsmf +F=10' -- "$sim" --quiet --input "$out/crlf.csv" --column a --T 0.01 --F 10 --out "$out/crlf"
# --budget names a broken budget (a budget of one cycle is broken by any real step).
printf 'qsmf double 100 1 3\nBWF double 40 1000000 1.01\n' >"$out/tight.txt"
expect 1 'qsmf double: p99 .* > 1 cycles' -- "$sim" --budget --budgets "$out/tight.txt" --samples 2000 --out "$out/b"
printf 'qsmf quadruple 1 1 1\n' >"$out/badbudget.txt"
expect 2 "badbudget.txt:1: unknown filter/policy 'qsmf quadruple'" -- "$sim" --budget --budgets "$out/badbudget.txt" --out "$out/b"
exit $fail
