#!/usr/bin/env bash
# Operator-console latency in headless chromium: key press -> /teleop/cmd_vel and camera
# stamp -> frame on screen, against a bare WebSocket server and page in the same run.
# Usage: scripts/bench_console.sh [--keys N] [--frames N] [--rate HZ]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" --own-domain teleop_operator.bench_console "$@"
