#!/usr/bin/python3
"""Every kind of bad input the reliability issue lists, as a user would make it: each is
refused before anything runs (exit 2, no output folder), with a message naming the file, the
line where there is one, the key and what is allowed. Prints the table of what was tried and
what Talus said.

Usage: check_bad_inputs.py TALUS WORKDIR"""

import os
import random
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
with open(os.path.join(HERE, "..", "data", "tiny-chute.toml")) as f:
    CHUTE = f.read()
# Two glass beads in free space: the smallest valid plain case.
with open(os.path.join(HERE, "..", "data", "two-beads.toml")) as f:
    PLAIN = f.read()
with open(os.path.join(HERE, "..", "data", "tiny-periodic.toml")) as f:
    PERIODIC = f.read()
FIELDS = '\n[[fields]]\nname = "depth"\nspacing = 0.0005\nkernel = { width = 0.001 }\n'


def sub(text, old, new):
    assert old in text, old
    return text.replace(old, new, 1)


def garbage():
    r = random.Random(3)
    return bytes(r.randrange(256) for _ in range(300))


# (what, case text or bytes, command, the parts the message must hold)
CASES = [
    ("periodic chute with a gate", sub(PERIODIC, "periodic = true", "periodic = true\ngate = 0.01"),
     "check", ["chute.gate", "a periodic chute has no gate"]),
    ("periodic chute with bins", PERIODIC + "\n[collection]\npartitions = 3\n", "check",
     ["collection", "no exit to collect at"]),
    ("flat section, not periodic", sub(PERIODIC, "periodic = true\n", ""), "check",
     ["chute.cross_section.shape", "chute.periodic = true"]),
    ("fraction of a flat section", sub(PERIODIC, "depth = 0.02", "fraction = 0.4"), "check",
     ["fill.fraction", "no depth"]),
    ("period shorter than 3 cut-offs", sub(PERIODIC, "length = 0.03", "length = 0.005"), "check",
     ["chute.length", "at least"]),
    ("fields coarser than their kernel", PERIODIC + sub(FIELDS, "spacing = 0.0005", "spacing = 0.002"),
     "check", ["fields[0].spacing", "at most the kernel width"]),
    ("fields of an unknown kernel", PERIODIC + sub(FIELDS, "{ width", '{ shape = "box", width'), "check",
     ["fields[0].kernel.shape", "gaussian"]),
    ("fields over a wrong axis", PERIODIC + FIELDS + 'axes = ["s"]\n', "check", ["fields[0].axes"]),
    ("fields of a plain case", PLAIN + FIELDS, "check", ["fields[0].name", "[chute]"]),
    ("unknown key", sub(PLAIN, "end_time", "end_tme"), "check",
     ["bad.toml:3", "unknown key 'simulation.end_tme'", "did you mean 'end_time'"]),
    ("unknown table", PLAIN + "\n[solver]\nx = 1\n", "check", ["unknown key 'solver'"]),
    ("wrong type", sub(PLAIN, "time_step = 1e-5", 'time_step = "small"'), "check",
     ["bad.toml:2", "simulation.time_step", "must be a number"]),
    ("wrong array length", sub(PLAIN, "position = [0.0, 0.0, 0.01]", "position = [0.0, 0.01]"),
     "check", ["bad.toml:19", "particles[0].position", "three numbers"]),
    ("missing required value", sub(PLAIN, "density = 2500.0\n", ""), "check",
     ["materials[0].density"]),
    ("missing contact pair", sub(PLAIN, 'between = ["glass", "glass"]', 'between = ["glass", "steel"]'),
     "check", ["contacts[0].between", "steel"]),
    ("physically invalid value", sub(PLAIN, "poisson_ratio = 0.45", "poisson_ratio = 0.7"), "check",
     ["bad.toml:9", "materials[0].poisson_ratio", "(-1, 0.5)"]),
    ("not a number", sub(PLAIN, "youngs_modulus = 5e6", "youngs_modulus = nan"), "check",
     ["materials[0].youngs_modulus"]),
    ("overlapping particles", sub(PLAIN, "position = [0.003, 0.0, 0.01]", "position = [0.001, 0.0, 0.01]"),
     "check", ["particles[1]", "overlap", "particles[0]"]),
    ("dt too large", sub(PLAIN, "time_step = 1e-5", "time_step = 1e-3"), "check",
     ["bad.toml:2", "simulation.time_step", "cannot resolve a contact", "at least 5 needed"]),
    ("gate outside the chute", sub(CHUTE, "gate = 0.15", "gate = 0.5"), "check",
     ["chute.gate", "0.4"]),
    ("bins that overlap", sub(CHUTE, "partitions = 3", "partitions = 3\nwalls = [0.02, 0.01]"), "check",
     ["collection.walls", "may not overlap"]),
    ("monitor outside the chute", sub(CHUTE, "position = 0.25", "position = 0.9"), "check",
     ["monitors[0].position", "inside the chute"]),
    ("fractions not summing to 1", sub(CHUTE, "volume_fraction = 0.7", "volume_fraction = 0.6"),
     "check", ["fill.species", "add up to 0.9", "not 1"]),
    ("fill that does not fit", sub(CHUTE, "fraction = 0.4", "count = 40000"), "check",
     ["[fill] does not fit behind the gate"]),
    ("fill beyond the memory", sub(CHUTE, "fraction = 0.4", "count = 1000000000"), "check",
     ["[fill] of 1e+09 particles needs about", "GB available"]),
    ("fill and inflow both", CHUTE + '\n[inflow]\nposition = 0.05\nmass_rate = 0.1\nduration = 1.0\n',
     "check", ["a chute is filled behind the gate ([fill]) or fed ([inflow]), not both"]),
    ("checkpoint keep 1", PLAIN + "\n[checkpoint]\nkeep = 1\n", "check", ["checkpoint.keep", "2 to 100"]),
    ("particle outside the domain", sub(PLAIN, "end_time = 1e-4", "end_time = 1e-4\ndomain = { lo = [-0.1, -0.1, -0.1], hi = [0.002, 0.1, 0.1] }"),
     "check", ["particles[1].position", "outside simulation.domain"]),
    ("TOML syntax error", sub(PLAIN, "density = 2500.0", "density = = 2500.0"), "check",
     ["bad.toml:7"]),
    ("empty file", "", "check", ["[simulation]"]),
    ("binary garbage", garbage(), "check", ["bad.toml"]),
]


def main():
    talus, work = sys.argv[1:3]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    path = os.path.join(work, "bad.toml")
    rows = []
    for what, text, command, parts in CASES:
        with open(path, "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode())
        out = os.path.join(work, "out")
        args = [talus, command, path] + (["--out", out, "--quiet", "--no-figures"] if command == "run" else [])
        r = subprocess.run(args, capture_output=True, text=True, errors="replace", timeout=300)
        msg = r.stderr.strip()
        assert r.returncode == 2, (what, r.returncode, msg)
        for p in parts:
            assert p in msg, f"{what}: the message lacks {p!r}: {msg}"
        if command == "run":
            assert not os.path.exists(os.path.join(out, "summary.json")), what
        rows.append((what, msg.splitlines()[0][:160]))
    for what, msg in rows:
        print(f"| {what} | `{msg}` |")
    print(f"bad inputs: {len(rows)} kinds refused with the key and what is allowed")


if __name__ == "__main__":
    main()
