#!/usr/bin/python3
"""The periodic chute as a user meets it (issue 21, item 1).

- tests/data/tiny-periodic.toml with settling first runs to its end: no bins, exit or
  discharge files; the summary says periodic, balances its particles (all still in the chute)
  and gives the bed depth, the last segregation sample, the energy's level, the bed's regime
  and its thirds; the figures include segregation.png.
- Resumed from a checkpoint taken while the bed settles (under gravity normal to the base), it
  gives the same files, bit for bit, as the run never stopped: the gravity of each stage comes
  back with the stage.

Usage: check_periodic_chute.py TALUS CASE WORKDIR
"""

import filecmp
import json
import os
import shutil
import subprocess
import sys

SETS = ["--set", "fill.settle={rest_speed=0.01,max_time=0.4}", "--set", "simulation.end_time=0.1",
        "--set", "checkpoint={every=0.05,keep=100}", "--set",
        "monitors=[{position=0.015,thickness=0.03,interval=0.01}]"]
FILES = ["segregation.csv", "energy.csv", "monitor_1.csv", "chute.vtp"]
VARIES = ("wall_time", "particle_steps_per_second", "peak_memory_kb", "resumed_from",
          "integrate", "neighbor", "pair_forces", "wall_forces", "updaters", "observers")


def run(talus, *args, figures=False):
    cmd = [talus, "run", *args, *SETS, "--quiet"] + ([] if figures else ["--no-figures"])
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (cmd, r.returncode, r.stdout, r.stderr)
    return r


def summary_lines(out):
    with open(os.path.join(out, "summary.toml")) as f:
        return [l for l in f if l.split("=")[0].strip() not in VARIES]


def main():
    talus, case, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    whole = os.path.join(work, "whole")
    run(talus, case, "--out", whole, figures=True)
    for absent in ("bins.csv", "exit.csv", "discharge.csv", "bins.png", "discharge.png"):
        assert not os.path.exists(os.path.join(whole, absent)), absent
    try:
        import matplotlib  # noqa: F401
        assert os.path.exists(os.path.join(whole, "segregation.png"))
    except ImportError:
        pass
    with open(os.path.join(whole, "summary.json")) as f:
        s = json.load(f)
    assert s["periodic"] is True and "bins" not in s and "collection_methods" not in s
    p = s["particles"]
    assert p["balanced"] and p["inserted"] == p["in_chute"] and p["escaped"] == 0, p
    assert s["fill"]["settled"] and abs(s["fill"]["achieved_depth"] - 0.02) < 0.004, s["fill"]
    assert s["contacts_at_end"] > p["inserted"], s["contacts_at_end"]
    seg = s["segregation"]
    assert set(seg["mean_height"]) == {"glass_2mm", "glass_3mm"}, seg
    assert abs(seg["time"] - 0.1) < 1e-9 and 0.0 < seg["lacey"] < 1.2, seg
    assert isinstance(s["energy"]["steady"], bool) and s["energy"]["translational"] > 0.0
    bed = s["regime"]["bed"]
    assert bed["samples"] >= 1 and 0.4 < bed["packing"] < 0.7 and bed["dense"], bed
    steady = s["layers"]["steady"]
    assert len(steady["phi"]) == 3 and steady["samples"] >= 1, steady
    assert 0.0 <= steady["segregation_intensity"] < 0.3, steady

    # Resume from a checkpoint taken while settling: the others are removed, as if the run
    # had been killed there.
    release = s["fill"]["settle_time"]
    cks = sorted(os.listdir(os.path.join(whole, "checkpoint")))
    cks = [c for c in cks if c.startswith("ckpt-") and c.endswith(".tck")]
    steps = [int(c[5:17]) for c in cks]
    settling = [c for c, n in zip(cks, steps) if 0 < n * 1e-5 < release - 0.01]
    assert settling, (cks, release)
    part = os.path.join(work, "part")
    shutil.copytree(whole, part)
    for c in cks:
        if c != settling[0]:
            os.remove(os.path.join(part, "checkpoint", c))
    for f in FILES + ["summary.json", "summary.toml"]:
        os.remove(os.path.join(part, f))
    run(talus, case, "--resume", part)
    for f in FILES:
        assert filecmp.cmp(os.path.join(whole, f), os.path.join(part, f), shallow=False), f
    assert summary_lines(whole) == summary_lines(part)
    print(f"periodic chute: {p['inserted']} beads, depth {1e3 * s['fill']['achieved_depth']:.2f} mm, "
          f"resumed from {settling[0]} (settling ended at {release:.3f} s): same files")


if __name__ == "__main__":
    main()
