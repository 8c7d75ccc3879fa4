#!/usr/bin/python3
"""Dense flow on a periodic rough incline against the literature (issue 21, item 6).

bagnold: tests/data/incline-bagnold.toml, monodisperse beads 20 diameters deep at 24 degrees
(Silbert et al. 2001). Its depth profile (fields_depth.csv, averaged over the second second)
must follow Bagnold's u(n) = A [h^1.5 - (h - n)^1.5], h the surface (the height where the
packing falls to half its largest value): a least-squares fit of A over the bed, R^2 >= 0.99;
and the packing in the bulk (from 0.2 h to 0.8 h) must be constant within +-0.01 of its mean.

sieving: tests/data/tiny-periodic.toml, the paper's 2 mm / 3 mm mixture 20 mm deep at 24
degrees, 1.5 s. Large beads rise (Savage and Lun 1988): the separation (mean height of the
3 mm beads less that of the 2 mm ones, segregation.csv) is positive from 0.3 s on, grows at
more than 1 mm/s (least squares over 0.3 to 1.5 s) and exceeds 2 mm at the end.

Usage: check_incline.py TALUS DATA_DIR WORKDIR bagnold|sieving"""

import csv
import json
import math
import os
import shutil
import subprocess
import sys


def run(talus, case, out, *sets):
    args = [talus, "run", case, "--out", out, "--quiet", "--no-figures"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def bagnold(talus, data, work):
    run(talus, os.path.join(data, "incline-bagnold.toml"), work)
    d = rows(os.path.join(work, "fields_depth.csv"))
    n = [float(r["n"]) for r in d]
    phi = [float(r["packing"]) for r in d]
    u = [float(r["vs"]) for r in d]
    top = max(phi)
    h = max(x for x, p in zip(n, phi) if p >= 0.5 * top)
    bed = [k for k in range(len(n)) if 0.0 <= n[k] <= h and not math.isnan(u[k])]
    x = [h ** 1.5 - (h - n[k]) ** 1.5 for k in bed]
    y = [u[k] for k in bed]
    a = sum(p * q for p, q in zip(x, y)) / sum(p * p for p in x)
    mean = sum(y) / len(y)
    r2 = 1.0 - sum((q - a * p) ** 2 for p, q in zip(x, y)) / sum((q - mean) ** 2 for q in y)
    bulk = [phi[k] for k in range(len(n)) if 0.2 * h <= n[k] <= 0.8 * h]
    level = sum(bulk) / len(bulk)
    spread = max(abs(p - level) for p in bulk)
    with open(os.path.join(work, "summary.json")) as f:
        regime = json.load(f)["regime"]["bed"]
    print(f"Bagnold fit: h = {1e3 * h:.1f} mm, A = {a:.1f} m^-0.5 s^-1, R^2 = {r2:.4f} over "
          f"{len(bed)} nodes; bulk packing {level:.4f} +- {spread:.4f}; Froude {regime['froude']:.2f}, "
          f"I = {regime['inertial_number']:.3f}")
    assert r2 >= 0.99, r2
    assert spread <= 0.01, (level, spread)
    assert regime["dense"] and regime["froude"] < 2.0, regime


def sieving(talus, data, work):
    run(talus, os.path.join(data, "tiny-periodic.toml"), work, "simulation.end_time=1.5")
    d = rows(os.path.join(work, "segregation.csv"))
    t = [float(r["time"]) for r in d]
    sep = [float(r["separation"]) for r in d]
    late = [k for k in range(len(t)) if t[k] >= 0.3 - 1e-9]
    assert all(sep[k] > 0.0 for k in late), [sep[k] for k in late]
    tm = sum(t[k] for k in late) / len(late)
    sm = sum(sep[k] for k in late) / len(late)
    rate = sum((t[k] - tm) * (sep[k] - sm) for k in late) / sum((t[k] - tm) ** 2 for k in late)
    print(f"sieving: separation {1e3 * sep[late[0]]:.2f} mm at 0.3 s, {1e3 * sep[-1]:.2f} mm at "
          f"{t[-1]:.1f} s, growing at {1e3 * rate:.2f} mm/s; the large beads rise")
    assert rate > 1e-3, rate
    assert sep[-1] > 2e-3, sep[-1]


def main():
    talus, data, work, which = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    {"bagnold": bagnold, "sieving": sieving}[which](talus, data, work)


if __name__ == "__main__":
    main()
