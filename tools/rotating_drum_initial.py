#!/usr/bin/python3
"""Writes the rotating drum's initial state (examples/rotating-drum.toml) as a LAMMPS dump.

The beads are placed at random all over the drum's cross-section (y, z) and along its
periodic axis x, each where it overlaps no other (random sequential addition, the large ones
first), so the mixture starts well mixed. They fall and settle before the drum turns.

    tools/rotating_drum_initial.py [--radius 0.025] [--length 0.012] [--fill 0.4]
        [--small 0.002] [--large 0.003] [--small-fraction 0.5] [--seed 1] OUT.dump

The counts follow from the fill: the settled bed (packing 0.6) takes `fill` of the drum's
volume, split by volume between the sizes.
"""

import argparse
import math
import random
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--radius", type=float, default=0.025, help="drum radius, m")
    ap.add_argument("--length", type=float, default=0.012, help="periodic length along x, m")
    ap.add_argument("--fill", type=float, default=0.4, help="bed volume / drum volume")
    ap.add_argument("--small", type=float, default=0.002, help="small diameter, m")
    ap.add_argument("--large", type=float, default=0.003, help="large diameter, m")
    ap.add_argument("--small-fraction", type=float, default=0.5,
                    help="small beads' share of the solid volume")
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()

    solids = 0.6 * a.fill * math.pi * a.radius ** 2 * a.length
    bead = lambda d: math.pi / 6.0 * d ** 3
    n_small = round(a.small_fraction * solids / bead(a.small))
    n_large = round((1.0 - a.small_fraction) * solids / bead(a.large))
    rng = random.Random(a.seed)
    diameters = [a.large] * n_large + [a.small] * n_small
    cell = a.large
    grid = {}
    placed = []

    nx = max(1, int(a.length / cell))  # cells along x of length / nx >= cell, wrapping

    def cell_of(x, y, z):
        return (int(x / (a.length / nx)) % nx, int(math.floor(y / cell)),
                int(math.floor(z / cell)))

    for d in diameters:
        for _ in range(20000):
            rho = (a.radius - 0.5 * d) * math.sqrt(rng.random())
            phi = 2.0 * math.pi * rng.random()
            x, y, z = a.length * rng.random(), rho * math.cos(phi), rho * math.sin(phi)
            cx, cy, cz = cell_of(x, y, z)
            clear = True
            for i in range(cx - 1, cx + 2):
                for j in range(cy - 1, cy + 2):
                    for k in range(cz - 1, cz + 2):
                        for (px, py, pz, pd) in grid.get((i % nx, j, k), []):
                            ddx = abs(px - x)
                            ddx = min(ddx, a.length - ddx)
                            if ddx ** 2 + (py - y) ** 2 + (pz - z) ** 2 < (0.5 * (d + pd)) ** 2:
                                clear = False
                                break
                        if not clear:
                            break
                    if not clear:
                        break
                if not clear:
                    break
            if clear:
                grid.setdefault((cx % nx, cy, cz), []).append((x, y, z, d))
                placed.append((x, y, z, d))
                break
        else:
            sys.exit(f"no room for bead {len(placed) + 1} of {len(diameters)}: lower the fill")
    total = len(placed)
    with open(a.out, "w") as f:
        f.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%d\n" % total)
        f.write("ITEM: BOX BOUNDS pp ff ff\n")
        f.write("0 %.9g\n%.9g %.9g\n%.9g %.9g\n" % (a.length, -a.radius, a.radius, -a.radius,
                                                    a.radius))
        f.write("ITEM: ATOMS id type x y z radius\n")
        for n_id, (x, y, z, d) in enumerate(placed, start=1):
            f.write("%d %d %.9g %.9g %.9g %.9g\n" % (n_id, 1 if d == a.small else 2, x, y, z,
                                                     0.5 * d))
    print(f"{a.out}: {n_small} beads of {a.small * 1e3:g} mm, {n_large} of {a.large * 1e3:g} mm")


if __name__ == "__main__":
    main()
