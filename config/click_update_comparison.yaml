# Clicks as updates of their own (intent_filter's click_update, the default) against a
# click that waits for the update after it (docs/results/click_update.md,
# python -m teleop_sessions.ablation --config this file): the recorded trials with clicks
# re-run offline. The first entry is the reference every other row is tested against.
variants:
  - label: the default (profile progress; a click an update of its own)
    variant: profile=progress
  - label: a click joining the first update 0.2 s after it (click_update false)
    variant: profile=progress,click_update=0
  - label: a click joining the first update after it (click_update false, click_latency 0)
    variant: profile=progress,click_update=0,click_latency=0
  - label: the original code (profile boir), a click an update of its own
    variant: profile=boir
  - label: the original code, a click joining the first update 0.2 s after it
    variant: profile=boir,click_update=0
