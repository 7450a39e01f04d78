#!/usr/bin/python3
"""What g(r) from a subset of reference spheres costs and how far it lies from g(r) of every centre (issue 19).

    /usr/bin/python3 bench/rdf_sampling.py [--rerun] [--report-only]

For N = 2e4, 2e5 and 1e6 uniform spheres (rcp, a cube) one packing is made by `porepack pack` with the default
[analysis] keys, timed as a user runs it, and then measured again by `porepack analyze` at [analysis] rdf_error = 0
(every centre in the bulk window a reference), 0.03, 0.01 (the default) and 0.003. For each: the RDF's own time
(stats.json timings.rdf), the references, the error stated at one diameter, and the deviation from the rdf_error = 0
curve over the bins from 1 D on: the largest |g - g_all|, and the largest |g - g_all| over the error stated for its bin
(the shells grow as s^2, so the error falls as 1/s). With POREPACK_BEFORE set to an older binary the whole pack is
also timed with it, in the same sitting. Cached in bench/results/rdf_sampling.json; writes docs/rdf-sampling.md.
"""
import argparse
import csv
import io
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import porepack_runs as pr  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "rdf_sampling.json"
SIZES = [20_000, 200_000, 1_000_000]
ERRORS = [0.0, 0.03, 0.01, 0.003]
BEFORE = os.environ.get("POREPACK_BEFORE")


def timed(cmd):
    start = time.perf_counter()
    proc = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}")
    return wall, int(proc.stderr.strip().splitlines()[-1])


def curve(folder):
    rows = list(csv.DictReader(io.StringIO((folder / "rdf.csv").read_text())))
    return [float(r["r_over_mean_diameter"]) for r in rows], [float(r["g"]) for r in rows]


def run_size(cache, n, rerun):
    key = f"N={n}"
    if key in cache.data and not rerun:
        return
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-rdf-"))
    try:
        scene = pr.scene_text(n, 0.0, pr.cube_width(n, 0.0)) + ""
        scene = scene.replace("[packing]\n", '[packing]\npreset = "rcp"\n')
        (work / "scene.toml").write_text(scene)
        rec = {"scene": scene, "analyze": {}}
        for name, binary in (("after", str(pr.BINARY)), ("before", BEFORE)):
            if not binary:
                continue
            out = work / f"pack_{name}"
            wall, peak = timed([binary, "--quiet", "pack", str(work / "scene.toml"), "-o", str(out)])
            stats = json.loads((out / "stats.json").read_text())
            rec[f"pack_{name}"] = {"wall": wall, "peak_kB": peak, "timings": stats["timings"], "count": stats["count"],
                                   "command": f"{'porepack' if name == 'after' else '$POREPACK_BEFORE'} pack scene.toml -o P"}
            print(f"{key} pack ({name}): {wall:.1f} s, rdf {stats['timings'].get('rdf', 0):.1f} s", flush=True)
        for e in ERRORS:
            out = work / f"analyze_{e}"
            wall, peak = timed([str(pr.BINARY), "--quiet", "analyze", str(work / "pack_after"), "-o", str(out),
                                "--set", f"analysis.rdf_error={e}"])
            stats = json.loads((out / "stats.json").read_text())
            r, g = curve(out)
            rec["analyze"][str(e)] = {"wall": wall, "rdf_seconds": stats["timings"]["rdf"], "rdf": stats["rdf"], "r": r, "g": g,
                                      "command": f"porepack analyze P -o A --set analysis.rdf_error={e}"}
            print(f"{key} rdf_error {e}: rdf {stats['timings']['rdf']:.2f} s, {stats['rdf']['reference_spheres']} references", flush=True)
        cache.data[key] = rec
        cache.save()
    finally:
        shutil.rmtree(work, ignore_errors=True)


def deviation(full, part):
    r, g0, g = full["r"], full["g"], part["g"]
    e1 = part["rdf"]["relative_error_at_1"]
    first = next(k for k, x in enumerate(r) if x > 1.0)
    worst = max(abs(g[k] - g0[k]) for k in range(first, len(r)))
    scaled = max(abs(g[k] - g0[k]) / max(g0[k], 1e-12) / (e1 * r[first] / r[k]) for k in range(first, len(r)) if g0[k] > 0.1)
    return worst, scaled


def report(cache):
    out = ["# g(r) from a subset of reference spheres", "",
           "Made by `/usr/bin/python3 bench/rdf_sampling.py` (cache `bench/results/rdf_sampling.json`, each run with its command). "
           "Uniform spheres, rcp, a cube. `pack` is the whole `porepack pack` with the default keys (its RDF at the default "
           "rdf_error), `before` the same with the binary before the subset and the cell-sorted walk; the rows below it are "
           "`porepack analyze` of that packing at each `[analysis] rdf_error` (0: every centre of the bulk window a reference). "
           "Deviation: from the rdf_error = 0 curve over the bins from 1 D on; `in stated errors`: the largest of "
           "|g - g_all| / g_all over the error stated for the bin (rdf_error's at 1 D, falling as 1/s).", ""]
    for key in sorted(cache.data, key=lambda k: int(k.split("=")[1])):
        rec = cache.data[key]
        n = rec["pack_after"]["count"]
        line = f"## {n} spheres\n\n`porepack pack`: {rec['pack_after']['wall']:.1f} s wall (rearrangement {rec['pack_after']['timings']['rearrangement']:.1f} s, " \
               f"RDF {rec['pack_after']['timings'].get('rdf', 0):.2f} s)"
        if "pack_before" in rec:
            b = rec["pack_before"]
            line += f"; before: {b['wall']:.1f} s (rearrangement {b['timings']['rearrangement']:.1f} s, RDF {b['timings'].get('rdf', 0):.2f} s)"
        out += [line + ".", "", "| rdf_error | references | of centres | error stated at 1 D | RDF (s) | largest abs deviation | in stated errors |",
                "|---|---|---|---|---|---|---|"]
        full = rec["analyze"]["0.0"]
        for e in ERRORS:
            a = rec["analyze"][str(e)]
            dev = ("-", "-") if e == 0 else tuple(f"{v:.3g}" for v in deviation(full, a))
            out.append(f"| {e:g} | {a['rdf']['reference_spheres']} | {a['rdf']['centres']} | {a['rdf']['relative_error_at_1']:.2g} | "
                       f"{a['rdf_seconds']:.2f} | {dev[0]} | {dev[1]} |")
        out.append("")
    out += ["Reading: the deviation is the largest over the 200 bins from 1 to 5 D, of a curve whose reference (every centre) "
            "has its own error; for independent normal errors the largest of 200 would be about 2.6 to 3 of them, which is what "
            "the subsets show: the stated error holds. Below a few tens of thousands of centres in the window the default "
            "(0.01) takes them all. The whole command's other measurements (contacts, porosity, the profile) are in its "
            "timings in the cache; docs/performance_notes.md states them against issue 19's goals.", ""]
    (pr.ROOT / "docs" / "rdf-sampling.md").write_text("\n".join(out) + "\n")
    print("wrote docs/rdf-sampling.md")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    args = ap.parse_args()
    cache = pr.Cache(RESULTS)
    if not args.report_only:
        for n in SIZES:
            run_size(cache, n, args.rerun)
    report(cache)


if __name__ == "__main__":
    main()
