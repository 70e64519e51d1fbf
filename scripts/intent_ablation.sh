#!/usr/bin/env bash
# The intent ablation: re-run recorded intent trials offline with each variant of
# config/intent_ablation.yaml (one design choice of the default changed per row) and
# write the table (docs/results/intent_ablation.md comes from the trials that
# scripts/reproduce_thesis_table.sh records, which also regenerates it).
# Usage: scripts/intent_ablation.sh --sessions DIR [DIR ...] [--config FILE] [--out FILE.md]
#        [--workers N]
exec "$(dirname "${BASH_SOURCE[0]}")/lib/run_module.sh" teleop_sessions.ablation "$@"
