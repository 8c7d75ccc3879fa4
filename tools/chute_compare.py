#!/usr/bin/python3
"""Compares chute runs: their settled fill fraction, when 10, 50 and 90 % of the exited mass
had left (t10, t50, t90, from the release), the mass-weighted mean exit speed, S, and the wall
time, each run against the first.

    tools/chute_compare.py RUN_FOLDER RUN_FOLDER... [--json]

Prints a Markdown table (or, with --json, the figures as JSON).
"""

import csv
import json
import os
import sys


def figures(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    rows = []
    with open(os.path.join(folder, "exit.csv"), newline="") as f:
        for r in csv.DictReader(f):
            rows.append((float(r["time"]), float(r["mass"]), float(r["vs"]), float(r["vt"]),
                         float(r["vn"])))
    rows.sort()
    total = sum(m for _, m, *_ in rows)
    out = {"fill": s["fill"]["achieved_fraction"], "exited_mass": total,
           "S": s.get("segregation_intensity") if s.get("segregation_intensity") is not None
           else float("nan"), "wall_time": s["wall_time"],
           "particle_steps_per_second": s["particle_steps_per_second"]}
    for q in (10, 50, 90):
        done, want = 0.0, q / 100.0 * total
        for t, m, *_ in rows:
            done += m
            if done >= want:
                out[f"t{q}"] = t
                break
    out["exit_speed"] = sum(m * (vs * vs + vt * vt + vn * vn) ** 0.5
                            for _, m, vs, vt, vn in rows) / total
    return out


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    if not args:
        sys.exit(__doc__)
    runs = [(a, figures(a)) for a in args]
    if "--json" in sys.argv:
        print(json.dumps(dict(runs), indent=1))
        return
    keys = ["fill", "t10", "t50", "t90", "exit_speed", "S", "wall_time"]
    print("| run | " + " | ".join(keys) + " |")
    print("|" + " --- |" * (len(keys) + 1))
    base = runs[0][1]
    for name, f in runs:
        cells = []
        for k in keys:
            v = f[k]
            rel = "" if f is base or not base[k] else f" ({100.0 * (v / base[k] - 1.0):+.1f} %)"
            cells.append(f"{v:.4g}{rel}")
        print(f"| {os.path.basename(name.rstrip('/'))} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
