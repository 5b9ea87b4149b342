#!/usr/bin/env python3
# validate_fleet_roadload.py: the Table 7 roadload floor (MR 10, AR 20, RR 20) on the exemplars.
"""Usage: validate_fleet_roadload.py ALPHASIM SRCDIR OUTDIR

For each diagrams/vehicles/exemplar_*.xml: run `alphasim test VEH -c combined --json` as is
and with the roadload package that `alphasim fleet roadload --set-args` computes from the
vehicle's root parameters (etw, A_target, B_target, C_target), also with each of the three
changes alone, and compare the combined CO2 change with the paper's Table 7 (package 4 -> 5,
the same engine and transmission with MR 10, AR 20, RR 20). Writes OUTDIR/fleet_roadload.md;
exit 1 when a class misses the floor (|ours - paper| <= TOL points), 2 on an error.
"""
import json
import math
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

# ALPHA_PAPER.txt, Table 7: combined CO2 [g/mi] of packages 4 and 5 (future ATK 14:1 cEGR CDA
# engine, future 8AT, future electrical; package 5 adds MR 10, AR 20, RR 20).
TABLE7 = {
    "lpw_lrl": ("LPW_LRL", 172.86, 147.62),
    "mpw_lrl": ("MPW_LRL", 191.98, 163.67),
    "hpw": ("HPW", 244.95, 209.81),
    "lpw_hrl": ("LPW_HRL", 211.12, 178.89),
    "mpw_hrl": ("MPW_HRL", 263.60, 225.77),
    "truck": ("TRUCK", 302.61, 258.74),
}
ORDER = ["lpw_lrl", "mpw_lrl", "hpw", "lpw_hrl", "mpw_hrl", "truck"]
PACKAGE = (10, 20, 20)  # MR, AR, RR [%]
# The floor, fixed before the first run: each class within TOL percentage points of its own
# Table 7 reduction (the paper's classes span 14.3-15.3 %).
TOL = 2.0
UNITS = {"etw": "lb", "A_target": "lbf", "B_target": "lbf/mph", "C_target": "lbf/mph^2",
         "engine_power": "hp", "n_60mph": "rpm"}
# The paper's Table 7 packages are performance-neutral ("Performance neutrality"): package 5's
# engine is the smallest whose performance sum is no worse than the baseline's, with the final
# drive from the target engine speed at 60 mph for its displacement. Here: proportional
# resizing of the exemplar's map (engine_power; displacement follows it) and n_60mph moved
# along our fitted curve's slope (alphasim fleet final-drive) from the exemplar's setting.
# Diagnostic (not the floor): also with the paper's future vintage (shifting, lockup, cold
# start, final drive target - 250 rpm) and future electrical system (290 W at 75 %, regen).
FUTURE = ["vintage=future", "electrical_vintage=future", "electrical_load=290[W]"]


def root_params(path):
    """The vehicle's etw, A/B/C_target, each a plain number in the unit above."""
    out = {}
    for p in ET.parse(path).getroot().findall("param"):
        name = p.get("name")
        if name in UNITS:
            if p.get("unit") != UNITS[name]:
                raise SystemExit(f"{path}: param {name}: unit {p.get('unit')!r}, expected "
                                 f"{UNITS[name]!r}")
            out[name] = float(p.get("value"))
    missing = set(UNITS) - set(out)
    if missing:
        raise SystemExit(f"{path}: missing root params {sorted(missing)}")
    return out


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        raise SystemExit(f"failed ({r.returncode}): {' '.join(cmd)}")
    return r.stdout


def combined(alphasim, veh, sets):
    cmd = [alphasim, "test", veh, "-c", "combined", "--json"]
    for s in sets:
        cmd += ["--set", s]
    d = json.loads(run(cmd))
    worst = max(d["tests"][t]["total"]["outside_tolerance_s"] for t in ("ftp", "hwfet"))
    return d["combined"]["co2_g_per_mi"], worst


def converter_sets(alphasim, key):
    """The converter of the class by the paper's rule (alphasim fleet trans): stall K-factor at
    1.15 x the engine's maximum torque and the stall torque ratio, truck or car, set in the
    transmission subsystem (whose own k_stall is the car rule for every vehicle)."""
    kind = "truck" if key == "truck" else "car"
    out = dict(l.split("=", 1) for l in
               run([alphasim, "fleet", "trans", "--engine-torque", "1", "--base-torque", "1",
                    "--kind", kind]).split())
    rated = float(out["rated_torque"].split("[")[0])  # per N*m of engine torque: 1.15
    stall = float(out["stall_speed"].split("[")[0])
    return [f"vehicle/transmission/k_stall={stall!r} / sqrt({rated!r} * engine_max_torque)",
            f"vehicle/transmission/tr_stall={out['tr_stall']}"]


def perf_sum(alphasim, veh, sets):
    cmd = [alphasim, "test", veh, "-c", "perf", "--json"]
    for s in sets:
        cmd += ["--set", s]
    return json.loads(run(cmd))["tests"]["perf"]["performance_sum_s"]


def fd_slope(alphasim):
    """c1 of the present target rpm60 = c0 + c1 ln(disp) fitted by alphasim fleet final-drive."""
    m = re.search(r"rpm60 = (\S+) ([+-]\S+) ln", run([alphasim, "fleet", "final-drive"]))
    if not m:
        raise SystemExit("alphasim fleet final-drive: no fit in its output")
    return float(m.group(2))


class Engine:
    """The engine size and its final drive: engine_power P [hp] and n_60mph for it."""

    def __init__(self, prm, c1):
        self.p0, self.n0, self.c1 = prm["engine_power"], prm["n_60mph"], c1

    def sets(self, p, future):
        n = self.n0 + self.c1 * math.log(p / self.p0) - (FUTURE_DROP if future else 0)
        return [f"engine_power={p!r}[hp]", f"n_60mph={n!r}[rpm]"]


FUTURE_DROP = 250.0  # rpm: paper, "Final Drive Ratio"


def neutral_power(alphasim, veh, eng, base_sets, pkg_sets, future):
    """The smallest engine_power [hp] (to 0.1 hp) whose performance sum with the package is no
    worse than the baseline's: bisection, the sum falling with power."""
    target = perf_sum(alphasim, veh, base_sets + eng.sets(eng.p0, future))
    lo, hi = 0.6 * eng.p0, eng.p0
    assert perf_sum(alphasim, veh, pkg_sets + eng.sets(hi, future)) <= target
    while hi - lo > 0.1:
        mid = 0.5 * (lo + hi)
        if perf_sum(alphasim, veh, pkg_sets + eng.sets(mid, future)) <= target:
            hi = mid
        else:
            lo = mid
    return hi


def package_sets(alphasim, prm, mr, ar, rr):
    out = run([alphasim, "fleet", "roadload", "--etw", repr(prm["etw"]),
               "--A", repr(prm["A_target"]), "--B", repr(prm["B_target"]),
               "--C", repr(prm["C_target"]), "--mr", str(mr), "--ar", str(ar),
               "--rr", str(rr), "--set-args"])
    return out.split()


def main():
    if len(sys.argv) != 4:
        sys.stderr.write(__doc__)
        return 2
    alphasim, src, outdir = sys.argv[1:]
    os.makedirs(outdir, exist_ok=True)
    mr, ar, rr = PACKAGE
    rows, ok = [], True
    c1 = fd_slope(alphasim)
    for key in ORDER:
        cls, p4, p5 = TABLE7[key]
        veh = os.path.join(src, "diagrams", "vehicles", f"exemplar_{key}.xml")
        prm = root_params(veh)
        eng = Engine(prm, c1)
        conv = converter_sets(alphasim, key)
        sets = conv + package_sets(alphasim, prm, mr, ar, rr)
        base, tol0 = combined(alphasim, veh, conv)
        # the powertrain held
        fixed, tol1 = combined(alphasim, veh, sets)
        alone = []
        for one in ((mr, 0, 0), (0, ar, 0), (0, 0, rr)):
            co2, _ = combined(alphasim, veh, conv + package_sets(alphasim, prm, *one))
            alone.append(100 * (1 - co2 / base))
        # performance-neutral (the floor)
        pn = neutral_power(alphasim, veh, eng, conv, sets, False)
        neut, tol2 = combined(alphasim, veh, sets + eng.sets(pn, False))
        # future vintage and electrical, performance-neutral
        fb, tol3 = combined(alphasim, veh, FUTURE + conv + eng.sets(eng.p0, True))
        pf = neutral_power(alphasim, veh, eng, FUTURE + conv, FUTURE + sets, True)
        fn, tol4 = combined(alphasim, veh, FUTURE + sets + eng.sets(pf, True))
        paper = 100 * (1 - p5 / p4)
        ours = 100 * (1 - neut / base)
        worst = max(tol0, tol1, tol2, tol3, tol4)
        hit = abs(ours - paper) <= TOL and worst <= 0.5
        ok = ok and hit
        rows.append(dict(cls=cls, base=base, neut=neut, ours=ours, paper=paper,
                         fixed=100 * (1 - fixed / base), alone=alone, p0=eng.p0, pn=pn,
                         n60=eng.sets(pn, False)[1], fut=100 * (1 - fn / fb), pf=pf,
                         sets=sets[len(conv):], conv=conv, tol=worst, hit=hit))
    lines = [
        "# Table 7 roadload step: MR 10 %, AR 20 %, RR 20 % on the six exemplars",
        "",
        f"Floor: each class's combined CO2 reduction with the package and the "
        f"performance-neutral engine within {TOL:g} points of the paper's Table 7 package "
        "4 -> 5 figure, every run following its trace (at most 0.5 s outside the tolerance).",
        "",
        "| class | base -> package [g/mi] | engine [hp]: base -> neutral | ours | paper "
        "(pkg 4 -> 5) | difference | floor |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['cls']} | {r['base']:.2f} -> {r['neut']:.2f} | {r['p0']:g} -> {r['pn']:.1f} "
            f"| {r['ours']:.2f} % | {r['paper']:.2f} % | {r['ours'] - r['paper']:+.2f} | "
            f"{'pass' if r['hit'] else 'MISS'} |")
    lines += ["", "Diagnostics (not the floor): the powertrain held (the package's roadload "
              "alone; also each change alone), and the performance-neutral package with the "
              "future vintage and electrical system (`" + " ".join(FUTURE) +
              "`, final drive target - 250 rpm):", "",
              "| class | engine held | MR / AR / RR alone, engine held | future, neutral "
              "engine [hp] | future, neutral | paper | worst time outside tolerance |",
              "|---|---|---|---|---|---|---|"]
    for r in rows:
        a = r["alone"]
        lines.append(f"| {r['cls']} | {r['fixed']:.2f} % | {a[0]:.2f} / {a[1]:.2f} / "
                     f"{a[2]:.2f} % | {r['pf']:.1f} | {r['fut']:.2f} % | {r['paper']:.2f} % | "
                     f"{r['tol']:g} s |")
    lines += ["", "Converter (every run of the class): `" + "`, `".join(rows[0]["conv"]) +
              "` for the cars, `" + "`, `".join(rows[-1]["conv"]) + "` for the truck "
              "(`alphasim fleet trans`).", ""]
    lines += ["", f"Final drive: n_60mph moved along the fitted curve's slope c1 = {c1:g} rpm "
              "per unit ln(displacement) (`alphasim fleet final-drive`).", "",
              "Package parameters (`alphasim fleet roadload --set-args`) and the neutral "
              "engine's final-drive target:", ""]
    for r in rows:
        lines.append(f"- {r['cls']}: `{' '.join(r['sets'])}`, `{r['n60']}`")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(outdir, "fleet_roadload.md"), "w") as f:
        f.write(text)
    sys.stdout.write(text)
    print("fleet roadload floor:", "pass" if ok else "MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
