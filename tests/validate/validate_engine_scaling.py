#!/usr/bin/env python3
"""validate_engine_scaling.py: `make validate`'s engine-scaling comparison (the paper's Table 5
in spirit): measured maps scaled to the displacement of another measured map, their BSFC
difference (`alphasim engine compare`) and the cycle CO2 of the default vehicle with each map
(`alphasim test`). Writes OUT_DIR/report.md and the pictures; exits 1 when a command fails
(there is no pass/fail floor on the differences: the engines are different designs).

usage: validate_engine_scaling.py ALPHASIM SRCDIR OUT_DIR
"""
import csv
import json
import os
import subprocess
import sys

ENG = {
    "ford": ("2013_Ford_1.6L_EcoBoost_map.csv", "Ford 1.6 L EcoBoost (turbo)"),
    "honda": ("2016_Honda_1.5L_L15B7_map.csv", "Honda 1.5 L L15B7 (turbo)"),
    "mazda": ("2018_Mazda_2.5L_Skyactiv-G_map.csv", "Mazda 2.5 L Skyactiv-G (NA)"),
    "toyota": ("2018_Toyota_2.5L_A25A-FKS_map.csv", "Toyota 2.5 L A25A-FKS (NA)"),
}
NOADJ = ["--no-heat", "--no-friction", "--no-knock"]
# the phases of Table 5 and the weighted results: (label, test, phase or None for weighted)
PHASES = [("UDDS bag 1 (FTP bag 1)", "ftp", "bag1"), ("UDDS bag 2 (FTP bag 2)", "ftp", "bag2"),
          ("HWFET", "hwfet", "hwfet"), ("US06 bag 1 (city)", "us06", "city"),
          ("US06 bag 2 (highway)", "us06", "highway"), ("FTP-75 weighted", "ftp", None),
          ("combined 55/45", "combined", None)]


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write("validate_engine_scaling: failed (%d): %s\n%s" %
                         (p.returncode, " ".join(cmd), p.stderr))
        raise SystemExit(1)
    return p.stdout


def header_value(path, key):
    """displacement_L= of a map's metadata line."""
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            for tok in line[1:].split():
                if tok.startswith(key + "="):
                    return float(tok.split("=", 1)[1])
    raise SystemExit("validate_engine_scaling: %s: no %s=" % (path, key))


def max_wot(path):
    with open(path) as f:
        rows = csv.DictReader(l for l in f if not l.startswith("#"))
        return max(float(r["wot[N*m]"]) for r in rows)


def main():
    if len(sys.argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    alphasim, src, out = sys.argv[1:]
    os.makedirs(out, exist_ok=True)
    emaps = os.path.join(src, "data", "engines")
    vehicle = os.path.join(src, "diagrams", "vehicles", "camry_2018.xml")
    path = {k: os.path.join(emaps, v[0]) for k, v in ENG.items()}
    disp = {k: header_value(p, "displacement_L") for k, p in path.items()}

    # the scaled maps: each turbo engine to the other's displacement, with and without the
    # adjustments (proportional resizing only)
    maps = {}
    for a, b in (("ford", "honda"), ("honda", "ford")):
        for tag, extra in (("", []), ("_prop", NOADJ)):
            name = "%s_to_%s%s" % (a, b, tag)
            maps[name] = os.path.join(out, name + ".csv")
            cmd = [alphasim, "engine", "scale", path[a], "--displacement", "%g" % disp[b],
                   "-o", maps[name], "-q"] + extra
            if not tag:
                cmd += ["--plot", os.path.join(out, name + "_adjustments.png"), "--size", "800x540"]
            run(cmd)
    # Figure 11 in spirit: an NA engine upsized (the knock adjustment applies)
    maps["mazda_to_3.0"] = os.path.join(out, "mazda_to_3.0.csv")
    run([alphasim, "engine", "scale", path["mazda"], "--displacement", "3.0", "-o",
         maps["mazda_to_3.0"], "-q", "--plot", os.path.join(out, "mazda_to_3.0_adjustments.png"),
         "--size", "800x540"])
    for k in ENG:
        maps[k] = path[k]

    # BSFC differences of the maps
    pairs = [("ford_to_honda", "honda", "Ford 1.6 scaled to 1.498 L / Honda 1.5"),
             ("ford_to_honda_prop", "honda", "Ford 1.6 proportionally resized to 1.498 L / Honda 1.5"),
             ("ford", "honda", "Ford 1.6 as measured / Honda 1.5 (no scaling)"),
             ("honda_to_ford", "ford", "Honda 1.5 scaled to 1.596 L / Ford 1.6"),
             ("honda_to_ford_prop", "ford", "Honda 1.5 proportionally resized to 1.596 L / Ford 1.6"),
             ("mazda", "toyota", "Mazda 2.5 / Toyota 2.5 (two NA designs of one size)")]
    bsfc = []
    for a, b, label in pairs:
        pic = []
        if a == "ford_to_honda":
            pic = ["-o", os.path.join(out, "ford_to_honda_vs_honda.png"), "--size", "800x540"]
        text = run([alphasim, "engine", "compare", maps[a], maps[b]] + pic)
        line = [l for l in text.splitlines() if l.startswith("mean ")][0]
        bsfc.append((label, line))

    # the vehicle with each map
    co2 = {}
    runs = [("honda", "Honda 1.5 L (measured)"), ("ford_to_honda", "Ford 1.6 scaled to 1.498 L"),
            ("ford_to_honda_prop", "Ford 1.6 proportionally resized to 1.498 L"),
            ("ford", "Ford 1.6 L (measured)"), ("honda_to_ford", "Honda 1.5 scaled to 1.596 L"),
            ("honda_to_ford_prop", "Honda 1.5 proportionally resized to 1.596 L"),
            ("toyota", "Toyota 2.5 L (measured)"), ("mazda", "Mazda 2.5 L (measured)")]
    for k, _ in runs:
        m = maps[k]
        text = run([alphasim, "test", vehicle, "--cycle", "ftp,hwfet,us06,combined", "--json",
                    "--set", "engine_map=" + os.path.abspath(m),
                    "--set", "engine_max_torque=%g[N*m]" % max_wot(m),
                    "--set", "displacement=%g[L]" % header_value(m, "displacement_L")])
        j = json.loads(text)
        row = []
        for _, test, phase in PHASES:
            if test == "combined":
                row.append(j["combined"]["co2_g_per_mi"])
            elif phase is None:
                row.append(j["tests"][test]["weighted"]["co2_g_per_mi"])
            else:
                row.append([p for p in j["tests"][test]["phases"] if p["name"] == phase][0]
                           ["co2_g_per_mi"])
        co2[k] = row

    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("# Engine scaling against measured maps (make validate)\n\n")
        f.write("Vehicle: %s (its engine parameters set to each map: engine_map, "
                "engine_max_torque = the map's highest WOT torque, displacement).\n\n" %
                os.path.relpath(vehicle, src))
        f.write("## BSFC of the maps (equal speed and torque, below both WOT curves)\n\n")
        f.write("| maps (A / B) | A / B - 1 |\n|---|---|\n")
        for label, line in bsfc:
            f.write("| %s | %s |\n" % (label, line))
        for src_, dst in (("ford", "honda"), ("honda", "ford")):
            sc, pr = "%s_to_%s" % (src_, dst), "%s_to_%s_prop" % (src_, dst)
            f.write("\n## CO2 [g/mi]: %s scaled to the %s's displacement, against the %s\n\n" %
                    (ENG[src_][1], ENG[dst][1], ENG[dst][1]))
            f.write("| cycle | %s | %s, unscaled | proportionally resized | scaled (Eq. 1, 2%s) |\n"
                    "|---|---|---|---|---|\n" % (dict(runs)[dst], dict(runs)[src_],
                                                  ", 4-7" if disp[dst] > disp[src_] else ""))
            for i, (label, _, _) in enumerate(PHASES):
                vb = co2[dst][i]
                cells = ["%.1f (%+.2f %%)" % (co2[k][i], 100 * (co2[k][i] / vb - 1))
                         for k in (src_, pr, sc)]
                f.write("| %s | %.1f | %s |\n" % (label, vb, " | ".join(cells)))
        f.write("\n## CO2 [g/mi], the reference: two NA designs of one size, no scaling\n\n")
        f.write("| cycle | Toyota 2.5 L (measured) | Mazda 2.5 L (measured) |\n|---|---|---|\n")
        for i, (label, _, _) in enumerate(PHASES):
            f.write("| %s | %.1f | %.1f (%+.2f %%) |\n" %
                    (label, co2["toyota"][i], co2["mazda"][i],
                     100 * (co2["mazda"][i] / co2["toyota"][i] - 1)))
    sys.stdout.write(open(os.path.join(out, "report.md")).read())
    return 0


if __name__ == "__main__":
    sys.exit(main())
