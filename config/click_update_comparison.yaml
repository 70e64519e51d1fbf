# Clicks as updates of their own (intent_filter's click_update) against the default wait
# (docs/results/click_update.md, python -m teleop_sessions.ablation --config this file):
# the recorded trials with clicks re-run offline. The first entry is the reference every
# other row is tested against.
variants:
  - label: the default (profile progress; a click joins the first update 0.2 s after it)
    variant: profile=progress
  - label: a click an update of its own (click_update)
    variant: profile=progress,click_update=1
  - label: a click joining the first update after it (click_latency 0)
    variant: profile=progress,click_latency=0
  - label: the original code (profile boir)
    variant: profile=boir
  - label: the original code, a click an update of its own
    variant: profile=boir,click_update=1
