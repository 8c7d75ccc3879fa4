#!/usr/bin/python3
"""A chute of a size distribution (issue 24), end to end.

1. tests/data/tiny-chute.toml filled with one species of glass beads whose sizes follow a
   lognormal by mass (median 2.5 mm, geometric standard deviation 1.2, cut at 1.6 and 3.6
   mm), phi counted below collection.cut_size = 2.5 mm: the fill's phi_bar is the law's share
   of the mass below 2.5 mm (0.508 for the lognormal renormalised between its cut-offs) to
   within 0.03, the summary names the small beads "below 2.5 mm", and the bins' phi,
   weighted by their volume, is the share below the cut of the beads in exit.csv (their
   diameters from their masses).
2. The paper's inflow (examples/paper-inflow.toml) fed for 0.1 s with the same distribution,
   with it beside 3 mm beads, and with the example's own two sizes, puts in its mass due to
   within a bead (half a bead of each species), and a run stopped at 0.06 s and resumed ends
   with the same exit.csv, bit for bit.
3. A mixture with a size distribution and no cut size is refused, naming collection.
4. The tiny chute's fill fed after the release by an [[insert]] into a stretch of its
   section (s from 0.02 to 0.08 m, the upper half) at 0.05 kg/s for 0.1 s of 2.5 mm beads:
   5 g due, put in to within half a bead; every bead accounted for; phi_bar the small beads'
   share of the fill and the feed together, as exit.csv has them; stopped mid-feed and
   resumed, the same exit.csv.

Usage: check_psd_chute.py TALUS SOURCE_DIR WORKDIR"""

import csv
import filecmp
import json
import math
import os
import shutil
import subprocess
import sys

LAW = ('{material="glass", distribution="lognormal", median=0.0025, geometric_sd=1.2, '
       'min=0.0016, max=0.0036, FRACTION=1.0}')


def run(talus, case, out, *sets, resume=False, expect=0):
    args = [talus, "run", case, "--quiet", "--no-figures"]
    args += ["--resume", out] if resume else ["--out", out]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert r.returncode == expect, (args, r.returncode, r.stdout, r.stderr)
    if expect:
        return r.stderr
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def share_below(cut, lo=0.0016, hi=0.0036, median=0.0025, gsd=1.2):
    F = lambda d: 0.5 * math.erfc(-math.log(d / median) / math.log(gsd) / math.sqrt(2))
    return (F(cut) - F(lo)) / (F(hi) - F(lo))


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    tiny = os.path.join(source, "tests", "data", "tiny-chute.toml")
    fill = [f"fill.species=[{LAW.replace('FRACTION', 'volume_fraction')}]",
            "collection.cut_size=0.0025"]
    out = os.path.join(work, "fill")
    s = run(talus, tiny, out, *fill)
    want = share_below(0.0025)
    phi_bar = s["fill"]["phi_bar"]
    print(f"fill: phi_bar {phi_bar:.4f} against the law's {want:.4f}; S = "
          f"{s['segregation_intensity']:.4f}")
    assert abs(phi_bar - want) < 0.03, (phi_bar, want)
    assert s["small_species"] == "below 2.5 mm", s["small_species"]
    assert s["particles"]["balanced"], s["particles"]
    with open(os.path.join(out, "exit.csv")) as f:
        exits = list(csv.DictReader(f))
    d = [(6 * float(r["mass"]) / (math.pi * 2500.0)) ** (1 / 3) for r in exits]
    assert min(d) >= 0.0016 - 1e-9 and max(d) <= 0.0036 + 1e-9, (min(d), max(d))
    small = sum(x**3 for x in d if x < 0.0025) / sum(x**3 for x in d)
    bins = [b for b in s["bins"] if b["mass"] > 0]
    weighted = sum(b["phi"] * b["mass"] for b in bins) / sum(b["mass"] for b in bins)
    assert abs(weighted - small) < 1e-6, (weighted, small)  # exit.csv holds 9 digits

    inflow = os.path.join(source, "examples", "paper-inflow.toml")
    short = ["inflow.duration=0.1", "simulation.end_time=0.2"]
    law = LAW.replace("FRACTION", "mass_fraction")
    one = '{material="glass", diameter=0.003, mass_fraction=MASS}'
    feeds = {
        "psd": [f"inflow.species=[{law}]", "collection.cut_size=0.0025"],
        # A species of one size beside the distribution, and the example's two sizes as they are.
        "mixed": [f"inflow.species=[{one.replace('MASS', '0.4')}, "
                  f"{law.replace('1.0}', '0.6}')}]", "collection.cut_size=0.0025"],
        "sizes": [],
    }
    for name, feed in feeds.items():
        whole = os.path.join(work, f"inflow-{name}")
        s = run(talus, inflow, whole, *feed, *short)
        bead = 2500.0 * math.pi / 6 * 0.0036**3
        assert abs(s["fill"]["mass"] - 0.1 * 0.1) <= bead, (name, s["fill"])
        part = os.path.join(work, f"inflow-{name}-resumed")
        run(talus, inflow, part, *feed, short[0], "simulation.end_time=0.06")
        s2 = run(talus, inflow, part, "simulation.end_time=0.2", resume=True)
        assert s2.get("resumed_from"), s2
        assert filecmp.cmp(os.path.join(whole, "exit.csv"), os.path.join(part, "exit.csv"),
                           shallow=False), name
        print(f"inflow ({name}): {s['fill']['mass'] * 1e3:.3f} g of 10 g due; resumed, the same "
              "exit.csv")

    err = run(talus, tiny, os.path.join(work, "no-cut"), fill[0], expect=2)
    assert "collection" in err and "cut_size" in err, err

    fed_case(talus, tiny, work)


FEED = """
[[insert]]
region = { type = "section", s = [0.02, 0.08], n = [0.02, 0.04] }
rate = 0.05
stop = 0.1
interval = 0.005
velocity = [0.2, 0.0, 0.0]
species = [ { material = "glass", diameter = 0.0025 } ]
"""


def fed_case(talus, tiny, work):
    case = os.path.join(work, "tiny-fed.toml")
    with open(tiny) as f, open(case, "w") as out:
        out.write(f.read() + FEED)
    every = "collection.empty_fraction=0.0"  # run until the last bead is out
    whole = os.path.join(work, "fed")
    s = run(talus, case, whole, every)
    (entry,) = s["insertion"]
    bead = 2500.0 * math.pi / 6 * 0.0025**3
    assert abs(entry["mass"] - 0.005) <= 0.5 * bead, entry
    assert entry["finished"] and abs(entry["mass_due"] - 0.005) < 1e-12, entry
    p = s["particles"]
    assert p["balanced"] and p["in_chute"] == 0, p
    assert p["inserted"] == s["fill"]["count"] + entry["count"], (p, entry)
    with open(os.path.join(whole, "exit.csv")) as f:
        exits = list(csv.DictReader(f))
    assert len(exits) == p["inserted"], (len(exits), p)
    d = [(6 * float(r["mass"]) / (math.pi * 2500.0)) ** (1 / 3) for r in exits]
    fed = sum(1 for x in d if abs(x - 0.0025) < 1e-7)
    assert fed == entry["count"], (fed, entry["count"])
    small = sum(x**3 for x in d if x < 0.00225) / sum(x**3 for x in d)
    assert abs(s["phi_bar"] - small) < 1e-6, (s["phi_bar"], small)
    assert s["phi_bar"] < s["fill"]["phi_bar"], (s["phi_bar"], s["fill"]["phi_bar"])
    part = os.path.join(work, "fed-resumed")
    run(talus, case, part, every, "simulation.end_time=0.05")
    run(talus, case, part, "simulation.end_time=1.5", resume=True)
    assert filecmp.cmp(os.path.join(whole, "exit.csv"), os.path.join(part, "exit.csv"),
                       shallow=False)
    print(f"fed from the section: {entry['mass'] * 1e3:.3f} g of 5 g due in {entry['count']} "
          f"beads; phi_bar {s['phi_bar']:.4f} (the fill's {s['fill']['phi_bar']:.4f}); resumed, "
          "the same exit.csv")


if __name__ == "__main__":
    main()
