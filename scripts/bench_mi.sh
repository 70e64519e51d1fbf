#!/usr/bin/env bash
# Operator -> robot command latency through control_mixer and click -> belief latency
# through intent_filter over DDS (median, p99) against a bare publisher -> subscriber pair
# and a bare relay in the same run; fuzzy decision cost.
# Usage: scripts/bench_mi.sh [--count N] [--period SECONDS] [--clicks N] [--click-period S]
#        [--scenario FILE]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" --own-domain teleop_sessions.bench_mi "$@"
