#!/usr/bin/python3
"""Speed-against-accuracy charts from a fluorosim_bench CSV (docs/benchmarks.md).

usage: /usr/bin/python3 bench/plot.py RESULTS.csv OUT_DIR
One PNG per scene of the `tradeoff` suite (the point-lookup model), with the `models` suite's
pixel-integrated engines beside it (each against the reference of its own model): relative L2 error against reference (log) versus
median CPU time (log), one marker per engine and parameter, the Pareto front (no other point
is both faster and more accurate) drawn as a step line. Exact results (error 0) sit at 1e-9.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FLOOR = 1e-9


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f)]


def pareto(points):
    """Points (t, e, ...) not dominated by any other (faster-or-equal and more-accurate-or-equal)."""
    front, best = [], float("inf")
    for p in sorted(points, key=lambda p: (p[0], p[1])):
        if p[1] < best:
            front.append(p)
            best = p[1]
    return front


def series_name(r):
    p = r["param"]
    if r["suite"] == "models":
        return f'{r["engine"]}/{r["backend"]} {p}'

    if p == "default":
        return f'{r["engine"]}/{r["backend"]}'
    if p.startswith("keep"):
        return f'{r["engine"]} PSF crop'
    if p.startswith("slab"):
        return "fourier-paper slab"
    if p.startswith("count"):
        return "fourier, fewer fluorophores"
    return f'{r["engine"]} {p.split(" ")[0]} PSF'


def main():
    rows, out = load(sys.argv[1]), sys.argv[2]
    machine = os.path.splitext(os.path.basename(sys.argv[1]))[0]
    device = rows[0]["device"] if rows else ""
    scenes = []
    for r in rows:
        if r["suite"] == "tradeoff" and r["scene"] not in scenes:
            scenes.append(r["scene"])
    written = []
    for scene in scenes:
        pts = []
        for r in rows:
            # The tradeoff sweep (point-lookup) and the pixel-integrated rows of the models suite (each against
            # the reference of its own model).
            pi = r["suite"] == "models" and r["param"] == "pixel-integrated"
            if not (r["suite"] == "tradeoff" or pi) or r["scene"] != scene or r["status"] != "ok":
                continue
            try:
                t, e = float(r["median_cpu_ms"]), float(r["rel_l2"])
            except ValueError:
                continue
            if t != t or e != e:
                continue
            pts.append((t, max(e, FLOOR), series_name(r), r["param"]))
        if not pts:
            continue
        fig, ax = plt.subplots(figsize=(8, 5.5))
        names = sorted({p[2] for p in pts})
        markers = "osD^v<>phX*P"
        for i, name in enumerate(names):
            s = [p for p in pts if p[2] == name]
            ax.scatter([p[0] for p in s], [p[1] for p in s], marker=markers[i % len(markers)], s=40, label=name)
            for p in s:
                if p[3] not in ("default", "pixel-integrated") and not p[3].startswith("count"):
                    ax.annotate(p[3].replace("keep ", ""), (p[0], p[1]), fontsize=6, xytext=(3, 3),
                                textcoords="offset points")
        front = pareto([p for p in pts if p[3] != "pixel-integrated"])  # of the point-lookup model
        xs, ys = [], []
        for p in front:
            if xs:
                xs.append(p[0])
                ys.append(ys[-1])
            xs.append(p[0])
            ys.append(p[1])
        ax.plot(xs, ys, "k--", lw=1, label="Pareto front (point-lookup)")
        ax.scatter([p[0] for p in front], [p[1] for p in front], facecolors="none", edgecolors="k", s=120)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("median CPU time per render (ms)")
        ax.set_ylabel("relative L2 error vs reference (exact = 1e-9)")
        ax.set_title(f"{scene}: speed against accuracy\n{device}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="best")
        fig.tight_layout()
        name = os.path.join(out, f"{machine}-{scene}.png")
        fig.savefig(name, dpi=110)
        plt.close(fig)
        written.append(name)
    for w in written:
        print(w)


if __name__ == "__main__":
    main()
