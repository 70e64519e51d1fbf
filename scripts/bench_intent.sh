#!/usr/bin/env bash
# Intent-filter latency and distance-field build time on the ERL arena for N goals and for
# parts of the map of growing size, against one planner call per goal per update (the
# original's way) and one search per update, in the same run.
# Usage: scripts/bench_intent.sh [--goals 3 10 100 1000] [--updates N] [--baseline-seconds S]
#        [--map-sizes 256 512 1024 2024]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" --own-domain intent_inference.bench_intent "$@"
