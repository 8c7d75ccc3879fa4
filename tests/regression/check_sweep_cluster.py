#!/usr/bin/python3
"""talus sweep across a cluster's processes (issue 26), on the tiny chute with three values
of fill.fraction, the second invalid (its run fails at once):

1. One process: the reference tables; exit status 1 (a run failed).
2. `mpirun -np 2 talus sweep`: run k on rank k mod 2 (rank 1 runs only the failing run and
   says so), rank 0 writes the tables once both are done: sweep.csv as the reference's, the
   failed run with its error, bit for bit but for the wall times; exit status not 0. Under
   mpirun, `talus run` splits its run over the ranks (or is refused by a build without MPI),
   and `sweep --point` is refused.
3. `talus sweep --emit slurm`: the job script's task body run with SLURM_ARRAY_TASK_ID = 0, 1,
   2 (no Slurm: the body is what a task runs; task 1 fails), then the tables job's command:
   the same sweep.csv. Run with bash, the script submits the array and a tables job that
   depends on it (a stand-in sbatch records the calls).

Usage: check_sweep_cluster.py TALUS WORKDIR"""

import csv
import json
import os
import shutil
import stat
import subprocess
import sys

TINY = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "tiny-chute.toml")


def table(folder):
    with open(os.path.join(folder, "sweep.csv"), newline="") as f:
        return [{k: v for k, v in r.items() if k != "wall_time"} for r in csv.DictReader(f)]


def run(args, env=None, expect=None):
    r = subprocess.run(args, capture_output=True, text=True, timeout=600, env=env)
    if expect is not None:
        assert r.returncode == expect, (args, r.returncode, r.stdout, r.stderr)
    return r


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    sweep = os.path.join(work, "cluster.toml")
    with open(sweep, "w") as f:
        f.write(f'base = "{TINY}"\n[[axes]]\nkey = "fill.fraction"\nvalues = [0.2, 1.5, 0.3]\n')
    one = os.path.join(work, "one")
    run([talus, "sweep", sweep, "--out", one, "--quiet"], expect=1)
    want = table(one)
    assert [r["status"] for r in want] == ["done", "failed", "done"], want
    assert want[0]["S"] != "nan" and want[2]["S"] != "nan", want

    mpirun = shutil.which("mpirun")
    assert mpirun, "mpirun (Debian's openmpi-bin, which tools/install-deps.sh installs) is missing"
    ranks = os.path.join(work, "mpirun")
    extra = ["--allow-run-as-root"] if os.geteuid() == 0 else []
    r = run([mpirun, *extra, "--oversubscribe", "-np", "2", talus, "sweep", sweep, "--out", ranks,
             "--quiet"])
    assert r.returncode != 0, (r.stdout, r.stderr)
    assert "rank 1 of 2 (mpirun): 0 run now, 0 finished before, 1 failed" in r.stdout, r.stdout
    assert "2 run now by rank 0 of 2 (mpirun)" in r.stdout, r.stdout
    assert table(ranks) == want, (table(ranks), want)
    assert not os.path.exists(os.path.join(ranks, ".ranks")), "the ranks' marks were left"
    # (Under mpirun `talus run` is one run split over the ranks, with its ranks in the
    # summary; a build without MPI refuses it and writes nothing.)
    r = run([mpirun, *extra, "--oversubscribe", "-np", "2", talus, "run", TINY, "--out",
             os.path.join(work, "two-ranks"), "--quiet"])
    summary = os.path.join(work, "two-ranks", "summary.json")
    if "built without MPI" in r.stderr:
        assert r.returncode != 0 and not os.path.exists(summary), (r.returncode, r.stderr)
    else:
        assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
        with open(summary) as f:
            assert json.load(f)["ranks"]["count"] == 2
    r = run([mpirun, *extra, "--oversubscribe", "-np", "2", talus, "sweep", sweep, "--out",
             os.path.join(work, "two-points"), "--point", "0"])
    assert r.returncode != 0 and "for one process (a job array's task)" in r.stderr, r.stderr

    slurm = os.path.join(work, "slurm")
    r = run([talus, "sweep", sweep, "--out", slurm, "--emit", "slurm"], expect=0)
    script = os.path.join(slurm, "slurm.sh")
    text = open(script).read()
    assert "#SBATCH --array=0-2" in text, text
    for k in range(3):
        env = dict(os.environ, SLURM_ARRAY_TASK_ID=str(k), SLURM_CPUS_PER_TASK="1")
        r = run(["bash", script], env=env, expect=1 if k == 1 else 0)
        assert f"point {k}:" in r.stdout, r.stdout
    assert not os.path.exists(os.path.join(slurm, "sweep.csv")), "a task wrote the tables"
    run([talus, "sweep", sweep, "--out", slurm, "--tables", "--quiet"], expect=1)
    assert table(slurm) == want, (table(slurm), want)

    # Submitted: the array, then the tables job after it (afterany: also when a task failed).
    bin_dir = os.path.join(work, "bin")
    os.makedirs(bin_dir)
    calls = os.path.join(work, "sbatch-calls")
    fake = os.path.join(bin_dir, "sbatch")
    with open(fake, "w") as f:
        f.write(f'#!/bin/bash\necho "$@" >> {calls}\necho 4242\n')
    os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)
    env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"])
    env.pop("SLURM_ARRAY_TASK_ID", None)
    r = run(["bash", script], env=env, expect=0)
    submitted = open(calls).read().splitlines()
    assert len(submitted) == 2 and submitted[0] == f"--parsable {script}", submitted
    assert "--dependency=afterany:4242" in submitted[1] and "--tables" in submitted[1], submitted
    print(f"sweep on a cluster: 2 ranks and a 3-task Slurm array give the one process's "
          f"sweep.csv ({len(want)} runs, one failed)")


if __name__ == "__main__":
    main()
