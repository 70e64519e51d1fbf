# Localisation error and pose_smoothing (docs/results/localisation_error.md,
# scripts/intent_ablation.sh --config this file): every intent trial re-run offline with
# Gaussian noise on every recorded pose (standard deviations in m and rad, drawn from the
# session's name, so a re-run repeats), each pose as received and averaged over the
# positions received (pose_smoothing, s). The first entry is the reference every other row
# is tested against.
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
