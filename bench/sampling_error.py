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
          ("sigma0.5", 0.5, {4: 6, 6: 4, 8: 4, 10: 3})]
# Boxes from independent packings, against which the boxes of one column are compared: the quick start's scene
# (300 uniform spheres, a 4 D period) with other seeds, its one centred box each.
SEEDS = range(1, 7)
QUICK_START = (ROOT / "tutorials" / "quick_start" / "scene.toml").read_text()


# Measured with porepack's meshing defaults until 2026-12-17 (one-cell triangles, level 1, 10 snapping iterations); these
# keep the runs reproducible (docs/accuracy-cost.md, "snappyHexMesh's settings", for what changed).
BEFORE = ["--set", "mesh.facet_size=1", "--set", "mesh.refinement=1", "--set", "mesh.snap_iterations=10"]
# The uniform, sigma0.5 and seeds series were measured with the periodic tile, the only z faces until 2026-12-22.
TILED = ["--set", 'mesh.z_faces="periodic"']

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


def solve(case, np, key):
    """Runs a case's Allrun on `np` ranks and porepack permeability; returns the record of k, porosities, cells, wall time
    and the largest process's peak memory, or of the failure."""
    start = time.perf_counter()
    proc = subprocess.run(["/usr/bin/time", "-f", "%M", "./Allrun", "-np", str(np)], cwd=case, capture_output=True, text=True)
    wall = time.perf_counter() - start
    if proc.returncode != 0:
        rec = {"failed": proc.stderr.strip().splitlines()[-2:], "allrun_wall": wall}
        print(f"{key}: Allrun failed after {wall:.0f} s: {rec['failed']}", flush=True)
        return rec
    porepack("permeability", str(case))
    res = json.loads((case / "results.json").read_text())
    rec = {
        "k": res["permeability"]["m2"], "k_over_d2": res["permeability"]["k_over_d2"],
        "diameter": res["permeability"]["diameter"], "porosity_mesh": res["porosity"]["mesh"],
        "porosity_box": res["porosity"]["box_packed"], "cells": res["mesh"]["cells"],
        "spheres": json.loads((case / "case.json").read_text())["spheres"]["tile"],
        "box_z": [res["box"]["lo"][2], res["box"]["hi"][2]] if "box" in res else None,
        "allrun_wall": wall, "peak_kB": int(proc.stderr.strip().splitlines()[-1]),
        "converged": res["converged"],
    }
    print(f"{key}: k = {rec['k']:.5g}, porosity {rec['porosity_box']:.4f}, {rec['cells']} cells, "
          f"{rec['spheres']} spheres, Allrun {wall:.0f} s, peak {rec['peak_kB'] / 1e6:.2f} GB", flush=True)
    return rec


def measure(cache, key, pk, case, sets, np, extra, packed_by="porepack pack SCENE -o PK"):
    """`porepack case PK -o CASE` with `sets` (--set arguments), solved on np ranks: the record of solve() with `extra`
    and the command, cached under `key`; the case is removed after."""
    porepack("case", str(pk), "-o", str(case), *sets)
    rec = solve(case, np, key)
    rec.update(extra)
    rec["command"] = f"{packed_by}; porepack case PK -o CASE {' '.join(sets)}; ./Allrun -np {np}; porepack permeability CASE"
    cache.data[key] = rec
    cache.save()
    shutil.rmtree(case, ignore_errors=True)
    return rec


def columns(cache, name, sigma, sizes, rerun, only_width):
    """For each box width whose K boxes are not all cached: (width_d, the K keys, the work folder, the column's sphere
    count, its stats.json, its packing's wall time), the column packed into the work folder, which goes after."""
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
            yield width_d, keys, work, count, json.loads((work / "pk" / "stats.json").read_text()), pack_wall
        finally:
            shutil.rmtree(work, ignore_errors=True)


def run_series(cache, name, sigma, sizes, np, rerun, only_width=None):
    for width_d, keys, work, count, stats, pack_wall in columns(cache, name, sigma, sizes, rerun, only_width):
        width = width_d * 2 * RADIUS
        for i, (z0, z1) in enumerate(boxes_in(stats["porosity_window"], width, len(keys))):
            key = keys[i]
            if key in cache.data and not rerun:
                continue
            measure(cache, key, work / "pk", work / f"case{i + 1}", ["--set", f"mesh.box_z=[{z0!r}, {z1!r}]", *BEFORE, *TILED], np,
                    {"box_z": [z0, z1], "np": np, "pack_count": count, "pack_wall": pack_wall, "packing_porosity": stats["porosity"],
                     "window": stats["porosity_window"], "scene": scene(sigma, width_d, count)})


# The same boxes as a tiled series, their top and bottom mirror planes instead of the z tiling (issue 20's z seam):
# series name, sigma, {box width in D: boxes}.
MIRROR = ["--set", 'mesh.z_faces="mirror"']
MIRROR_SERIES = [("uniform", 0.0, {4: 8, 6: 6, 8: 4}), ("sigma0.5", 0.5, {8: 4, 10: 3})]


def run_again(cache, name, sigma, sizes, np, rerun, only_width=None, label="mirror", sets=(*BEFORE, *MIRROR)):
    """Each cached box of series `name` again with `sets` (keys `name-label WD box i`): the same packing (checked: the
    periodic tile's porosity of the box is the cached one) and the same box_z."""
    for width_d, keys, work, count, stats, _ in columns(cache, f"{name}-{label}", sigma, sizes, rerun, only_width):
        for i, key in enumerate(keys):
            periodic = cache.data.get(f"{name} {width_d}D box {i + 1}")
            if not periodic or (key in cache.data and not rerun):
                continue
            z0, z1 = periodic["box_z"]
            box = f"mesh.box_z=[{z0!r}, {z1!r}]"
            check = work / f"check{i + 1}"
            porepack("case", str(work / "pk"), "-o", str(check), "--set", box, *BEFORE, *TILED)
            tile = json.loads((check / "case.json").read_text())
            shutil.rmtree(check, ignore_errors=True)
            if abs(tile["porosity"]["box_packed"] - periodic["porosity_box"]) > 1e-9:
                raise RuntimeError(f"{key}: the packing is not the one the {name} series measured (periodic tile porosity "
                                   f"{tile['porosity']['box_packed']} against {periodic['porosity_box']})")
            measure(cache, key, work / "pk", work / f"case{i + 1}", ["--set", box, *sets], np,
                    {"box_z": [z0, z1], "np": np, "pack_count": count, "packing_porosity": periodic["packing_porosity"],
                     "packing_porosity_now": stats["porosity"], "window": periodic["window"], "scene": scene(sigma, width_d, count)})


# The uniform 4 D column's boxes as a user gets them today (mirror faces, today's meshing), at draft and at standard:
# whether the spread between boxes that draft measures is the sampling error or partly the mesh's (label: --set arguments).
PRESET_SIZES = {4: 8}
PRESET_RUNS = {"today-draft": [*MIRROR], "today-standard": [*MIRROR, "--set", 'flow.accuracy="standard"']}


# Boxes of the uniform 4 D column as wide as it and taller (in D: boxes), with either kind of z faces: both faces'
# errors are a surface effect, so they shrink as the box grows taller, and k extrapolated in 1 / height tells
# each kind's limit.
TALL = {8: 5, 12: 3}


def tall_key(height_d, i, kind):
    return f"tall 4x{height_d}D box {i + 1} {kind}"


def run_tall(cache, np, rerun, only_height=None):
    width_d = 4
    count = count_for(0.0, width_d, SERIES[0][2][width_d])  # the uniform 4 D column's packing
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-tall-"))
    try:
        (work / "scene.toml").write_text(scene(0.0, width_d, count))
        porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"))
        stats = json.loads((work / "pk" / "stats.json").read_text())
        for height_d, k in TALL.items():
            if only_height and height_d != only_height:
                continue
            for i, (z0, z1) in enumerate(boxes_in(stats["porosity_window"], height_d * 2 * RADIUS, k)):
                for kind in ("periodic", "mirror"):
                    key = tall_key(height_d, i, kind)
                    if key in cache.data and not rerun:
                        continue
                    sets = ["--set", f"mesh.box_z=[{z0!r}, {z1!r}]", *BEFORE, "--set", f'mesh.z_faces="{kind}"']
                    measure(cache, key, work / "pk", work / f"case{height_d}_{i + 1}_{kind}", sets, np,
                            {"box_z": [z0, z1], "np": np, "pack_count": count, "packing_porosity": stats["porosity"],
                             "window": stats["porosity_window"], "width_d": width_d, "height_d": height_d, "z_faces": kind,
                             "scene": scene(0.0, width_d, count)})
    finally:
        shutil.rmtree(work, ignore_errors=True)


def run_seeds(cache, np, rerun):
    for seed in SEEDS:
        key = f"seeds 4D seed {seed}"
        if key in cache.data and not rerun:
            continue
        work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-seeds-"))
        try:
            (work / "scene.toml").write_text(QUICK_START)
            porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"), "--set", f"packing.seed={seed}")
            measure(cache, key, work / "pk", work / "case", [*BEFORE, *TILED], np, {"np": np, "seed": seed},
                    packed_by=f"porepack pack tutorials/quick_start/scene.toml -o PK --set packing.seed={seed}")
        finally:
            shutil.rmtree(work, ignore_errors=True)


def summary(cache, name, width_d):
    prefix = f"{name} {width_d}D seed " if name == "seeds" else f"{name} {width_d}D box "
    recs = [v for k, v in sorted(cache.data.items()) if k.startswith(prefix) and "k" in v]
    if not recs:
        return None
    ks = [r["k"] for r in recs]
    mean = statistics.fmean(ks)
    sd = statistics.stdev(ks) if len(ks) > 1 else float("nan")
    return {"recs": recs, "n": len(ks), "mean": mean, "sd": sd, "cv": sd / mean, "se": sd / math.sqrt(len(ks)) / mean,
            "spheres": statistics.fmean(r["spheres"] for r in recs), "cells": statistics.fmean(r["cells"] for r in recs),
            "wall": statistics.fmean(r["allrun_wall"] for r in recs), "wall_min": min(r["allrun_wall"] for r in recs),
            "peak": max(r["peak_kB"] for r in recs) / 1e6,
            "por_sd": statistics.stdev(r["porosity_box"] for r in recs) if len(recs) > 1 else float("nan"),
            "kd2": statistics.fmean(r["k_over_d2"] for r in recs)}


def what_they_say(cache):
    """The reading of the uniform series: spread against size, boxes and time for a 3% standard error, bias, memory."""
    rows = [(w, summary(cache, "uniform", w)) for w in SERIES[0][2]]
    rows = [(w, s) for w, s in rows if s and s["n"] > 1]
    if len(rows) < 2:
        return []
    w0, s0 = rows[0]
    out = ["## What the tables say (uniform spheres)", "",
           "The cost of a standard error: at each box size, how many boxes K give the mean k a standard error of 3% (and 1%), "
           "K = (sd / target)^2 rounded up with the sd measured here, and what they cost at the mean Allrun of one box "
           "measured here (2 ranks, draft). The sd from K boxes is itself uncertain by about 1 / sqrt(2 (K - 1)): "
           f"{100 / math.sqrt(2 * (rows[0][1]['n'] - 1)):.0f}% with {rows[0][1]['n']} boxes, "
           f"{100 / math.sqrt(2 * (rows[-1][1]['n'] - 1)):.0f}% with {rows[-1][1]['n']}.", "",
           f"| box (D) | spheres per box | sd of k | sd if it fell as (box volume)^-1/2 from {w0} D | boxes for 3% | time for 3% | boxes for 1% | time for 1% |",
           "|---|---|---|---|---|---|---|---|"]
    for w, s in rows:
        expect = s0["cv"] * (w0 / w) ** 1.5
        k3, k1 = max(1, math.ceil((s["cv"] / 0.03) ** 2)), max(1, math.ceil((s["cv"] / 0.01) ** 2))
        out.append(f"| {w} | {s['spheres']:.0f} | {100 * s['cv']:.1f}% | {100 * expect:.1f}% | {k3} | {k3 * s['wall'] / 60:.0f} min | "
                   f"{k1} | {k1 * s['wall'] / 3600:.1f} h |")
    out += ["", "The mean k of each size against the largest box's, with both standard errors combined (a difference of more "
            "than about 2 of them would be a bias of the box size, such as the z tiling's):", "",
            "| box (D) | mean k (m^2) | against the largest | in combined standard errors |", "|---|---|---|---|"]
    wl, sl = rows[-1]
    for w, s in rows:
        comb = math.hypot(s["se"] * s["mean"], sl["se"] * sl["mean"]) if sl["n"] > 1 else float("nan")
        out.append(f"| {w} | {s['mean']:.4g} | {100 * (s['mean'] / sl['mean'] - 1):+.1f}% | "
                   f"{(s['mean'] - sl['mean']) / comb if comb > 0 else float('nan'):+.1f} |")
    kc = lambda e: e ** 3 / (1 - e) ** 2  # Kozeny-Carman's porosity function
    out += ["", "Where the spread and the size dependence come from: the box's porosity. Each box's porosity as packed (its "
            "periodic tile: the spheres centred in it, the z seam's overlapping images counted once) lies above the packing's bulk "
            "porosity, by less the larger the box, and k follows it. Scaled to the bulk porosity by Kozeny-Carman's porosity "
            "function, k_b = k eps_bulk^3 / (1 - eps_bulk)^2 (1 - eps_box)^2 / eps_box^3 (a correction computed here, not one "
            "porepack applies), the boxes' spread falls and the sizes agree:", "",
            "| box (D) | box porosity − bulk porosity | mesh porosity − box porosity | sd of k | mean k_b (m^2) | sd of k_b |",
            "|---|---|---|---|---|---|"]
    for w, s in rows:
        kb = [r["k"] * kc(r["packing_porosity"]) / kc(r["porosity_box"]) for r in s["recs"]]
        dbox = statistics.fmean(r["porosity_box"] - r["packing_porosity"] for r in s["recs"])
        dmesh = statistics.fmean(r["porosity_mesh"] - r["porosity_box"] for r in s["recs"])
        out.append(f"| {w} | {dbox:+.4f} | {dmesh:+.4f} | {100 * s['cv']:.1f}% | {statistics.fmean(kb):.4g} | "
                   f"{100 * statistics.stdev(kb) / statistics.fmean(kb):.1f}% |")
    out += ["", "Are neighbouring boxes of one column independent? The correlation of k between each box and the one above it "
            "(lag 1, over the K - 1 neighbouring pairs; 0 for independent boxes, positive where neighbours share structure):", "",
            "| box (D) | pairs | lag-1 correlation of k |", "|---|---|---|"]
    for w, s in rows:
        ks = [r["k"] for r in sorted(s["recs"], key=lambda r: r["box_z"][0])]
        if len(ks) > 2:
            m = statistics.fmean(ks)
            num = sum((a - m) * (b - m) for a, b in zip(ks, ks[1:])) / (len(ks) - 1)
            den = sum((a - m) ** 2 for a in ks) / len(ks)
            out.append(f"| {w} | {len(ks) - 1} | {num / den:+.2f} |")
    out += ["", "Memory: the peak resident memory of the Allrun's largest process (a snappyHexMesh rank) against the mesh's cells, "
            "on 2 ranks:", "", "| cells | peak of one rank (GB) | bytes per cell of the rank's half |", "|---|---|---|"]
    for w, s in rows:
        out.append(f"| {s['cells']:.3g} | {s['peak']:.2f} | {s['peak'] * 1e9 / (s['cells'] / 2):.0f} |")
    out.append("")
    return out


def lognormal_wide(cache):
    """What the sigma = 0.5 boxes of 8 D and more say, from the runs (measured 2026-12-22, after the rest)."""
    out = []
    for w in (8, 10):
        s = summary(cache, "sigma0.5", w)
        if not s:
            out.append(f" Boxes of {w} D were not measured for sigma = 0.5.")
            continue
        bias = statistics.fmean(r["porosity_box"] - r["packing_porosity"] for r in s["recs"])
        out.append(f" The {w} D boxes ({min(r['spheres'] for r in s['recs'])} to {max(r['spheres'] for r in s['recs'])} spheres, "
                   f"{s['n']} of them) spread by {100 * s['cv']:.1f}% (se of the mean {100 * s['se']:.1f}%), their tiles "
                   f"{bias:+.4f} above the packing's bulk porosity on average, {s['wall']:.0f} s a box.")
    return "".join(out)


def mirror_table(cache):
    """The boxes of the tiled series with mirror z faces against the same boxes tiled along z."""
    kc = lambda e: e ** 3 / (1 - e) ** 2  # Kozeny-Carman's porosity function
    rows = []
    for name, sigma, sizes in MIRROR_SERIES:
        for w, n in sizes.items():
            pairs = [(cache.data.get(f"{name} {w}D box {i + 1}"), cache.data.get(f"{name}-mirror {w}D box {i + 1}")) for i in range(n)]
            pairs = [(p, m) for p, m in pairs if p and m and "k" in p and "k" in m]
            if len(pairs) > 1:
                rows.append((sigma, w, pairs))
    if not rows:
        return []
    out = ["## Mirror z faces against the z tiling", "",
           "The same boxes of each column (the same packing, checked by the periodic tile's porosity, and the same "
           "box_z), meshed and solved once more with `--set mesh.z_faces=\"mirror\"`: the box holds the packing's spheres as "
           "they are, cut by its top and bottom, which are symmetry planes ([meshing.md](meshing.md#the-z-faces)). "
           "Porosity − bulk is the box's porosity as packed against the packing's bulk porosity; k_b is k scaled to the bulk "
           "porosity by Kozeny-Carman's porosity function (as above); the ratio is each box's mirror k over its periodic k.", "",
           "| sigma | box (D) | boxes | mean k, periodic (m^2) | mean k, mirror (m^2) | mirror / periodic, mean (sd) | sd of k, periodic | sd of k, mirror | porosity − bulk, periodic | porosity − bulk, mirror | mean k_b, periodic | mean k_b, mirror |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for sigma, w, pairs in rows:
        kp = [p["k"] for p, _ in pairs]
        km = [m["k"] for _, m in pairs]
        ratio = [m["k"] / p["k"] for p, m in pairs]
        kb = lambda r: r["k"] * kc(r["packing_porosity"]) / kc(r["porosity_box"])
        cv = lambda xs: 100 * statistics.stdev(xs) / statistics.fmean(xs)
        out.append(f"| {sigma:g} | {w} | {len(pairs)} | {statistics.fmean(kp):.4g} | {statistics.fmean(km):.4g} | "
                   f"{statistics.fmean(ratio):.3f} ({statistics.stdev(ratio):.3f}) | {cv(kp):.1f}% | {cv(km):.1f}% | "
                   f"{statistics.fmean(p['porosity_box'] - p['packing_porosity'] for p, _ in pairs):+.4f} | "
                   f"{statistics.fmean(m['porosity_box'] - m['packing_porosity'] for _, m in pairs):+.4f} | "
                   f"{statistics.fmean(kb(p) for p, _ in pairs):.4g} | {statistics.fmean(kb(m) for _, m in pairs):.4g} |")
    out += ["", "Each box:", "", "| sigma | box (D) | z (mm) | spheres meeting it (mirror) | porosity, periodic | porosity, mirror | k periodic (m^2) | k mirror (m^2) | mirror / periodic |",
            "|---|---|---|---|---|---|---|---|---|"]
    for sigma, w, pairs in rows:
        for p, m in pairs:
            out.append(f"| {sigma:g} | {w} | {1e3 * m['box_z'][0]:.2f} to {1e3 * m['box_z'][1]:.2f} | {m['spheres']} | {p['porosity_box']:.4f} | "
                       f"{m['porosity_box']:.4f} | {p['k']:.4g} | {m['k']:.4g} | {m['k'] / p['k']:.3f} |")
    # Taller boxes of the 4 D column: k against 1 / height for each kind of faces.
    by_height = {4: {"periodic": [cache.data.get(f"uniform 4D box {i + 1}") for i in range(8)],
                     "mirror": [cache.data.get(f"uniform-mirror 4D box {i + 1}") for i in range(8)]}}
    for h, n in TALL.items():
        by_height[h] = {kind: [cache.data.get(tall_key(h, i, kind)) for i in range(n)] for kind in ("periodic", "mirror")}
    by_height = {h: {kind: [r for r in rs if r and "k" in r] for kind, rs in v.items()} for h, v in by_height.items()}
    by_height = {h: v for h, v in by_height.items() if all(len(rs) > 1 for rs in v.values())}
    if len(by_height) > 1:
        out += ["", "### Taller boxes", "",
                "Boxes of the same 4 D column (as wide as its period) and taller, with each kind of z faces: K disjoint boxes per "
                "height, one above the other with equal gaps (the 4 D cubes are those of the table above). Both faces' errors are "
                "a surface effect, so they should shrink as 1 / height; the last rows are the least-squares line k = k_inf + c / "
                "height through the heights' means, for each kind.", "",
                "| box height (D) | boxes | mean k, periodic (m^2) | se | mean k, mirror (m^2) | se | porosity − bulk, periodic | porosity − bulk, mirror |",
                "|---|---|---|---|---|---|---|---|"]
        means = {"periodic": [], "mirror": []}
        for h, v in sorted(by_height.items()):
            cells = []
            for kind in ("periodic", "mirror"):
                ks = [r["k"] for r in v[kind]]
                means[kind].append((h, statistics.fmean(ks)))
                cells.append(f"{statistics.fmean(ks):.4g} | {100 * statistics.stdev(ks) / statistics.fmean(ks) / math.sqrt(len(ks)):.1f}%")
            out.append(f"| {h} | {min(len(v['periodic']), len(v['mirror']))} | {cells[0]} | {cells[1]} | "
                       f"{statistics.fmean(r['porosity_box'] - r['packing_porosity'] for r in v['periodic']):+.4f} | "
                       f"{statistics.fmean(r['porosity_box'] - r['packing_porosity'] for r in v['mirror']):+.4f} |")
        out += ["", "| faces | k_inf (m^2) | error at 4 D | at 8 D | at 12 D |", "|---|---|---|---|---|"]
        k_inf = {}  # faces: the least-squares line k = k_inf + c / height through the heights' means
        for kind, pts in means.items():
            xs = [1 / h for h, _ in pts]
            ys = [k for _, k in pts]
            mx, my = statistics.fmean(xs), statistics.fmean(ys)
            c = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sum((x - mx) ** 2 for x in xs)
            k_inf[kind] = my - c * mx
            out.append(f"| {kind} | {k_inf[kind]:.4g} | " + " | ".join(f"{100 * c / h / k_inf[kind]:+.1f}%" for h in (4, 8, 12)) + " |")
        # For a budget of cells, K boxes of n cells give a standard error of sd / sqrt(K) = sd sqrt(n / budget): the boxes'
        # sd times sqrt(n) compares shapes at equal cost.
        shapes = [(f"4 x 4 x {h}", v["mirror"]) for h, v in sorted(by_height.items())]
        shapes += [(f"{w} x {w} x {w}", [r for r in (cache.data.get(f"uniform-mirror {w}D box {i + 1}") for i in range(n)) if r and "k" in r])
                   for w, n in MIRROR_SERIES[0][2].items() if w != 4]
        out += ["", "The mirror boxes' spread against their cost: for a budget of cells, K boxes of n cells give the mean a standard "
                    "error of sd / √K = sd √(n / budget), so sd √n compares the shapes at equal cost (the 4 D wide boxes are as "
                    "wide as the packing's period; the cubes are the mirror series' of wider columns). Within what 3 to 8 boxes "
                    "tell, every shape buys about the same standard error per cell (sd √n 6.8 to 7.9%; the 12 D tall boxes, 3 of "
                    "them, the least sure); a taller box of the same width has less of its faces' bias (the fit above: −3.2% 4 D "
                    "tall, −1.6% 8 D tall; the heights' means −3.4% and −0.5%), so where a box must stay narrow, K/2 boxes twice "
                    "as tall cost about the same precision for less bias. `[flow] samples` still cuts cubes.", "",
                "| box (D) | boxes | cells per box | sd of k | sd √(cells / 10⁵) | mean k against the 4 D column's mirror k_inf (the cubes: other packings) |", "|---|---|---|---|---|---|"]
        for label, recs in shapes:
            if len(recs) < 2:
                continue
            ks = [r["k"] for r in recs]
            cv = statistics.stdev(ks) / statistics.fmean(ks)
            cells = statistics.fmean(r["cells"] for r in recs)
            out.append(f"| {label} | {len(ks)} | {cells:.3g} | {100 * cv:.1f}% | {100 * cv * math.sqrt(cells / 1e5):.1f}% | "
                       f"{100 * (statistics.fmean(ks) / k_inf['mirror'] - 1):+.1f}% |")
    known = Cache(ROOT / "bench" / "results" / "mirror_bias.json").data
    heights = sorted({r.get("height", 1) for r in known.values()})
    if known:
        out += ["", "### Media periodic along z", "",
                "Where the medium is periodic along z too, the periodic box of one period is that medium exactly, and the mirror "
                "box of the same period shows the mirror faces' own error (`/usr/bin/python3 bench/mirror_bias.py`, cache "
                "`bench/results/mirror_bias.json`): equal spheres (d = 0.5 mm) at random in a box 4 D wide, periodic along x, y "
                "and z, pushed apart until none overlap, at a solid fraction of 0.58, a dense random arrangement with many near "
                "contacts (not a deposition); the box is one period, at draft on 2 ranks. The two cases have the same surface, "
                "the same cells and the same porosity; only the top and bottom differ (cyclicAMI or symmetry).", "",
                "| box height (D) | media | k, periodic: mean (m^2) | mirror / periodic: mean | sd | se of the mean | range |",
                "|---|---|---|---|---|---|---|"]
        for h in heights:
            pairs = [(v, known.get(k.replace("periodic", "mirror"))) for k, v in sorted(known.items())
                     if k.endswith("periodic") and v.get("height", 1) == h]
            ratios = [m["k"] / p["k"] for p, m in pairs if m and "k" in m and "k" in p]
            if len(ratios) > 1:
                out.append(f"| {4 * h} | {len(ratios)} | {statistics.fmean(p['k'] for p, _ in pairs):.4g} | "
                           f"{statistics.fmean(ratios):.3f} | {statistics.stdev(ratios):.3f} | "
                           f"{statistics.stdev(ratios) / math.sqrt(len(ratios)):.3f} | {min(ratios):.3f} to {max(ratios):.3f} |")
    out += ["", "The periodic runs of the packings are those of the series above (uniform 2026-12-17, sigma = 0.5 2026-12-22); the mirror runs were made "
            "on 2026-12-22, in another sitting, so their times are not compared here (some shared the machine with compiles, the "
            "test suite and bench/mirror_bias.py)."]
    for h in heights:
        walls = {kind: [v["allrun_wall"] for k, v in known.items() if k.endswith(kind) and v.get("height", 1) == h] for kind in ("periodic", "mirror")}
        if all(walls.values()):
            out[-1] += (f" The media periodic along z {4 * h} D tall were solved in one sitting: periodic {min(walls['periodic']):.0f} to "
                        f"{max(walls['periodic']):.0f} s a box, mirror {min(walls['mirror']):.0f} to {max(walls['mirror']):.0f} s, on the same meshes.")
    out.append("")
    return out


def presets_table(cache):
    """The uniform 4 D column's boxes as a user gets them today, at draft and at standard: the spread of each."""
    out = []
    for width_d, n in PRESET_SIZES.items():
        pairs = [(cache.data.get(f"uniform-today-draft {width_d}D box {i + 1}"), cache.data.get(f"uniform-today-standard {width_d}D box {i + 1}"))
                 for i in range(n)]
        pairs = [(d, st) for d, st in pairs if d and st and "k" in d and "k" in st]
        if len(pairs) < 2:
            continue
        out += ["## The spread at draft and at standard", "",
                f"The uniform {width_d} D column's boxes once more as a user gets them since 2026-12-22 (mirror z faces, today's "
                "meshing defaults), each at `draft` (16 cells per D) and at `standard` (32 cells per D, extrapolated linearly with a "
                f"16-cell mesh of its own: [accuracy-cost.md](accuracy-cost.md#with-mirror-z-faces)), 2 ranks, `--only presets`. "
                "If the spread between boxes were partly the mesh's, standard would spread less.", "",
                "| preset | boxes | mean k (m^2) | sd of k | se of the mean | Allrun per box, mean (s) | peak (GB) |", "|---|---|---|---|---|---|---|"]
        cv = {}  # preset column: the boxes' sd of k over their mean
        for label, col in (("draft", 0), ("standard", 1)):
            ks = [pair[col]["k"] for pair in pairs]
            m = statistics.fmean(ks)
            cv[col] = statistics.stdev(ks) / m
            out.append(f"| {label} | {len(ks)} | {m:.4g} | {100 * cv[col]:.1f}% | {100 * cv[col] / math.sqrt(len(ks)):.1f}% | "
                       f"{statistics.fmean(pair[col]['allrun_wall'] for pair in pairs):.0f} | {max(pair[col]['peak_kB'] for pair in pairs) / 1e6:.2f} |")
        ratio = [st["k"] / d["k"] for d, st in pairs]
        out += ["", f"Standard over draft, box by box: mean {statistics.fmean(ratio):.3f}, sd {statistics.stdev(ratio):.3f} "
                    f"({min(ratio):.3f} to {max(ratio):.3f}). So the spread that draft measures is the boxes' own, not the mesh's: "
                    f"standard moves every box's k by about the same factor and spreads the boxes by {100 * cv[1]:.1f}% against "
                    f"draft's {100 * cv[0]:.1f}%. A sample can be sized at draft, in an eighth of the time, and one box at standard "
                    "tells the factor.", "",
                "| box | z (mm) | porosity as packed | k draft (m^2) | k standard (m^2) | standard / draft |", "|---|---|---|---|---|---|"]
        for i, (d, st) in enumerate(pairs):
            out.append(f"| {i + 1} | {1e3 * d['box_z'][0]:.2f} to {1e3 * d['box_z'][1]:.2f} | {d['porosity_box']:.4f} | {d['k']:.4g} | "
                       f"{st['k']:.4g} | {st['k'] / d['k']:.3f} |")
        out.append("")
    return out


def report(cache):
    lines = ["# Sampling error: how much k depends on which box", "",
             "Made by `/usr/bin/python3 bench/sampling_error.py` (cache `bench/results/sampling_error.json`). For each box width "
             "one tall packing (rcp, d = 0.5 mm median) is packed and K disjoint cubic boxes are cut from its bulk window "
             f"(`[analysis] margin = {MARGIN:g}`), one above the other with equal gaps of about {GAP:g} D, as `[flow] samples = K` "
             "cuts them (the sigma = 0.5 boxes of 8 and 10 D, measured on 2026-12-22 alone on the machine, from the stationary "
             "interior that the bulk window has been since; the rest from the window of the margins; for rcp packings "
             "the two end within a few tenths of a diameter of each other, docs/validation.md's sigma table). Each box is meshed and solved at `draft` (16 cells per D) by porepack's case and `./Allrun -np 2`, with "
             "the meshing settings porepack used until 2026-12-17's evening (triangles of one surface cell, 10 snapping "
             "iterations; a packing's defaults since mesh faster and give a k a few per cent lower at 16 cells per D: "
             "docs/accuracy-cost.md, \"snappyHexMesh's settings\"). "
             "`sd` is the boxes' standard deviation of k relative to their mean, `se` the standard error of the mean of the K "
             "boxes (sd / sqrt K). Allrun is the wall time of one box (meshing and solving on 2 ranks) and peak the largest "
             "process's resident memory, from `/usr/bin/time`. The wall times are upper bounds: some boxes shared the machine "
             "with a compile or a test (on 2026-12-17 the uniform 4 D boxes 4 to 6 and 8, the 6 D box 1 and the 10 D box 3, the "
             "slow ones of their size), so the fastest box of a size is the better figure of what one costs.", ""]
    for name, sigma, sizes in SERIES:
        lines += [f"## {'Uniform spheres' if sigma == 0 else f'Log-normal, sigma = {sigma}'}", "",
                  "| box (D) | boxes | spheres per box | cells per box | mean k (m^2) | k/D^2 | sd of k | se of the mean | sd of box porosity | Allrun per box, mean (fastest) (s) | peak (GB) |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        for width_d in sizes:
            s = summary(cache, name, width_d)
            if not s:
                lines.append(f"| {width_d} | not measured | | | | | | | | | |")
                continue
            lines.append(f"| {width_d} | {s['n']} | {s['spheres']:.0f} | {s['cells']:.3g} | {s['mean']:.4g} | {s['kd2']:.4g} | "
                         f"{100 * s['cv']:.1f}% | {100 * s['se']:.1f}% | {s['por_sd']:.4f} | {s['wall']:.0f} ({s['wall_min']:.0f}) | {s['peak']:.2f} |")
        lines += ["", "Each box:", "", "| box (D) | z (mm) | spheres | porosity as packed | k (m^2) | Allrun (s) |", "|---|---|---|---|---|---|"]
        for width_d in sizes:
            s = summary(cache, name, width_d)
            for r in (s["recs"] if s else []):
                lines.append(f"| {width_d} | {1e3 * r['box_z'][0]:.2f} to {1e3 * r['box_z'][1]:.2f} | {r['spheres']} | "
                             f"{r['porosity_box']:.4f} | {r['k']:.4g} | {r['allrun_wall']:.0f} |")
        lines.append("")
    lines += what_they_say(cache)
    lines += mirror_table(cache)
    lines += presets_table(cache)
    s = summary(cache, "seeds", 4)
    if s:
        lines += ["## Boxes of one column against boxes of independent packings", "",
                  f"The quick start's scene (300 uniform spheres, a 4 D period) packed with seeds {SEEDS.start} to {SEEDS.stop - 1}, "
                  "its one centred box each (`porepack case` without `samples`), against the 4 D boxes of one column above.", "",
                  "| boxes from | boxes | mean k (m^2) | sd of k | se of the mean | sd of box porosity |", "|---|---|---|---|---|---|"]
        c = summary(cache, "uniform", 4)
        for label, x in (("one column, disjoint boxes", c), ("independent packings (seeds)", s)):
            if x:
                lines.append(f"| {label} | {x['n']} | {x['mean']:.4g} | {100 * x['cv']:.1f}% | {100 * x['se']:.1f}% | {x['por_sd']:.4f} |")
        lines += ["", "| seed | porosity as packed | k (m^2) |", "|---|---|---|"]
        lines += [f"| {r['seed']} | {r['porosity_box']:.4f} | {r['k']:.4g} |" for r in s["recs"]]
        lines.append("")
    u = {w: summary(cache, "uniform", w) for w in SERIES[0][2]}
    seeds = summary(cache, "seeds", 4)
    if all(u.values()) and seeds:
        lines += ["## Reading", "",
                  f"- One box of uniform spheres is one sample: boxes of one column spread by {100 * u[4]['cv']:.1f}% (sd) at 4 D "
                  f"({u[4]['spheres']:.0f} spheres), {100 * u[6]['cv']:.1f}% at 6 D, {100 * u[8]['cv']:.1f}% at 8 D and "
                  f"{100 * u[10]['cv']:.1f}% at 10 D ({u[10]['spheres']:.0f} spheres), each from a few boxes (the sd itself is "
                  "uncertain by 27 to 50%). That is larger than the draft mesh's own noise between two meshes of one box (about 1%, "
                  "docs/accuracy-cost.md) up to 8 D.",
                  f"- Most of the spread is the box's porosity: scaled to the packing's bulk porosity by Kozeny-Carman's porosity "
                  f"function, the 6 to 10 D boxes spread by 0.7 to 2.9% and their means agree within 5%. The boxes' tiles lie "
                  "+0.005 to +0.009 above the bulk porosity, more the smaller the box: a surface effect, presumably the z seam, where "
                  "the images of the spheres cut by the top and bottom faces meet and can overlap (the tile's union is counted once). "
                  "So a box's k lies about 5 to 10% above what the bulk porosity gives; a larger box, not more boxes, removes that "
                  "part. Since 2026-12-22 porepack does not tile a box for a lateral flow: its default z faces are mirror planes, "
                  "whose boxes have the packing's own porosity (the mirror section below; these tables are of the tiled boxes).",
                  f"- The time for a 3% standard error is about the same from 4 to 10 D on 2 ranks at draft (11 to 32 min, table "
                  "above): small boxes need more of them. Larger boxes are the better buy, since their porosity bias is smaller; "
                  "`tutorials/medium` takes six 6 D boxes.",
                  f"- Boxes of one column are as good samples as boxes of other seeds, as far as these runs tell: the correlation of "
                  "neighbouring boxes' k is negative or near 0, not positive. The quick start's own box packed with six seeds spread "
                  f"more ({100 * seeds['cv']:.1f}%) and lay {100 * (seeds['mean'] / u[4]['mean'] - 1):+.0f}% higher, but those boxes "
                  "are not like the column's: each sits 3.5 D below the top of a 300-sphere packing's bulk window, and two of the six "
                  "tiles are 0.03 looser than their packing's bulk. `[flow] samples` therefore cuts its boxes from one column: one "
                  "`porepack pack` of seconds instead of K.",
                  "- Log-normal spheres (sigma = 0.5) need far wider boxes in median diameters, since their largest spheres are "
                  "several median diameters across: the 4 D boxes hold 15 to 41 spheres, their tiles' porosity ranges over 0.29 to "
                  "0.46 and their k over a factor 20; the 6 D boxes (76 to 116 spheres) still spread by 20%." + lognormal_wide(cache), ""]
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
            ax.plot([w for w, _ in pts], [100 * s["cv"] for _, s in pts], "o-", label=f"sigma = {sigma:g}, boxes of one column")
    kc = lambda e: e ** 3 / (1 - e) ** 2
    pts = [(w, summary(cache, "uniform", w)) for w in SERIES[0][2]]
    pts = [(w, s) for w, s in pts if s and s["n"] > 1]
    if pts:
        scaled = []
        for w, s in pts:
            kb = [r["k"] * kc(r["packing_porosity"]) / kc(r["porosity_box"]) for r in s["recs"]]
            scaled.append(100 * statistics.stdev(kb) / statistics.fmean(kb))
        ax.plot([w for w, _ in pts], scaled, "s--", label="sigma = 0, k scaled to the bulk porosity")
    seeds = summary(cache, "seeds", 4)
    if seeds:
        ax.plot([4], [100 * seeds["cv"]], "k^", label="sigma = 0, the quick start's box, 6 seeds")
    ax.set_yscale("log")
    ax.set_xlabel("box width (median diameters)")
    ax.set_ylabel("sd of k between boxes (%)")
    ax.grid(True, alpha=0.3)
    ax.legend()
    FIGURE.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURE, dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--only", help="one series (uniform, sigma0.5, seeds, uniform-mirror, sigma0.5-mirror, tall, presets), optionally with a width (a height for tall): uniform:6")
    ap.add_argument("--np", type=int, default=2)
    args = ap.parse_args()
    cache = Cache(CACHE)
    if not args.report_only:
        if args.only == "seeds":
            run_seeds(cache, args.np, args.rerun)
        if args.only and args.only.startswith("tall"):
            h = args.only.partition(":")[2]
            run_tall(cache, args.np, args.rerun, int(h) if h else None)
        if args.only and "mirror" in args.only:  # uniform-mirror, sigma0.5-mirror, optionally :WIDTH
            want, _, w = args.only.partition(":")
            for name, sigma, sizes in MIRROR_SERIES:
                if want in ("mirror", f"{name}-mirror"):
                    run_again(cache, name, sigma, sizes, args.np, args.rerun, int(w) if w else None)
        if args.only == "presets":
            for label, sets in PRESET_RUNS.items():
                run_again(cache, "uniform", 0.0, PRESET_SIZES, args.np, args.rerun, label=label, sets=sets)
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
