#!/usr/bin/python3
"""The folders of src/talus form layers in one order (docs/architecture.md): a file may include
its own folder and the folders before it, never one after it. A folder not in the order, or an
include of a later folder, fails the test with the file and line."""

import os
import re
import sys

# The order, lowest first. A new folder is added here, where it belongs.
LAYERS = ["core", "state", "geometry", "io", "neighbor", "contact", "integrate", "engine",
          "insert", "measure", "output", "chute", "config", "run", "sweep"]

INCLUDE = re.compile(r'^\s*#\s*include\s+"talus/([^/"]+)/', re.M)


def violations(src):
    rank = {name: i for i, name in enumerate(LAYERS)}
    found = []
    for folder in sorted(os.listdir(src)):
        if not os.path.isdir(os.path.join(src, folder)):
            continue
        if folder not in rank:
            found.append(f"{src}/{folder}: a folder that is not in the layer order")
            continue
        for dirpath, _, files in os.walk(os.path.join(src, folder)):
            for name in sorted(files):
                path = os.path.join(dirpath, name)
                text = open(path, encoding="utf-8", errors="replace").read()
                for m in INCLUDE.finditer(text):
                    target = m.group(1)
                    line = text.count("\n", 0, m.start()) + 1
                    if target not in rank:
                        found.append(f"{path}:{line}: includes talus/{target}/, not a layer")
                    elif rank[target] > rank[folder]:
                        found.append(f"{path}:{line}: {folder}/ includes {target}/, a later layer")
    return found


def main():
    src = sys.argv[1]
    found = violations(src)
    for v in found:
        print(v)
    if found:
        print(f"{len(found)} include(s) break the layer order: " + " -> ".join(LAYERS))
        return 1
    print(f"layers hold: {' -> '.join(LAYERS)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
