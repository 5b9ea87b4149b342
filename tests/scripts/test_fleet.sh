#!/bin/sh
# test_fleet.sh: `alphasim fleet`: the fit on the shipped and synthetic rows, the rules' values,
# one bad input per error class (exit 2, "FILE:ROW: column ..."), the picture.
set -u
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test_fleet.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/t" && TMPDIR="$tmp/t" && export TMPDIR # gnuplot's directories go here
fails=0 checks=0
ok() { checks=$((checks + 1)); }
fail() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
export ALPHASIM_DATA="$top_srcdir/data"

# expect STATUS NAME COMMAND...: stdout to $tmp/out, stderr to $tmp/err
expect() {
  want=$1 name=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  got=$?
  if [ "$got" -ne "$want" ]; then
    fail "$name: exit $got, expected $want"
    sed 's/^/  stdout: /' "$tmp/out" >&2
    sed 's/^/  stderr: /' "$tmp/err" >&2
  else
    ok
  fi
}
has() { if grep -qF -- "$2" "$1"; then ok; else fail "'$2' not in $(basename "$1"): $(head -c 600 "$1")"; fi; }

# the shipped rows (doc/fleet.md quotes these figures)
expect 0 "final-drive" "$ALPHASIM" fleet final-drive
has "$tmp/out" "239 of 284 (not hybrid-suspect, not manual); 1 more without N/V (0) left out, the first on line 277"
has "$tmp/out" "rpm60 = 1744.6 -183.8 ln(disp / 1 L)"
has "$tmp/out" "RMS 191.5 rpm"
has "$tmp/out" "R^2 0.118"
expect 0 "final-drive axle" "$ALPHASIM" fleet final-drive --disp 2.5 --top 0.673 --radius 0.326 --vintage future
has "$tmp/out" "target at 2.5 L (future): 1326.2 rpm"

# a synthetic line rpm60 = 2000 - 300 ln(D): N/V = rpm60 / 60
cat >"$tmp/line.csv" <<'EOF'
displacement_L,n_v_ratio,trans_type_code
1.0,33.333333333333336,A
2.0,29.86759743053361,A
4.0,26.40186152773388,CVT
2.0,40,M
EOF
expect 0 "synthetic line" "$ALPHASIM" fleet final-drive "$tmp/line.csv" --disp 2 --top 1 --radius 0.3
has "$tmp/out" "3 of 4"
has "$tmp/out" "rpm60 = 2000.0 -300.0 ln"
has "$tmp/out" "RMS 0.0 rpm"
has "$tmp/out" "target at 2 L (present): 1792.1 rpm"
# axle = 1792.06 rpm x 2 pi / 60 x 0.3 m / 26.8224 m/s = 2.0990
has "$tmp/out" "axle ratio for top gear 1 and radius 0.3 m: 2.0990"
expect 0 "manual rows" "$ALPHASIM" fleet final-drive "$tmp/line.csv" --rows all
has "$tmp/out" "4 of 4 (all rows)"

# bad input: one case per error class, exit 2 and the file, row and column
printf 'displacement_L,axle_ratio\n2.0,3.1\n' >"$tmp/nocol.csv"
expect 2 "missing column" "$ALPHASIM" fleet final-drive "$tmp/nocol.csv"
has "$tmp/err" "$tmp/nocol.csv:1: missing column 'n_v_ratio'"
printf 'displacement_L,n_v_ratio\n2.0,25\n2.5,abc\n1.5,26\n' >"$tmp/nan.csv"
expect 2 "non-numeric" "$ALPHASIM" fleet final-drive "$tmp/nan.csv"
has "$tmp/err" "$tmp/nan.csv:3: column 2 (n_v_ratio): not a number 'abc'"
printf 'displacement_L,n_v_ratio\n2.0,25\n0,26\n1.5,26\n' >"$tmp/zero.csv"
expect 2 "non-positive" "$ALPHASIM" fleet final-drive "$tmp/zero.csv"
has "$tmp/err" "$tmp/zero.csv:3: column 1 (displacement_L): must be > 0, got '0'"
printf 'displacement_L,n_v_ratio,drive_code\n2.0,25,F\n2.5,24,X\n' >"$tmp/drive.csv"
expect 2 "drive code" "$ALPHASIM" fleet final-drive "$tmp/drive.csv"
has "$tmp/err" "$tmp/drive.csv:3: column 3 (drive_code): unknown drive code 'X'"
printf 'displacement_L,n_v_ratio\n2.0,25\n2.5,24\n' >"$tmp/two.csv"
expect 2 "too few rows" "$ALPHASIM" fleet final-drive "$tmp/two.csv"
has "$tmp/err" "2 rows selected, at least 3 needed"
expect 2 "missing file" "$ALPHASIM" fleet final-drive "$tmp/none.csv"
has "$tmp/err" "$tmp/none.csv"
expect 2 "bad option" "$ALPHASIM" fleet final-drive --top 1
expect 2 "unknown subcommand" "$ALPHASIM" fleet engine

# roadload: LPW_HRL of Table 4 with MR 10, AR 20, RR 20 (hand values in tests/unit/test_fleet.c)
expect 0 "roadload" "$ALPHASIM" fleet roadload --etw 3855 --A 34.95 --B 0.0875 --C 0.02526 \
  --mr 10 --ar 20 --rr 20 --set-args
has "$tmp/out" "etw=3469.5[lb] A_target=24.156[lbf] B_target=0.0875[lbf/mph] C_target=0.020208[lbf/mph^2]"
expect 2 "roadload percent" "$ALPHASIM" fleet roadload --etw 3855 --A 34.95 --B 0.0875 --C 0.02526 --mr 100
has "$tmp/err" "MR 1, AR 0, RR 0"
expect 2 "roadload missing" "$ALPHASIM" fleet roadload --etw 3855

# transmission: 246 N*m engine on a base rated 400 N*m; truck K-factor
expect 0 "trans" "$ALPHASIM" fleet trans --engine-torque 246 --base-torque 282.9
has "$tmp/out" "torque_factor=1"
has "$tmp/out" "k_stall=193.227"
has "$tmp/out" "tr_stall=2.2"
expect 0 "trans truck" "$ALPHASIM" fleet trans --engine-torque 347.826086956521 --base-torque 200 --kind truck
has "$tmp/out" "rated_torque=400[N*m]"
has "$tmp/out" "torque_factor=2"
has "$tmp/out" "gear_inertia_factor=2.82843"
has "$tmp/out" "k_stall=153.75"
has "$tmp/out" "tr_stall=2.3"

# the picture (skipped without gnuplot)
if command -v "${ALPHASIM_GNUPLOT:-gnuplot}" >/dev/null 2>&1; then
  expect 0 "plot" "$ALPHASIM" fleet final-drive --plot "$tmp/fd.png"
  [ -s "$tmp/fd.png" ] && ok || fail "no picture written"
  expect 2 "plot over input" "$ALPHASIM" fleet final-drive "$tmp/line.csv" --plot "$tmp/line.csv"
  [ -z "$(ls -A "$TMPDIR")" ] && ok || fail "gnuplot's temporary directory left: $(ls -A "$TMPDIR")"
fi

# performance-neutral sizing: no package gives the baseline's power back; a heavier car needs
# more power, a mass-reduced one less, each with its sum at most the baseline's; impossible
# sizing and an unknown power parameter are refused
veh=$top_srcdir/diagrams/vehicles/exemplar_mpw_lrl.xml
neutral() { sed -n 's/.*performance-neutral engine_power \([0-9.]*\) hp.*sum \([0-9.]*\) s.*/\1 \2/p' "$tmp/out"; }
expect 0 "neutral identity" "$ALPHASIM" fleet neutral "$veh"
set -- $(neutral)
base=$(sed -n 's/^baseline: engine_power \([0-9.]*\) hp, performance sum \([0-9.]*\) s/\1 \2/p' "$tmp/out")
awk -v p="$1" -v s="$2" -v b="$base" 'BEGIN { split(b, x, " "); exit !(p - x[1] < 0.2 && p - x[1] > -0.2 && s <= x[2] + 1e-9) }' \
  && ok || fail "neutral without a package: $1 hp, $2 s against $base"
expect 0 "neutral heavier" "$ALPHASIM" fleet neutral "$veh" --set 'etw=1.3*etw' --co2
set -- $(neutral)
awk -v p="$1" -v s="$2" -v b="$base" 'BEGIN { split(b, x, " "); exit !(p > 1.15 * x[1] && p < 1.4 * x[1] && s <= x[2] + 1e-9) }' \
  && ok || fail "neutral +30 % mass: $1 hp, $2 s against $base"
grep -q '^combined CO2: baseline [0-9.]* g/mi; package at the baseline.s power [0-9.]* g/mi (+[0-9.]* %), performance-neutral' "$tmp/out" \
  && ok || fail "neutral --co2: $(cat "$tmp/out")"
expect 0 "neutral lighter" "$ALPHASIM" fleet neutral "$veh" --set 'etw=0.9*etw'
set -- $(neutral)
awk -v p="$1" -v b="$base" 'BEGIN { split(b, x, " "); exit !(p < 0.97 * x[1] && p > 0.8 * x[1]) }' \
  && ok || fail "neutral -10 % mass: $1 hp against $base"
expect 2 "impossible sizing" "$ALPHASIM" fleet neutral "$veh" --set 'etw=6*etw'
grep -q "impossible sizing: even at 475 hp (2.50 x the baseline's)" "$tmp/err" && ok || fail "impossible: $(cat "$tmp/err")"
expect 2 "unknown power param" "$ALPHASIM" fleet neutral "$veh" --power-param nosuch
grep -q "the diagram has no root parameter 'nosuch'" "$tmp/err" && ok || fail "nosuch: $(cat "$tmp/err")"

echo "test_fleet: $checks checks, $fails failed"
[ "$fails" -eq 0 ]
