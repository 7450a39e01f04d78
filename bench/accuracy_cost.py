#!/usr/bin/env python3
"""Accuracy against time for the flow stage: docs/accuracy-cost.md and docs/figures/accuracy_cost.png.

    /usr/bin/python3 bench/accuracy_cost.py [--rerun] [--report-only] [--only NAME]
    /usr/bin/python3 bench/accuracy_cost.py --report-only --adopt KEY CASE NOTE   (a case finished by hand)

Runs porepack's own OpenFOAM cases (porepack pack, porepack case, the case's Allrun, porepack
permeability) and records k, the mesh and the wall time of meshing and of solving from the logs:
- the simple cubic array of Zick & Homsy (1982) at c = 0.125, 0.343, 0.45 and touching, for surface
  cells per diameter 12 to 64, serial, and 2 MPI ranks at two resolutions;
- the solver tolerance at one resolution;
- a random packing (the quick start's: 300 uniform spheres, a 4-diameter box of ~75) for cells per
  diameter 8 to 48, against the finest, and the contact treatments against exact contacts;
- a second packing of that scene (seed 2) and a log-normal one (the lognormal tutorial's), each at a few
  resolutions, to see whether the first one's convergence is its own.
Results are cached in bench/results/accuracy_cost.json (delete an entry or pass --rerun to measure
again). POREPACK names the binary (default build/release/bin/porepack). The runs of the meshing with
cyclic pairs, serial (until 2026-12-17), are kept in bench/results/accuracy_cost_cyclic.json: a section
not measured again is shown from there, marked, and the random packing's rows are compared with them.
The random packings run on 2 MPI ranks (meshing and solving), the lattices serially.
"""
import argparse
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from porepack_runs import BINARY, Cache, ROOT, as_cyclic, step_walls  # noqa: E402
import gmsh_route  # noqa: E402
import snappy_settings  # noqa: E402

CACHE = ROOT / "bench" / "results" / "accuracy_cost.json"
CYCLIC = ROOT / "bench" / "results" / "accuracy_cost_cyclic.json"  # cyclic pairs, serial meshing (before 2026-12-17)
RANDOM_NP = 2  # ranks for the random packings: meshing and solving
DOC = ROOT / "docs" / "accuracy-cost.md"
FIGURES = ROOT / "docs" / "figures"
ZH = {0.125: 0.4142, 0.343: 0.04207, 0.45: 0.01757, 0.5236: 0.01008}  # Zick & Homsy 1982, k/a^2
TOUCHING = 0.5235987755982988  # pi / 6: the table's 0.5236, which a scene may not exceed

SC_SCENE = """[sizes]
distribution = "uniform"
median_radius = 1e-4
[packing]
lattice = "sc"
solid_fraction = {c}
"""
RANDOM_SCENE = (ROOT / "tutorials" / "quick_start" / "scene.toml").read_text()
# The same scene with another seed: a second packing, to see whether the first one's convergence is its own.
SEED2_SCENE = RANDOM_SCENE.replace("\nseed = 1\n", "\nseed = 2\n")
assert SEED2_SCENE != RANDOM_SCENE
# Another kind of packing: the log-normal tutorial's (500 spheres, sigma = 0.5, rcp), cells per mean diameter.
LOGNORMAL_SCENE = (ROOT / "tutorials" / "lognormal" / "scene.toml").read_text()


def clock(log):
    """Wall seconds of an OpenFOAM application from its log (last ClockTime)."""
    times = re.findall(r"ClockTime = ([0-9.eE+-]+) s", log.read_text()) if log.exists() else []
    return float(times[-1]) if times else 0.0


def run_case(cache, key, scene, overrides, np=1, rerun=False):
    if key in cache.data and not rerun:
        return cache.data[key]
    cyclic = key.startswith("cyclic ")  # the meshing before 2026-12-17, for a comparison in one sitting
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-acc-"))
    keep = False  # a failed case is kept, to see why
    try:
        (work / "scene.toml").write_text(scene)
        def porepack(*args):
            subprocess.run([str(BINARY), "--quiet", *args], check=True, capture_output=True, text=True)
        porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"))
        args = ["case", str(work / "pk"), "-o", str(work / "case")]
        for o in overrides:
            args += ["--set", o]
        porepack(*args)
        case = work / "case"
        if cyclic:
            assert np == 1, "cyclic pairs mesh serially only"
            as_cyclic(case)
        start = time.perf_counter()
        start_ns = time.time_ns()
        proc = subprocess.run(["./Allrun", "-np", str(np)], cwd=case, capture_output=True, text=True)
        wall = time.perf_counter() - start
        if proc.returncode != 0:
            # A failure is a result too (e.g. snappyHexMesh leaving inverted cells): keep why.
            keep = True
            rec = {"overrides": overrides, "np": np, "failed": proc.stderr.strip().splitlines()[-1:], "allrun_wall": wall,
                   "command": f"porepack case PACK -o CASE {' '.join('--set ' + o for o in overrides)}; ./Allrun -np {np}"}
            cache.data[key] = rec
            cache.save()
            print(f"{key}: Allrun failed after {wall:.0f} s: {rec['failed']}; the case is kept in {case}", flush=True)
            return rec
        porepack("permeability", str(case))
        res = json.loads((case / "results.json").read_text())
        res.pop("scene", None)
        rec = {
            "overrides": overrides, "np": np, "results": res, "allrun_wall": wall,
            "solve_wall": clock(case / "log.simpleFoam"),
            "steps": step_walls(case, start_ns),
            "command": f"porepack case PACK -o CASE {' '.join('--set ' + o for o in overrides)}; ./Allrun -np {np}",
        }
        cache.data[key] = rec
        cache.save()
        print(f"{key}: k = {res['permeability']['m2']:.5g}, {res['mesh']['cells']} cells, "
              f"Allrun {wall:.0f} s, solve {solve_wall(rec):.0f} s", flush=True)
        return rec
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)


def adopt_case(cache, key, case, overrides, note):
    """Records a case whose Allrun was finished by hand (porepack permeability is run here): the mesh time is
    from the case's writing to the end of the last checkMesh log, the solve time simpleFoam's ClockTime
    (with a run that SIMPLEC stopped, both runs'). `note` says what was done by hand."""
    case = pathlib.Path(case)
    subprocess.run([str(BINARY), "--quiet", "permeability", str(case), "--force"], check=True, capture_output=True, text=True)
    res = json.loads((case / "results.json").read_text())
    res.pop("scene", None)
    start = (case / "case.json").stat().st_mtime
    checks = [p for p in case.glob("log.checkMesh*")]
    mesh = max(p.stat().st_mtime for p in checks) - start
    solve = sum(clock(p) for p in case.glob("log.simpleFoam*"))
    cache.data[key] = {
        "overrides": overrides, "np": 1, "results": res, "allrun_wall": mesh + solve, "solve_wall": solve, "note": note,
        "command": f"porepack case PACK -o CASE {' '.join('--set ' + o for o in overrides)}; ./Allrun -np 1, finished by hand",
    }
    cache.save()
    print(f"{key}: k = {res['permeability']['m2']:.5g}, {res['mesh']['cells']} cells, mesh {mesh:.0f} s, solve {solve:.0f} s")


SC_CPD = [12, 16, 24, 32, 48, 64]
FEW_CPD = [3, 4, 6, 8]  # the c = 0.125 sphere a few cells across (docs/meshing.md, "Small spheres")
RANDOM_CPD = [8, 12, 16, 20, 24, 32, 40, 48]
SEED2_CPD = [16, 24, 32]
LOGNORMAL_CPD = [16, 24, 32, 40]
MIRROR_CPD = [16, 24, 32, 40, 48]  # the quick start's packing with today's defaults, mirror z faces
PRESETS = ["draft", "standard", "fine"]


# The series were measured with porepack's meshing defaults until 2026-12-17 (triangles of one surface cell, a
# packing at refinement level 1 with 10 snapping iterations, ascii files); these overrides keep them reproducible. The presets' rows are run as a
# user runs them, with today's defaults (docs/accuracy-cost.md, "snappyHexMesh's settings").
BEFORE_LATTICE = ["mesh.facet_size=1"]
BEFORE_PACKING = ["mesh.facet_size=1", "mesh.refinement=1", "mesh.snap_iterations=10"]
# Every packing here was measured with the periodic tile, the only z faces until 2026-12-22 (docs/meshing.md#the-z-faces).
TILED = ['mesh.z_faces="periodic"']


def experiments():
    """(key, scene, overrides, np) of every run, cheapest first."""
    out = []
    for key, scene, overrides, np, preset in _experiments():
        if key.startswith("mirror "):  # today's defaults throughout, with the default z faces said
            out.append((key, scene, overrides + ['mesh.z_faces="mirror"'], np))
            continue
        lattice = key.startswith(("sc", "parallel sc", "cyclic sc"))
        before = [] if preset else (BEFORE_LATTICE if lattice else BEFORE_PACKING)
        out.append((key, scene, overrides + before + ([] if lattice else TILED), np))
    return out


def _experiments():
    """(key, scene, overrides, np, run as a user runs it) of every run, cheapest first."""
    out = []
    for c in ZH:
        for cpd in SC_CPD:
            out.append((f"sc c={c} cpd={cpd}", SC_SCENE.format(c=min(c, TOUCHING)),
                        [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], 1, False))
    for cpd in FEW_CPD:
        out.append((f"sc c=0.125 cpd={cpd}", SC_SCENE.format(c=0.125),
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], 1, False))
    for c in ZH:
        for preset in PRESETS:  # the product's defaults: a lattice at standard and fine is extrapolated
            out.append((f"sc c={c} {preset}", SC_SCENE.format(c=min(c, TOUCHING)), [f"flow.accuracy={preset}"], 1, True))
    for tol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
        out.append((f"sc c=0.343 cpd=24 tol={tol:g}", SC_SCENE.format(c=0.343),
                    ["mesh.cells_per_diameter=24", f"flow.tolerance={tol:g}", "flow.extrapolate=false"], 1, False))
    for cpd in (c for c in RANDOM_CPD if c <= 24):
        out.append((f"random cpd={cpd}", RANDOM_SCENE, [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"],
                    RANDOM_NP, False))
    for treat, change in (("shrink", 0.01), ("enlarge", 0.01), ("bridge", 0.1), ("bridge", 0.2)):
        out.append((f"random cpd=16 {treat} {change}", RANDOM_SCENE,
                    ["mesh.cells_per_diameter=16", "flow.accuracy=standard", f"mesh.contacts={treat}", f"mesh.contact_change={change}"], RANDOM_NP, False))
    # The finest random meshes last: the longest runs (standard's 32 cells per diameter and beyond, to see
    # whether the random packing's k settles).
    for cpd in (c for c in RANDOM_CPD if c > 24):
        out.append((f"random cpd={cpd}", RANDOM_SCENE, [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"],
                    RANDOM_NP, False))
    # The standard preset as a user runs it: 32 cells per D, extrapolated linearly with a 16-cell mesh.
    out.append(("random standard", RANDOM_SCENE, ["flow.accuracy=standard"], RANDOM_NP, True))
    # And the fine preset: 64 cells per D, extrapolated linearly with a 32-cell mesh.
    out.append(("random fine", RANDOM_SCENE, ["flow.accuracy=fine"], RANDOM_NP, True))
    # A second packing at three resolutions, each mesh on its own.
    for cpd in SEED2_CPD:
        out.append((f"random seed=2 cpd={cpd}", SEED2_SCENE,
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], RANDOM_NP, False))
    # A log-normal packing, to see whether the uniform packings' linear convergence holds for a wide size distribution.
    for cpd in LOGNORMAL_CPD:
        out.append((f"lognormal cpd={cpd}", LOGNORMAL_SCENE,
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], RANDOM_NP, False))
    # The quick start's packing again as a user gets it since 2026-12-22: today's meshing defaults and mirror z faces,
    # to see where its converged k lies and where the presets fall against it (the series above are tiled boxes).
    for cpd in MIRROR_CPD:
        out.append((f"mirror cpd={cpd}", RANDOM_SCENE,
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], RANDOM_NP, True))
    for preset in ("draft", "standard"):
        out.append((f"mirror {preset}", RANDOM_SCENE, [f"flow.accuracy={preset}"], RANDOM_NP, True))
    for cpd in LOGNORMAL_CPD:  # and the log-normal tutorial's, likewise
        out.append((f"mirror lognormal cpd={cpd}", LOGNORMAL_SCENE,
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], RANDOM_NP, True))
    out.append(("mirror lognormal standard", LOGNORMAL_SCENE, ["flow.accuracy=standard"], RANDOM_NP, True))
    # Serial against 2 ranks, each pair back to back on an otherwise idle machine, and the same case meshed with
    # cyclic pairs as before 2026-12-17 (serial only) right after, in the same sitting.
    for name, scene, cpd in (("sc c=0.343", SC_SCENE.format(c=0.343), 64), ("random", RANDOM_SCENE, 24)):
        for np in (1, 2):
            out.append((f"parallel {name} cpd={cpd} np={np}", scene,
                        [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], np, False))
        out.append((f"cyclic {name} cpd={cpd} np=1", scene,
                    [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"], 1, False))
    return out


SOLVE_STEPS = ("simpleFoam", "decomposePar", "reconstructPar")


def solve_wall(rec):
    """Solving wall time: simpleFoam (with 2 ranks also decomposePar and reconstructPar), from the step
    times where measured, else simpleFoam's ClockTime (whole seconds)."""
    if "steps" in rec:
        # log.decomposePar.mesh and log.reconstructParMesh are the meshing's (2 ranks); .simplec a first, diverged run's.
        def solving(name):
            base = name.split("/")[-1].removesuffix(".simplec")
            return base in tuple(f"log.{s}" for s in SOLVE_STEPS)
        return sum(t for name, t in rec["steps"].items() if solving(name))
    return rec["solve_wall"]


def mesh_wall(rec):
    """Meshing wall time: the rest of the Allrun (surfaceCheck, blockMesh, snappyHexMesh, checkMesh)."""
    return rec["allrun_wall"] - solve_wall(rec)


def k_of(rec):
    return rec["results"]["permeability"]["m2"]


def random_row_tail(cpd, rec, prev):
    """The columns of a random packing's row from the linear extrapolation on: k(h) = k0 + C h from this
    mesh and the row above, `prev` = (cells per D, k), h = 1 / cells per D, k0 = (r k - k_prev) / (r - 1)
    with r = h_prev / h; only from 16 cells per D on, where k falls with h."""
    r = rec["results"]
    lin = ""
    if prev and prev[0] >= 16:
        ratio = cpd / prev[0]
        lin = f"{(ratio * k_of(rec) - prev[1]) / (ratio - 1):.4g}"
    cut = r["mesh"].get("cells_cut", r["mesh"].get("inverted_cells_cut", 0))
    coupling = r["runs"][0].get("algorithm", "SIMPLEC").split(" ")[0]
    return (f"{lin} | {r['porosity']['mesh']:.4f} | {r['porosity']['box_packed']:.4f} | {cut} | {coupling} | "
            f"{mesh_wall(rec):.1f} | {solve_wall(rec):.1f} |")


# The table of a packing meshed at several resolutions, errors against its finest mesh (the random packing's and the
# mirror series'); random_row_tail gives the columns from the extrapolation on.
FINEST_HEADER = ["| cells per D | cells | k (m²) | vs finest | linear extrapolation with the row above (m²) | mesh porosity | box porosity | "
                 "cells cut | coupling | mesh (s) | solve (s) |", "|---|---|---|---|---|---|---|---|---|---|---|"]


def series_section(d, prefix, cpds, title, intro):
    """A table of one packing meshed at several resolutions (keys `prefix cpd=N`), each mesh on its own, with the
    linear extrapolation of each neighbouring pair and of the coarsest and finest if they are a factor 2 apart."""
    rows = [(c, d[f"{prefix} cpd={c}"]) for c in cpds if "results" in d.get(f"{prefix} cpd={c}", {})]
    failed = [(c, d[f"{prefix} cpd={c}"]) for c in cpds if "failed" in d.get(f"{prefix} cpd={c}", {})]
    if not rows and not failed:
        return []
    out = ["", f"### {title}", "", intro + " Linear extrapolation: k0 = (r k_fine - k_coarse) / (r - 1), r the ratio of "
           "cell sizes.", "",
           "| cells per D | cells | k (m²) | linear extrapolation with the row above (m²) | mesh porosity | box porosity | "
           "cells cut | coupling | mesh (s) | solve (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    prev = None
    for cpd, rec in sorted(rows + failed, key=lambda row: row[0]):
        if "failed" in rec:
            why = " ".join(rec["failed"]).replace("|", "/")
            out.append(f"| {cpd} | failed after {rec['allrun_wall']:.0f} s: {why} | | | | | | | | |")
            continue
        out.append(f"| {cpd} | {rec['results']['mesh']['cells']} | {k_of(rec):.5g} | {random_row_tail(cpd, rec, prev)}")
        prev = (cpd, k_of(rec))
    ks = {c: k_of(rec) for c, rec in rows}
    for c in ks:
        if 2 * c in ks:
            out += ["", f"Linear extrapolation from {c} and {2 * c} cells per D (what `extrapolate` does at {2 * c}): "
                        f"{2 * ks[2 * c] - ks[c]:.4g} m²."]
    return out


CYCLIC_MARK = " (cyclic pairs, serial meshing: measured before 2026-12-17)"
# Where the measurements of earlier revisions' meshing go: the reference (DOC) holds this revision's only.
HISTORY = ROOT / "docs" / "notes" / "accuracy-cost-history.md"
EARLIER_MESHING = "### Against the meshing when issue 20 was filed"


def place(out, history, mark, section):
    """A section measured with this revision's meshing goes into the reference; one measured with an earlier
    revision's (marked) into the history, with a line in the reference that says where it is."""
    if not mark:
        out += section
        return
    history += section
    title = next(l for l in section if l.startswith("### "))[4:]
    out += ["", f"### {title.replace(mark, '')}", "",
            f"Not measured with this revision's meshing; the series measured before 2026-12-17 is in [{HISTORY.name}](notes/{HISTORY.name})."]


def source(current, cyclic, keys):
    """The runs a section is made from: this meshing's if any of `keys` was measured with it, else the cyclic
    meshing's, with the mark that says so."""
    keys = list(keys)
    if any(k in current for k in keys) or not any(k in cyclic for k in keys):
        return current, ""
    return cyclic, CYCLIC_MARK


def comparison_section(current, cyclic):
    """The random packing's series meshed both ways: plain patches coupled by createPatch against cyclic pairs."""
    rows = [c for c in RANDOM_CPD if "results" in current.get(f"random cpd={c}", {}) and "results" in cyclic.get(f"random cpd={c}", {})]
    if not rows:
        return []
    out = ["", "### Plain patches against cyclic pairs", "",
           "The same packing and box, each mesh from the same triangles: meshed now (plain patches on the box while "
           f"snappyHexMesh meshes, coupled as cyclicAMI afterwards, {RANDOM_NP} ranks) and before 2026-12-17 (cyclic pairs "
           "from the start, serial). Allrun is the whole case, meshing and solving; the cyclic runs were timed on other days, "
           "when the machine was faster (the pair measured in one sitting is in \"Two MPI ranks\").", "",
           "| cells per D | cells (plain / cyclic) | k plain (m²) | k cyclic (m²) | plain vs cyclic | mesh porosity (plain / cyclic) | "
           "Allrun plain (s) | Allrun cyclic (s) |", "|---|---|---|---|---|---|---|---|"]
    for c in rows:
        a, b = current[f"random cpd={c}"], cyclic[f"random cpd={c}"]
        out.append(f"| {c} | {a['results']['mesh']['cells']} / {b['results']['mesh']['cells']} | {k_of(a):.5g} | {k_of(b):.5g} | "
                   f"{100 * (k_of(a) / k_of(b) - 1):+.2f}% | {a['results']['porosity']['mesh']:.4f} / {b['results']['porosity']['mesh']:.4f} | "
                   f"{a['allrun_wall']:.0f} | {b['allrun_wall']:.0f} |")
    return out


def power_fit(points):
    """k0, p of k = k0 + C h^p through three (cells per D, k), h = 1 / cells per D; None where no p in (0.2, 4) fits."""
    (c1, k1), (c2, k2), (c3, k3) = sorted(points)
    h1, h2, h3 = 1 / c1, 1 / c2, 1 / c3
    def ratio(p):
        return (k1 - k2) / (k2 - k3) - (h1 ** p - h2 ** p) / (h2 ** p - h3 ** p)
    lo, hi = 0.2, 4.0
    if (k2 - k3) == 0 or ratio(lo) * ratio(hi) > 0:
        return None
    for _ in range(60):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ratio(lo) * ratio(mid) > 0 else (lo, mid)
    p = (lo + hi) / 2
    c = (k2 - k3) / (h2 ** p - h3 ** p)
    return k3 - c * h3 ** p, p


def mirror_section(d, prefix, cpds, title, intro):
    """A packing with today's meshing and mirror z faces (keys `prefix cpd=N`, `prefix draft`, `prefix standard`): the
    series, where its converged k lies, and the presets as a user runs them against it."""
    rows = [(c, d[f"{prefix} cpd={c}"]) for c in cpds if "results" in d.get(f"{prefix} cpd={c}", {})]
    if len(rows) < 2:
        return []
    out = ["", f"### {title}", "", intro + f" Today's meshing defaults, {RANDOM_NP} ranks; each row `--set "
           "mesh.cells_per_diameter=N --set flow.extrapolate=false`. Errors against the finest mesh.", "", *FINEST_HEADER]
    finest = rows[-1][1]
    prev = None
    for cpd, rec in rows:
        out.append(f"| {cpd} | {rec['results']['mesh']['cells']} | {k_of(rec):.5g} | {100 * (k_of(rec) / k_of(finest) - 1):+.2f}% | "
                   f"{random_row_tail(cpd, rec, prev)}")
        prev = (cpd, k_of(rec))
    (ca, ka), (cb, kb) = [(c, k_of(r)) for c, r in rows[-2:]]
    r = cb / ca
    linear, quadratic = (r * kb - ka) / (r - 1), (r * r * kb - ka) / (r * r - 1)
    low, high = min(linear, quadratic), max(linear, quadratic)
    fit = power_fit([(c, k_of(rec)) for c, rec in rows[-3:]]) if len(rows) >= 3 else None
    through = f"; k₀ + C hᵖ through the three finest gives p = {fit[1]:.2f}, k₀ = {fit[0]:.4g} m²" if fit else ""
    out += ["", f"The finest pair, {ca}/{cb}, extrapolates to {linear:.4g} m² as h and {quadratic:.4g} m² as h²{through}. "
                f"Taken as the converged range: {low:.4g} to {high:.4g} m²."]
    presets = [(p, d.get(f"{prefix} {p}")) for p in ("draft", "standard")]
    presets = [(p, rec) for p, rec in presets if rec and "results" in rec]
    if presets:
        out += ["", "| preset (as a user runs it) | cells per D | k (m²) | against the converged range | Allrun (s) |", "|---|---|---|---|---|"]
        for name, rec in presets:
            k = k_of(rec)
            against = f"{100 * (k / high - 1):+.1f}% to {100 * (k / low - 1):+.1f}%" if not low <= k <= high else "inside"
            ex = rec["results"].get("extrapolation")
            how = f" (from {ex['k_fine_m2']:.4g} and {ex['k_coarse_m2']:.4g})" if ex else ""
            out.append(f"| `{name}` | {rec['results']['mesh']['cells_per_diameter']:g} | {k:.4g}{how} | {against} | {rec['allrun_wall']:.0f} |")
    return out


def report(cache):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    current = cache.data
    cyclic = json.loads(CYCLIC.read_text()) if CYCLIC.exists() else {}
    history = ["# Accuracy against time: measurements of earlier revisions", "",
               "Made by `/usr/bin/python3 bench/accuracy_cost.py --report-only` beside [the reference](../accuracy-cost.md), "
               "which holds this revision's measurements only. These series were meshed with an earlier revision's meshing "
               "(cyclic pairs from the start, serial; or the snappyHexMesh settings of the day issue 20 was filed) and are "
               "kept for what they showed then."]
    d, mark = source(current, cyclic, [f"sc c={c} cpd={cpd}" for c in ZH for cpd in SC_CPD])
    out = ["# Accuracy against time: the flow stage", "",
           "Made by `/usr/bin/python3 bench/accuracy_cost.py` from porepack's own cases (pack, case, Allrun, permeability), "
           "cached in `bench/results/accuracy_cost.json` with the command of each run. Times are wall seconds from the "
           "case's Allrun on this 2-core machine, one run at a time: solving is simpleFoam (with 2 ranks also decomposePar "
           "and reconstructPar), meshing the rest of the Allrun (surfaceCheck, blockMesh, snappyHexMesh, createPatch, "
           "checkMesh; with 2 ranks also decomposePar and reconstructParMesh). The lattices run serially, the random "
           f"packings on {RANDOM_NP} MPI ranks, meshing and solving. Runs measured before per-step times were recorded give "
           "simpleFoam's ClockTime, in whole seconds; `Allrun` is always exact. `cells per D` is `[mesh] cells_per_diameter`: "
           "surface cells per mean sphere diameter. The resolution series were meshed with porepack's defaults until "
           "2026-12-17 (triangles of one surface cell; a packing at refinement level 1, the background mesh half as fine, with "
           "10 snapping iterations; ascii files), kept by `--set mesh.facet_size=1` (and for a packing `--set "
           "mesh.refinement=1 --set mesh.snap_iterations=10`) in each run's command; the presets' rows are run as a "
           "user runs them, with today's defaults (triangles of two cells, a packing with 3 snapping iterations, binary "
           "files), which "
           "\"snappyHexMesh's settings\" below measured against the old ones. Every packing's box here is the periodic "
           "tile (`--set mesh.z_faces=\"periodic\"`), the only z faces until 2026-12-22, but in the two sections \"with "
           "mirror z faces\": the default since, for a lateral flow, whose boxes give a lower k "
           "([meshing.md](meshing.md#the-z-faces)). Since "
           "2026-12-17 the box's faces are plain patches while snappyHexMesh meshes and are coupled as cyclicAMI pairs "
           "afterwards (docs/meshing.md, \"Meshing on MPI ranks\"); a section not measured again since is shown from the "
           "cyclic meshing's runs (`bench/results/accuracy_cost_cyclic.json`) and says so in its title.", ""]
    # SC against Zick & Homsy
    out += [f"## Simple cubic array against Zick & Homsy (1982){mark}", "",
            "Error of k against Table 2 of Zick & Homsy (1982), J. Fluid Mech. 115:13 (`../shared/notes/references.md`); "
            "tolerance 1e-4 (standard).", "",
            "| c | cells per D | cells | k/a² | error | mesh (s) | solve (s) | iterations |", "|---|---|---|---|---|---|---|---|"]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for c, zh in ZH.items():
        xs, ys = [], []
        for cpd in SC_CPD:
            rec = d.get(f"sc c={c} cpd={cpd}")
            if not rec:
                continue
            r = rec["results"]
            err = r["references"]["zick_homsy_1982"]["relative_error"]
            a2 = r["permeability"]["m2"] / (1e-4) ** 2
            out.append(f"| {c} | {cpd} | {r['mesh']['cells']} | {a2:.5f} | {100 * err:+.2f}% | {mesh_wall(rec):.1f} | "
                       f"{solve_wall(rec):.1f} | {r['iterations']} |")
            xs.append(rec["allrun_wall"])
            ys.append(abs(err))
        if xs:
            line, = axes[0].loglog(xs, [100 * y for y in ys], "o-", label=f"SC c = {c}")
            px, py = [], []
            for preset in ("standard", "fine"):
                rec = d.get(f"sc c={c} {preset}")
                if rec:
                    px.append(rec["allrun_wall"])
                    py.append(max(1e-3, 100 * abs(rec["results"]["references"]["zick_homsy_1982"]["relative_error"])))
            if px:
                axes[0].loglog(px, py, "*", ms=12, color=line.get_color(), mec="k")
    axes[0].set_xlabel("wall time of the Allrun (s)")
    axes[0].set_ylabel("|error of k| (%)")
    axes[0].axhline(2, color="grey", lw=0.8, ls="--")
    axes[0].legend(fontsize=8)
    axes[0].set_title("simple cubic vs Zick & Homsy (stars: standard, fine, extrapolated)")
    d, mark = source(current, cyclic, [f"sc c=0.125 cpd={cpd}" for cpd in FEW_CPD])
    few = [(cpd, d[f"sc c=0.125 cpd={cpd}"]) for cpd in FEW_CPD + [12] if "results" in d.get(f"sc c=0.125 cpd={cpd}", {})]
    if few:
        out += ["", f"### A sphere a few cells across{mark}", "",
                "c = 0.125 on meshes coarser than the table's, to see where a sphere stops being meshed (docs/meshing.md, "
                "\"Small spheres\"). At 3 cells the mesh has lost the sphere: no wall is left, and the k it gives (after one "
                "iteration) means nothing.", "",
                "| cells per D | cells | mesh porosity (exact 0.875) | solid volume against the sphere's | k/a² | error |",
                "|---|---|---|---|---|---|"]
        for cpd, rec in few:
            r = rec["results"]
            solid = (1 - r["porosity"]["mesh"]) / (1 - r["porosity"]["box_treated"]) - 1
            out.append(f"| {cpd} | {r['mesh']['cells']} | {r['porosity']['mesh']:.5f} | {100 * solid:+.1f}% | "
                       f"{r['permeability']['m2'] / (1e-4) ** 2:.5f} | {100 * r['references']['zick_homsy_1982']['relative_error']:+.2f}% |")
    # presets
    d, mark = source(current, cyclic, [f"sc c={c} {p}" for c in ZH for p in PRESETS])
    out += ["", f"### The presets on the simple cubic array{mark}", "",
            "`porepack case` with only `[flow] accuracy` set, as a user runs it. For a lattice, `standard` and `fine` also "
            "solve a mesh half as fine and extrapolate k to h → 0 as h² (`[flow] extrapolate`, on by default for "
            "lattices at 32 cells per diameter or more); the fine-mesh error is beside it.", "",
            "| c | preset | cells per D | k/a² | error | fine mesh alone | wall (s) |", "|---|---|---|---|---|---|---|"]
    for c in ZH:
        for preset in PRESETS:
            rec = d.get(f"sc c={c} {preset}")
            if not rec:
                continue
            r = rec["results"]
            zh = r["references"]["zick_homsy_1982"]
            out.append(f"| {c} | {preset} | {r['mesh']['cells_per_diameter']:g} | {r['permeability']['m2'] / 1e-8:.5f} | "
                       f"{100 * zh['relative_error']:+.2f}% | {100 * zh['fine_mesh_relative_error']:+.2f}% | {rec['allrun_wall']:.1f} |")
    # parallel
    d, mark = source(current, cyclic, [f"parallel {n} cpd={c} np={k}" for n, c in (("sc c=0.343", 64), ("random", 24)) for k in (1, 2)])
    out += ["", f"### Two MPI ranks{mark}", "",
            ("The mesh is made serially either way (snappyHexMesh cannot decompose a fully periodic box); simpleFoam runs on "
             "1 or 2 ranks." if mark else
             "snappyHexMesh, createPatch and simpleFoam on 1 or 2 ranks: the 2-rank mesh is another mesh of the same "
             "triangles (the decomposition changes where snappyHexMesh refines and snaps), so k differs by that mesh's "
             "own noise.") + " Each pair ran back to back with nothing else of ours on the machine (which is shared).", "",
            "| case | ranks | cells | k (m²) | k vs serial | mesh (s) | solve (s) | mesh speed-up | solve speed-up |",
            "|---|---|---|---|---|---|---|---|---|"]
    for name, cpd in (("sc c=0.343", 64), ("random", 24)):
        a, b = d.get(f"parallel {name} cpd={cpd} np=1"), d.get(f"parallel {name} cpd={cpd} np=2")
        if not (a and b):
            continue
        rows = [(a, "1"), (b, "2")]
        cyc = current.get(f"cyclic {name} cpd={cpd} np=1") if not mark else None
        if cyc and "results" in cyc:
            rows.append((cyc, "1, cyclic pairs (before 2026-12-17)"))
        for rec, n in rows:
            out.append(f"| {name}, {cpd} cells per D | {n} | {rec['results']['mesh']['cells']} | {k_of(rec):.6g} | "
                       f"{100 * (k_of(rec) / k_of(a) - 1):+.4f}% | {mesh_wall(rec):.1f} | {solve_wall(rec):.1f} | "
                       f"{mesh_wall(a) / mesh_wall(rec):.2f} | {solve_wall(a) / solve_wall(rec):.2f} |")
    # tolerance
    d, mark = source(current, cyclic, [f"sc c=0.343 cpd=24 tol={t:g}" for t in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6)])
    ref = d.get("sc c=0.343 cpd=24 tol=1e-06")
    if ref:
        out += ["", f"## Solver tolerance{mark}", "",
                "SC c = 0.343, 24 cells per D; `[flow] tolerance` is the initial residual of p and U at which SIMPLE "
                "stops. Error against the run at 1e-6.", "",
                "| tolerance | iterations | k change vs 1e-6 | solve (s) |", "|---|---|---|---|"]
        for tol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
            rec = d.get(f"sc c=0.343 cpd=24 tol={tol:g}")
            if rec:
                out.append(f"| {tol:g} | {rec['results']['iterations']} | {100 * (k_of(rec) / k_of(ref) - 1):+.4f}% | {solve_wall(rec):.1f} |")
    # random packing
    # The finest random mesh that ran.
    d, mark = source(current, cyclic, [f"random cpd={c}" for c in RANDOM_CPD])
    fine = next((d[f"random cpd={c}"] for c in reversed(RANDOM_CPD) if "results" in d.get(f"random cpd={c}", {})), None)
    fine_cpd = fine["overrides"][0].split("=")[1] if fine else ""
    if fine:
        out += ["", f"## A random packing{mark}", "",
                "The quick start's packing (`tutorials/quick_start/scene.toml`: 300 uniform spheres, rcp), its default "
                "sample box (4 diameters, periodic, placed where its faces are clearest: docs/meshing.md), errors against "
                f"the finest mesh that ran ({fine_cpd} cells per D). `cells cut`: broken cells that snappyHexMesh left "
                "(inverted, or on wrongly oriented or folded faces) and Allrun cut out. `coupling`: SIMPLEC, or SIMPLE "
                "where SIMPLEC diverged (docs/flow.md).", "", *FINEST_HEADER]
        xs, ys, notes = [], [], []
        prev = None  # (cells per D, k) of the row above
        for cpd in RANDOM_CPD:
            rec = d.get(f"random cpd={cpd}")
            if not rec:
                continue
            if "failed" in rec:
                out.append(f"| {cpd} | | Allrun failed after {rec['allrun_wall']:.0f} s: {' '.join(rec['failed'])} | | | | | | |")
                continue
            r = rec["results"]
            e = k_of(rec) / k_of(fine) - 1
            mark = ""
            if "note" in rec:
                notes.append(f"- {cpd} cells per D: {rec['note']}")
                mark = " (by hand)"
            out.append(f"| {cpd}{mark} | {r['mesh']['cells']} | {k_of(rec):.5g} | {100 * e:+.2f}% | {random_row_tail(cpd, rec, prev)}")
            prev = (cpd, k_of(rec))
            if rec is not fine:
                xs.append(rec["allrun_wall"])
                ys.append(100 * abs(e))
        if notes:
            out += [""] + notes
        axes[1].loglog(xs, ys, "s-", label="random, vs finest")
        axes[1].set_xlabel("wall time of the Allrun (s)")
        axes[1].set_ylabel("|k - k_finest| / k_finest (%)")
        axes[1].set_title("quick-start packing")
        if not mark:
            history += comparison_section(current, cyclic)
            out += ["", "How this meshing compares with the cyclic pairs of the meshing before 2026-12-17, on the same packing, is in "
                        f"[{HISTORY.name}](notes/{HISTORY.name})."]
        std = d.get("random standard")
        if std and "results" in std:
            ex = std["results"]["extrapolation"]
            out += ["", f"The standard preset as a user runs it (`--set flow.accuracy=standard` alone: 32 cells per D, and coarse/ "
                        f"at 16 on the same triangles, extrapolated linearly in h): k = {k_of(std):.4g} m² from "
                        f"{ex['k_fine_m2']:.4g} (32) and {ex['k_coarse_m2']:.4g} (16); Allrun {std['allrun_wall']:.0f} s."]
        fine = current.get("random fine")
        if fine and "results" in fine:
            ex = fine["results"]["extrapolation"]
            out += ["", f"The fine preset (`--set flow.accuracy=fine`: 64 cells per D, {fine['results']['mesh']['cells']} cells, and "
                        f"coarse/ at 32, extrapolated linearly in h, {RANDOM_NP} ranks): k = {k_of(fine):.4g} m² from "
                        f"{ex['k_fine_m2']:.4g} (64) and {ex['k_coarse_m2']:.4g} (32); the whole run {fine['allrun_wall']:.0f} s"
                        + (f" ({fine['command']})" if fine.get("command") else "") + "."]
        out += mirror_section(current, "mirror", MIRROR_CPD, "With mirror z faces",
                              "The quick start's packing as a user gets it since 2026-12-22: the same spheres, its box with mirror z "
                              "faces (symmetry planes cutting the spheres as packed: [meshing.md](meshing.md#the-z-faces)).")
        out += mirror_section(current, "mirror lognormal", LOGNORMAL_CPD, "The log-normal packing with mirror z faces",
                              "The log-normal tutorial's packing (500 spheres, σ = 0.5, rcp; cells per mean diameter) in the box "
                              "`porepack case` cuts today (the stationary interior's, issue 18), with mirror z faces.")
        d2, mark2 = source(current, cyclic, [f"random seed=2 cpd={c}" for c in SEED2_CPD])
        place(out, history, mark2, series_section(
            d2, "random seed=2", SEED2_CPD, "A second packing" + mark2,
            "The quick start's scene with `seed = 2`: another packing of the same spheres, meshed and solved the same way."))
        d2, mark2 = source(current, cyclic, [f"lognormal cpd={c}" for c in LOGNORMAL_CPD])
        place(out, history, mark2, series_section(
            d2, "lognormal", LOGNORMAL_CPD, "A log-normal packing" + mark2,
            "The log-normal tutorial's scene (`tutorials/lognormal`: 500 spheres, σ = 0.5, rcp, a box five median diameters "
            "wide), meshed and solved the same way; cells per D count along the mean diameter (0.53 mm in the box), so the "
            "smallest spheres the size distribution allows (r = 0.28 r_o, 0.14 mm across) get about a quarter as many, 4 at 16 "
            "cells per D; the box's smallest is 0.18 mm."))
        d, mark = source(current, cyclic, ["random cpd=16"] + [f"random cpd=16 {t} {c}" for t, c in
                                                             (("shrink", 0.01), ("enlarge", 0.01), ("bridge", 0.1), ("bridge", 0.2))])
        out += ["", f"### Contact treatments{mark}", "",
                "Same packing and mesh (16 cells per D); change of k against exact contacts on that mesh, and the "
                "solid volume the treatment adds or removes in the box (the placed box of the series above; the exact row "
                "is its 16 cells per D).", "",
                "| treatment | change | k (m²) | k vs exact | solid volume | mesh porosity |", "|---|---|---|---|---|---|"]
        exact = d.get("random cpd=16")
        if exact:
            out.append(f"| exact | | {k_of(exact):.5g} | 0 | 0 | {exact['results']['porosity']['mesh']:.4f} |")
            for treat, change in (("shrink", 0.01), ("enlarge", 0.01), ("bridge", 0.1), ("bridge", 0.2)):
                rec = d.get(f"random cpd=16 {treat} {change}")
                if rec and "failed" in rec:
                    out.append(f"| {treat} | {change} | failed after {rec['allrun_wall']:.0f} s: {' '.join(rec['failed'])} | | | |")
                elif rec:
                    r = rec["results"]
                    out.append(f"| {treat} | {change} | {k_of(rec):.5g} | {100 * (k_of(rec) / k_of(exact) - 1):+.2f}% | "
                               f"{100 * r['contacts']['solid_volume_change']:+.3f}% | {r['porosity']['mesh']:.4f} |")
    k16, k20 = current.get("random cpd=16", {}), current.get("random cpd=20", {})
    mesh_error_16 = abs(k_of(k16) / k_of(k20) - 1) if "results" in k16 and "results" in k20 else None
    settings = snappy_settings.section(mesh_error_16)
    if EARLIER_MESHING in settings:  # the comparison with the meshing of an earlier revision is history
        start = settings.index(EARLIER_MESHING)
        end = next((i for i in range(start + 1, len(settings)) if settings[i].startswith("### ")), len(settings))
        history += [""] + settings[start:end]
        settings = settings[:start] + settings[end:]
    out += [""] + settings
    out += [""] + gmsh_route.section()
    FIGURES.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(FIGURES / "accuracy_cost.png", dpi=110)
    out += ["", "![error against wall time](figures/accuracy_cost.png)", ""]
    notes = ROOT / "docs" / "accuracy-cost_notes.md"
    if notes.exists():
        out += [notes.read_text()]
    DOC.write_text("\n".join(out) + "\n")
    HISTORY.parent.mkdir(parents=True, exist_ok=True)
    HISTORY.write_text("\n".join(history) + "\n")
    print(f"wrote {DOC} and {HISTORY}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--only", default="", help="run only experiments whose key starts with this")
    ap.add_argument("--adopt", nargs=3, metavar=("KEY", "CASE", "NOTE"),
                    help="record the case CASE, run by hand, as experiment KEY (its overrides from experiments())")
    a = ap.parse_args()
    cache = Cache(CACHE)
    if a.adopt:
        key, case, note = a.adopt
        overrides = next((o for k, _, o, _ in experiments() if k == key), None)
        if overrides is None:
            sys.exit(f"--adopt: no experiment is called '{key}'; the keys are those of experiments() in {__file__}")
        adopt_case(cache, key, case, overrides, note)
    if not a.report_only:
        for key, scene, overrides, np in experiments():
            if key.startswith(a.only):
                run_case(cache, key, scene, overrides, np, a.rerun)
    report(cache)


if __name__ == "__main__":
    main()
