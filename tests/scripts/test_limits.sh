#!/bin/sh
# test_limits.sh: the input limits of doc/security.md on hostile diagrams generated here (too
# large to commit): recursion depth (expressions, units, parameter chains), DTDs however they
# are hidden, load time linear in the number of parameters, the step and log-size budgets.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
check_error="$top_srcdir/tests/scripts/check-error.sh"
# the stack the deepest evaluations must fit: 1 MiB (configure's TEST_STACK_KB; a sanitized
# build, whose frames are several times larger, gets the default 8 MiB)
stack_kb=${TEST_STACK_KB:-1024}

# Run the generated error case $1 through check-error.sh (exit 2, one FILE:LINE line, for both
# check and run), within a time limit: a crash, a hang or another message fails.
error_case() {
  if timeout 20 sh "$check_error" "$1" >"$tmp/out" 2>&1; then
    ok "$(basename "$1"): $(cut -c1-160 "$tmp/out")"
  else
    fail "$(basename "$1"): $(head -c 600 "$tmp/out")"
  fi
}

# ---- recursion depth ----------------------------------------------------------------------
# 150,016 '^' in a right-associative chain (built by doubling: awk appends copy the string)
awk 'BEGIN {
  print "<!-- expect: :3: expression nested too deeply -->"
  print "<diagram name=\"x\" format=\"1\">"
  p = "1^"; for (k = 1; k <= 17; k++) { p = p p; q[k] = p }   # q[k]: 2^k links
  s = q[17] q[14] q[11] q[9] "1"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"" s "\"/></block>"
  print "</diagram>" }' >"$tmp/power_chain.xml"
error_case "$tmp/power_chain.xml"

# a unit nested 300,000 parentheses deep, on a block parameter, a diagram parameter and a <log>
awk 'BEGIN { o = "("; c = ")"
  for (k = 1; k <= 18; k++) { o = o o; c = c c; O[k] = o; C[k] = c }   # 2^k each
  o = O[18] O[15] O[12] O[10]; c = C[18] C[15] C[12] C[10]           # 300,032 levels
  u = o "m" c
  print "<!-- expect: :3: unit nested too deeply -->" > "'"$tmp"'/unit_block.xml"
  print "<diagram name=\"x\" format=\"1\">" > "'"$tmp"'/unit_block.xml"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"1\" unit=\"" u "\"/></block>" > "'"$tmp"'/unit_block.xml"
  print "</diagram>" > "'"$tmp"'/unit_block.xml"
  print "<!-- expect: :3: unit nested too deeply -->" > "'"$tmp"'/unit_param.xml"
  print "<diagram name=\"x\" format=\"1\">" > "'"$tmp"'/unit_param.xml"
  print "  <param name=\"p\" value=\"1\" unit=\"" u "\"/>" > "'"$tmp"'/unit_param.xml"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"p\"/></block>" > "'"$tmp"'/unit_param.xml"
  print "</diagram>" > "'"$tmp"'/unit_param.xml"
  print "<!-- expect: :4: unit nested too deeply -->" > "'"$tmp"'/unit_log.xml"
  print "<diagram name=\"x\" format=\"1\">" > "'"$tmp"'/unit_log.xml"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"1\"/></block>" > "'"$tmp"'/unit_log.xml"
  print "  <log signal=\"c\" unit=\"" u "\"/>" > "'"$tmp"'/unit_log.xml"
  print "</diagram>" > "'"$tmp"'/unit_log.xml" }'
for f in unit_block unit_param unit_log; do error_case "$tmp/$f.xml"; done

# 4,000 parameters defined through each other, by expression (p0 = 2*p1) and by ref; the
# error names the parameter where the chain passed the limit (256 links below p0)
for kind in value ref; do
  awk -v kind=$kind 'BEGIN {
    n = 4000; first = 3; line = first + 256 + (kind == "ref")
    print "<!-- expect: :" line ": parameters nested too deeply -->"
    print "<diagram name=\"x\" format=\"1\">"
    for (i = 0; i < n; i++)
      if (kind == "ref") print "  <param name=\"p" i "\" ref=\"p" i + 1 "\"/>"
      else print "  <param name=\"p" i "\" value=\"2*p" i + 1 "\"/>"
    print "  <param name=\"p" n "\" value=\"1\"/>"
    print "  <block name=\"c\" type=\"constant\"><param name=\"value\" " kind "=\"p0\"/></block>"
    print "</diagram>" }' >"$tmp/chain_$kind.xml"
  error_case "$tmp/chain_$kind.xml"
done
# a chain of 200 links is within the limit, even on a 1 MB stack
awk 'BEGIN { n = 200; print "<diagram name=\"x\" format=\"1\">"
  for (i = 0; i < n; i++) print "  <param name=\"p" i "\" value=\"1+p" i + 1 "\"/>"
  print "  <param name=\"p" n "\" value=\"1\"/>"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"p0\"/></block>"
  print "</diagram>" }' >"$tmp/chain_ok.xml"
(ulimit -s "$stack_kb" 2>/dev/null; "$ALPHASIM" check -q "$tmp/chain_ok.xml") >"$tmp/out" 2>&1 \
  && ok "a chain of 200 parameters loads on a $stack_kb KiB stack" || fail "chain of 200: $(cat "$tmp/out")"
# the expressions along a chain are bounded in all: 250 links of 60 parentheses each (15,000
# levels) overflowed the stack; the limit (1,024 levels) is reached at the 17th link
awk 'BEGIN { n = 250; o = ""; c = ""; for (k = 0; k < 60; k++) { o = o "("; c = c ")" }
  print "<!-- expect: :19: expression nested too deeply (with the expressions of the parameters -->"
  print "<diagram name=\"x\" format=\"1\">"
  for (i = 0; i < n; i++) print "  <param name=\"p" i "\" value=\"" o "p" i + 1 c "\"/>"
  print "  <param name=\"p" n "\" value=\"1\"/>"
  print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"p0\"/></block>"
  print "</diagram>" }' >"$tmp/chain_nested.xml"
error_case "$tmp/chain_nested.xml"
# within the limits, the deepest evaluations fit a 1 MB stack: 250 links of 'sqrt([p])' (4
# levels each, 1,000 in all) and 15 links of 31 'sqrt([' (63 levels each)
for spec in "250 1" "15 31"; do
  set -- $spec
  awk -v n=$1 -v d=$2 'BEGIN { o = ""; c = ""; for (k = 0; k < d; k++) { o = o "sqrt(["; c = c "])" }
    print "<diagram name=\"x\" format=\"1\">"
    for (i = 0; i < n; i++) print "  <param name=\"p" i "\" value=\"" o "p" i + 1 c "\"/>"
    print "  <param name=\"p" n "\" value=\"1\"/>"
    print "  <block name=\"c\" type=\"constant\"><param name=\"value\" value=\"p0\"/></block>"
    print "</diagram>" }' >"$tmp/deep_ok.xml"
  (ulimit -s "$stack_kb" 2>/dev/null; "$ALPHASIM" check -q "$tmp/deep_ok.xml") >"$tmp/out" 2>&1 \
    && ok "$1 links of $2 nested calls load on a $stack_kb KiB stack" \
    || fail "$1 links of $2 nested calls: $(head -c 300 "$tmp/out")"
done
# a string parameter reached through a long chain of refs
awk 'BEGIN { n = 300; print "<!-- expect: :" 3 + 257 ": parameters nested too deeply -->"
  print "<diagram name=\"x\" format=\"1\">"
  for (i = 0; i < n; i++) print "  <param name=\"p" i "\" ref=\"p" i + 1 "\"/>"
  print "  <param name=\"p" n "\" value=\"x\"/>"
  print "  <block name=\"c\" type=\"log\"><param name=\"as\" ref=\"p0\"/></block>"
  print "  <block name=\"k\" type=\"constant\"><param name=\"value\" value=\"1\"/></block>"
  print "  <wire from=\"k\" to=\"c\"/>"
  print "</diagram>" }' >"$tmp/chain_text.xml"
error_case "$tmp/chain_text.xml"

# ---- load time is linear in the number of parameters -------------------------------------
# N diagram parameters (each defined through an earlier one) used by 100 blocks: the duplicate
# checks and the name lookups scanned every earlier name, so 4 times the parameters took 16
# times as long (100,000 took 30 s). Compare the CPU time of loads of 10,000 and 40,000:
# about 4 times is linear; fail at 9 times (a margin for noise, below the quadratic 16), unless
# 40,000 took under 0.25 s (too fast to be quadratic: that took 1.85 s; the clock ticks at 10 ms).
params() { # N FILE
  awk -v n=$1 'BEGIN { print "<diagram name=\"x\" format=\"1\">"
    print "  <param name=\"p0\" value=\"1\"/>"
    for (i = 1; i < n; i++) print "  <param name=\"p" i "\" value=\"1+p" int(i / 2) "\"/>"
    for (k = 0; k < 100; k++)
      print "  <block name=\"c" k "\" type=\"constant\"><param name=\"value\" value=\"p" n - 1 - k "\"/></block>"
    print "</diagram>" }' >"$2"
}
# CPU seconds (user + system) of this shell's children so far into cpu: `times` must run in
# this shell (a $(...) subshell has children of its own), second line
child_cpu() { # sets cpu
  times >"$tmp/times"
  cpu=$(awk 'NR == 2 { gsub(/[ms]/, " "); print $1 * 60 + $2 + $3 * 60 + $4 }' "$tmp/times")
}
params 10000 "$tmp/params1.xml"
params 40000 "$tmp/params4.xml"
child_cpu; c0=$cpu
timeout 60 "$ALPHASIM" run -q "$tmp/params1.xml" --stop 0 >"$tmp/out" 2>&1 || fail "10,000 parameters: $(head -c 300 "$tmp/out")"
child_cpu; c1=$cpu
timeout 60 "$ALPHASIM" run -q "$tmp/params4.xml" --stop 0 >"$tmp/out" 2>&1 || fail "40,000 parameters: $(head -c 300 "$tmp/out")"
child_cpu; c2=$cpu
verdict=$(awk -v a="$c0" -v b="$c1" -v c="$c2" 'BEGIN {
  t1 = b - a; t4 = c - b; if (t1 < 0.01) t1 = 0.01   # the clock ticks at 10 ms
  r = t4 / t1; printf "%s %.2f s and %.2f s: %.1f times\n", (r < 9 || t4 < 0.25 ? "ok" : "bad"), t1, t4, r }')
case $verdict in
  ok*) ok "load time linear: 10,000 and 40,000 parameters in ${verdict#ok }" ;;
  *) fail "load time not linear: 10,000 and 40,000 parameters in ${verdict#bad }" ;;
esac
awk 'BEGIN { n = 20000; print "<!-- expect: :" n + 4 ": parameter \x27q5\x27 set twice -->"
  print "<diagram name=\"x\" format=\"1\">"
  print "  <block name=\"c\" type=\"constant\">"
  for (i = 0; i < n; i++) print "    <param name=\"q" i "\" value=\"1\"/>"
  print "    <param name=\"q5\" value=\"1\"/>"
  print "  </block>"
  print "</diagram>" }' >"$tmp/block_params.xml"
error_case "$tmp/block_params.xml"

# ---- DTDs are refused from the parse, however the text hides them ------------------------
# refused: exit 2, one line naming FILE:LINE and DTDs, within a few seconds (timeout: a billion
# laughs that got through would keep libxml2 busy for minutes)
dtd_refused() { # FILE LINE WHAT
  timeout 10 "$ALPHASIM" check "$1" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
     grep -q "^$1:$2: DTDs (<!DOCTYPE>) are not allowed" "$tmp/err"; then
    ok "$3: $(cat "$tmp/err")"
  else
    fail "$3: status $rc: $(head -c 300 "$tmp/err")"
  fi
}
# a billion laughs (10 entities of 10 references each) behind a processing instruction
# holding "<!--", which the old text scan took for the start of a comment
{ echo '<?xml version="1.0"?>'
  echo '<?note <!-- ?>'
  echo '<!DOCTYPE diagram ['
  echo '  <!ENTITY a0 "ha">'
  i=1; while [ $i -le 10 ]; do
    p=$((i - 1)); printf '  <!ENTITY a%d "' $i
    k=0; while [ $k -lt 10 ]; do printf '&a%d;' $p; k=$((k + 1)); done; echo '">'
    i=$((i + 1))
  done
  echo ']>'
  echo '<diagram name="x" format="1"><block name="c" type="log"><param name="as" value="&a10;"/></block>'
  echo '<block name="k" type="constant"><param name="value" value="1"/></block><wire from="k" to="c"/></diagram>'
  echo '<!-- -->'; } >"$tmp/laughs.xml"
dtd_refused "$tmp/laughs.xml" 3 "billion laughs behind a processing instruction"
# the same DOCTYPE in UTF-7, where "<" is written "+ADw-"
printf '<?xml version="1.0" encoding="UTF-7"?>\n+ADw-!DOCTYPE diagram +AFs- +ADw-!ENTITY v "3"+AD4- +AF0-+AD4-\n<diagram name="x" format="1"><block name="c" type="constant"><param name="value" value="&v;"/></block></diagram>\n' >"$tmp/utf7.xml"
dtd_refused "$tmp/utf7.xml" 2 "DOCTYPE in UTF-7"
# an external subset alone
printf '<?xml version="1.0"?>\n<!DOCTYPE diagram SYSTEM "file:///etc/passwd">\n<diagram format="1"/>\n' >"$tmp/ext.xml"
dtd_refused "$tmp/ext.xml" 2 "external DTD"
# UTF-16 text is refused before parsing (diagrams are UTF-8)
if command -v iconv >/dev/null 2>&1; then
  printf '<?xml version="1.0" encoding="UTF-16"?>\n<!DOCTYPE d [<!ENTITY v "3">]>\n<diagram format="1"/>\n' |
    iconv -f UTF-8 -t UTF-16 >"$tmp/utf16.xml"
  "$ALPHASIM" check "$tmp/utf16.xml" >/dev/null 2>"$tmp/err"
  [ $? -eq 2 ] && grep -q "UTF-8" "$tmp/err" && ok "UTF-16 refused: $(cat "$tmp/err")" \
    || fail "UTF-16: $(cat "$tmp/err")"
fi

# ---- step and log-size budgets ------------------------------------------------------------
# status, one stderr line holding TEXT, no output file and no temporary left in $tmp/run
budget_refused() { # WHAT TEXT COMMAND...
  what=$1 text=$2; shift 2
  rm -rf "$tmp/run"; mkdir "$tmp/run"
  timeout 20 "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q -- "$text" "$tmp/err" &&
     [ -z "$(ls "$tmp/run")" ]; then
    ok "$what: $(cat "$tmp/err")"
  else
    fail "$what: status $rc, left: $(ls "$tmp/run"): $(head -c 300 "$tmp/err")"
  fi
}
cat >"$tmp/steps.xml" <<'XML'
<diagram name="s" format="1">
  <solver step="0.01" stop="10"/>
  <block name="c" type="constant"><param name="value" value="1.5"/></block>
  <block name="x" type="integrator"/>
  <wire from="c" to="x"/>
  <log signal="x"/>
</diagram>
XML
# 1,000 steps: within a budget of 1,000, refused by one of 999 (before any output is written)
"$ALPHASIM" run -q "$tmp/steps.xml" -o "$tmp/ok.csv" --max-steps 1000 \
  && [ "$(wc -l <"$tmp/ok.csv")" -eq 1002 ] && ok "1,000 steps within --max-steps 1000" \
  || fail "--max-steps 1000"
budget_refused "run --max-steps 999" "exceed the step budget of 999 steps" \
  "$ALPHASIM" run "$tmp/steps.xml" -o "$tmp/run/out.csv" --max-steps 999
budget_refused "check --max-steps 999" "exceed the step budget of 999 steps" \
  "$ALPHASIM" check "$tmp/steps.xml" --max-steps 999
# the default budget (1e8) refuses 1e10 steps before starting; --max-steps raises it
budget_refused "10^10 steps by default" "exceed the step budget of 100000000 steps" \
  "$ALPHASIM" run "$tmp/steps.xml" --stop 1e8 -o "$tmp/run/out.csv"
sed 's/stop="10"/stop="1e8"/' "$tmp/steps.xml" >"$tmp/steps_1e10.xml"
budget_refused "10^10 steps in the diagram" ":2: bad solver settings: 1e+10 steps" \
  "$ALPHASIM" check "$tmp/steps_1e10.xml"
"$ALPHASIM" check -q "$tmp/steps_1e10.xml" --max-steps 1e10 \
  && ok "check --max-steps 1e10 accepts 10^10 steps" || fail "check --max-steps 1e10"
budget_refused "--max-steps 0" "max-steps '0'" "$ALPHASIM" run "$tmp/steps.xml" --max-steps 0
budget_refused "--max-steps 2.5" "max-steps '2.5'" "$ALPHASIM" check "$tmp/steps.xml" --max-steps 2.5
# the procedures' runs have the budget too (refused at load, before the first cycle runs)
vehicle=$top_srcdir/diagrams/vehicles/camry_2018.xml
# a procedure's runs name the diagram (their times are the cycle's, not the command line's)
budget_refused "test --max-steps 1000" "camry_2018.xml: bad solver settings: .* exceed the step budget of 1000 steps" \
  "$ALPHASIM" test "$vehicle" --cycle hwfet --max-steps 1000 --data "$top_srcdir/data"
budget_refused "synth --max-steps 1000" "exceed the step budget of 1000 steps" \
  "$ALPHASIM" synth "$vehicle" --cycle udds --effect road_grade -o "$tmp/run/m.csv" \
  --max-steps 1000 --data "$top_srcdir/data"
# a log that grows past its budget stops the run: exit 2, the partial log removed, an existing
# file of that name left as it was
echo "old contents" >"$tmp/keep.csv"
budget_refused "--max-log-size 10K" "size budget of 10240 bytes" \
  "$ALPHASIM" run "$tmp/steps.xml" -o "$tmp/run/out.csv" --max-log-size 10K
"$ALPHASIM" run "$tmp/steps.xml" -o "$tmp/keep.csv" --max-log-size 10K 2>/dev/null
[ $? -eq 2 ] && [ "$(cat "$tmp/keep.csv")" = "old contents" ] && [ "$(ls "$tmp" | grep -c 'keep.csv.')" -eq 0 ] \
  && ok "a log over budget leaves an existing file untouched" || fail "log budget: existing file"
"$ALPHASIM" run -q "$tmp/steps.xml" -o "$tmp/big.csv" --max-log-size 1M \
  && [ "$(wc -l <"$tmp/big.csv")" -eq 1002 ] && ok "the same log within --max-log-size 1M" \
  || fail "--max-log-size 1M"
budget_refused "--max-log-size 12X" "max-log-size '12X'" "$ALPHASIM" run "$tmp/steps.xml" --max-log-size 12X

[ $fails -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "all limits hold"
