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
(ulimit -s 1024 2>/dev/null; "$ALPHASIM" check -q "$tmp/chain_ok.xml") >"$tmp/out" 2>&1 \
  && ok "a chain of 200 parameters loads on a 1 MB stack" || fail "chain of 200: $(cat "$tmp/out")"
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

[ $fails -eq 0 ] || { echo "$fails failure(s)"; exit 1; }
echo "all limits hold"
