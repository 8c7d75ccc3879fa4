#!/usr/bin/python3
"""A chute of a mesh runs as the analytic chute does (issue 23): tests/data/tiny-chute.toml
(a 0.4 m half pipe of 40 mm radius) against the same case with its half pipe as an STL of
1,024 facets (tools/half_pipe_stl.py: 32 strips round, 16 rings), the same seed. The settled
fill fraction, the times by which 10, 50 and 90 % of the exited mass had left and the mean
exit speed agree within 2 % (tools/chute_compare.py), every bead is accounted for, and a
mesh that is not a chute's surface is refused naming it.

Usage: check_stl_chute.py TALUS SOURCE_DIR WORKDIR"""

import json
import os
import shutil
import subprocess
import sys


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    py = "/usr/bin/python3"
    stl = os.path.join(work, "half-pipe.stl")
    subprocess.run([py, os.path.join(source, "tools", "half_pipe_stl.py"), stl, "--radius", "0.04",
                    "--length", "0.4", "--around", "32", "--along", "16"], check=True)
    with open(os.path.join(source, "tests", "data", "tiny-chute.toml")) as f:
        text = f.read()
    analytic = 'cross_section = { shape = "semicircle", radius = 0.04 }'
    assert analytic in text
    mesh_case = os.path.join(work, "tiny-chute-stl.toml")
    with open(mesh_case, "w") as f:
        f.write(text.replace(analytic, 'mesh = { file = "half-pipe.stl" }'))
    runs = {}
    for name, case in (("analytic", os.path.join(source, "tests", "data", "tiny-chute.toml")),
                       ("stl", mesh_case)):
        out = os.path.join(work, name)
        r = subprocess.run([talus, "run", case, "--out", out, "--quiet", "--no-figures"],
                           capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, (name, r.stdout, r.stderr)
        with open(os.path.join(out, "summary.json")) as f:
            assert json.load(f)["particles"]["balanced"], name
        runs[name] = out
    table = subprocess.run([py, os.path.join(source, "tools", "chute_compare.py"), runs["analytic"],
                            runs["stl"]], capture_output=True, text=True, check=True).stdout
    print(table)
    fig = json.loads(subprocess.run([py, os.path.join(source, "tools", "chute_compare.py"),
                                     runs["analytic"], runs["stl"], "--json"],
                                    capture_output=True, text=True, check=True).stdout)
    a, b = fig[runs["analytic"]], fig[runs["stl"]]
    for key in ("fill", "t10", "t50", "t90", "exit_speed"):
        assert abs(b[key] / a[key] - 1.0) < 0.02, (key, a[key], b[key])
    # A mesh whose section at the gate is not one line from rim to rim: a closed tube.
    tube = os.path.join(work, "tube.stl")
    with open(tube, "w") as f:
        f.write("solid tube\n")
        import math
        ring = [(0.04 * math.sin(2 * math.pi * k / 16), 0.04 - 0.04 * math.cos(2 * math.pi * k / 16))
                for k in range(16)]
        for k in range(16):
            (y0, z0), (y1, z1) = ring[k], ring[(k + 1) % 16]
            for tri in (((0, y0, z0), (0.4, y0, z0), (0.4, y1, z1)),
                        ((0, y0, z0), (0.4, y1, z1), (0, y1, z1))):
                f.write("facet normal 0 0 0\nouter loop\n")
                for p in tri:
                    f.write("vertex %r %r %r\n" % p)
                f.write("endloop\nendfacet\n")
        f.write("endsolid tube\n")
    bad = os.path.join(work, "tube-chute.toml")
    with open(bad, "w") as f:
        f.write(text.replace(analytic, 'mesh = { file = "tube.stl" }'))
    r = subprocess.run([talus, "check", bad], capture_output=True, text=True)
    assert r.returncode != 0, r.stdout
    assert "chute.mesh" in r.stderr and "tube.stl" in r.stderr and "closed loop" in r.stderr, \
        r.stderr
    print("ok")


if __name__ == "__main__":
    main()
