#!/usr/bin/python3
"""The Brazil-nut effect in a vibrated bed (issue 23): examples/vibrated-bed.toml, a 10 mm
glass bead under a 30 mm bed of 3 mm glass beads in a cylinder shaken with its floor at 15 Hz.

1. At Gamma = A (2 pi f)^2 / g = 3.0 for 31 cycles the intruder climbs: its depth below the
   bed's surface falls by more than 3 small diameters, at more than 0.15 mm a cycle over the
   middle of the climb (tools/brazil_nut_report.py). Knight, Jaeger and Nagel (1993) saw it
   rise at a steady speed with the convection roll the walls drive; the full example reaches
   the surface after about 70 cycles and stays there.
2. At Gamma = 0.6 the bed never leaves the floor (the floor's downward acceleration stays
   below g), nothing rearranges, and the intruder stays put: its depth changes by less than
   0.3 small diameters over 15 cycles.

Usage: check_brazil_nut.py TALUS SOURCE_DIR WORKDIR"""

import json
import os
import shutil
import subprocess
import sys


def shaken(talus, source, out, amplitude, end_time):
    args = [talus, "run", os.path.join(source, "examples", "vibrated-bed.toml"), "--out", out,
            "--quiet", "--no-figures", "--set", f"simulation.end_time={end_time}"]
    for w in (0, 1):
        args += ["--set", f"walls.{w}.motion.amplitude={amplitude}"]
    r = subprocess.run(args, capture_output=True, text=True, timeout=900)
    assert r.returncode == 0, (r.returncode, r.stdout, r.stderr)
    r = subprocess.run(["/usr/bin/python3", os.path.join(source, "tools", "brazil_nut_report.py"),
                        out, "--json", "--no-figure"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, (r.stdout, r.stderr)
    return json.loads(r.stdout)


def main():
    talus, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    up = shaken(talus, source, os.path.join(work, "gamma-3"), 0.00331, 2.6)
    fall = up["start_depth_d"] - up["end_depth_d"]
    print(f"Gamma {up['gamma']:.2f}: depth {up['start_depth_d']:.2f} to {up['end_depth_d']:.2f} "
          f"small diameters in {up['cycles']:.0f} cycles, "
          f"{1e3 * up['rise_per_cycle_m']:.3f} mm a cycle")
    assert abs(up["gamma"] - 3.0) < 0.01, up
    assert fall > 3.0, up
    assert up["rise_per_cycle_m"] > 0.15e-3, up
    still = shaken(talus, source, os.path.join(work, "gamma-0.6"), 0.00066, 1.5)
    moved = still["start_depth_d"] - still["end_depth_d"]
    print(f"Gamma {still['gamma']:.2f}: depth {still['start_depth_d']:.3f} to "
          f"{still['end_depth_d']:.3f} small diameters in {still['cycles']:.0f} cycles")
    assert abs(still["gamma"] - 0.6) < 0.01, still
    assert abs(moved) < 0.3, still


if __name__ == "__main__":
    main()
