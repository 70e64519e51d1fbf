# Simulated operators that are not the shipped profiles, for checking intent recognition on
# operators no parameter was chosen on (scripts/validate_unseen.sh --operators FILE): each
# a shipped profile (config/sim_operator.yaml) with some of its fields changed. Written
# once, before any session with them was recorded; not tuned afterwards.
hesitant:       # slow, shaky, reacts late, stops and looks round, wide detours
  base: novice
  changes: {speed: 0.25, reaction_delay: 2.0, heading_noise: 0.25, pause_rate: 1.0,
            look_rate: 1.5, via_spread: 1.5}
brisk:          # fast and steady, but takes its own line
  base: expert
  changes: {speed: 0.6, max_angular: 1.5, reaction_delay: 1.0, heading_noise: 0.1,
            via_points: 1.0, via_spread: 0.6}
