#!/usr/bin/env bash
# Microseconds per multibody step (60 links, 59 joint motors) with each
# solver, for both bodies: runs the vacuum scenes for one cycle and prints the
# figures from their summary.json files. Usage: bash scripts/bench_multibody.sh
set -euo pipefail
cd "$(dirname "$0")/.."
exe=${SANDFISH:-build/sandfish}
out=$(mktemp -d)
printf "%-8s %-20s %14s %20s\n" body solver "us/step" "max tracking (rad)"
for body in uniform tapered; do
  for solver in mlcp sequential_impulse; do
    "$exe" run scenes/vacuum_$body.yaml -q -o "$out/$body-$solver" \
      --set time.duration=0.25 --set swimmer.solver=$solver --set swimmer.solver_iterations=100
    /usr/bin/python3 - "$out/$body-$solver/summary.json" "$body" "$solver" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(f"{sys.argv[2]:<8} {sys.argv[3]:<20} {s['performance']['multibody_us_per_step']:14.1f} "
      f"{s['error']['max_tracking_error_rad']:20.3g}")
PY
  done
done
rm -rf "$out"
