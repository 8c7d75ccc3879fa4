#!/usr/bin/python3
"""SIGINT and SIGTERM stop a run and a sweep cleanly: exit status 4, partial results written
and marked, and a stopped sweep resumes to completion, the stopped run from its checkpoint. A
run killed while it draws its figures leaves no plotting script behind."""

import csv
import json
import os
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "..", "data", "tiny-chute.toml")


def wait_for(path, proc, limit=120):
    deadline = time.time() + limit
    while not os.path.exists(path) and time.time() < deadline and proc.poll() is None:
        time.sleep(0.02)
    assert os.path.exists(path), path


def alive(pid):
    """Whether the process runs (a zombie, dead but not yet reaped, does not)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def plotter_dies_with_its_run(talus, work):
    """SIGKILL of a run while its figures are drawn takes the plotting script with it."""
    tools = os.path.join(work, "tools")
    os.makedirs(tools)
    mark = os.path.join(work, "plotter.pid")
    with open(os.path.join(tools, "plot_chute.py"), "w") as f:
        f.write(f"import os, time\nopen({mark!r}, 'w').write(str(os.getpid()))\ntime.sleep(120)\n")
    env = dict(os.environ, TALUS_TOOLS_DIR=tools)
    p = subprocess.Popen([talus, "run", TINY, "--out", os.path.join(work, "plotted"), "--quiet",
                          "--set", "simulation.end_time=0.002"], env=env,
                         stderr=subprocess.DEVNULL)
    wait_for(mark, p)
    deadline = time.time() + 10
    while not open(mark).read() and time.time() < deadline:
        time.sleep(0.02)
    plotter = int(open(mark).read())
    assert alive(plotter)
    p.kill()
    p.wait()
    deadline = time.time() + 10
    while alive(plotter) and time.time() < deadline:
        time.sleep(0.05)
    assert not alive(plotter), f"the plotter {plotter} outlived its killed run"
    print("signals: a run killed while drawing takes its plotter with it")


def interrupted_while_placing(talus, work):
    """SIGINT while `check` places a large fill (two million beads behind the gate of a 20 m
    chute) stops it there: exit 4, saying what it was doing."""
    big = os.path.join(work, "big-fill.toml")
    with open(TINY) as f:
        text = f.read()
    assert "fraction = 0.4\n" in text
    with open(big, "w") as f:
        f.write(text.replace("fraction = 0.4\n", "count = 2000000\n"))
    p = subprocess.Popen([talus, "check", big, "--set", "chute.length=20.0", "--set", "chute.gate=19.0"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 4, (p.returncode, err)
    assert "stopped by signal 2 while placing the fill" in err, err
    print("signals: SIGINT while a large fill is placed stops it (exit 4)")


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    plotter_dies_with_its_run(talus, work)
    interrupted_while_placing(talus, work)

    # A run stopped by SIGINT while it settles.
    out = os.path.join(work, "run")
    p = subprocess.Popen([talus, "run", TINY, "--out", out, "--quiet"], stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 4, (p.returncode, err)
    assert "stopped by signal 2" in err, err
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    assert s["status"] == "interrupted", s["status"]
    assert s["particles"]["balanced"], s["particles"]

    # A sweep stopped by SIGTERM, then resumed.
    sweep = os.path.join(work, "s.toml")
    with open(sweep, "w") as f:
        # The second run the longest (some 2.5 s, settling for 1.7 s of them), so that the
        # signal half a second into it finds it stepping, however fast the engine.
        f.write(f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2, 0.5, 0.25]\n')
    out = os.path.join(work, "sweep")
    p = subprocess.Popen([talus, "sweep", sweep, "--out", out, "--jobs", "1", "--quiet"],
                         stdout=subprocess.PIPE, text=True)
    wait_for(os.path.join(out, "runs", "p000_r0", ".done"), p)
    wait_for(os.path.join(out, "runs", "p001_r0", "log.txt"), p)
    time.sleep(0.5)  # p001 is stepping: the signal stops it with a checkpoint
    p.send_signal(signal.SIGTERM)
    stdout, _ = p.communicate(timeout=60)
    assert p.returncode == 4, (p.returncode, stdout)
    # The stopped run is interrupted, not failed, and one command goes on.
    assert "0 failed, 1 interrupted" in stdout and "failed:" not in stdout, stdout
    assert f"go on with: talus sweep {sweep} --out {out}" in stdout, stdout
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["done", "interrupted", "not run"], rows
    r = subprocess.run([talus, "sweep", sweep, "--out", out, "--quiet"], capture_output=True, text=True)
    assert r.returncode == 0, (r.stdout, r.stderr)
    with open(os.path.join(out, "sweep.csv"), newline="") as f:
        assert all(row["status"] == "done" for row in csv.DictReader(f))
    # The run the signal stopped went on from the checkpoint it wrote.
    resumed = []
    for name in sorted(os.listdir(os.path.join(out, "runs"))):
        with open(os.path.join(out, "runs", name, "summary.json")) as f:
            if "resumed_from" in json.load(f):
                resumed.append(name)
    assert resumed == ["p001_r0"], resumed
    print("signals: run and sweep stop cleanly and resume")


if __name__ == "__main__":
    main()
