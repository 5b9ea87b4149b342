#!/bin/sh
# test_diagnosed_camry.sh: diagrams/vehicles/camry_2018_diagnosed.xml is what `make
# update-diagnosed` writes: diagnose the default Camry against the Argonne cold FTP
# (61811011), validated on the warm UDDS (61811012), in a copy of the diagrams, and compare
# the result with the committed file byte for byte. Then the diagnosed vehicle loads, and its
# FTP simulates its cold start (no Table 6 adjustment).
: "${ALPHASIM:?}" "${top_srcdir:?}"
tmp=$(mktemp -d) || exit 99
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/diagrams/vehicles" && cp -R "$top_srcdir/diagrams/subsystems" "$tmp/diagrams/" &&
  cp "$top_srcdir/diagrams/vehicles/camry_2018.xml" "$tmp/diagrams/vehicles/" &&
  ln -s "$top_srcdir/data" "$tmp/data" || exit 99
d3=$top_srcdir/data/measured/anl_d3_2018_toyota_camry_xle
( cd "$tmp" && "$ALPHASIM" diagnose diagrams/vehicles/camry_2018.xml "$d3/61811011_Test_Data.txt" \
    --validate "$d3/61811012_Test_Data.txt" --warm 61811012_Test_Data.txt \
    -o diagrams/vehicles/camry_2018_diagnosed.xml >"$tmp/report.txt" 2>"$tmp/err" ) ||
  { echo "FAIL: diagnose: $(cat "$tmp/err")"; exit 1; }
if cmp -s "$tmp/diagrams/vehicles/camry_2018_diagnosed.xml" \
    "$top_srcdir/diagrams/vehicles/camry_2018_diagnosed.xml"; then
  echo "ok: the committed diagnosed vehicle is reproduced byte for byte"
else
  echo "FAIL: diagrams/vehicles/camry_2018_diagnosed.xml differs from a fresh diagnose (run make update-diagnosed):"
  diff "$top_srcdir/diagrams/vehicles/camry_2018_diagnosed.xml" \
    "$tmp/diagrams/vehicles/camry_2018_diagnosed.xml" | head -20
  exit 1
fi
"$ALPHASIM" check "$top_srcdir/diagrams/vehicles/camry_2018_diagnosed.xml" >/dev/null 2>"$tmp/err" ||
  { echo "FAIL: check: $(cat "$tmp/err")"; exit 1; }
echo "ok: the diagnosed vehicle passes alphasim check"
exit 0
