#!/bin/sh
# update-corpus.sh: rewrite the committed seed corpus tests/fuzz/corpus/<harness>/ from the
# source tree: every diagram under diagrams/ and tests/errors/ (netlist), the parameter values
# of those diagrams plus a few hand-written expressions (expr), their units and the headers of
# the data files (units), a few small data files (csv) and JSON results (json). Run from
# anywhere; keep it < 2 MB.
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
c=$top/tests/fuzz/corpus
rm -rf "$c"
mkdir -p "$c/netlist" "$c/expr" "$c/units" "$c/csv" "$c/json"
cd "$top"
xmls=$(find diagrams tests/errors -name '*.xml' | LC_ALL=C sort)
for f in $xmls; do cp "$f" "$c/netlist/$(printf '%s' "$f" | tr '/' '_')"; done

# one seed per distinct attribute value; $1: attribute names (a regex), $2: directory
seeds() {
  # shellcheck disable=SC2086
  grep -ohE " ($1)=\"[^\"]*\"" $xmls | sed -E 's/^ [a-z_]+="//; s/"$//' | LC_ALL=C sort -u |
    awk -v d="$2" 'length($0) > 0 { n++; f = sprintf("%s/seed_%03d", d, n); printf "%s", $0 > f; close(f) }'
}
seeds 'value|default' "$c/expr"
n=0
for e in '[1 2; 3 4] * a' 'linspace(0, 1, 5) .^ 2' 'min(v) + max(v) - sum(M) / numel(v)' \
         '100[lb] * 9.81' '2^3^2' '-(-a) ^ -2' 'atan2(1, 2) + hypot(3, 4) + pow(2, 10)' \
         'round(2.5) + floor(-1.5) + ceil(0.2) + abs(-3)' '[a, 2*a; v(1), 1e-3]' \
         'sqrt(exp(log(log10(1000))))' '((((a))))' '1/0' 'M * v' \
         '+[70-[]]'; do  # the last: a fuzz finding (an empty operand in brackets)
  n=$((n + 1)); printf '%s' "$e" >"$c/expr/hand_$n"
done

seeds 'unit' "$c/units"
n=0
for u in 'lbf/mph^2' 'kg*m^2' 'rpm/sqrt(N*m)' 'g/kWh' '%' 'degC' 'km/h' 'speed[mph]' \
         'fuel_g_per_s' 'torque[N*m]' 'T[degF]' 'x[(m/s)^2/(kg*m^-1)]'; do
  n=$((n + 1)); printf '%s' "$u" >"$c/units/hand_$n"
done
for f in data/fuels.csv data/cycles/*.csv data/transmissions/*.csv tests/errors/data/*.csv; do
  grep -v '^#' "$f" | head -n 1 | tr ',' '\n'
done | LC_ALL=C sort -u | awk -v d="$c/units" 'length($0) > 0 { n++; f = sprintf("%s/header_%03d", d, n); printf "%s", $0 > f; close(f) }'

for f in data/fuels.csv data/cycles/hwfet_mph.csv data/transmissions/*.csv \
         data/engines/2016_Honda_1.5L_L15B7_map.csv \
         data/measured/anl_d3_2018_toyota_camry_xle/camry_d3_phase_summary.csv \
         tests/errors/data/*.csv; do
  cp "$f" "$c/csv/$(printf '%s' "$f" | tr '/' '_')"
done
# JSON results (compare A.json B.json): a shipped vehicle's pinned results and hand cases
cp tests/results/camry_2018_hwfet.json "$c/json/camry_hwfet.json"
printf '{"a": [1, 2.5e-3, null, true, "x\\u00e9"], "b": {"c": -0}}' >"$c/json/small.json"
printf '[[[[[[1]]]]]]' >"$c/json/nested.json"
du -sh "$c"
