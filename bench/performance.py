#!/usr/bin/python3
"""Time per sphere and peak memory of `porepack pack` against N, on 1 and 2 threads; writes docs/performance.md.

    /usr/bin/python3 bench/performance.py [--max-n 1000000] [--repeats 3] [--rerun]

Cases: uniform and sigma = 0.5; `single` (the scene defaults: phi_0 = 0.45, N_s = I = 1, one descent a
sphere) and the presets rcp and rlp (20 descents a sphere); N = 10^4 (3 runs), 10^5 (1 run) and 10^6
(single and rcp only: the rlp preset costs as much as rcp and more); cubic domains. The time
is the rearrangement's own (stats.json timings.rearrangement), the median of the repeats; the memory
is the peak resident set of the whole process (/usr/bin/time %M) less that of a 100-sphere run (the
libraries), per sphere; `whole` is the wall time of the command as a user runs it, with the default [analysis] keys
(g(r) included, since issue 19). Every case runs with `packing.threads=1` and `=2` side by side (issue 19), and their
packing.csv files are compared (the same, bit for bit, or the script stops). Runs are cached in
bench/results/performance.json like validation.py's.
"""
import hashlib
import argparse
import pathlib
import statistics
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import porepack_runs as pr  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "performance.json"
CASES = [(0.0, "single"), (0.0, "rcp"), (0.0, "rlp"), (0.5, "single"), (0.5, "rcp"), (0.5, "rlp")]


def scene(n, sigma):
    return pr.scene_text(n, sigma, pr.cube_width(n, sigma))


def packing_digest(out):
    return hashlib.sha256((out / "packing.csv").read_bytes()).hexdigest()


def measure(cache, n, sigma, preset, threads, repeats, rerun):
    recs = []
    for k in range(repeats):
        key = f"perf N={n} sigma={sigma} preset={preset} threads={threads} repeat={k}"
        print(key, flush=True)
        over = ([] if preset == "single" else [f"packing.preset={preset}"]) + [f"packing.threads={threads}"]
        recs.append(pr.run(cache, key, scene(n, sigma), over, rerun=rerun, digest=packing_digest))
    return recs


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--max-n", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--rerun", action="store_true")
    args = ap.parse_args()
    cache = pr.Cache(RESULTS)
    base = pr.run(cache, "perf baseline N=100", scene(100, 0.0), ["packing.preset=rlp"], rerun=args.rerun)
    rows = []
    for n in (10_000, 100_000, 1_000_000):
        if n > args.max_n:
            continue
        for sigma, preset in CASES:
            if n >= 1_000_000 and preset == "rlp":
                continue
            digests = set()
            for threads in (1, 2):
                recs = measure(cache, n, sigma, preset, threads, args.repeats if n <= 10_000 else 1, args.rerun)
                digests |= {r["digest"] for r in recs}
                t = statistics.median(r["stats"]["timings"]["rearrangement"] for r in recs)
                mem = max(r["peak_kB"] for r in recs) - base["peak_kB"]
                s = recs[0]["stats"]
                whole = statistics.median(r["wall_seconds"] for r in recs)
                again = s["rearrangement"]["settled_again"] / n
                rows.append((n, sigma, preset, threads, len(recs), t, t / n * 1e6, whole, mem * 1024 / n, s["porosity"],
                             s["rearrangement"]["shrunk_spheres"] / n, again))
            if len(digests) != 1:
                sys.exit(f"N = {n}, sigma = {sigma}, {preset}: packing.csv differs between 1 and 2 threads")
    out = ["# Performance", "",
           "Made by `/usr/bin/python3 bench/performance.py` (runs cached in `bench/results/performance.json`, each",
           "with its command). One core (threads 1) or both (threads 2) of the 2-core development machine, which is shared",
           "and noisy: compare ratios within this table. Time: the rearrangement's wall time (stats.json `timings.rearrangement`,",
           "the settling without the stability check after it),",
           "median of the repeats; whole: the wall time of `porepack pack` with the default keys (g(r) included), median of the",
           "repeats. Memory: peak resident set of the process less that of a 100-sphere run "
           f"({base['peak_kB'] / 1024:.0f} MB, the libraries), per sphere.", "",
           "Threads: `[packing] threads`; both give the same packing.csv byte for byte (the script compares them). Settled",
           "again: settlings made on a thread ahead of their turn and made again, per sphere (stats.json",
           "`rearrangement.settled_again`).", "",
           "| N | sigma | preset | threads | runs | time (s) | time per sphere (us) | whole (s) | speed-up (time, whole) | memory per sphere (bytes) | porosity | spheres shrunk | settled again |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    single = {(r[0], r[1], r[2]): r for r in rows if r[3] == 1}
    for n, sigma, preset, threads, k, t, us, whole, b, por, shr, again in rows:
        one = single[(n, sigma, preset)]
        speed = "" if threads == 1 else f"{one[5] / t:.2f}, {one[7] / whole:.2f}"
        out.append(f"| {n} | {sigma} | {preset} | {threads} | {k} | {t:.2f} | {us:.1f} | {whole:.2f} | {speed} | {b:.0f} | {por:.4f} | "
                   f"{100 * shr:.2f}% | {100 * again:.2f}% |")
    out.append("")
    scaling = []
    for sigma, preset in CASES:
        per = {r[0]: r[6] for r in rows if r[1] == sigma and r[2] == preset and r[3] == 2}
        if 10_000 in per and max(per) > 10_000:
            big = max(per)
            scaling.append(f"- sigma = {sigma}, {preset}, 2 threads: time per sphere at N = {big} is {per[big] / per[10_000]:.2f} x that at 10^4.")
    out += ["## Scaling", ""] + scaling + [""]
    intro = pr.ROOT / "docs" / "performance_notes.md"
    if intro.exists():
        out.append(intro.read_text())
    (pr.ROOT / "docs" / "performance.md").write_text("\n".join(out) + "\n")
    print("wrote docs/performance.md")


if __name__ == "__main__":
    main()
