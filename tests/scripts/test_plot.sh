#!/bin/sh
# test_plot.sh: `alphasim plot` on a small synthetic run log: each kind draws a PNG or SVG,
# units come from the headers (the data handed to gnuplot are converted), --columns renames
# signals, and bad input exits 2 with one message and no picture.
set -u
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/test_plot.XXXXXX") || exit 99
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/t" && TMPDIR="$tmp/t" && export TMPDIR
fails=0 checks=0
ok() { checks=$((checks + 1)); }
fail() { checks=$((checks + 1)); fails=$((fails + 1)); echo "FAIL: $*" >&2; }
expect() {
  want=$1 name=$2
  shift 2
  "$@" >"$tmp/out" 2>"$tmp/err"
  got=$?
  [ "$got" -eq "$want" ] && ok || fail "$name: exit $got, expected $want: $(head -c 400 "$tmp/err")"
}
has() { if grep -qF -- "$2" "$1"; then ok; else fail "'$2' not in $(basename "$1"): $(head -c 400 "$1")"; fi; }
png() { [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] && ok || fail "$1 is not a PNG"; }

# a 20 s run: target in mph, vehicle speed in m/s, fuel in g, engine speed in rpm
awk 'BEGIN { print "time[s],target[mph],speed[m/s],gear[-],lockup[-],fuel_cum[g],engine_speed[rpm],engine_torque[N*m],other[km/h]";
  for (i = 0; i <= 40; i++) { t = i / 2; v = (t < 10 ? 3 * t : 30); g = (v < 10 ? 1 : v < 20 ? 2 : 3);
    printf "%g,%g,%.6f,%d,%d,%g,%g,%g,%g\n", t, v, v * 0.44704 * 0.98, g, (g == 3), 0.5 * t, 800 + 40 * t, 20 + 5 * t, v * 1.609344 }
}' >"$tmp/run.csv"
# a gnuplot that keeps the data it is given, then draws
cat >"$tmp/gp" <<SH
#!/bin/sh
cp "\$(dirname "\$1")"/*.dat "$tmp/" 2>/dev/null
exec "${GNUPLOT:-gnuplot}" "\$1"
SH
chmod +x "$tmp/gp"
export ALPHASIM_GNUPLOT="$tmp/gp"
map="$top_srcdir/data/engines/2018_Toyota_2.5L_A25A-FKS_map.csv"

expect 0 "--help" "$ALPHASIM" plot --help
has "$tmp/out" "operating  engine operating points"
expect 0 "alphasim --help lists plot" "$ALPHASIM" --help
has "$tmp/out" "plot     draw a vehicle run"

expect 0 "speed" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/speed.png"
png "$tmp/speed.png"
# both speeds in the speed column's unit (m/s): 30 mph target = 13.4112 m/s at t = 20 s
tail -1 "$tmp/series.dat" | awk '{ exit !($1 == 20 && $2 > 13.4111 && $2 < 13.4113 && $3 > 13.14 && $3 < 13.15) }' \
  && ok || fail "speed data not converted: $(tail -1 "$tmp/series.dat")"
expect 0 "speed in mph" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/speed.svg" --speed-unit mph --title "UDDS"
grep -q '<svg' "$tmp/speed.svg" && ok || fail "not an SVG"
has "$tmp/speed.svg" "UDDS"
tail -1 "$tmp/series.dat" | awk '{ exit !($2 > 29.9999 && $2 < 30.0001 && $3 > 29.39 && $3 < 29.41) }' \
  && ok || fail "mph data: $(tail -1 "$tmp/series.dat")"
expect 0 "gear" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/gear.png" --kind gear
png "$tmp/gear.png"
expect 0 "fuel" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/fuel.png" -k fuel
png "$tmp/fuel.png"
tail -1 "$tmp/series.dat" | awk '{ exit !($2 == 10) }' && ok || fail "fuel data in g: $(tail -1 "$tmp/series.dat")"
expect 0 "operating" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/op.png" --kind operating --map "$map"
png "$tmp/op.png"
# engine speed goes to gnuplot in rpm: the last point is 1600 rpm, 120 N*m
tail -1 "$tmp/points.dat" | awk '{ exit !($1 > 1599.99 && $1 < 1600.01 && $2 == 120) }' \
  && ok || fail "operating points: $(tail -1 "$tmp/points.dat")"
# --columns: the vehicle speed from another column (km/h), gear plot without lockup
expect 0 "--columns" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/c.png" --columns speed=other,target=target[mph]
tail -1 "$tmp/series.dat" | awk '{ exit !($2 > 48.27 && $2 < 48.29 && $3 > 48.27 && $3 < 48.29) }' \
  && ok || fail "--columns speed=other: $(tail -1 "$tmp/series.dat")"
cut -d, -f1-4 "$tmp/run.csv" >"$tmp/nolock.csv"
expect 0 "gear without lockup" "$ALPHASIM" plot "$tmp/nolock.csv" -o "$tmp/g2.png" -k gear
png "$tmp/g2.png"

# PDF for reports
expect 0 "pdf" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/speed.pdf"
[ "$(head -c 4 "$tmp/speed.pdf")" = "%PDF" ] && ok || fail "not a PDF"
# the speed picture: the error against the +-2 mph band below, the phases marked
expect 0 "marks" "$ALPHASIM" plot "$tmp/run.csv" -o "$tmp/m.svg" --marks '0:bag1,10:bag2'
has "$tmp/m.svg" "bag2"
has "$tmp/m.svg" "+-2 mph"
has "$tmp/m.svg" "vehicle - target"
# a 0.01 s log of 1500 s from a pre-roll at -5 s, a shift (gear 0) every 50 s and the converter
# locked in 3rd: the gear held through shifts, the steps exact with few rows, the lines
# decimated, the axis from 0
awk 'BEGIN { print "time[s],target[mph],speed[m/s],gear[-],lockup[-],fuel_cum[g]";
  for (i = -500; i <= 150000; i++) { t = i / 100; g = 1 + int(t / 50) % 3; if (t > 0 && t % 50 < 0.5) g = 0;
    printf "%.2f,%g,%g,%d,%d,%g\n", t, 20, 8.9, g, (g == 3), t / 10 }
}' >"$tmp/long.csv"
expect 0 "long gear" "$ALPHASIM" plot "$tmp/long.csv" -o "$tmp/lg.svg" -k gear
rows=$(wc -l <"$tmp/series.dat")
awk 'NR > 1 && $2 == 0 { bad = 1 } END { exit bad }' "$tmp/series.dat" && ok || fail "gear 0 drawn through a shift"
awk '$3 == 1 { n++ } END { exit !(n >= 5) }' "$tmp/series.dat" && ok || fail "the lockup steps lost: $(head -5 "$tmp/series.dat")"
[ "$rows" -gt 20 ] && [ "$rows" -lt 200 ] && ok || fail "steps: $rows rows handed to gnuplot"
awk 'NR == 1 { exit !($1 >= 0) }' "$tmp/series.dat" && ok || fail "the axis starts at $(head -1 "$tmp/series.dat")"
# the lockup panel filled (gnuplot's SVG writes the colour as rgb(192,  57,  43)): one area
# per locked stretch, not none as with the 150,000 rows before
[ "$(grep -c 'rgb(192, *57, *43)' "$tmp/lg.svg")" -ge 10 ] && ok || fail "no lockup fill in the gear picture"
expect 0 "long speed" "$ALPHASIM" plot "$tmp/long.csv" -o "$tmp/ls.png"
rows=$(wc -l <"$tmp/series.dat")
[ "$rows" -le 6001 ] && [ "$rows" -gt 5000 ] && ok || fail "lines: $rows rows handed to gnuplot"

# bad input: exit 2, one line, no picture, nothing left behind
bad() { # NAME TEXT ARGS...
  name=$1 text=$2
  shift 2
  rm -f "$tmp/bad.png"
  expect 2 "$name" "$ALPHASIM" plot "$@"
  has "$tmp/err" "$text"
  [ "$(wc -l <"$tmp/err")" -eq 1 ] || fail "$name: more than one line: $(cat "$tmp/err")"
  [ -e "$tmp/bad.png" ] && fail "$name: a picture was written"
  ok
}
bad "missing column" "nolock.csv:1: no column 'fuel_cum' for the fuel_cum signal of --kind fuel (columns: time[s], target[mph], speed[m/s], gear[-]); name one with --columns fuel_cum=COLUMN" \
  "$tmp/nolock.csv" -o "$tmp/bad.png" -k fuel
bad "wrong dimension" "column 'gear[-]' (the speed signal) is not a speed" "$tmp/run.csv" -o "$tmp/bad.png" --columns speed=gear
sed '1s/speed\[m\/s\]/speed/' "$tmp/run.csv" >"$tmp/nounit.csv"
bad "no unit" "column 'speed' (the speed signal) is not a speed: it has no unit (write e.g. speed[mph])" "$tmp/nounit.csv" -o "$tmp/bad.png"
sed '5s/^[^,]*,/x,/' "$tmp/run.csv" >"$tmp/nan.csv"
bad "not a number" "nan.csv:5: column 1 (time[s]): not a number 'x'" "$tmp/nan.csv" -o "$tmp/bad.png"
bad "operating without map" "--kind operating needs --map MAP.csv" "$tmp/run.csv" -o "$tmp/bad.png" -k operating
bad "unknown kind" "--kind 'torque': speed, gear, fuel or operating" "$tmp/run.csv" -o "$tmp/bad.png" -k torque
bad "bad --columns" "--columns: unknown signal 'velocity'" "$tmp/run.csv" -o "$tmp/bad.png" -c velocity=speed
bad "bad --columns form" "--columns 'speed': give NAME=COLUMN" "$tmp/run.csv" -o "$tmp/bad.png" -c speed
bad "bad --speed-unit" "--speed-unit 'rpm' is not a unit of speed" "$tmp/run.csv" -o "$tmp/bad.png" --speed-unit rpm
bad "no -o" "-o OUT.png|svg|pdf is required" "$tmp/run.csv"
bad "bad extension" "bad.gif: unknown picture format (the name must end in .png, .svg or .pdf)" "$tmp/run.csv" -o "$tmp/bad.gif"
bad "bad --marks" "--marks: 'x' does not start with a time in seconds" "$tmp/run.csv" -o "$tmp/bad.png" --marks 5,x
bad "quoted mark" "--marks: a label may not hold quotes or backslashes" "$tmp/run.csv" -o "$tmp/bad.png" --marks "5:a'b"
bad "missing file" "no.csv: cannot open data file" "$tmp/no.csv" -o "$tmp/bad.png"
bad "bad map" "run.csv:1: column 'speed[m/s]' needs a unit of angular speed in its header, as in speed[rpm]" "$tmp/run.csv" -o "$tmp/bad.png" -k operating --map "$tmp/run.csv"
bad "bad size" "--size '10x10': give WIDTHxHEIGHT in pixels" "$tmp/run.csv" -o "$tmp/bad.png" --size 10x10
ALPHASIM_GNUPLOT="$tmp/none" bad "gnuplot missing" "cannot run gnuplot ($tmp/none: No such file or directory)" "$tmp/run.csv" -o "$tmp/bad.png"
export ALPHASIM_GNUPLOT="$tmp/gp"
ls "$tmp" | grep -q '\.tmp\.' && fail "temporary picture left: $(ls "$tmp")"
[ -z "$(ls -A "$TMPDIR")" ] && ok || fail "gnuplot's temporary directory left: $(ls -A "$TMPDIR")"

if [ $fails -eq 0 ]; then echo "PASS: plot: $checks checks"; else echo "FAIL: $fails of $checks checks"; fi
[ $fails -eq 0 ]
