#!/usr/bin/python3
"""Every example case is checked and runs a few steps, so that none can rot."""

import glob
import json
import os
import shutil
import subprocess
import sys
import tomllib


def main():
    talus, examples, out = sys.argv[1:4]
    shutil.rmtree(out, ignore_errors=True)  # a run is refused a folder with another's results
    cases = sorted(glob.glob(os.path.join(examples, "**", "*.toml"), recursive=True))
    assert cases, f"no examples in {examples}"
    sweeps = [c for c in cases if os.sep + "sweeps" + os.sep in c]
    cases = [c for c in cases if c not in sweeps]
    for sweep in sweeps:
        r = subprocess.run([talus, "sweep", "--dry-run", sweep], capture_output=True, text=True)
        assert r.returncode == 0, (sweep, r.stdout, r.stderr)
        print(f"{sweep}: {r.stdout.strip().splitlines()[-1]}")
    for case in cases:
        name = os.path.splitext(os.path.relpath(case, examples))[0].replace(os.sep, "_")
        subprocess.run([talus, "check", case], check=True, stdout=subprocess.DEVNULL)
        dest = os.path.join(out, name)
        dt = float(subprocess.run([talus, "check", case], check=True, capture_output=True,
                                  text=True).stdout.split("time step ")[1].split(" s")[0])
        with open(case, "rb") as f:
            spec = tomllib.load(f)
        # An inflow, or an insertion at a rate, needs a few hundred steps before its first
        # whole particle is due.
        rate = "inflow" in spec or any("rate" in i for i in spec.get("insert", []))
        steps = 300 if rate else 20
        extra = []
        if "fill" in spec:  # settle for a few steps only
            extra = ["--set", f"fill.settle.time={5 * dt!r}"]
        subprocess.run([talus, "run", case, "--out", dest, "--quiet",
                        "--set", f"simulation.end_time={steps * dt!r}", *extra], check=True)
        with open(os.path.join(dest, "summary.json")) as f:
            summary = json.load(f)
        flow_steps = summary["flow"]["steps"] if "chute" in spec else summary["steps"]
        assert flow_steps == steps, (case, flow_steps)
        if "chute" in spec:
            p = summary["particles"]
            assert p["balanced"], (case, p)
            periodic = spec["chute"].get("periodic", False)  # no exit: no bins
            for name in ["chute.vtp"] if periodic else ["bins.csv", "exit.csv", "discharge.csv", "chute.vtp"]:
                assert os.path.getsize(os.path.join(dest, name)) > 0, (case, name)
        assert summary["particle_steps_per_second"] > 0, case
        print(f"{case}: {steps} steps ok")


if __name__ == "__main__":
    main()
