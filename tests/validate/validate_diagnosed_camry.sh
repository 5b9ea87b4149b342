#!/bin/sh
# validate_diagnosed_camry.sh ALPHASIM SRCDIR OUTDIR: `make validate`'s floors of the measured-
# data loop on the Argonne D3 Camry: diagnose the default vehicle on the cold FTP (61811011),
# validate on the warm UDDS (61811012): FTP-75 composite within 1.5 % after the loop, each bag
# within 3 %, the warm UDDS's fuel-rate RMSE down by at least a third, the validation test
# improving; and one UDDS-length test diagnosed with the full library within 30 s. Writes
# OUTDIR/diagnose_camry.md and .json; exit 1 when a floor is missed.
a=$1 src=$2 out=$3
d3=$src/data/measured/anl_d3_2018_toyota_camry_xle
mkdir -p "$out" || exit 2
"$a" diagnose "$src/diagrams/vehicles/camry_2018.xml" "$d3/61811011_Test_Data.txt" \
  --validate "$d3/61811012_Test_Data.txt" --warm 61811012_Test_Data.txt --data "$src/data" \
  --json >"$out/diagnose_camry.json" || exit 2
"$a" diagnose "$src/diagrams/vehicles/camry_2018.xml" "$d3/61811011_Test_Data.txt" \
  --validate "$d3/61811012_Test_Data.txt" --warm 61811012_Test_Data.txt --data "$src/data" \
  >"$out/diagnose_camry.txt" || exit 2
# the speed floor: one UDDS-length test (the warm UDDS) with the whole library
start=$(date +%s.%N)
"$a" diagnose "$src/diagrams/vehicles/camry_2018.xml" "$d3/61811012_Test_Data.txt" --warm all \
  --data "$src/data" --json >"$out/diagnose_udds.json" || exit 2
end=$(date +%s.%N)
python3 - "$out" "$start" "$end" <<'PY'
import json, sys
out, t0, t1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
d = json.load(open(out + "/diagnose_camry.json"))
b, a = d["before"], d["after"]
vb, va = d["validation"]["before"], d["validation"]["after"]
rows = []
def floor(what, value, ok):
    rows.append((what, value, ok))
floor("FTP-75 composite within 1.5 % after the loop",
      "%+.1f %% -> %+.1f %%" % (b["ftp_composite"]["fuel_error_pct"], a["ftp_composite"]["fuel_error_pct"]),
      abs(a["ftp_composite"]["fuel_error_pct"]) <= 1.5)
bags = [p for p in a["phases"] if p["phase"] in ("bag1", "bag2", "bag3")]
floor("each bag within 3 % after the loop", ", ".join("%s %+.1f %%" % (p["phase"], p["fuel_error_pct"]) for p in bags),
      all(abs(p["fuel_error_pct"]) <= 3 for p in bags))
floor("warm UDDS (validation) fuel-rate RMSE down by at least a third",
      "%.3f -> %.3f g/s" % (vb["fuel_rmse_gps"], va["fuel_rmse_gps"]), va["fuel_rmse_gps"] <= vb["fuel_rmse_gps"] * 2 / 3)
floor("the validation test improves (total fuel error)",
      "%+.1f %% -> %+.1f %%" % (vb["fuel_error_pct"], va["fuel_error_pct"]), abs(va["fuel_error_pct"]) < abs(vb["fuel_error_pct"]))
floor("one UDDS-length test with the full library within 30 s", "%.1f s" % (t1 - t0), t1 - t0 <= 30)
with open(out + "/diagnose_camry.md", "w") as f:
    f.write("| floor | result | met |\n|---|---|---|\n")
    for w, v, ok in rows:
        f.write("| %s | %s | %s |\n" % (w, v, "yes" if ok else "no"))
for w, v, ok in rows:
    print("%s: %s: %s" % ("PASS" if ok else "FAIL", w, v))
sys.exit(0 if all(ok for _, _, ok in rows) else 1)
PY
