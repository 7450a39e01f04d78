#!/usr/bin/env python3
"""What mirror z faces cost where the truth is known: media periodic along z as well.

    /usr/bin/python3 bench/mirror_bias.py [--rerun] [--report-only] [--np N]

A packing is not periodic along z, so neither of porepack's z faces ([mesh] z_faces) gives the medium's k
exactly: the periodic tile has a seam where its top meets its bottom, mirror faces reflect the box. Here the
medium is made periodic along z too, so that the periodic box of one period is that medium exactly and the
mirror box of the same period shows the mirror faces' own error. Each medium: N equal spheres (d = 0.5 mm,
the quick start's) at random in a cube of 4 diameters, periodic along x, y and z, pushed apart pair by pair
(minimum image) until no two overlap by more than 1e-10 of their radii sum, at a solid fraction of 0.58: a
dense random arrangement with many near contacts, not a deposition. The cube is repeated along z into a
column, written as a packing, and `porepack case` cuts the box z = [L, 2L] with each kind of z faces, at
`draft`, solved by `./Allrun -np N` (default 2). Results are cached in bench/results/mirror_bias.json; the
report is the "Media periodic along z" part of docs/sampling-error.md's mirror section, written by
bench/sampling_error.py from this cache.
"""
import argparse
import pathlib
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from porepack_runs import Cache, ROOT  # noqa: E402
from sampling_error import measure, porepack  # noqa: E402

CACHE = ROOT / "bench" / "results" / "mirror_bias.json"
RADIUS = 2.5e-4
WIDTH_D = 4
SOLID_FRACTION = 0.58
SEEDS = range(1, 7)
PERIODS = 3  # the column's height in periods; the box is the middle one
# The period along z in lateral widths: 1, a cube; 2, a box twice as tall, whose mirror faces are half as much of it.
HEIGHTS = {1: SEEDS, 2: range(1, 5)}


def medium(seed, height=1):
    """Centres (m) of a dense random arrangement of equal spheres, periodic along x and y with period L and along
    z with period height * L; and L."""
    L = WIDTH_D * 2 * RADIUS
    period = np.array([L, L, height * L])
    n = round(SOLID_FRACTION * height * L ** 3 / (4 / 3 * np.pi * RADIUS ** 3))
    rng = np.random.default_rng(seed if height == 1 else 1000 * height + seed)
    x = rng.random((n, 3)) * period
    d0 = 2 * RADIUS
    for _ in range(200000):
        diff = x[:, None, :] - x[None, :, :]
        diff -= period * np.round(diff / period)
        dist = np.linalg.norm(diff, axis=2)
        np.fill_diagonal(dist, np.inf)
        overlap = d0 - dist
        if overlap.max() <= 1e-10 * d0:
            return np.mod(x, period), L
        # Each overlapping pair moves apart by half its overlap each, a little more so that it ends open.
        push = np.where(overlap > 0, 0.5 * overlap * 1.0001 + 1e-12 * d0, 0.0) / np.where(np.isfinite(dist), np.maximum(dist, 1e-300), 1)
        x += np.einsum("ij,ijk->ik", push, diff)
    raise RuntimeError(f"seed {seed}: overlaps remain")


def record_key(seed, height, kind):
    return f"seed {seed} {kind}" if height == 1 else f"height {height} seed {seed} {kind}"


def run(cache, np_ranks, rerun, height):
    for seed in HEIGHTS[height]:
        keys = {kind: record_key(seed, height, kind) for kind in ("periodic", "mirror")}
        if all(k in cache.data for k in keys.values()) and not rerun:
            continue
        centres, L = medium(seed, height)
        H = height * L
        work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-mirror-bias-"))
        try:
            # A packing folder for the column: porepack packs a scene of the same domain, its packing.csv replaced.
            (work / "scene.toml").write_text(f'[domain]\nsize = [{L!r}, {L!r}]\n[sizes]\ndistribution = "uniform"\n'
                                             f'median_radius = {RADIUS!r}\n[packing]\ncount = {len(centres) * PERIODS}\n'
                                             f'[flow]\naccuracy = "draft"\n')
            porepack("pack", str(work / "scene.toml"), "-o", str(work / "pk"))
            rows = [f"{c[0]!r},{c[1]!r},{c[2] + p * H!r},{RADIUS!r}" for p in range(PERIODS) for c in centres]
            (work / "pk" / "packing.csv").write_text("x,y,z,r\n" + "\n".join(rows) + "\n")
            box = f"mesh.box_z=[{H!r}, {2 * H!r}]"
            for kind, key in keys.items():
                if key in cache.data and not rerun:
                    continue
                measure(cache, key, work / "pk", work / kind, ["--set", box, "--set", f'mesh.z_faces="{kind}"'], np_ranks,
                        {"seed": seed, "height": height, "spheres_per_period": len(centres), "period": L, "np": np_ranks},
                        packed_by=f"bench/mirror_bias.py medium(seed={seed}, height={height}) written as PK")
        finally:
            shutil.rmtree(work, ignore_errors=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--height", type=int, choices=sorted(HEIGHTS), help="only this period along z (lateral widths)")
    args = ap.parse_args()
    cache = Cache(CACHE)
    if not args.report_only:
        for height in HEIGHTS:
            if args.height in (None, height):
                run(cache, args.np, args.rerun, height)
    for height, seeds in HEIGHTS.items():
      for seed in seeds:
        p, m = cache.data.get(record_key(seed, height, "periodic")), cache.data.get(record_key(seed, height, "mirror"))
        if p and m and "k" in p and "k" in m:
            print(f"height {height} seed {seed}: periodic {p['k']:.4g} (porosity {p['porosity_box']:.4f}), mirror {m['k']:.4g} "
                  f"({m['porosity_box']:.4f}), mirror / periodic {m['k'] / p['k']:.3f}")


if __name__ == "__main__":
    main()
