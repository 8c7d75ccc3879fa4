#!/usr/bin/python3
"""The dam break split over ranks (issue 26): the tiny chute filled behind its gate, released
and run until empty, on one process with five seeds, and with seed 1 under
`mpirun -np 2` and `-np 3`.

A split run is not bit for bit the one-process run (a bead's forces are summed in an order that
depends on where its partners are stored), and a dam break is chaotic: runs that differ by
rounding alone part as runs of different seeds do. So each split run is compared with the
one-process runs within their seed-to-seed scatter: the times at which 10, 50 and 90 % of the
collected mass has left the exit, the segregation intensity S of both bin methods, and the
fill fraction reached. Exactly, as on one process: the fill's count and mass when both took
one attempt (every rank places the same fill), the particle balance (inserted = collected + in the chute + escaped),
every bead collected at most once, and the summary's ranks table; and the run on 2 ranks
repeats bit for bit (its exit records, bins and monitor).

Then resumed on another rank count, each within the same scatter: a checkpoint of the run on 2
ranks, taken while it settles, resumed on 3 ranks and on one process, and a checkpoint of one
process resumed on 2 ranks.

Usage: check_split_chute.py TALUS CASE WORKDIR"""

import csv
import json
import os
import shutil
import statistics
import subprocess
import sys

SEEDS = [1, 2, 3, 4, 5]
# How many seed-to-seed standard deviations a split run may lie from the mean of the seeds.
WITHIN = 3.0


def run(cmd, out):
    r = subprocess.run(cmd + ["--out", out, "--quiet", "--threads", "1"], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, (cmd, r.returncode, r.stdout, r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def figures(out, s):
    """The compared quantities of a run, by name."""
    with open(os.path.join(out, "exit.csv"), newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: float(r["time"]))
    ids = [r["id"] for r in rows]
    assert len(ids) == len(set(ids)), f"{out}: a bead collected twice"
    assert len(rows) == s["particles"]["collected"], (out, len(rows), s["particles"])
    total = sum(float(r["mass"]) for r in rows)
    got, acc = {}, 0.0
    for r in rows:
        acc += float(r["mass"])
        for q in (10, 50, 90):
            if f"t{q}" not in got and acc >= q / 100 * total:
                got[f"t{q}"] = float(r["time"])
    for method in ("layers", "ballistic"):
        got[f"S_{method}"] = s["collection_methods"][method]["segregation_intensity"]
    got["fill_fraction"] = s["fill"]["achieved_fraction"]
    return got


def check_exact(s, ref, label):
    p = s["particles"]
    assert p["inserted"] == p["in_chute"] + p["collected"] + p["escaped"], (label, p)
    assert p["balanced"] and p["in_chute"] <= 0.01 * p["inserted"], (label, p)
    assert s["emptied"] and s["status"] == "complete", (label, s["status"])
    # The first attempt is the same fill on every rank count; a fill that settled to another
    # depth is filled again with a count of its own.
    if s["fill"]["attempts"] == ref["fill"]["attempts"] == 1:
        assert s["fill"]["count"] == ref["fill"]["count"], (label, s["fill"], ref["fill"])
        assert abs(s["fill"]["mass"] - ref["fill"]["mass"]) <= 1e-12 * ref["fill"]["mass"], label


def main():
    talus, case, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    text = open(case).read()
    assert "seed" not in text, "the case names its seed: this test sets it"
    one = {}
    for seed in SEEDS:
        seeded = os.path.join(work, f"seed-{seed}.toml")
        with open(seeded, "w") as f:
            f.write(text.replace("[fill]\n", f"[fill]\nseed = {seed}\n"))
        out = os.path.join(work, f"one-{seed}")
        s = run([talus, "run", seeded], out)
        one[seed] = (s, figures(out, s))
    ref, ref_fig = one[SEEDS[0]]
    report = [f"seed {k}: fill of {s['fill']['count']} beads in {s['fill']['attempts']} "
              f"attempt(s), {s['particle_steps']:.4g} particle-steps" for k, (s, _) in one.items()]
    scatter = {k: (statistics.mean(f[k] for _, f in one.values()),
                   statistics.stdev(f[k] for _, f in one.values())) for k in ref_fig}
    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun (Debian's openmpi-bin, which tools/install-deps.sh installs) is missing"
    extra = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    for ranks in (2, 3):
        out = os.path.join(work, f"ranks-{ranks}")
        s = run([mpirun, *extra, "--oversubscribe", "-np", str(ranks), talus, "run",
                 os.path.join(work, f"seed-{SEEDS[0]}.toml")], out)
        label = f"{ranks} ranks"
        check_exact(s, ref, label)
        r = s["ranks"]
        assert r["count"] == ranks and r["axis"] == "x", (label, r)
        assert len(r["particles_at_end"]) == ranks and r["imbalance"] >= 1.0, (label, r)
        got = figures(out, s)
        report.append(f"{label}: fill of {s['fill']['count']} beads in {s['fill']['attempts']} "
                      f"attempt(s), {s['particle_steps']:.4g} particle-steps")
        for k, (mean, sd) in scatter.items():
            report.append(f"{label} {k}: {got[k]:.4f} (one process {ref_fig[k]:.4f}; seeds "
                          f"{mean:.4f} +- {sd:.4f})")
            assert abs(got[k] - mean) <= WITHIN * sd, report[-1]
    # A fixed rank and thread count repeats bit for bit: the 2-rank run again.
    out = os.path.join(work, "ranks-2-again")
    run([mpirun, *extra, "--oversubscribe", "-np", "2", talus, "run",
         os.path.join(work, f"seed-{SEEDS[0]}.toml")], out)
    for name in ("exit.csv", "bins.csv", "monitor_1.csv"):
        with open(os.path.join(work, "ranks-2", name), "rb") as a, \
                open(os.path.join(out, name), "rb") as b:
            assert a.read() == b.read(), f"2 ranks twice: {name} differs"
    report.append("2 ranks twice: exit.csv, bins.csv and monitor_1.csv the same, bit for bit")

    # Resumed on another rank count: a checkpoint at 0.15 s (while settling) of a run on 2
    # ranks, resumed on 3 ranks and on one process; one of one process, resumed on 2 ranks.
    seeded = os.path.join(work, f"seed-{SEEDS[0]}.toml")
    early = ["--set", "simulation.end_time=0.15"]
    first = {"2": [mpirun, *extra, "--oversubscribe", "-np", "2", talus, "run", seeded, *early],
             "1": [talus, "run", seeded, *early]}
    for before, after in (("2", "3"), ("2", "1"), ("1", "2")):
        out = os.path.join(work, f"resume-{before}-to-{after}")
        run(first[before], out)
        # On to the case's own end time (a resumed run keeps the --set it was started with).
        again = [talus, "run", seeded, "--resume", out, "--set", "simulation.end_time=1.5"]
        if after != "1":
            again = [mpirun, *extra, "--oversubscribe", "-np", after] + again
        r = subprocess.run(again + ["--quiet", "--threads", "1"], capture_output=True, text=True,
                           timeout=600)
        assert r.returncode == 0, (again, r.returncode, r.stdout, r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
        label = f"{before} rank(s), resumed on {after}"
        assert s["resumed_from"].endswith(".tck"), (label, s.get("resumed_from"))
        assert ("ranks" in s) == (after != "1"), label
        check_exact(s, ref, label)
        got = figures(out, s)
        for k, (mean, sd) in scatter.items():
            report.append(f"{label} {k}: {got[k]:.4f} (seeds {mean:.4f} +- {sd:.4f})")
            assert abs(got[k] - mean) <= WITHIN * sd, report[-1]
    print("\n".join(report))


if __name__ == "__main__":
    main()
