#!/usr/bin/env python3
"""snappyHexMesh's settings against k and time: the section "snappyHexMesh's settings" of docs/accuracy-cost.md.

    /usr/bin/python3 bench/snappy_settings.py [--rerun] [--only NAME] [--keep DIR]
    /usr/bin/python3 bench/accuracy_cost.py --report-only        (writes the doc, with this script's table)

Meshes the quick start's packing (tutorials/quick_start/scene.toml, its default 4-diameter box) with
porepack's case as written, and with one snappyHexMeshDict setting changed at a time (then the winners
together), and records k, the cells, the mesh porosity and the time of each snappyHexMesh phase (from its
log: "Mesh refined in", "Mesh snapped in", "Finished meshing in") and of the whole Allrun. Settings that
are scene keys (`[mesh] refinement`, `facet_size`) go through `--set`; the others are edited in the written
snappyHexMeshDict, so that a setting is measured before porepack writes it. Every run of one sitting is
in bench/results/snappy_settings.json with its command; the machine's speed drifts from hour to hour, so
compare times within one `sitting` only. The sittings of 2026-12-17 ran porepack 4068c28, whose case is
`as written` here; porepack's defaults since are `refinement 0 + facet_size 2 + binary files + nFeatureSnapIter 3`
for a packing, and the settings before are `refinement 1 + facet_size 1 + ascii files + nFeatureSnapIter 10`.
"""
import argparse
import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from porepack_runs import BINARY, Cache, ROOT, as_cyclic, step_walls  # noqa: E402

CACHE = ROOT / "bench" / "results" / "snappy_settings.json"
# The simple cubic array of Zick & Homsy (1982) at solid fraction c, as in accuracy_cost.py: k has a reference.
SC_SCENE = '[sizes]\ndistribution = "uniform"\nmedian_radius = 1e-4\n[packing]\nlattice = "sc"\nsolid_fraction = {c}\n'
BASE = ["flow.accuracy=standard", "flow.extrapolate=false"]  # as accuracy_cost.py's random series

# name -> (scene overrides, {snappyHexMeshDict entry: value}); "as written" is porepack's case unchanged.
SETTINGS = {
    "as written": ([], {}),
    "nFeatureSnapIter 0": ([], {"nFeatureSnapIter": "0"}),
    "nFeatureSnapIter 3": ([], {"nFeatureSnapIter": "3"}),
    "nSolveIter 10": ([], {"nSolveIter": "10"}),
    "nSmoothPatch 1": ([], {"nSmoothPatch": "1"}),
    "nCellsBetweenLevels 1": ([], {"nCellsBetweenLevels": "1"}),
    "facet_size 2": (["mesh.facet_size=2"], {}),
    "refinement 0": (["mesh.refinement=0"], {}),
    "binary files": ([], {"writeFormat": "binary"}),
    "ascii files": ([], {"writeFormat": "ascii"}),  # porepack's cases before binary was kept
    "refinement 1": (["mesh.refinement=1"], {}),
    "facet_size 1": (["mesh.facet_size=1"], {}),
    "nFeatureSnapIter 10": ([], {"nFeatureSnapIter": "10"}),
    # The contact treatment bench/gmsh_route.py needs (an exact contact is no valid OpenCASCADE solid).
    "enlarge 0.01": (["mesh.contacts=enlarge", "mesh.contact_change=0.01"], {}),
    # The meshing when issue 20 was filed: cyclic pairs from blockMesh on (serial only), level 1, one-cell
    # triangles, ascii files (accuracy_cost.as_cyclic).
    "cyclic pairs, as before 2026-12-17": (["mesh.refinement=1", "mesh.facet_size=1"], {"writeFormat": "ascii", "cyclic": True}),
}


def edit(path, entry, value):
    """Sets `entry value;` in an OpenFOAM dictionary written by porepack (each entry there is written once)."""
    text = path.read_text()
    new, n = re.subn(rf"(^|\s){entry}\s+[^;]*;", lambda m: f"{m.group(1)}{entry} {value};", text)
    if n != 1:
        raise RuntimeError(f"{path}: {n} entries '{entry}'")
    path.write_text(new)


def phases(log):
    """Seconds of snappyHexMesh's phases from its log (the master's on N ranks)."""
    text = log.read_text()
    def last(pattern):
        found = re.findall(pattern, text)
        return float(found[-1]) if found else None
    return {"castellate": last(r"Mesh refined in = ([0-9.eE+-]+) s"), "snap": last(r"Mesh snapped in = ([0-9.eE+-]+) s"),
            "total": last(r"Finished meshing in = ([0-9.eE+-]+) s"),
            "snap_warnings": text.count("Did not successfully snap mesh")}


def run(cache, sitting, name, cpd, np, rerun=False, keep_dir=None, sc=None, tutorial="quick_start"):
    key = _key(sitting, name, cpd, np, sc, tutorial)
    if key in cache.data and not rerun:
        return cache.data[key]
    overrides, entries = SETTINGS[name] if name in SETTINGS else combination(name)
    overrides = [f"mesh.cells_per_diameter={cpd}", *BASE, *overrides]
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-snappy-"))
    try:
        def porepack(*args):
            subprocess.run([str(BINARY), "--quiet", *args], check=True, capture_output=True, text=True)
        scene = ROOT / "tutorials" / tutorial / "scene.toml"
        if sc:
            scene = work / "scene.toml"
            scene.write_text(SC_SCENE.format(c=sc))
        porepack("pack", str(scene), "-o", str(work / "pk"))
        porepack("case", str(work / "pk"), "-o", str(work / "case"), *[a for o in overrides for a in ("--set", o)])
        case = work / "case"
        for entry, value in entries.items():
            if entry == "cyclic":
                assert np == 1, "cyclic pairs mesh serially only"
                as_cyclic(case)
                continue
            edit(case / "system" / ("controlDict" if entry == "writeFormat" else "snappyHexMeshDict"), entry, value)
        start, start_ns = time.perf_counter(), time.time_ns()
        proc = subprocess.run(["/usr/bin/time", "-f", "%M", "./Allrun", "-np", str(np)], cwd=case, capture_output=True, text=True)
        wall = time.perf_counter() - start
        rec = {"setting": name, "cpd": cpd, "np": np, "allrun_wall": wall, "date": time.strftime("%Y-%m-%d %H:%M"),
               "command": f"porepack case PACK -o CASE {' '.join('--set ' + o for o in overrides)}"
                          + "".join(f"; set {e} {v}" for e, v in entries.items()) + f"; ./Allrun -np {np}",
               "steps": step_walls(case, start_ns), "snappy": phases(case / "log.snappyHexMesh")}
        peak = proc.stderr.strip().splitlines()[-1:] if proc.stderr.strip() else []
        if peak and peak[0].isdigit():
            rec["peak_kB"] = int(peak[0])  # the largest process of the Allrun (GNU time's maximum resident set)
        if proc.returncode != 0:
            rec["failed"] = proc.stderr.strip().splitlines()[-3:]
        else:
            porepack("permeability", str(case), "--force")
            res = json.loads((case / "results.json").read_text())
            if sc:
                rec["zick_homsy_error"] = res["references"]["zick_homsy_1982"]["relative_error"]
            rec.update(k=res["permeability"]["m2"], cells=res["mesh"]["cells"], mesh_porosity=res["porosity"]["mesh"],
                       box_porosity=res["porosity"]["box_packed"], cells_cut=res["mesh"].get("cells_cut", 0),
                       iterations=res["iterations"])
        cache.data[key] = rec
        cache.save()
        print(f"{key}: " + (f"failed: {rec['failed']}" if "failed" in rec else
                             f"k = {rec['k']:.5g}, {rec['cells']} cells, snappy {rec['snappy']}, Allrun {wall:.0f} s"), flush=True)
        if keep_dir:
            dest = pathlib.Path(keep_dir) / re.sub(r"[^A-Za-z0-9=.]+", "_", key)
            shutil.rmtree(dest, ignore_errors=True)
            shutil.copytree(case, dest, symlinks=True)
        return rec
    finally:
        shutil.rmtree(work, ignore_errors=True)


def combination(name):
    """'A + B': the settings A and B together."""
    overrides, entries = [], {}
    for part in name.split(" + "):
        o, e = SETTINGS[part]
        overrides += o
        entries.update(e)
    return overrides, entries


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sitting", required=True, help="a name for this sitting (times compare within one)")
    ap.add_argument("--cpd", type=int, nargs="+", default=[16])
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--settings", nargs="+", default=list(SETTINGS), help="names of SETTINGS, or 'A + B'")
    ap.add_argument("--tutorial", default="quick_start", help="the packing of tutorials/NAME/scene.toml")
    ap.add_argument("--sc", type=float, nargs="*", default=[], help="the simple cubic array at these solid fractions instead")
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--keep", default=None, help="copy each finished case into this folder")
    a = ap.parse_args()
    cache = Cache(CACHE)
    for cpd in a.cpd:
        for name in a.settings:
            for sc in a.sc or [None]:
                run(cache, a.sitting, name, cpd, a.np, a.rerun, a.keep, sc, a.tutorial)



def _key(sitting, name, cpd, np, sc=None, tutorial="quick_start"):
    """The cache key of a run: the quick start's packing unless a lattice (sc) or another tutorial's scene."""
    return (f"{sitting} | {name} | cpd={cpd} | np={np}" + (f" | sc c={sc}" if sc else "")
            + (f" | {tutorial}" if tutorial != "quick_start" else ""))


def _snappy_s(rec):
    return rec["steps"].get("log.snappyHexMesh", rec["snappy"]["total"])


def section(mesh_error_16=None):
    """The section of docs/accuracy-cost.md made from bench/results/snappy_settings.json (a list of lines).

    mesh_error_16: |k(16)/k(20) - 1| of the quick start's packing from accuracy_cost.py's series, the
    mesh's own error against the next finer mesh that a setting's change of k is held to."""
    if not CACHE.exists():
        return []
    d = json.loads(CACHE.read_text())
    out = ["## snappyHexMesh's settings", "",
           "Made by `/usr/bin/python3 bench/snappy_settings.py` (its runs in `bench/results/snappy_settings.json`, each with "
           "its command). `as written` is the case porepack wrote before this study (revision 4068c28: a packing at "
           "refinement level 1, triangles of one surface cell, ascii files, 10 snapping iterations; today `refinement 1 + "
           "facet_size 1 + ascii files + nFeatureSnapIter 10` makes it). One setting of it is changed at a time, then the "
           "most promising together, then today's defaults; "
           "times are wall seconds on this 2-core machine, compared within one sitting only. `castellate` and `snap` are "
           "snappyHexMesh's own phase times from its log; `snappyHexMesh` is the step's wall time, `Allrun` the whole "
           "case (meshing and solving, tolerance 1e-4, no extrapolation)."]
    screen = [(n, d[_key("2026-12-17 screening", n, 16, 1)]) for n in SETTINGS if _key("2026-12-17 screening", n, 16, 1) in d]
    if screen:
        base = screen[0][1]
        bound = f", {100 * mesh_error_16:.1f}% against 20 cells per D," if mesh_error_16 else ""
        out += ["", "### One at a time: the quick start's packing, 16 cells per D, serial", "",
                f"A setting is kept where k moves by less than the mesh's own error{bound} and the time falls; the "
                "snapping iterations, which move k most, are measured at three resolutions and on a second packing below.", "",
                "| setting | cells | k (m²) | k vs as written | mesh porosity (box 0.4113) | castellate (s) | snap (s) | "
                "snappyHexMesh (s) | Allrun (s) |", "|---|---|---|---|---|---|---|---|---|"]
        for n, r in screen:
            if "k" not in r:
                out.append(f"| {n} | failed: {' '.join(r['failed'])} | | | | | | | |")
                continue
            out.append(f"| {n} | {r['cells']} | {r['k']:.5g} | {100 * (r['k'] / base['k'] - 1):+.2f}% | {r['mesh_porosity']:.4f} | "
                       f"{r['snappy']['castellate']:.1f} | {r['snappy']['snap']:.1f} | {_snappy_s(r):.1f} | {r['allrun_wall']:.0f} |")
    sitting, level0 = "2026-12-17 winners", "refinement 0 + facet_size 2 + binary files"
    rows = []
    for cpd, np in ((16, 1), (24, 1), (24, 2), (32, 2)):
        a, b = d.get(_key(sitting, "as written", cpd, np)), d.get(_key(sitting, level0, cpd, np))
        if a is None and cpd == 16:
            a = d.get(_key("2026-12-17 screening", "as written", 16, 1))
        if b and "k" in b and (a is None or "k" in a):
            rows.append((cpd, np, a, b))
    if rows:
        out += ["", f"### Together: {level0}", "",
                "The quick start's packing; `ms per cell`: snappyHexMesh's wall time over the cells it made. The 16 cells "
                "per D row's `as written` is the screening's (same hour).", "",
                "| cells per D | ranks | cells (as written / together) | k as written (m²) | k together (m²) | change | "
                "snappyHexMesh (s) | ms per cell | Allrun (s) | fewer seconds per cell |", "|---|---|---|---|---|---|---|---|---|---|"]
        for cpd, np, a, b in rows:
            spb = _snappy_s(b) / b["cells"]
            if a is None:  # these settings alone (on 2 ranks, beside their serial row)
                out.append(f"| {cpd} | {np} | — / {b['cells']} | | {b['k']:.5g} | | — / {_snappy_s(b):.0f} | — / {1e3 * spb:.3f} | "
                           f"— / {b['allrun_wall']:.0f} | |")
                continue
            spa = _snappy_s(a) / a["cells"]
            out.append(f"| {cpd} | {np} | {a['cells']} / {b['cells']} | {a['k']:.5g} | {b['k']:.5g} | {100 * (b['k'] / a['k'] - 1):+.2f}% | "
                       f"{_snappy_s(a):.0f} / {_snappy_s(b):.0f} | {1e3 * spa:.3f} / {1e3 * spb:.3f} | "
                       f"{a['allrun_wall']:.0f} / {b['allrun_wall']:.0f} | {spa / spb:.2f}x |")
    snaps = []
    for tutorial, cpd, np in (("quick_start", 16, 1), ("quick_start", 24, 1), ("quick_start", 32, 2), ("lognormal", 16, 1),
                              ("lognormal", 32, 2)):
        runs = [d.get(_key(sitting, level0, cpd, np, None, tutorial))]
        runs += [d.get(_key(sitting, f"{level0} + nFeatureSnapIter {n}", cpd, np, None, tutorial)) for n in (3, 0)]
        runs = [r for r in runs if r and "k" in r]
        if len(runs) >= 2:
            snaps.append((tutorial.replace("_", " "), cpd, np, runs))
    if snaps:
        out += ["", "### Snapping iterations", "",
                "`nFeatureSnapIter`: with no features to snap to, the number of snapping (morph) iterations; 10 before "
                "this study, now `[mesh] snap_iterations`, 3 for a packing. Fewer leave the points short of the spheres: the "
                "mesh porosity falls further below the box's, and k with it. With level 0, "
                "two-cell triangles and binary files; the quick start's packing (box porosity 0.4113) and the log-normal "
                "tutorial's (0.3533, cells per mean diameter).", "",
                "| packing | cells per D | ranks | k, 10 / 3 / 0 iterations (m²) | k vs 10 | mesh porosity | snap (s) | "
                "snappyHexMesh (s) |", "|---|---|---|---|---|---|---|---|"]
        for name, cpd, np, rs in snaps:
            ks = " / ".join(f"{r['k']:.4g}" for r in rs)
            dk = " / ".join(f"{100 * (r['k'] / rs[0]['k'] - 1):+.1f}%" for r in rs[1:])
            por = " / ".join(f"{r['mesh_porosity']:.4f}" for r in rs)
            snap = " / ".join(f"{r['snappy']['snap']:.0f}" for r in rs)
            tot = " / ".join(f"{_snappy_s(r):.0f}" for r in rs)
            out.append(f"| {name} | {cpd} | {np} | {ks} | {dk} | {por} | {snap} | {tot} |")
        # What standard's extrapolation (linear in h from 16 and 32 cells per D) makes of each.
        lines = []
        for name in ("quick start", "lognormal"):
            by = {c: rs for n, c, _, rs in snaps if n == name}
            if 16 in by and 32 in by:
                k0 = [2 * b["k"] - a["k"] for a, b in zip(by[16], by[32])]
                lines.append(f"{name}: " + " / ".join(f"{k:.4g}" for k in k0) + " m²")
        if lines:
            out += ["", "Linear extrapolation in h from 16 and 32 cells per D (what `standard` does), 10 / 3 / 0 iterations: "
                    + "; ".join(lines) + "."]
    today = "refinement 1 + facet_size 2 + binary files + nFeatureSnapIter 3"
    mine = [(t.replace("_", " "), c, n, d.get(_key(sitting, today, c, n, None, t)))
            for t, c, n in (("quick_start", 16, 1), ("quick_start", 24, 1), ("quick_start", 27, 1), ("quick_start", 32, 2),
                            ("lognormal", 16, 1), ("lognormal", 32, 2))]
    mine = [m for m in mine if m[3] and "k" in m[3]]
    if mine:
        out += ["", f"### Today's defaults: {today}", "",
                "What a packing's case gets since this study (a lattice's: 10 snapping iterations). Linear extrapolation in h "
                "from 16 and 32 cells per D is what `standard` does.", "",
                "| packing | cells per D | ranks | cells | k (m²) | mesh porosity | snappyHexMesh (s) | ms per cell | Allrun (s) |",
                "|---|---|---|---|---|---|---|---|---|"]
        for name, c, n, r in mine:
            out.append(f"| {name} | {c} | {n} | {r['cells']} | {r['k']:.5g} | {r['mesh_porosity']:.4f} | {_snappy_s(r):.0f} | "
                       f"{1e3 * _snappy_s(r) / r['cells']:.3f} | {r['allrun_wall']:.0f} |")
        k0 = []
        for name in ("quick start", "lognormal"):
            by = {c: r["k"] for nm, c, _, r in mine if nm == name}
            if 16 in by and 32 in by:
                k0.append(f"{name} {2 * by[32] - by[16]:.4g} m²")
        if k0:
            out += ["", "Linear extrapolation from 16 and 32: " + "; ".join(k0) + "."]
        out += ["", "The lognormal rows are of the box `porepack case` cut before the bulk window became the stationary interior (issue 18,",
                "2026-12-22); the tutorial's box now lies 0.65 mean diameters lower (half the 1.3 D the window lost at its top), in a window that ends below the top layer, and holds other spheres",
                "(tiled, box porosity 0.3723, k 5.8095e-10 m² at 16 cells per D on 2 ranks; with today's default mirror faces: [run.md](run.md)). The quick start's box is unchanged."]
    before = d.get(_key(sitting, "cyclic pairs, as before 2026-12-17", 24, 1))
    rows = [("cyclic pairs, before 2026-12-17", 24, before)]
    rows += [(f"{level0}, 10 snapping iterations", c, d.get(_key(sitting, level0, c, 1))) for c in (24, 28)]
    rows += [(f"{level0} + 3 snapping iterations", c, d.get(_key(sitting, f"{level0} + nFeatureSnapIter 3", c, 1)))
             for c in (24, 27)]
    rows += [("today's defaults", c, d.get(_key(sitting, today, c, 1))) for c in (24, 27)]
    rows = [r for r in rows if r[2] and "k" in r[2]]
    if before and "k" in before and len(rows) > 1:
        out += ["", "### Against the meshing when issue 20 was filed", "",
                "Serial, one sitting: the quick start's packing meshed as porepack did before 2026-12-17 (cyclic pairs from "
                "blockMesh on, level 1, one-cell triangles, ascii files) and as now. A plain-patch mesh needs more cells "
                "per D than a cyclic one for the same k (\"Plain patches against cyclic pairs\" above), so the comparison "
                "at equal k sets the cyclic 24-cell mesh beside today's meshes of about its k.", "",
                "| meshing | cells per D | cells | k (m²) | snappyHexMesh (s) | ms per cell | Allrun (s) |", "|---|---|---|---|---|---|---|"]
        for label, cpd, r in rows:
            out.append(f"| {label} | {cpd} | {r['cells']} | {r['k']:.5g} | {_snappy_s(r):.0f} | {1e3 * _snappy_s(r) / r['cells']:.3f} | "
                       f"{r['allrun_wall']:.0f} |")
    lat = []
    for c in (0.125, 0.343, 0.5235987755982988):
        for cpd in (16, 32):
            for n in ("as written", "refinement 0", "facet_size 2", level0):
                r = d.get(_key(sitting, n, cpd, 1, c))
                if r and "k" in r:
                    lat.append((c, cpd, n, r))
    if lat:
        out += ["", "### The simple cubic array", "",
                "Error of k against Zick & Homsy (1982), serial. At c = 0.125 most of the cell is pore space far from the "
                "sphere, where refinement level 1 keeps cells twice as large: level 0 makes 2.7 times the cells there, so "
                "lattices keep level 1.", "",
                "| c | cells per D | setting | cells | error vs Zick & Homsy | snappyHexMesh (s) |", "|---|---|---|---|---|---|"]
        for c, cpd, n, r in lat:
            out.append(f"| {c:.4g} | {cpd} | {n} | {r['cells']} | {100 * r['zick_homsy_error']:+.2f}% | {_snappy_s(r):.1f} |")
    return out


if __name__ == "__main__":
    main()
