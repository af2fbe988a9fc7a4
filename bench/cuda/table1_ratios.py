#!/usr/bin/python3
"""Issue #6's Table 1 targets from a bench_cuda table (bench/results/nvidia-*_bench_cuda.txt):
per row, our best engine against the paper's best (>= 300x), and each of our engines against the
paper's same algorithm (>= 100x: gather-gather, splat-billboarding, fourier and fourier-paper against
the paper's Fourier). Times: bench_cuda's "resident" median (ms). Paper values: bench/fluorosim_bench.cpp.
usage: table1_ratios.py RESULTS.txt"""
import math
import sys

NAN = math.nan
PAPER = {  # (scene, n): (billboard, gather, fourier) ms
    ("64^2 1 sphere", 50000): (242.1, 112.0, 125.7), ("64^2 1 sphere", 100000): (483.5, 217.5, 133.2),
    ("64^2 1 sphere", 200000): (964.8, 429.5, 146.7), ("64^2 1 sphere", 400000): (1932.0, 852.9, 174.3),
    ("64^2 1 sphere", 800000): (3857.8, 1711.5, 231.4), ("512^2 1 sphere", 50000): (1307.3, 499.5, 1398.9),
    ("512^2 1 sphere", 100000): (2613.6, 993.4, 1404.4), ("512^2 1 sphere", 200000): (5226.0, 1982.0, 1428.2),
    ("512^2 1 sphere", 400000): (10452.6, 3976.6, 1445.6), ("512^2 1 sphere", 800000): (NAN, 7949.0, 1503.7),
    ("512^2 3 spheres", 50000): (1307.2, 505.3, 4092.2), ("512^2 3 spheres", 100000): (2617.1, 1000.1, 4131.7),
    ("512^2 3 spheres", 200000): (5230.6, 1985.6, 4170.4), ("512^2 3 spheres", 400000): (10458.8, 3961.5, 4182.5),
    ("512^2 3 spheres", 800000): (NAN, 7894.6, 4299.7),
}
SAME = {"gather": 1, "splat": 0, "fourier": 2, "fourier-paper": 2}

rows = {}
for line in open(sys.argv[1]):
    f = line.split()
    # summary table: scene (3 words) n engine resident gpu full relL2 pairs/s
    if len(f) == 10 and f[0] in ("64^2", "512^2") and f[3].isdigit():
        rows.setdefault((" ".join(f[0:3]), int(f[3])), {})[f[4]] = float(f[5])
worst_best, worst_same, ok = math.inf, math.inf, True
print(f"{'scene':16} {'n':>7} {'paper best':>10} {'our best':>18} {'x':>7}   per engine vs the paper's same algorithm")
for key, (bb, ga, fo) in PAPER.items():
    ours = {e: t for e, t in rows.get(key, {}).items() if e in SAME}
    if not ours:
        continue
    paper_best = min(v for v in (bb, ga, fo) if not math.isnan(v))
    best_e = min(ours, key=ours.get)
    r_best = paper_best / ours[best_e]
    same = []
    for e, t in ours.items():
        p = (bb, ga, fo)[SAME[e]]
        if not math.isnan(p):
            same.append((e, p / t))
            worst_same = min(worst_same, p / t)
            ok &= p / t >= 100
    worst_best = min(worst_best, r_best)
    ok &= r_best >= 300
    print(f"{key[0]:16} {key[1]:7} {paper_best:10.1f} {best_e:>13} {ours[best_e]:.3f} {r_best:7.0f}   " +
          ", ".join(f"{e} {x:.0f}x" for e, x in same))
print(f"\nworst: best-vs-best {worst_best:.0f}x (target 300x), same algorithm {worst_same:.0f}x (target 100x): "
      f"{'all targets met' if ok else 'TARGET MISSED'}")
