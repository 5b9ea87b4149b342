#!/bin/sh
# test_vehicles.sh: every vehicle in diagrams/vehicles/ over the HWFET: it loads and draws, the
# energy audit closes (within 0.02 %), the trace is followed (no time outside the tolerance
# band), the battery ends charge-balanced (net energy change within 1 % of the fuel energy,
# SAE J1711), CO2 x CFR mpg is the fuel's 8887.2 g/gal, and the Table 4 exemplars order by class
# (CO2 rising from LPW_LRL to TRUCK, as their power, weight and road load do); and every number
# of each HWFET JSON result is pinned against tests/results/ with `alphasim compare`.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
n=0
for v in "$top_srcdir"/diagrams/vehicles/*.xml; do
  name=$(basename "$v" .xml)
  n=$((n + 1))
  "$ALPHASIM" dot "$v" -o "$tmp/$name.dot" 2>"$tmp/err" && [ -s "$tmp/$name.dot" ] \
    && ok "$name: draws" || fail "$name: dot: $(cat "$tmp/err")"
  if ! "$ALPHASIM" test "$v" --cycle hwfet -a >"$tmp/$name.out" 2>"$tmp/err"; then
    fail "$name: test: $(cat "$tmp/err")"
    continue
  fi
  awk -v name="$name" '
    /^  CO2 \[g\/mi\]/ { co2 = $NF }
    /^  fuel economy, CFR \[mpg\]/ { mpg = $NF }
    /^  outside speed tolerance \[s\]/ { tol = $NF }
    /^Energy Conservation/ { cons = $(NF - 1) }
    /^  battery net energy change:/ { nec = $7 }
    END {
      bad = 0
      if (co2 == "" || mpg == "" || tol == "" || cons == "") { print "FAIL: " name ": output incomplete"; exit 1 }
      if (cons < 99.98 || cons > 100.02) { print "FAIL: " name ": energy conservation " cons " %"; bad = 1 }
      if (tol != 0) { print "FAIL: " name ": " tol " s outside the speed tolerance"; bad = 1 }
      if (nec !~ /^[-+]?[0-9.]+$/ || nec + 0 > 1 || nec + 0 < -1) { print "FAIL: " name ": battery net energy change " nec " % of the fuel (charge balance)"; bad = 1 }
      k = co2 * mpg
      if (k < 8887.2 * 0.999 || k > 8887.2 * 1.001) { print "FAIL: " name ": CO2 x mpg " k; bad = 1 }
      if (!bad) printf "ok: %s: HWFET %s g/mi, %s mpg, conservation %s %%, on the trace, battery %s %%\n", name, co2, mpg, cons, nec
      exit bad
    }' "$tmp/$name.out" || fails=$((fails + 1))
  awk '/^  CO2 \[g\/mi\]/ { print $NF }' "$tmp/$name.out" >"$tmp/$name.co2"
  # the results pinned: every number of the HWFET JSON against tests/results (make regen-refs
  # writes them) within 1e-7 relative, 1e-6 absolute
  ref=$top_srcdir/tests/results/${name}_hwfet.json
  if [ ! -f "$ref" ]; then
    fail "$name: no pinned results $ref (make regen-refs)"
  elif "$ALPHASIM" test "$v" --data "$top_srcdir/data" --cycle hwfet --json >"$tmp/$name.json" 2>"$tmp/err" \
      && "$ALPHASIM" compare "$tmp/$name.json" "$ref" -q -r 1e-7 -a 1e-6 >"$tmp/$name.cmp" 2>&1; then
    ok "$name: $(tail -n 1 "$tmp/$name.cmp" | sed "s|$top_srcdir/||")"
  else
    fail "$name: results moved from $ref: $(cat "$tmp/err" "$tmp/$name.cmp")"
  fi
done
[ "$n" -ge 7 ] && ok "$n vehicles" || fail "only $n vehicles in diagrams/vehicles"
prev=0
for c in lpw_lrl mpw_lrl lpw_hrl hpw mpw_hrl truck; do
  [ -f "$tmp/exemplar_$c.co2" ] || { fail "no exemplar_$c"; continue; }
  co2=$(cat "$tmp/exemplar_$c.co2")
  if awk -v a="$co2" -v b="$prev" 'BEGIN { exit !(a > b) }'; then
    ok "exemplar_$c: $co2 g/mi, above the previous class"
  else
    fail "exemplar_$c: $co2 g/mi is not above $prev"
  fi
  prev=$co2
done
# dot --depth: the Camry with its vehicle's subsystems as boxes (one per instance, nothing of
# theirs drawn inside), and one level deeper; a bad depth is refused
camry=$top_srcdir/diagrams/vehicles/camry_2018.xml
"$ALPHASIM" dot "$camry" --depth 1 -o "$tmp/d1.dot" 2>"$tmp/err" || fail "dot --depth 1: $(cat "$tmp/err")"
boxes=$(grep -o '"box_[^"]*"' "$tmp/d1.dot" | LC_ALL=C sort -u | tr '\n' ' ')
[ "$boxes" = '"box_vehicle/chassis" "box_vehicle/driveline" "box_vehicle/driver" "box_vehicle/engine" "box_vehicle/transmission" ' ] \
  && ! grep -q '"vehicle/engine/engine"' "$tmp/d1.dot" && grep -q '"vehicle/audit"' "$tmp/d1.dot" \
  && ok "dot --depth 1: the vehicle's five subsystems as boxes, its own blocks drawn" || fail "dot --depth 1: $boxes"
"$ALPHASIM" dot "$camry" --depth 2 -o "$tmp/d2.dot" 2>"$tmp/err" || fail "dot --depth 2: $(cat "$tmp/err")"
grep -q '"box_vehicle/engine/electrical"' "$tmp/d2.dot" && grep -q '"vehicle/engine/engine"' "$tmp/d2.dot" \
  && ok "dot --depth 2: the engine opened, its electrical system a box" || fail "dot --depth 2"
"$ALPHASIM" dot "$camry" --depth 0 -o "$tmp/d0.dot" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "depth '0' is not a whole number from 1 to 64" "$tmp/err" && [ ! -e "$tmp/d0.dot" ] \
  && ok "dot --depth 0 refused" || fail "dot --depth 0: $(cat "$tmp/err")"

echo "$fails failure(s)"
[ "$fails" -eq 0 ]
