#!/usr/bin/python3
"""A run's output folder under concurrent runs, reruns, finished runs and full disks.

- Two runs into one folder at once: the second is refused at once (exit 2), naming the folder
  and the first's process id; the lock dies with its process (SIGKILL).
- A fresh run into a folder holding an earlier run's results is refused (exit 2) unless
  --overwrite is given, which removes Talus' own files and leaves the user's.
- A finished run writes a final checkpoint and goes on from it to a later end time, with the
  --set options it was started with, and gives the files of one run made straight to the end.
- A missing checkpoint's error says how to start afresh.
- A disk that refuses a write (a file-size limit: EFBIG, as a full disk gives ENOSPC): the
  error names the file and the system's reason, exit 3; the checkpoints there are untouched,
  no .part file of a result is left, there is no summary.json; a file a checkpoint holds a
  length of is kept for the resumed run, which then completes.

Usage: check_output_folder.py TALUS WORKDIR
"""

import filecmp
import hashlib
import os
import resource
import shutil
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DROP = os.path.join(HERE, "..", "..", "examples", "drop.toml")
# Two beads and no output files: the checkpoint is the biggest file the run writes.
TWO = os.path.join(HERE, "..", "data", "two-beads.toml")
QUIET = ["--set", "simulation.end_time=0.05", "--set", "checkpoint.every=0.01"]


def run(talus, *args, expect=0, limit=None):
    def preexec():
        if limit:
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    r = subprocess.run([talus, "run", *args, "--quiet", "--no-figures"], capture_output=True,
                       text=True, timeout=300, preexec_fn=preexec)
    assert r.returncode == expect, (args, r.returncode, r.stdout, r.stderr)
    return r


def digests(d):
    return {f: hashlib.sha256(open(os.path.join(d, f), "rb").read()).hexdigest()
            for f in sorted(os.listdir(d)) if f.endswith(".tck")}


def lock_and_kill(talus, work):
    out = os.path.join(work, "locked")
    p = subprocess.Popen([talus, "run", DROP, "--out", out, "--quiet", "--no-figures", "--set",
                          "simulation.end_time=1000"], stderr=subprocess.PIPE, text=True)
    lock = os.path.join(out, ".talus.lock")
    for _ in range(600):
        if os.path.exists(lock) and open(lock).read().strip() == str(p.pid):
            break
        time.sleep(0.05)
    r = run(talus, DROP, "--out", out, "--overwrite", expect=2)
    assert "in use" in r.stderr and f"process {p.pid}" in r.stderr and out in r.stderr, r.stderr
    p.send_signal(signal.SIGKILL)
    p.wait()
    run(talus, DROP, "--out", out, "--overwrite", "--set", "simulation.end_time=0.01")
    print(f"folder: a second run at once refused (naming process {p.pid}); free once it died")


def fresh_runs(talus, work):
    out = os.path.join(work, "rerun")
    run(talus, DROP, "--out", out, "--set", "simulation.end_time=0.1")
    mine = os.path.join(out, "notes.txt")
    with open(mine, "w") as f:
        f.write("the user's own file\n")
    r = run(talus, DROP, "--out", out, expect=2)
    assert "holds the results of an earlier run" in r.stderr and "--overwrite" in r.stderr, r.stderr
    run(talus, DROP, "--out", out, "--overwrite", "--set", "simulation.end_time=0.05")
    assert os.path.exists(mine), "--overwrite removed a file that is not Talus'"
    with open(os.path.join(out, "summary.toml")) as f:
        assert "end_time = 0.05" in f.read()
    print("folder: a fresh run over results refused; --overwrite replaces Talus' files only")


def go_on(talus, work):
    straight = os.path.join(work, "straight")
    run(talus, DROP, "--out", straight, "--set", "simulation.end_time=0.6",
        "--set", "output.vtk.every=10000")
    later = os.path.join(work, "later")
    run(talus, DROP, "--out", later, "--set", "simulation.end_time=0.3",
        "--set", "output.vtk.every=10000")
    assert os.listdir(os.path.join(later, "checkpoint")), "no checkpoint at the end"
    # Only the end time given again: the vtk interval comes from the record.
    run(talus, DROP, "--resume", later, "--set", "simulation.end_time=0.6")
    for f in ["trajectory.csv", "particles.pvd"] + ["vtk/" + v for v in
                                                     os.listdir(os.path.join(straight, "vtk"))]:
        assert filecmp.cmp(os.path.join(straight, f), os.path.join(later, f), shallow=False), f
    print("folder: a finished run goes on to a later end time, the same files as straight")
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    r = run(talus, DROP, "--resume", empty, expect=2)
    assert "there is none" in r.stderr and "without --resume" in r.stderr, r.stderr


def full_disk(talus, work):
    out = os.path.join(work, "full")
    run(talus, TWO, "--out", out, *QUIET)
    ck = os.path.join(out, "checkpoint")
    before = digests(ck)
    size = min(os.path.getsize(os.path.join(ck, f)) for f in before)
    r = run(talus, TWO, "--resume", out, "--set", "simulation.end_time=0.1", expect=3,
            limit=size // 2)
    assert "File too large" in r.stderr and ".tck.part" in r.stderr, r.stderr
    assert "rejected" not in r.stderr and "usable" not in r.stderr, r.stderr
    assert digests(ck) == before, "a failed checkpoint write changed the checkpoints"
    assert not [f for f in os.listdir(ck) if f.endswith(".part")], os.listdir(ck)
    print("folder: a checkpoint the disk refuses: its reason, exit 3, the others untouched")

    out = os.path.join(work, "full-results")
    r = run(talus, DROP, "--out", out, expect=3, limit=20000)
    assert "trajectory.csv.part failed: File too large" in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(out, "summary.json"))
    assert not [f for f in os.listdir(out) if f.endswith(".part")], os.listdir(out)
    # Failed while resumed, the trajectory a checkpoint holds part of is kept to go on with.
    done = os.path.join(work, "full-resumed")
    run(talus, DROP, "--out", done, "--set", "simulation.end_time=0.5")
    r = run(talus, DROP, "--resume", done, "--set", "simulation.end_time=1.0", expect=3,
            limit=os.path.getsize(os.path.join(done, "trajectory.csv")) + 1000)
    assert "File too large" in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(done, "summary.json"))
    run(talus, DROP, "--resume", done)
    whole = os.path.join(work, "whole")
    run(talus, DROP, "--out", whole)
    assert filecmp.cmp(os.path.join(whole, "trajectory.csv"),
                       os.path.join(done, "trajectory.csv"), shallow=False)
    print("folder: results the disk refuses: the reason, no part files, no summary; "
          "a resumed file kept and completed after")


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    lock_and_kill(talus, work)
    fresh_runs(talus, work)
    go_on(talus, work)
    full_disk(talus, work)


if __name__ == "__main__":
    main()
