#!/usr/bin/python3
"""How much of the field's correlation a correlated packing keeps (issue 17), and where the rest goes.

    /usr/bin/python3 bench/correlation_retention.py [--only NAME,...] [--seeds N] [--rerun] [--report-only]

Packs bench/scenes/correlated_medium.toml (sigma = 0.5, l = 6 mm, about 5.7 mean diameters, in a period of
5 lengths) with the overrides of each series, over several seeds, and prints a markdown table per series:
the correlation of ln r at one correlation length along x, y and z over the field's exp(-1), the fitted
lengths over the asked ones, the lateral travel by phase (stats.json rearrangement.travel), the interior
porosity, the solid volume lost to lock-up, the radii's moments against the number distribution's, and
the time. Records are cached in bench/results/correlation_retention.json.
"""
import argparse
import math
import pathlib
import statistics
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import porepack_runs as pr  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "correlation_retention.json"
SCENE = pr.ROOT / "bench" / "scenes" / "correlated_medium.toml"
AXES = "xyz"


def radii_digest(out):
    """Moments of ln r over every sphere of the packing (the size distribution kept or not)."""
    logs = []
    with open(out / "packing.csv") as f:
        next(f)
        for line in f:
            logs.append(math.log(float(line.rsplit(",", 1)[1])))
    mean = statistics.fmean(logs)
    return {"count": len(logs), "mean_ln_r": mean, "sd_ln_r": statistics.pstdev(logs, mean)}


# Each series: name -> list of (label, overrides). The seeds are added to each.
def series():
    even = ['correlation.placement="even_solid"']
    out = {
        "placement": [
            ("paper, rcp", []),
            ("even_solid, rcp", even),
            ("paper, rlp", ['packing.preset="rlp"']),
            ("even_solid, rlp", even + ['packing.preset="rlp"']),
        ],
        "sigma 0.3": [
            ("paper, rcp", ["sizes.sigma=0.3"]),
            ("even_solid, rcp", even + ["sizes.sigma=0.3"]),
            ("paper, rlp", ["sizes.sigma=0.3", 'packing.preset="rlp"']),
            ("even_solid, rlp", even + ["sizes.sigma=0.3", 'packing.preset="rlp"']),
        ],
        "anisotropic": [
            ("paper, rcp", ["correlation.lengths=[0.006,0.002,0.002]"]),
            ("even_solid, rcp", even + ["correlation.lengths=[0.006,0.002,0.002]"]),
        ],
    }
    return out


def run_series(cache, name, rows, seeds, rerun):
    scene = SCENE.read_text()
    for label, overrides, *env in rows:
        for seed in range(1, seeds + 1):
            key = f"{name} | {label} | seed={seed}"
            pr.run(cache, key, scene, overrides + [f"packing.seed={seed}"], rerun=rerun, digest=radii_digest, env=env[0] if env else None)


def mean_se(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return "—"
    m = statistics.fmean(values)
    if len(values) < 2:
        return f"{m:.2f}"
    return f"{m:.2f} ± {statistics.stdev(values) / math.sqrt(len(values)):.2f}"


def report(cache, name, rows, seeds):
    lines = [f"### {name}\n",
             "| placement, preset | rho(l) / field's, x | y | z | fitted length / field's, x | y | z | lateral travel (D): freeing | descent | choice | interior porosity | solid lost | mean ln r, sd ln r | time (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label, overrides, *_ in rows:
        recs = [cache.data.get(f"{name} | {label} | seed={s}") for s in range(1, seeds + 1)]
        recs = [r for r in recs if r]
        if not recs:
            continue
        c = [r["stats"]["correlation"] for r in recs]
        kept = [mean_se([x["retained_at_l"][a] for x in c]) for a in AXES]
        fitted = [mean_se([x["packed_fit"][a]["length"] / x["field_fit"][a]["length"] if x["packed_fit"][a]["length"] > 0 else None
                           for x in c]) for a in AXES]
        d = [r["stats"]["mean_diameter"] for r in recs]
        travel = [mean_se([r["stats"]["rearrangement"]["travel"][p]["lateral_rms"] / r["stats"]["mean_diameter"] for r in recs])
                  for p in ("freeing", "descent", "choice")]
        porosity = mean_se([r["stats"]["interior"]["porosity"] for r in recs]).replace("0.", ".")
        lost = mean_se([r["stats"]["rearrangement"]["volume_lost_fraction"] for r in recs])
        moments = f"{statistics.fmean(r['digest']['mean_ln_r'] for r in recs):.3f}, {statistics.fmean(r['digest']['sd_ln_r'] for r in recs):.3f}"
        wall = statistics.fmean(r["wall_seconds"] for r in recs)
        del d
        lines.append(f"| {label} | " + " | ".join(kept + fitted + travel) + f" | {porosity} | {lost} | {moments} | {wall:.1f} |")
    lines.append(f"\n{len(rows)} rows of {seeds} seeds each; ± one standard error over the seeds.\n")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default="", help="comma-separated series names")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    a = ap.parse_args()
    cache = pr.Cache(RESULTS)
    all_series = series()
    names = [n for n in all_series if not a.only or n in a.only.split(",")]
    for n in names:
        if not a.report_only:
            run_series(cache, n, all_series[n], a.seeds, a.rerun)
        print(report(cache, n, all_series[n], a.seeds))


if __name__ == "__main__":
    main()
