#!/usr/bin/env bash
# Simulator real-time factor headless (camera on and off, empty room and ERL arena), with
# the simulation core without ROS and the ERL arena as separate boxes as baselines.
# Usage: scripts/bench_sim.sh [--repeats N] [--duration SECONDS]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" --own-domain sim_bridge.bench_sim "$@"
