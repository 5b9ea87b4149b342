#!/bin/sh
# test_engine.sh: `alphasim engine scale` and `engine compare`: a scaled map that `map plot` and
# the engine block read (a vehicle runs on it), the Figure 11 picture, the header, and every bad
# input (exit 2, one message line naming the file, nothing written, no temporary file left).
set -u
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test_engine.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/t" && TMPDIR="$tmp/t" && export TMPDIR # gnuplot's directories go here
fails=0 checks=0
ok() { checks=$((checks + 1)); }
fail() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
export ALPHASIM_DATA="$top_srcdir/data"
E="$top_srcdir/data/engines"
mazda="$E/2018_Mazda_2.5L_Skyactiv-G_map.csv"
honda="$E/2016_Honda_1.5L_L15B7_map.csv"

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
# bad NAME EXPECTED-TEXT SCALE-ARGS...: exit 2, one stderr line with the text, nothing written
bad() {
  name=$1 text=$2
  shift 2
  rm -f "$tmp/o.csv" "$tmp/o.png"
  expect 2 "$name" "$ALPHASIM" engine scale "$@"
  has "$tmp/err" "$text"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] && ok || fail "$name: more than one stderr line"
  [ -e "$tmp/o.csv" ] && fail "$name: output written"
  [ -e "$tmp/o.png" ] && fail "$name: picture written"
  ls "$tmp" | grep -q '\.tmp\.' && fail "$name: temporary file left"
  ok
}

# ---- help ----
expect 0 "engine --help" "$ALPHASIM" engine --help
has "$tmp/out" "usage: alphasim engine scale MAP.csv --displacement L"
expect 0 "engine scale --help" "$ALPHASIM" engine scale --help
has "$tmp/out" "heat transfer (Eq. 1)"
expect 0 "engine compare --help" "$ALPHASIM" engine compare --help
expect 2 "engine without subcommand" "$ALPHASIM" engine
expect 2 "engine unknown subcommand" "$ALPHASIM" engine frobnicate
has "$tmp/err" "unknown subcommand 'frobnicate'"

# ---- upsizing: every adjustment, the picture, a map the readers take ----
expect 0 "scale up" "$ALPHASIM" engine scale "$mazda" --displacement 3.0 -o "$tmp/m30.csv" \
  --plot "$tmp/m30.png" --size 400x300
has "$tmp/out" "2.488 L I4 scaled to 3 L I4: k = 1.2058"
has "$tmp/out" "knock (Eq. 4-7): "
has "$tmp/out" "BSFC change against proportional resizing"
has "$tmp/err" "wrote $tmp/m30.csv"
[ -s "$tmp/m30.png" ] && ok || fail "no picture"
has "$tmp/m30.csv" "# displacement_L=3 cylinders=4 fuel=tier2_cert"
has "$tmp/m30.csv" "scaled by 'alphasim engine scale' from 2018_Mazda_2.5L_Skyactiv-G_map.csv (2.488 L I4) to 3 L I4"
has "$tmp/m30.csv" "# heat transfer (paper Eq. 1)"
has "$tmp/m30.csv" "# friction (paper Eq. 2): FMEP I4 45.12 kPa -> I4 44.42 kPa"
has "$tmp/m30.csv" "# knock (paper Eq. 4-7): "
has "$tmp/m30.csv" "# wot: highest "
expect 0 "map plot reads it" "$ALPHASIM" map plot "$tmp/m30.csv" -o "$tmp/m30_bte.png" --size 400x300
# the engine block reads it: a vehicle runs on it (the highest WOT torque and displacement set)
wot=$(sed -n 's/^# wot: highest \([0-9.]*\) N\*m.*/\1/p' "$tmp/m30.csv")
expect 0 "vehicle on the scaled map" "$ALPHASIM" test "$top_srcdir/diagrams/vehicles/camry_2018.xml" \
  --cycle hwfet --set "engine_map=$tmp/m30.csv" --set "engine_max_torque=${wot}[N*m]" \
  --set "displacement=3[L]"
has "$tmp/out" "CO2 [g/mi]"

# ---- downsizing: no knock; the same engine is the identity ----
expect 0 "scale down" "$ALPHASIM" engine scale "$mazda" --displacement 2.0 -o "$tmp/m20.csv" -q
[ -s "$tmp/out" ] && fail "-q printed: $(cat "$tmp/out")" || ok
has "$tmp/m20.csv" "# knock (paper Eq. 4-7): not applied: the cylinder volume does not grow"
expect 0 "identity" "$ALPHASIM" engine scale "$mazda" --displacement 2.488 -o "$tmp/same.csv" -q
grep -v '^#' "$mazda" >"$tmp/a" && grep -v '^#' "$tmp/same.csv" >"$tmp/b"
cmp -s "$tmp/a" "$tmp/b" && ok || fail "scaling to the same engine changed the map"
expect 0 "architecture change" "$ALPHASIM" engine scale "$mazda" --displacement 2.0 --cylinders 3 \
  -o "$tmp/i3.csv" -q
has "$tmp/i3.csv" "FMEP I4 45.12 kPa -> I3 45.83 kPa"
expect 0 "proportional only" "$ALPHASIM" engine scale "$mazda" --displacement 3.0 -o "$tmp/p30.csv" \
  --no-heat --no-friction --no-knock -q
has "$tmp/p30.csv" "# heat transfer (paper Eq. 1): left out (--no-heat)"

# ---- compare ----
expect 0 "compare" "$ALPHASIM" engine compare "$tmp/m30.csv" "$tmp/p30.csv" -o "$tmp/cmp.png" --size 400x300
has "$tmp/out" "BSFC of $tmp/m30.csv against $tmp/p30.csv"
has "$tmp/out" "mean "
[ -s "$tmp/cmp.png" ] && ok || fail "no compare picture"
expect 0 "compare itself" "$ALPHASIM" engine compare "$mazda" "$mazda"
has "$tmp/out" "mean +0.00 %, RMS 0.00 %"
expect 2 "compare one map" "$ALPHASIM" engine compare "$mazda"
expect 2 "compare a non-map" "$ALPHASIM" engine compare "$mazda" "$E/measured/2018_Mazda_2.5L_Skyactiv-G.csv"
has "$tmp/err" "missing column 'wot'"

# ---- bad input, one per error class ----
bad "no displacement" "--displacement L is required" "$mazda" -o "$tmp/o.csv"
bad "no output" "-o OUT.csv is required" "$mazda" --displacement 2
bad "displacement not a number" "--displacement 'x' is not a positive number" "$mazda" --displacement x -o "$tmp/o.csv"
bad "absurd displacement" "25 L per cylinder" "$mazda" --displacement 100 -o "$tmp/o.csv"
bad "tiny displacement" "per cylinder" "$mazda" --displacement 0.2 -o "$tmp/o.csv"
bad "too large a change" "factor 0.241" "$mazda" --displacement 0.6 -o "$tmp/o.csv"
bad "cylinders zero" "--cylinders '0'" "$mazda" --displacement 2 --cylinders 0 -o "$tmp/o.csv"
bad "cylinders five" "--cylinders '5'" "$mazda" --displacement 2 --cylinders 5 -o "$tmp/o.csv"
bad "missing map" "nosuch.csv" "$tmp/nosuch.csv" --displacement 2 -o "$tmp/o.csv"
bad "measured points, not a map" "missing column 'wot'" "$E/measured/2018_Mazda_2.5L_Skyactiv-G.csv" \
  --displacement 2 -o "$tmp/o.csv"
sed 's/^# displacement_L=[^ ]* /# /' "$mazda" >"$tmp/nodisp.csv"
bad "map without displacement" "no displacement" "$tmp/nodisp.csv" --displacement 2 -o "$tmp/o.csv"
sed 's/ cylinders=4//' "$mazda" >"$tmp/nocyl.csv"
bad "map without cylinders" "no cylinder count" "$tmp/nocyl.csv" --displacement 2 -o "$tmp/o.csv"
# a map with a speed line at 50 rpm: Eq. 1 (1250 rpm / N) is refused there
{ grep '^#' "$mazda"; grep -v '^#' "$mazda" | head -1; grep -v '^#' "$mazda" | sed -n '2,$p' |
  awk -F, '$1 == 600 { $1 = 50; print; next } { print }' OFS=,; } >"$tmp/slow.csv"
bad "map below 100 rpm" "lowest speed is 50 rpm" "$tmp/slow.csv" --displacement 2 -o "$tmp/o.csv"
cp "$mazda" "$tmp/in.csv"
bad "output over the input" "an input of this command" "$tmp/in.csv" --displacement 2 -o "$tmp/in.csv"
cmp -s "$mazda" "$tmp/in.csv" && ok || fail "the input was changed"
bad "picture over the input" "an input of this command" "$tmp/in.csv" --displacement 2 -o "$tmp/o.csv" \
  --plot "$tmp/in.csv"
bad "picture over the map" "name the same file" "$mazda" --displacement 2 -o "$tmp/o.png" --plot "$tmp/o.png"
bad "picture format" "must end in .png, .svg or .pdf" "$mazda" --displacement 2 -o "$tmp/o.csv" --plot "$tmp/o.txt"
bad "unknown option" "unknown option '--frob'" "$mazda" --displacement 2 -o "$tmp/o.csv" --frob
bad "torque step too fine" "give a larger --torque-step" "$mazda" --displacement 2 -o "$tmp/o.csv" \
  --torque-step 0.0001
# gnuplot missing: refused before anything is written
ALPHASIM_GNUPLOT="$tmp/no-gnuplot" bad "gnuplot missing" "cannot run gnuplot" "$mazda" --displacement 2 \
  -o "$tmp/o.csv" --plot "$tmp/o.png"

echo "test_engine.sh: $checks checks, $fails failed"
[ "$fails" -eq 0 ]
