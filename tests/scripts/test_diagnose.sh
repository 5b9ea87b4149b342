#!/bin/sh
# test_diagnose.sh: `alphasim synth` and `alphasim diagnose` from the shell: an effect the
# model does not declare is found and added (JSON, -o diagram that check/test/dot accept, the
# input untouched, its comments kept), noise alone adds nothing; every bad input gives exit 2,
# one message naming the file and row, and nothing written. The synthetic floors over the whole
# library are `make validate`'s (tests/validate/validate_diagnose.py, doc/validation.md).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
data=$top_srcdir/data
veh=$top_srcdir/diagrams/vehicles/camry_2018.xml
cyc=$top_srcdir/tests/diagnose/udds330_mph.csv
# a copy of the vehicle beside its subsystems, so that -o can be tested next to it
mkdir -p "$tmp/d/vehicles" && cp -R "$top_srcdir/diagrams/subsystems" "$tmp/d/" &&
  ln -s "$top_srcdir/data" "$tmp/data" && cp "$veh" "$tmp/d/vehicles/car.xml" || exit 99
car=$tmp/d/vehicles/car.xml
sum0=$(cksum <"$car")

# ---- an undeclared accessory load on a UDDS is found, calibrated, added (against the effects
# that compete with it most, to keep this quick; the whole library is make validate's) ----
"$ALPHASIM" synth "$car" --data "$data" --cycle udds --effect accessory_load --param P=400 \
  --noise 0.02 --lag 1.5 --seed 3 -o "$tmp/acc.csv" >"$tmp/synth.out" 2>"$tmp/err" \
  || fail "synth: $(cat "$tmp/err")"
"$ALPHASIM" synth "$car" --data "$data" --cycle "$cyc" -q -o "$tmp/short.csv" 2>"$tmp/err" \
  || fail "synth short: $(cat "$tmp/err")"
head -n 1 "$tmp/acc.csv" | grep -qx 'Time\[s\],Eng_FuelFlow_Direct_DI\[ccps\],Dyno_Spd\[mph\]' \
  && ok "synth writes the D3 layout" || fail "synth header: $(head -n 1 "$tmp/acc.csv")"
[ "$(wc -l <"$tmp/acc.csv")" -eq 1371 ] && [ "$(wc -l <"$tmp/short.csv")" -eq 332 ] \
  && ok "one row per second of the cycle" || fail "rows: $(wc -l <"$tmp/acc.csv")"
grep -q 'accessory_load against' "$tmp/synth.out" && ok "synth reports the effect's fuel change" \
  || fail "synth output: $(cat "$tmp/synth.out")"
"$ALPHASIM" diagnose "$car" "$tmp/acc.csv" --data "$data" --json -o "$tmp/d/vehicles/car_dx.xml" \
  --effects accessory_load,cold_start,tc_slip,road_grade,spin_loss \
  >"$tmp/acc.json" 2>"$tmp/err" || fail "diagnose: $(cat "$tmp/err")"
python3 - "$tmp/acc.json" "$tmp/synth.out" <<'PY' && ok "accessory_load named first, 300-500 W, error cut by 75 %" || fail "diagnose result: $(head -c 600 "$tmp/acc.json")"
import json, sys
d = json.load(open(sys.argv[1]))
a = d["added"]
assert a and a[0]["effect"] == "accessory_load", [x["effect"] for x in a]
assert 300 < a[0]["params"]["P"] < 500 and a[0]["units"]["P"] == "W", a[0]
b, f = d["before"]["fuel_error_pct"], d["after"]["fuel_error_pct"]
assert b < -2 and abs(f) < 0.25 * abs(b), (b, f)
assert d["after"]["fuel_rmse_gps"] < d["before"]["fuel_rmse_gps"]
for k in ("before", "after", "added", "rejected", "unexplained_pct", "validation", "diagram"):
    assert k in d, k
assert 0 < d["unexplained_pct"] < 100 and 0 < a[0]["explained_pct"] < 100
assert d["diagram"].endswith("car_dx.xml") and d["validation"] is None
assert len(d["rejected"]) == 5 - len(a) and all(r["reason"] for r in d["rejected"])
assert abs(d["tests"][0]["meter_lag_s"] - 1.5) < 0.2, d["tests"]
for s in (d["before"], d["after"]):
    assert [p["phase"] for p in s["phases"]] == ["bag1", "bag2"], s["phases"]
    assert len(s["modes"]) == 4 and len(s["speed_bands"]) == 5
PY
# candidates calibrated and re-simulated side by side give what one after the other gives
"$ALPHASIM" diagnose "$car" "$tmp/acc.csv" --data "$data" --json --jobs 1 \
  --effects accessory_load,cold_start,tc_slip,road_grade,spin_loss \
  >"$tmp/acc1.json" 2>"$tmp/err" || fail "diagnose --jobs 1: $(cat "$tmp/err")"
python3 - "$tmp/acc.json" "$tmp/acc1.json" <<'PY' && ok "--jobs 1 and --jobs 2 give the same result" || fail "results depend on --jobs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop("diagram"), b.pop("diagram")
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
[ "$(cksum <"$car")" = "$sum0" ] && ok "the input diagram is untouched" || fail "input changed"
dx=$tmp/d/vehicles/car_dx.xml
grep -q '<block name="accessory_load" type="accessory_load">' "$dx" && ok "-o holds the effect block" \
  || fail "no effect block in -o"
grep -q 'effects added by alphasim diagnose' "$dx" && ok "-o says what was added" || fail "no comment"
# every line of the input is still there, in order (comments and layout kept)
awk 'NR==FNR { want[++n] = $0; next } $0 == want[i + 1] { i++ } END { exit i == n ? 0 : 1 }' \
  "$car" "$dx" && ok "-o keeps every line of the input" || fail "-o lost input lines"
"$ALPHASIM" check "$dx" >/dev/null 2>"$tmp/err" && ok "check accepts -o" || fail "check: $(cat "$tmp/err")"
"$ALPHASIM" dot "$dx" -o "$tmp/dx.dot" 2>"$tmp/err" && grep -q 'effect' "$tmp/dx.dot" \
  && ok "dot draws -o and marks the effect" || fail "dot: $(cat "$tmp/err")"
"$ALPHASIM" test "$dx" --data "$data" --cycle hwfet --json >"$tmp/t.json" 2>"$tmp/err" \
  && ok "test runs -o" || fail "test: $(cat "$tmp/err")"
"$ALPHASIM" test "$car" --data "$data" --cycle hwfet --json >"$tmp/t0.json" 2>"$tmp/err"
python3 - "$tmp/t0.json" "$tmp/t.json" <<'PY' && ok "-o's accessory load raises HWFET fuel" || fail "HWFET fuel with the effect"
import json, sys
f0, f1 = (json.load(open(p))["tests"]["hwfet"]["total"]["fuel_g"] for p in sys.argv[1:])
assert 1.01 < f1 / f0 < 1.06, (f0, f1)
PY

# ---- two effects at once: a cold start takes part of an accessory load's share when it is
# added first; refitted with the accessory load in the next round, it gives it back (without
# the refit only cold_start was added) ----
"$ALPHASIM" synth "$car" --data "$data" --cycle udds --effect cold_start --param tau=114 \
  --param gain=0.3 --effect accessory_load --param P=300 --noise 0.02 --lag 1.5 --seed 5 \
  -q -o "$tmp/pair.csv" 2>"$tmp/err" || fail "synth pair: $(cat "$tmp/err")"
"$ALPHASIM" diagnose "$car" "$tmp/pair.csv" --data "$data" --json \
  --effects cold_start,accessory_load,road_grade,tc_slip,spin_loss \
  >"$tmp/pair.json" 2>"$tmp/err" || fail "diagnose pair: $(cat "$tmp/err")"
python3 - "$tmp/pair.json" <<'PY' && ok "both effects of a pair found, the first refitted" || fail "pair: $(head -c 600 "$tmp/pair.json")"
import json, sys
d = json.load(open(sys.argv[1]))
a = {x["effect"]: x for x in d["added"]}
assert list(a) == ["cold_start", "accessory_load"], list(a)
assert 100 < a["accessory_load"]["params"]["P"] < 450, a["accessory_load"]
assert abs(d["after"]["fuel_error_pct"]) < 0.25 * abs(d["before"]["fuel_error_pct"]), d["after"]
# each effect's fuel change is its own, and together they make the model's
tot = sum(x["fuel_change_pct"] for x in d["added"])
assert abs(tot - (d["after"]["fuel_error_pct"] - d["before"]["fuel_error_pct"])) < 0.05, tot
PY

# ---- the same with a slower cold start (tau 257 s): the first calibration's cold start takes
# a long decay that absorbs the accessory load's share, which no amplitude refit gives back;
# refitted at another shape with the accessory load, it does (before, only cold_start) ----
"$ALPHASIM" synth "$car" --data "$data" --cycle udds --effect cold_start --param tau=257 \
  --param gain=0.16 --effect accessory_load --param P=300 --noise 0.025 --noise-rel 0.015 \
  --lag 1.2 --seed 117 -q -o "$tmp/pair2.csv" 2>"$tmp/err" || fail "synth pair 2: $(cat "$tmp/err")"
"$ALPHASIM" diagnose "$car" "$tmp/pair2.csv" --data "$data" --json \
  --effects cold_start,accessory_load,road_grade,tc_slip,spin_loss \
  >"$tmp/pair2.json" 2>"$tmp/err" || fail "diagnose pair 2: $(cat "$tmp/err")"
python3 - "$tmp/pair2.json" <<'PY' && ok "both effects of a pair found, the first refitted at another shape" || fail "pair 2: $(head -c 600 "$tmp/pair2.json")"
import json, sys
d = json.load(open(sys.argv[1]))
a = {x["effect"]: x for x in d["added"]}
assert list(a) == ["cold_start", "accessory_load"], list(a)
assert 100 < a["accessory_load"]["params"]["P"] < 450, a["accessory_load"]
assert "tau" in a["cold_start"]["params"], a["cold_start"]  # decaying with time, as injected
assert abs(d["after"]["fuel_error_pct"]) < 0.25 * abs(d["before"]["fuel_error_pct"]), d["after"]
tot = sum(x["fuel_change_pct"] for x in d["added"])
assert abs(tot - (d["after"]["fuel_error_pct"] - d["before"]["fuel_error_pct"])) < 0.05, tot
PY

# ---- noise alone (a HWFET, with engine speed and gear): nothing added; the optional channels
# are compared ----
"$ALPHASIM" synth "$car" --data "$data" --cycle hwfet --noise 0.03 --noise-rel 0.02 --lag 0.8 \
  --seed 5 --channels -q -o "$tmp/null.csv" 2>"$tmp/err" || fail "synth null: $(cat "$tmp/err")"
head -n 1 "$tmp/null.csv" | grep -q ',Eng_Spd\[rpm\],Gear$' && ok "synth --channels" || fail "synth --channels header"
"$ALPHASIM" diagnose "$car" "$tmp/null.csv" --data "$data" --json >"$tmp/null.json" 2>"$tmp/err" \
  || fail "diagnose null: $(cat "$tmp/err")"
python3 - "$tmp/null.json" "$tmp/acc.json" <<'PY' && ok "noise only: nothing added; engine speed and gear compared" || fail "noise only: $(head -c 300 "$tmp/null.json")"
import json, sys
d = json.load(open(sys.argv[1]))
assert not d["added"], d["added"]
b = d["before"]
# the model's driver on the recognised nominal HWFET repeats the test's own drive: engine speed
# and gears as measured (learning from the measured speed left 48 rpm RMS)
assert b["engine_speed_rmse_rpm"] < 5 and b["gear_agreement_pct"] > 99.5, b
assert abs(b["fuel_error_pct"]) < 0.5, b
a = json.load(open(sys.argv[2]))["before"]
assert a["engine_speed_rmse_rpm"] is None and a["gear_agreement_pct"] is None
PY

# ---- bad input: exit 2, one line naming the file and row, nothing written ----
bad() { # bad NAME EXPECT-REGEX ARGS...
  name=$1 want=$2
  shift 2
  rm -f "$tmp/out.xml"
  "$ALPHASIM" diagnose "$@" >"$tmp/o" 2>"$tmp/e"
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <"$tmp/e")" -eq 1 ] && grep -Eq -- "$want" "$tmp/e" &&
     [ ! -s "$tmp/o" ] && [ ! -e "$tmp/out.xml" ]; then
    ok "$name: $(cat "$tmp/e")"
  else
    fail "$name: exit $rc, stderr '$(cat "$tmp/e")', stdout $(wc -c <"$tmp/o") bytes"
  fi
}
m=$tmp/m
mkdir -p "$m"
head -n 40 "$tmp/acc.csv" >"$m/good.csv"
printf 'Time[s],Dyno_Spd[mph]\n0,0\n1,0\n2,0\n3,0\n4,0\n5,0\n6,0\n7,0\n8,0\n9,0\n10,0\n' >"$m/nofuel.csv"
sed '7s/^5\.0,/3.0,/' "$m/good.csv" >"$m/backwards.csv"
sed '7s/^5\.0,/4.0,/' "$m/good.csv" >"$m/dup.csv"
awk -F, 'NR == 1 || NR < 8 || NR > 20' "$m/good.csv" >"$m/gap.csv"
sed '9s/,[^,]*,/,nan,/' "$m/good.csv" >"$m/nan.csv"
sed '1s/.*/time[s],fuel[L\/h],speed[mph]/' "$m/good.csv" >"$m/litres.csv"
{ echo 'Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]'
  for t in 0 1 2 3 4 5 6 7 8 9; do echo "$t,0.25,0"; done
  for t in 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30; do echo "$t,1.5,120"; done
} >"$m/fast.csv"
bad "no fuel column" "nofuel.csv:1: .*fuel" "$car" "$m/nofuel.csv" --data "$data" -o "$tmp/out.xml"
bad "unknown --fuel column" "good.csv:1: .*'nosuch'.*(Time|Dyno_Spd)" "$car" "$m/good.csv" \
  --fuel nosuch --data "$data" -o "$tmp/out.xml"
bad "time backwards" "backwards.csv:7: column 1 \(Time\[s\]\).*backwards" "$car" "$m/backwards.csv" --data "$data" -o "$tmp/out.xml"
bad "duplicate time" "dup.csv:[0-9]+: column 1 \(Time\[s\]\).*(duplicate|same|repeat)" "$car" "$m/dup.csv" --data "$data" -o "$tmp/out.xml"
bad "gap" "gap.csv:[0-9]+: column 1 \(Time\[s\]\): gap" "$car" "$m/gap.csv" --data "$data" -o "$tmp/out.xml"
bad "NaN" "nan.csv:9: column 2" "$car" "$m/nan.csv" --data "$data" -o "$tmp/out.xml"
bad "volumetric without a density" "litres.csv:1: column 2 \(fuel\[L/h\]\): volumetric fuel needs a density" \
  "$car" "$m/litres.csv" --data "$data" -o "$tmp/out.xml"
bad "a trace the vehicle cannot follow" "fast.csv:[0-9]+: the vehicle cannot follow the measured speed" \
  "$car" "$m/fast.csv" --data "$data" -o "$tmp/out.xml"
bad "bad --phases" "phases" "$car" "$m/good.csv" --phases "a:5-2" --data "$data" -o "$tmp/out.xml"
bad "a vehicle without attach ports" "toy_vehicle.xml.*attach" "$top_srcdir/tests/proc/toy_vehicle.xml" \
  "$m/good.csv" --data "$data" -o "$tmp/out.xml"
cp "$car" "$tmp/keep.xml"
bad "-o is the vehicle" "an input of this command" "$car" "$m/good.csv" --data "$data" -o "$car"
ln -s "$car" "$tmp/link.xml"
bad "-o is the vehicle through a link" "an input of this command" "$car" "$m/good.csv" --data "$data" -o "$tmp/link.xml"
bad "-o is the measured test" "an input of this command" "$car" "$m/good.csv" --data "$data" -o "$m/good.csv"
cmp -s "$car" "$tmp/keep.xml" && [ "$(head -n 1 "$m/good.csv")" = 'Time[s],Eng_FuelFlow_Direct_DI[ccps],Dyno_Spd[mph]' ] \
  && ok "no input overwritten" || fail "an input was overwritten"
"$ALPHASIM" synth "$car" --data "$data" --cycle "$cyc" -q -o "$car" 2>"$tmp/e"
[ $? -eq 2 ] && cmp -s "$car" "$tmp/keep.xml" && ok "synth refuses -o over the vehicle: $(cat "$tmp/e")" \
  || fail "synth -o over the vehicle"
"$ALPHASIM" synth "$car" --data "$data" --cycle "$cyc" --effect nosuch -o "$tmp/x.csv" 2>"$tmp/e"
[ $? -eq 2 ] && [ ! -e "$tmp/x.csv" ] && ok "synth: unknown effect: $(cat "$tmp/e")" || fail "synth unknown effect"
"$ALPHASIM" synth "$car" --data "$data" --cycle "$cyc" --effect cold_start --param gain=9 -o "$tmp/x.csv" 2>"$tmp/e"
[ $? -eq 2 ] && [ ! -e "$tmp/x.csv" ] && grep -q 'outside its range' "$tmp/e" \
  && ok "synth: a parameter outside its range: $(cat "$tmp/e")" || fail "synth out of range: $(cat "$tmp/e")"

[ $fails -eq 0 ] || { echo "$fails failures"; exit 1; }
