#!/usr/bin/env bash
# Runs every benchmark - simulator, intent filter, MI (mixer latency, fuzzy engine), offline
# evaluation, the operator console - and writes docs/results/benchmarks.md: each figure
# beside its baseline from the same run, medians and 99th percentiles, with the machine
# described. Takes about 15 minutes; run it on an otherwise idle machine (the figures are
# timings).
# Usage: scripts/bench_all.sh [output.md]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
out=${1:-$root/docs/results/benchmarks.md}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sections=(sim "The simulator (scripts/bench_sim.sh)"
          intent "The intent filter (scripts/bench_intent.sh)"
          mi "Mixed-Initiative control (scripts/bench_mi.sh)"
          eval "Offline evaluation (scripts/bench_eval.sh)"
          console "The operator console in headless chromium (scripts/bench_console.sh)")
for ((k = 0; k < ${#sections[@]}; k += 2)); do
  name=${sections[k]}
  echo "[bench_all] scripts/bench_$name.sh"
  "$root/scripts/bench_$name.sh" | tee "$tmp/$name.txt"
done
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')
memory=$(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo)
{
  echo "# Benchmarks"
  echo
  echo "Written by \`scripts/bench_all.sh\` on $(date -u +%Y-%m-%d) from commit" \
    "$(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo unknown)." \
    "Every figure is a median (and a 99th percentile where given) beside a baseline" \
    "measured in the same run, since timings on a shared machine are noisy."
  echo
  echo "Machine: $cpu, $(nproc) cores, $memory of memory, $(uname -sr)," \
    "$("$root/.venv/bin/python" --version), ROS 2 Jazzy from PyPI wheels (Fast DDS)," \
    "load average at the end $(cut -d' ' -f1-3 /proc/loadavg)."
  for ((k = 0; k < ${#sections[@]}; k += 2)); do
    echo
    echo "## ${sections[k + 1]}"
    echo
    # The run's description (its first line), then its tables and notes.
    head -n 1 "$tmp/${sections[k]}.txt"
    echo
    sed -n '/^|/,$p' "$tmp/${sections[k]}.txt"
  done
} > "$out"
echo "[bench_all] wrote $out"
