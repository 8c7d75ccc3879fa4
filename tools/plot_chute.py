#!/usr/bin/python3
"""Draw the figures of a chute run from the files in its output folder:
bins.png (phi of the small particles and mass per bin, both bin methods, and where the
ballistic bin walls stand), monitors.png (per monitor: the mean streamwise velocity and the
spread of the transverse velocity per species, and phi, against time) and
discharge.png (mass out of the exit against time) and, with two or more species,
segregation.png (each species' mean height, their separation, the Lacey index and the kinetic
energy against time), and fields_<name>.png for each fields_<name>.csv ([[fields]], drawn by
plot_fields.py). A periodic chute has no exit: no bins or discharge. Exits 3 when matplotlib
is missing."""

import csv
import glob
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_chute.py: python3-matplotlib is not installed", file=sys.stderr)
    sys.exit(3)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def bins_figure(out, summary):
    rows = read_csv(os.path.join(out, "bins.csv"))
    phi_bar = summary["fill"]["phi_bar"]
    fig, (ax_phi, ax_mass) = plt.subplots(1, 2, figsize=(10, 4.2))
    methods = ["ballistic", "layers"]
    chosen = summary.get("method", "")
    what = {"ballistic": "where each bead lands", "layers": "height in the flow at the exit"}
    width = 0.38
    for m, method in enumerate(methods):
        r = [x for x in rows if x["method"] == method]
        idx = [int(x["bin"]) for x in r]
        pos = [i + (m - 0.5) * width for i in idx]
        s = summary["collection_methods"][method]["segregation_intensity"]
        s = math.nan if s is None else float(s)  # summary.json's null: no data
        s_text = "no data" if math.isnan(s) else f"S = {s:.3f}"
        mark = ", the case's" if method == chosen else ""
        ax_phi.bar(pos, [float(x["phi"]) for x in r], width,
                   label=f"{method}: {what[method]} ({s_text}{mark})")
        ax_mass.bar(pos, [1e3 * float(x["mass"]) for x in r], width, label=method)
    walls = summary["collection_methods"]["ballistic"].get("walls", [])
    fig.text(0.01, 0.01,
             "The two ways to fill the bins differ where beads leaving at one height land in "
             "different bins. Ballistic bin walls at "
             + ", ".join(f"{1e3 * float(w):.1f}" for w in walls)
             + f" mm from the lip ({summary['collection_methods']['ballistic'].get('walls_from', '')}).",
             fontsize=8)
    ax_phi.axhline(phi_bar, color="k", ls="--", lw=1, label=f"mixture, phi_bar = {phi_bar:.3f}")
    ax_phi.set_xlabel("bin (1 = bottom of the flow)")
    ax_phi.set_ylabel("volume fraction of small particles, phi")
    ax_phi.set_title("Small particles per bin")
    ax_mass.set_xlabel("bin (1 = bottom of the flow)")
    ax_mass.set_ylabel("mass / g")
    ax_mass.set_title("Mass per bin")
    for ax in (ax_phi, ax_mass):
        ax.set_xticks(sorted({int(x["bin"]) for x in rows}))
        ax.legend(fontsize=9)
        ax.grid(alpha=0.3, axis="y")
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(os.path.join(out, "bins.png"), dpi=120)
    plt.close(fig)


def monitors_figure(out, summary):
    files = sorted(glob.glob(os.path.join(out, "monitor_*.csv")))
    if not files:
        return
    labels = [s["label"] for s in summary["species"]]
    positions = [m["position"] for m in summary["case"].get("monitors", [])]
    fig, axes = plt.subplots(len(files), 3, figsize=(13, 3.6 * len(files)), squeeze=False)
    for row, path in enumerate(files):
        data = read_csv(path)
        where = f"s = {positions[row]} m" if row < len(positions) else os.path.basename(path)
        # The mean transverse velocity is zero by symmetry but for noise: its spread is drawn.
        for col, (key, name) in enumerate([("vs", "mean streamwise velocity v_s / (m/s)"),
                                           ("vt_sd", "spread of the transverse velocity, sd(v_t) / (m/s)")]):
            ax = axes[row][col]
            for lab in labels:
                if f"count_{lab}" not in data[0] or f"{key}_{lab}" not in data[0]:
                    continue
                # Mean velocities of species absent from the slab are left out.
                kept = [d for d in data if int(d[f"count_{lab}"]) > 0]
                if kept:
                    ax.plot([float(d["time"]) for d in kept], [float(d[f"{key}_{lab}"]) for d in kept],
                            label=lab.replace("_", " "))
            ax.set_xlabel("time since release / s")
            ax.set_ylabel(name)
            ax.set_title(f"Monitor at {where}")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=9)
            ax.grid(alpha=0.3)
        ax = axes[row][2]
        counts = [c for c in data[0] if c.startswith("count_")]
        kept = [d for d in data if sum(int(d[c]) for c in counts) > 0]  # an empty slab has no phi
        ax.plot([float(d["time"]) for d in kept], [float(d["phi"]) for d in kept], color="C2")
        ax.axhline(summary["fill"]["phi_bar"], color="k", ls="--", lw=1, label="mixture")
        ax.set_xlabel("time since release / s")
        ax.set_ylabel("volume fraction of small particles, phi")
        ax.set_title(f"Composition at {where}")
        ax.set_ylim(0, 1)
        ax.legend(fontsize=9)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "monitors.png"), dpi=110)
    plt.close(fig)


def discharge_figure(out):
    data = read_csv(os.path.join(out, "discharge.csv"))
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([float(d["time"]) for d in data], [1e3 * float(d["mass_out"]) for d in data])
    ax.set_xlabel("time since release / s")
    ax.set_ylabel("mass out of the exit / g")
    ax.set_title("Discharge")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "discharge.png"), dpi=120)
    plt.close(fig)


def segregation_figure(out):
    path = os.path.join(out, "segregation.csv")
    if not os.path.exists(path):
        return
    data = read_csv(path)
    if not data:
        return
    t = [float(d["time"]) for d in data]
    fig, (ax_h, ax_l, ax_e) = plt.subplots(1, 3, figsize=(14, 4))
    for key in data[0]:
        if key.startswith("com_"):
            ax_h.plot(t, [1e3 * float(d[key]) for d in data], label=key[4:].replace("_", " "))
    ax_h.plot(t, [1e3 * float(d["separation"]) for d in data], "k--",
              label="separation (largest minus smallest)")
    ax_h.set_ylabel("mean height above the base / mm")
    ax_h.set_title("Centre of mass per species")
    ax_l.plot(t, [float(d["lacey"]) for d in data], color="C3")
    ax_l.set_ylim(-0.05, 1.05)
    ax_l.set_ylabel("Lacey index M (1 mixed, 0 segregated)")
    ax_l.set_title("Mixing")
    energy = os.path.join(out, "energy.csv")
    if os.path.exists(energy):
        e = read_csv(energy)
        te = [float(d["time"]) for d in e]
        ax_e.plot(te, [1e3 * float(d["translational"]) for d in e], label="translational")
        ax_e.plot(te, [1e3 * float(d["rotational"]) for d in e], label="rotational")
        ax_e.legend(fontsize=9)
    ax_e.set_ylabel("kinetic energy of the moving beads / mJ")
    ax_e.set_title("Energy")
    for ax in (ax_h, ax_l, ax_e):
        ax.set_xlabel("time since release / s")
        ax.grid(alpha=0.3)
    ax_h.legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "segregation.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_chute.py OUTPUT_FOLDER")
    out = sys.argv[1]
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    if not summary.get("periodic", False):
        bins_figure(out, summary)
        discharge_figure(out)
    monitors_figure(out, summary)
    segregation_figure(out)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_fields
    for path in sorted(glob.glob(os.path.join(out, "fields_*.csv"))):
        plot_fields.draw(path, path[:-4] + ".png")


if __name__ == "__main__":
    main()
