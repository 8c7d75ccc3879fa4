#!/usr/bin/python3
"""talus sweep as a user meets it, on the tiny chute: a sweep killed mid-way and started
again redoes nothing that finished and leaves nothing missing; a run with a bad value fails
alone, reported with its error, and the sweep exits non-zero; sweep.csv has its columns; a
screen and a one-at-a-time sweep write their significance, effects and figures."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

TINY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "tiny-chute.toml")


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def talus_children(marker):
    """Processes whose command line mentions `marker` (the sweep's output folder)."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().decode(errors="replace")
        except OSError:
            continue
        if marker in cmd and " run " in cmd.replace("\0", " "):
            found.append(int(pid))
    return found


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    sweep = os.path.join(work, "resume.toml")
    write(sweep, f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2, 0.25, 0.3]\n')
    out = os.path.join(work, "resume_out")

    # Interrupted: kill the sweep once its first run has finished.
    p = subprocess.Popen([talus, "sweep", sweep, "--out", out, "--jobs", "1", "--quiet"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first_done = os.path.join(out, "runs", "p000_r0", ".done")
    deadline = time.time() + 120
    while not os.path.exists(first_done) and time.time() < deadline and p.poll() is None:
        time.sleep(0.02)
    assert os.path.exists(first_done), "the first run did not finish"
    p.send_signal(signal.SIGKILL)
    p.wait()
    time.sleep(0.5)
    assert not talus_children(out), "a run outlived the killed sweep"
    finished = {r: os.stat(os.path.join(out, "runs", r, ".done")).st_mtime_ns
                for r in ("p000_r0", "p001_r0", "p002_r0") if os.path.exists(os.path.join(out, "runs", r, ".done"))}
    assert 1 <= len(finished) < 3, finished
    assert not os.path.exists(os.path.join(out, "sweep.csv")), "tables are written when the sweep ends"

    # Started again: the finished runs are kept, the others run.
    r = subprocess.run([talus, "sweep", sweep, "--out", out, "--jobs", "2", "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert f"{len(finished)} finished before" in r.stdout, r.stdout
    for run, mtime in finished.items():
        assert os.stat(os.path.join(out, "runs", run, ".done")).st_mtime_ns == mtime, f"{run} was redone"
    table = rows(os.path.join(out, "sweep.csv"))
    assert [t["run"] for t in table] == ["p000_r0", "p001_r0", "p002_r0"], table
    assert all(t["status"] == "done" for t in table), table
    expected = ["run", "point", "replicate", "seed", "fill.fraction", "status", "error", "achieved_fill", "S",
                "S_ballistic", "S_layers", "separation", "S_after_1m", "depth", "packing", "froude", "phi_1", "phi_2",
                "phi_3", "mass_1", "mass_2", "mass_3", "inserted", "in_chute", "collected", "escaped", "wall_time"]
    assert list(table[0].keys()) == expected, list(table[0].keys())
    for t in table:
        assert int(t["inserted"]) == int(t["in_chute"]) + int(t["collected"]) + int(t["escaped"]), t
    points = rows(os.path.join(out, "sweep_points.csv"))
    assert len(points) == 3 and points[0]["runs"] == "1", points

    # A value changed: that run alone is redone, from scratch; the others are kept.
    before = {r: os.stat(os.path.join(out, "runs", r, ".done")).st_mtime_ns
              for r in ("p000_r0", "p001_r0", "p002_r0")}
    write(sweep, f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2, 0.25, 0.35]\n')
    r = subprocess.run([talus, "sweep", sweep, "--out", out, "--jobs", "2", "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert "1 run(s) redone from scratch" in r.stdout, r.stdout
    after = {r: os.stat(os.path.join(out, "runs", r, ".done")).st_mtime_ns for r in before}
    assert after["p000_r0"] == before["p000_r0"] and after["p001_r0"] == before["p001_r0"], (before, after)
    assert after["p002_r0"] != before["p002_r0"], "the changed run was kept"
    changed = rows(os.path.join(out, "sweep.csv"))
    assert changed[2]["fill.fraction"] == "0.35" and changed[2]["status"] == "done", changed[2]
    assert changed[2]["achieved_fill"] != table[2]["achieved_fill"], (changed[2], table[2])
    for fig in ("phi_per_bin", "segregation_intensity", "bin_masses", "monitor_phi"):
        for ext in ("png", "svg"):
            assert os.path.getsize(os.path.join(out, f"{fig}.{ext}")) > 1000, (fig, ext)
    assert "fill.fraction" in open(os.path.join(out, "report.md")).read()

    # A bad value fails its run only.
    bad = os.path.join(work, "bad.toml")
    write(bad, f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2, 1.5]\n')
    out2 = os.path.join(work, "bad_out")
    r = subprocess.run([talus, "sweep", bad, "--out", out2, "--quiet"], capture_output=True, text=True)
    assert r.returncode == 1, (r.returncode, r.stdout, r.stderr)
    assert "failed: p001_r0" in r.stdout and "fill.fraction" in r.stdout, r.stdout
    table = rows(os.path.join(out2, "sweep.csv"))
    assert table[0]["status"] == "done" and table[1]["status"] == "failed", table
    assert "(0, 1]" in table[1]["error"], table[1]
    report = open(os.path.join(out2, "report.md")).read()
    assert "p001_r0" in report
    # The point whose only run failed has no data: a dash in the report, nan in the table,
    # never 0.000 +- 0.0000; a point of one run has no standard error to give.
    assert "| 1 | 1.5 | 0 | — | — |" in report, report
    assert "(one run)" in report, report
    points = rows(os.path.join(out2, "sweep_points.csv"))
    assert points[1]["S"] == "nan" and points[0]["S_sem"] == "nan", points
    print("sweep: resume, failure and tables ok")

    # Threads per run: the CPUs the sweep may use (one, as `taskset -c 0` gives), or --threads.
    short = os.path.join(work, "short.toml")
    write(short, f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2]\n')
    for extra, threads in (([], 1), (["--threads", "2"], 2)):
        out3 = os.path.join(work, f"threads_{threads}")
        r = subprocess.run([talus, "sweep", short, "--out", out3, "--quiet", *extra],
                           capture_output=True, text=True, preexec_fn=lambda: os.sched_setaffinity(0, {0}))
        assert r.returncode == 0, (r.stdout, r.stderr)
        assert f"1 at a time with {threads} thread(s) each" in r.stdout, r.stdout
        with open(os.path.join(out3, "runs", "p000_r0", "summary.json")) as f:
            assert json.load(f)["threads"] == threads
    print("sweep: runs take the CPUs the sweep may use, or --threads")

    # A screen of three factors (the full 2^3, one run per point) and one factor at a time.
    screen = os.path.join(work, "screen.toml")
    write(screen, f'base = "{TINY}"\nmode = "screen"\nset = ["fill.fraction=0.25"]\n'
          '[[axes]]\nkey = "chute.inclination_deg"\nlow = 25.0\nhigh = 35.0\n'
          '[[axes]]\nkey = "contacts.0.friction"\nlow = 0.2\nhigh = 0.5\n'
          '[[axes]]\nkey = "contacts.0.restitution"\nlow = 0.6\nhigh = 0.9\n')
    out4 = os.path.join(work, "screen_out")
    r = subprocess.run([talus, "sweep", screen, "--out", out4, "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    assert "main effects (ranked; 95 % intervals)" in r.stdout, r.stdout
    effects = rows(os.path.join(out4, "effects.csv"))
    assert list(effects[0].keys()) == ["metric", "axis", "low", "high", "effect", "ci95", "F", "p",
                                       "eta_squared", "rank"], effects[0]
    on_s = [e for e in effects if e["metric"] == "S"]
    assert sorted(int(e["rank"]) for e in on_s) == [1, 2, 3], on_s
    # The effect is the difference of the means at the two levels, from the runs themselves.
    runs = rows(os.path.join(out4, "sweep.csv"))
    for e in on_s:
        hi = [float(x["S"]) for x in runs if x[e["axis"]] == e["high"]]
        lo = [float(x["S"]) for x in runs if x[e["axis"]] == e["low"]]
        assert abs(sum(hi) / len(hi) - sum(lo) / len(lo) - float(e["effect"])) < 1e-5, e
        assert float(e["ci95"]) > 0 and 0 <= float(e["p"]) <= 1, e
    sig = rows(os.path.join(out4, "significance.csv"))
    assert list(sig[0].keys())[:5] == ["axis", "metric", "F", "p", "eta_squared"], sig[0]
    assert os.path.getsize(os.path.join(out4, "pareto_S.png")) > 2000
    assert "## Screen: main effects" in open(os.path.join(out4, "report.md")).read()

    oat = os.path.join(work, "oat.toml")
    write(oat, f'base = "{TINY}"\nmode = "one_at_a_time"\nreplicates = 2\nset = ["fill.fraction=0.25"]\n'
          '[[axes]]\nkey = "chute.inclination_deg"\nvalues = [40.0]\n'
          '[[axes]]\nkey = "contacts.0.friction"\nvalues = [0.6]\n')
    out5 = os.path.join(work, "oat_out")
    r = subprocess.run([talus, "sweep", oat, "--out", out5, "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    points = rows(os.path.join(out5, "sweep_points.csv"))
    assert [p["chute.inclination_deg"] for p in points] == ["30 (base)", "40", "30 (base)"], points
    assert all(p["S_ci95"] != "nan" for p in points), points
    sig = {(s["axis"], s["metric"]): s for s in rows(os.path.join(out5, "significance.csv"))}
    s = sig[("chute.inclination_deg", "froude")]
    assert s["analysis"] == "one at a time" and s["df"] == "1" and s["df_error"] == "2", s
    assert "significance (analysis of variance" in r.stdout, r.stdout
    for fig in ("factors_S", "factors_phi", "factors_regime"):
        assert os.path.getsize(os.path.join(out5, f"{fig}.png")) > 2000, fig
    print("sweep: screen effects and one-at-a-time significance ok")


if __name__ == "__main__":
    main()
