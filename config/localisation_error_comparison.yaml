# Localisation error and pose_smoothing (docs/results/localisation_error.md,
# scripts/intent_ablation.sh --config this file): every intent trial re-run offline with
# Gaussian noise on every recorded pose (pose_noise m, yaw_noise rad) and an error that
# drifts (pose_drift m, correlated over drift_time s), drawn from the session's name so a
# re-run repeats; each pose as received or averaged over the positions received
# (pose_smoothing, s). The first entry is the reference every other row is tested against.
variants:
  - label: the default (profile progress), exact poses
    variant: profile=progress
  - label: the default, exact poses, pose_smoothing 0.25 s
    variant: profile=progress,pose_smoothing=0.25
  - label: the original code (profile boir), exact poses
    variant: profile=boir
  - label: the default, noise 5 cm and 0.02 rad
    variant: profile=progress,pose_noise=0.05,yaw_noise=0.02
  - label: the default, noise 5 cm and 0.02 rad, pose_smoothing 0.25 s
    variant: profile=progress,pose_noise=0.05,yaw_noise=0.02,pose_smoothing=0.25
  - label: the default, noise 10 cm and 0.05 rad
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05
  - label: the default, noise 10 cm and 0.05 rad, pose_smoothing 0.1 s
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05,pose_smoothing=0.1
  - label: the default, noise 10 cm and 0.05 rad, pose_smoothing 0.25 s
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05,pose_smoothing=0.25
  - label: the default, noise 10 cm and 0.05 rad, pose_smoothing 0.5 s
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05,pose_smoothing=0.5
  - label: the default, noise 10 cm and 0.05 rad, pose_smoothing 1 s
    variant: profile=progress,pose_noise=0.1,yaw_noise=0.05,pose_smoothing=1
  - label: the original code, noise 10 cm and 0.05 rad
    variant: profile=boir,pose_noise=0.1,yaw_noise=0.05
  - label: the original code, noise 10 cm and 0.05 rad, pose_smoothing 0.25 s
    variant: profile=boir,pose_noise=0.1,yaw_noise=0.05,pose_smoothing=0.25
  - label: the default, an error drifting by 20 cm over 5 s
    variant: profile=progress,pose_drift=0.2,drift_time=5
  - label: the default, an error drifting by 20 cm over 5 s, noise 2 cm and 0.01 rad
    variant: profile=progress,pose_drift=0.2,drift_time=5,pose_noise=0.02,yaw_noise=0.01
  - label: the default, the same, pose_smoothing 0.25 s
    variant: profile=progress,pose_drift=0.2,drift_time=5,pose_noise=0.02,yaw_noise=0.01,pose_smoothing=0.25
  - label: the default, an error drifting by 50 cm over 10 s
    variant: profile=progress,pose_drift=0.5,drift_time=10
  - label: the original code, an error drifting by 20 cm over 5 s, noise 2 cm and 0.01 rad
    variant: profile=boir,pose_drift=0.2,drift_time=5,pose_noise=0.02,yaw_noise=0.01
  - label: the original code, an error drifting by 50 cm over 10 s
    variant: profile=boir,pose_drift=0.5,drift_time=10
