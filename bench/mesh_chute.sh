#!/usr/bin/env bash
# The fixed-step paper chute (bench/paper-chute-fixed.toml) with its half pipe analytic and as
# STL meshes of 3,328 facets (as LIGGGHTS ran it) and 20,000 facets, alternating, REPS times
# each (default 3), on one thread: the wall time, the wall and neighbour phases, and each
# mesh's median against the analytic chute's. LIGGGHTS took 272 s on this case
# (../shared/bench/README.md), 40-68 % of it in its mesh walls.
#
#   bench/mesh_chute.sh [REPS]
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-3}
talus=build/release/app/talus
work=out/bench/mesh-chute
mkdir -p "$work"
/usr/bin/python3 tools/half_pipe_stl.py "$work/half-pipe-3328.stl" --around 32 --along 52
/usr/bin/python3 tools/half_pipe_stl.py "$work/half-pipe-20000.stl" --around 100 --along 100
analytic='cross_section = { shape = "semicircle", radius = 0.075 }'
for n in 3328 20000; do
  sed "s|$analytic|mesh = { file = \"half-pipe-$n.stl\" }|" bench/paper-chute-fixed.toml \
    > "$work/paper-chute-fixed-$n.toml"
  grep -q "half-pipe-$n.stl" "$work/paper-chute-fixed-$n.toml"
done
cp bench/paper-chute-fixed.toml "$work/paper-chute-fixed-analytic.toml"
for r in $(seq "$reps"); do
  for kind in analytic 3328 20000; do
    "$talus" run "$work/paper-chute-fixed-$kind.toml" --out "$work/$kind-$r" --quiet \
      --no-figures --threads 1 --overwrite
  done
done
/usr/bin/python3 - "$work" "$reps" <<'PY'
import json, statistics, sys
work, reps = sys.argv[1], int(sys.argv[2])
runs = {k: [json.load(open(f"{work}/{k}-{r}/summary.json")) for r in range(1, reps + 1)]
        for k in ("analytic", "3328", "20000")}
med = lambda k, f: statistics.median(f(s) for s in runs[k])
base = med("analytic", lambda s: s["wall_time"])
print("| half pipe | wall time, s (median; runs) | wall forces, s | neighbour, s | pair forces, s | against analytic | against LIGGGHTS' 272 s |")
print("|---|---|---|---|---|---|---|")
for k in runs:
    t = med(k, lambda s: s["wall_time"])
    ph = lambda name: med(k, lambda s: s["phase_seconds"][name])
    each = ", ".join(f"{s['wall_time']:.1f}" for s in runs[k])
    print(f"| {k} | {t:.1f} ({each}) | {ph('wall_forces'):.1f} | {ph('neighbor'):.1f} | "
          f"{ph('pair_forces'):.1f} | {t / base:.2f}x | {272.0 / t:.1f}x faster |")
PY
