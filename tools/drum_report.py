#!/usr/bin/python3
"""The rotating drum's radial segregation and dynamic angle of repose, from a run's VTK
snapshots (examples/rotating-drum.toml).

    tools/drum_report.py RUN_FOLDER [--axis x] [--start 0.5] [--omega 1.4] [--no-figure]

For each snapshot, in the drum's cross-section (the two axes other than --axis):
  - each size's mean distance from the bed's centroid (the core of its circulation) and from
    the drum's axis: the small beads gather in the core (radial segregation), the large ride
    round its outside;
  - the core index (r_large - r_small) / (r_large + r_small) about the centroid: 0 mixed,
    above 0 the small in the core;
  - the dynamic angle of repose: the free surface (each strip's highest bead top, strips of
    one large diameter across the bed, the fifth at each end left out) fitted by a line.
Writes RUN_FOLDER/drum.csv and drum.png and prints the means over the snapshots from one turn
after the drum starts (or the last third, for a shorter run).
"""

import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_snapshots import read, snapshots  # noqa: E402


def surface_angle(u, v, radius):
    """The free surface's slope in degrees, fitted to each strip's highest bead top."""
    width = 2.0 * radius.max()
    lo, hi = u.min(), u.max()
    span = hi - lo
    edges = np.arange(lo + 0.2 * span, hi - 0.2 * span + 1e-12, width)
    us, vs = [], []
    for a, b in zip(edges[:-1], edges[1:]):
        inside = (u >= a) & (u < b)
        if inside.any():
            k = np.argmax(v[inside] + radius[inside])
            us.append(u[inside][k])
            vs.append((v[inside] + radius[inside])[k])
    if len(us) < 3:
        return float("nan"), None
    slope, icept = np.polyfit(us, vs, 1)
    return math.degrees(math.atan(abs(slope))), (slope, icept)


def measure(x, radius, axis):
    cross = [a for a in range(3) if a != axis]
    u, v = x[:, cross[0]], x[:, cross[1]]
    volume = radius ** 3
    uc = np.sum(u * volume) / volume.sum()
    vc = np.sum(v * volume) / volume.sum()
    small = radius < 0.5 * (radius.min() + radius.max())
    large = ~small
    from_centre = np.hypot(u - uc, v - vc)
    from_axis = np.hypot(u, v)
    angle, line = surface_angle(u, v, radius)
    rs, rl = from_centre[small].mean(), from_centre[large].mean()
    return {
        "angle_deg": angle,
        "r_centroid_small": rs,
        "r_centroid_large": rl,
        "r_axis_small": from_axis[small].mean(),
        "r_axis_large": from_axis[large].mean(),
        "core_index": (rl - rs) / (rl + rs),
    }, (u, v, small, line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--axis", default="x", choices="xyz", help="the drum's axis")
    ap.add_argument("--start", type=float, default=0.5, help="when the drum starts, s")
    ap.add_argument("--omega", type=float, default=1.4, help="its angular velocity, rad/s")
    ap.add_argument("--no-figure", action="store_true")
    a = ap.parse_args()
    axis = "xyz".index(a.axis)
    period = 2.0 * math.pi / a.omega
    rows, last = [], None
    for t, path in snapshots(a.run):
        x, radius = read(path, "radius")
        m, last = measure(x, radius, axis)
        m["time"] = t
        m["turns"] = max(0.0, (t - a.start) / period)
        rows.append(m)
    if not rows:
        sys.exit(f"{a.run}: no snapshots in particles.pvd")
    keys = ["time", "turns", "angle_deg", "core_index", "r_centroid_small", "r_centroid_large",
            "r_axis_small", "r_axis_large"]
    with open(os.path.join(a.run, "drum.csv"), "w") as f:
        f.write(",".join(keys) + "\n")
        for r in rows:
            f.write(",".join("%.6g" % r[k] for k in keys) + "\n")
    end = rows[-1]["time"]
    first = a.start + period if end > a.start + 1.5 * period else end - (end - a.start) / 3.0
    late = [r for r in rows if r["time"] >= first]
    mean = {k: float(np.nanmean([r[k] for r in late])) for k in keys[2:]}
    print(f"{a.run}: {len(rows)} snapshots, {rows[-1]['turns']:.2f} turns; over the "
          f"{len(late)} from t = {first:.3g} s:")
    print(f"  dynamic angle of repose {mean['angle_deg']:.1f} deg")
    print(f"  distance from the bed's centroid: small {mean['r_centroid_small'] * 1e3:.2f} mm, "
          f"large {mean['r_centroid_large'] * 1e3:.2f} mm (core index "
          f"{mean['core_index']:.3f}; at the start {rows[0]['core_index']:.3f})")
    print(f"  distance from the axis: small {mean['r_axis_small'] * 1e3:.2f} mm, "
          f"large {mean['r_axis_large'] * 1e3:.2f} mm")
    if a.no_figure:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    u, v, small, line = last
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.6))
    left.scatter(u[~small] * 1e3, v[~small] * 1e3, s=14, c="tab:orange", label="3 mm")
    left.scatter(u[small] * 1e3, v[small] * 1e3, s=6, c="tab:blue", label="2 mm")
    if line is not None:
        uu = np.linspace(u.min(), u.max(), 2)
        left.plot(uu * 1e3, (line[0] * uu + line[1]) * 1e3, "k--",
                  label=f"surface, {rows[-1]['angle_deg']:.1f} deg")
    left.set_aspect("equal")
    left.set_xlabel("across (mm)")
    left.set_ylabel("up (mm)")
    left.set_title(f"t = {rows[-1]['time']:.1f} s, {rows[-1]['turns']:.1f} turns")
    left.legend(loc="upper left", fontsize=8)
    t = [r["time"] for r in rows]
    right.plot(t, [r["r_centroid_small"] * 1e3 for r in rows], label="2 mm, from the centroid")
    right.plot(t, [r["r_centroid_large"] * 1e3 for r in rows], label="3 mm, from the centroid")
    right.axvline(a.start, color="grey", lw=0.8, ls=":")
    right.set_xlabel("time (s)")
    right.set_ylabel("mean distance (mm)")
    right.set_title("radial segregation")
    right.legend(fontsize=8)
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(a.run, "drum." + ext), dpi=120)


if __name__ == "__main__":
    main()
