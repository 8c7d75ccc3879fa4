#!/usr/bin/python3
"""The Brazil-nut rise of a vibrated bed (examples/vibrated-bed.toml), from a run's VTK
snapshots.

    tools/brazil_nut_report.py RUN_FOLDER [--floor floor] [--no-figure] [--json]

At each snapshot (examples/vibrated-bed.toml writes one a cycle, each at the same phase),
heights are taken above the shaken floor (the wall named --floor, whose oscillate motion the
run's summary.json holds):
  - the intruder's (the largest bead's) centre and top;
  - the bed's surface: the top of a uniform column of the small beads' mean height and spread,
    mean + sqrt(3) sd (a column from 0 to H has mean H / 2 and sd H / sqrt(12));
  - the intruder's depth, the surface less its top (in small-bead diameters in the CSV).
The intruder has risen when its top reaches the surface; its rise speed is the fall of its
depth (a least-squares slope) while between 80 % and 20 % of its depth when the shaking
started: the steady climb Knight, Jaeger and Nagel (1993) saw ride the convection roll. Once
risen it should stay: the share of the later snapshots with it within one small diameter of
the surface.
Writes RUN_FOLDER/brazil-nut.csv and brazil-nut.png and prints the figures.
"""

import argparse
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_snapshots import read, snapshots  # noqa: E402


def floor_height(motion, t):
    """The floor's displacement along its oscillation at time t (PHYSICS.md's oscillate)."""
    t = min(max(t, motion.get("start", 0.0)), motion.get("stop", math.inf))
    phase = 2.0 * math.pi * motion["frequency"] * (t - motion.get("start", 0.0))
    return motion["amplitude"] * math.sin(phase) * motion["direction"][2]


def rows(folder, motion):
    for t, path in snapshots(folder):
        x, radius, ids = read(path, "radius", "id")
        big = int(np.argmax(radius))
        small = np.arange(len(radius)) != big
        z0 = floor_height(motion, t)
        z = x[small, 2] - z0
        surface = z.mean() + math.sqrt(3.0) * z.std()
        centre = x[big, 2] - z0
        d = 2.0 * radius[small].mean()
        yield {"time": t, "intruder": centre, "top": centre + radius[big], "surface": surface,
               "depth_d": (surface - centre - radius[big]) / d, "small_d": d,
               "radius": float(radius[big]), "id": int(ids[big])}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run")
    ap.add_argument("--floor", default="floor", help="the shaken floor wall's name")
    ap.add_argument("--no-figure", action="store_true")
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args()
    with open(os.path.join(a.run, "summary.json")) as f:
        case = json.load(f)["case"]
    walls = [w for w in case["walls"] if w.get("name") == a.floor and "motion" in w]
    if not walls:
        sys.exit(f"{a.run}: no wall named '{a.floor}' with a motion in the run's case")
    motion = walls[0]["motion"]
    data = list(rows(a.run, motion))
    start = motion.get("start", 0.0)
    shaken = [r for r in data if r["time"] >= start]
    if len(shaken) < 3:
        sys.exit(f"{a.run}: fewer than 3 snapshots after the shaking starts at {start} s")
    cycles = lambda t: (t - start) * motion["frequency"]
    first = shaken[0]
    depth = lambda r: r["surface"] - r["top"]
    k = next((i for i, r in enumerate(shaken) if depth(r) <= 0.0), None)
    climb = shaken if k is None else shaken[:k + 1]
    mid = [r for r in climb if 0.2 * depth(first) <= depth(r) <= 0.8 * depth(first)]
    speed = (-float(np.polyfit([r["time"] for r in mid], [depth(r) for r in mid], 1)[0])
             if len(mid) >= 3 else float("nan"))
    small_d = first["small_d"]
    after = shaken[k + 1:] if k is not None else []
    stays = (sum(1 for r in after if depth(r) <= small_d) / len(after)) if after else None
    gamma = motion["amplitude"] * (2.0 * math.pi * motion["frequency"]) ** 2 / 9.81
    out = {
        "gamma": gamma,
        "cycles": cycles(shaken[-1]["time"]),
        "start_depth_d": first["depth_d"],
        "end_depth_d": shaken[-1]["depth_d"],
        "risen_at_s": shaken[k]["time"] if k is not None else None,
        "risen_after_cycles": cycles(shaken[k]["time"]) if k is not None else None,
        "rise_speed_m_per_s": speed,
        "rise_per_cycle_m": speed / motion["frequency"],
        "stays_on_top": stays,
        "intruder_diameter_m": 2.0 * first["radius"],
        "small_diameter_m": small_d,
    }
    with open(os.path.join(a.run, "brazil-nut.csv"), "w") as f:
        f.write("time,cycles,intruder_z,intruder_top,surface,depth_d\n")
        for r in data:
            f.write(f"{r['time']:.6g},{cycles(r['time']):.4g},{r['intruder']:.6g},"
                    f"{r['top']:.6g},{r['surface']:.6g},{r['depth_d']:.4g}\n")
    if a.json:
        print(json.dumps(out))
    else:
        print(f"Gamma = {gamma:.2f}: the intruder starts {first['depth_d']:.1f} small diameters "
              f"below the surface and ends {shaken[-1]['depth_d']:.1f} below it")
        if k is not None:
            print(f"it reaches the surface at t = {out['risen_at_s']:.2f} s, after "
                  f"{out['risen_after_cycles']:.0f} cycles, and stays within a small diameter "
                  f"of it in {100 * stays:.0f} % of the {len(after)} snapshots after")
        print(f"rise speed {1e3 * speed:.3f} mm/s ({1e3 * out['rise_per_cycle_m']:.4f} mm a "
              "cycle) over the middle of its climb")
    if not a.no_figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        c = [cycles(r["time"]) for r in data]
        ax.plot(c, [1e3 * r["surface"] for r in data], label="bed surface")
        ax.plot(c, [1e3 * r["top"] for r in data], label="intruder top")
        ax.plot(c, [1e3 * r["intruder"] for r in data], "--", label="intruder centre")
        ax.axvline(0.0, color="grey", lw=0.8)
        ax.set_xlabel("cycles of shaking")
        ax.set_ylabel("height above the floor (mm)")
        ax.set_title(f"Brazil-nut rise, Gamma = {gamma:.1f}")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(a.run, "brazil-nut.png"), dpi=120)


if __name__ == "__main__":
    main()
