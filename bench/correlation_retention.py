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
SEEDS = 10


KEPT_STATS = ("count", "porosity", "mean_diameter", "max_overlap_relative", "interior", "correlation", "rearrangement", "timings")


def digest(out):
    """Moments of ln r over every sphere of the packing (the size distribution kept or not), and the packed
    correlation curves (radius_correlation.csv) rounded, for fits of the mean curve over seeds."""
    logs = []
    with open(out / "packing.csv") as f:
        next(f)
        for line in f:
            logs.append(math.log(float(line.rsplit(",", 1)[1])))
    mean = statistics.fmean(logs)
    rows = [line.split(",") for line in (out / "radius_correlation.csv").read_text().splitlines()[1:]]
    curves = {"lag": [float(r[0]) for r in rows]}
    for i, axis in enumerate(AXES):
        curves[axis] = [round(float(r[1 + 2 * i]), 4) if r[1 + 2 * i] != "nan" else None for r in rows]
    return {"count": len(logs), "mean_ln_r": mean, "sd_ln_r": statistics.pstdev(logs, mean), "curves": curves}


# Each series: name -> list of (label, overrides). The seeds are added to each.
def series():
    even = ['correlation.placement="even_solid"']
    flat = even + ["correlation.vertical_scale=1"]
    rlp = ['packing.preset="rlp"']

    def six(extra):
        return [
            ("paper, rcp", extra),
            ("even_solid read where placed, rcp", flat + extra),
            ("even_solid, rcp", even + extra),
            ("paper, rlp", rlp + extra),
            ("even_solid read where placed, rlp", flat + rlp + extra),
            ("even_solid, rlp", even + rlp + extra),
        ]
    def controls(stable_sites, initial_porosity=0.5, spread=None):
        # The rcp preset's controls spelled out (the preset line is taken out of the scene for these rows).
        o = even + [f"packing.stable_sites={stable_sites}", f"packing.porosity_index={stable_sites}", f"packing.initial_porosity={initial_porosity}"]
        return o + ([f"packing.site_spread={spread}"] if spread is not None else [])
    return {
        "sigma 0.5": six([]),
        "sigma 0.3": six(["sizes.sigma=0.3"]),
        "controls": [
            ("even_solid, rcp (N_s = I = 20, phi_0 = 0.5)", even),
            ("N_s = I = 1", controls(1)),
            ("N_s = I = 1, read where placed", controls(1) + ["correlation.vertical_scale=1"]),
            ("N_s = I = 5", controls(5)),
            ("N_s = I = 20, site_spread 0.3", controls(20, spread=0.3)),
            ("N_s = I = 20, site_spread 0.3, read where placed", controls(20, spread=0.3) + ["correlation.vertical_scale=1"]),
            ("N_s = I = 20, phi_0 = 0.7", controls(20, initial_porosity=0.7)),
            ("l = 12 mm", even + ["correlation.lengths=[0.012,0.012,0.012]"]),
            ("l = 3 mm", even + ["correlation.lengths=[0.003,0.003,0.003]"]),
        ],
        "anisotropic": [
            ("paper, rcp", ["correlation.lengths=[0.006,0.002,0.002]"]),
            ("even_solid, rcp", even + ["correlation.lengths=[0.006,0.002,0.002]"]),
            ("even_solid, rcp, site_spread 0.3", even + ["packing.site_spread=0.3", "correlation.lengths=[0.006,0.002,0.002]"]),
        ],
        # A smaller site spread for rlp too, with both presets' defaults again in the same sitting (the sites spread in each
        # sphere's own diameter, tried in commit 0422b4b, kept as much as this: docs/notes/site-spread-unit.md).
        "site spread": [
            ("even_solid, rcp (the same sitting)", even),
            ("even_solid, rlp (the same sitting)", even + rlp),
            ("even_solid, rlp, site_spread 0.3", even + rlp + ["packing.site_spread=0.3"]),
        ],
    }


def run_series(cache, name, rows, seeds, rerun):
    for label, overrides in rows:
        scene = SCENE.read_text()
        if any(o.startswith("packing.stable_sites") for o in overrides):
            scene = scene.replace('preset = "rcp"\n', "")
        for seed in range(1, seeds + 1):
            key = f"{name} | {label} | seed={seed}"
            record = pr.run(cache, key, scene, overrides + [f"packing.seed={seed}"], rerun=rerun, digest=digest)
            if set(record["stats"]) - set(KEPT_STATS):  # the rest of stats.json is not used here
                record["stats"] = {k: v for k, v in record["stats"].items() if k in KEPT_STATS}
                cache.save()


def exp_fit_length(lags, rho, fit_max):
    """Length of rho ~ A exp(-h / L), least squares on ln rho over lags from 2.5 mean diameters to fit_max where
    rho > 0.02, as porepack fits (analysis/radius_correlation.cpp, kFitFrom)."""
    pts = [(h, math.log(r)) for h, r in zip(lags, rho) if r is not None and h >= 2.5 and h <= fit_max and r > 0.02]
    if len(pts) < 3:
        return None
    mx = statistics.fmean(p[0] for p in pts)
    my = statistics.fmean(p[1] for p in pts)
    slope = sum((x - mx) * (y - my) for x, y in pts) / sum((x - mx) ** 2 for x, _ in pts)
    return -1 / slope if slope < 0 else None


def mean_curve_lengths(recs, axis_index):
    """The fitted length (in mean diameters) of the packed curve averaged over the seeds, and of the field's expected
    curve (C(h) - C_bar) / (1 - C_bar) over the same lags."""
    axis = AXES[axis_index]
    lags = recs[0]["digest"]["curves"]["lag"]
    d = statistics.fmean(r["stats"]["mean_diameter"] for r in recs)
    l = recs[0]["stats"]["correlation"]["lengths"][axis_index] / d
    cbar = statistics.fmean(r["stats"]["correlation"]["mean_covariance"] for r in recs)
    mean = []
    for k in range(len(lags)):
        vals = [r["digest"]["curves"][axis][k] for r in recs if k < len(r["digest"]["curves"][axis]) and r["digest"]["curves"][axis][k] is not None]
        mean.append(statistics.fmean(vals) if vals else None)
    field = [(math.exp(-h / l) - cbar) / (1 - cbar) for h in lags]
    packed, expected = exp_fit_length(lags, mean, 2 * l), exp_fit_length(lags, field, 2 * l)
    return packed / expected if packed and expected else None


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
    for label, overrides in rows:
        recs = [cache.data.get(f"{name} | {label} | seed={s}") for s in range(1, seeds + 1)]
        recs = [r for r in recs if r]
        if not recs:
            continue
        c = [r["stats"]["correlation"] for r in recs]
        kept = [mean_se([x["retained_at_l"][a] for x in c]) for a in AXES]
        fitted = []
        for i in range(3):
            ratio = mean_curve_lengths(recs, i)
            fitted.append(f"{ratio:.2f}" if ratio else "—")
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
    if name == "anisotropic":
        # Issue 17's goal: spheres 2 mm apart along x correlated at least 0.1 more than spheres 2 mm apart along z.
        for label, _ in rows:
            recs = [r for r in (cache.data.get(f"{name} | {label} | seed={s}") for s in range(1, seeds + 1)) if r]
            diffs = []
            for r in recs:
                lag = 2e-3 / r["stats"]["mean_diameter"]
                c = r["digest"]["curves"]
                diffs.append(interpolate(c["lag"], c["x"], lag) - interpolate(c["lag"], c["z"], lag))
            lines.append(f"- {label}: rho along x at 2 mm minus rho along z at 2 mm, {mean_se(diffs)}.")
        lines.append("")
    return "\n".join(lines)


def interpolate(xs, ys, x):
    for k in range(len(xs) - 1):
        if xs[k] <= x <= xs[k + 1] and ys[k] is not None and ys[k + 1] is not None:
            return ys[k] + (x - xs[k]) / (xs[k + 1] - xs[k]) * (ys[k + 1] - ys[k])
    return float("nan")


INTRO = """Issue 17: how much of the field's correlation of ln r a correlated packing keeps, and where the rest goes.
Made by `/usr/bin/python3 bench/correlation_retention.py` (records in `bench/results/correlation_retention.json`, each
with its `porepack pack` command): bench/scenes/correlated_medium.toml, a log-normal sand (r_o = 0.5 mm) with
isotropic lengths of 6 mm (about 5.7 mean diameters at sigma = 0.5) in a period of 30 mm and an initial depth of
90 mm, over {seeds} seeds (the field's seed is the packing's), each row with its overrides.

Columns: the correlation of ln r at one correlation length, packed (on the stationary interior, pairs weighted by
their volumes; [outputs.md](outputs.md)), over what the same estimator gives on the field itself in that window
(stats.json `correlation.retained_at_l`); the length of an exponential fitted to the packed curve averaged over the
seeds (lags from 2.5 mean diameters to two lengths, as stats.json fits) over that of the field's expected curve fitted
the same way (single packings' fits scatter too much to compare, in domains of a few lengths); how far the
spheres travel sideways in each phase of their settling (stats.json `rearrangement.travel`, root mean square, in
mean diameters D); the interior's porosity; the solid volume lost to lock-up; the mean and standard deviation of
ln r over all spheres (the number distribution's: ln r_o = -7.601 and 0.482 at sigma = 0.5 truncated, 0.289 at
0.3; the field's own sampling moves them between seeds); the wall time of `porepack pack`. "read where placed"
is even_solid with `vertical_scale = 1`.
"""


FINDINGS = """What the tables say (measured 2026-12-22 in one sitting, no other heavy job on the machine):

- **Where the paper's placement loses it.** Its patches of large spheres hold more solid than the rest, so overlap
  removal has to push them apart (1.35 D of lateral travel in "freeing" at sigma = 0.5 with rcp, 2.25 with rlp,
  against 0.1 and 0.8 with even_solid), 2 to 3% of the solid volume is lost to lock-up shrinks, and the radii
  drift from the number distribution (mean ln r -7.550 against -7.601). even_solid removes all three, runs faster
  (2.8 to 3.1 s against 3.8 at sigma = 0.5 with rcp; 5.6 to 6.4 against 6.5 with rlp) and keeps as much of the
  correlation or more along every axis (rlp: 0.44 to 0.72 of the field's against 0.27 to 0.29). It is the default.
- **The main remaining loss is the choice among the N_s sites.** The presets make 20 descents that start up to one
  d_c (the largest diameter, 3.4 mean diameters at sigma = 0.5) apart and keep the lowest (rcp) or highest (rlp):
  3.1 D of lateral travel at rcp, 4.8 at rlp, against 0.7 in the descent itself. With one site (N_s = I = 1) or a
  site spread of 0.3 d_c (and the depth pilot) the packing keeps 0.77 to 0.91 of the field's correlation along every axis, at an interior
  porosity of 0.41 or 0.38 against rcp's 0.35: a trade of density against structure that `[packing] site_spread`
  and `stable_sites` set (controls table). The initial porosity does not matter (phi_0 = 0.7: as phi_0 = 0.5).
  For rlp a spread of 0.3 d_c costs next to nothing: 0.72 to 0.79 of the field along every axis against 0.44 to 0.63,
  interior porosity 0.42 against 0.41, and 3.6 s against 5.7 (series "site spread", one sitting). Spreading each
  sphere's sites in its own diameter instead of d_c keeps as much as a spread of 0.3 d_c, no more (tried and not
  kept: [notes/site-spread-unit.md](notes/site-spread-unit.md)).
- **The depth pilot** (`vertical_scale`, s = 0.77 to 0.79 over the seeds at sigma = 0.5 with rcp, 0.81 at 0.3, 0.85
  to 0.89 with rlp; stats.json `timings.depth_pilot` 0.16 to 0.76 s, 1.2 s for the 12 mm lengths) restores the vertical correlation where the site choice moves spheres
  less: z from 0.66 to 0.91 of the field's at sigma = 0.3 with rcp, and from 0.65 to 0.87 with a site spread of
  0.3; at sigma = 0.5 with the presets, and with one site, the two are within a standard error of each other.
- **Goals of issue 17.** At least 80% of the field's correlation at one length along x, y and z: met at sigma = 0.3
  with rcp (1.03, 1.06, 0.91), and with one site or a site spread of 0.3 at sigma = 0.5 (0.77 to 0.91); not met by
  the presets at sigma = 0.5 (rcp 0.72, 0.77, 0.46) nor by rlp (0.44 to 0.76). Fitted lengths within 25% of the
  field's: along z (0.96 to 1.19 for even_solid with the presets), laterally mostly not (0.94 to 2.2, most above
  1.25: the packed curve is flatter than the field's, more so with larger site spreads). The anisotropic scene (6, 2, 2) mm: spheres 2 mm apart
  along x are no more alike than spheres 2 mm apart along z (-0.04 and -0.07): 2 mm is two mean diameters, where
  which spheres fit beside which, not the field, sets the correlation (the curves go negative there, which is why
  the fits start at 2.5 D); a length of 2 D cannot survive in a packing of 1 D grains. Time: even_solid is faster
  than the paper's placement in every row but the anisotropic one (2.9 s against 2.6, 1.12 times).
- Single packings scatter: one seed's rho(l) may be 0.1 to 0.2 off the mean in these domains of five lengths
  across, which is why every row is ten seeds. The correlation lengths of 12 mm (2.5 a period) and 3 mm (2.8 D)
  are outside the goals' range and show its edges: too few patches for the first, the packing's own structure
  for the second.
"""


def section(cache, seeds):
    """The section of docs/validation.md (bench/validation.py includes it)."""
    out = ["## Keeping the correlation\n", INTRO.format(seeds=seeds), FINDINGS]
    for name, rows in series().items():
        out.append(report(cache, name, rows, seeds))
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default="", help="comma-separated series names")
    ap.add_argument("--seeds", type=int, default=SEEDS)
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
