#!/usr/bin/python3
"""How close [packing] target_porosity gets, against what its pilots cost (docs/validation.md, "Target porosity").

    /usr/bin/python3 bench/target_porosity.py [--rerun] [--label NAME]

Packs the validation's 20 000-sphere cubes (bench/validation.py scene()) at sigma = 0, 0.3 and 0.5, each with five
targets spread over the range between the rcp and rlp presets' interior porosity of that sigma (cached in
bench/results/validation.json), for pilot_count 1000, 4000 (the default) and 16000, and records the porosity the
packing achieved (stats.json calibration.achieved_porosity, its bulk window), the index chosen, the pilots, and the
time of the calibration and of the whole `porepack pack`. Records are cached in bench/results/target_porosity.json
under `--label` (default "bisect", today's calibration; "ladder" holds the runs of the calibration before it, measured
in the same sitting), so that two revisions can be compared in one sitting. Prints the section.
"""
import argparse
import pathlib
import statistics
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import porepack_runs as pr  # noqa: E402
import validation  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "target_porosity.json"
SIGMAS = (0.0, 0.3, 0.5)
FRACTIONS = (0.1, 0.3, 0.5, 0.7, 0.9)  # of the way from the rcp preset's porosity to the rlp preset's
PILOTS = (1000, 4000, 16000)
# The labels the section shows: the calibration before 2026-12-22 (the ladder of indices alone) and today's (the ladder,
# then bisection between the rungs that bracket the target).
LABELS = (("ladder", "ladder alone (before 2026-12-22)"), ("bisect", "ladder and bisection"))
N = validation.SIGMA_N


def preset_range(sigma):
    """The rcp and rlp presets' interior porosity at `sigma` (bench/validation.py's sigma series)."""
    v = pr.Cache(pr.ROOT / "bench" / "results" / "validation.json").data
    return tuple(v[f"sigma preset={p} sigma={sigma} N={N}"]["stats"]["interior"]["porosity"] for p in ("rcp", "rlp"))


def targets(sigma):
    lo, hi = preset_range(sigma)
    return [round(lo + f * (hi - lo), 4) for f in FRACTIONS]


def key(label, sigma, target, pilots):
    return f"{label} | sigma={sigma} target={target} pilots={pilots}"


def run(cache, label, rerun):
    for pilots in PILOTS:
        for sigma in SIGMAS:
            for t in targets(sigma):
                pr.run(cache, key(label, sigma, t, pilots), validation.scene(N, sigma),
                       [f"packing.target_porosity={t}", f"packing.pilot_count={pilots}", "analysis.rdf=false"], rerun=rerun)


def section(cache):
    out = ["### Target porosity", "",
           "`[packing] target_porosity` chooses the porosity index I on pilot packings ([algorithm.md](algorithm.md#target-porosity)). "
           f"Made by `/usr/bin/python3 bench/target_porosity.py` (records in `bench/results/target_porosity.json`): {N} spheres "
           "in a cube, five targets from 10% to 90% of the way from the rcp preset's interior porosity to the rlp preset's at "
           "each sigma, for three pilot sizes (`pilot_count`, default 4000), with the calibration before 2026-12-22 and "
           "today's, one sitting (2026-12-22, alone on the machine). Error: the packing's bulk porosity less the target; "
           "time: the calibration (stats.json `timings.calibration`) and the whole `porepack pack`.", "",
           "| calibration | pilot_count | sigma | mean abs error | largest abs error | within 0.005 | pilots | calibration (s) | whole (s) |",
           "|---|---|---|---|---|---|---|---|---|"]
    for label, name in LABELS:
        for pilots in PILOTS:
            for sigma in SIGMAS:
                recs = [cache.data.get(key(label, sigma, t, pilots)) for t in targets(sigma)]
                recs = [r for r in recs if r]
                if not recs:
                    continue
                errs = [abs(r["stats"]["calibration"]["achieved_porosity"] - r["stats"]["calibration"]["target_porosity"]) for r in recs]
                npilots = statistics.fmean(len(r["stats"]["calibration"]["pilots"]) for r in recs)
                out.append(f"| {name} | {pilots} | {sigma:g} | {statistics.fmean(errs):.4f} | {max(errs):.4f} | "
                           f"{sum(e <= 0.005 for e in errs)} of {len(errs)} | {npilots:.1f} | "
                           f"{statistics.fmean(r['stats']['timings']['calibration'] for r in recs):.2f} | "
                           f"{statistics.fmean(r['wall_seconds'] for r in recs):.2f} |")
    out += ["", "With the ladder alone (I = 1, 2, 3, 5, 8, 12, 16, 20) the error is the rungs': at sigma = 0.3 and 0.5 neighbouring "
                "rungs near the dense end gave porosities 0.015 to 0.03 apart, more than the pilots' own noise, so a larger pilot "
                "did not help (largest error 0.0108 at every pilot size). Bisecting between the rungs that bracket the target "
                "(about two pilots more, the calibration 1.2 to 1.5 times as long) meets every target within 0.005 at the default "
                "4000 (largest 0.0043), and within 0.0013 at 16000 for about four times the default's calibration time; at 1000, "
                "one target in five at sigma = 0.3 and 0.5 stays up to 0.010 off (the pilots' noise).",
            "", "Each target at the default pilot_count:", "",
            "| sigma | target | calibration | I chosen | pilot's porosity | achieved | error |", "|---|---|---|---|---|---|---|"]
    for sigma in SIGMAS:
        for t in targets(sigma):
            for label, name in LABELS:
                r = cache.data.get(key(label, sigma, t, 4000))
                if r:
                    c = r["stats"]["calibration"]
                    pilot = next(p["porosity"] for p in c["pilots"] if p["porosity_index"] == c["porosity_index"])
                    out.append(f"| {sigma:g} | {t:.4f} | {name} | {c['porosity_index']} | {pilot:.4f} | {c['achieved_porosity']:.4f} | "
                               f"{c['achieved_porosity'] - t:+.4f} |")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--label", default="bisect")
    a = ap.parse_args()
    cache = pr.Cache(RESULTS)
    if not a.report_only:
        run(cache, a.label, a.rerun)
    print("\n".join(section(cache)))


if __name__ == "__main__":
    main()
