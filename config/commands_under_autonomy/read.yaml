# docs/results/commands_under_autonomy.md, arm "read" (scripts/commands_under_autonomy.sh):
# the simulated operators steer toward their own goal while autonomy drives (half their
# speed, turning toward the way to it; the mixer does not forward it), and the intent filter
# reads that steering as evidence (its default command_beta).
sim_operator:
  ros__parameters:
    expert:
      watch_steer: 0.5
    novice:
      watch_steer: 0.5
    distracted:
      watch_steer: 0.5
