#!/usr/bin/python3
"""Writes a half pipe as a binary STL file in the chute frame (x = s along the chute from its
closed upper end, y = t across, z = n up, the floor's lowest line on z = 0): for
[chute] mesh = { file = ... } (examples/paper-chute-stl.toml).

    tools/half_pipe_stl.py [--radius 0.075] [--length 1.3] [--around 32] [--along 52] OUT.stl

`around` strips over the half circle (even, so that a vertex line runs along the floor) and
`along` rings of them down the chute, two facets a quad: 2 x around x along facets (the
defaults give the 3,328 of the mesh LIGGGHTS ran the paper's chute on). The vertices lie on
the circle, so the facets are inside it by at most R (1 - cos(pi / (2 around))).
"""

import argparse
import math

from stl_write import write_binary_stl


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--radius", type=float, default=0.075)
    ap.add_argument("--length", type=float, default=1.3)
    ap.add_argument("--around", type=int, default=32)
    ap.add_argument("--along", type=int, default=52)
    a = ap.parse_args()
    if a.around % 2:
        ap.error("--around must be even (a vertex line along the floor)")
    r = a.radius
    ring = [(r * math.sin(phi), r - r * math.cos(phi))
            for phi in (math.pi * (k / a.around - 0.5) for k in range(a.around + 1))]
    facets = []
    for i in range(a.along):
        x0, x1 = a.length * i / a.along, a.length * (i + 1) / a.along
        for k in range(a.around):
            (y0, z0), (y1, z1) = ring[k], ring[k + 1]
            p00, p01 = (x0, y0, z0), (x0, y1, z1)
            p10, p11 = (x1, y0, z0), (x1, y1, z1)
            facets.append((p00, p10, p11))
            facets.append((p00, p11, p01))
    header = f"half pipe R = {r} m, L = {a.length} m, {len(facets)} facets"
    write_binary_stl(a.out, header, facets)
    print(f"{a.out}: {len(facets)} facets")


if __name__ == "__main__":
    main()
