#!/bin/sh
# test_tstcar.sh: `alphasim tstcar` on a few rows of data/fleet/tstcar22_pairs_train.csv (the
# 2.5 L Camry, a RWD 8-speed, a CVT, a manual): CO2 against the measured values within
# tolerances, the JSON document, -j 1 and -j 2 byte-identical; bad rows (a non-numeric and an
# empty cell) report their row and column while the others complete (exit 1); a missing file
# and a missing header column are unusable input (exit 2).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
data=$top_srcdir/data
rows=$data/fleet/tstcar22_pairs_train.csv
[ -f "$rows" ] || { echo "FAIL: no $rows"; exit 99; }

# file lines (header = line 1): 238 Camry XLE/XSE 2.5 (the default vehicle's row), 3 BMW 330i
# (SA8, RWD), a CVT (not a suspected hybrid) and a manual picked by their codes; the file has
# CRLF line ends, which tstcar accepts (kept for the CVT/manual search too)
tr -d '\r' <"$rows" >"$tmp/all.csv"
cvt=$(awk -F, 'NR > 1 && $10 == "CVT" && $43 == "" { print NR; exit }' "$tmp/all.csv")
man=$(awk -F, 'NR > 1 && $10 == "M" { print NR; exit }' "$tmp/all.csv")
[ -n "$cvt" ] && [ -n "$man" ] || { echo "FAIL: no CVT or manual row found"; exit 99; }
{ for l in 1 238 3 "$cvt" "$man"; do sed -n "${l}p" "$rows"; done; } >"$tmp/good.csv"

"$ALPHASIM" tstcar "$tmp/good.csv" --data "$data" --json -j 1 >"$tmp/j1.json" 2>"$tmp/err"
st=$?
[ $st -eq 0 ] && ok "4 good rows: exit 0" || fail "good rows: exit $st: $(cat "$tmp/err")"
"$ALPHASIM" tstcar "$tmp/good.csv" --data "$data" --json -j 2 >"$tmp/j2.json" 2>>"$tmp/err"
cmp -s "$tmp/j1.json" "$tmp/j2.json" && ok "-j 1 and -j 2 byte-identical" \
  || fail "-j 2 differs from -j 1: $(diff "$tmp/j1.json" "$tmp/j2.json" | head -4)"
[ -s "$tmp/err" ] && fail "stderr not empty (not a terminal: no progress): $(head -3 "$tmp/err")" \
  || ok "no progress on a non-terminal stderr"

# measured combined = 0.55 FTP + 0.45 HWY from the rows themselves
tr -d '\r' <"$tmp/good.csv" | awk -F, 'NR > 1 { printf "%d %.6f\n", NR - 1, 0.55 * $26 + 0.45 * $33 }' \
  >"$tmp/meas"
if command -v python3 >/dev/null 2>&1; then
  python3 - "$tmp/j1.json" "$tmp/meas" <<'PY' && ok "JSON structure; CO2 within tolerance of measured" || fail "JSON content"
import json, sys
d = json.load(open(sys.argv[1]))
meas = dict((int(a), float(b)) for a, b in (l.split() for l in open(sys.argv[2])))
rows = d["rows"]
assert [r["row"] for r in rows] == [1, 2, 3, 4], rows
keys = {"row", "ftp_co2_g_per_mi", "hwy_co2_g_per_mi", "combined_co2_g_per_mi", "error"}
tol = {1: 6.0, 2: 15.0, 3: 15.0, 4: 15.0}  # % of the measured combined: the Camry tighter
for r in rows:
    assert set(r) == keys, r
    assert r["error"] is None, r
    f, h, c = r["ftp_co2_g_per_mi"], r["hwy_co2_g_per_mi"], r["combined_co2_g_per_mi"]
    assert abs(c - (0.55 * f + 0.45 * h)) < 1e-6 * c, r
    assert f > h > 0, r
    err = 100 * (c - meas[r["row"]]) / meas[r["row"]]
    print("row %d: combined %.1f g/mi, measured %.1f, error %+.2f %%" % (r["row"], c, meas[r["row"]], err))
    assert abs(err) <= tol[r["row"]], (r, err)
PY
else
  grep -q '"rows": \[' "$tmp/j1.json" && ok "JSON (python3 missing: not parsed)" || fail "JSON"
fi

# the text output: measured values and the error distribution
"$ALPHASIM" tstcar "$tmp/good.csv" --data "$data" >"$tmp/t.out" 2>"$tmp/err" \
  || fail "text run: $(cat "$tmp/err")"
for want in 'comb_m' '|combined CO2 error| [%]' 'all ' 'trans SA' 'drive R' '4 rows, 4 simulated, 0 failed'; do
  grep -qF -- "$want" "$tmp/t.out" && ok "text has '$want'" || fail "no '$want' in the text output"
done

# bad rows: a non-numeric etw_lb (column 14) in row 2, an empty rated_hp (column 7) in row 3;
# rows 1 and 4 still run
awk -F, -v OFS=, 'NR == 3 { $14 = "heavy" } NR == 4 { $7 = "" } { print }' "$tmp/good.csv" \
  >"$tmp/bad.csv"
"$ALPHASIM" tstcar "$tmp/bad.csv" --data "$data" --json -j 2 >"$tmp/b.json" 2>"$tmp/err"
st=$?
[ $st -eq 1 ] && ok "bad rows: exit 1 (some rows failed)" || fail "bad rows: exit $st"
grep -q 'row 2: column .etw_lb.: not a number .heavy.' "$tmp/err" && ok "row 2's error names row and column" \
  || fail "row 2 message: $(cat "$tmp/err")"
grep -q 'row 3: column .rated_hp.: empty' "$tmp/err" && ok "row 3's error names row and column" \
  || fail "row 3 message: $(cat "$tmp/err")"
if command -v python3 >/dev/null 2>&1; then
  python3 - "$tmp/b.json" "$tmp/j1.json" <<'PY' && ok "bad rows: null values and error; the others as before" || fail "bad-row JSON"
import json, sys
b = json.load(open(sys.argv[1]))["rows"]
g = json.load(open(sys.argv[2]))["rows"]
for i in (1, 2):
    assert b[i]["error"] and "row %d" % (i + 1) in b[i]["error"], b[i]
    assert b[i]["ftp_co2_g_per_mi"] is None and b[i]["combined_co2_g_per_mi"] is None, b[i]
for i in (0, 3):
    assert b[i] == g[i], (b[i], g[i])
PY
fi

# the generic vehicle with its defaults is the Camry of camry_2018.xml, result for result
"$ALPHASIM" test "$top_srcdir/diagrams/vehicles/tstcar_generic.xml" --data "$data" -c combined \
  --json 2>"$tmp/err" | sed 's/tstcar_generic/camry_2018/g' >"$tmp/g.json"
"$ALPHASIM" test "$top_srcdir/diagrams/vehicles/camry_2018.xml" --data "$data" -c combined \
  --json >"$tmp/c.json" 2>>"$tmp/err"
# every number equal: the results, and the root parameters the Camry has (the generic vehicle
# has more; the provenance's file names and fingerprints differ, and are not numbers)
[ -s "$tmp/c.json" ] && "$ALPHASIM" compare "$tmp/g.json" "$tmp/c.json" -a 0 -r 0 -q >"$tmp/cmp" 2>&1 \
  && ok "tstcar_generic.xml with its defaults = camry_2018.xml (every number of the JSON)" \
  || fail "tstcar_generic.xml differs from camry_2018.xml: $(head -4 "$tmp/cmp")"

# unusable input: exit 2, nothing on stdout
"$ALPHASIM" tstcar "$tmp/none.csv" --data "$data" >"$tmp/o" 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && [ ! -s "$tmp/o" ] && ok "missing file: exit 2" || fail "missing file: exit $st"
cut -d, -f1-15,17- "$tmp/good.csv" >"$tmp/nocol.csv" # drop n_v_ratio
"$ALPHASIM" tstcar "$tmp/nocol.csv" --data "$data" >"$tmp/o" 2>"$tmp/err"
st=$?
[ $st -eq 2 ] && [ ! -s "$tmp/o" ] && grep -q "no column 'n_v_ratio'" "$tmp/err" \
  && ok "missing header column: exit 2 naming it" || fail "missing column: exit $st: $(cat "$tmp/err")"
"$ALPHASIM" tstcar "$tmp/good.csv" --data "$data" -j 0 >"$tmp/o" 2>"$tmp/err"
[ $? -eq 2 ] && ok "-j 0: exit 2" || fail "-j 0 accepted"

[ $fails -eq 0 ] || exit 1
echo "PASS: alphasim tstcar"
