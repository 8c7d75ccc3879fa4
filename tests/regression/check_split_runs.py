#!/usr/bin/python3
"""Runs split over ranks (issue 26). The dam break: the tiny chute filled behind its gate,
released and run until empty, on one process with five seeds, and with seed 1 under
`mpirun -np 2` and `-np 3`.

A split run is not bit for bit the one-process run (a bead's forces are summed in an order that
depends on where its partners are stored), and a dam break is chaotic: runs that differ by
rounding alone part as runs of different seeds do. So each split run is compared with the
one-process runs within their seed-to-seed scatter: the times at which 10, 50 and 90 % of the
collected mass has left the exit, the segregation intensity S of both bin methods, and the
fill fraction reached. Exactly, as on one process: the fill's count and mass when both took
one attempt (every rank places the same fill), the particle balance (inserted = collected +
in the chute + escaped), every bead collected at most once, the summary's ranks table and the segregation series
written; and the run on 2 ranks repeats bit for bit (its exit records, bins, monitor and
segregation series), also with 2 threads in each rank.

Then resumed on another rank count, each within the same scatter: a checkpoint of the run on 2
ranks, taken while it settles, resumed on 3 ranks and on one process, and a checkpoint of one
process resumed on 2 ranks.

The same for the chute fed by an inflow (INFLOW_CASE): on 2 and 3 ranks every rank places the
same beads, which its slab keeps, as many as one process places.

And the coarse-grained fields of a periodic incline ([[fields]]) on 2 ranks against one
process: the same mass per unit area, and the bulk's packing within 5 %.

And a stream poured into an outlet through two sensors on 2 and 3 ranks, and on 2 resumed on 3: the
same beads in, as many out (within 2), the discharge rate within 1 % of one process's, and the
same net count through each sensor, with sensors.csv's rows, and the same VTK snapshots and
trajectory (the same beads, at the same places to 1e-9 m), as on one process.

Usage: check_split_runs.py TALUS CASE INFLOW_CASE WORKDIR"""

import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
import xml.etree.ElementTree as ET

SEEDS = [1, 2, 3, 4, 5]
# How many seed-to-seed standard deviations a split run may lie from the mean of the seeds.
WITHIN = 3.0


def run(cmd, out):
    r = subprocess.run(cmd + ["--out", out, "--quiet", "--threads", "1"], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, (cmd, r.returncode, r.stdout, r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def seeded_case(text, seed, work, name):
    path = os.path.join(work, f"{name}-seed-{seed}.toml")
    section = "[fill]\n" if "[fill]\n" in text else "[inflow]\n"
    with open(path, "w") as f:
        f.write(text.replace(section, f"{section}seed = {seed}\n"))
    return path


def seeds_scatter(talus, text, work, name, report):
    """One process with each seed: the runs by seed, and each figure's mean and standard
    deviation over them."""
    one = {}
    for seed in SEEDS:
        out = os.path.join(work, f"{name}-one-{seed}")
        s = run([talus, "run", seeded_case(text, seed, work, name)], out)
        one[seed] = (s, figures(out, s))
        report.append(f"{name} seed {seed}: {s['particles']['inserted']} beads, "
                      f"{s['particle_steps']:.4g} particle-steps")
    scatter = {k: (statistics.mean(f[k] for _, f in one.values()),
                   statistics.stdev(f[k] for _, f in one.values())) for k in one[SEEDS[0]][1]}
    return one, scatter


def within(label, got, scatter, report):
    for k, (mean, sd) in scatter.items():
        report.append(f"{label} {k}: {got[k]:.4f} (seeds {mean:.4f} +- {sd:.4f})")
        assert abs(got[k] - mean) <= WITHIN * sd, report[-1]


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
    if "attempts" in s["fill"]:  # a fill behind the gate, not an inflow
        got["fill_fraction"] = s["fill"]["achieved_fraction"]
    return got


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_exact(s, ref, label):
    p = s["particles"]
    assert p["inserted"] == p["in_chute"] + p["collected"] + p["escaped"], (label, p)
    assert p["balanced"] and p["in_chute"] <= 0.01 * p["inserted"], (label, p)
    assert s["emptied"] and s["status"] == "complete", (label, s["status"])
    # The first attempt is the same fill on every rank count; a fill that settled to another
    # depth is filled again with a count of its own. An inflow's beads are the rate's.
    if "attempts" not in s["fill"]:
        assert s["particles"]["inserted"] == ref["particles"]["inserted"], label
    elif s["fill"]["attempts"] == ref["fill"]["attempts"] == 1:
        assert s["fill"]["count"] == ref["fill"]["count"], (label, s["fill"], ref["fill"])
        assert abs(s["fill"]["mass"] - ref["fill"]["mass"]) <= 1e-12 * ref["fill"]["mass"], label


def csv_numbers(path):
    """A CSV file's rows after its header, as numbers."""
    with open(path) as f:
        return [[float(v) for v in line.split(",")] for line in f.read().splitlines()[1:]]


def vtk_frames(folder):
    """(time, ids, positions flattened) of each snapshot that particles.pvd lists (ascii)."""
    frames = []
    for d in ET.parse(os.path.join(folder, "particles.pvd")).getroot().iter("DataSet"):
        arrays = {a.get("Name"): a.text.split() for a in
                  ET.parse(os.path.join(folder, d.get("file"))).getroot().iter("DataArray")}
        frames.append((float(d.get("timestep")), [int(v) for v in arrays["id"]],
                       [float(v) for v in arrays["position"]]))
    return frames


def check_pour(talus, on, work, report):
    # A stream poured into an outlet ([[insert]] at a rate, [[outlets]], [[sensors]]): every
    # rank inserts the same beads, takes out its own and counts its own through the sensors, and
    # the records and tallies are gathered. Thrown sideways at 0.3 m/s, across the cuts (the
    # case splits along y from empty) and through a second sensor, normal to y, that every bead crosses
    # once: a bead that moves to another rank must keep its last look (without the hand-over
    # at the rebuilds, 3 ranks counted 612 of its 613 small beads). On 2 ranks and
    # on 3, and on 2 resumed on 3 (which splits along z, across the first sensor), as on one
    # process.
    pour = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                             "pour.toml")).read()
    pour = pour.replace("velocity = [0.0, 0.0, -0.5]", "velocity = [0.0, 0.3, -0.5]")
    at = pour.index("[[outlets]]")
    pour = (pour[:at] + '[[sensors]]\nname = "across"\npoint = [0.0, 0.02, 0.0]\n'
            'normal = [0.0, 1.0, 0.0]\ninterval = 0.01\n\n' + pour[at:])
    pour += '\n[output.vtk]\nevery = 5000\nformat = "ascii"\n\n' \
            '[output.trajectory]\nparticles = "all"\nevery = 2500\n'
    pour_case = os.path.join(work, "pour.toml")
    with open(pour_case, "w") as f:
        f.write(pour)
    one = run([talus, "run", pour_case], os.path.join(work, "pour-one"))
    two = run(on(2) + [pour_case], os.path.join(work, "pour-2"))
    on_three = run(on(3) + [pour_case], os.path.join(work, "pour-3"))
    resumed = os.path.join(work, "pour-2-to-3")
    run(on(2) + [pour_case, "--set", "simulation.end_time=0.15"], resumed)
    r = subprocess.run(on(3) + [pour_case, "--resume", resumed, "--set", "simulation.end_time=0.3",
                                "--quiet", "--threads", "1"],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    with open(os.path.join(resumed, "summary.json")) as f:
        three = json.load(f)
    one_rows = csv_numbers(os.path.join(work, "pour-one", "sensors.csv"))
    one_frames = vtk_frames(os.path.join(work, "pour-one"))
    one_path = csv_numbers(os.path.join(work, "pour-one", "trajectory.csv"))
    for label, s, folder in (("pour on 2 ranks", two, os.path.join(work, "pour-2")),
                             ("pour on 3 ranks", on_three, os.path.join(work, "pour-3")),
                             ("pour on 2 ranks, resumed on 3", three, resumed)):
        c, ref = s["particle_count"], one["particle_count"]
        assert c["inserted"] == ref["inserted"], (label, c, ref)
        assert c["initial"] + c["inserted"] == c["final"] + c["taken_out"], (label, c)
        assert abs(c["taken_out"] - ref["taken_out"]) <= 2, (label, c, ref)
        rate, ref_rate = s["outlets"][0]["steady_rate"], one["outlets"][0]["steady_rate"]
        assert abs(rate - ref_rate) <= 0.01 * ref_rate, (label, rate, ref_rate)
        # From empty it splits along y; resumed, along the fallen beads' z.
        assert s["ranks"]["axis"] == ("z" if s is three else "y"), (label, s["ranks"])
        # Few contacts, so the paths agree to rounding: every bead counted as on one process.
        for got, want in zip(s["sensors"], one["sensors"]):
            assert got["name"] == want["name"] and got["net_count"] == want["net_count"], \
                (label, got, want)
            for k, m in want["net_mass"].items():
                assert abs(got["net_mass"][k] - m) <= 1e-12 + 1e-9 * abs(m), (label, got, want)
        assert sum(one["sensors"][1]["net_count"].values()) == c["inserted"], one["sensors"]
        got_rows = csv_numbers(os.path.join(folder, "sensors.csv"))
        assert [r[0] for r in got_rows] == [r[0] for r in one_rows], label
        for got, want in zip(got_rows, one_rows):
            assert all(abs(a - b) <= 1e-12 + 1e-8 * abs(b) for a, b in zip(got, want)), \
                (label, got, want)
        # The VTK snapshots and the trajectory, gathered at rank 0: the same frames, beads (in
        # id order) and, to rounding, places.
        frames = vtk_frames(folder)
        assert [f[0] for f in frames] == [f[0] for f in one_frames], label
        for (t, ids, x), (_, want_ids, want_x) in zip(frames, one_frames):
            assert ids == want_ids, (label, t, len(ids), len(want_ids))
            assert max((abs(a - b) for a, b in zip(x, want_x)), default=0.0) <= 1e-9, (label, t)
        path = csv_numbers(os.path.join(folder, "trajectory.csv"))
        assert [r[:2] for r in path] == [r[:2] for r in one_path], label
        assert max(abs(a - b) for r, q in zip(path, one_path) for a, b in zip(r[2:5], q[2:5])) \
            <= 1e-9, label
        report.append(f"{label}: {c['inserted']} in, {c['taken_out']} out (one process "
                      f"{ref['taken_out']}), {rate:.6g} kg/s (one process {ref_rate:.6g}); "
                      f"through the sensors {[s_['net_count'] for s_ in s['sensors']]}; "
                      f"{len(frames)} VTK frames, {len(path)} trajectory rows")


def main():
    talus, case, inflow_case, work = sys.argv[1:5]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun (Debian's openmpi-bin, which tools/install-deps.sh installs) is missing"
    extra = ["--allow-run-as-root"] if os.geteuid() == 0 else []

    def on(ranks):
        return [mpirun, *extra, "--oversubscribe", "-np", str(ranks), talus, "run"]

    report = []
    for name, path in (("dam-break", case), ("inflow", inflow_case)):
        text = open(path).read()
        assert "seed" not in text, f"{path} names its seed: this test sets it"
        one, scatter = seeds_scatter(talus, text, work, name, report)
        ref = one[SEEDS[0]][0]
        seeded = seeded_case(text, SEEDS[0], work, name)
        for ranks in (2, 3):
            out = os.path.join(work, f"{name}-ranks-{ranks}")
            s = run(on(ranks) + [seeded], out)
            label = f"{name} on {ranks} ranks"
            check_exact(s, ref, label)
            r = s["ranks"]
            assert r["count"] == ranks and r["axis"] == "x", (label, r)
            assert len(r["particles_at_end"]) == ranks and r["imbalance"] >= 1.0, (label, r)
            report.append(f"{label}: {s['particles']['inserted']} beads, "
                          f"{s['particle_steps']:.4g} particle-steps")
            # The default segregation series, from every rank's beads, as one process writes it.
            series = [rows(os.path.join(d, "segregation.csv"))
                      for d in (out, os.path.join(work, f"{name}-one-{SEEDS[0]}"))]
            assert list(series[0][0]) == list(series[1][0]), (label, series[0][0])
            assert abs(len(series[0]) - len(series[1])) <= 0.1 * len(series[1]), label
            assert series[0][0]["time"] == series[1][0]["time"], label
            within(label, figures(out, s), scatter, report)
        if name != "dam-break":
            continue
        # A fixed rank and thread count repeats bit for bit: the 2-rank run again.
        out = os.path.join(work, f"{name}-ranks-2-again")
        run(on(2) + [seeded], out)
        for file in ("exit.csv", "bins.csv", "monitor_1.csv", "segregation.csv"):
            with open(os.path.join(work, f"{name}-ranks-2", file), "rb") as a, \
                    open(os.path.join(out, file), "rb") as b:
                assert a.read() == b.read(), f"2 ranks twice: {file} differs"
        report.append("2 ranks twice: exit.csv, bins.csv, monitor_1.csv and segregation.csv the "
                      "same, bit for bit")
        # Threads within the ranks (hybrid): 2 ranks of 2 threads give the same files, as
        # threads do on one process (Determinism.OneAndTwoThreadsAgreeBitForBit).
        out = os.path.join(work, f"{name}-ranks-2-threads-2")
        hybrid = [mpirun, *extra, "--oversubscribe", "-np", "2", "-x", "OMP_NUM_THREADS=2",
                  talus, "run", seeded, "--out", out, "--quiet", "--threads", "2"]
        r = subprocess.run(hybrid, capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, (hybrid, r.returncode, r.stdout, r.stderr)
        for file in ("exit.csv", "bins.csv", "segregation.csv"):
            with open(os.path.join(work, f"{name}-ranks-2", file), "rb") as a, \
                    open(os.path.join(out, file), "rb") as b:
                assert a.read() == b.read(), f"2 ranks of 2 threads: {file} differs"
        report.append("2 ranks of 2 threads: exit.csv, bins.csv and segregation.csv as with 1")
        # Resumed on another rank count: a checkpoint at 0.15 s (while settling) of a run on 2
        # ranks, resumed on 3 ranks and on one process; one of one process, resumed on 2 ranks.
        early = ["--set", "simulation.end_time=0.15"]
        first = {"2": on(2) + [seeded, *early], "1": [talus, "run", seeded, *early]}
        for before, after in (("2", "3"), ("2", "1"), ("1", "2")):
            out = os.path.join(work, f"resume-{before}-to-{after}")
            run(first[before], out)
            # On to the case's own end time (a resumed run keeps the --set it was started with).
            again = (on(after) if after != "1" else [talus, "run"]) + [
                seeded, "--resume", out, "--set", "simulation.end_time=1.5"]
            r = subprocess.run(again + ["--quiet", "--threads", "1"], capture_output=True,
                               text=True, timeout=600)
            assert r.returncode == 0, (again, r.returncode, r.stdout, r.stderr)
            with open(os.path.join(out, "summary.json")) as f:
                s = json.load(f)
            label = f"{before} rank(s), resumed on {after}"
            assert s["resumed_from"].endswith(".tck"), (label, s.get("resumed_from"))
            assert ("ranks" in s) == (after != "1"), label
            check_exact(s, ref, label)
            within(label, figures(out, s), scatter, report)
    # Coarse-grained fields of a periodic incline: on 2 ranks each rank spreads its own beads
    # and contacts, and the sums are added. The mass per unit area is the bed's, on any rank
    # count; the bulk's packing is the flow's, within 5 %.
    incline = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data",
                           "incline-bagnold.toml")
    short = ["--set", "simulation.end_time=0.5", "--set", "fields.0.start=0.2", "--no-figures"]
    profiles = []
    for label, cmd in (("one process", [talus, "run"]), ("2 ranks", on(2))):
        out = os.path.join(work, f"fields-{label.replace(' ', '-')}")
        run(cmd + [incline, *short], out)
        table = rows(os.path.join(out, "fields_depth.csv"))
        dn = float(table[1]["n"]) - float(table[0]["n"])
        bulk = [float(r["packing"]) for r in table if 0.002 <= float(r["n"]) <= 0.012]
        profiles.append((sum(float(r["density"]) for r in table) * dn,
                         statistics.mean(bulk)))
        report.append(f"fields on {label}: {profiles[-1][0]:.6g} kg/m^2, bulk packing "
                      f"{profiles[-1][1]:.4f}")
    assert abs(profiles[1][0] - profiles[0][0]) <= 1e-5 * profiles[0][0], profiles
    assert abs(profiles[1][1] - profiles[0][1]) <= 0.05 * profiles[0][1], profiles
    check_pour(talus, on, work, report)
    print("\n".join(report))


if __name__ == "__main__":
    main()
