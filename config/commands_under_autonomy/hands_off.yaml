# docs/results/commands_under_autonomy.md, arm "hands off" (scripts/commands_under_autonomy.sh):
# the same steering operators as the arm "read", but the intent filter holds the belief
# while autonomy drives (command_beta 0), so autonomy serves the goal it had until the
# operator takes control back.
sim_operator:
  ros__parameters:
    expert:
      watch_steer: 0.5
    novice:
      watch_steer: 0.5
    distracted:
      watch_steer: 0.5
intent_filter:
  ros__parameters:
    command_beta: 0.0
