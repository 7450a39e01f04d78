#!/usr/bin/python3
"""Reproduces the paper's figures with porepack and writes docs/validation.md and docs/figures/*.png.

    /usr/bin/python3 bench/validation.py [--only map,size,sigma,classes] [--rerun]

Runs what bench/results/validation.json does not hold yet, then writes the report from the cache.
Every number in the report is a porepack output measured in the bulk window (stats.json), with the
command that made it. Needs python3-matplotlib (scripts/setup.sh --bench).
"""
import argparse
import json
import math
import pathlib
import statistics
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import correlation_retention  # noqa: E402
import target_porosity  # noqa: E402
import porepack_runs as pr  # noqa: E402

RESULTS = pr.ROOT / "bench" / "results" / "validation.json"
DOCS = pr.ROOT / "docs"
FIGURES = DOCS / "figures"

MAP_PHI0 = [0.30, 0.35, 0.40, 0.45, 0.50]
MAP_SITES = [1, 2, 5, 10, 20]
MAP_N = 20000
INDEX_I = [1, 2, 3, 5, 8, 12, 16, 20]
INDEX_SIGMAS = [0.0, 0.3, 0.5]
SIZE_N = [100, 300, 1000, 3000, 10000, 30000, 100000, 300000]
SIZE_SEEDS = {100: 5, 300: 5, 1000: 5, 3000: 5, 10000: 3, 30000: 3, 100000: 2, 300000: 1}
SIGMAS = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8]
SIGMA_N = 20000
CLASS_SIGMAS = [0.3, 0.5, 0.7]
CORR_SIZE_N = [3000, 10000, 30000]
CORR_SIZE_SEEDS = 2
CORR_LC = [0.02, 0.05, 0.1, 0.2, 0.3]
CORR_N = 20000
PAPER_RDF_PEAKS = [1.70, 1.98, 2.65, 3.60]


def scene(count, sigma, margin=3.0):
    return pr.scene_text(count, sigma, pr.cube_width(count, sigma), margin)


def margin_for(count):
    # Below ~2000 spheres a cube has no bulk three mean diameters from floor and top: use a quarter
    # of the height instead (marked in the report).
    height = pr.cube_width(count, 0.0)
    return 3.0 if height > 14 else round(height / 4, 2)


def run_map(cache, rerun):
    for sigma in (0.0, 0.3):
        for phi0 in MAP_PHI0:
            for ns in MAP_SITES:
                key = f"map sigma={sigma} phi0={phi0} Ns=I={ns} N={MAP_N}"
                over = [f"packing.initial_porosity={phi0}", f"packing.stable_sites={ns}", f"packing.porosity_index={ns}",
                        "analysis.rdf=false"]
                print(key, flush=True)
                pr.run(cache, key, scene(MAP_N, sigma), over, rerun=rerun)


def run_index(cache, rerun):
    for sigma in INDEX_SIGMAS:
        for index in INDEX_I:
            key = f"index sigma={sigma} phi0=0.5 Ns=20 I={index} N={MAP_N}"
            over = ["packing.initial_porosity=0.5", "packing.stable_sites=20", f"packing.porosity_index={index}",
                    "analysis.rdf=false"]
            print(key, flush=True)
            pr.run(cache, key, scene(MAP_N, sigma), over, rerun=rerun)


def run_size(cache, rerun):
    for preset in ("rcp", "rlp"):
        for n in SIZE_N:
            for seed in range(1, SIZE_SEEDS[n] + 1):
                key = f"size preset={preset} N={n} seed={seed}"
                print(key, flush=True)
                keep = ("rdf.csv",) if (preset == "rcp" and n == max(SIZE_N)) else ()
                over = [f"packing.preset={preset}", f"packing.seed={seed}"] + ([] if keep else ["analysis.rdf=false"])
                pr.run(cache, key, scene(n, 0.0, margin_for(n)), over, keep=keep, rerun=rerun)


def correlated_scene(count, sigma, lc):
    """The paper's Sec. IV.C geometry: l_cx / X = l_cy / Y = lc and l_cz / Z = 0.05, Z the initial depth."""
    import math
    width = pr.cube_width(count, sigma) * 2 * 5e-4  # metres
    mean_r3 = (5e-4 ** 3) * math.exp(4.5 * sigma * sigma)
    depth = count * 4.0 / 3.0 * math.pi * mean_r3 / (width * width * 0.55)  # Eq. 3.3 with phi_0 = 0.45
    # The depth is given, not the count (the paper's way): Z and l_cz stay exact, N is about `count`.
    text = pr.scene_text(count, sigma, pr.cube_width(count, sigma)).replace(f"count = {count}\n", "")
    text = text.replace("[sizes]", f"height = {depth!r}\n[sizes]")
    # The paper's placement, whatever the default (issue 17 added even_solid).
    return text + f"[correlation]\nplacement = \"paper\"\nlengths = [{lc * width!r}, {lc * width!r}, {0.05 * depth!r}]\n"


def run_corr(cache, rerun):
    for preset in ("rcp", "rlp"):
        for sigma in (0.3, 0.5):
            for n in CORR_SIZE_N:
                for seed in range(1, CORR_SIZE_SEEDS + 1):
                    key = f"corr preset={preset} sigma={sigma} Lc=0.1 N={n} seed={seed}"
                    print(key, flush=True)
                    pr.run(cache, key, correlated_scene(n, sigma, 0.1), [f"packing.preset={preset}", f"packing.seed={seed}",
                                                                          "analysis.rdf=false"], rerun=rerun)
        for lc in CORR_LC:
            key = f"corr preset={preset} sigma=0.3 Lc={lc} N={CORR_N} seed=1"
            print(key, flush=True)
            pr.run(cache, key, correlated_scene(CORR_N, 0.3, lc), [f"packing.preset={preset}", "analysis.rdf=false"],
                   keep=("radius_correlation.csv",) if lc == 0.1 else (), rerun=rerun)


def run_sigma(cache, rerun):
    for preset in ("rcp", "rlp"):
        for sigma in SIGMAS:
            key = f"sigma preset={preset} sigma={sigma} N={SIGMA_N}"
            print(key, flush=True)
            pr.run(cache, key, scene(SIGMA_N, sigma), [f"packing.preset={preset}", "analysis.rdf=false"], rerun=rerun)


# ---- report ---------------------------------------------------------------------------------

def plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as p
    return p


def save_figure(fig, name, alt, out):
    """Writes docs/figures/NAME and links it from the report."""
    fig.tight_layout()
    fig.savefig(FIGURES / name, dpi=110)
    out.append(f"\n![{alt}](figures/{name})\n")


def stat(rec, *path):
    v = rec["stats"]
    for k in path:
        v = v[k]
    return v


def over_seeds(recs):
    """Mean and standard deviation (0 for one run) of bulk porosity and coordination over runs."""
    por = [stat(r, "porosity") for r in recs]
    coo = [stat(r, "coordination_mean") for r in recs]
    sd = lambda v: statistics.stdev(v) if len(v) > 1 else 0.0
    return statistics.mean(por), sd(por), statistics.mean(coo), sd(coo)


def shrunk(rec):
    r = rec["stats"]["rearrangement"]
    return r["shrunk_spheres"] / rec["stats"]["count"]


def report_map(cache, out):
    rows = []
    for sigma in (0.0, 0.3):
        out.append(f"\n### sigma = {sigma}\n")
        out.append("| phi_0 | N_s = I | porosity | C_n | spheres shrunk | volume lost | time (s) |")
        out.append("|---|---|---|---|---|---|---|")
        for phi0 in MAP_PHI0:
            for ns in MAP_SITES:
                rec = cache.data.get(f"map sigma={sigma} phi0={phi0} Ns=I={ns} N={MAP_N}")
                if not rec:
                    continue
                lost = stat(rec, "rearrangement", "volume_lost_fraction")
                out.append(f"| {phi0:.2f} | {ns} | {stat(rec, 'porosity'):.4f} | {stat(rec, 'coordination_mean'):.3f} | "
                           f"{100 * shrunk(rec):.2f}% | {100 * lost:.2f}% | {rec['wall_seconds']:.1f} |")
                rows.append((sigma, phi0, ns, stat(rec, "porosity"), lost))
    if not rows:
        return
    p = plt()
    fig, axes = p.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, sigma in zip(axes, (0.0, 0.3)):
        for ns in MAP_SITES:
            pts = [(r[1], r[3]) for r in rows if r[0] == sigma and r[2] == ns]
            if pts:
                ax.plot(*zip(*pts), "o-", label=f"N_s = I = {ns}")
        ax.set_title(f"sigma = {sigma}")
        ax.set_xlabel("initial porosity phi_0")
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("bulk porosity")
    axes[0].legend()
    save_figure(fig, "porosity_map.png", "porosity map", out)


def report_index(cache, out):
    out.append("| sigma | I | porosity | C_n | bridges | spheres shrunk | time (s) |")
    out.append("|---|---|---|---|---|---|---|")
    p = plt()
    fig, ax = p.subplots(figsize=(6, 4))
    for sigma in INDEX_SIGMAS:
        pts = []
        for index in INDEX_I:
            rec = cache.data.get(f"index sigma={sigma} phi0=0.5 Ns=20 I={index} N={MAP_N}")
            if not rec:
                continue
            n = stat(rec, "count")
            out.append(f"| {sigma} | {index} | {stat(rec, 'porosity'):.4f} | {stat(rec, 'coordination_mean'):.3f} | "
                       f"{100 * stat(rec, 'rearrangement', 'registered').get('bridge', 0) / n:.1f}% | {100 * shrunk(rec):.2f}% | "
                       f"{rec['wall_seconds']:.1f} |")
            pts.append((index, stat(rec, "porosity")))
        if pts:
            ax.plot(*zip(*pts), "o-", label=f"sigma = {sigma}")
    ax.axhspan(0.445, 0.45, color="tab:red", alpha=0.25, label="RLP, Onoda & Liniger 1990")
    ax.axhspan(0.3634, 0.3635, color="k", alpha=0.4, label="the paper's RCP")
    ax.set_xlabel("porosity index I (of N_s = 20 sites)")
    ax.set_ylabel("bulk porosity")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save_figure(fig, "porosity_index.png", "porosity against I", out)


def report_size(cache, out):
    p = plt()
    fig, axes = p.subplots(1, 2, figsize=(10, 4))
    out.append("| preset | N | seeds | margin (D) | porosity (mean +- sd) | C_n (mean +- sd) | time per sphere (us) |")
    out.append("|---|---|---|---|---|---|---|")
    for preset in ("rcp", "rlp"):
        xs, ph, phs, cn, cns = [], [], [], [], []
        for n in SIZE_N:
            recs = [cache.data[k] for k in (f"size preset={preset} N={n} seed={s}" for s in range(1, SIZE_SEEDS[n] + 1))
                    if k in cache.data]
            if not recs:
                continue
            t = statistics.median(stat(r, "timings", "rearrangement") / n * 1e6 for r in recs)
            mp, sp, mc, sc = over_seeds(recs)
            out.append(f"| {preset} | {n} | {len(recs)} | {margin_for(n)} | {mp:.4f} +- {sp:.4f} | {mc:.3f} +- {sc:.3f} | {t:.1f} |")
            xs.append(n), ph.append(mp), phs.append(sp), cn.append(mc), cns.append(sc)
        if xs:
            axes[0].errorbar(xs, ph, yerr=phs, fmt="o-", capsize=3, label=preset)
            axes[1].errorbar(xs, cn, yerr=cns, fmt="o-", capsize=3, label=preset)
    axes[0].axhspan(0.3634, 0.3635, color="k", alpha=0.4, label="paper RCP 0.3634-0.3635")
    axes[1].axhspan(5.94, 5.95, color="k", alpha=0.4, label="paper RCP 5.94-5.95")
    for ax, label in zip(axes, ("bulk porosity", "mean coordination number")):
        ax.set_xscale("log")
        ax.set_xlabel("spheres N")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend()
    save_figure(fig, "size_convergence.png", "size convergence", out)


def report_rdf(cache, out):
    rec = cache.data.get(f"size preset=rcp N={max(SIZE_N)} seed=1")
    if not rec or "rdf.csv" not in rec:
        out.append("(not measured yet)")
        return
    lines = rec["rdf.csv"].strip().splitlines()[1:]
    r = [float(l.split(",")[0]) for l in lines]
    g = [float(l.split(",")[1]) for l in lines]
    # Smooth over three bins, then local maxima beyond the contact peak that stand above their surroundings.
    gs = [sum(g[max(0, i - 1):i + 2]) / len(g[max(0, i - 1):i + 2]) for i in range(len(g))]
    peaks = [r[i] for i in range(5, len(gs) - 5) if r[i] > 1.2 and gs[i] == max(gs[i - 5:i + 6]) and gs[i] > 1.02]
    out.append("| paper's secondary peak (diameters) | nearest porepack peak | difference |")
    out.append("|---|---|---|")
    for pk in PAPER_RDF_PEAKS:
        near = min(peaks, key=lambda x: abs(x - pk)) if peaks else float("nan")
        out.append(f"| {pk:.2f} | {near:.2f} | {near - pk:+.2f} |")
    out.append(f"\nAll local maxima beyond 1.2 D: {', '.join(f'{x:.2f}' for x in peaks)}. "
               f"The bin is {stat(rec, 'rdf', 'bin')} D, in units of the mean diameter.")
    p = plt()
    fig, ax = p.subplots(figsize=(8, 3.5))
    ax.plot(r, g, lw=1)
    for pk in PAPER_RDF_PEAKS:
        ax.axvline(pk, color="r", ls="--", lw=0.8)
    ax.set_xlabel("r / D")
    ax.set_ylabel("g(r)")
    ax.set_ylim(0, min(6, max(g) * 1.05))
    ax.set_title("uniform spheres, preset rcp; dashed: the paper's secondary peaks")
    save_figure(fig, "rdf_rcp.png", "rdf", out)


def report_sigma(cache, out):
    p = plt()
    fig, axes = p.subplots(1, 2, figsize=(10, 4))
    out.append("| preset | sigma | porosity | within the margins | top layer (D, porosity) | C_n | spheres shrunk | saddle | bridge | "
               "time per sphere (us) |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    for preset in ("rcp", "rlp"):
        pts = []
        for sigma in SIGMAS:
            rec = cache.data.get(f"sigma preset={preset} sigma={sigma} N={SIGMA_N}")
            if not rec:
                continue
            reg = stat(rec, "rearrangement", "registered")
            n = stat(rec, "count")
            top = stat(rec, "top_layer")
            out.append(f"| {preset} | {sigma} | {stat(rec, 'porosity'):.4f} | {stat(rec, 'interior', 'margins_porosity'):.4f} | "
                       f"{top['thickness_diameters']:.1f}, {top['porosity']:.3f} | {stat(rec, 'coordination_mean'):.3f} | "
                       f"{100 * shrunk(rec):.2f}% | {100 * reg.get('saddle', 0) / n:.1f}% | {100 * reg.get('bridge', 0) / n:.1f}% | "
                       f"{stat(rec, 'timings', 'rearrangement') / n * 1e6:.0f} |")
            pts.append((sigma, stat(rec, "porosity"), stat(rec, "coordination_mean")))
        if pts:
            s, ph, cn = zip(*pts)
            axes[0].plot(s, ph, "o-", label=preset)
            axes[1].plot(s, cn, "o-", label=preset)
    for ax, label in zip(axes, ("bulk porosity", "mean coordination number")):
        ax.set_xlabel("sigma (std of ln r)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend()
    save_figure(fig, "sigma.png", "porosity and coordination against sigma", out)


def report_classes(cache, out):
    p = plt()
    fig, axes = p.subplots(1, len(CLASS_SIGMAS), figsize=(12, 3.6), sharey=True)
    for ax, sigma in zip(axes, CLASS_SIGMAS):
        rec = cache.data.get(f"sigma preset=rcp sigma={sigma} N={SIGMA_N}")
        if not rec:
            continue
        classes = stat(rec, "coordination_by_radius")
        total = stat(rec, "coordination_spheres")
        bottom = None
        width = len(stat(rec, "coordination_histogram"))
        out.append(f"\nsigma = {sigma} (radius classes in units of r_o; share of bulk spheres with C_n contacts):\n")
        out.append("| class (r / r_o) | spheres | mean C_n |")
        out.append("|---|---|---|")
        import numpy as np
        bottom = np.zeros(width)
        ro = 5e-4
        for c in classes:
            if c["spheres"] == 0:
                continue
            h = np.array(c["histogram"] + [0] * (width - len(c["histogram"])), dtype=float) / total
            ax.bar(range(width), h, bottom=bottom, label=f"{c['r_lo'] / ro:.1f}-{c['r_hi'] / ro:.1f}")
            bottom += h
            out.append(f"| {c['r_lo'] / ro:.1f}-{c['r_hi'] / ro:.1f} | {c['spheres']} | {c['mean']:.2f} |")
        ax.set_title(f"sigma = {sigma}")
        ax.set_xlabel("coordination number")
        ax.set_xlim(-0.5, 14.5)
        ax.legend(fontsize=7, title="r / r_o")
    axes[0].set_ylabel("fraction of bulk spheres")
    save_figure(fig, "coordination_by_radius.png", "coordination by radius class", out)


def report_corr(cache, out):
    p = plt()
    out.append("### Against the number of spheres, L_c = 0.1 (Fig. 11)\n")
    out.append("| preset | sigma | N | seeds | porosity (mean +- sd) | C_n (mean +- sd) | uncorrelated porosity (same N, sigma) |")
    out.append("|---|---|---|---|---|---|---|")
    fig, axes = p.subplots(1, 2, figsize=(10, 4))
    for preset in ("rcp", "rlp"):
        for sigma in (0.3, 0.5):
            xs, ph, phs, cn, cns = [], [], [], [], []
            for n in CORR_SIZE_N:
                recs = [cache.data[k] for k in (f"corr preset={preset} sigma={sigma} Lc=0.1 N={n} seed={s}"
                                                for s in range(1, CORR_SIZE_SEEDS + 1)) if k in cache.data]
                if not recs:
                    continue
                mp, sp, mc, sc = over_seeds(recs)
                plain = cache.data.get(f"sigma preset={preset} sigma={sigma} N={SIGMA_N}")
                plain_txt = f"{stat(plain, 'porosity'):.4f} (N = {SIGMA_N})" if plain else "-"
                out.append(f"| {preset} | {sigma} | {n} | {len(recs)} | {mp:.4f} +- {sp:.4f} | {mc:.3f} +- {sc:.3f} | {plain_txt} |")
                xs.append(n), ph.append(mp), phs.append(sp), cn.append(mc), cns.append(sc)
            if xs:
                axes[0].errorbar(xs, ph, yerr=phs, fmt="o-", capsize=3, label=f"{preset}, sigma {sigma}")
                axes[1].errorbar(xs, cn, yerr=cns, fmt="o-", capsize=3, label=f"{preset}, sigma {sigma}")
    for ax, label in zip(axes, ("bulk porosity", "mean coordination number")):
        ax.set_xscale("log"), ax.set_xlabel("spheres N"), ax.set_ylabel(label), ax.grid(alpha=0.3), ax.legend(fontsize=8)
    save_figure(fig, "correlated_size.png", "correlated packings against N", out)

    out.append("### Against the correlation length L_c = l_cx / X, sigma = 0.3 (Figs. 12, 13)\n")
    out.append(f"N = {CORR_N}, l_cz / Z = 0.05. rho(l): correlation of ln r at a lag of one correlation length (the field itself: exp(-1) = 0.37), "
               "as placed and after packing.\n")
    out.append("| preset | L_c | porosity | C_n | rho(l_cx) placed | rho(l_cx) packed | rho(l_cz) placed | rho(l_cz) packed | packed depth / Z |")
    out.append("|---|---|---|---|---|---|---|---|---|")
    fig, axes = p.subplots(1, 2, figsize=(10, 4))
    for preset in ("rcp", "rlp"):
        pts = []
        for lc in CORR_LC:
            rec = cache.data.get(f"corr preset={preset} sigma=0.3 Lc={lc} N={CORR_N} seed=1")
            if not rec:
                continue
            c = stat(rec, "correlation")
            f = lambda v: "-" if v is None else f"{v:.3f}"
            out.append(f"| {preset} | {lc} | {stat(rec, 'porosity'):.4f} | {stat(rec, 'coordination_mean'):.3f} | "
                       f"{f(c.get('placed_fit', {}).get('x', {}).get('rho_at_l'))} | {f(c.get('packed_fit', {}).get('x', {}).get('rho_at_l'))} | "
                       f"{f(c.get('placed_fit', {}).get('z', {}).get('rho_at_l'))} | {f(c.get('packed_fit', {}).get('z', {}).get('rho_at_l'))} | "
                       f"{c.get('depth_ratio', float('nan')):.3f} |")
            pts.append((lc, stat(rec, "porosity"), stat(rec, "coordination_mean")))
        if pts:
            l, ph, cn = zip(*pts)
            axes[0].plot(l, ph, "o-", label=preset)
            axes[1].plot(l, cn, "o-", label=preset)
    for ax, label in zip(axes, ("bulk porosity", "mean coordination number")):
        ax.set_xlabel("L_c = l_cx / X"), ax.set_ylabel(label), ax.grid(alpha=0.3), ax.legend()
    save_figure(fig, "correlation_length.png", "against the correlation length", out)

    rec = cache.data.get(f"corr preset=rcp sigma=0.3 Lc=0.1 N={CORR_N} seed=1")
    if rec and "radius_correlation.csv" in rec:
        rows = [l.split(",") for l in rec["radius_correlation.csv"].strip().splitlines()[1:]]
        fig, ax = p.subplots(figsize=(7, 4))
        for col, label in ((5, "x, as placed"), (7, "z, as placed"), (1, "x, packed (rcp)"), (3, "z, packed (rcp)")):
            pts = [(float(r[0]), float(r[col])) for r in rows if len(r) > col]  # the placed curve may be shorter
            ax.plot(*zip(*pts), "o-" if "packed" in label else "--", ms=3, label=label)
        ax.axhline(math.exp(-1), color="k", lw=0.6)
        ax.set_xlabel("lag / mean diameter"), ax.set_ylabel("correlation of ln r"), ax.set_ylim(-0.1, 1.2)
        ax.grid(alpha=0.3), ax.legend()
        save_figure(fig, "radius_correlation.png", "correlation of ln r against lag", out)


def write_report(cache):
    FIGURES.mkdir(parents=True, exist_ok=True)
    intro = (DOCS / "validation_intro.md").read_text() if (DOCS / "validation_intro.md").exists() else ""
    out = ["# Validation against the paper", "",
           "Made by `/usr/bin/python3 bench/validation.py` from the runs cached in `bench/results/validation.json`",
           "(each record holds the exact `porepack pack` command and its stats.json). Porosity and coordination are",
           "measured in the bulk window (3 mean diameters from the floor and from the top, unless the table says",
           "otherwise), on overlap-free packings (every run's `max_overlap_relative` is below 1e-9 and its",
           "`stability_violations` is 0), with contact tolerance 1e-6 of the radii sum. Times are wall seconds on the",
           "2-core development machine, one core used, measured on 2026-12-15, a day when the machine was slow",
           "(docs/performance.md, the conditions); later revisions give byte-identical packings for these scenes.", "", intro]
    bad = [k for k, r in cache.data.items() if r["stats"]["max_overlap_relative"] > 1e-9 or r["stats"]["rearrangement"]["stability_violations"]]
    out.append(f"Runs checked: {len(cache.data)}; runs with an overlap above 1e-9 or a stability violation: {len(bad)}.\n")
    out.append("## Porosity against initial porosity and porosity index (Fig. 8)\n")
    out.append(f"N = {MAP_N} spheres, seed 1, the lowest of N_s sites taken (I = N_s).")
    report_map(cache, out)
    out.append(f"\n## Porosity against the porosity index at N_s = 20 (Fig. 8, and the presets)\n\nphi_0 = 0.5, N = {MAP_N}, seed 1.\n")
    report_index(cache, out)
    # [packing] target_porosity, which chooses I on pilots: from its own script and cache.
    out.append("\n" + "\n".join(target_porosity.section(pr.Cache(target_porosity.RESULTS))))
    out.append("\n## Porosity and coordination against the number of spheres, uniform spheres (Fig. 3)\n")
    report_size(cache, out)
    out.append("\n## Radial distribution function of uniform RCP (Fig. 4)\n")
    report_rdf(cache, out)
    out.append(f"\n## Porosity and coordination against sigma (Figs. 5, 6, 9, 10)\n\nN = {SIGMA_N} spheres, seed 1.\n")
    report_sigma(cache, out)
    out.append("\n## Coordination number by radius class, RCP (Fig. 7)\n")
    report_classes(cache, out)
    out.append("\n## Spatially correlated packings (Sec. IV.C)\n")
    report_corr(cache, out)
    # Issue 17's measurements, from their own script and cache.
    out.append("\n" + correlation_retention.section(pr.Cache(correlation_retention.RESULTS), correlation_retention.SEEDS))
    (DOCS / "validation.md").write_text("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", default="map,index,size,sigma,corr", help="experiments to run: map, index, size, sigma, corr")
    ap.add_argument("--rerun", action="store_true", help="measure cached runs again")
    ap.add_argument("--report-only", action="store_true", help="only write the report from the cache")
    args = ap.parse_args()
    cache = pr.Cache(RESULTS)
    if not args.report_only:
        runs = {"map": run_map, "index": run_index, "size": run_size, "sigma": run_sigma, "corr": run_corr}
        for name in args.only.split(","):
            runs[name](cache, args.rerun)
    write_report(cache)
    print(f"wrote {DOCS / 'validation.md'}")


if __name__ == "__main__":
    main()
