#!/usr/bin/python3
"""Checkpoint and restart as a user meets them.

- A chute of about 2,000 beads killed with SIGKILL twice (while it settles, then while it
  flows) and resumed each time gives the same results files, bit for bit, as a run never
  stopped, with the same thread count; so does a run stopped by SIGTERM and resumed, and a
  plain case with a trajectory and VTK files.
- A corrupt, truncated or wrong-version newest checkpoint is rejected with a message naming
  why, and the one before it is used; a checkpoint of another case is refused (exit 2).
- A failed step leaves failed.tck and failed.vtp and says where.
- The thread count changes nothing but timings: the chute on 2 threads (its 2,000 beads are
  above the force loops' one-thread threshold) writes the same files as on 1, so S and the bin
  masses are not merely statistically but exactly the same.

Usage: check_resume.py TALUS WORKDIR [--small]
--small: the 500 beads of tiny-chute.toml with a short flow instead (sanitizer builds).
"""

import filecmp
import json
import os
import random
import shutil
import signal
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CHUTE = os.path.join(HERE, "..", "data", "resume-chute.toml")
DROP = os.path.join(HERE, "..", "..", "examples", "drop.toml")
CHUTE_FILES = ["bins.csv", "exit.csv", "discharge.csv", "monitor_1.csv", "chute.vtp",
               "segregation.csv", "energy.csv"]
# Summary lines that are timings or say where the run resumed from.
VARIES = ("wall_time", "particle_steps_per_second", "peak_memory_kb", "resumed_from",
          "integrate", "neighbor", "pair_forces", "wall_forces", "updaters", "observers")


SETS = []  # --set options every run of CHUTE gets


def run(talus, *args, expect=0):
    r = subprocess.run([talus, "run", *args, *SETS, "--quiet", "--no-figures"], capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == expect, (args, r.returncode, r.stdout, r.stderr)
    return r


def checkpoints(out):
    d = os.path.join(out, "checkpoint")
    if not os.path.isdir(d):
        return []
    return sorted(int(f[5:17]) for f in os.listdir(d) if f.startswith("ckpt-") and f.endswith(".tck"))


def kill_after(talus, args, past_step, rng):
    """Starts a run, waits for a checkpoint beyond past_step, then SIGKILLs it at a random
    moment shortly after. Returns the newest checkpoint step it left."""
    out = args[args.index("--out") + 1] if "--out" in args else args[args.index("--resume") + 1]
    p = subprocess.Popen([talus, "run", *args, *SETS, "--quiet", "--no-figures"],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 300
    while time.time() < deadline and p.poll() is None:
        c = checkpoints(out)
        if c and c[-1] > past_step:
            break
        time.sleep(0.01)
    assert p.poll() is None, "the run ended before it could be killed"
    time.sleep(rng.uniform(0.0, 0.5))
    p.send_signal(signal.SIGKILL)
    p.wait()
    return checkpoints(out)[-1]


def summary_lines(out, ignore=()):
    with open(os.path.join(out, "summary.toml")) as f:
        return [l for l in f if not l.split("=")[0].strip() in VARIES + tuple(ignore)]


def same_results(a, b, files, ignore=()):
    for f in files:
        assert filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False), \
            f"{f} differs between {a} and {b}"
    la, lb = summary_lines(a, ignore), summary_lines(b, ignore)
    assert la == lb, [x for x in zip(la, lb) if x[0] != x[1]][:5]


def corrupt_copy(src, dst, how):
    shutil.rmtree(dst, ignore_errors=True)
    shutil.copytree(src, dst)
    d = os.path.join(dst, "checkpoint")
    newest = sorted(f for f in os.listdir(d) if f.startswith("ckpt-"))[-1]
    path = os.path.join(d, newest)
    with open(path, "r+b") as f:
        data = bytearray(f.read())
        if how == "flip":
            data[len(data) // 2] ^= 0x40
        elif how == "truncate":
            data = data[: len(data) * 2 // 3]
        elif how == "version":
            data[8:12] = struct.pack("<I", 99)
        f.seek(0)
        f.truncate()
        f.write(data)
    return newest


def main():
    global CHUTE, SETS
    talus, work = sys.argv[1:3]
    if "--small" in sys.argv[3:]:
        CHUTE = os.path.join(HERE, "..", "data", "tiny-chute.toml")
        SETS = ["--set", "simulation.end_time=0.1", "--set", "checkpoint.every=0.05"]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    rng = random.Random(int(os.environ.get("TALUS_TEST_SEED", "12")))

    # The reference: never stopped.
    full = os.path.join(work, "full")
    run(talus, CHUTE, "--out", full)

    # Two threads: the same files.
    two = os.path.join(work, "two-threads")
    run(talus, CHUTE, "--out", two, "--threads", "2")
    same_results(full, two, CHUTE_FILES, ignore=("threads",))
    print("resume: 1 and 2 threads give identical results")

    # Killed while settling, resumed, killed while flowing, resumed to the end.
    with open(os.path.join(full, "summary.json")) as f:
        release = json.load(f)["settle"]["steps"]  # the run's step when the gate opened
    out = os.path.join(work, "killed")
    s1 = kill_after(talus, [CHUTE, "--out", out], 0, rng)
    s2 = kill_after(talus, [CHUTE, "--resume", out], release, rng)
    assert s1 < release < s2, (s1, release, s2)
    r = run(talus, CHUTE, "--resume", out)
    same_results(full, out, CHUTE_FILES)
    assert len(checkpoints(out)) == 2, checkpoints(out)  # the newest two are kept
    print(f"resume: killed after checkpoints {s1} and {s2}, resumed: identical results")

    # SIGTERM: a clean stop with a checkpoint, partial results marked, exit 4; then resumed.
    term = os.path.join(work, "term")
    p = subprocess.Popen([talus, "run", CHUTE, "--out", term, *SETS, "--quiet", "--no-figures"],
                         stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 4, (p.returncode, err)
    assert "--resume" in err, err
    assert checkpoints(term), "no checkpoint at the stop"
    with open(os.path.join(term, "summary.toml")) as f:
        assert "status = 'interrupted'" in f.read()
    run(talus, CHUTE, "--resume", term)
    same_results(full, term, CHUTE_FILES)
    print("resume: SIGTERM checkpoint resumed: identical results")

    # Damaged newest checkpoints: rejected by name and reason, the one before used.
    for how, says in [("flip", "checksum mismatch"), ("truncate", "checksum mismatch"),
                      ("version", "checkpoint format version 99")]:
        dst = os.path.join(work, "bad-" + how)
        name = corrupt_copy(full, dst, how)
        r = run(talus, CHUTE, "--resume", dst)
        assert f"checkpoint rejected, {name}: {says}" in r.stderr, r.stderr
        same_results(full, dst, CHUTE_FILES)
    print("resume: corrupt, truncated and wrong-version checkpoints rejected, previous used")

    # Another case's checkpoints: refused, nothing run.
    r = run(talus, CHUTE, "--resume", full, "--set", "fill.seed=99", expect=2)
    assert "written by a different case" in r.stderr and "none is usable" in r.stderr, r.stderr
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    r = run(talus, CHUTE, "--resume", empty, expect=2)
    assert "cannot resume" in r.stderr and "there is none" in r.stderr, r.stderr

    # A plain case with a trajectory and VTK snapshots, killed and resumed.
    SETS = []
    sets = ["--set", "checkpoint.every=0.1", "--set", "output.vtk.every=20000"]
    dfull = os.path.join(work, "drop-full")
    run(talus, DROP, "--out", dfull, *sets)
    dkill = os.path.join(work, "drop-killed")
    kill_after(talus, [DROP, "--out", dkill, *sets], 0, rng)
    run(talus, DROP, "--resume", dkill, *sets)
    vtk = sorted("vtk/" + f for f in os.listdir(os.path.join(dfull, "vtk")))
    same_results(dfull, dkill, ["trajectory.csv", "particles.pvd"] + vtk)
    print("resume: plain case with trajectory and VTK: identical files")

    # A failing step writes its state and says where.
    fail = os.path.join(work, "fail")
    r = run(talus, DROP, "--out", fail, "--set", "simulation.max_overlap=0.0001", expect=3)
    assert "failed.tck" in r.stderr and "failed.vtp" in r.stderr, r.stderr
    assert os.path.getsize(os.path.join(fail, "checkpoint", "failed.vtp")) > 0
    print("resume: a failed step leaves its state")


if __name__ == "__main__":
    main()
