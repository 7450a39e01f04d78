"""Shared helpers for the bench scripts: run porepack on a scene with overrides, cache the results.

Every run is keyed by its scene and overrides; a result already in the cache file is not run again
(delete the entry, or pass --rerun to the script, to measure it anew).
"""
import json
import os
import pathlib
import shutil
import subprocess
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
BINARY = pathlib.Path(os.environ.get("POREPACK", ROOT / "build" / "release" / "bin" / "porepack"))


def scene_text(count, sigma, width_over_d, margin=3.0, median_radius=5e-4):
    """A cubic-ish scene: lateral period `width_over_d` median diameters, N spheres, log-normal sigma."""
    width = width_over_d * 2 * median_radius
    dist = 'distribution = "uniform"' if sigma == 0 else f'distribution = "lognormal"\nsigma = {sigma}'
    return (f"[domain]\nsize = [{width!r}, {width!r}]\n[sizes]\n{dist}\nmedian_radius = {median_radius!r}\n"
            f"[packing]\ncount = {count}\n[analysis]\nmargin = {margin!r}\n")


def cube_width(count, sigma, porosity=0.40):
    """Lateral period (in median diameters) that makes a packing of `count` spheres about as tall as wide."""
    import math
    mean_r3 = math.exp(4.5 * sigma * sigma)  # E[r^3] / r_o^3 of the log-normal, untruncated
    volume = count * 4.0 / 3.0 * math.pi * mean_r3 / 8.0  # in median diameters cubed
    return (volume / (1 - porosity)) ** (1.0 / 3.0)


class Cache:
    def __init__(self, path):
        self.path = pathlib.Path(path)
        self.data = json.loads(self.path.read_text()) if self.path.exists() else {}
        self._loaded = json.loads(json.dumps(self.data))  # as read, to tell which records this run changed

    def save(self):
        """Writes the cache, merged into what is on disk now: another script run on the same cache (a long
        series in the background, one rerun beside it) keeps its records."""
        self.path.parent.mkdir(parents=True, exist_ok=True)
        on_disk = json.loads(self.path.read_text()) if self.path.exists() else {}
        changed = {k: v for k, v in self.data.items() if self._loaded.get(k) != v}
        on_disk.update(changed)
        self.data = {**self.data, **on_disk}
        self._loaded = json.loads(json.dumps(self.data))
        tmp = self.path.with_suffix(f".tmp{os.getpid()}")
        tmp.write_text(json.dumps(on_disk, indent=1, sort_keys=True) + "\n")
        tmp.replace(self.path)


def run(cache, key, scene, overrides, keep=(), rerun=False, digest=None):
    """Runs `porepack pack` unless `key` is cached; returns the cached record.

    The record holds stats.json (without the echoed scene), the wall time, the text of each file
    named in `keep` (e.g. rdf.csv), and what `digest(output_dir)` returns, under "digest"."""
    if key in cache.data and not rerun:
        return cache.data[key]
    work = pathlib.Path(tempfile.mkdtemp(prefix="porepack-bench-"))
    try:
        (work / "scene.toml").write_text(scene)
        cmd = [str(BINARY), "--quiet", "pack", str(work / "scene.toml"), "-o", str(work / "out")]
        for o in overrides:
            cmd += ["--set", o]
        start = time.perf_counter()
        proc = subprocess.run(["/usr/bin/time", "-f", "%M"] + cmd, capture_output=True, text=True)
        wall = time.perf_counter() - start
        if proc.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}")
        stats = json.loads((work / "out" / "stats.json").read_text())
        stats.pop("scene", None)
        record = {"stats": stats, "wall_seconds": wall, "peak_kB": int(proc.stderr.strip().splitlines()[-1]),
                  "command": "porepack pack scene.toml " + " ".join(f"--set {o}" for o in overrides)}
        for name in keep:
            record[name] = (work / "out" / name).read_text()
        if digest:
            record["digest"] = digest(work / "out")
        cache.data[key] = record
        cache.save()
        return record
    finally:
        shutil.rmtree(work, ignore_errors=True)


def as_cyclic(case):
    """Cyclic pairs in blockMeshDict from the start and no createPatch, as porepack meshed before 2026-12-17 (serial only):
    for comparisons in one sitting, the machine's speed drifting by tens of per cent from hour to hour."""
    bm = case / "system" / "blockMeshDict"
    text = bm.read_text()
    for a in "xyz":
        for side, other in (("min", "max"), ("max", "min")):
            text = text.replace(f"{a}_{side}_open {{ type patch;", f"{a}_{side} {{ type cyclic; neighbourPatch {a}_{other};")
    bm.write_text(text)
    rf = case / "run_functions"
    new = rf.read_text().replace("    runApplication createPatch -overwrite\n", "    : # cyclic from blockMesh on\n")
    assert new != rf.read_text()
    rf.write_text(new)


def step_walls(case, start):
    """Wall seconds of each Allrun step, from the times its log was last written: a step ends when its
    log stops growing, and starts where the previous one ended (the first at the Allrun's start)."""
    logs = sorted((p.stat().st_mtime_ns, str(p.relative_to(case))) for p in case.rglob("log.*"))
    out, prev = {}, start
    for t, name in logs:
        out[name] = (t - prev) / 1e9
        prev = t
    return out
