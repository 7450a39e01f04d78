#!/usr/bin/env python3
"""The sampling error of k: how k spreads between boxes of one medium against the box's size.

    /usr/bin/python3 bench/sampling_error.py [--rerun] [--report-only] [--only SERIES] [--np N]

For each box size (4, 6, 8 and 10 mean diameters D wide) one tall packing of uniform spheres (rcp,
d = 0.5 mm, the quick start's) and of sigma = 0.5 (rcp) is packed, and K disjoint cubic boxes are cut
from its bulk window, one above the other with equal gaps, the way `[flow] samples = K` cuts them.
Each box is meshed and solved at `draft` by porepack's own case and Allrun on N MPI ranks (default 2),
and its k, porosity, cells, wall times and the Allrun's peak memory (the largest process) are cached
in bench/results/sampling_error.json. The report, docs/sampling-error.md and
docs/figures/sampling_error.png, gives per size the boxes' k, its mean, standard deviation and the
standard error of the mean. POREPACK names the binary (default build/release/bin/porepack).
"""
import argparse
import json
import math
import pathlib
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from porepack_runs import BINARY, Cache, ROOT  # noqa: E402

CACHE = ROOT / "bench" / "results" / "sampling_error.json"
DOC = ROOT / "docs" / "sampling-error.md"
FIGURE = ROOT / "docs" / "figures" / "sampling_error.png"
RADIUS = 2.5e-4  # the quick start's spheres
MARGIN = 3.0  # [analysis] margin, mean diameters: the bulk window's distance from floor and top
GAP = 1.0  # between boxes, mean diameters
# (series name, sigma, {box width in D: boxes}). Fewer boxes where each costs more.
SERIES = [("uniform", 0.0, {4: 8, 6: 6, 8: 4, 10: 3}),
          ("sigma0.5", 0.5, {4: 6, 6: 4, 8: 3})]


def scene(sigma, width_d, count, seed=1):
    width = width_d * 2 * RADIUS
    dist = 'distribution = "uniform"' if sigma == 0 else f'distribution = "lognormal"\nsigma = {sigma}'
    return (f'description = "sampling error: {width_d} D boxes, sigma {sigma}"\n'
            f"[domain]\nsize = [{width!r}, {width!r}]\n[sizes]\n{dist}\nmedian_radius = {RADIUS!r}\n"
            f'[packing]\ncount = {count}\npreset = "rcp"\nseed = {seed}\n[analysis]\nmargin = {MARGIN}\n'
            f'[flow]\naccuracy = "draft"\n')


def count_for(sigma, width_d, boxes):
    """Spheres that make a bulk window tall enough for `boxes` boxes with gaps (porosity 0.40 assumed, 10% spare)."""
    mean_r3 = math.exp(4.5 * sigma * sigma) if sigma else 1.0  # E[r^3] / r_o^3, untruncated log-normal
    height = boxes * width_d + (boxes + 1) * GAP + 2 * MARGIN + 2  # in median diameters; +2: the top is rough
    return int(1.1 * height * width_d ** 2 * 0.6 / (math.pi / 6 * mean_r3))


def boxes_in(window, height, k):
    """K boxes of `height` in the window, equal gaps below, between and above (as [flow] samples cuts them)."""
    z_lo, z_hi = window
    gap = (z_hi - z_lo - k * height) / (k + 1)
    if gap < 0:
        raise RuntimeError(f"window {window} holds fewer than {k} boxes of {height}")
    return [(z_lo + gap + i * (height + gap), z_lo + gap + i * (height + gap) + height) for i in range(k)]


def porepack(*args):
    proc = subprocess.run([str(BINARY), "--quiet", *args], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"porepack {' '.join(args)} failed:\n{proc.stdout}\n{proc.stderr}")
    return proc


def run_series(cache, name, sigma, sizes, np, rerun, only_width=None):
    for width_d, k in sizes.items():
        if only_width and width_d != only_width:
            continue
        keys = [f"{name} {width_d}D box {i + 1}" for i in range(k)]
        if all(key in cache.data for key in keys) and not rerun:
            continue
        work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-sampling-"))
        try:
            count = count_for(sigma, width_d, k)
            (work / "scene.toml").write_text(scene(sigma, width_d, count))
            start = time.perf_counter()
            porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"))
            pack_wall = time.perf_counter() - start
            stats = json.loads((work / "pk" / "stats.json").read_text())
            width = width_d * 2 * RADIUS
            for i, (z0, z1) in enumerate(boxes_in(stats["porosity_window"], width, k)):
                key = keys[i]
                if key in cache.data and not rerun:
                    continue
                case = work / f"case{i + 1}"
                porepack("case", str(work / "pk"), "-o", str(case), "--set", f"mesh.box_z=[{z0!r}, {z1!r}]")
                start = time.perf_counter()
                proc = subprocess.run(["/usr/bin/time", "-f", "%M", "./Allrun", "-np", str(np)], cwd=case, capture_output=True, text=True)
                wall = time.perf_counter() - start
                if proc.returncode != 0:
                    rec = {"failed": proc.stderr.strip().splitlines()[-2:], "allrun_wall": wall}
                    print(f"{key}: Allrun failed after {wall:.0f} s: {rec['failed']}", flush=True)
                else:
                    porepack("permeability", str(case))
                    res = json.loads((case / "results.json").read_text())
                    snappy = case / "log.snappyHexMesh"
                    rec = {
                        "k": res["permeability"]["m2"], "k_over_d2": res["permeability"]["k_over_d2"],
                        "diameter": res["permeability"]["diameter"], "porosity_mesh": res["porosity"]["mesh"],
                        "porosity_box": res["porosity"]["box_packed"], "cells": res["mesh"]["cells"],
                        "spheres": json.loads((case / "case.json").read_text())["spheres"]["tile"],
                        "allrun_wall": wall, "peak_kB": int(proc.stderr.strip().splitlines()[-1]),
                        "converged": res["converged"],
                    }
                    print(f"{key}: k = {rec['k']:.5g}, porosity {rec['porosity_box']:.4f}, {rec['cells']} cells, "
                          f"{rec['spheres']} spheres, Allrun {wall:.0f} s, peak {rec['peak_kB'] / 1e6:.2f} GB", flush=True)
                rec.update({"box_z": [z0, z1], "np": np, "pack_count": count, "pack_wall": pack_wall,
                            "packing_porosity": stats["porosity"], "window": stats["porosity_window"],
                            "command": f"porepack pack SCENE -o PK; porepack case PK -o CASE --set mesh.box_z=[{z0:.6g}, {z1:.6g}]; "
                                       f"./Allrun -np {np}; porepack permeability CASE",
                            "scene": scene(sigma, width_d, count)})
                cache.data[key] = rec
                cache.save()
                shutil.rmtree(case, ignore_errors=True)
        finally:
            shutil.rmtree(work, ignore_errors=True)


def summary(cache, name, width_d):
    recs = [v for k, v in sorted(cache.data.items()) if k.startswith(f"{name} {width_d}D box ") and "k" in v]
    if not recs:
        return None
    ks = [r["k"] for r in recs]
    mean = statistics.fmean(ks)
    sd = statistics.stdev(ks) if len(ks) > 1 else float("nan")
    return {"recs": recs, "n": len(ks), "mean": mean, "sd": sd, "cv": sd / mean, "se": sd / math.sqrt(len(ks)) / mean,
            "spheres": statistics.fmean(r["spheres"] for r in recs), "cells": statistics.fmean(r["cells"] for r in recs),
            "wall": statistics.fmean(r["allrun_wall"] for r in recs), "peak": max(r["peak_kB"] for r in recs) / 1e6,
            "por_sd": statistics.stdev(r["porosity_box"] for r in recs) if len(recs) > 1 else float("nan"),
            "kd2": statistics.fmean(r["k_over_d2"] for r in recs)}


def report(cache):
    lines = ["# Sampling error: how much k depends on which box", "",
             "Made by `/usr/bin/python3 bench/sampling_error.py` (cache `bench/results/sampling_error.json`). For each box width "
             "one tall packing (rcp, d = 0.5 mm median) is packed and K disjoint cubic boxes are cut from its bulk window "
             f"(`[analysis] margin = {MARGIN:g}`), one above the other with equal gaps of about {GAP:g} D, as `[flow] samples = K` "
             "cuts them. Each box is meshed and solved at `draft` (16 cells per D) by porepack's case and `./Allrun -np 2`. "
             "`sd` is the boxes' standard deviation of k relative to their mean, `se` the standard error of the mean of the K "
             "boxes (sd / sqrt K). Allrun is the mean wall time of one box (meshing and solving on 2 ranks) and peak the largest "
             "process's resident memory, from `/usr/bin/time`.", ""]
    for name, sigma, sizes in SERIES:
        lines += [f"## {'Uniform spheres' if sigma == 0 else f'Log-normal, sigma = {sigma}'}", "",
                  "| box (D) | boxes | spheres per box | cells per box | mean k (m^2) | k/D^2 | sd of k | se of the mean | sd of box porosity | Allrun per box (s) | peak (GB) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for width_d in sizes:
            s = summary(cache, name, width_d)
            if not s:
                lines.append(f"| {width_d} | not measured | | | | | | | | | |")
                continue
            lines.append(f"| {width_d} | {s['n']} | {s['spheres']:.0f} | {s['cells']:.3g} | {s['mean']:.4g} | {s['kd2']:.4g} | "
                         f"{100 * s['cv']:.1f}% | {100 * s['se']:.1f}% | {s['por_sd']:.4f} | {s['wall']:.0f} | {s['peak']:.2f} |")
        lines += ["", "Each box:", "", "| box (D) | z (mm) | spheres | porosity as packed | k (m^2) |", "|---|---|---|---|---|"]
        for width_d in sizes:
            s = summary(cache, name, width_d)
            for r in (s["recs"] if s else []):
                lines.append(f"| {width_d} | {1e3 * r['box_z'][0]:.2f} to {1e3 * r['box_z'][1]:.2f} | {r['spheres']} | "
                             f"{r['porosity_box']:.4f} | {r['k']:.4g} |")
        lines.append("")
    DOC.write_text("\n".join(lines) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: the figure is not made", file=sys.stderr)
        return
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, sigma, sizes in SERIES:
        pts = [(w, summary(cache, name, w)) for w in sizes]
        pts = [(w, s) for w, s in pts if s and s["n"] > 1]
        if pts:
            ax.plot([w for w, _ in pts], [100 * s["cv"] for _, s in pts], "o-", label=f"sd between boxes, sigma = {sigma:g}")
    ax.set_xlabel("box width (mean diameters)")
    ax.set_ylabel("spread of k between boxes (%)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURE, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--only", help="one series (uniform, sigma0.5), optionally with a width: uniform:6")
    ap.add_argument("--np", type=int, default=2)
    args = ap.parse_args()
    cache = Cache(CACHE)
    if not args.report_only:
        for name, sigma, sizes in SERIES:
            only_width = None
            if args.only:
                want, _, w = args.only.partition(":")
                if want != name:
                    continue
                only_width = int(w) if w else None
            run_series(cache, name, sigma, sizes, args.np, args.rerun, only_width)
    report(cache)


if __name__ == "__main__":
    main()
