#!/usr/bin/env python3
"""validate_diagnose.py: `make validate`'s synthetic floors for `alphasim diagnose`: every library
effect alone on each cycle that exercises it (named first, total-fuel error cut by 75 %), two
effects at once, noise only (nothing added in at least 19 of 20 seeds), and an effect outside the
library (a fuel-meter drift: nothing forced into a wrong effect). Writes a Markdown report.

usage: validate_diagnose.py ALPHASIM VEHICLE DATA_DIR OUT_DIR [--quick] [--only EFFECT|pairs]
(--only: that effect's single tests, or only the pairs)
"""
import json
import os
import random
import subprocess
import sys
import time

# What each effect's magnitude is, and the shapes drawn for it (block parameters, SI unless a
# unit is given). The magnitude parameter is scaled so that the effect moves the cycle's fuel by
# a random 1.5 to 6 % (the range); where the effect cannot reach 1.5 % on a cycle at
# its bound (neutral idle), it is used at a random 70 to 100 % of its bound and the report says
# so.
EFFECTS = {
    "cold_start": dict(amp="gain", a0=0.3, lo=0.02, hi=1.5, cycles=["udds", "hwfet", "us06"],
                       shape=lambda r: {"tau": "%.0f" % r.uniform(100, 500)}),
    "transient_fuel": dict(amp="k", a0=1.0, lo=0.05, hi=10, cycles=["udds", "us06"],
                           shape=lambda r: {"tau": "%.2f" % r.uniform(0.3, 1.5)}),
    "dfco_refuel": dict(amp="gain", a0=3.0, lo=0.1, hi=5, cycles=["udds", "us06"],
                        shape=lambda r: {"t_decay": "%.1f" % r.uniform(4, 12), "t_min": "1"}),
    "upshift_fuel": dict(amp="gain", a0=0.3, lo=0.02, hi=3, cycles=["udds", "us06"],
                         shape=lambda r: {"duration": "%.2f" % r.uniform(0.4, 1.5)}),
    "accessory_load": dict(amp="P", a0=300, lo=20, hi=3000, cycles=["udds", "hwfet", "us06"],
                           shape=lambda r: {}),
    "mass_offset": dict(amp="dm", a0=200, lo=10, hi=800, cycles=["udds", "us06"],
                        shape=lambda r: {}),
    "road_grade": dict(amp="grade", a0=0.005, lo=0.0002, hi=0.05,
                       cycles=["udds", "hwfet", "us06"], shape=lambda r: {}),
    "spin_loss": dict(amp="T_ref", a0=3.0, lo=0.1, hi=15, cycles=["udds", "hwfet", "us06"],
                      shape=lambda r: {}),
    "tc_slip": dict(amp="slip", a0=60 * 3.14159265 / 30, lo=0.5, hi=200 * 3.14159265 / 30,
                    cycles=["udds", "hwfet", "us06"], shape=lambda r: {}),
    "tire_slip": dict(amp="gain", a0=3.0, lo=0.1, hi=5, cycles=["udds", "us06"],
                      shape=lambda r: {}),
    "neutral_idle": dict(amp="fraction", a0=1.0, lo=0.7, hi=1.0, cycles=["udds"], bounded=True,
                         shape=lambda r: {"delay": "%.1f" % r.uniform(0, 2)}),
    "shift_speed": dict(amp="dw", a0=200 * 3.14159265 / 30, lo=-600 * 3.14159265 / 30,
                        hi=1000 * 3.14159265 / 30, cycles=["udds", "hwfet"], signed=True,
                        shape=lambda r: {}),
    "dfco_window": dict(amp="dw", a0=-400 * 3.14159265 / 30, lo=-600 * 3.14159265 / 30,
                        hi=-50 * 3.14159265 / 30, cycles=["udds"], bounded=True,
                        shape=lambda r: {"dt": "%.1f" % r.uniform(-2, -1)}),
}
PAIRS = [("cold_start", "accessory_load", "udds"), ("neutral_idle", "mass_offset", "udds"),
         ("transient_fuel", "road_grade", "us06"), ("tc_slip", "upshift_fuel", "udds")]


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p.stdout


class Ctx:
    def __init__(self, alphasim, vehicle, data, out):
        self.a, self.v, self.data, self.out = alphasim, vehicle, data, out

    def synth(self, path, cycle, effects, chain, seed, warm=False, drift=None):
        cmd = [self.a, "synth", self.v, "--cycle", cycle, "-o", path, "--data", self.data,
               "--seed", str(seed), "--lag", "%.2f" % chain["lag"], "--noise",
               "%.3f" % chain["noise"], "--noise-rel", "%.3f" % chain["rel"]]
        for name, params in effects:
            cmd += ["--effect", name]
            for k, v in params.items():
                cmd += ["--param", "%s=%s" % (k, v)]
        if warm:
            cmd.append("--warm")
        if drift:
            cmd += ["--drift", drift]
        outp = run(cmd)
        # "(+2.56 %)" is the effect's change of the cycle's fuel
        return float(outp.split("(")[-1].split("%")[0])

    def diagnose(self, path, warm=False):
        cmd = [self.a, "diagnose", self.v, path, "--json", "--data", self.data]
        if warm:
            cmd += ["--warm", "all"]
        t0 = time.time()
        d = json.loads(run(cmd))
        d["_wall_s"] = time.time() - t0
        return d


def draw_effect(ctx, name, cycle, rnd, seed, chain, tmp):
    """Parameters of `name` moving the fuel by a random 1.5-6 % (or within its bound)."""
    spec = EFFECTS[name]
    params = spec["shape"](rnd)
    target = rnd.uniform(1.5, 6.0)
    sign = rnd.choice([-1, 1]) if spec.get("signed") else 1
    a = spec["a0"] * sign
    if spec.get("bounded"):
        a = spec["lo"] + rnd.uniform(0, 1) * (spec["hi"] - spec["lo"])
        params[spec["amp"]] = "%.6g" % a
        pct = ctx.synth(tmp, cycle, [(name, params)], chain, seed)
        return params, pct, target
    pct = 0
    for _ in range(5):
        params[spec["amp"]] = "%.6g" % a
        pct = ctx.synth(tmp, cycle, [(name, params)], chain, seed)
        if 1.5 <= abs(pct) <= 6.0:
            break
        if abs(pct) < 1e-6:
            a *= 4
        else:
            a *= target / abs(pct)
        a = max(spec["lo"], min(spec["hi"], a))
    return params, pct, target


def main():
    args = sys.argv[1:]
    quick = "--quick" in args
    only = None
    if "--only" in args:
        only = args[args.index("--only") + 1]
        args = [x for x in args if x not in ("--only", only)]
    args = [x for x in args if x != "--quick"]
    if len(args) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    ctx = Ctx(*args)
    os.makedirs(ctx.out, exist_ok=True)
    rnd = random.Random(20261218)
    lines, single, pairs, nulls, drifts = [], [], [], [], []

    def chain_draw():
        return {"lag": rnd.uniform(0, 2.5), "noise": rnd.uniform(0.01, 0.04),
                "rel": rnd.uniform(0.0, 0.03)}

    seed = 100
    for name, spec in EFFECTS.items():
        if only and name != only:
            continue
        for cycle in spec["cycles"][: 1 if quick else None]:
            seed += 1
            chain = chain_draw()
            tmp = os.path.join(ctx.out, "%s_%s.csv" % (name, cycle))
            params, pct, target = draw_effect(ctx, name, cycle, rnd, seed, chain, tmp)
            d = ctx.diagnose(tmp)
            first = d["added"][0]["effect"] if d["added"] else "-"
            b, a = d["before"]["fuel_error_pct"], d["after"]["fuel_error_pct"]
            cut = 1 - abs(a) / abs(b) if b else 0
            ok = first == name and cut >= 0.75
            single.append(ok)
            lines.append("| %s | %s | %s | %+.2f %% | %s | %s | %+.2f %% | %+.2f %% | %.0f %% | %.0f s | %s |" % (
                name, cycle, ", ".join("%s=%s" % kv for kv in params.items()), pct,
                first, ", ".join(x["effect"] for x in d["added"][1:]) or "-", b, a, 100 * cut,
                d["_wall_s"], "yes" if ok else "**no**"))
            print(lines[-1], flush=True)
    if not only or only == "pairs":
        for e1, e2, cycle in PAIRS[: 1 if quick else None]:
            seed += 1
            chain = chain_draw()
            tmp = os.path.join(ctx.out, "pair_%s_%s.csv" % (e1, e2))
            # each at a magnitude that alone moves the cycle's fuel by 1.5-6 % (as single ones)
            p1, _, _ = draw_effect(ctx, e1, cycle, rnd, seed, chain, tmp)
            p2, _, _ = draw_effect(ctx, e2, cycle, rnd, seed, chain, tmp)
            pct = ctx.synth(tmp, cycle, [(e1, p1), (e2, p2)], chain, seed)
            d = ctx.diagnose(tmp)
            names = [x["effect"] for x in d["added"]]
            ok = e1 in names and e2 in names
            pairs.append(ok)
            lines.append("| %s + %s | %s | %s | %+.2f %% | %s | | %+.2f %% | %+.2f %% | | %.0f s | %s |" % (
                e1, e2, cycle, "; ".join(", ".join("%s=%s" % kv for kv in p.items()) for p in (p1, p2)),
                pct, ", ".join(names) or "-", d["before"]["fuel_error_pct"],
                d["after"]["fuel_error_pct"], d["_wall_s"], "yes" if ok else "**no**"))
            print(lines[-1], flush=True)
    if not only:
        for k in range(4 if quick else 20):
            seed += 1
            chain = chain_draw()
            cycle = ["udds", "hwfet", "us06"][k % 3]
            tmp = os.path.join(ctx.out, "null_%d.csv" % k)
            ctx.synth(tmp, cycle, [], chain, seed)
            d = ctx.diagnose(tmp)
            names = [x["effect"] for x in d["added"]]
            nulls.append(not names)
            lines.append("| noise only (seed %d) | %s | | | %s | | %+.2f %% | %+.2f %% | | %.0f s | %s |" % (
                seed, cycle, ", ".join(names) or "-", d["before"]["fuel_error_pct"],
                d["after"]["fuel_error_pct"], d["_wall_s"], "yes" if not names else "**no**"))
            print(lines[-1], flush=True)
        for k, (cycle, drift) in enumerate([("udds", "700:1369:0.05"), ("hwfet", "300:765:0.06")]
                                           [: 1 if quick else None]):
            seed += 1
            chain = chain_draw()
            tmp = os.path.join(ctx.out, "drift_%d.csv" % k)
            ctx.synth(tmp, cycle, [], chain, seed, drift=drift)
            d = ctx.diagnose(tmp)
            names = [x["effect"] for x in d["added"]]
            ok = not names or d["unexplained_pct"] >= 50
            drifts.append(ok)
            lines.append("| meter drift %s | %s | | | %s | | %+.2f %% | %+.2f %% | unexplained %.0f %% | %.0f s | %s |" % (
                drift, cycle, ", ".join(names) or "-", d["before"]["fuel_error_pct"],
                d["after"]["fuel_error_pct"], d["unexplained_pct"], d["_wall_s"], "yes" if ok else "**no**"))
            print(lines[-1], flush=True)
    floors = []
    if single:
        share = sum(single) / len(single)
        floors.append(("single effects named first with >= 75 % error cut", "%d of %d (%.0f %%)" % (sum(single), len(single), 100 * share), share >= 0.9))
    if pairs:
        floors.append(("two effects at once: both found", "%d of %d" % (sum(pairs), len(pairs)), all(pairs)))
    if nulls:
        floors.append(("noise only: nothing added", "%d of %d" % (sum(nulls), len(nulls)), sum(nulls) >= len(nulls) - len(nulls) // 20))
    if drifts:
        floors.append(("meter drift: nothing added or most unexplained", "%d of %d" % (sum(drifts), len(drifts)), all(drifts)))
    with open(os.path.join(ctx.out, "diagnose_report.md"), "w") as f:
        f.write("| floor | result | met |\n|---|---|---|\n")
        for what, res, ok in floors:
            f.write("| %s | %s | %s |\n" % (what, res, "yes" if ok else "no"))
        f.write("\n| case | cycle | injected | fuel change | named first | then | error before | after | cut | time | ok |\n"
                "|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(lines) + "\n")
    for what, res, ok in floors:
        print("%s: %s: %s" % ("PASS" if ok else "FAIL", what, res))
    return 0 if all(ok for _, _, ok in floors) else 1


if __name__ == "__main__":
    sys.exit(main())
