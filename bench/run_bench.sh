#!/usr/bin/env bash
# make bench: the engine's reference cases, side by side, with the figures appended to
# bench/results.csv (date, git revision, case, threads, wall time, particle-steps/s, peak memory)
# so that later runs compare against earlier ones.
set -euo pipefail
cd "$(dirname "$0")/.."
talus=build/release/app/talus
dense=build/release/bench/talus_dense_bench
results=bench/results.csv
rev=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
[ -f "$results" ] || echo "date,revision,case,threads,wall_time_s,particle_steps_per_second,peak_memory_kb" > "$results"
now=$(date -u +%Y-%m-%dT%H:%M:%SZ)

for threads in 1 2; do
  out=$("$dense" 2000 "$threads")
  echo "$out"
  pps=$(echo "$out" | sed -n 's/.*s, \([0-9.e+]*\) particle-steps\/s.*/\1/p')
  wall=$(echo "$out" | sed -n 's/^wall time \([0-9.]*\) s.*/\1/p')
  mem=$(echo "$out" | sed -n 's/^peak memory \([0-9]*\) kB.*/\1/p')
  echo "$now,$rev,dense-bed,$threads,$wall,$pps,$mem" >> "$results"
done

chute() {  # name, case, extra args...
  local name=$1 case=$2
  shift 2
  "$talus" run "$case" --out "out/bench/$name" --quiet --no-figures --threads 1 "$@"
  /usr/bin/python3 - "$name" "out/bench/$name/summary.json" "$now" "$rev" "$results" <<'PY'
import json, sys
name, path, now, rev, results = sys.argv[1:6]
s = json.load(open(path))
ph = s["phase_seconds"]
total = s["wall_time"]
print(f"{name}: {total:.1f} s wall, {s['particle_steps_per_second']:.3g} particle-steps/s "
      f"(settle {s['settle']['steps']} steps {s['settle']['wall_time']:.1f} s "
      f"{s['settle']['particle_steps_per_second']:.3g}/s, flow {s['flow']['steps']} steps "
      f"{s['flow']['wall_time']:.1f} s {s['flow']['particle_steps_per_second']:.3g}/s), "
      f"peak memory {s['peak_memory_kb'] / 1024:.0f} MB")
print("  phases: " + ", ".join(f"{k} {v:.1f} s ({100 * v / total:.0f} %)" for k, v in ph.items()))
with open(results, "a") as f:
    f.write(f"{now},{rev},{name},1,{total:.3f},{s['particle_steps_per_second']:.4g},{s['peak_memory_kb']}\n")
PY
}
case_run() {  # name, case, threads: a plain case (no chute)
  "$talus" run "$2" --out "out/bench/$1-$3" --quiet --threads "$3"
  /usr/bin/python3 - "$1" "out/bench/$1-$3/summary.json" "$now" "$rev" "$results" "$3" <<'PY'
import json, sys
name, path, now, rev, results, threads = sys.argv[1:7]
s = json.load(open(path))
total = s["wall_time"]
print(f"{name} ({threads} thread(s)): {total:.1f} s wall, {s['particle_steps_per_second']:.3g} particle-steps/s "
      f"of the moving particles, peak memory {s['peak_memory_kb'] / 1024:.0f} MB")
print("  phases: " + ", ".join(f"{k} {v:.1f} s ({100 * v / total:.0f} %)" for k, v in s["phase_seconds"].items()))
with open(results, "a") as f:
    f.write(f"{now},{rev},{name},{threads},{total:.3f},{s['particle_steps_per_second']:.4g},{s['peak_memory_kb']}\n")
PY
}
if [ -f ../shared/bench/dense-periodic-initial.dump.gz ]; then
  case_run dense-periodic bench/dense-periodic.toml 1
  case_run dense-periodic bench/dense-periodic.toml 2
  # Parallel efficiency: the time on 1 thread over twice the time on 2, from the timed steps
  # (the phases) of the two runs, which ran minutes apart on a machine whose speed moves; and
  # from one run switching between 1 and 2 threads every 50 steps (talus_scaling_bench),
  # which compares the thread counts on the same machine. Beside them, what the machine
  # itself allows: BM_KickDrift and BM_ArithmeticOnEachCore, below.
  /usr/bin/python3 - out/bench/dense-periodic-1/summary.json out/bench/dense-periodic-2/summary.json <<'PY'
import json, sys
t1, t2 = (sum(json.load(open(p))["phase_seconds"].values()) for p in sys.argv[1:3])
print(f"dense-periodic on 2 threads: {t1 / t2:.2f}x, parallel efficiency {100 * t1 / (2 * t2):.0f} % "
      f"(timed steps {t1:.1f} s and {t2:.1f} s, in two runs)")
PY
  build/release/bench/talus_scaling_bench bench/dense-periodic.toml 6000 50
else
  echo "dense-periodic skipped: ../shared/bench/dense-periodic-initial.dump.gz not found"
fi

chute paper-chute-fixed bench/paper-chute-fixed.toml
chute paper-chute-talus-rules bench/paper-chute-fixed.toml \
  --set 'fill.settle={ rest_speed = 0.005, max_time = 1.0 }' --set collection.stop_when_empty=true

build/release/bench/talus_micro_bench --benchmark_min_time=0.2
echo "appended to $results"
