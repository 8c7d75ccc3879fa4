#!/usr/bin/python3
"""Writes a conical hopper as a binary STL file, as CAD would give it: a cone from a circular
orifice in the plane z = 0 widening upwards at a half-angle from the vertical, and a vertical
cylinder on top of it (examples/hopper.toml).

    tools/hopper_stl.py [--orifice 0.012] [--radius 0.035] [--half-angle 60] [--height 0.22]
                        [--around 96] [--band 0.01] OUT.stl

`orifice` and `radius` are radii (m), `half-angle` the cone's wall from the vertical in
degrees, `height` the top of the cylinder; `around` segments round, the cylinder in bands of
`band` m, two facets per segment and band. The vertices lie on the circles.
"""

import argparse
import math

from stl_write import write_binary_stl


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--orifice", type=float, default=0.012)
    ap.add_argument("--radius", type=float, default=0.035)
    ap.add_argument("--half-angle", type=float, default=60.0)
    ap.add_argument("--height", type=float, default=0.22)
    ap.add_argument("--around", type=int, default=96)
    ap.add_argument("--band", type=float, default=0.01)
    a = ap.parse_args()
    if not (0 < a.orifice < a.radius and 0 < a.half_angle < 90):
        ap.error("need 0 < orifice < radius and a half-angle in (0, 90) degrees")
    cone_top = (a.radius - a.orifice) / math.tan(math.radians(a.half_angle))
    if a.height <= cone_top:
        ap.error(f"the cone alone reaches z = {cone_top:.4g} m: raise --height")
    # Rings (radius, z) from the orifice up: the cone's two, then the cylinder's.
    bands = max(1, round((a.height - cone_top) / a.band))
    rings = [(a.orifice, 0.0), (a.radius, cone_top)]
    rings += [(a.radius, cone_top + (a.height - cone_top) * (k + 1) / bands) for k in range(bands)]
    angles = [2 * math.pi * k / a.around for k in range(a.around)]
    facets = []
    for (r0, z0), (r1, z1) in zip(rings[:-1], rings[1:]):
        for k in range(a.around):
            c0, s0 = math.cos(angles[k]), math.sin(angles[k])
            c1, s1 = math.cos(angles[(k + 1) % a.around]), math.sin(angles[(k + 1) % a.around])
            p00, p01 = (r0 * c0, r0 * s0, z0), (r0 * c1, r0 * s1, z0)
            p10, p11 = (r1 * c0, r1 * s0, z1), (r1 * c1, r1 * s1, z1)
            facets.append((p00, p01, p11))
            facets.append((p00, p11, p10))
    header = (f"conical hopper, orifice r = {a.orifice} m, half-angle {a.half_angle} deg, "
              f"r = {a.radius} m")
    write_binary_stl(a.out, header, facets)
    print(f"{a.out}: {len(facets)} facets, the cone up to z = {cone_top:.4g} m")


if __name__ == "__main__":
    main()
