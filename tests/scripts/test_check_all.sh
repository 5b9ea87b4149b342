#!/bin/sh
# test_check_all.sh: `alphasim check` reports every error of a diagram at once (in file order,
# at most 20, each once: what refers to a failed block is left out), with "did you mean" for
# near names and tidy paths; `run` still stops at the first.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

cat >"$tmp/m.xml" <<'XML'
<diagram name="x" format="1">
  <block name="c" type="constant"><param name="value" value="1"/></block>
  <block name="a" type="gain"><param name="kk" value="0.5"/></block>
  <block name="b" type="gainn"/>
  <block name="s" type="sum"/>
  <block name="i" type="integrator"/>
  <wire from="c" to="a"/>
  <wire from="a" to="b"/>
  <wire from="b" to="s.u1"/>
  <wire from="nosuch" to="s.u2"/>
  <wire from="c" to="i.nope"/>
  <log signal="s.y" unit="furlong"/>
</diagram>
XML
"$ALPHASIM" check "$tmp/m.xml" >"$tmp/out" 2>"$tmp/err"
rc=$?
cat >"$tmp/want" <<WANT
$tmp/m.xml:3: block 'a' (gain): unknown parameter 'kk' (parameters: k)
$tmp/m.xml:4: unknown block type 'gainn' (did you mean 'gain'?) (see 'alphasim blocks')
$tmp/m.xml:5: block 's' (sum): input 'u2' is not connected
$tmp/m.xml:10: unknown block 'nosuch' in 'nosuch'
$tmp/m.xml:11: block 'i' (integrator) has no input port 'nope' (inputs: u, reset)
$tmp/m.xml:12: <log>: unknown unit 'furlong'
alphasim check: 6 errors
WANT
[ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && cmp -s "$tmp/err" "$tmp/want" \
  && ok "check lists the 6 errors in file order (the wires of failed blocks, and the open input of a block wired to a port it lacks, left out)" \
  || { fail "check (exit $rc):"; diff "$tmp/want" "$tmp/err"; }
"$ALPHASIM" run "$tmp/m.xml" -o "$tmp/o.csv" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -q "unknown parameter 'kk'" "$tmp/err" \
  && [ ! -e "$tmp/o.csv" ] && ok "run stops at the first" || fail "run: $(cat "$tmp/err")"

# at most 20, and says there may be more
{
  echo '<diagram name="y" format="1">'
  i=1
  while [ $i -le 25 ]; do echo "  <block name=\"b$i\" type=\"nosuch_type\"/>"; i=$((i + 1)); done
  echo '</diagram>'
} >"$tmp/many.xml"
"$ALPHASIM" check "$tmp/many.xml" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && [ "$(grep -c "unknown block type 'nosuch_type'" "$tmp/err")" -eq 20 ] \
  && tail -n 1 "$tmp/err" | grep -qx 'alphasim check: 20 errors (more may follow once these are fixed)' \
  && ok "at most 20 errors, and a note that more may follow" || fail "cap: $(tail -n 2 "$tmp/err")"

# a vehicle whose shared electrical subsystem lost its alternator: every consequence at once,
# with the subsystem's path tidy (no vehicles/../subsystems/..)
cp -R "$top_srcdir/diagrams" "$tmp/d"
cp -R "$top_srcdir/data" "$tmp/data"
python3 - "$tmp/d/subsystems/electrical_conventional.xml" <<'PY'
import re, sys
p = sys.argv[1]
s = open(p).read()
s2 = re.sub(r'  <block name="alternator" type="alternator">.*?</block>\n', '', s, flags=re.S)
assert s2 != s
open(p, "w").write(s2)
PY
"$ALPHASIM" check "$tmp/d/vehicles/camry_2018.xml" >/dev/null 2>"$tmp/err"
rc=$?
n=$(grep -c "unknown block 'alternator'" "$tmp/err")
[ $rc -eq 2 ] && [ "$n" -ge 10 ] && grep -q "outport 'E_alternator' is not driven" "$tmp/err" \
  && grep -q "input 'u' is not connected" "$tmp/err" && ! grep -q '/\.\./' "$tmp/err" \
  && grep -q "^$tmp/d/subsystems/electrical_conventional.xml:" "$tmp/err" \
  && ! grep -q "did you mean 'E_alternator'" "$tmp/err" \
  && ok "a removed alternator: $n wires, the open inputs and outport in one check, tidy paths" \
  || fail "alternator (exit $rc): $(cat "$tmp/err")"

[ $fails -eq 0 ]
