#!/usr/bin/python3
"""A rotating drum segregates radially (issue 23): examples/rotating-drum.toml made small (a
drum of 30 mm, 315 beads of tests/data/small-drum.dump, half 2 mm and half 3 mm by volume,
well mixed) turning at 2.56 rad/s (Froude number 0.01, the rolling regime) for 1.5 turns.

As in experiments since Nityanand, Manley and Henein (1986) and Cantelaub and Bideau (1995),
the small beads gather in the core of the bed's circulation: after the first turn their mean
distance from the bed's centroid is below the large beads' by more than 10 % (core index
(r_large - r_small) / (r_large + r_small) above 0.05, from about 0 before the drum turns), and
so is their mean distance from the drum's axis. The bed's free surface stands at a dynamic
angle of repose between 20 and 35 degrees (frictional glass spheres, mu = 0.3, no rolling
friction), the report reads it, and the VTK series shows the drum turning (walls.pvd).

Usage: check_rotating_drum.py TALUS SOURCE_DIR WORKDIR"""

import csv
import os
import shutil
import subprocess
import sys


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    case = os.path.join(source, "examples", "rotating-drum.toml")
    args = [talus, "run", case, "--out", work, "--quiet"]
    for s in ["simulation.end_time=4.0", "walls.0.radius=0.015",
              "walls.0.motion.angular_velocity=2.56", "walls.0.motion.start=0.3",
              "initial_state.file=../tests/data/small-drum.dump", "output.vtk.every=5000"]:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    report = subprocess.run(
        ["/usr/bin/python3", os.path.join(source, "tools", "drum_report.py"), work,
         "--start", "0.3", "--omega", "2.56"], capture_output=True, text=True, timeout=300)
    assert report.returncode == 0, (report.stdout, report.stderr)
    print(report.stdout)
    with open(os.path.join(work, "drum.csv"), newline="") as f:
        rows = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    before = [r for r in rows if r["time"] <= 0.3 and r["time"] >= 0.2]
    late = [r for r in rows if r["turns"] >= 1.0]
    assert before and late, rows
    mean = lambda rs, k: sum(r[k] for r in rs) / len(rs)
    assert abs(mean(before, "core_index")) < 0.04, before
    core = mean(late, "core_index")
    assert core > 0.05, f"core index {core:.3f} after a turn: the small beads did not gather"
    assert mean(late, "r_axis_small") < mean(late, "r_axis_large"), late
    repose = mean(late, "angle_deg")
    assert 20.0 < repose < 35.0, f"dynamic angle of repose {repose:.1f} degrees"
    for name in ("drum.png", "drum.svg"):
        assert os.path.getsize(os.path.join(work, name)) > 0, name
    # The drum in the VTK series, turning: a walls file at every snapshot, its first vertex
    # carried round the axis by Omega t.
    import xml.etree.ElementTree as ET
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    walls = [(float(d.get("timestep")), d.get("file"))
             for d in ET.parse(os.path.join(work, "walls.pvd")).getroot().iter("DataSet")]
    particles = list(ET.parse(os.path.join(work, "particles.pvd")).getroot().iter("DataSet"))
    assert len(walls) == len(particles), (len(walls), len(particles))
    import math
    angle = []
    for t, name in (walls[0], walls[-1]):
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(work, name))
        reader.Update()
        p = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
        angle.append(math.atan2(p[0][2], p[0][1]))
    want = 2.56 * (walls[-1][0] - 0.3)
    diff = (angle[1] - angle[0] - want + math.pi) % (2 * math.pi) - math.pi
    assert abs(diff) < 1e-6, (angle, want)
    # The drum carries the bed: over the last turn its load (walls.csv) is the beads' weight,
    # and its torque about the axis is that of their weight, -M g y_com (the bed held up the
    # rising side), both in the mean.
    with open(os.path.join(work, "walls.csv"), newline="") as f:
        loads = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(work, particles[-1].get("file")))
    reader.Update()
    radius = vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("radius"))
    mass = float((2500.0 * 4.0 / 3.0 * math.pi * radius ** 3).sum())
    late_loads = [l for l in loads if l["time"] >= 0.3 + 2 * math.pi / 2.56]
    fz = sum(l["drum_fz"] for l in late_loads) / len(late_loads)
    assert abs(fz / (-mass * 9.81) - 1.0) < 0.02, (fz, mass)
    ycom = []
    for d in particles:
        if float(d.get("timestep")) < 0.3 + 2 * math.pi / 2.56:
            continue
        reader.SetFileName(os.path.join(work, d.get("file")))
        reader.Update()
        p = vtk_to_numpy(reader.GetOutput().GetPoints().GetData())
        r = vtk_to_numpy(reader.GetOutput().GetPointData().GetArray("radius"))
        ycom.append(float((p[:, 1] * r ** 3).sum() / (r ** 3).sum()))
    tx = sum(l["drum_tx"] for l in late_loads) / len(late_loads)
    want = -mass * 9.81 * sum(ycom) / len(ycom)
    assert abs(tx / want - 1.0) < 0.05, (tx, want)
    print(f"drum load {fz:.4f} N (weight {mass * 9.81:.4f} N), torque {tx:.3e} N m "
          f"(-M g y_com {want:.3e} N m)")
    print(f"core index {core:.3f}, dynamic angle of repose {repose:.1f} deg: ok")


if __name__ == "__main__":
    main()
