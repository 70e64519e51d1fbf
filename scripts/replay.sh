#!/usr/bin/env bash
# Republish a recorded session over DDS with its /clock, at a chosen rate.
# Usage: scripts/replay.sh SESSION_FOLDER [--rate X] [--topics /a /b ...] [--no-clock]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" teleop_sessions.replay "$@"
