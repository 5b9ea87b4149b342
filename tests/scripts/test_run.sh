#!/bin/sh
# test_run.sh: `alphasim run` from the shell: log requests (<log>, log sink, --log patterns,
# --log none), units in headers, decimation, --set/--stop overrides, atomic output (a failed run
# leaves an existing file untouched), and hostile inputs (deep nesting, huge files, entities).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }

cat >"$tmp/m.xml" <<'XML'
<diagram name="m" format="1">
  <solver step="0.5" stop="2"/>
  <param name="v" value="36" unit="km/h"/>
  <block name="speed" type="constant"><param name="value" value="v"/></block>
  <block name="dist" type="integrator"/>
  <block name="both" type="mux"/>
  <block name="sink" type="log"><param name="as" value="pos_km"/><param name="unit" value="km"/></block>
  <wire from="speed" to="dist.u both.u1"/>
  <wire from="dist" to="both.u2 sink"/>
  <log signal="speed" as="speed" unit="mph"/>
</diagram>
XML

# <log> with a unit, the log sink, header units, values converted
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/a.csv" || fail "run failed"
head -1 "$tmp/a.csv" | grep -qx 'time\[s\],speed\[mph\],pos_km\[km\]' \
  && ok "headers" || fail "headers: $(head -1 "$tmp/a.csv")"
[ "$(wc -l <"$tmp/a.csv")" -eq 6 ] && ok "5 rows" || fail "rows: $(wc -l <"$tmp/a.csv")"
# at t = 2 s: 10 m/s * 2 s = 0.02 km; 36 km/h = 22.369362920544 mph
tail -1 "$tmp/a.csv" | grep -q '^2,22.3693629205[0-9]*,0.02$' && ok "values in display units" \
  || fail "last row: $(tail -1 "$tmp/a.csv")"

# --log patterns add block outputs (vector columns get (i)); decimation
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/b.csv" --log 'bo*' --decimation 2 || fail "run --log"
head -1 "$tmp/b.csv" | grep -q 'both.y(1)\[-\],both.y(2)\[-\]' && ok "--log pattern, vector columns" \
  || fail "pattern header: $(head -1 "$tmp/b.csv")"
[ "$(wc -l <"$tmp/b.csv")" -eq 4 ] && ok "decimation 2: rows at 0, 1, 2 s" \
  || fail "decimation rows: $(wc -l <"$tmp/b.csv")"
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/c.csv" --log nothing_matches 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "matches no signal" "$tmp/err" && ok "--log matching nothing is an error" \
  || fail "--log nothing: $(cat "$tmp/err")"

# --log none: no log at all, no file
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/none.csv" --log none || fail "run --log none"
[ ! -e "$tmp/none.csv" ] && ok "--log none writes nothing" || fail "--log none wrote a file"

# alphasim help CMD is CMD --help; an option without its value says so (as every command does)
"$ALPHASIM" help run >"$tmp/h1" && "$ALPHASIM" run --help >"$tmp/h2" && cmp -s "$tmp/h1" "$tmp/h2" \
  && ok "alphasim help run" || fail "help run differs from run --help"
"$ALPHASIM" help nosuch >/dev/null 2>"$tmp/err"; [ $? -eq 2 ] && grep -q "unknown command 'nosuch'" "$tmp/err" \
  && ok "help of an unknown command" || fail "help nosuch: $(cat "$tmp/err")"
"$ALPHASIM" run "$tmp/m.xml" -o >/dev/null 2>"$tmp/err"; [ $? -eq 2 ] && grep -q "option '-o' needs a value" "$tmp/err" \
  && ok "run -o without a value" || fail "run -o: $(cat "$tmp/err")"

# --set and --stop
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/d.csv" --set 'v=72[km/h]' --stop 1 || fail "run --set"
tail -1 "$tmp/d.csv" | grep -q '^1,44.738725841[0-9]*,0.02$' && ok "--set and --stop" || fail "--set: $(tail -1 "$tmp/d.csv")"

# determinism: identical runs give identical files
"$ALPHASIM" run -q "$tmp/m.xml" -o "$tmp/a2.csv"
cmp -s "$tmp/a.csv" "$tmp/a2.csv" && ok "bit-identical reruns" || fail "reruns differ"

# a failing run leaves an existing output file as it was, and no temporary file
cp "$tmp/a.csv" "$tmp/keep.csv"
sed 's/<param name="v" value="36" unit="km\/h"\/>/<param name="v" value="36" unit="km\/hh"\/>/' \
  "$tmp/m.xml" >"$tmp/bad.xml"
"$ALPHASIM" run -q "$tmp/bad.xml" -o "$tmp/keep.csv" 2>"$tmp/err"
[ $? -eq 2 ] && cmp -s "$tmp/a.csv" "$tmp/keep.csv" && ok "failed run keeps the old file" \
  || fail "old file changed or wrong status"
ls "$tmp" | grep -q 'tmp\.' && fail "temporary file left: $(ls "$tmp")" || ok "no temporary files"
# a run-time failure (lookup extrapolation = error) also leaves nothing
cat >"$tmp/rt.xml" <<'XML'
<diagram name="rt" format="1"><solver step="0.5" stop="5"/>
  <block name="t" type="clock"/>
  <block name="map" type="lookup"><param name="bp1" value="[0 2]"/><param name="table" value="[0 1]"/>
    <param name="extrapolation" value="error"/></block>
  <wire from="t" to="map"/><log signal="map"/></diagram>
XML
"$ALPHASIM" run -q "$tmp/rt.xml" -o "$tmp/rt.csv" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -e "$tmp/rt.csv" ] && grep -q "rt.xml:3: block 'map' (lookup) at t=2.5 s" "$tmp/err" \
  && ok "run-time error: message, nothing written" || fail "run-time error: $(cat "$tmp/err")"

# hostile input: nesting depth is bounded (libxml2's limit), no crash
{ echo '<diagram format="1">'; i=0; while [ $i -lt 300 ]; do printf '<subsystem name="s%d">' $i; i=$((i+1)); done
  i=0; while [ $i -lt 300 ]; do printf '</subsystem>'; i=$((i+1)); done; echo '</diagram>'; } >"$tmp/deep.xml"
"$ALPHASIM" check "$tmp/deep.xml" >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 2 ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && ok "deep nesting refused: $(cat "$tmp/err" | cut -c1-100)" \
  || fail "deep nesting: status $rc: $(head -c 300 "$tmp/err")"
# a diagram file above the size limit is refused without being read
truncate -s 40M "$tmp/huge.xml"
"$ALPHASIM" check "$tmp/huge.xml" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "too large" "$tmp/err" && ok "huge file refused" || fail "huge: $(cat "$tmp/err")"
# an external entity cannot be declared (no DTDs at all), so no file is read
printf '<?xml version="1.0"?>\n<!DOCTYPE d SYSTEM "file:///etc/passwd">\n<diagram format="1"/>\n' >"$tmp/ext.xml"
"$ALPHASIM" check "$tmp/ext.xml" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "ext.xml:2: DTDs" "$tmp/err" && ok "external DTD refused" || fail "ext: $(cat "$tmp/err")"
# a subsystem src pointing at a non-XML file (here a directory) is an error, not a crash
printf '<diagram format="1"><subsystem name="s" src="."/></diagram>\n' >"$tmp/dir.xml"
"$ALPHASIM" check "$tmp/dir.xml" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && ok "directory as subsystem: $(cat "$tmp/err" | cut -c1-80)" || fail "dir: $(cat "$tmp/err")"

# usage errors
"$ALPHASIM" run >/dev/null 2>&1; [ $? -eq 2 ] && ok "no model: status 2" || fail "no model"
"$ALPHASIM" run "$tmp/m.xml" --bogus >/dev/null 2>&1; [ $? -eq 2 ] && ok "bad option: status 2" || fail "bad option"
# an option of run given to check names the option, not its argument
for opt in "--stop 5" "--stop=5" "-o x.csv"; do
  # shellcheck disable=SC2086
  "$ALPHASIM" check "$tmp/m.xml" $opt >/dev/null 2>"$tmp/err"
  [ $? -eq 2 ] && grep -q "option '${opt%%[ =]*}' is for 'alphasim run'" "$tmp/err" \
    && ok "check $opt: $(cat "$tmp/err")" || fail "check $opt: $(cat "$tmp/err")"
done
"$ALPHASIM" frobnicate >/dev/null 2>&1; [ $? -eq 2 ] && ok "unknown command: status 2" || fail "unknown command"
"$ALPHASIM" --version | grep -q '^alphasim ' && ok "--version" || fail "--version"

[ $fails -eq 0 ] || { echo "$fails failed"; exit 1; }
