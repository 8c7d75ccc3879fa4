#!/usr/bin/python3
"""Print the bounces of one particle of a trajectory.csv: the apex height of each flight and
the restitution it implies, e_k = sqrt(h_{k+1} / h_k) for a vertical bounce on a plane at z = 0
(heights of the sphere's lowest point). Used by `make demo`."""

import argparse
import csv
import math
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("trajectory")
    ap.add_argument("--particle", type=int, default=0)
    ap.add_argument("--radius", type=float, default=None,
                    help="particle radius in m (default: the lowest height seen, resting state)")
    ap.add_argument("--restitution", type=float, default=None, help="input e, for comparison")
    ap.add_argument("--g", type=float, default=9.81)
    args = ap.parse_args()

    rows = []
    with open(args.trajectory, newline="") as f:
        for r in csv.DictReader(f):
            if int(r["id"]) == args.particle:
                rows.append((float(r["time"]), float(r["z"]), float(r["vz"])))
    if len(rows) < 3:
        sys.exit(f"particle {args.particle}: not enough samples in {args.trajectory}")

    radius = args.radius if args.radius is not None else min(z for _, z, _ in rows)
    apexes = [(rows[0][0], rows[0][1] - radius)]
    for (t0, z0, v0), (t1, z1, v1) in zip(rows, rows[1:]):
        if v0 > 0.0 >= v1:  # the top of a flight: add the rise left over from the sample
            apexes.append((t0, z0 + v0 * v0 / (2.0 * args.g) - radius))
    print(f"particle {args.particle}: apex heights of its bounces (lowest point above the plane)")
    print(f"{'bounce':>6} {'time/s':>8} {'height/mm':>10} {'e = sqrt(h_k+1/h_k)':>21}")
    for k, (t, h) in enumerate(apexes):
        e = ""
        if k > 0 and apexes[k - 1][1] > 0.0 and h > 0.0:
            e = f"{math.sqrt(h / apexes[k - 1][1]):.4f}"
        print(f"{k:>6} {t:>8.4f} {1e3 * h:>10.4f} {e:>21}")
        if h < 1e-6:
            break
    if args.restitution is not None:
        print(f"input restitution e = {args.restitution}")


if __name__ == "__main__":
    main()
