#!/usr/bin/env python3
"""The cell estimate of `porepack case` against the meshes snappyHexMesh made: docs/cell-estimate.md.

    /usr/bin/python3 bench/cell_estimate.py

For every mesh that bench/accuracy_cost.py recorded (bench/results/accuracy_cost.json), packs its scene
again, writes its case with the same overrides (no meshing) and compares case.json's
mesh.estimated_cells with the cells snappyHexMesh made (results.json mesh.cells plus the cells Allrun
cut out). A few seconds a mesh. POREPACK names the binary (default build/release/bin/porepack).
"""
import json
import pathlib
import subprocess
import sys
import tempfile

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import accuracy_cost as ac  # noqa: E402
import snappy_settings as ss  # noqa: E402
from porepack_runs import BINARY, ROOT  # noqa: E402

DOC = ROOT / "docs" / "cell-estimate.md"
# The meshes kRefinedBand (meshing/mesh_plan.hpp) was fitted to; every other row was not in the fit.
FITTED = {"sc c=0.125 cpd=32", "sc c=0.125 cpd=64", "sc c=0.343 cpd=16", "sc c=0.343 cpd=32", "sc c=0.343 cpd=64",
          "sc c=0.5236 cpd=32", "sc c=0.5236 cpd=64"} | {f"random cpd={c}" for c in (8, 16, 20, 24, 32, 40, 48)} | \
         {"lognormal cpd=16", "lognormal cpd=24"}


def main():
    # This meshing's runs, and the cyclic meshing's where a mesh was not made again (their cell counts differ by
    # tenths of a per cent: docs/accuracy-cost.md, "Plain patches against cyclic pairs").
    records = {**(json.loads(ac.CYCLIC.read_text()) if ac.CYCLIC.exists() else {}), **json.loads(ac.CACHE.read_text())}
    rows, packs = [], {}
    with tempfile.TemporaryDirectory(prefix="porepack-est-") as tmp:
        work = pathlib.Path(tmp)
        seen = set()

        def case_json(scene, overrides):
            """case.json of `porepack case` (no meshing) on the scene's packing, packed once, with the overrides."""
            if scene not in packs:
                (work / f"s{len(packs)}.toml").write_text(scene)
                pk = work / f"pk{len(packs)}"
                subprocess.run([str(BINARY), "--quiet", "pack", str(work / f"s{len(packs)}.toml"), "-o", str(pk)], check=True,
                               capture_output=True)
                packs[scene] = pk
            case = work / "case"
            subprocess.run(["rm", "-rf", str(case)], check=True)
            subprocess.run([str(BINARY), "--quiet", "case", str(packs[scene]), "-o", str(case), *[a for o in overrides for a in ("--set", o)]],
                           check=True, capture_output=True)
            return json.loads((case / "case.json").read_text())
        for key, scene, overrides, np in ac.experiments():
            rec = records.get(key)
            if not rec or "results" not in rec:
                continue
            mesh = rec["results"]["mesh"]
            # The same mesh under another key (tolerances, presets, the serial half of a pair) is shown once.
            preset = next((o.split("=")[1] for o in overrides if o.startswith("flow.accuracy=")), "draft")
            cpd = next((o.split("=")[1] for o in overrides if o.startswith("mesh.cells_per_diameter=")),
                       {"draft": "16", "standard": "32", "fine": "64"}[preset])
            sig = (scene, float(cpd), tuple(o for o in overrides if o.startswith("mesh.") and "cells_per_diameter" not in o))
            if sig in seen:
                continue
            seen.add(sig)
            info = case_json(scene, overrides)
            est = info["mesh"]["estimated_cells"]
            made = mesh["cells"] + mesh.get("cells_cut", 0)
            rows.append((key, info["mesh"]["cells_per_diameter"], made, est, key in FITTED))
            print(f"{key}: {made} cells, estimate {est:.0f} ({100 * (est / made - 1):+.1f}%)", flush=True)
        # Refinement level 0 ([mesh] refinement = 0): the meshes of bench/snappy_settings.py.
        if ss.CACHE.exists():
            for key, rec in sorted(json.loads(ss.CACHE.read_text()).items()):
                name = rec.get("setting", "")
                if "k" not in rec or not name.startswith("refinement 0 + facet_size 2") or rec["np"] != 1:
                    continue
                overrides, _ = ss.SETTINGS[name] if name in ss.SETTINGS else ss.combination(name)
                sc = key.split("sc c=")[1] if "sc c=" in key else None
                tutorial = "lognormal" if key.endswith("| lognormal") else "quick_start"
                scene = (ss.SC_SCENE.format(c=sc) if sc else (ROOT / "tutorials" / tutorial / "scene.toml").read_text())
                sig = (scene, float(rec["cpd"]), tuple(overrides))
                if sig in seen:
                    continue
                seen.add(sig)
                est = case_json(scene, [f"mesh.cells_per_diameter={rec['cpd']}", *overrides])["mesh"]["estimated_cells"]
                made = rec["cells"] + rec.get("cells_cut", 0)
                label = (f"sc c={float(sc):.4g}" if sc else ("lognormal" if tutorial == "lognormal" else "random")) + f" level 0 cpd={rec['cpd']}"
                rows.append((label, rec["cpd"], made, est, False))
                print(f"{label}: {made} cells, estimate {est:.0f} ({100 * (est / made - 1):+.1f}%)", flush=True)
    out = ["# The cell estimate against snappyHexMesh", "",
           "Made by `/usr/bin/python3 bench/cell_estimate.py`: for each mesh of [accuracy-cost.md](accuracy-cost.md), "
           "`porepack case` with the same scene and overrides, its estimate (case.json `mesh.estimated_cells`, "
           "docs/meshing.md \"How many cells\") against the cells snappyHexMesh made (before any were cut). "
           "`fitted`: the meshes the estimate's band of 1.75 background cells was chosen on. `level 0`: `[mesh] refinement = 0` "
           "(the meshes of `bench/snappy_settings.py`), where the estimate has no band: the background cells whose centre is "
           "in the pore space.", "",
           "| mesh | cells per D | cells made | estimate | difference | fitted |", "|---|---|---|---|---|---|"]
    for key, cpd, made, est, fitted in rows:
        out.append(f"| {key} | {cpd:g} | {made} | {est:.0f} | {100 * (est / made - 1):+.1f}% | {'yes' if fitted else ''} |")
    for label, pick in (("random packings, level 1", lambda k: not k.startswith("sc") and "level 0" not in k),
                        ("simple cubic arrays, level 1", lambda k: k.startswith("sc") and "level 0" not in k),
                        ("random packings, level 0", lambda k: not k.startswith("sc") and "level 0" in k),
                        ("simple cubic arrays, level 0", lambda k: k.startswith("sc") and "level 0" in k)):
        for lo in (16, 24):
            errs = [100 * (e / m - 1) for k, c, m, e, _ in rows if pick(k) and c >= lo]
            if errs:
                out.append(f"\n{label}, {lo} cells per D and more: {min(errs):+.1f}% to {max(errs):+.1f}% ({len(errs)} meshes).")
    DOC.write_text("\n".join(out) + "\n")
    print(f"wrote {DOC}")


if __name__ == "__main__":
    main()
