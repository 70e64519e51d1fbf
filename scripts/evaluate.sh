#!/usr/bin/env bash
# Offline evaluation of session bags, without DDS: re-runs the intent filter (variants) and
# the MI controller on the recorded inputs; writes evaluation.json, evaluation.md and PNG
# plots beside each bag (summary.* for a folder of sessions).
# Usage: scripts/evaluate.sh SESSION_OR_FOLDER... [--variant name:key=value,...]
#        [--mi-variant name:controller=C,...] [--truth FILE] [--map MAP_YAML]
#        [--out DIR] [--no-plots] [--summary]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" teleop_sessions.evaluate_cli "$@"
