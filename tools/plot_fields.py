#!/usr/bin/python3
"""Draw fields_<name>.png from a run's fields_<name>.csv (coarse-grained fields, [[fields]]).

A depth profile (a column n) is drawn as profiles side by side against the height above the
base: packing per species and in all, the small species' share phi, the streamwise velocity,
the granular temperature, the pressure and shear stress, and the inertial number and the
friction mu. A cross-section map (columns t and n) is drawn as maps of packing, streamwise
velocity and phi. Exits 3 when matplotlib is missing.

Usage: plot_fields.py FIELDS_CSV [PNG]"""

import csv
import math
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_fields.py: python3-matplotlib is not installed", file=sys.stderr)
    sys.exit(3)


def number(x):
    try:
        return float(x)
    except ValueError:
        return math.nan


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [number(r[k]) for r in rows] for k in rows[0]} if rows else {}


def species(cols):
    return [k[len("packing_"):] for k in cols if k.startswith("packing_")]


def masked(d, floor=0.02):
    """The fields with the ratios (velocities, phi, mu, I) left out where the packing is below
    `floor`: a few beads' worth of kernel tail, not a flow."""
    keep = [p >= floor for p in d["packing"]]
    out = {}
    for k, v in d.items():
        ratio = k.startswith(("v", "phi", "mu", "inertial", "temperature", "shear"))
        out[k] = [x if (ok or not ratio) else math.nan for x, ok in zip(v, keep)]
    return out


def profile(d, png, title):
    d = masked(d)
    n = [1e3 * x for x in d["n"]]
    labels = species(d)
    fig, axes = plt.subplots(1, 5, figsize=(17, 4.6), sharey=True)
    def all_and_species(ax, key, xlabel):
        ax.plot(d[key], n, "k", label="all")
        for lab in labels:
            ax.plot(d[f"{key}_{lab}"], n, label=lab.replace("_", " "))
        ax.set_xlabel(xlabel)
        ax.legend(fontsize=8)

    all_and_species(axes[0], "packing", "packing (solid fraction)")
    ax = axes[1]
    ax.plot(d["phi"], n, color="C2")
    ax.set_xlim(0, 1)
    ax.set_xlabel("phi, the small species' share")
    all_and_species(axes[2], "vs", "streamwise velocity v_s / (m/s)")
    ax = axes[3]
    ax.plot(d["pressure"], n, label="pressure p")
    ax.plot([-x for x in d["sigma_sn"]], n, label="shear stress -sigma_sn")
    ax.set_xlabel("stress / Pa")
    ax.legend(fontsize=8)
    ax = axes[4]
    ax.plot(d["mu"], n, label="mu = |sigma_sn| / |sigma_nn|")
    ax.plot(d["inertial"], n, label="inertial number I")
    ax.set_xlim(0, 1.5)
    ax.set_xlabel("mu, I")
    ax.legend(fontsize=8)
    axes[0].set_ylabel("height above the base / mm")
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def cross_section(d, png, title):
    d = masked(d)
    ts = sorted(set(d["t"]))
    ns = sorted(set(d["n"]))
    index = {(t, n): k for k, (t, n) in enumerate(zip(d["t"], d["n"]))}
    extent = (1e3 * ts[0], 1e3 * ts[-1], 1e3 * ns[0], 1e3 * ns[-1])
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    for ax, key, name in zip(axes, ["packing", "vs", "phi"],
                             ["packing", "streamwise velocity v_s / (m/s)", "phi, the small species' share"]):
        grid = [[d[key][index[(t, n)]] for t in ts] for n in ns]
        im = ax.imshow(grid, origin="lower", extent=extent, aspect="auto")
        fig.colorbar(im, ax=ax, label=name)
        ax.set_xlabel("t / mm")
        ax.set_ylabel("height above the base, n / mm")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def draw(path, png):
    d = read(path)
    if not d:
        raise ValueError(f"plot_fields.py: {path} has no rows")
    title = f"Coarse-grained fields, {path.rsplit('/', 1)[-1]}"
    if "t" in d:
        cross_section(d, png, title)
    else:
        profile(d, png, title)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit("usage: plot_fields.py FIELDS_CSV [PNG]")
    path = sys.argv[1]
    draw(path, sys.argv[2] if len(sys.argv) == 3 else path[:-4] + ".png")


if __name__ == "__main__":
    main()
