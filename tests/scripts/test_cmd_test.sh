#!/bin/sh
# test_cmd_test.sh: `alphasim test` from the shell on tests/proc/toy_vehicle.xml: the tables,
# the JSON document, --series files, --vintage; bad input (a cycle with non-increasing time,
# an unknown fuel, a diagram without a test_meter or without the 'cycle' parameter, an unknown
# test, --audit without an energy_audit block): exit 2, one message, nothing on stdout, no
# series file left behind.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
veh=$top_srcdir/tests/proc/toy_vehicle.xml
data=$top_srcdir/data

# the default: FTP, HWFET, US06, combined, audits
"$ALPHASIM" test "$veh" --data "$data" >"$tmp/out" 2>"$tmp/err" || fail "default run: $(cat "$tmp/err")"
for want in 'FTP-75' 'HWFET' 'US06' 'combined: 55 % FTP / 45 % HWFET' \
    '---- Energy Audit Report: FTP-75 ----' '---- Energy Audit Report: US06 ----' \
    'cold start (vintage present, paper Table 6): bag 1 fuel +15.0 %, bag 2 fuel +2.5 %' \
    'Energy Conservation                      =       100.000 %'; do
  grep -qF -- "$want" "$tmp/out" && ok "default output has '$want'" || fail "no '$want' in output"
done
# bag 1: 3.5910 mi of trace + 5 mph for 3 s = 3.5952 mi; 3 s outside the tolerance
grep -q '^  distance \[mi\] *3\.5952 *3\.8594 *3\.5952 ' "$tmp/out" && ok "FTP bag distances" \
  || fail "FTP distances: $(grep '^  distance' "$tmp/out" | head -1)"
grep -q '^  outside speed tolerance \[s\] *3\.00 *0\.00 *3\.00 *6\.00' "$tmp/out" \
  && ok "tolerance band per bag" || fail "band: $(grep 'outside speed' "$tmp/out" | head -1)"
grep -q 'performance' "$tmp/out" && fail "performance run without --cycle perf" || ok "no perf by default"
[ -s "$tmp/err" ] && fail "stderr not empty: $(cat "$tmp/err")" || ok "quiet stderr"

# the vintage the vehicle declares (its test_meter's parameter) sets the cold start; --vintage
# overrides it
"$ALPHASIM" test "$veh" --data "$data" --cycle ftp --set meter_vintage=future >"$tmp/v.out" \
  2>"$tmp/err" || fail "vehicle vintage: $(cat "$tmp/err")"
grep -qF 'cold start (vintage future, paper Table 6): bag 1 fuel +11.0 %, bag 2 fuel +0.0 %' \
  "$tmp/v.out" && ok "the vehicle's vintage" || fail "vehicle vintage: $(grep 'cold' "$tmp/v.out")"
"$ALPHASIM" test "$veh" --data "$data" --cycle ftp --set meter_vintage=future --vintage past \
  >"$tmp/v.out" 2>"$tmp/err" || fail "--vintage past: $(cat "$tmp/err")"
grep -qF 'cold start (vintage past, paper Table 6): bag 1 fuel +17.0 %' "$tmp/v.out" \
  && ok "--vintage overrides the vehicle's" || fail "override: $(grep 'cold' "$tmp/v.out")"

# JSON, every test, the future vintage
"$ALPHASIM" test "$veh" --data "$data" --cycle all --json --vintage future >"$tmp/j.json" 2>"$tmp/err" \
  || fail "--json run: $(cat "$tmp/err")"
if command -v python3 >/dev/null 2>&1; then
  python3 - "$tmp/j.json" <<'PY' && ok "JSON parses and holds the hand values" || fail "JSON content"
import json, sys
d = json.load(open(sys.argv[1]))
t = d["tests"]
assert d["format"] == "alphasim-test/1"
assert d["fuel"]["name"] == "tier2_cert" and abs(d["fuel"]["cfr_co2_g_per_gal"] - 8887) < 9
assert d["cold_start"] == {"vintage": "future", "bag1_pct": 11, "bag2_pct": 0, "simulated": False}
b = t["ftp"]["phases"]
assert [p["name"] for p in b] == ["bag1", "bag2", "bag3"]
assert abs(b[0]["distance_mi"] - (3.591 + 15 / 3600)) < 6e-4
assert abs(b[0]["fuel_simulated_g"] - 25 * b[0]["distance_mi"]) < 1e-6
assert abs(b[0]["cold_start_adj_pct"] - 11) < 1e-9 and b[1]["cold_start_adj_pct"] == 0
assert b[0]["upshifts"] == 1 and b[1]["downshifts"] == 1
assert t["ftp"]["audit"]["runs"] == 2 and "pump" in t["ftp"]["audit"]["inputs_not_wired"]
assert [p["name"] for p in t["us06"]["phases"]] == ["city", "highway"]
assert t["us06"]["phases"][0]["segments_s"] == [[0, 130], [495, 600]]
assert d["combined"]["co2_g_per_mi"] > 0
c = d["combined"]; f = t["ftp"]["weighted"]; h = t["hwfet"]["weighted"]
assert abs(c["co2_g_per_mi"] - (0.55 * f["co2_g_per_mi"] + 0.45 * h["co2_g_per_mi"])) < 1e-6
assert "performance_sum_s" in t["perf"]
PY
else
  grep -q '"format": "alphasim-test/1"' "$tmp/j.json" && ok "JSON (python3 missing: not parsed)" \
    || fail "JSON format key"
fi

# the battery's net energy change is reported, and flagged beyond SAE J1711's 1 %: a half-charged
# battery takes up charge over the HWFET
camry=$top_srcdir/diagrams/vehicles/camry_2018.xml
"$ALPHASIM" test "$camry" --data "$data" --cycle hwfet --set battery_SOC0=0.5 >"$tmp/nec.out" \
  2>"$tmp/err" || fail "NEC run: $(cat "$tmp/err")"
grep -q 'battery net energy change: +[0-9.]* kJ, +1\.[0-9]* % of the fuel energy; results are not corrected for it (above the 1 %' \
  "$tmp/nec.out" && ok "battery net energy change flagged" || fail "NEC: $(grep battery "$tmp/nec.out")"
"$ALPHASIM" test "$camry" --data "$data" --cycle hwfet --json --set battery_SOC0=0.5 >"$tmp/nec.json" 2>&1
grep -q '"battery_net_energy_change_pct_of_fuel": 1\.' "$tmp/nec.json" \
  && ok "NEC in JSON" || fail "NEC not in JSON"

# --plots: the default vehicle's pictures of each run, drawn from its series in the same place
mkdir "$tmp/plots"
"$ALPHASIM" test "$top_srcdir/diagrams/vehicles/camry_2018.xml" --data "$data" --cycle hwfet \
  --plots "$tmp/plots" >/dev/null 2>"$tmp/err" || fail "--plots run: $(cat "$tmp/err")"
[ "$(ls "$tmp/plots" | tr '\n' ' ')" = \
  "hwfet.csv hwfet_fuel.png hwfet_gear.png hwfet_operating.png hwfet_speed.png " ] \
  && ok "--plots files" || fail "--plots files: $(ls "$tmp/plots")"
for f in "$tmp"/plots/*.png; do
  [ "$(head -c 4 "$f" | od -An -c | tr -d ' ')" = '211PNG' ] || fail "not a PNG: $f"
done
# a missing --plots directory is made; a failing command leaves none behind; a file is refused
"$ALPHASIM" test "$top_srcdir/diagrams/vehicles/camry_2018.xml" --data "$data" --cycle hwfet \
  --plots "$tmp/newplots" >/dev/null 2>"$tmp/err" && [ -s "$tmp/newplots/hwfet_speed.png" ] \
  && ok "--plots makes a missing directory" || fail "--plots new dir: $(cat "$tmp/err")"
"$ALPHASIM" test "$top_srcdir/diagrams/vehicles/camry_2018.xml" --data "$data" --cycle hwfet \
  --plots "$tmp/failplots" --set nosuch=1 >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -e "$tmp/failplots" ] && [ ! -s "$tmp/out" ] \
  && ok "--plots: a failed run leaves no directory" || fail "--plots failed run: $(ls -d "$tmp/failplots" 2>&1) $(cat "$tmp/err")"
: >"$tmp/afile"
"$ALPHASIM" test "$veh" --data "$data" --plots "$tmp/afile" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q 'not a directory' "$tmp/err" && [ ! -s "$tmp/out" ] \
  && ok "--plots onto a file: exit 2" || fail "--plots file: $(cat "$tmp/err")"

# --cycle FILE.csv: any speed trace, the same table; JSON key 'cycle'; the series named after it
# (and never over it); bad traces refused before anything runs
camry=$top_srcdir/diagrams/vehicles/camry_2018.xml
awk 'BEGIN { print "time[s],speed[km/h]"; for (t = 0; t <= 200; t++) print t "," (t < 100 ? t * 0.6 : t < 180 ? 60 : 60 - (t - 180) * 3) }' >"$tmp/trace.csv"
"$ALPHASIM" test "$camry" --data "$data" --cycle "$tmp/trace.csv" --json >"$tmp/tr.json" 2>"$tmp/err" \
  || fail "--cycle FILE: $(cat "$tmp/err")"
python3 - "$tmp/tr.json" <<'PY' && ok "--cycle FILE.csv: one run over the trace, its distance, JSON key 'cycle'" || fail "--cycle FILE json: $(head -c 400 "$tmp/tr.json")"
import json, sys
d = json.load(open(sys.argv[1]))
c = d["tests"]["cycle"]
assert c["title"] == "trace" and len(c["phases"]) == 1, c["title"]
# 0.6 t km/h for 100 s, 60 km/h for 80 s, down to 0 over 20 s: 0.8333 + 1.3333 + 0.1667 km
want = (0.5 * 60 * 100 + 60 * 80 + 0.5 * 60 * 20) / 3600 / 1.609344
assert abs(c["phases"][0]["target_distance_mi"] - want) < 0.002 * want, (c["phases"][0]["target_distance_mi"], want)
assert abs(c["phases"][0]["distance_mi"] / want - 1) < 0.01
assert 100 < c["weighted"]["co2_g_per_mi"] < 400
assert any(x["path"].endswith("trace.csv") for x in d["inputs"])
PY
mkdir "$tmp/trs"
"$ALPHASIM" test "$camry" --data "$data" --cycle "$tmp/trace.csv" --series "$tmp/trs" >/dev/null 2>"$tmp/err" \
  && [ -s "$tmp/trs/trace.csv" ] && ok "--cycle FILE --series: DIR/<trace name>.csv" || fail "--cycle series: $(ls "$tmp/trs") $(cat "$tmp/err")"
cp "$tmp/trace.csv" "$tmp/trs/trace.csv"
"$ALPHASIM" test "$camry" --data "$data" --cycle "$tmp/trs/trace.csv" --series "$tmp/trs" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "an input of this command" "$tmp/err" && cmp -s "$tmp/trace.csv" "$tmp/trs/trace.csv" \
  && ok "--cycle FILE --series never writes over the trace" || fail "series over the trace: $(cat "$tmp/err")"
printf 'time[s],speed[mph]\n0,0\n5,x\n' >"$tmp/badtrace.csv"
"$ALPHASIM" test "$camry" --data "$data" --cycle "$tmp/badtrace.csv" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q "badtrace.csv:3: column 2 (speed\[mph\]): not a number 'x'" "$tmp/err" \
  && ok "--cycle with a bad trace: file, row and column" || fail "bad trace: $(cat "$tmp/err")"
"$ALPHASIM" test "$camry" --data "$data" --cycle "$tmp/trace.csv,$tmp/badtrace.csv" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "one speed trace at a time" "$tmp/err" && ok "--cycle with two traces refused" \
  || fail "two traces: $(cat "$tmp/err")"

# --series: one CSV per run, the diagram's logs, nothing temporary left
mkdir "$tmp/series"
"$ALPHASIM" test "$veh" --data "$data" --cycle ftp --series "$tmp/series" >/dev/null 2>"$tmp/err" \
  || fail "--series run: $(cat "$tmp/err")"
[ "$(ls "$tmp/series" | tr '\n' ' ')" = "ftp_bag3.csv ftp_bags12.csv " ] \
  && ok "series files" || fail "series files: $(ls "$tmp/series")"
head -1 "$tmp/series/ftp_bags12.csv" | grep -qx 'time\[s\],v_target\[mph\],v\[mph\],x\[mi\],m_fuel\[g\]' \
  && ok "series header" || fail "series header: $(head -1 "$tmp/series/ftp_bags12.csv")"
tail -1 "$tmp/series/ftp_bag3.csv" | grep -q '^506,' && ok "bag 3 run ends 1 s after 505 s" \
  || fail "bag 3 series end: $(tail -1 "$tmp/series/ftp_bag3.csv")"

# bad input: exit 2, one line on stderr containing $2, nothing on stdout
expect_error() {
  what=$1; text=$2; shift 2
  "$@" >"$tmp/o" 2>"$tmp/e"
  rc=$?
  if [ $rc -ne 2 ]; then fail "$what: exit $rc, expected 2 ($(cat "$tmp/e"))"
  elif [ -s "$tmp/o" ]; then fail "$what: output on stdout"
  elif [ "$(wc -l <"$tmp/e")" -ne 1 ]; then fail "$what: $(wc -l <"$tmp/e") lines on stderr"
  elif ! grep -qF -- "$text" "$tmp/e"; then fail "$what: message '$(cat "$tmp/e")' lacks '$text'"
  else ok "$what: $(cat "$tmp/e")"; fi
}
mkdir -p "$tmp/data/cycles" "$tmp/s2"
cp "$data/fuels.csv" "$data/cycles/hwfet_mph.csv" "$tmp/data/"
mv "$tmp/data/hwfet_mph.csv" "$tmp/data/cycles/"
printf 'time_s,speed_mph\n0,0\n1,2\n1,3\n600,0\n' >"$tmp/data/cycles/us06_mph.csv"
expect_error "cycle with non-increasing time" "us06_mph.csv:4: column 1 (time_s): not strictly increasing" \
  "$ALPHASIM" test "$veh" --data "$tmp/data" --cycle hwfet,us06 --series "$tmp/s2"
[ -z "$(ls -A "$tmp/s2")" ] && ok "no series file after a failed test" || fail "left: $(ls -A "$tmp/s2")"
expect_error "unknown fuel" "unknown fuel 'e85' (the file has: tier2_cert, cfr_appendix_ii)" \
  "$ALPHASIM" test "$veh" --data "$data" --fuel e85
cat >"$tmp/nometer.xml" <<XML
<diagram name="nometer" format="1">
  <param name="cycle" value="$data/cycles/hwfet_mph.csv"/>
  <block name="trace" type="timeseries"><param name="file" ref="cycle"/><param name="columns" value="speed"/></block>
  <block name="x" type="integrator"/>
  <wire from="trace.speed" to="x"/>
</diagram>
XML
expect_error "no test_meter" "nometer.xml: the vehicle diagram has no test_meter block" \
  "$ALPHASIM" test "$tmp/nometer.xml" --data "$data" --cycle hwfet
sed 's/<param name="cycle" value="\([^"]*\)"\/>/<param name="route" value="\1"\/>/; s/ref="cycle"/ref="route"/' \
  "$tmp/nometer.xml" >"$tmp/nocycle.xml"
expect_error "no cycle parameter" "has no root parameter 'cycle'" \
  "$ALPHASIM" test "$tmp/nocycle.xml" --data "$data" --cycle hwfet
expect_error "unknown test" "--cycle: unknown test 'wltp'" \
  "$ALPHASIM" test "$veh" --data "$data" --cycle ftp,wltp
expect_error "missing --series directory" "--series $tmp/none: not a directory" \
  "$ALPHASIM" test "$veh" --data "$data" --series "$tmp/none"
sed '/type="energy_audit"/d; / to="audit\./d; s/ audit\.engine//' "$veh" >"$tmp/noaudit.xml"
sed -i "s|\.\./\.\./data|$data|" "$tmp/noaudit.xml"
expect_error "--audit without an energy_audit block" "no energy_audit block" \
  "$ALPHASIM" test "$tmp/noaudit.xml" --data "$data" --cycle hwfet --audit
"$ALPHASIM" test "$tmp/noaudit.xml" --data "$data" --cycle hwfet >"$tmp/o" 2>&1 \
  && ! grep -q 'Energy Audit' "$tmp/o" && ok "no audit block: results without an audit" \
  || fail "vehicle without audit: $(cat "$tmp/o")"

[ $fails -eq 0 ] && echo "PASS: alphasim test" || echo "$fails failures"
[ $fails -eq 0 ]
