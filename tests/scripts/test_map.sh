#!/bin/sh
# test_map.sh: `alphasim map build` and `map plot`: output, the fit report, every bad input
# (exit 2, one "FILE:LINE: message" line, nothing written), the picture and gnuplot failures.
set -u
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test_map.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/t" && TMPDIR="$tmp/t" && export TMPDIR # gnuplot's directories go here
fails=0 checks=0
ok() { checks=$((checks + 1)); }
fail() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
export ALPHASIM_DATA="$top_srcdir/data"
pts="$top_srcdir/data/engines/measured/2018_Toyota_2.5L_A25A-FKS.csv"
geom="--displacement 2.487 --cylinders 4"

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
# one error line, naming the file (and line), nothing written, no temporary file left
bad() { # NAME EXPECTED-TEXT FILE [extra build options...]
  name=$1 text=$2 file=$3
  shift 3
  rm -f "$tmp/out.csv"
  expect 2 "$name" "$ALPHASIM" map build "$file" -o "$tmp/out.csv" $geom "$@"
  has "$tmp/err" "$text"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] && ok || fail "$name: more than one stderr line"
  [ -e "$tmp/out.csv" ] && fail "$name: output written"
  ls "$tmp" | grep -q 'out\.csv\.tmp' && fail "$name: temporary file left"
  ok
}

# ---- help ----
expect 0 "map --help" "$ALPHASIM" map --help
has "$tmp/out" "usage: alphasim map build POINTS.csv"
expect 0 "map build --help" "$ALPHASIM" map build --help
has "$tmp/out" "--ct-manifold-pressure KPA"
expect 0 "map plot --help" "$ALPHASIM" map plot --help
has "$tmp/out" "contours every 2 % from 10 %"
expect 2 "map without subcommand" "$ALPHASIM" map
expect 2 "map unknown subcommand" "$ALPHASIM" map frobnicate
has "$tmp/err" "unknown subcommand 'frobnicate'"

# ---- a good build ----
expect 0 "build" "$ALPHASIM" map build "$pts" -o "$tmp/map.csv" $geom
has "$tmp/out" "269 points on 15 speed lines (774-6510 rpm); fuel tier2_cert, LHV 42.67 MJ/kg"
has "$tmp/out" "fit at the measured points: RMS"
has "$tmp/out" "map $tmp/map.csv: 61 speeds x"
has "$tmp/err" "wrote $tmp/map.csv"
head -1 "$tmp/map.csv" | grep -q '^# alphasim engine map: built by' && ok || fail "comment header"
has "$tmp/map.csv" "# fit at the 269 measured points (map minus measured, bilinear on the grid): RMS"
has "$tmp/map.csv" "# displacement_L=2.487 cylinders=4 fuel=tier2_cert lhv_MJ_per_kg=42.668"
has "$tmp/map.csv" "speed[rpm],torque[N*m],fuel[g/s],wot[N*m],ct[N*m]"
# complete speed-major grid: rows = speeds x torques, the first speed's torques first
rows=$(grep -vc '^#' "$tmp/map.csv")
ns=$(grep -v '^#' "$tmp/map.csv" | tail -n +2 | cut -d, -f1 | uniq | wc -l)
nt=$(grep -v '^#' "$tmp/map.csv" | tail -n +2 | cut -d, -f2 | sort -u | wc -l)
[ $((rows - 1)) -eq $((ns * nt)) ] && ok || fail "grid not complete: $rows rows, $ns x $nt"
[ "$ns" -eq 61 ] && ok || fail "61 speeds expected, got $ns"
[ "$(grep -v '^#' "$tmp/map.csv" | sed -n 2p | cut -d, -f1)" = 600 ] && ok || fail "first speed 600"
# fuel positive everywhere; CT below zero; WOT above CT
awk -F, '!/^#/ && NR > 1 && $1 != "speed[rpm]" { if (!($3 > 0) || !($5 < 0) || !($4 > $5)) bad = 1 }
  END { exit bad }' "$tmp/map.csv" && ok || fail "fuel <= 0 or CT/WOT wrong somewhere"
# the grid reaches below CT and above WOT
awk -F, '!/^#/ && $1 != "speed[rpm]" { if (min == "" || $2 < min) min = $2; if ($2 > max) max = $2;
  if (ct == "" || $5 < ct) ct = $5; if ($4 > wot) wot = $4 }
  END { exit !(min < ct && max > wot) }' "$tmp/map.csv" && ok || fail "grid does not span CT..WOT"
# deterministic
"$ALPHASIM" map build "$pts" -o "$tmp/map2.csv" $geom -q && cmp -s "$tmp/map.csv" "$tmp/map2.csv" \
  && ok || fail "two builds differ"
# options: steps, speeds, the fuels file
expect 0 "build options" "$ALPHASIM" map build "$pts" -o "$tmp/map3.csv" $geom --speed-step 250 \
  --torque-step 10 --idle-speed 700 --max-speed 7000 --fuels "$top_srcdir/data/fuels.csv" \
  --fuel cfr_appendix_ii --ct-manifold-pressure 25 --fit-points 3
has "$tmp/out" "map $tmp/map3.csv: 27 speeds x"
has "$tmp/map3.csv" "--speed-step 250 --torque-step 10 --idle-speed 700 --max-speed 7000"
has "$tmp/map3.csv" "fuel=cfr_appendix_ii"
[ "$(grep -v '^#' "$tmp/map3.csv" | tail -1 | cut -d, -f1)" = 7200 ] && ok || fail "last speed 7200"
expect 0 "quiet" "$ALPHASIM" map build "$pts" -o "$tmp/map4.csv" $geom -q
[ -s "$tmp/out" ] && fail "--quiet printed something"

# ---- bad input ----
printf 'speed[rpm],torque[N*m]\n1000,10\n' >"$tmp/nofuel.csv"
bad "missing column" "nofuel.csv:1: missing column 'fuel' (columns: speed[rpm], torque[N*m])" "$tmp/nofuel.csv"
printf 'speed,torque[N*m],fuel[g/s]\n1000,10,0.2\n' >"$tmp/nounit.csv"
bad "no unit" "nounit.csv:1: column 'speed' has no unit (write e.g. speed[rpm])" "$tmp/nounit.csv"
printf 'speed[rpm],torque[m],fuel[g/s]\n1000,10,0.2\n' >"$tmp/wrongunit.csv"
bad "wrong unit" "wrongunit.csv:1: column 'torque[m]': the unit is not a torque" "$tmp/wrongunit.csv"
# a speed line of 3 points
{ echo 'speed[rpm],torque[N*m],fuel[g/s]'
  for n in 1000 2000 3000; do for t in 10 50 90 130; do echo "$n,$t,$(echo "$n $t" | awk '{print ($1/1000)*(0.1+0.01*$2)}')"; done; done
} >"$tmp/good.csv"
sed '8d' "$tmp/good.csv" >"$tmp/sparse.csv"
bad "sparse line" "sparse.csv:6: sparse points: the speed line speed[rpm] = 2000 has 3 points; a quadratic fit needs at least 4" "$tmp/sparse.csv"
head -9 "$tmp/good.csv" >"$tmp/few.csv"
bad "too few points" "few.csv:9: too few points: 8 points on 2 speed lines; a map needs at least 3 speed lines" "$tmp/few.csv"
awk 'NR == 6 { l6 = $0; next } NR == 10 { print; print l6; next } { print }' "$tmp/good.csv" >"$tmp/unsorted.csv"
bad "unsorted speed" "unsorted.csv:10: speed[rpm] = 2000 after 3000: points must be sorted by speed, then torque" "$tmp/unsorted.csv"
awk 'NR == 3 { l3 = $0; next } NR == 4 { print; print l3; next } { print }' "$tmp/good.csv" >"$tmp/unsorted2.csv"
bad "unsorted torque" "unsorted2.csv:4: torque[N*m] = 50 after 90 at speed[rpm] = 1000" "$tmp/unsorted2.csv"
awk 'NR == 3 { print; print; next } { print }' "$tmp/good.csv" >"$tmp/dup.csv"
bad "duplicate" "dup.csv:4: duplicate point (speed[rpm] = 1000, torque[N*m] = 50; also on line 3)" "$tmp/dup.csv"
sed '2s/^1000,10,/1000,-10,/' "$tmp/good.csv" >"$tmp/negT.csv"
bad "negative torque" "negT.csv:2: torque[N*m] = -10 is not positive" "$tmp/negT.csv"
sed '3s/,[^,]*$/,0/' "$tmp/good.csv" >"$tmp/zerofuel.csv"
bad "zero fuel" "zerofuel.csv:3: fuel[g/s] = 0 is not positive" "$tmp/zerofuel.csv"
sed '3s/^1000,50,/1000,50000,/' "$tmp/good.csv" >"$tmp/bigT.csv"
bad "torque out of range" "bigT.csv:3: torque[N*m] = 50000 is out of range (at most 10000 N*m)" "$tmp/bigT.csv"
sed '3s/^1000,/50000,/' "$tmp/good.csv" >"$tmp/bigN.csv"
bad "speed out of range" "bigN.csv:3: speed[rpm] = 50000 is out of range (100 to 20000 rpm)" "$tmp/bigN.csv"
sed '1s/fuel\[g\/s\]/fuel[mg\/s]/' "$tmp/good.csv" >"$tmp/units.csv"
bad "implausible efficiency" "units.csv:2: speed[rpm] = 1000, torque[N*m] = 10, fuel[mg/s] = 0.2 imply a brake thermal efficiency of" "$tmp/units.csv"
sed '4s/,[^,]*$/,abc/' "$tmp/good.csv" >"$tmp/nan.csv"
bad "not a number" "nan.csv:4: column 3 (fuel[g/s]): not a number 'abc'" "$tmp/nan.csv"
bad "unknown fuel" "fuels.csv:3: unknown fuel 'e85' (this file has: tier2_cert, cfr_appendix_ii)" "$pts" --fuel e85
bad "missing file" "no_such.csv: cannot open data file" "$tmp/no_such.csv"
expect 2 "no --displacement" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" --cylinders 4
has "$tmp/err" "--displacement L is required"
expect 2 "no --cylinders" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" --displacement 2.5
has "$tmp/err" "--cylinders N is required (3, 4, 6 or 8)"
expect 2 "5 cylinders" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" --displacement 2.5 --cylinders 5
has "$tmp/err" "--cylinders '5': the paper's Eq. 2 gives friction for 3 (I3), 4 (I4), 6 (V6) and 8 (V8) cylinders only"
expect 2 "no -o" "$ALPHASIM" map build "$pts" $geom
has "$tmp/err" "-o MAP.csv is required"
expect 2 "bad step" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" $geom --speed-step -5
has "$tmp/err" "--speed-step '-5' is not a positive number"
expect 2 "idle above points" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" $geom --idle-speed 900
has "$tmp/err" "--idle-speed 900 rpm is above the lowest measured speed (774 rpm)"
expect 2 "max below points" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" $geom --max-speed 5000
has "$tmp/err" "--max-speed 5000 rpm is below the highest measured speed (6510 rpm)"
expect 2 "huge grid" "$ALPHASIM" map build "$pts" -o "$tmp/out.csv" $geom --speed-step 10 --torque-step 0.01
has "$tmp/err" "use larger steps"
[ -e "$tmp/out.csv" ] && fail "usage errors wrote the map"
ls "$tmp" | grep -q '\.tmp\.' && fail "temporary files left: $(ls "$tmp")"

# ---- the lookup block reads the map (the engine block's table machinery) ----
cat >"$tmp/lk.xml" <<XML
<diagram name="lk" format="1"><solver step="1" stop="0"/>
  <block name="n" type="constant"><param name="value" value="2000" unit="rpm"/></block>
  <block name="t" type="constant"><param name="value" value="100" unit="N*m"/></block>
  <block name="map" type="lookup"><param name="file" value="$tmp/map.csv"/>
    <param name="columns" value="speed torque fuel"/></block>
  <wire from="n" to="map.u1"/><wire from="t" to="map.u2"/><log signal="map" as="fuel" unit="g/s"/></diagram>
XML
"$ALPHASIM" run -q "$tmp/lk.xml" -o "$tmp/lk.csv" 2>"$tmp/err" && ok || fail "lookup of the map: $(cat "$tmp/err")"
want=$(awk -F, '$1 == 2000 && $2 == 100 { print $3 }' "$tmp/map.csv")
got=$(tail -1 "$tmp/lk.csv" | cut -d, -f2)
awk -v a="$want" -v b="$got" 'BEGIN { exit !(a > 0 && (a - b) < 1e-9 * a && (b - a) < 1e-9 * a) }' \
  && ok || fail "lookup gives $got g/s, the map row $want g/s"

# ---- map plot ----
expect 0 "plot png" "$ALPHASIM" map plot "$tmp/map.csv" --points "$pts" -o "$tmp/bte.png"
[ "$(head -c 8 "$tmp/bte.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] && ok || fail "not a PNG"
expect 0 "plot svg" "$ALPHASIM" map plot "$tmp/map.csv" -o "$tmp/bte.svg" --title "A25A" --size 640x480
grep -q '<svg' "$tmp/bte.svg" && ok || fail "not an SVG"
has "$tmp/bte.svg" "A25A"
expect 2 "plot bad extension" "$ALPHASIM" map plot "$tmp/map.csv" -o "$tmp/bte.jpg"
has "$tmp/err" "bte.jpg: unknown picture format (the name must end in .png, .svg or .pdf)"
expect 2 "gnuplot missing" env ALPHASIM_GNUPLOT="$tmp/no-gnuplot" "$ALPHASIM" map plot "$tmp/map.csv" -o "$tmp/x.png"
has "$tmp/err" "x.png: cannot run gnuplot ($tmp/no-gnuplot: No such file or directory); install the Debian package gnuplot-nox"
[ -e "$tmp/x.png" ] && fail "gnuplot missing: a picture was written"
printf '#!/bin/sh\necho "plot.gp, line 3: invalid command" >&2\nexit 1\n' >"$tmp/failing-gnuplot"
chmod +x "$tmp/failing-gnuplot"
expect 2 "gnuplot fails" env ALPHASIM_GNUPLOT="$tmp/failing-gnuplot" "$ALPHASIM" map plot "$tmp/map.csv" -o "$tmp/x.png"
has "$tmp/err" "x.png: gnuplot ($tmp/failing-gnuplot) failed (exit 1): plot.gp, line 3: invalid command"
[ -e "$tmp/x.png" ] && fail "failing gnuplot: a picture was written"
ls "$tmp" | grep -q '\.tmp\.' && fail "temporary picture left: $(ls "$tmp")"
[ -z "$(ls -A "$TMPDIR")" ] && ok || fail "gnuplot's temporary directory left: $(ls -A "$TMPDIR")"
sed '/^#.*displacement_L/d' "$tmp/map.csv" >"$tmp/nolhv.csv"
expect 2 "plot without LHV" "$ALPHASIM" map plot "$tmp/nolhv.csv" -o "$tmp/x.png"
has "$tmp/err" "nolhv.csv: the map's header gives no lhv_MJ_per_kg; give --lhv MJ/kg"
expect 0 "plot with --lhv" "$ALPHASIM" map plot "$tmp/nolhv.csv" -o "$tmp/x.png" --lhv 42.67
grep -v '^#' "$tmp/map.csv" | sed '5d' >"$tmp/holes.csv"
expect 2 "plot incomplete map" "$ALPHASIM" map plot "$tmp/holes.csv" -o "$tmp/x.png"
has "$tmp/err" "holes.csv:75: incomplete grid"
# one validation wherever a map is read: a negative fuel cell is refused by map plot and by the
# engine block with the same message, naming its row and column
awk -F, -v OFS=, '!/^#/ && ++n == 4 { $3 = -0.5 } { print }' "$tmp/map.csv" >"$tmp/neg.csv"
negline=$(grep -n ',-0.5,' "$tmp/neg.csv" | cut -d: -f1)
negmsg="neg.csv:$negline: column 3 (fuel[g/s]): -0.5 is out of range (a fuel rate must be in 0..1000)"
expect 2 "plot negative fuel" "$ALPHASIM" map plot "$tmp/neg.csv" -o "$tmp/x.png"
has "$tmp/err" "$negmsg"
cat >"$tmp/neg.xml" <<EOF
<diagram format="1"><solver stop="1"/>
  <block name="eng" type="engine"><param name="map" value="neg.csv"/><param name="J" value="0.2"/></block>
  <block name="w" type="constant"><param name="value" value="200"/></block>
  <wire from="w" to="eng.w"/><wire from="w" to="eng.pedal"/>
</diagram>
EOF
expect 2 "engine negative fuel" "$ALPHASIM" check "$tmp/neg.xml"
has "$tmp/err" "$negmsg"
expect 2 "plot bad points" "$ALPHASIM" map plot "$tmp/map.csv" --points "$tmp/dup.csv" -o "$tmp/x.png"
has "$tmp/err" "dup.csv:4: duplicate point"

if [ $fails -eq 0 ]; then echo "PASS: map build/plot: $checks checks"; else echo "FAIL: $fails of $checks checks"; fi
[ $fails -eq 0 ]
