#!/bin/sh
# validate_tstcar.sh: the tstcar floor of `make validate`: `alphasim tstcar` on every shared
# test-car-list row (data/fleet/tstcar22_pairs_train.csv); writes OUT/tstcar.txt (the rows and
# the error distribution), replaces the marked block of doc/tstcar.md with the distribution and
# the run time, and fails (exit 1) if the median |combined CO2 error| is above 5 %.
# usage: validate_tstcar.sh ALPHASIM SRCDIR OUTDIR [JOBS]
alphasim=${1:?} src=${2:?} out=${3:?} jobs=${4:-2}
rows=$src/data/fleet/tstcar22_pairs_train.csv
doc=$src/doc/tstcar.md
mkdir -p "$out" || exit 2
t0=$(date +%s)
"$alphasim" tstcar "$rows" --data "$src/data" -j "$jobs" >"$out/tstcar.txt" 2>"$out/tstcar.err"
st=$?
t1=$(date +%s)
[ $st -le 1 ] || { echo "validate_tstcar: alphasim tstcar failed (exit $st):"; cat "$out/tstcar.err"; exit 1; }
summary=$(sed -n '/^[0-9]* rows, [0-9]* simulated/p' "$out/tstcar.txt")
median=$(awk '$1 == "all" && NF == 4 { print $3 }' "$out/tstcar.txt")
p90=$(awk '$1 == "all" && NF == 4 { print $4 }' "$out/tstcar.txt")
[ -n "$median" ] || { echo "validate_tstcar: no error distribution in $out/tstcar.txt"; exit 1; }
pass=$(awk -v m="$median" 'BEGIN { print (m <= 5.0) ? "PASS" : "FAIL" }')
{
  echo '<!-- tstcar-validate:begin (written by `make validate`, tests/validate/validate_tstcar.sh) -->'
  echo '```'
  echo "alphasim tstcar data/fleet/tstcar22_pairs_train.csv -j $jobs: $summary; $((t1 - t0)) s wall"
  echo "on $(nproc) CPUs ($(date -u +%Y-%m-%d)); floor median |combined error| <= 5 %: $pass"
  echo
  sed -n '/^|combined CO2 error|/,$p' "$out/tstcar.txt"
  echo '```'
  echo '<!-- tstcar-validate:end -->'
} >"$out/tstcar_block.md"
if [ -f "$doc" ] && grep -q 'tstcar-validate:begin' "$doc"; then
  awk -v blk="$out/tstcar_block.md" '
    /tstcar-validate:begin/ { while ((getline l < blk) > 0) print l; skip = 1; next }
    /tstcar-validate:end/ { skip = 0; next }
    !skip { print }' "$doc" >"$out/tstcar_doc.md" && cp "$out/tstcar_doc.md" "$doc"
  echo "validate_tstcar: wrote the distribution into $doc"
fi
cat "$out/tstcar_block.md"
echo "validate_tstcar: median |combined CO2 error| $median % (P90 $p90 %), $((t1 - t0)) s: $pass"
[ "$pass" = PASS ]
