#!/usr/bin/python3
"""Beads in and out (issue 24), as a user meets them.

1. A flat-bottomed silo discharges at Beverloo's rate: examples/silo.toml made smaller (a
   silo of 60 mm, 3,600 beads of 4 mm, the orifice D = 24 mm = 6 d opened at 0.4 s, 0.5 s of
   discharge). tools/silo_report.py measures the bed's bulk density as the gate opens and the
   outlet's steady rate; the rate must lie within the band W = C rho_b sqrt(g) (D - k d)^2.5,
   C 0.55 to 0.65 and k 1.3 to 1.6 (Beverloo, Leniger & van de Velde 1961). Every bead is
   accounted for (initial + inserted = final + taken out), the outlet's file holds a record for
   each bead taken out, and the sensor at the orifice counts at least as many as the outlet
   took out (the rest are in flight between them).
2. A conical hopper from an STL file (tools/hopper_stl.py, the cone of half-angle 60 degrees
   from the vertical, the same orifice, silo and beads) discharges at the silo's rate to within
   10 %, inside the same band: Rose and Tanaka (1956) find a cone raises the rate only when
   steeper than the stagnant zone's boundary, about 35 degrees from the horizontal.
3. A stream poured at a rate (tests/data/pour.toml: two species, one a lognormal size
   distribution) puts in the mass due, each species to within half a bead; a sensor and an
   outlet below it count every bead; and a run taken to 0.15 s and then resumed to its end
   writes the same outlet_1.csv and sensors.csv, bit for bit, as a run never stopped.

Usage: check_silo.py TALUS SOURCE_DIR WORKDIR"""

import csv
import filecmp
import json
import math
import os
import shutil
import subprocess
import sys


def run(talus, case, out, *sets, resume=False):
    args = [talus, "run", case, "--quiet"] + (["--resume", out] if resume else ["--out", out])
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (args, r.returncode, r.stdout, r.stderr)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def accounted(summary):
    n = summary["particle_count"]
    assert n["initial"] + n["inserted"] == n["final"] + n["taken_out"], n
    return n


# The test's silo and hopper: 60 mm across, 3,600 beads, 0.5 s of discharge.
SMALL = ["simulation.end_time=0.9", "insert.0.count=3600", "insert.0.region.radius=0.028"]


def report(source, out, *extra):
    r = subprocess.run(["/usr/bin/python3", os.path.join(source, "tools", "silo_report.py"), out,
                        "--json", "--no-figure", *extra], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, (r.stdout, r.stderr)
    return json.loads(r.stdout)


def silo(talus, source, work):
    out = os.path.join(work, "silo")
    s = run(talus, os.path.join(source, "examples", "silo.toml"), out, *SMALL,
            "walls.0.radius=0.03")
    n = accounted(s)
    assert n["inserted"] == 3600, n
    with open(os.path.join(out, "outlet_1.csv")) as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == n["taken_out"] > 300, (len(rows), n)
    assert all(float(r["z"]) < -0.02 for r in rows)
    assert all(float(r["time"]) > 0.4 for r in rows), "a bead came through the closed gate"
    sensor = s["sensors"][0]["net_count"]["glass_4mm"]
    assert n["taken_out"] <= sensor <= n["taken_out"] + 100, (sensor, n)
    rep = report(source, out)
    print(f"silo: W = {rep['rate']:.4g} kg/s, Beverloo band {rep['beverloo_low']:.4g} to "
          f"{rep['beverloo_high']:.4g} kg/s, C = {rep['C_at_k_1.5']:.3f} at k = 1.5, packing "
          f"fraction {rep['packing_fraction']:.3f}")
    assert 0.55 < rep["packing_fraction"] < 0.64, rep
    assert rep["beverloo_low"] <= rep["rate"] <= rep["beverloo_high"], rep
    return out


def hopper(talus, source, work, silo_out):
    stl = os.path.join(work, "hopper-60mm.stl")
    subprocess.run(["/usr/bin/python3", os.path.join(source, "tools", "hopper_stl.py"), stl,
                    "--radius", "0.03"], check=True, capture_output=True)
    out = os.path.join(work, "hopper")
    accounted(run(talus, os.path.join(source, "examples", "hopper.toml"), out, *SMALL,
                  f"walls.0.file={json.dumps(stl)}"))
    rep = report(source, out, "--bulk-from", silo_out)
    ratio = rep["rate"] / rep["silo_rate"]
    print(f"hopper: W = {rep['rate']:.4g} kg/s, {ratio:.3f} of the silo's; C = "
          f"{rep['C_at_k_1.5']:.3f} at k = 1.5")
    assert rep["beverloo_low"] <= rep["rate"] <= rep["beverloo_high"], rep
    assert 0.9 < ratio < 1.1, rep


def pour(talus, source, work):
    case = os.path.join(source, "tests", "data", "pour.toml")
    whole = os.path.join(work, "pour")
    s = run(talus, case, whole, "simulation.end_time=0.35")
    n = accounted(s)
    assert n["final"] == 0 and n["taken_out"] == n["inserted"] > 500, n
    ins = s["insertion"][0]
    assert ins["finished"], ins
    assert abs(ins["mass_due"] - 0.05 * 0.2) < 1e-12, ins
    for sp in ins["species"]:
        d_max = 0.003 if sp["species"] == "glass_3mm" else 0.0028
        half = 0.5 * 2500 * math.pi / 6 * d_max**3
        assert abs(sp["mass"] - sp["mass_fraction"] * ins["mass_due"]) <= half, sp
    psd = next(sp for sp in ins["species"] if "class_bounds" in sp)
    for asked, got in zip(psd["class_share_asked"], psd["class_share_inserted"]):
        assert abs(asked - got) < 0.02, psd
    sensed = sum(s["sensors"][0]["net_count"].values())
    assert sensed == n["taken_out"], (sensed, n)
    # To 0.15 s, then on to the end from the checkpoint the first run ended with.
    part = os.path.join(work, "pour-resumed")
    run(talus, case, part, "simulation.end_time=0.15")
    s2 = run(talus, case, part, "simulation.end_time=0.35", resume=True)
    assert s2.get("resumed_from"), s2
    for name in ("outlet_1.csv", "sensors.csv"):
        assert filecmp.cmp(os.path.join(whole, name), os.path.join(part, name), shallow=False), name
    assert s2["insertion"] == s["insertion"] and s2["outlets"] == s["outlets"]
    print(f"pour: {n['inserted']} beads in, all out; resumed at 0.15 s, the same files")


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    pour(talus, source, work)
    hopper(talus, source, work, silo(talus, source, work))


if __name__ == "__main__":
    main()
