#!/usr/bin/python3
"""Every example case is checked and runs a few steps, so that none can rot."""

import glob
import json
import os
import subprocess
import sys


def main():
    talus, examples, out = sys.argv[1:4]
    cases = sorted(glob.glob(os.path.join(examples, "**", "*.toml"), recursive=True))
    assert cases, f"no examples in {examples}"
    for case in cases:
        name = os.path.splitext(os.path.relpath(case, examples))[0].replace(os.sep, "_")
        subprocess.run([talus, "check", case], check=True, stdout=subprocess.DEVNULL)
        dest = os.path.join(out, name)
        steps = 20
        dt = float(subprocess.run([talus, "check", case], check=True, capture_output=True,
                                  text=True).stdout.split("time step ")[1].split(" s")[0])
        subprocess.run([talus, "run", case, "--out", dest, "--quiet",
                        "--set", f"simulation.end_time={steps * dt!r}"], check=True)
        with open(os.path.join(dest, "summary.json")) as f:
            summary = json.load(f)
        assert summary["steps"] == steps, (case, summary["steps"])
        assert summary["particle_steps_per_second"] > 0, case
        print(f"{case}: {steps} steps ok")


if __name__ == "__main__":
    main()
