#!/bin/sh
# test_logging.sh: signals logged by path from a vehicle file (<log signal="a/b/c.port">), by
# `alphasim test --log` into the series, and units on generic blocks' columns inferred from the
# inputs they drive; a path that names nothing is refused with the file and line.
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
car=$top_srcdir/diagrams/vehicles/camry_2018.xml
data=$top_srcdir/data
vdir=$(cd "$top_srcdir/diagrams/vehicles" && pwd)

# the Camry with one more <log> by path below the vehicle instance (paths made absolute)
sed -e "s|\"\.\./|\"$vdir/../|g" \
  -e 's|\(  <log signal="vehicle.v" [^>]*/>\)|\1\n  <log signal="vehicle/engine/electrical/battery.SOC" as="soc"/>|' \
  "$car" >"$tmp/car.xml"
grep -q 'battery.SOC' "$tmp/car.xml" || fail "test setup: no <log> inserted"
"$ALPHASIM" run -q "$tmp/car.xml" -o "$tmp/run.csv" --stop 5 2>"$tmp/err" || fail "run: $(cat "$tmp/err")"
head -n 1 "$tmp/run.csv" | tr ',' '\n' | grep -qx 'soc\[1\]' && ok "<log> by path below the diagram" \
  || fail "no soc column: $(head -n 1 "$tmp/run.csv")"
# a path that names no block: the file and line of the <log>
sed 's|battery.SOC" as="soc"|batery.SOC" as="soc"|' "$tmp/car.xml" >"$tmp/bad.xml"
line=$(grep -n 'batery.SOC' "$tmp/bad.xml" | cut -d: -f1)
"$ALPHASIM" check "$tmp/bad.xml" >/dev/null 2>"$tmp/err" && fail "check accepted an unknown path"
grep -qF "bad.xml:$line: no block or subsystem output 'vehicle/engine/electrical/batery.SOC'" "$tmp/err" \
  && ok "an unknown path is refused with file and line" || fail "message: $(cat "$tmp/err")"

# alphasim test --log: a signal added to the series without editing any file
mkdir "$tmp/s"
"$ALPHASIM" test "$car" --data "$data" --cycle hwfet --series "$tmp/s" \
  --log 'vehicle/engine/electrical/battery.SOC' --log 'vehicle/F_road' >/dev/null 2>"$tmp/err" \
  || fail "test --log: $(cat "$tmp/err")"
hdr=$(head -n 1 "$tmp/s/hwfet.csv" | tr ',' '\n')
echo "$hdr" | grep -qx 'vehicle/engine/electrical/battery.SOC\[1\]' && ok "test --log adds a signal to the series" \
  || fail "series header: $hdr"
# a generic block (a constant) driving a force input: its column says N, not [-]
echo "$hdr" | grep -qx 'vehicle/F_road.y\[N\]' && ok "a generic block's column takes its consumer's unit" \
  || fail "F_road header: $(echo "$hdr" | grep F_road)"
"$ALPHASIM" test "$car" --data "$data" --cycle hwfet --log 'vehicle/F_road' >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && [ ! -s "$tmp/out" ] && grep -q -e "--log adds signals to the series" "$tmp/err" \
  && ok "test --log without --series is refused" || fail "test --log alone: $(cat "$tmp/err")"
"$ALPHASIM" test "$car" --data "$data" --cycle hwfet --series "$tmp/s" --log 'nosuch*' >"$tmp/out" 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "matches no signal" "$tmp/err" && ok "a --log pattern matching nothing is refused" \
  || fail "test --log nosuch: $(cat "$tmp/err")"

[ $fails -eq 0 ]
