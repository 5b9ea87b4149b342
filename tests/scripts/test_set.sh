#!/bin/sh
# test_set.sh: --set keeps units: a bare number is in the unit the parameter is written in, a
# number with a unit is converted or refused when its dimension differs, an expression may use
# the parameter's own value from the file, nested parameters are reached by instance path;
# unknown names get "did you mean", unknown instance paths their path (exit 2, one message).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
ok() { echo "ok: $*"; }
car=$top_srcdir/diagrams/vehicles/camry_2018.xml
data=$top_srcdir/data

# HWFET CO2 g/mi of the Camry with the overrides given
co2() {
  "$ALPHASIM" test "$car" --data "$data" --cycle hwfet --json "$@" >"$tmp/t.json" 2>"$tmp/err" \
    || { echo "error: $(cat "$tmp/err")"; return; }
  python3 -c 'import json,sys; print("%.4f" % json.load(open(sys.argv[1]))["tests"]["hwfet"]["weighted"]["co2_g_per_mi"])' "$tmp/t.json"
}
base=$(co2)
bare=$(co2 --set etw=4000)
lb=$(co2 --set 'etw=4000[lb]')
kg=$(co2 --set 'etw=1814.36948[kg]')
self=$(co2 --set 'etw=1.1*etw')
self_lb=$(co2 --set 'etw=3987.5[lb]')
# etw is written in lb (3625 lb): a bare 4000 is 4000 lb, not 4000 kg
[ "$bare" = "$lb" ] && [ "$bare" != "$base" ] && ok "a bare number takes the parameter's unit (lb)" \
  || fail "bare $bare, 4000[lb] $lb, base $base"
python3 -c "import sys; a, b, c = map(float, sys.argv[1:]); assert abs(a - b) < 1e-3 and 1.005 < a / c < 1.03, (a, b, c)" \
  "$kg" "$lb" "$base" && ok "a number with a unit is converted (1814.37 kg = 4000 lb; +10 % mass, +1.7 % CO2)" \
  || fail "kg $kg, lb $lb, base $base"
[ "$self" = "$self_lb" ] && ok "etw=1.1*etw uses the file's value (3987.5 lb)" || fail "self $self, 3987.5[lb] $self_lb"
nested=$(co2 --set vehicle/transmission/shift_time=0.3)
nested2=$(co2 --set 'vehicle/transmission/shift_time=0.6*shift_time')
[ "$nested" = "$nested2" ] && [ "$nested" != "$base" ] && case $nested in error*) false ;; esac \
  && ok "a nested parameter by instance path, with its own value" || fail "nested $nested, $nested2, base $base"

# the JSON says where its results come from: the version, the overrides, every input file with
# its FNV-1a 64-bit fingerprint (checked here against an independent computation)
"$ALPHASIM" test "$car" --data "$data" --cycle hwfet --json --set 'etw=4000[lb]' >"$tmp/p.json" 2>"$tmp/err" \
  || fail "provenance run: $(cat "$tmp/err")"
python3 - "$tmp/p.json" "$car" <<'PY' && ok "the JSON's provenance: version, overrides, inputs with fingerprints" || fail "provenance: $(head -c 600 "$tmp/p.json")"
import json, os, sys
d = json.load(open(sys.argv[1]))
assert d["alphasim_version"] and d["overrides"] == ["etw=4000[lb]"], d["overrides"]
paths = [x["path"] for x in d["inputs"]]
assert len(paths) == len(set(paths)), paths
def fnv(p):
    h = 14695981039346656037
    for b in open(p, "rb").read():
        h = ((h ^ b) * 1099511628211) % 2**64
    return "%016x" % h
for want in ("camry_2018.xml", "transmission_at.xml", "fuels.csv", "hwfet_mph.csv", "A25A-FKS_map.csv"):
    hit = [x for x in d["inputs"] if x["path"].endswith(want)]
    assert hit, (want, paths)
    assert hit[0]["fnv1a64"] == fnv(hit[0]["path"]), hit[0]
PY

# bad overrides: exit 2, one message naming what is wrong, nothing on stdout
expect_err() { # WANT ARGS...
  want=$1
  shift
  "$ALPHASIM" test "$car" --data "$data" --cycle hwfet "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  if [ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] && grep -qF -e "$want" "$tmp/err"; then
    ok "refused: $*"
  else
    fail "$* (exit $rc): $(cat "$tmp/err")"
  fi
}
expect_err "--set etw=4000[m]: unit 'm' does not fit parameter 'etw' (written in lb)" --set 'etw=4000[m]'
expect_err "the diagram has no parameter 'etv' (did you mean 'etw'?)" --set etv=4000
expect_err "--set vehicle/transmision/shift_time=0.3: the diagram has no subsystem instance 'vehicle/transmision'" \
  --set vehicle/transmision/shift_time=0.3
expect_err "subsystem 'vehicle/transmission' has no parameter 'shift_tme' (did you mean 'shift_time'?)" \
  --set vehicle/transmission/shift_tme=0.3
expect_err "--set 'etw': expected NAME=VALUE" --set etw
expect_err "unknown unit 'furlong'" --set 'etw=4000[furlong]'

[ $fails -eq 0 ]
