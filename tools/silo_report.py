#!/usr/bin/python3
"""A silo's discharge rate against Beverloo's law, from a run's folder (examples/silo.toml).

    tools/silo_report.py RUN_FOLDER [--orifice 0.024] [--bulk-from SILO_FOLDER] [--json]
                         [--no-figure]

Beverloo, Leniger & van de Velde (1961): W = C rho_b sqrt(g) (D - k d)^2.5 for an orifice of
diameter D and beads of diameter d, with C 0.55 to 0.65 and k 1.3 to 1.6 (Nedderman's review,
"Statics and kinematics of granular materials", 1992, gives the same ranges). Here:
  - W: the outlet's steady rate from summary.json (the slope of the cumulative mass between
    20 % and 80 % of what came out);
  - rho_b: the bed's bulk density as the gate opens (the case's `remove_at` of the wall named
    "gate"), as an experimenter weighs a filled container: the beads' mass over the volume of
    the silo up to the bed's free surface (its mean height: the highest bead top in each cell
    of two diameters across the section, the cells within a diameter of the wall left out).
    The packing fraction of the bed's core (the beads centred two diameters in from the wall
    and the floor and below the surface) is printed beside it: the wall and the surface loosen
    the bed as a whole by some 8 %;
  - d: the beads' diameter, from the snapshot.
A hopper's bed, in its cone, is no container to weigh: --bulk-from takes the bulk density
from a flat-bottomed silo's run of the same beads (examples/silo.toml), and the report gives
the hopper's rate against the silo's too. Prints the band and the C that the measured rate
gives for k = 1.5; with --json one line of
JSON for the test suite. Draws RUN_FOLDER/silo.png (cumulative mass out against time, with
the fitted line and the band) when matplotlib is there.
"""

import argparse
import csv
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtk_snapshots import read, snapshots  # noqa: E402

G = 9.81


def snapshot_at(folder, time):
    """The last snapshot at or before `time` (s)."""
    best = None
    for t, path in snapshots(folder):
        if t <= time + 1e-9:
            best = (t, path)
    if best is None:
        sys.exit(f"{folder}: no snapshot at or before t = {time} s")
    return (best[0], *read(best[1], "radius"))


def bulk(folder):
    """The bed of a flat-bottomed silo's run as its gate opens: (time, the free surface's mean
    height, its packing fraction, its core's, the beads' diameter)."""
    with open(os.path.join(folder, "summary.json")) as f:
        case = json.load(f)["case"]
    walls = case.get("walls", [])
    silo = next((w for w in walls if w.get("type") == "cylinder"), None)
    if silo is None:
        sys.exit(f"{folder}: no cylinder wall: the bulk density is weighed in a flat-bottomed "
                 "silo (give --bulk-from a silo's run)")
    gate = next((w for w in walls if w.get("name") == "gate"), {})
    t0, x, radius = snapshot_at(folder, float(gate.get("remove_at", 0.0)))
    d = 2.0 * float(np.median(radius))
    R = float(silo["radius"])
    # The free surface: the highest bead top in each cell of 2 d across, clear of the wall.
    tops = []
    cell = 2 * d
    for i in np.arange(-R, R, cell):
        for j in np.arange(-R, R, cell):
            if math.hypot(i + cell / 2, j + cell / 2) > R - d:
                continue
            m = (x[:, 0] >= i) & (x[:, 0] < i + cell) & (x[:, 1] >= j) & (x[:, 1] < j + cell)
            if m.any():
                tops.append(float((x[m, 2] + radius[m]).max()))
    H = float(np.mean(tops))
    volumes = 4.0 / 3.0 * math.pi * radius**3
    phi = float(np.sum(volumes)) / (math.pi * R**2 * H)
    # The core: clear of the wall, the floor and the surface.
    rr = np.hypot(x[:, 0], x[:, 1])
    r_in, z_lo, z_hi = R - 2 * d, 2 * d, H - 2 * d
    inside = (rr < r_in) & (x[:, 2] > z_lo) & (x[:, 2] < z_hi)
    phi_core = float(np.sum(volumes[inside])) / (math.pi * r_in**2 * (z_hi - z_lo))
    return t0, H, phi, phi_core, d


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--orifice", type=float, default=0.024, help="orifice diameter D, m")
    ap.add_argument("--bulk-from", help="a silo's run folder to take the bulk density from")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--no-figure", action="store_true")
    a = ap.parse_args()
    with open(os.path.join(a.folder, "summary.json")) as f:
        summary = json.load(f)
    density = float(summary["case"]["materials"][0]["density"])
    outlet = summary["outlets"][0]

    t0, H, phi, phi_core, d = bulk(a.bulk_from or a.folder)
    rho_b = phi * density
    if a.bulk_from:
        with open(os.path.join(a.bulk_from, "summary.json")) as f:
            silo_rate = float(json.load(f)["outlets"][0]["steady_rate"])

    D = a.orifice
    W = float(outlet["steady_rate"])
    unit = rho_b * math.sqrt(G)
    low = 0.55 * unit * (D - 1.6 * d) ** 2.5
    high = 0.65 * unit * (D - 1.3 * d) ** 2.5
    C = W / (unit * (D - 1.5 * d) ** 2.5)
    out = {"rate": W, "beverloo_low": low, "beverloo_high": high, "C_at_k_1.5": C,
           "packing_fraction": phi, "core_packing_fraction": phi_core, "bulk_density": rho_b,
           "bed_height": H, "d": d, "D": D,
           "snapshot_time": t0, "beads_out": outlet["count"], "mass_out": outlet["mass"]}
    if a.bulk_from:
        out["silo_rate"] = silo_rate
    if a.json:
        print(json.dumps(out))
    else:
        whose = f"the silo's ({a.bulk_from}) " if a.bulk_from else ""
        print(f"{whose}bed at t = {t0:.3g} s: {1e3 * H:.1f} mm deep, packing fraction {phi:.3f} "
              f"(its core {phi_core:.3f}), bulk density {rho_b:.0f} kg/m^3")
        print(f"D = {1e3 * D:.1f} mm = {D / d:.2f} d, d = {1e3 * d:.2f} mm")
        print(f"steady rate W = {W:.4g} kg/s ({outlet['count']} beads, {outlet['mass']:.4g} kg out)")
        print(f"Beverloo band (C 0.55-0.65, k 1.3-1.6): {low:.4g} to {high:.4g} kg/s: "
              f"{'inside' if low <= W <= high else 'OUTSIDE'}")
        print(f"C for k = 1.5: {C:.3f}")
        if a.bulk_from:
            print(f"against the silo's rate {silo_rate:.4g} kg/s: {W / silo_rate:.3f}")
    if a.no_figure:
        return
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no silo.png", file=sys.stderr)
        return
    with open(os.path.join(a.folder, outlet["file"])) as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["time"]) for r in rows])
    m = np.cumsum([float(r["mass"]) for r in rows])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(t, 1e3 * m, "k.", ms=2, label="outlet: cumulative mass")
    mid = (m > 0.2 * m[-1]) & (m < 0.8 * m[-1])
    if mid.any():
        tm = t[mid].mean()
        mm = m[mid].mean()
        span = np.array([t[0], t[-1]])
        ax.plot(span, 1e3 * (mm + W * (span - tm)), "C0-", label=f"steady rate {W * 1e3:.1f} g/s")
        ax.fill_between(span, 1e3 * (mm + low * (span - tm)), 1e3 * (mm + high * (span - tm)),
                        color="C1", alpha=0.3, label="Beverloo band")
    ax.set_xlabel("time / s")
    ax.set_ylabel("mass out / g")
    ax.set_title(f"silo: D = {D / d:.1f} d, C = {C:.2f} at k = 1.5")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.folder, "silo.png"), dpi=120)
    print(f"{os.path.join(a.folder, 'silo.png')}")


if __name__ == "__main__":
    main()
