#!/usr/bin/env python3
"""gmsh against snappyHexMesh, as error against wall time: docs/meshing.md, "gmsh, measured".

    /usr/bin/python3 bench/gmsh_route.py [--rerun] [--only NAME]      (needs python3-gmsh: scripts/setup.sh --bench)

One gmsh route through gmshToFoam: the pore space of porepack's sample box as an OpenCASCADE solid
(the box minus the spheres and their periodic images that meet it), meshed with tetrahedra of edge
about D / n with the mesh of each face a periodic copy of its opposite's, so that the pairs match face
for face and are coupled as `cyclic` (no AMI). The rest of the case is porepack's own (`porepack case`:
0.orig, constant, system, run_functions' runFlow), so the solve and `porepack permeability` are the
same as for a snappyHexMesh mesh. Measured on the simple cubic array against Zick & Homsy (1982) and on
the quick start's packing with `[mesh] contacts = "enlarge"` (an exact contact is a point where the
solid is not a valid OpenCASCADE shape; the enlarged spheres overlap), against snappyHexMesh on the
same spheres (`bench/snappy_settings.py`'s records and runs here). Results in bench/results/gmsh_route.json.
"""
import argparse
import csv
import json
import math
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from porepack_runs import BINARY, Cache, ROOT, step_walls  # noqa: E402

CACHE = ROOT / "bench" / "results" / "gmsh_route.json"
SC_SCENE = '[sizes]\ndistribution = "uniform"\nmedian_radius = 1e-4\n[packing]\nlattice = "sc"\nsolid_fraction = {c}\n'
QUICK = ROOT / "tutorials" / "quick_start" / "scene.toml"
FACES = {0: "x", 1: "y", 2: "z"}


def porepack(*args):
    proc = subprocess.run([str(BINARY), "--quiet", *args], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"porepack {' '.join(args)}: {proc.stderr.strip()}")


def spheres_meeting_box(packing_csv, lo, hi, enlarge):
    """The box's tile (centres with lo.z <= z < hi.z, as porepack's plan) and every periodic image of it, the
    box's own size the period along each axis, that meets the box."""
    size = [h - l for l, h in zip(lo, hi)]
    with open(packing_csv) as f:
        rows = [(float(r["x"]), float(r["y"]), float(r["z"]), float(r["r"])) for r in csv.DictReader(f)]
    tile = []
    for x, y, z, r in rows:
        if lo[2] <= z < hi[2]:
            # laterally the box is the whole period: wrap into it
            x = lo[0] + (x - lo[0]) % size[0]
            y = lo[1] + (y - lo[1]) % size[1]
            tile.append((x, y, z, r * (1 + enlarge)))
    out = []
    for x, y, z, r in tile:
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for k in (-1, 0, 1):
                    c = (x + i * size[0], y + j * size[1], z + k * size[2])
                    # distance from the centre to the box
                    d2 = sum(max(l - v, 0, v - h) ** 2 for v, l, h in zip(c, lo, hi))
                    if d2 < r * r:
                        out.append((*c, r))
    return out


def gmsh_mesh(spheres, lo, hi, h, msh, unit):
    """Tetrahedra of the box minus the spheres, edge about h, opposite faces periodic; writes MSH 2.2 in metres.

    The geometry is built in units of `unit` (m; the spheres' mean diameter), where OpenCASCADE's tolerances
    (about 1e-7) are small against every length."""
    import gmsh
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.option.setNumber("General.NumThreads", 1)
        gmsh.model.add("pore")
        occ = gmsh.model.occ
        lo_u, hi_u = [v / unit for v in lo], [v / unit for v in hi]
        size = [b - a for a, b in zip(lo_u, hi_u)]
        box = occ.addBox(*lo_u, *size)
        balls = [(3, occ.addSphere(x / unit, y / unit, z / unit, r / unit)) for x, y, z, r in spheres]
        print("stage: boolean cut", file=sys.stderr, flush=True)
        fluid, _ = occ.cut([(3, box)], balls)
        occ.synchronize()
        print("stage: periodic faces", file=sys.stderr, flush=True)
        eps = 1e-5
        surfaces = gmsh.model.getBoundary(fluid, oriented=False)
        on_face = {}
        for _, s in surfaces:
            bb = gmsh.model.getBoundingBox(2, s)
            for a in range(3):
                for side, v in (("min", lo_u[a]), ("max", hi_u[a])):
                    if abs(bb[a] - v) < eps and abs(bb[a + 3] - v) < eps:
                        on_face.setdefault((a, side), []).append((s, bb))
        for a in range(3):
            shift = [0.0] * 3
            shift[a] = size[a]
            matrix = [1, 0, 0, shift[0], 0, 1, 0, shift[1], 0, 0, 1, shift[2], 0, 0, 0, 1]
            for s, bb in on_face.get((a, "max"), []):
                partner = [m for m, mb in on_face.get((a, "min"), [])
                           if all(abs(mb[q] + shift[q % 3] - bb[q]) < 1e-4 for q in range(6))]
                if len(partner) != 1:
                    raise RuntimeError(f"face {s} on {FACES[a]}_max has {len(partner)} partners on {FACES[a]}_min")
                gmsh.model.mesh.setPeriodic(2, [s], partner, matrix)
        planar = {t for v in on_face.values() for t, _ in v}
        walls = [s for _, s in surfaces if s not in planar]
        for a in range(3):
            for side in ("min", "max"):
                tag = gmsh.model.addPhysicalGroup(2, [s for s, _ in on_face.get((a, side), [])])
                gmsh.model.setPhysicalName(2, tag, f"{FACES[a]}_{side}_open")
        gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, walls), "spheres")
        gmsh.model.setPhysicalName(3, gmsh.model.addPhysicalGroup(3, [t for _, t in fluid]), "fluid")
        gmsh.option.setNumber("Mesh.MeshSizeMin", h / unit)
        gmsh.option.setNumber("Mesh.MeshSizeMax", h / unit)
        gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
        gmsh.option.setNumber("Mesh.Optimize", 1)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.ScalingFactor", unit)
        print("stage: meshing", file=sys.stderr, flush=True)
        gmsh.model.mesh.generate(3)
        tets = sum(len(t) for t in gmsh.model.mesh.getElements(3)[1])
        gmsh.write(str(msh))
        return tets
    finally:
        gmsh.finalize()


def run(cache, key, scene_text, cpd, n, enlarge, rerun=False, correctors=0, tolerance=None):
    """porepack's case of the scene (for its flow files), meshed by gmsh with tetrahedra of edge D / n."""
    if key in cache.data and not rerun:
        return cache.data[key]
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-gmsh-"))
    keep = False
    try:
        (work / "scene.toml").write_text(scene_text)
        porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"))
        sets = [f"mesh.cells_per_diameter={cpd}", "flow.accuracy=standard", "flow.extrapolate=false"]
        if enlarge:
            sets += ["mesh.contacts=enlarge", f"mesh.contact_change={enlarge}"]
        if tolerance:
            sets += [f"flow.tolerance={tolerance:g}"]
        porepack("case", str(work / "pk"), "-o", str(work / "case"), *[a for s in sets for a in ("--set", s)])
        case = work / "case"
        info = json.loads((case / "case.json").read_text())
        lo, hi, d = info["box"]["lo"], info["box"]["hi"], info["diameter"]
        spheres = spheres_meeting_box(work / "pk" / "packing.csv", lo, hi, enlarge)
        # gmsh in a process of its own: the library can abort (an uncaught C++ exception), which is a result too.
        (case / "gmsh_input.json").write_text(json.dumps({"spheres": spheres, "lo": lo, "hi": hi, "h": d / n, "unit": d}))
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, __file__, "--mesh", str(case)], capture_output=True, text=True)
        gmsh_wall = time.perf_counter() - start
        if proc.returncode != 0:
            stage = [l for l in proc.stderr.splitlines() if l.startswith("stage: ")][-1:]
            rec = {"cpd": cpd, "n": n, "enlarge": enlarge, "spheres_meshed": len(spheres), "gmsh_wall": gmsh_wall,
                   "date": time.strftime("%Y-%m-%d %H:%M"), "failed": stage + proc.stderr.strip().splitlines()[-2:],
                   "command": f"porepack case PK -o CASE {' '.join('--set ' + s for s in sets)}; gmsh_mesh(h = D / {n})"}
            cache.data[key] = rec
            cache.save()
            print(f"{key}: gmsh failed after {gmsh_wall:.0f} s: {rec['failed']}", flush=True)
            return rec
        tets = int(proc.stdout.strip().splitlines()[-1])
        if correctors:  # non-orthogonal correctors, which porepack's hexahedral meshes do without
            fv = case / "system" / "fvSolution"
            fv.write_text(fv.read_text().replace("nNonOrthogonalCorrectors 0;", f"nNonOrthogonalCorrectors {correctors};"))
        # Matching faces: cyclic, not cyclicAMI.
        cp = case / "system" / "createPatchDict"
        text = cp.read_text().replace("type cyclicAMI;", "type cyclic;")
        text = re.sub(r"\n\s*method partialFaceAreaWeightAMI;\n\s*lowWeightCorrection 0\.2;", "", text)
        cp.write_text(text)
        # porepack permeability reads snappyHexMesh's log for its count of illegal faces: say there is none to read.
        script = ("set -e\nexport NP=1\n. ./run_functions\necho 'meshed by gmsh (bench/gmsh_route.py)' >log.snappyHexMesh\n"
                  "runApplication gmshToFoam pore.msh\n"
                  "runApplication createPatch -overwrite\ncheckPoreMesh\nrunFlow\n")
        (case / "Allrun.gmsh").write_text(script)
        start, start_ns = time.perf_counter(), time.time_ns()
        proc = subprocess.run(["bash", "Allrun.gmsh"], cwd=case, capture_output=True, text=True)
        rest = time.perf_counter() - start
        rec = {"cpd": cpd, "n": n, "enlarge": enlarge, "correctors": correctors, "tets": tets, "spheres_meshed": len(spheres), "gmsh_wall": gmsh_wall,
               "date": time.strftime("%Y-%m-%d %H:%M"),
               "command": f"porepack case PK -o CASE {' '.join('--set ' + s for s in sets)}; gmsh_mesh(h = D / {n}); "
                          "gmshToFoam, createPatch (cyclic), checkPoreMesh, runFlow"}
        rec["steps"] = step_walls(case, start_ns)
        if proc.returncode != 0:
            keep = True
            rec["failed"] = (proc.stdout + proc.stderr).strip().splitlines()[-5:]
            rec["case"] = str(case)
        else:
            porepack("permeability", str(case), "--force")
            res = json.loads((case / "results.json").read_text())
            rec.update(k=res["permeability"]["m2"], cells=res["mesh"]["cells"], mesh_porosity=res["porosity"]["mesh"],
                       box_porosity=res["porosity"]["box_treated"], iterations=res["iterations"],
                       zick_homsy_error=res.get("references", {}).get("zick_homsy_1982", {}).get("relative_error"),
                       solve_wall=float(re.findall(r"ClockTime = ([0-9.]+) s", (case / "log.simpleFoam").read_text())[-1]))
        rec["rest_wall"] = rest
        cache.data[key] = rec
        cache.save()
        print(f"{key}: " + (f"failed: {rec['failed']}" if "failed" in rec else
                             f"k = {rec['k']:.5g}, {rec['cells']} cells, gmsh {gmsh_wall:.1f} s, rest {rest:.1f} s, "
                             f"Z&H {rec['zick_homsy_error']}"), flush=True)
        return rec
    finally:
        if not keep:
            shutil.rmtree(work, ignore_errors=True)


def experiments():
    out = []
    for c in (0.125, 0.343):
        for n in (8, 12, 16, 24):
            out.append((f"sc c={c} n={n}", SC_SCENE.format(c=c), 16, n, 0.0, 0, None))
    for n in (8, 16):  # whether k's drift on refinement is the non-orthogonality of tetrahedra
        out.append((f"sc c=0.125 correctors=2 n={n}", SC_SCENE.format(c=0.125), 16, n, 0.0, 2, None))
    out.append(("sc c=0.125 tolerance=1e-6 n=16", SC_SCENE.format(c=0.125), 16, 16, 0.0, 0, 1e-6))
    for n in (8, 12, 16):
        out.append((f"quick start enlarge 0.01 n={n}", QUICK.read_text(), 16, n, 0.01, 0, None))
    return out


SNAPPY_SITTING = "2026-12-17 gmsh"
SNAPPY_LATTICE = "facet_size 2 + binary files"  # a lattice's defaults: level 1, 10 snapping iterations
SNAPPY_PACKING = "enlarge 0.01 + facet_size 2 + binary files + nFeatureSnapIter 3"  # a packing's, enlarged contacts


def section():
    """The section of docs/accuracy-cost.md made from bench/results/gmsh_route.json and, for snappyHexMesh on the
    same spheres in the same sitting, bench/results/snappy_settings.json (lines)."""
    import snappy_settings as ss
    if not CACHE.exists():
        return []
    d = json.loads(CACHE.read_text())
    snappy = json.loads(ss.CACHE.read_text()) if ss.CACHE.exists() else {}
    out = ["## gmsh against snappyHexMesh", "",
           "Made by `/usr/bin/python3 bench/gmsh_route.py` (its runs in `bench/results/gmsh_route.json`) and, for "
           "snappyHexMesh in the same sitting, `bench/snappy_settings.py --sitting \"2026-12-17 gmsh\"`. gmsh: tetrahedra "
           "of edge D / n of the box minus the spheres (OpenCASCADE), each face's mesh a periodic copy of its opposite's, "
           "gmshToFoam, the pairs coupled as `cyclic`; then porepack's own flow files, simpleFoam and `porepack "
           "permeability`. `mesh (s)`: gmsh and gmshToFoam, createPatch, checkMesh for gmsh; surfaceCheck to checkMesh "
           "for snappyHexMesh. Serial, tolerance 1e-4, no extrapolation.", ""]
    for title, prefix, snappy_name, sc in (
            ("The simple cubic array, c = 0.125 (against Zick & Homsy)", "sc c=0.125", SNAPPY_LATTICE, "0.125"),
            ("The simple cubic array, c = 0.343 (against Zick & Homsy)", "sc c=0.343", SNAPPY_LATTICE, "0.343"),
            ("The quick start's packing, contacts enlarged by 1%", "quick start enlarge 0.01", SNAPPY_PACKING, None)):
        rows = []
        for key, r in sorted(d.items(), key=lambda kv: kv[1].get("n", 0)):
            if key.startswith(prefix + " n="):
                rows.append((f"gmsh, edge D/{r['n']}", r))
        for key, r in sorted(snappy.items(), key=lambda kv: kv[1].get("cpd", 0)):
            if key.startswith(f"{SNAPPY_SITTING} | {snappy_name} |") and (f"sc c={sc}" in key if sc else "sc c=" not in key):
                rows.append((f"snappyHexMesh, {r['cpd']} cells per D", r))
        if not rows:
            continue
        out += [f"### {title}", "", "| mesher | cells | k (m²) | error | mesh porosity | mesh (s) | solve (s) | total (s) |",
                "|---|---|---|---|---|---|---|---|"]
        for label, r in rows:
            if "k" not in r:
                out.append(f"| {label} | failed: {' '.join(r.get('failed', []))[:200]} | | | | | | |")
                continue
            steps = r.get("steps", {})
            solve = sum(t for n, t in steps.items() if "simpleFoam" in n)
            total = r.get("gmsh_wall", 0) + r.get("rest_wall", r.get("allrun_wall", 0))
            err = r.get("zick_homsy_error")
            out.append(f"| {label} | {r['cells']} | {r['k']:.5g} | {'' if err is None else f'{100 * err:+.2f}%'} | "
                       f"{r['mesh_porosity']:.4f} | {total - solve:.1f} | {solve:.1f} | {total:.1f} |")
        out.append("")
    variants = [(k, r) for k, r in sorted(d.items()) if ("correctors=" in k or "tolerance=" in k) and "k" in r]
    if variants:
        out += ["### Whether the drift is the solver's", "",
                "The same gmsh meshes of c = 0.125 with 2 non-orthogonal correctors, or solved to residuals of 1e-6:", "",
                "| run | cells | k (m²) | error vs Zick & Homsy | iterations |", "|---|---|---|---|---|"]
        for k, r in variants:
            out.append(f"| {k} | {r['cells']} | {r['k']:.5g} | {100 * r['zick_homsy_error']:+.2f}% | {r['iterations']} |")
        out.append("")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--only", default="")
    ap.add_argument("--mesh", metavar="CASE", help=argparse.SUPPRESS)  # the child process that runs gmsh
    a = ap.parse_args()
    if a.mesh:
        g = json.loads((pathlib.Path(a.mesh) / "gmsh_input.json").read_text())
        print(gmsh_mesh(g["spheres"], g["lo"], g["hi"], g["h"], pathlib.Path(a.mesh) / "pore.msh", g["unit"]))
        return
    cache = Cache(CACHE)
    for key, scene, cpd, n, enlarge, correctors, tolerance in experiments():
        if key.startswith(a.only):
            run(cache, key, scene, cpd, n, enlarge, a.rerun, correctors, tolerance)


if __name__ == "__main__":
    main()
