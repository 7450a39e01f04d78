#!/usr/bin/python3
"""Cost of the correlated field (Eq. 3.2) for grids of 64^3, 128^3 and 256^3 nodes; appends to docs/performance.md.

    /usr/bin/python3 bench/field.py [--rerun]

Each grid is the field of a scene whose lateral period is n median diameters and whose initial depth is
about n - 1 (grid_spacing = one median diameter, uniform spheres, lengths 0.1 X, 0.1 Y, 0.05 Z), placed
with `rearrange = false` so that the run is the field, the placement and the analysis. The field's own
time is stats.json correlation.field.seconds; memory is the peak resident set less that of a 100-sphere
run. The share of the packing is the field's time over the time `pack` takes to rearrange that many
spheres at the measured cost per sphere (docs/performance.md, same N or the nearest).
"""
import argparse
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import porepack_runs as pr  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "field.json"
PERF = pr.ROOT / "bench" / "results" / "performance.json"


def scene(n):
    d = 1e-3  # median diameter
    width = n * d
    # Eq. 3.3 with phi_0 = 0.45: N spheres of diameter d fill a depth of (n - 1) d.
    count = int(round((n - 1) * d * width * width * 0.55 / (math.pi / 6 * d ** 3)))
    return (f"[domain]\nsize = [{width!r}, {width!r}]\n[sizes]\ndistribution = \"uniform\"\nmedian_radius = {d / 2!r}\n"
            f"[packing]\ncount = {count}\nrearrange = false\n[analysis]\nrdf = false\n"
            f"[correlation]\nlengths = [{0.1 * width!r}, {0.1 * width!r}, {0.05 * (n - 1) * d!r}]\ngrid_spacing = {d!r}\n"), count


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rerun", action="store_true")
    args = ap.parse_args()
    cache = pr.Cache(RESULTS)
    base = pr.run(cache, "field baseline N=100", pr.scene_text(100, 0.0, 5, margin=0.5), ["packing.rearrange=false", "analysis.rdf=false"],
                  rerun=args.rerun)
    perf = pr.Cache(PERF).data
    per_sphere = {}
    for k, r in perf.items():
        if k.startswith("perf N=") and "sigma=0.0 preset=rcp" in k:
            n = int(k.split()[1][2:])
            per_sphere.setdefault(n, []).append(r["stats"]["timings"]["rearrangement"] / n)
    rows = []
    for n in (64, 128, 256):
        text, count = scene(n)
        print(f"field {n}^3 ({count} spheres)", flush=True)
        rec = pr.run(cache, f"field n={n}", text, [], rerun=args.rerun)
        f = rec["stats"]["correlation"]["field"]
        t_sphere = None
        if per_sphere:
            nearest = min(per_sphere, key=lambda m: abs(math.log(m / count)))
            t_sphere = sorted(per_sphere[nearest])[len(per_sphere[nearest]) // 2]
        rows.append((n, f["nodes"], f["embedded_nodes_z"], f["embeddings_tried"], f["min_eigenvalue_ratio"], f["seconds"],
                     (rec["peak_kB"] - base["peak_kB"]) / 1024, count, t_sphere))
    out = ["", "## The correlated field (Eq. 3.2)", "",
           "Made by `/usr/bin/python3 bench/field.py` (runs cached in `bench/results/field.json`). Grid spacing one",
           "median diameter, lengths 0.1 X, 0.1 Y, 0.05 Z. Memory: whole `pack` run (field, placement of the",
           "spheres, analysis) less the libraries. Share: the field's time over the rearrangement of the same",
           "spheres at the rcp cost per sphere measured above (uniform, nearest N).", "",
           "| grid | nodes | embedded along z | embeddings tried | smallest eigenvalue / largest | field (s) | run memory (MB) | spheres | share of the packing |",
           "|---|---|---|---|---|---|---|---|---|"]
    for n, nodes, mz, tried, lam, sec, mem, count, t in rows:
        share = f"{100 * sec / (count * t):.2f}%" if t else "-"
        out.append(f"| {n}^3 | {nodes[0]} x {nodes[1]} x {nodes[2]} | {mz} | {tried} | {lam:.2e} | {sec:.2f} | {mem:.0f} | {count} | {share} |")
    doc = pr.ROOT / "docs" / "performance.md"
    text = doc.read_text() if doc.exists() else "# Performance\n"
    marker = "\n## The correlated field (Eq. 3.2)\n"
    if marker in text:
        text = text[:text.index(marker)]
    doc.write_text(text.rstrip("\n") + "\n" + "\n".join(out) + "\n")
    print("appended to docs/performance.md")


if __name__ == "__main__":
    main()
