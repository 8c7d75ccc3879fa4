#!/usr/bin/env bash
# The cost of a 1:3 size distribution against one size (bench/psd-bed.toml): 6,000 beads all
# of 2 mm, and spread evenly by number over 1 to 3 mm, alternating, REPS times each (default 3)
# on one thread; the median particle-steps per second of each and their ratio.
#
#   bench/psd_cost.sh [REPS]
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-3}
talus=build/release/app/talus
work=out/bench/psd-cost
mkdir -p "$work"
sed 's|^diameter = 0.002$|distribution = "uniform"\nbasis = "number"\nmin = 0.001\nmax = 0.003|' \
  bench/psd-bed.toml > "$work/psd-bed-psd.toml"
grep -q uniform "$work/psd-bed-psd.toml"
for r in $(seq "$reps"); do
  "$talus" run bench/psd-bed.toml --out "$work/mono-$r" --quiet --threads 1 --overwrite
  "$talus" run "$work/psd-bed-psd.toml" --out "$work/psd-$r" --quiet --threads 1 --overwrite
done
/usr/bin/python3 - "$work" "$reps" <<'PY'
import json, statistics, sys
work, reps = sys.argv[1], int(sys.argv[2])
speed = {}
for kind in ("mono", "psd"):
    runs = [json.load(open(f"{work}/{kind}-{r}/summary.json")) for r in range(1, reps + 1)]
    speed[kind] = statistics.median(s["particle_steps_per_second"] for s in runs)
    contacts = statistics.median(s["contacts_at_end"] for s in runs)
    pairs = statistics.median(s["listed_pairs_at_end"] for s in runs)
    print(f"{kind:5s}: {speed[kind]:.3g} particle-steps/s, {contacts:.0f} contacts and "
          f"{pairs:.0f} listed pairs at the end")
print(f"psd / mono cost per particle-step: {speed['mono'] / speed['psd']:.2f}")
PY
