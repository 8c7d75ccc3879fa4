#!/usr/bin/python3
"""A heap poured from a bidisperse stream segregates along its length (issue 24):
examples/heap.toml in a cell 60 mm long, poured for 1.2 s. As Williams (1968) and Makse et
al. (1997) find for heaps poured at one point, the small beads stay near the pouring point
and the large ones run on to the toe: the small beads' share phi in the first third of the
heap exceeds that in the last by more than 0.1, while the heap as a whole holds the mixture
poured (phi within 0.03 of 0.5, the stream half and half by volume). The stream put in all
its mass, and the heap stands at an angle of repose between 15 and 35 degrees. A stream
whose region is too small for its rate ends with a warning saying how much found no place.

Usage: check_heap.py TALUS SOURCE_DIR WORKDIR"""

import json
import os
import shutil
import subprocess
import sys


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    args = [talus, "run", os.path.join(source, "examples", "heap.toml"), "--out", work,
            "--quiet"]
    for s in ["walls.1.point=[0.06, 0.0, 0.0]", "insert.0.stop=1.2", "simulation.end_time=1.5"]:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    with open(os.path.join(work, "summary.json")) as f:
        ins = json.load(f)["insertion"][0]
    assert ins["finished"] and abs(ins["mass"] - 0.024) < 1e-4, ins
    r = subprocess.run(["/usr/bin/python3", os.path.join(source, "tools", "heap_report.py"), work,
                        "--length", "0.06", "--bins", "3", "--json", "--no-figure"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (r.stdout, r.stderr)
    rep = json.loads(r.stdout)
    phi = [b["phi"] for b in rep["bins"]]
    print(f"heap: phi along it {', '.join(f'{p:.3f}' for p in phi)}; whole {rep['phi']:.3f}; "
          f"angle {rep['angle_deg']:.1f} degrees")
    assert phi[0] - phi[-1] > 0.1, phi
    assert abs(rep["phi"] - 0.5) < 0.03, rep
    assert 15.0 < rep["angle_deg"] < 35.0, rep
    narrow = os.path.join(work, "narrow")
    r = subprocess.run([talus, "run", os.path.join(source, "examples", "heap.toml"), "--out",
                        narrow, "--quiet", "--set", "insert.0.region.hi=[0.004, 0.004, 0.072]",
                        "--set", "insert.0.stop=0.05", "--set", "simulation.end_time=0.06"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0 and "found no place in its region" in r.stderr, (r.stdout, r.stderr)
    with open(os.path.join(narrow, "summary.json")) as f:
        assert any("found no place" in w for w in json.load(f)["warnings"])


if __name__ == "__main__":
    main()
