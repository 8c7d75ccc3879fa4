#!/usr/bin/env bash
# Ranks against threads on this machine (docs/scaling.md): the dense periodic case (reference
# case 1) on 1 rank x 1 thread, 1 rank x 2 threads and 2 ranks x 1 thread, and weak scaling
# (the same bed twice as long along x on 2 ranks against the case on 1 rank), ROUNDS rounds
# with the configurations alternating, medians printed; then the fixed-step paper chute on the
# first three, CHUTE_ROUNDS rounds. Needs a build with MPI.
#   [CHUTE_ROUNDS=N] bench/mpi_scaling.sh [ROUNDS] [END_TIME]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=${1:-3}
end=${2:-0.1}
talus=$PWD/build/release/app/talus
out=$PWD/out/bench/mpi
mkdir -p "$out"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# The bed twice as long: each bead and the base copied one box length along x.
/usr/bin/python3 - "$PWD/../shared/bench/dense-periodic-initial.dump.gz" "$out/wide.dump" <<'PY'
import gzip, sys
lines = gzip.open(sys.argv[1], "rt").read().splitlines()
n = int(lines[3]); lo, hi = map(float, lines[5].split())
head = lines[:9]; atoms = [l.split() for l in lines[9:9 + n]]
head[3] = str(2 * n); head[5] = f"{lo} {lo + 2 * (hi - lo)}"
rows = [" ".join(a) for a in atoms]
for a in atoms:
    b = list(a); b[0] = str(int(a[0]) + n); b[2] = repr(float(a[2]) + (hi - lo)); rows.append(" ".join(b))
open(sys.argv[2], "w").write("\n".join(head + rows) + "\n")
PY
sed "s|../../shared/bench/dense-periodic-initial.dump.gz|$out/wide.dump|" bench/dense-periodic.toml > "$out/wide.toml"
cp bench/dense-periodic.toml "$out/dense.toml"
sed -i "s|../../shared/bench/|$PWD/../shared/bench/|" "$out/dense.toml"

run() {  # label, ranks, threads, case
  local label=$1 ranks=$2 threads=$3 case=$4
  local cmd=("$talus" run "$case" --out "$out/$label" --overwrite --quiet --threads "$threads"
             --set "simulation.end_time=$end")
  if [ "$ranks" -gt 1 ]; then
    mpirun --oversubscribe -np "$ranks" -x OMP_NUM_THREADS="$threads" "${cmd[@]}"
  else
    OMP_NUM_THREADS=$threads "${cmd[@]}"
  fi
  /usr/bin/python3 -c "
import json; s = json.load(open('$out/$label/summary.json'))
r = s.get('ranks', {})
print('$label', round(s['wall_time'], 3), '%.4g' % s['particle_steps_per_second'],
      round(r.get('imbalance', 1.0), 3), round(s['phase_seconds']['communicate'], 3))" >> "$out/times.txt"
}
: > "$out/times.txt"
for round in $(seq "$rounds"); do
  run 1x1 1 1 "$out/dense.toml"
  run 1x2 1 2 "$out/dense.toml"
  run 2x1 2 1 "$out/dense.toml"
  run 2x1-wide 2 1 "$out/wide.toml"
done
# The fixed-step paper chute (5,000 beads, 100,000 settling and 200,000 flow steps) with
# CHUTE_ROUNDS rounds (default 0: it takes a minute a run).
end=2.0
for round in $(seq "${CHUTE_ROUNDS:-0}"); do
  run chute-1x1 1 1 "$PWD/bench/paper-chute-fixed.toml"
  run chute-1x2 1 2 "$PWD/bench/paper-chute-fixed.toml"
  run chute-2x1 2 1 "$PWD/bench/paper-chute-fixed.toml"
done
/usr/bin/python3 - "$out/times.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
by = {}
for label, wall, pps, imb, comm in rows:
    by.setdefault(label, []).append((float(wall), float(pps), float(imb), float(comm)))
med = {k: statistics.median(w for w, *_ in v) for k, v in by.items()}
for k, v in by.items():
    print(f"{k:9s} wall {med[k]:7.2f} s (runs {', '.join(f'{w:.2f}' for w, *_ in v)}), "
          f"{statistics.median(p for _, p, _, _ in v):.3g} particle-steps/s, "
          f"imbalance {statistics.median(i for *_, i, _ in v):.3f}, "
          f"rank 0 communicating {statistics.median(c for *_, c in v):.2f} s")
print(f"2 threads: efficiency {med['1x1'] / (2 * med['1x2']):.3f}")
print(f"2 ranks:   efficiency {med['1x1'] / (2 * med['2x1']):.3f}")
print(f"2 ranks against 2 threads: {med['1x2'] / med['2x1']:.3f} times as fast")
print(f"weak scaling (2x the bed on 2 ranks against 1x on 1): {med['1x1'] / med['2x1-wide']:.3f}")
if "chute-1x1" in med:
    print(f"chute, 2 threads: efficiency {med['chute-1x1'] / (2 * med['chute-1x2']):.3f}")
    print(f"chute, 2 ranks:   efficiency {med['chute-1x1'] / (2 * med['chute-2x1']):.3f}")
    print(f"chute, 2 ranks against 2 threads: {med['chute-1x2'] / med['chute-2x1']:.3f} times as fast")
PY
