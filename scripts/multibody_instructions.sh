#!/usr/bin/env bash
# Instructions per multibody step, counted by callgrind: a figure the shared
# host's drift does not move (docs/benchmark.md, 'The multibody's motors').
# Runs each executable's vacuum swim (uniform body, 0.01 s: 100 multibody
# steps at the scene's dt) under `valgrind --tool=callgrind`, collecting only
# inside Swimmer::step, and prints the instructions per step, in all and in
# Bullet's three largest parts, with each build's ratio to the first.
# Usage: bash scripts/multibody_instructions.sh EXE [EXE ...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { echo "usage: $0 EXE [EXE ...]" >&2; exit 64; }
command -v valgrind >/dev/null || { echo "$0: needs valgrind (apt-get install valgrind)" >&2; exit 69; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf "%-40s %14s %12s %14s %14s %10s\n" executable "instr/step" "accel deltas" "MLCP matrix" "Dantzig" "vs first"
first=""
i=0
for exe in "$@"; do
  i=$((i + 1))
  out="$work/cg.$i"
  OMP_NUM_THREADS=1 valgrind --tool=callgrind --callgrind-out-file="$out" \
    --toggle-collect='sandfish::swimmer::Swimmer::step()' \
    "$exe" run scenes/vacuum_uniform.yaml -q -o "$work/run.$i" \
    --set time.duration=0.01 --set output.observables_interval=1 >/dev/null 2>"$work/vg.$i" ||
    { cat "$work/vg.$i" >&2; exit 1; }
  callgrind_annotate --inclusive=yes "$out" 2>/dev/null >"$work/ann.$i"
  /usr/bin/python3 - "$work/ann.$i" "$exe" "$work/run.$i/summary.json" "$first" <<'PY'
import json, re, sys
text = open(sys.argv[1]).read()
def incl(pattern):
    best = 0
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+)\s+(?:\([^)]*\)\s+)?(.*)", line)
        if m and re.search(pattern, m.group(2)):
            best = max(best, int(m.group(1).replace(",", "")))
    return best
steps = json.load(open(sys.argv[3]))["time"]["steps"]
total = incl(r"Swimmer::step\(\)")
aba = incl(r"btMultiBody::calcAccelerationDeltasMultiDof")
mlcp = incl(r"createMLCPFast(MultiBody)?\(")
dantzig = incl(r"btDantzigSolver::solveMLCP|btSolveDantzigLCP")
ratio = f"{total / float(sys.argv[4]):.3f}" if sys.argv[4] else "1.000"
print(f"{sys.argv[2][-40:]:<40} {total / steps:14,.0f} {aba / steps:12,.0f} {mlcp / steps:14,.0f} "
      f"{dantzig / steps:14,.0f} {ratio:>10}")
open(sys.argv[1] + ".total", "w").write(str(total))
PY
  [ -n "$first" ] || first=$(cat "$work/ann.$i.total")
done
