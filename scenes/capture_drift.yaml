# Capture of a drifting target: released 0.4 m farther from the arm and drifting toward its
# workspace at 5 cm/s, without tumble. The arm observes the drift, predicts where the handle
# will be, tracks the moving pre-grasp pose, matches its velocity, closes in at 2 cm/s relative
# to it, grips, and brings the target to rest within a 1 N force budget.
# Everything else is capture_static's.
extends: capture_static.yaml
name: capture_drift
target:
  position_m: [-0.4, 0.0, 1.0]
  velocity_m_s: [0.05, 0.0, 0.0]
script:
  - {t_s: 0.0, label: take-off, mode: position, position_m: [-0.4, 0.0, 1.0], position_move_s: 2.0}
  - {t_s: 6.0, label: release, mode: emulate}
