# How the filter reads each goal's path length from its distance field
# (docs/results/length_lookup.md, python -m teleop_sessions.ablation --config this file):
# every intent trial re-run offline with the lengths interpolated between the fields' cells
# (the default) and read at the robot's cell (the default until 2026-12-25). The first
# entry is the reference every other row is tested against.
variants:
  - label: the default (profile progress), lengths interpolated between cells
    variant: profile=progress
  - label: the default with lengths read at the robot's cell (length_lookup cell)
    variant: profile=progress,length_lookup=cell
  - label: the original code (profile boir), lengths read at the robot's cell
    variant: profile=boir
  - label: the original code with lengths interpolated (boir, length_lookup bilinear)
    variant: profile=boir,length_lookup=bilinear
