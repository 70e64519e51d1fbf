# Defaults of the sim_operator node (teleop_operator) and its three operator profiles;
# parameters described in src/teleop_operator/teleop_operator/sim_operator_node.py.
sim_operator:
  ros__parameters:
    scenario: config/scenarios/s1b.yaml
    profile: novice
    seed: 1
    rate: 20.0
    linger: 1.0
    progress_period: 5.0
    max_duration: 900.0
    leg_give_up: 120.0
    map_frame: map
    state_file: ''
    resume_window: 30.0
    # Drives straight to the point, reacts quickly, steady hands.
    expert:
      speed: 0.4
      max_angular: 1.2
      heading_gain: 2.5
      turn_in_place: 70.0
      lookahead: 1.2
      reaction_delay: 0.5
      heading_noise: 0.05
      noise_time: 2.0
      via_points: 0.0
      via_spread: 0.0
      pause_rate: 0.0
      pause_min: 2.0
      pause_max: 4.0
      look_rate: 0.0
      look_angle: 30.0
      click_noise: 0.2
      watch_steer: 0.0
    # Takes its own way round, wavers, slower to react, now and then looks around.
    novice:
      speed: 0.38
      max_angular: 0.9
      heading_gain: 1.8
      turn_in_place: 60.0
      lookahead: 1.0
      reaction_delay: 1.5
      heading_noise: 0.15
      noise_time: 2.5
      via_points: 1.0
      via_spread: 1.2
      pause_rate: 0.5
      pause_min: 1.0
      pause_max: 3.0
      look_rate: 1.0
      look_angle: 40.0
      click_noise: 0.4
      watch_steer: 0.0
    # Pauses and looks around often, reacts late.
    distracted:
      speed: 0.4
      max_angular: 1.0
      heading_gain: 2.0
      turn_in_place: 70.0
      lookahead: 1.2
      reaction_delay: 2.5
      heading_noise: 0.2
      noise_time: 1.5
      via_points: 1.0
      via_spread: 0.8
      pause_rate: 2.0
      pause_min: 2.0
      pause_max: 6.0
      look_rate: 2.0
      look_angle: 60.0
      click_noise: 0.5
      watch_steer: 0.0
