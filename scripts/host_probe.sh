#!/usr/bin/env bash
# The benchmark host in figures (scripts/host_probe.c): what lscpu and the
# kernel say, then copy bandwidth on 1 and on all threads, the latency of a
# random load, whether the threads have cores of their own (vector FMA rate
# per thread, alone and all at once) and the latency of a load-add-store
# chain through one cache line. Run it beside a benchmark's figures, on an
# otherwise idle host (docs/benchmark.md compares hosts by it).
#
#   bash scripts/host_probe.sh [ROUNDS]      (default 5; about 10 s a round on 2 cores)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
rounds="${1:-5}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
gcc -O2 -march=native -fopenmp "$here/host_probe.c" -o "$tmp/host_probe"
lscpu | grep -E "^(Model name|CPU\(s\)|Thread\(s\) per core|Core\(s\) per socket|L2 cache|L3 cache)" || true
if [ -r /sys/kernel/mm/transparent_hugepage/enabled ]; then
  echo "transparent huge pages: $(cat /sys/kernel/mm/transparent_hugepage/enabled)"
fi
echo
OMP_WAIT_POLICY=passive OMP_PROC_BIND=spread "$tmp/host_probe" "$rounds"
