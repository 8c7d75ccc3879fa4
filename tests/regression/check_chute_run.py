#!/usr/bin/python3
"""A tiny chute run end to end, as a user runs it: the summary's keys, exact particle
accounting, the fill fraction reached, phi and S recomputed by hand from bins.csv, the CSV
columns, and the figures and chute geometry written. A second run takes the other paths:
a V section, a fill by count, ballistic bins with given partition walls."""

import csv
import json
import math
import os
import shutil
import xml.etree.ElementTree as ET
import subprocess
import sys

from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def run(talus, case, out, *sets):
    args = [talus, "run", case, "--out", out, "--quiet", "--threads", "1"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def check_bins(out, summary):
    """phi per bin (paper Eq. 1) and S (Eq. 2) over the bins that hold beads, from the
    counts, by hand."""
    species = {s["label"]: s["diameter"] for s in summary["species"]}
    small = summary["small_species"]
    phi_bar = summary["fill"]["phi_bar"]
    for method in ("layers", "ballistic"):
        table = [r for r in rows(os.path.join(out, "bins.csv")) if r["method"] == method]
        phis = []
        for r in table:
            vol = {lab: int(r[f"count_{lab}"]) * d ** 3 for lab, d in species.items()}
            if not sum(vol.values()):  # no composition: no data, not zero
                assert r["phi"] == "nan", (method, r)
                continue
            phi = vol[small] / sum(vol.values())
            assert abs(phi - float(r["phi"])) < 1e-5, (method, r, phi)
            if sum(vol.values()):  # an empty bin has no composition and is left out of S
                phis.append(phi)
        s = math.sqrt(sum((p - phi_bar) ** 2 for p in phis) / len(phis))
        got = summary["collection_methods"][method]["segregation_intensity"]
        assert abs(s - got) < 1e-5, (method, s, got)
    chosen = summary["method"]
    assert summary["segregation_intensity"] == summary["collection_methods"][chosen]["segregation_intensity"]


def check_accounting(summary):
    p = summary["particles"]
    assert p["inserted"] == p["in_chute"] + p["collected"] + p["escaped"], p
    assert p["balanced"] and p["escaped"] == 0, p
    assert p["collected"] > 0.95 * p["inserted"], p
    bins = summary["bins"]
    assert sum(sum(b["counts"].values()) for b in bins) == p["collected"], (bins, p)


def main():
    talus, case, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)  # a run is refused a folder with another's results

    # 1. The case as written: semicircle, f = 0.4, layers.
    a = os.path.join(out, "semicircle")
    s = run(talus, case, a)
    for key in ("segregation_intensity", "bins", "fill", "particles", "particle_steps_per_second", "wall_time"):
        assert key in s, key
    for key in ("target_fraction", "achieved_fraction", "mass", "count"):
        assert key in s["fill"], key
    for key in ("inserted", "in_chute", "collected", "escaped"):
        assert key in s["particles"], key
    assert [b["index"] for b in s["bins"]] == [1, 2, 3]
    assert abs(s["fill"]["achieved_fraction"] - 0.4) <= 0.03, s["fill"]
    assert s["emptied"], "the tiny chute empties well before its end time"
    assert s["particle_steps_per_second"] > 0 and s["dt_over_rayleigh_time"] < 0.2
    check_accounting(s)
    check_bins(a, s)

    exits = rows(os.path.join(a, "exit.csv"))
    assert len(exits) == s["particles"]["collected"]
    assert list(exits[0].keys()) == ["time", "id", "species", "mass", "s", "t", "n", "vs", "vt", "vn", "height"]
    assert all(abs(float(e["s"]) - 0.4) < 1e-9 for e in exits), "exits are recorded on the exit plane"
    assert all(float(e["vs"]) > 0 for e in exits)
    discharge = rows(os.path.join(a, "discharge.csv"))
    total = sum(b["mass"] for b in s["bins"])
    assert abs(float(discharge[-1]["mass_out"]) - total) < 1e-9, (discharge[-1], total)
    mon = rows(os.path.join(a, "monitor_1.csv"))
    assert "phi" in mon[0] and "vs_glass_2mm" in mon[0] and "count_glass_3mm" in mon[0], mon[0].keys()
    assert max(int(m["count_glass_3mm"]) for m in mon) > 0, "the flow passes the monitor"
    for fig in ("bins.png", "monitors.png", "discharge.png"):
        path = os.path.join(a, fig)
        assert os.path.getsize(path) > 10000, fig
        with open(path, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n", fig
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(a, "chute.vtp"))
    reader.Update()
    assert reader.GetOutput().GetNumberOfPolys() > 1000

    # 2. Another section, fill by count, ballistic with given walls.
    b = os.path.join(out, "vee")
    os.makedirs(b, exist_ok=True)
    with open(case) as f:
        text = f.read()
    assert "fraction = 0.4" in text
    by_count = os.path.join(b, "by-count.toml")
    with open(by_count, "w") as f:
        f.write(text.replace("fraction = 0.4", "count = 300"))
    s = run(talus, by_count, b, 'chute.cross_section={shape="v",half_angle_deg=45.0,height=0.04}',
            'collection.method="ballistic"', "collection.walls=[0.05,0.1]", "output.vtk.every=2000")
    # One time origin, the release: the VTK series' settling snapshots are at negative times,
    # its last at the end of the flow, as exit.csv's and the monitors' times count.
    pvd = ET.parse(os.path.join(b, "particles.pvd")).getroot()
    times = [float(d.get("timestep")) for d in pvd.iter("DataSet")]
    assert abs(times[0] + s["fill"]["settle_time"]) < 1e-9, (times[0], s["fill"])
    assert abs(times[-1] - s["flow_time"]) < 1e-9, (times[-1], s["flow_time"])
    exits = rows(os.path.join(b, "exit.csv"))
    assert 0 < min(float(e["time"]) for e in exits) <= max(float(e["time"]) for e in exits) <= times[-1]
    # The series of segregation and energy, every 0.01 s from the release.
    seg = rows(os.path.join(b, "segregation.csv"))
    assert list(seg[0].keys()) == ["time", "com_glass_2mm", "com_glass_3mm", "separation", "lacey"], seg[0]
    assert abs(float(seg[0]["time"])) < 1e-4 and abs(float(seg[1]["time"]) - 0.01) < 1e-4, seg[:2]
    first = seg[0]
    assert float(first["com_glass_2mm"]) > 0 and float(first["com_glass_3mm"]) > 0, first
    assert abs(float(first["separation"]) - abs(float(first["com_glass_3mm"]) - float(first["com_glass_2mm"]))) < 1e-9
    energy = rows(os.path.join(b, "energy.csv"))
    assert len(energy) == len(seg) and float(energy[5]["translational"]) > 0, energy[:6]
    assert s["fill"]["count"] == 300 and "target_fraction" not in s["fill"], s["fill"]
    assert s["method"] == "ballistic" and s["walls"] == [0.05, 0.1] and s["walls_from"] == "case file"
    check_accounting(s)
    check_bins(b, s)
    print(f"tiny chute: f = {s['fill']['achieved_fraction']:.3f} (V, 300 beads), accounting and bins ok")


if __name__ == "__main__":
    main()
