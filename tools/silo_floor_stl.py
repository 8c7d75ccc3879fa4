#!/usr/bin/python3
"""Writes the flat floor of a cylindrical silo with a circular orifice at its centre as a
binary STL file: an annulus in the plane z = 0 between the orifice's radius and the outer
radius, for [[walls]] type = "mesh" (examples/silo.toml).

    tools/silo_floor_stl.py [--orifice 0.012] [--outer 0.037] [--around 96] OUT.stl

`around` segments round the circle, two facets each. The inner vertices lie on the orifice's
circle, so the polygonal orifice is smaller than the circle by a share of its area of about
(pi / around)^2 / 3 (0.04 % for 96).
"""

import argparse
import math

from stl_write import write_binary_stl


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--orifice", type=float, default=0.012, help="orifice radius, m")
    ap.add_argument("--outer", type=float, default=0.037, help="outer radius, m")
    ap.add_argument("--around", type=int, default=96)
    a = ap.parse_args()
    if not 0 < a.orifice < a.outer:
        ap.error("need 0 < orifice < outer")
    ring = [(math.cos(2 * math.pi * k / a.around), math.sin(2 * math.pi * k / a.around))
            for k in range(a.around)]
    facets = []
    for k in range(a.around):
        (c0, s0), (c1, s1) = ring[k], ring[(k + 1) % a.around]
        i0, i1 = (a.orifice * c0, a.orifice * s0, 0.0), (a.orifice * c1, a.orifice * s1, 0.0)
        o0, o1 = (a.outer * c0, a.outer * s0, 0.0), (a.outer * c1, a.outer * s1, 0.0)
        facets.append((i0, o0, o1))
        facets.append((i0, o1, i1))
    header = f"silo floor, orifice r = {a.orifice} m, outer r = {a.outer} m"
    write_binary_stl(a.out, header, facets)
    print(f"{a.out}: {len(facets)} facets")


if __name__ == "__main__":
    main()
