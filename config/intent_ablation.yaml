# The intent ablation (docs/results/intent_ablation.md, python -m teleop_sessions.ablation):
# each entry re-runs the recorded intent trials offline with one design choice of the
# default profile changed. `variant` is the evaluator's variant text, key=value pairs
# (profile, path_model, rate, or any filter constant; see README "Evaluation"). The first
# entry is the reference every other row is tested against.
variants:
  - label: the default (profile progress)
    variant: profile=progress
  - label: the original code (profile boir)
    variant: profile=boir
  - label: the thesis text's weights (profile thesis)
    variant: profile=thesis
  - label: with boir's angle term (w_phi 0.6, to the path, while moving)
    variant: profile=progress,w_phi=0.6
  - label: with a weaker angle term (w_phi 2.4)
    variant: profile=progress,w_phi=2.4
  - label: with a length term (w_l 4)
    variant: profile=progress,w_l=4
  - label: with a proximity term (weight 1 within 3 m)
    variant: profile=progress,near_weight=1,near_radius=3
  - label: no turn term (turn_scale 0)
    variant: profile=progress,turn_scale=0
  - label: no tie rule (tie_margin 0)
    variant: profile=progress,tie_margin=0
  - label: tied goals named by path length (tie_break nearest)
    variant: profile=progress,tie_break=nearest
  - label: a turn keeps the goal kept among tied goals (turn_releases false)
    variant: profile=progress,turn_releases=false
  - label: less progress evidence (beta 1 per metre)
    variant: profile=progress,beta=1
  - label: more progress evidence (beta 3 per metre)
    variant: profile=progress,beta=3
  - label: fewer changes of goal (delta 0.02)
    variant: profile=progress,delta=0.02
  - label: more changes of goal (delta 0.1)
    variant: profile=progress,delta=0.1
  - label: changes of goal while standing still (transition_speed 0)
    variant: profile=progress,transition_speed=0
  - label: a click keeps what was inferred before it (click_restarts false)
    variant: profile=progress,click_restarts=false
  - label: a click waits for the next update (click_update false, the default until 2026-12-24)
    variant: profile=progress,click_update=false
  - label: path lengths read at the robot's cell (length_lookup cell, the default until 2026-12-25)
    variant: profile=progress,length_lookup=cell
  - label: a uniform belief named by the tie break, not the first goal listed (uniform_tie_break true)
    variant: profile=progress,uniform_tie_break=true
  - label: straight-line distances (path_model euclidean)
    variant: profile=progress,path_model=euclidean
  - label: 20 Hz instead of 4 Hz
    variant: profile=progress,rate=20
  - label: with localisation error (pose noise 5 cm, 0.02 rad)
    variant: profile=progress,pose_noise=0.05,yaw_noise=0.02
  - label: with more localisation error (pose noise 10 cm, 0.05 rad)
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05
  - label: the original code with more localisation error (boir, 10 cm, 0.05 rad)
    variant: profile=boir,pose_noise=0.1,yaw_noise=0.05
