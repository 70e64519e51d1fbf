# The recorded 20 Hz poses thinned to a slower localiser's rate (docs/results/pose_rate.md,
# python -m teleop_sessions.ablation --config this file): every intent trial re-run
# offline with the poses it would have had at 10 and 5 Hz. The first entry is the
# reference every other row is tested against.
variants:
  - label: the default (profile progress), every pose (20 Hz)
    variant: profile=progress
  - label: the default, poses at 10 Hz
    variant: profile=progress,pose_rate=10
  - label: the default, poses at 5 Hz
    variant: profile=progress,pose_rate=5
  - label: the original code (profile boir), every pose
    variant: profile=boir
  - label: the original code, poses at 5 Hz
    variant: profile=boir,pose_rate=5
