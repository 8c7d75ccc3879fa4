#!/usr/bin/python3
"""The command line as a user meets it: bad input exits 2 with a message naming the key and
line, before any output is written; --help answers; a good run exits 0."""

import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# Two glass beads in free space: the smallest valid plain case.
with open(os.path.join(HERE, "..", "data", "two-beads.toml")) as f:
    GOOD = f.read()


def run(talus, *args):
    return subprocess.run([talus, *args], capture_output=True, text=True)


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    good = os.path.join(work, "good.toml")
    with open(good, "w") as f:
        f.write(GOOD)
    bad = os.path.join(work, "bad.toml")
    with open(bad, "w") as f:
        f.write(GOOD.replace("poisson_ratio = 0.45", "poisson_ratio = 0.7"))
    out = os.path.join(work, "bad_out")

    r = run(talus, "run", bad, "--out", out)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "bad.toml:9" in r.stderr and "materials[0].poisson_ratio" in r.stderr, r.stderr
    assert not os.path.exists(out), "nothing may be written for invalid input"

    r = run(talus, "check", bad)
    assert r.returncode == 2 and "(-1, 0.5)" in r.stderr, r.stderr

    r = run(talus, "run", good, "--out", os.path.join(work, "good_out"), "--set",
            "simulation.end_time=abc")
    assert r.returncode == 2 and "must be a number" in r.stderr, r.stderr

    r = run(talus, "run", good, "--out", os.path.join(work, "good_out"), "--quiet")
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(work, "good_out", "summary.json"))

    r = run(talus, "check", good)
    assert r.returncode == 0 and "T_Rayleigh" in r.stdout, r.stdout

    for args in (["--help"], ["run", "--help"], ["check", "--help"]):
        r = run(talus, *args)
        assert r.returncode == 0 and "Usage" in r.stdout, (args, r.stdout)
    assert "--set" in run(talus, "run", "--help").stdout

    # Every invalid invocation exits 2, with one line naming the problem and the hint.
    missing = os.path.join(work, "missing.toml")
    for args in ([], ["frobnicate"], ["run"], ["run", missing], ["run", work],
                 ["run", good, "--threads", "0"], ["run", good, "--bogus"], ["check", missing]):
        r = run(talus, *args)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert r.stderr.startswith("error: ") and "--help" in r.stderr, (args, r.stderr)
    r = run(talus, "--version")
    assert r.returncode == 0 and r.stdout.strip(), r.stdout

    # A FIFO as the case (or as a dump) is refused at once, not read for ever.
    fifo = os.path.join(work, "case.fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    r = subprocess.run([talus, "check", fifo], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "not a regular file" in r.stderr, (r.returncode, r.stderr)
    dump_case = os.path.join(work, "fifo_dump.toml")
    with open(dump_case, "w") as f:
        f.write(GOOD.split("[[particles]]")[0] +
                '[initial_state]\nfile = "case.fifo"\nformat = "lammps-dump"\n'
                'types = [ { type = 1, material = "glass" } ]\n')
    r = subprocess.run([talus, "check", dump_case], capture_output=True, text=True, timeout=20)
    assert r.returncode == 2 and "initial_state.file" in r.stderr and \
        "not a regular file" in r.stderr, (r.returncode, r.stderr)
    print("command-line errors: ok")


if __name__ == "__main__":
    main()
