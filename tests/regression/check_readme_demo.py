#!/usr/bin/python3
"""The README's demo output is the demo's: `make demo`'s run of examples/paper-chute.toml is
made here (one thread, as the demo) and every line of the README's block between the
demo-output markers must be one of its lines, in order ("..." stands for lines left out). When
the engine's results change, the block is to be updated from the run's output printed here.

Usage: check_readme_demo.py TALUS README WORKDIR"""

import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CASE = os.path.join(HERE, "..", "..", "examples", "paper-chute.toml")


def readme_block(path):
    lines = open(path, encoding="utf-8").read().splitlines()
    begin = lines.index("<!-- demo-output: begin -->")
    end = lines.index("<!-- demo-output: end -->")
    block = [l for l in lines[begin + 1:end] if not l.startswith("```")]
    assert block, "the README's demo block is empty"
    return block


def main():
    talus, readme, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    r = subprocess.run([talus, "run", CASE, "--out", work, "--no-figures", "--threads", "1"],
                       capture_output=True, text=True, timeout=1200)
    assert r.returncode == 0, (r.returncode, r.stderr)
    out = r.stdout.splitlines()
    at = 0
    for line in readme_block(readme):
        if line.strip() == "...":
            continue
        try:
            at = out.index(line, at) + 1
        except ValueError:
            sys.exit(f"README.md's demo block says\n  {line}\nwhich the demo no longer prints "
                     f"(in this order). The demo prints:\n" + "\n".join(out))
    print(f"readme: the demo block's lines are the demo's ({len(out)} lines printed)")


if __name__ == "__main__":
    main()
