#!/usr/bin/python3
"""A poured heap's segregation along its length and its angle of repose, from a run's last VTK
snapshot (examples/heap.toml).

    tools/heap_report.py RUN_FOLDER [--length 0.1] [--bins 5] [--json] [--no-figure]

The heap is the beads at rest (below 5 cm/s) over the floor, x from 0 to `length`. Along x, in
`bins` equal stretches, the small beads' share of the solid volume phi (the smallest species
by radius); a heap poured from one point holds its small beads near the pouring point and its
large ones at the toe (Williams 1968; Makse et al. 1997), so phi falls along x. The angle of
repose: the heap's surface (each 3 mm strip's highest bead top, the first and last fifth of
the heap left out) fitted by a line. Writes RUN_FOLDER/heap.csv and heap.png.
"""

import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_snapshots import read, snapshots  # noqa: E402


def last_snapshot(folder):
    sets = list(snapshots(folder))
    if not sets:
        sys.exit(f"{folder}: no snapshots (the case needs [output.vtk])")
    t, path = sets[-1]
    return (t, *read(path, "radius", "velocity"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--length", type=float, default=0.1, help="the floor's length, m")
    ap.add_argument("--bins", type=int, default=5)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--no-figure", action="store_true")
    a = ap.parse_args()
    t, x, radius, v = last_snapshot(a.folder)
    rest = (np.linalg.norm(v, axis=1) < 0.05) & (x[:, 0] > 0) & (x[:, 0] < a.length) & (x[:, 2] > 0)
    x, radius = x[rest], radius[rest]
    small = radius < 0.5 * (radius.min() + radius.max())
    vol = 4.0 / 3.0 * math.pi * radius**3
    edges = np.linspace(0.0, a.length, a.bins + 1)
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (x[:, 0] >= lo) & (x[:, 0] < hi)
        all_v = vol[m].sum()
        rows.append({"x": 0.5 * (lo + hi), "count": int(m.sum()),
                     "phi": float(vol[m & small].sum() / all_v) if all_v > 0 else float("nan")})
    phi_all = float(vol[small].sum() / vol.sum())
    # The surface: each strip's highest top, over the heap's middle three fifths.
    strip = 0.003
    xs, zs = [], []
    top = x[:, 2] + radius
    for lo in np.arange(0.0, a.length, strip):
        m = (x[:, 0] >= lo) & (x[:, 0] < lo + strip)
        if m.any():
            xs.append(lo + 0.5 * strip)
            zs.append(float(top[m].max()))
    xs, zs = np.array(xs), np.array(zs)
    keep = (xs > 0.2 * a.length) & (xs < 0.8 * a.length)
    slope = np.polyfit(xs[keep], zs[keep], 1)[0] if keep.sum() >= 3 else float("nan")
    angle = math.degrees(math.atan(-slope))
    with open(os.path.join(a.folder, "heap.csv"), "w") as f:
        f.write("x,count,phi\n")
        for r in rows:
            f.write(f"{r['x']:.6g},{r['count']},{r['phi']:.6g}\n")
    out = {"time": t, "beads": int(rest.sum()), "phi": phi_all, "angle_deg": angle,
           "bins": rows}
    if a.json:
        print(json.dumps(out))
    else:
        print(f"t = {t:.3g} s: {out['beads']} beads at rest in the heap, phi = {phi_all:.3f}, "
              f"angle of repose {angle:.1f} degrees")
        for r in rows:
            print(f"  x = {1e3 * r['x']:5.1f} mm: phi = {r['phi']:.3f} ({r['count']} beads)")
    if a.no_figure:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no heap.png", file=sys.stderr)
        return
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
    ax1.scatter(1e3 * x[:, 0], 1e3 * x[:, 2], s=(radius / radius.max()) ** 2 * 6,
                c=np.where(small, "C1", "C0"))
    ax1.set_ylabel("z / mm")
    ax1.set_aspect("equal")
    ax1.set_title(f"heap at t = {t:.2g} s: small (orange) and large (blue), {angle:.1f} deg")
    ax2.plot([1e3 * r["x"] for r in rows], [r["phi"] for r in rows], "o-")
    ax2.axhline(phi_all, color="k", lw=0.8, ls="--", label="the whole heap")
    ax2.set_xlabel("x / mm (from the pouring wall)")
    ax2.set_ylabel("phi (small beads' share)")
    ax2.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.folder, "heap.png"), dpi=120)
    print(os.path.join(a.folder, "heap.png"))


if __name__ == "__main__":
    main()
